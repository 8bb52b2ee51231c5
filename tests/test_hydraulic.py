"""The hydraulic benchmark: the paper's results, and the closed forms behind them."""
from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from dynco.compiler import simulate
from tests.conftest import EXAMPLES, MODELS

HYD = EXAMPLES / "hydraulic"
M, B, A, V, BETA, KC, KQ = 128.7, 162.73, 1.075e-3, 0.874e-3, 1.4e8, 2.5e-12, 0.76


def polynomial(t):
    tau = np.minimum(t, 1.0)
    return -2 * tau**7 + 7 * tau**6 - 8.4 * tau**5 + 3.5 * tau**4


def polynomial_rate(t):
    tau = np.minimum(t, 1.0)
    return np.where(t < 1.0, -14 * tau**6 + 42 * tau**5 - 42 * tau**4 + 14 * tau**3, 0.0)


def sine(t):
    return 0.1 * np.sin(0.5 * np.pi * t)


def sine_rate(t):
    return 0.05 * np.pi * np.cos(0.5 * np.pi * t)


def tracking_error(times, yd, yd_rate, P, D=0.0):
    """y - yd of the actuator under u = P (yd - y) + D (yd' - v), by scipy on the equations
    written out here (DESIGN.md's actuator), states y, v, pD from rest."""
    def rhs(t, x):
        y, v, pD = x
        u = P * (yd(t) - y) + D * (yd_rate(t) - v)
        return [v, (-B * v + A * pD) / M, 4 * BETA / V * (-A * v - KC * pD + KQ * u)]
    done = solve_ivp(rhs, (0, times[-1]), [0, 0, 0], method="DOP853", t_eval=times,
                     rtol=1e-12, atol=[1e-14, 1e-13, 1e-6], max_step=1e-2)
    return done.y[0] - yd(times)


def test_p_controller_error_is_the_linear_loops():
    res = simulate(HYD / "p_polynomial.yaml")
    assert res.time[-1] == pytest.approx(4.0)
    np.testing.assert_allclose(res.yd, polynomial(res.time), atol=1e-15)
    np.testing.assert_allclose(res.e, res.y - res.yd, atol=1e-15)
    reference = tracking_error(res.time, polynomial, polynomial_rate, P=4e-3)
    np.testing.assert_allclose(res.e, reference, rtol=0, atol=1e-7)
    assert res.e.min() == pytest.approx(-0.0479, abs=5e-4)  # the digest's reproduction
    assert abs(res.e[-1]) < 1e-3  # type-1 loop: no steady-state error on a hold


def test_pd_controller_error_is_the_linear_loops():
    """D = 5e-3 s is the project's reading of an unreadable exponent (reference README)."""
    res = simulate(HYD / "pd_polynomial.yaml")
    reference = tracking_error(res.time, polynomial, polynomial_rate, P=9e-3, D=5e-3)
    np.testing.assert_allclose(res.e, reference, rtol=0, atol=1e-7)
    assert res.e.min() == pytest.approx(-0.0143, abs=3e-4)  # the digest's reproduction


def test_cascade_tracks_polynomial_to_solver_accuracy():
    res = simulate(HYD / "cascade_polynomial.yaml")
    assert np.abs(res.e).max() < 1e-6
    assert res.y[-1] == pytest.approx(0.1, abs=1e-6)


def test_cascade_sine_transient_decays():
    res = simulate(HYD / "cascade_sine.yaml")
    late = res.time > 2.0
    assert np.abs(res.e).max() > 1e-4  # starts at rest while yd' = 0.157 m/s
    assert np.abs(res.e[late]).max() < 1e-7


def test_p_sine_following_error_amplitude():
    """Settled, e = -S(jw) yd with S = 1/(1 + P G), G = K/(s (s^2 + a1 s + a0))."""
    res = simulate(HYD / "p_sine.yaml")
    np.testing.assert_allclose(res.e, tracking_error(res.time, sine, sine_rate, P=4e-3),
                               rtol=0, atol=1e-7)
    a1, a0 = B / M + 4 * BETA * KC / V, 4 * BETA * (A**2 + B * KC) / (V * M)
    gain, s = 4 * BETA * A * KQ / (V * M), 0.5j * np.pi
    amplitude = 0.1 * abs(1 / (1 + 4e-3 * gain / (s * (s**2 + a1 * s + a0))))
    late = res.time > 6.0
    # P = 4e-3 is next to the stability limit: the start still rings at 1e-3 of it
    assert np.abs(res.e[late]).max() == pytest.approx(amplitude, rel=2e-3)
    assert amplitude == pytest.approx(0.0486, abs=1e-3)  # the digest's reproduction


def test_actuator_step_response_matches_closed_form():
    """Open loop with u held: v approaches the steady velocity KQ u A / (A^2 + B Kc)."""
    u = 1e-4
    res = simulate(MODELS / "hydraulic" / "actuator.yaml", stop_time=12.0, params={"u": u},
                   output_interval=1e-2, rtol=1e-10, atol=1e-12)
    v_ss = KQ * u * A / (A**2 + B * KC)
    assert res["v"][-1] == pytest.approx(v_ss, rel=1e-4)
    # the lightly damped pair: w_n = 2 sqrt(beta (A^2 + B Kc) / (V M))
    wn = 2 * np.sqrt(BETA * (A**2 + B * KC) / (V * M))
    assert wn == pytest.approx(75.9, abs=0.1)
