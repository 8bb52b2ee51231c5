"""The hydraulic benchmark: the paper's results, and the closed forms behind them."""
from __future__ import annotations

import numpy as np
import pytest

from dynco.compiler import simulate
from tests.conftest import EXAMPLES, MODELS

HYD = EXAMPLES / "hydraulic"
M, B, A, V, BETA, KC, KQ = 128.7, 162.73, 1.075e-3, 0.874e-3, 1.4e8, 2.5e-12, 0.76


def polynomial(t):
    tau = np.minimum(t, 1.0)
    return -2 * tau**7 + 7 * tau**6 - 8.4 * tau**5 + 3.5 * tau**4


def test_p_controller_peak_error_matches_the_paper():
    res = simulate(HYD / "p_polynomial.yaml")
    assert res.time[-1] == pytest.approx(4.0)
    np.testing.assert_allclose(res.yd, polynomial(res.time), atol=1e-15)
    np.testing.assert_allclose(res.e, res.y - res.yd, atol=1e-15)
    assert res.e.min() == pytest.approx(-0.0479, abs=5e-4)
    assert abs(res.e[-1]) < 1e-3  # type-1 loop: no steady-state error on a hold


def test_pd_controller_peak_error():
    res = simulate(HYD / "pd_polynomial.yaml")
    assert res.e.min() == pytest.approx(-0.0143, abs=3e-4)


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
    res = simulate(HYD / "p_sine.yaml")
    late = res.time > 6.0
    assert np.abs(res.e[late]).max() == pytest.approx(0.0486, abs=1e-3)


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
