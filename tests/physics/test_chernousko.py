"""Chernousko's ellipsoidal bound on the reachable set of the parametrically perturbed
oscillator (digest part 2, section 8): the symmetric matrix state Q(t) of
models/uncertain/chernousko_ellipsoid.yaml against scipy on the scalar equations (43) and
the digest's table, and Monte-Carlo trajectories of the uncertain system inside
E(0, Q(t)) through dynco's sweep."""
import numpy as np
import pytest
from scipy.integrate import solve_ivp

from dynco.compiler import simulate, sweep
from tests.conftest import EXAMPLES, MODELS

ELLIPSOID = MODELS / "uncertain" / "chernousko_ellipsoid.yaml"
CONTAINMENT = EXAMPLES / "uncertain" / "chernousko_containment.yaml"
B = 0.8
DIGEST = {  # t: Q11, Q12, Q22 (digest: scipy, rtol 1e-11, b = 0.8, eps = 1)
    0.2: (1.116650, 0.025798, 1.375945), 0.4: (1.258011, 0.113442, 1.815925),
    0.6: (1.457396, 0.271826, 2.305918), 0.8: (1.754644, 0.500805, 2.836745),
    1.0: (2.193511, 0.792283, 3.410031), 1.2: (2.819887, 1.132088, 4.042631),
}


def _scalar_equations(_t, w, b=B):
    """Eq. (43), a = 0: q = b Q11 / sqrt(2 det Q)."""
    q11, q12, q22 = w
    q = b * q11 / np.sqrt(2 * (q11 * q22 - q12 ** 2))
    return [2 * q12 + q * q11, q22 - q11 + q * q12, -2 * q12 + q * q22 + b ** 2 * q11 / q]


def _q(result):
    return np.column_stack([result["Q_1_1"], result["Q_1_2"], result["Q_2_2"]])


def test_matrix_state_matches_scipy_on_the_scalar_equations_and_the_digest_table():
    result = simulate(ELLIPSOID)
    times = np.asarray(result.time)
    reference = solve_ivp(_scalar_equations, (0, 1.2), [1, 0, 1], t_eval=times,
                          method="DOP853", rtol=1e-12, atol=1e-14).y.T
    np.testing.assert_allclose(_q(result), reference, rtol=1e-8)
    for t, values in DIGEST.items():
        row = int(np.argmin(abs(times - t)))
        np.testing.assert_allclose(_q(result)[row], values, atol=1e-6)
    np.testing.assert_allclose(result["a_1"], 0, atol=0)


def test_the_ellipsoid_equation_is_homogeneous_in_q():
    """Q(0) = eps^2 I gives eps^2 times the eps = 1 solution (digest: eps = 1 w.l.o.g.)."""
    one, three = simulate(ELLIPSOID), simulate(ELLIPSOID, params={"eps": 3})
    np.testing.assert_allclose(_q(three), 9 * _q(one), rtol=1e-8)


def _worst(table):
    assert (table["status"] == "ok").all()
    return table["V.max"].max()


def test_monte_carlo_trajectories_stay_inside_the_ellipsoid():
    periodic = sweep(CONTAINMENT, ["omega=0.5:30", "phi=0:6.283185307", "theta=0:6.283185307"],
                     samples=400, seed=1)
    pumping = sweep(CONTAINMENT, {"feedback": [1], "theta": list(np.linspace(0, 2 * np.pi, 60))})
    assert _worst(periodic) <= 1 + 1e-9
    assert _worst(pumping) <= 1 + 1e-9


def test_an_ellipsoid_for_a_smaller_bound_is_left_by_the_trajectories():
    """The containment check can fail: the bound for b = 0.5 does not hold c = 0.8."""
    pumping = sweep(CONTAINMENT, {"feedback": [1], "b_bound": [0.5],
                                  "theta": list(np.linspace(0, 2 * np.pi, 20))})
    assert _worst(pumping) > 1.05


def test_the_bound_is_not_loose_for_the_energy_pumping_perturbation():
    """V = x^T Q^-1 x of the worst start stays above 0.5 over the whole run: the ellipsoid
    is not a needlessly large bound (the digest's Monte-Carlo maximum after the start is
    0.99985)."""
    worst = 0.0
    for theta in np.linspace(0, np.pi, 13):
        result = simulate(CONTAINMENT, params={"feedback": 1, "theta": theta})
        v = np.asarray(result["V"])
        worst = max(worst, v[np.asarray(result.time) >= 0.6].min())
    assert 0.5 < worst <= 1 + 1e-9
