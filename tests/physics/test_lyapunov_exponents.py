"""Lyapunov exponents of the Lorenz flow from dynco's generated variational equations
(von Bremen, Udwadia & Proskurowski 1997, HQRB): the tangent maps against scipy on the
same equations, the sum against the trace -(sigma + 1 + beta), and the published values
0.9056, 0, -14.5723 (Sprott 2003)."""
import numpy as np
import pytest
from scipy.integrate import solve_ivp

from dynco.compiler import lyapunov_exponents
from dynco.compiler.cli import main
from tests.conftest import EXAMPLES

LORENZ = EXAMPLES / "lyapunov" / "lorenz.yaml"
SIGMA, RHO, BETA = 10.0, 28.0, 8.0 / 3.0
PUBLISHED = (0.9056, 0.0, -14.5723)


def _lorenz_with_tangent(_t, w):
    x, y, z = w[:3]
    jacobian = np.array([[-SIGMA, SIGMA, 0.0], [RHO - z, -1.0, -x], [y, x, -BETA]])
    return np.concatenate([[SIGMA * (y - x), x * (RHO - z) - y, x * y - BETA * z],
                           (jacobian @ w[3:].reshape(3, 3)).ravel()])


def _scipy_exponents(intervals, step):
    """The same QR method on scipy's tangent maps (numpy's Householder QR)."""
    x, q, sums = np.ones(3), np.eye(3), np.zeros(3)
    for _ in range(intervals):
        w = solve_ivp(_lorenz_with_tangent, (0, step), np.concatenate([x, np.eye(3).ravel()]),
                      method="DOP853", rtol=1e-12, atol=1e-12).y[:, -1]
        x = w[:3]
        q, r = np.linalg.qr(w[3:].reshape(3, 3) @ q)
        sums += np.log(np.abs(np.diag(r)))
    return sums / (intervals * step)


def test_short_run_matches_scipy_on_the_same_variational_equations():
    result = lyapunov_exponents(LORENZ, duration=3.0, interval=0.5)
    np.testing.assert_allclose(result.exponents, _scipy_exponents(6, 0.5), atol=1e-6)


def test_exponents_sum_to_the_trace_and_approach_the_published_values():
    result = lyapunov_exponents(LORENZ, duration=2000.0, interval=1.0, transient=100.0)
    assert result.exponents.sum() == pytest.approx(-(SIGMA + 1 + BETA), rel=1e-7)
    np.testing.assert_allclose(result.exponents, PUBLISHED, atol=0.01)


@pytest.mark.slow
def test_exponents_reproduce_the_published_values_to_three_digits():
    result = lyapunov_exponents(LORENZ, duration=20000.0, interval=1.0, transient=100.0)
    np.testing.assert_allclose(result.exponents, PUBLISHED, atol=1e-3)


def test_the_command_prints_the_exponents(capsys):
    status = main(["analyze", str(LORENZ), "--lyapunov-exponents", "--duration", "20",
                   "--reorthonormalise-every", "0.5"])
    out = capsys.readouterr().out
    assert status == 0
    assert "chi_1" in out and "chi_3" in out and "sum     = -13.666667" in out
