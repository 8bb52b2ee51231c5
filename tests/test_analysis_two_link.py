"""Dawson-Qu-Bridges on the two-link flexible-joint arm (S1, eqs 45-53, n = 2).

dynco's dV/dt is too large for its exact identity, so the certificate is sampled. These
tests check dynco's symbolic dV/dt against the hand-derived matrix of eqs 50-53 for two
joints, the gain conditions from that matrix, the hand-written derivatives of the
controller against sympy, the arm against Lagrange's equations, and the tracking.
"""
from __future__ import annotations

import numpy as np
import pytest
import sympy

from dynco.compiler import simulate
from dynco.compiler.analysis import AnalysisRequest, analyse
from dynco.compiler.analysis.conditions import (definiteness_conditions, diagonal_dominance,
                                                sign_assumptions)
from dynco.compiler.analysis.quadratic_form import quadratic_form_matrix
from dynco.compiler.analysis.system import closed_loop
from dynco.compiler.cli import main
from dynco.compiler.pipeline import run
from dynco.dsl.expr import TIME, symbol
from tests.conftest import MODELS

ROBOTS = MODELS / "robots"
TWO_LINK = ROBOTS / "dqb_two_link.yaml"
ARM = ROBOTS / "flexible_joint_arm_2.yaml"
M1, L1, M2, L2, G = 1.0, 0.5, 0.6, 0.4, 9.81
K1, K2 = 100.0, 50.0
FRICTION = 0.05
GAINS = dict(ka=5.0, kb=5.0, kc=5.0)


def names(*text):
    return [symbol(t) for t in text]


@pytest.fixture(scope="module")
def report():
    products = run(TWO_LINK, through="structure")
    return analyse(products, AnalysisRequest(linearise=False, certificate=True))


def eq53_block_matrix():
    """-dV/dt = x^T N x on x = (e, r, eta1, eta2), from eqs 25, 28-34 with K diagonal:
    N = [[ka Kbar, -Kbar/2, 0], [-Kbar/2, kb I, -I/2], [0, -I/2, kc I]], Kbar = K/k2.
    Eq 53's Q is its bound with lambda_min(Kbar) = L1 and lambda_max(Kbar) = L2 = 1."""
    ka, kb, kc, k1s, k2s = names("ka", "kb", "kc", "K1", "K2")
    kbar = sympy.diag(1, k2s / k1s)  # k2 = K1, the stiffer joint
    eye, zero = sympy.eye(2), sympy.zeros(2, 2)
    active = sympy.BlockMatrix([[ka * kbar, -kbar / 2, zero],
                                [-kbar / 2, kb * eye, -eye / 2],
                                [zero, -eye / 2, kc * eye]]).as_explicit()
    return sympy.diag(sympy.zeros(2, 2), active)


def random_states(loop, count, seed=1):
    rng = np.random.default_rng(seed)
    return rng.uniform(-1, 1, size=(count, len(loop.states))), rng.uniform(0, 10, size=count)


def evaluate(loop, expr, states, times, overrides=None):
    numbers = {**loop.values, **(overrides or {})}
    numeric = expr.xreplace({s: sympy.Float(v, 17) for s, v in numbers.items()})
    function = sympy.lambdify([*loop.states, TIME], numeric, "numpy")
    return np.array([function(*x, t) for x, t in zip(states, times)], dtype=float)


def derivative(loop, expr):
    return sum(sympy.diff(expr, x) * f for x, f in zip(loop.states, loop.rhs)) \
        + sympy.diff(expr, TIME)


def test_sampled_because_too_large_and_holds(report, capsys):
    cert = report.certificate
    assert not cert.proven and cert.sampled.too_large > 10000
    assert cert.valid and cert.sampled.min_v > 0
    assert main(["analyze", str(TWO_LINK), "--lyapunov"]) == 0
    assert "too large for the exact identity" in capsys.readouterr().out


@pytest.mark.parametrize("gains", [GAINS, dict(ka=0.7, kb=0.3, kc=0.04)])
def test_dV_is_minus_x_N_x_of_eq_53(report, gains):
    loop, cert = report.loop, report.certificate
    coordinates = sympy.Matrix([loop.in_free_parameters(c.expr)
                                for c in loop.model.lyapunov.coordinates.values()])
    form = -(coordinates.T * eq53_block_matrix() * coordinates)[0, 0]
    states, times = random_states(loop, 40)
    overrides = {symbol(k): v for k, v in gains.items()}
    derived = evaluate(loop, cert.dV, states, times, overrides)
    expected = evaluate(loop, form, states, times, overrides)
    np.testing.assert_allclose(derived, expected, rtol=1e-8)


def decrease_conditions(**gains):
    values = dict(zip(names("ka", "kb", "kc", "K1", "K2"), (*GAINS.values(), K1, K2)))
    values.update({symbol(k): v for k, v in gains.items()})
    N = eq53_block_matrix()[2:, 2:]
    conditions = definiteness_conditions(N, "N", sign_assumptions(values))
    numbers = {s: sympy.Float(v) for s, v in values.items()}
    return [bool((c.lhs - c.rhs).xreplace(numbers) > 0) for c in conditions]


def test_gain_conditions_hold_and_fail_below_the_bound():
    assert all(decrease_conditions())
    # joint 1 (Kbar = 1) binds: det Q_1 > 0 <=> kc (4 ka kb - 1) > ka, kc > 5/99
    bound = GAINS["ka"] / (4 * GAINS["ka"] * GAINS["kb"] - 1)
    assert not all(decrease_conditions(kc=0.99 * bound))
    assert all(decrease_conditions(kc=1.01 * bound))


def test_eq_45_is_gershgorin_of_eq_53():
    ka, kb, kc, l1 = names("ka", "kb", "kc", "L1")
    q53 = sympy.Matrix([[ka * l1, -sympy.Rational(1, 2), 0],
                        [-sympy.Rational(1, 2), kb, -sympy.Rational(1, 2)],
                        [0, -sympy.Rational(1, 2), kc]])
    signs = sign_assumptions({ka: 5, kb: 5, kc: 5, l1: K2 / K1})
    rows = {(str(c.lhs), str(c.rhs)) for c in diagonal_dominance(q53, "Q", signs)}
    assert rows == {("L1*ka", "1/2"), ("kb", "1"), ("kc", "1/2")}  # ka > k2/(2 k1) = 1


def test_V_positivity_minors_depend_on_the_elbow(report):
    cert = report.certificate
    rho = names(*cert.coordinates)
    W = quadratic_form_matrix(cert.V, rho)
    assert W is not None and W.has(sympy.cos(symbol("arm.q2")))
    a1 = M1 * L1**2 / 3 + M2 * (L1**2 + L2**2 / 3)
    a2, a3 = M2 * L2**2 / 3, M2 * L1 * L2 / 2
    elbow = np.linspace(-np.pi, np.pi, 721)
    det = sympy.lambdify(symbol("arm.q2"), report.loop.numeric(W[2:4, 2:4].det()) * (2 * K1)**2)
    # det M = a1 a2 - a2^2 - a3^2 cos(q2)^2, smallest with the arm stretched out
    assert np.min(det(elbow)) == pytest.approx(a1 * a2 - a2**2 - a3**2, rel=1e-9)


@pytest.mark.parametrize("value, claimed", [
    ("ctrl.uL_1", "ctrl.uLd_1"), ("ctrl.uL_2", "ctrl.uLd_2"),
    ("ctrl.uLd_1", "ctrl.uLdd_1"), ("ctrl.uLd_2", "ctrl.uLdd_2"),
    ("arm.w1", "ctrl.acc_1"), ("ctrl.acc_2", "ctrl.jerk_2")])
def test_written_out_derivatives_match_sympy(report, value, claimed):
    loop = report.loop
    states, times = random_states(loop, 20, seed=2)
    exact = derivative(loop, loop.in_free_parameters(symbol(value)))
    written = loop.in_free_parameters(symbol(claimed))
    np.testing.assert_allclose(evaluate(loop, written, states, times),
                               evaluate(loop, exact, states, times), rtol=1e-9, atol=1e-9)


def test_arm_is_lagranges_equations_of_two_rods():
    loop = closed_loop(run(ARM, through="structure"))
    q1, w1, q2, w2, qm1, qm2 = names("q1", "w1", "q2", "w2", "qm1", "qm2")
    t = sympy.Symbol("t")
    th1, th2 = sympy.Function("th1")(t), sympy.Function("th2")(t)
    centres = [(L1 / 2 * sympy.sin(th1), -L1 / 2 * sympy.cos(th1)),
               (L1 * sympy.sin(th1) + L2 / 2 * sympy.sin(th1 + th2),
                -L1 * sympy.cos(th1) - L2 / 2 * sympy.cos(th1 + th2))]
    masses, inertias = (M1, M2), (M1 * L1**2 / 12, M2 * L2**2 / 12)
    rates = (th1.diff(t), th1.diff(t) + th2.diff(t))
    kinetic = sum(m * (x.diff(t)**2 + y.diff(t)**2) / 2 + i * w**2 / 2
                  for m, i, w, (x, y) in zip(masses, inertias, rates, centres))
    potential = sum(m * G * y for m, (_, y) in zip(masses, centres))
    lagrangian = kinetic - potential
    torques = (K1 * (qm1 - q1) - FRICTION * w1, K2 * (qm2 - q2) - FRICTION * w2)
    plain = {th1.diff(t, 2): sympy.Symbol("A1"), th2.diff(t, 2): sympy.Symbol("A2"),
             th1.diff(t): w1, th2.diff(t): w2, th1: q1, th2: q2}
    equations = [(lagrangian.diff(th.diff(t)).diff(t) - lagrangian.diff(th)).subs(plain) - tau
                 for th, tau in zip((th1, th2), torques)]
    accelerations = sympy.symbols("A1 A2")
    matrix, rhs = sympy.linear_eq_to_matrix(equations, accelerations)
    solved = dict(zip(accelerations, matrix.LUsolve(rhs)))
    states, times = random_states(loop, 20, seed=3)
    for state, acc in (("w1", "A1"), ("w2", "A2")):
        model = loop.rhs[loop.states.index(symbol(state))]
        np.testing.assert_allclose(evaluate(loop, model, states, times),
                                   evaluate(loop, solved[sympy.Symbol(acc)], states, times),
                                   rtol=1e-9)


def test_two_link_tracks_its_reference():
    res = simulate(TWO_LINK, stop_time=10.0)
    error = np.maximum(np.abs(res.e1), np.abs(res.e2))
    assert error.max() > 5e-2  # starts at rest while qd' = (0.5, 1.2) rad/s
    # e' = -alpha e + r: once r and eta have died out e decays at alpha = 2 1/s, so a
    # 0.12 rad peak near 0.5 s is below 0.12 exp(-2 * 7.5) = 4e-8 rad after 8 s; the
    # tolerance leaves a factor 25 for the transient of r.
    assert error[res.time > 8.0].max() < 1e-6
    late = (res.time > 4.0) & (res.time < 8.0)
    rate = -np.polyfit(res.time[late], np.log(np.abs(res.e1[late]) + 1e-300), 1)[0]
    assert rate == pytest.approx(2.0, rel=0.05)
