"""A multibody plant with a `discrete:` controller: the inverted pendulum on a cart under
sampled state feedback, against scipy on the cart-pole's Lagrange equations written out
here, with the zero-order hold done by hand."""
from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp

from dynco.compiler import simulate
from dynco.compiler.targets.embedded.build import build_embedded
from tests.conftest import EXAMPLES, run_host

M, m, LC, G, X_REF, PERIOD = 1.0, 0.3, 0.4, 9.81, 0.5, 0.02
J = m * (2 * LC) ** 2 / 12
GAINS = np.array([-8.55, 58.25, -9.31, 13.21])


def cart_pole(t, state, force):
    """(M + m) x'' - m lc cos(th) th'' + m lc sin(th) th'^2 = F,
    -m lc cos(th) x'' + (J + m lc^2) th'' - m g lc sin(th) = 0."""
    x, th, v, w = state
    mass = np.array([[M + m, -m * LC * np.cos(th)], [-m * LC * np.cos(th), J + m * LC**2]])
    rest = np.array([force - m * LC * np.sin(th) * w**2, m * G * LC * np.sin(th)])
    return [v, w, *np.linalg.solve(mass, rest)]


def sampled_reference(stop: float) -> tuple[np.ndarray, np.ndarray]:
    """The state and the held force at each sample instant k T, after its update."""
    state, force = np.array([0.0, 0.15, 0.0, 0.0]), 0.0
    states, forces = [state], [force]
    for k in range(1, round(stop / PERIOD) + 1):
        state = solve_ivp(cart_pole, ((k - 1) * PERIOD, k * PERIOD), state, args=(force,),
                          method="DOP853", rtol=1e-12, atol=1e-13).y[:, -1]
        force = -GAINS @ (state - [X_REF, 0, 0, 0])
        states.append(state)
        forces.append(force)
    return np.array(states), np.array(forces)


MODEL = EXAMPLES / "rigid" / "cart_pendulum_sampled.yaml"


def test_sampled_state_feedback_balances_the_pendulum():
    res = simulate(MODEL)
    states, forces = sampled_reference(6.0)
    times = PERIOD * np.arange(len(forces))
    at_samples = np.searchsorted(res.time, times - 1e-9)
    np.testing.assert_allclose(res.time[at_samples], times, atol=1e-12)
    dynco_states = np.stack([res.x, res.th, res.v, res.w], axis=1)[at_samples]
    np.testing.assert_allclose(dynco_states, states, rtol=0, atol=1e-7)
    np.testing.assert_allclose(res.F[at_samples], forces, rtol=0, atol=1e-6)
    between = np.nonzero(np.abs(res.time / PERIOD - np.round(res.time / PERIOD)) > 0.25)[0]
    held = res.F[between] == res.F[at_samples][np.floor(res.time[between] / PERIOD).astype(int)]
    assert held.all()  # the force holds between samples
    assert abs(res.x[-1] - X_REF) < 1e-4 and abs(res.th[-1]) < 1e-5
    assert res.th.min() < -0.05  # it caught the pendulum: leaned back across upright


def test_the_fixed_step_loop_runs_the_controller(tmp_path):
    """RK4 at 2 ms, the controller every tenth step: the same samples to 1e-6."""
    res = run_host(build_embedded(MODEL, tmp_path / "loop", measure=False, method="rk4",
                                  dt=0.002))
    states, _ = sampled_reference(6.0)
    at_samples = np.searchsorted(res.time, PERIOD * np.arange(len(states)) - 1e-9)
    loop_states = np.stack([res.x, res.th, res.v, res.w], axis=1)[at_samples]
    np.testing.assert_allclose(loop_states, states, rtol=0, atol=1e-6)
