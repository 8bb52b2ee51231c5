"""Dynamic state selection: the Cartesian pendulum released from the horizontal swings
through both sides, its states switching between (x, vx) and (y, vy) wherever the
current choice's pivot gets small; against the angle form (scipy) over four periods."""
from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp
from scipy.special import ellipk

from dynco.compiler import simulate
from tests.unit.structure.test_index_reduction import PENDULUM

G, L = 9.81, 1.0
FULL_SWING = PENDULUM.replace("theta0: {value: 0.5}", "theta0: {value: 0.5*pi}").replace(
    "stop_time: 6", "stop_time: 10")


def _angle_form(times: np.ndarray, theta0: float) -> tuple[np.ndarray, np.ndarray]:
    """x and y at `times` (an event's two rows share one time), from rest at theta0."""
    done = solve_ivp(lambda t, z: [z[1], -G / L * np.sin(z[0])], (0, times[-1]), [theta0, 0],
                     dense_output=True, method="DOP853", rtol=1e-13, atol=1e-13)
    theta = done.sol(times)[0]
    return L * np.sin(theta), -L * np.cos(theta)


def test_full_swing_from_the_horizontal_follows_the_angle_form(write_model):
    res = simulate(write_model(FULL_SWING))
    period = 4 * ellipk(np.sin(np.pi / 4) ** 2) * np.sqrt(L / G)  # 2.37 s at 90 degrees
    assert res.time[-1] == 10 and res.time[-1] > 4 * period
    x, y = _angle_form(res.time, np.pi / 2)
    np.testing.assert_allclose(res.x, x, atol=2e-7)
    np.testing.assert_allclose(res.y, y, atol=2e-7)
    assert res.x.min() < -0.999 and res.x.max() > 0.999  # through both sides
    assert np.abs(res.x**2 + res.y**2 - L**2).max() < 1e-9
    energy = (res.vx**2 + res.vy**2) / 2 + G * res.y  # per unit mass; 0 at the start
    assert np.abs(energy).max() < 1e-6
    # y, vy are the states at the start (x determines nothing there); near the bottom
    # x, vx take over, near either horizontal y, vy again: four switches per period,
    # each an event with its two rows
    selection = res.y_vy_states
    switched = np.flatnonzero(np.diff(selection))
    assert selection[0] == 1 and len(switched) >= 16
    assert np.all(res.time[switched] == res.time[switched + 1])
    for row in switched:  # each where the pivot fell to half the other's
        before = selection[row]
        pivot, other = (res.x[row], res.y[row]) if before == 1 else (res.y[row], res.x[row])
        assert abs(abs(pivot) - abs(other) / 2) < 1e-6
    # the current choice's pivot (2x with y, vy as states) never below half the other's
    pivot, other = np.where(selection == 1, abs(res.x), abs(res.y)), \
        np.where(selection == 1, abs(res.y), abs(res.x))
    assert np.all(pivot >= other / 2 - 1e-6)
