"""Closed loops against an independent reference: the four-bar linkage and the
slider-crank of examples/linkages/, simulated by dynco (position constraints, dependent
coordinates and speeds), against Lagrange's equation in the one independent coordinate,
derived here with sympy from the loop geometry and integrated with scipy."""
from __future__ import annotations

import numpy as np
import scipy.integrate
import scipy.optimize
import sympy

from dynco.compiler import simulate
from tests.conftest import EXAMPLES

q1, q2, q3, t1 = sympy.symbols("q1 q2 q3 t1")


def reduced_lagrange(bodies, closure, dependent, gravity, torque=lambda q, u, d: 0.0):
    """The right-hand side (q1, u1)' of m(q1) u1' + m'(q1) u1^2 / 2 + V'(q1) = Q.

    `bodies`: (mass, inertia, cg x, cg y, angle) in q1 and the dependent coordinates;
    `closure`: the loop equations; the dependent coordinates' rates follow from
    d closure / dt = 0: dq_d/dq1 = -J_d^-1 J_1.
    """
    coords = [q1, *dependent]
    jd = sympy.Matrix(closure).jacobian(dependent)
    slope = -jd.inv() * sympy.Matrix(closure).diff(q1)

    def total(e):
        return sympy.diff(e, q1) + sum(sympy.diff(e, d) * s for d, s in zip(dependent, slope))
    mass = sum(m * (total(x) ** 2 + total(y) ** 2) + i * total(a) ** 2 for m, i, x, y, a in bodies)
    potential = sum(m * gravity * y for m, _, _, y, _ in bodies)
    f_mass, f_dmass, f_dpot = (sympy.lambdify(coords, e) for e in
                               (mass, total(mass), total(potential)))
    f_closure = sympy.lambdify(coords, closure)
    guess = {"x": None}

    def solve(q):
        guess["x"] = scipy.optimize.fsolve(lambda d: f_closure(q, *d), guess["x"], xtol=1e-13)
        return guess["x"]

    def rhs(_t, y):
        q, u = y
        d = solve(q)
        return [u, (torque(q, u, d) - f_dmass(q, *d) * u ** 2 / 2 - f_dpot(q, *d))
                / f_mass(q, *d)]
    return rhs, guess


def integrate(rhs, guess, start, dependent_guess, times):
    guess["x"] = np.array(dependent_guess)
    return scipy.integrate.solve_ivp(rhs, (times[0], times[-1]), start, t_eval=times,
                                     rtol=1e-11, atol=1e-12).y


def test_four_bar_matches_reduced_lagrange():
    l1, l2, l3, d, m1, m2, m3, g = 0.4, 1.0, 0.8, 1.0, 1.0, 2.0, 1.5, 9.81
    bodies = [(m1, m1 * l1 ** 2 / 12, l1 / 2 * sympy.cos(q1), l1 / 2 * sympy.sin(q1), q1),
              (m2, m2 * l2 ** 2 / 12, l1 * sympy.cos(q1) + l2 / 2 * sympy.cos(q1 + q2),
               l1 * sympy.sin(q1) + l2 / 2 * sympy.sin(q1 + q2), q1 + q2),
              (m3, m3 * l3 ** 2 / 12, d + l3 / 2 * sympy.cos(q3), l3 / 2 * sympy.sin(q3), q3)]
    closure = [l1 * sympy.cos(q1) + l2 * sympy.cos(q1 + q2) - d - l3 * sympy.cos(q3),
               l1 * sympy.sin(q1) + l2 * sympy.sin(q1 + q2) - l3 * sympy.sin(q3)]
    rhs, guess = reduced_lagrange(bodies, closure, [q2, q3], g)
    res = simulate(EXAMPLES / "linkages" / "four_bar.yaml", rtol=1e-10, atol=1e-12)
    reference = integrate(rhs, guess, [1.0, 0.5], [-0.5, 1.5], res.time)
    assert np.abs(res.q1 - reference[0]).max() < 1e-6
    assert np.abs(res.u1 - reference[1]).max() < 1e-5
    assert np.ptp(res.q1) > 1.0  # it does swing through
    closure_x = l1 * np.cos(res.q1) + l2 * np.cos(res.q1 + res.q2) - d - l3 * np.cos(res.q3)
    assert np.abs(closure_x).max() < 1e-9  # no drift: solved at every step


def test_slider_crank_matches_reduced_lagrange():
    r, l, m1, m2, m3, g, torque, c = 0.1, 0.35, 0.5, 0.8, 1.2, 9.81, 0.8, 2.0
    s = q3
    bodies = [(m1, m1 * r ** 2 / 12, r / 2 * sympy.cos(q1), r / 2 * sympy.sin(q1), q1),
              (m2, m2 * l ** 2 / 12, r * sympy.cos(q1) + l / 2 * sympy.cos(q1 + q2),
               r * sympy.sin(q1) + l / 2 * sympy.sin(q1 + q2), q1 + q2),
              (m3, 1e-3, s, sympy.Integer(0), sympy.Integer(0))]
    closure = [r * sympy.cos(q1) + l * sympy.cos(q1 + q2) - s,
               r * sympy.sin(q1) + l * sympy.sin(q1 + q2)]
    # the slider's friction -c s' does virtual work -c s' ds/dq1 on q1
    ds = sympy.lambdify([q1, q2, q3], (-sympy.Matrix(closure).jacobian([q2, s]).inv()
                                       * sympy.Matrix(closure).diff(q1))[1])
    rhs, guess = reduced_lagrange(
        bodies, closure, [q2, s], g,
        lambda q, u, dep: torque - c * ds(q, *dep) ** 2 * u)
    res = simulate(EXAMPLES / "linkages" / "slider_crank.yaml", rtol=1e-10, atol=1e-12)
    reference = integrate(rhs, guess, [0.3, 2.0], [-0.38, 0.43], res.time)
    assert np.abs(res.q1 - reference[0]).max() < 1e-7 * np.ptp(reference[0])
    assert np.abs(res.u1 - reference[1]).max() < 1e-6 * np.ptp(reference[1])
    assert res.q1[-1] > 2 * np.pi  # full turns, through both dead centres
    assert np.abs(res.s - (r * np.cos(res.q1) + l * np.cos(res.q1 + res.q2))).max() < 1e-9


def test_disc_rolls_down_a_slope_at_two_thirds_of_g_sin_slope():
    res = simulate(EXAMPLES / "linkages" / "rolling_disc.yaml", rtol=1e-10, atol=1e-12)
    reference = 9.81 * np.sin(0.2) * res.time ** 2 / 3  # a = g sin / (1 + I / (m R^2))
    assert np.abs(res.x - reference).max() < 1e-8 * reference.max()
    assert np.abs(res.uspin * 0.3 - res.ux).max() < 1e-9  # rolls, no slip


LEANING_DISC_MEASURES = """
  measures:
    vx: {frame: disc, velocity: x}
    vy: {frame: disc, velocity: y}
    vz: {frame: disc, velocity: z}
    wx: {frame: disc, angular_velocity: x, in: disc}
    wy: {frame: disc, angular_velocity: y, in: disc}
    wz: {frame: disc, angular_velocity: z, in: disc}
    h: {frame: disc, position: z}
  constraints:"""


def test_leaning_rolling_disc_conserves_energy(write_model):
    text = (EXAMPLES / "linkages" / "rolling_disc.yaml").read_text()
    text = text.replace("slope: {value: 0.2", "slope: {value: 0.0").replace(
        "    phi: {unit: rad}", "    phi: {unit: rad, start: 0.3}").replace(
        "    uspin: {rate_of: spin}", "    uspin: {rate_of: spin, start: 12}").replace(
        "    upsi: {rate_of: psi}", "    upsi: {rate_of: psi, start: 1}").replace(
        "\n  constraints:", LEANING_DISC_MEASURES)
    res = simulate(write_model(text), stop_time=3.0, rtol=1e-10, atol=1e-12)
    m, radius, g = 2.0, 0.3, 9.81
    inertia = np.array([m * radius ** 2 / 4, m * radius ** 2 / 2, m * radius ** 2 / 4])
    energy = (0.5 * m * (res.vx ** 2 + res.vy ** 2 + res.vz ** 2)
              + 0.5 * (inertia[0] * res.wx ** 2 + inertia[1] * res.wy ** 2
                       + inertia[2] * res.wz ** 2) + m * g * res.h)
    assert np.ptp(res.phi) > 0.01  # it wobbles
    assert np.ptp(energy) < 1e-7 * np.abs(energy).max()
    assert np.abs(res.h - radius * np.cos(res.phi)).max() < 1e-12  # touching the ground
