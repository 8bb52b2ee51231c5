"""Lyapunov certificates: the cascade (paper 1), Dawson-Qu-Bridges (S1), Chen, and refusals."""
from __future__ import annotations

import numpy as np
import pytest
import sympy

from dynco.compiler import simulate
from dynco.compiler.analysis import AnalysisRequest, analyse
from dynco.compiler.cli import main
from dynco.compiler.pipeline import run
from dynco.dsl.expr import symbol
from tests.conftest import EXAMPLES, MODELS

CASCADE = MODELS / "hydraulic" / "cascade_certificate.yaml"
ONE_LINK = MODELS / "robots" / "dqb_one_link.yaml"
CHEN = MODELS / "uncertain" / "chen_design.yaml"
A_PISTON, B_FRICTION, KD = 1.075e-3, 162.73, 5000.0


def certificate(path, **overrides):
    products = run(path, through="structure")
    request = AnalysisRequest(overrides=overrides, linearise=False, certificate=True)
    return analyse(products, request).certificate


def names(*text):
    return [symbol(t) for t in text]


def test_cascade_dV_is_minus_rho_N2_rho():
    cert = certificate(CASCADE)
    lam, B, KDs, A, KP = names("lam", "B", "KD", "A", "KP")
    n2 = sympy.Matrix([[lam**2 * (B + KDs), 0, -A * lam / 2],
                       [0, B + KDs, -A / 2],
                       [-A * lam / 2, -A / 2, KP]])
    assert cert.proven and cert.absent == []
    assert (cert.N - n2).applyfunc(sympy.simplify) == sympy.zeros(3, 3)
    assert cert.positivity == []  # W > 0 for all positive parameters


def test_cascade_gain_condition_and_margin():
    cert = certificate(CASCADE)
    (condition,) = cert.decrease
    lam, B, KDs, A, KP = names("lam", "B", "KD", "A", "KP")
    assert sympy.simplify(condition.lhs / condition.rhs - 2 * (B + KDs) * KP / A**2) == 0
    assert condition.satisfied and cert.valid
    assert condition.margin == pytest.approx((B_FRICTION + KD) * 1e-9 / (A_PISTON**2 / 2))


@pytest.mark.parametrize("factor, holds", [(0.9, False), (1.1, True)])
def test_cascade_condition_around_the_bound(factor, holds):
    bound = A_PISTON**2 / (2 * (B_FRICTION + KD))
    cert = certificate(CASCADE, KP=factor * bound)
    assert cert.decrease[0].satisfied is holds
    assert cert.valid is holds


def test_cascade_cli_exit_status_when_violated(capsys):
    assert main(["analyze", str(CASCADE), "--lyapunov"]) == 0
    assert "KP*(B + KD) > A^2/2" in capsys.readouterr().out
    assert main(["analyze", str(CASCADE), "--lyapunov", "--param", "KP=1e-10"]) == 1
    assert "VIOLATED" in capsys.readouterr().out


def test_dawson_one_link_Q_of_eq_53_and_eq_45():
    cert = certificate(ONE_LINK)
    ka, kb, kc = names("ka", "kb", "kc")
    q53 = sympy.Matrix([[ka, -sympy.Rational(1, 2), 0],
                        [-sympy.Rational(1, 2), kb, -sympy.Rational(1, 2)],
                        [0, -sympy.Rational(1, 2), kc]])  # L1 = L2 = 1 for one joint
    assert cert.coordinates == ["e1", "r", "eta1", "eta2"] and cert.absent == ["e1"]
    assert cert.N[1:, 1:] == q53
    gershgorin = {(str(c.lhs), str(c.rhs)) for c in cert.dominance}
    assert gershgorin == {("ka", "1/2"), ("kb", "1"), ("kc", "1/2")}
    assert all(c.satisfied for c in cert.decrease + cert.dominance)


def test_dawson_one_link_tracks_its_reference():
    res = simulate(ONE_LINK, stop_time=10.0)
    late = res.time > 8.0
    assert np.abs(res.e).max() > 1e-2  # starts at rest while qd' = 1 rad/s
    assert np.abs(res.e[late]).max() < 1e-6


def test_chen_dV_and_the_lyapunov_equation():
    cert = certificate(CHEN)
    m, k1, k2, gamma = names("m", "k1", "k2", "gamma")
    a, b = k1 / m, k2 / m
    P = sympy.Matrix([[(a**2 + a + b**2) / (2 * a * b), 1 / (2 * a)],
                      [1 / (2 * a), (1 + a) / (2 * a * b)]])
    B = sympy.Matrix([0, 1 / m])
    assert (cert.W - P).applyfunc(sympy.simplify) == sympy.zeros(2, 2)
    expected = sympy.eye(2) + 2 * gamma * P * B * B.T * P
    assert (cert.N - expected).applyfunc(sympy.simplify) == sympy.zeros(2, 2)
    assert cert.decrease == [] and cert.held_inputs == {"v": 0.0}


def auto_lyapunov_of(path, **overrides):
    products = run(path, through="structure")
    return analyse(products, AnalysisRequest(overrides=overrides,
                                             auto_lyapunov=True)).auto_lyapunov


def test_chen_auto_lyapunov_solves_the_design_equation():
    auto = auto_lyapunov_of(CHEN, gamma=0)
    A = np.array([[0.0, 1.0], [-4.0, -2.0]])  # x1' = x2, x2' = -(k1 x1 + k2 x2)/m
    np.testing.assert_allclose(A.T @ auto.P + auto.P @ A, -auto.Q, atol=1e-12)
    assert np.linalg.eigvalsh(auto.Q).min() > 0
    largest_a = np.linalg.eigvals(np.linalg.solve(auto.P, auto.Q)).real.min()  # Q >= a P
    assert auto.decay_rate == pytest.approx(largest_a, rel=1e-9)


def test_auto_lyapunov_decay_rate_of_uncoupled_modes_is_twice_the_slowest(write_model):
    """x' = -x, y' = -3 y: with Q = I, P = diag(1/2, 1/6), so V = x^2/2 + y^2/6 and
    dV/dt = -(x^2 + y^2) <= -2 V; the y mode alone would allow 6."""
    path = write_model("""
        model: TwoRates
        states: {x: {start: 1}, y: {start: 1}}
        equations:
          - der(x) = -x
          - der(y) = -3*y
        """)
    auto = auto_lyapunov_of(path)
    np.testing.assert_allclose(auto.P, np.diag([1 / 2, 1 / 6]), rtol=1e-12)
    np.testing.assert_allclose(auto.Q, np.eye(2), rtol=1e-12)
    assert auto.decay_rate == pytest.approx(2.0, rel=1e-12)


def test_sampled_certificate_says_so(capsys):
    assert main(["analyze", str(EXAMPLES / "analysis" / "damped_pendulum.yaml"), "--lyapunov"]) == 0
    out = capsys.readouterr().out
    assert "SAMPLED, NOT PROVEN" in out and "holds" in out


def test_V_not_positive_definite_is_refused(write_model, capsys):
    path = write_model("""
        model: Saddle
        parameters: {c: 1}
        states: {x: {start: 1}, y: {start: 0}}
        equations:
          - der(x) = -c*x
          - der(y) = -c*y
        lyapunov:
          coordinates: {ex: x, ey: y}
          V: ex^2 - ey^2
        """)
    assert main(["analyze", str(path), "--lyapunov"]) == 2
    err = capsys.readouterr().err
    assert f"{path}:9:6: error: V is not positive definite" in err


def test_lyapunov_section_scope_errors(write_model, capsys):
    path = write_model("""
        model: Bad
        states: {x: {start: 1}}
        equations:
          - der(x) = -x
        lyapunov:
          coordinates: {e: x - xx}
          V: e^2
        """)
    assert main(["analyze", str(path)]) == 2
    assert f"{path}:6:20: error: unknown name 'xx' in e" in capsys.readouterr().err
