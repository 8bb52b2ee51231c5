"""DAEs simulated: index reduction against the same physics in minimal coordinates
(scipy on the equations written here), and IDA against scipy on an index-1 DAE."""
from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from dynco.compiler import simulate
from dynco.compiler.api import SimulationFailed
from tests.unit.structure.test_index_reduction import (GEAR, INDEX_ONE, PENDULUM,
                                                        PRESCRIBED_POSITION, RIGID_INERTIAS)

G, L, THETA0 = 9.81, 1.0, 0.5


def _angle_pendulum(times: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """theta'' = -g/L sin(theta), the pendulum in its angle, from rest at THETA0."""
    done = solve_ivp(lambda t, z: [z[1], -G / L * np.sin(z[0])], (0, times[-1]), [THETA0, 0],
                     t_eval=times, method="DOP853", rtol=1e-12, atol=1e-12)
    return L * np.sin(done.y[0]), -L * np.cos(done.y[0])


def test_cartesian_pendulum_on_ida_follows_the_angle_form(write_model):
    """Index 3 reduced to index 1: about three periods (T ~ 2.04 s) within 1e-6, and the
    position constraint held to the solver's tolerance."""
    res = simulate(write_model(PENDULUM))
    x, y = _angle_pendulum(res.time)
    np.testing.assert_allclose(res.x, x, atol=1e-6)
    np.testing.assert_allclose(res.y, y, atol=1e-6)
    assert np.abs(res.x**2 + res.y**2 - L**2).max() < 1e-8
    # the tension keeps the bob on the circle: m (v^2/L + g cos theta) / L per metre
    speed2 = res.vx**2 + res.vy**2
    np.testing.assert_allclose(res.tension, (speed2 / L - G * res.y / L) / L, rtol=1e-6)


def test_a_start_value_ida_cannot_honour_is_a_warning(write_model, capsys):
    """y declared off the circle: IDACalcIC puts it back on and says so, naming the slot
    of dynamic state selection that holds y at the start."""
    text = PENDULUM.replace("y: {start: -L*cos(theta0),", "y: {start: -0.8,")
    res = simulate(write_model(text), stop_time=0.5)
    err = capsys.readouterr().err
    assert "warning: the start value -0.8 of y_or_x cannot be honoured: the constraints make " \
           "it -0.87758256" in err, err
    np.testing.assert_allclose(res.y[0], -np.sqrt(L**2 - res.x[0]**2), rtol=1e-9)
    assert "warning" not in err.replace("warning: the start value -0.8 of y_or_x", "")


def test_rigid_inertias_accelerate_as_one(write_model):
    """phi1 = phi2: the torque drives J1 + J2, acceleration tau/(J1 + J2)."""
    res = simulate(write_model(RIGID_INERTIAS))
    j1, j2, tau = 0.5, 1.5, 2.0
    accel = tau / (j1 + j2)
    np.testing.assert_allclose(res.w1, accel * res.time, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(res.w2, res.w1, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(res.phi2, 0.5 * accel * res.time**2, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(res.a1, accel, rtol=1e-12)
    np.testing.assert_allclose(res.coupling, -j2 * accel, rtol=1e-12)


def test_a_gear_reflects_the_second_inertia(write_model):
    """phi1 = ratio phi2: the torque drives J1 + J2 / ratio^2."""
    res = simulate(write_model(GEAR))
    j1, j2, ratio, tau = 0.5, 1.5, 3.0, 2.0
    accel = tau / (j1 + j2 / ratio**2)
    np.testing.assert_allclose(res.w1, accel * res.time, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(res.w2, res.w1 / ratio, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(res.a1, accel, rtol=1e-9)
    np.testing.assert_allclose(-ratio * res.coupling, j2 * accel / ratio, rtol=1e-9)


def test_prescribed_position_gives_the_force(write_model):
    """s = A sin(omega t): f = m s'' = -m A omega^2 sin(omega t)."""
    res = simulate(write_model(PRESCRIBED_POSITION))
    m = 3.0
    np.testing.assert_allclose(res.s, np.sin(res.time), atol=1e-14)
    np.testing.assert_allclose(res.v, np.cos(res.time), atol=1e-14)
    np.testing.assert_allclose(res.f, -m * np.sin(res.time), atol=1e-13)


def test_index_one_dae_on_ida_matches_scipy(write_model):
    """Robertson's kinetics with the conservation law as the algebraic equation, on IDA,
    against scipy's Radau on y1, y2 with y3 = 1 - y1 - y2."""
    res = simulate(write_model(INDEX_ONE))

    def rates(_t, z):
        y1, y2 = z
        y3 = 1 - y1 - y2
        return [-0.04 * y1 + 1e4 * y2 * y3, 0.04 * y1 - 1e4 * y2 * y3 - 3e7 * y2**2]

    ref = solve_ivp(rates, (0, res.time[-1]), [1, 0], t_eval=res.time, method="Radau",
                    rtol=1e-11, atol=1e-14)
    np.testing.assert_allclose(res.y1, ref.y[0], rtol=1e-6)
    np.testing.assert_allclose(res.y2, ref.y[1], rtol=1e-5, atol=1e-12)
    np.testing.assert_allclose(res.y1 + res.y2 + res.y3, 1.0, atol=1e-12)


def test_ida_takes_the_cvode_flags_and_refuses_adams(write_model):
    path = write_model(INDEX_ONE)
    res = simulate(path, stop_time=2, output_interval=0.25, params={})
    assert res.time[-1] == 2.0 and len(res.time) == 9
    from dynco.compiler.api import build_model
    import subprocess
    done = subprocess.run([str(build_model(path)), "--adams"], capture_output=True, text=True)
    assert done.returncode == 2 and "IDA integrates by BDF only" in done.stderr


def test_consistent_velocities_from_a_swinging_start(write_model):
    """Started near the horizontal at speed: (y, vy) are the states, IDACalcIC finds the
    dummy derivatives and the tension (m v^2 / L + m g cos theta, per metre)."""
    text = PENDULUM.replace("theta0: {value: 0.5}", "theta0: {value: 1.2}").replace(
        "vx: {start: 0,", "vx: {start: 6*cos(theta0),").replace(
        "vy: {start: 0,", "vy: {start: 6*sin(theta0),")
    res = simulate(write_model(text), stop_time=0.05)
    np.testing.assert_allclose(res.tension[0], 36 + G * np.cos(1.2), rtol=1e-9)


def test_a_static_state_choice_that_turns_singular_is_reported(write_model):
    """From theta0 = 1.2 the states are y and vy, which do not determine x at the bottom.
    An event that sets vx (never firing here) keeps the choice static (dynamic state
    selection would move vx between slots): IDA stops, says why, and the rows before
    are kept."""
    text = PENDULUM.replace("theta0: {value: 0.5}", "theta0: {value: 1.2}").replace(
        "experiment:", "events:\n  - when: time > 100\n    set: {vx: 0}\nexperiment:")
    with pytest.raises(SimulationFailed) as failed:
        simulate(write_model(text), stop_time=4)
    assert "solver failed at t = " in failed.value.message
    assert "index reduction chose the states y, vy at the start values" in failed.value.message
    assert failed.value.partial is not None and len(failed.value.partial.time) > 50
