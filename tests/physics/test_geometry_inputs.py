"""Frame geometry from inputs and variables: a pendulum whose arm telescopes, its length
an input of the component driven from outside, against scipy on
(m L^2 + I) th'' + 2 m L L' th' + m g L sin(th) = 0 with L(t) in closed form."""
from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp

from dynco.compiler import simulate
from tests.conftest import assert_check_fails_at

M, I, G, L0, A, NU, TH0 = 1.2, 0.01, 9.81, 1.0, 0.3, 2.5, 0.6

PENDULUM = """
model: TelescopingPendulum
parameters:
  m: {value: 1.2, unit: kg}
  I: {value: 0.01, unit: kg*m^2}
  g: {value: 9.81, unit: m/s^2}
  L0: {value: 1.0, unit: m}
  a: {value: 0.3, unit: m}
  nu: {value: 2.5, unit: rad/s}
inputs:
  L: {unit: m, doc: "the arm's length, set from outside"}
multibody:
  gravity: [0, -g, 0]
  coordinates: {th: {start: 0.6, unit: rad}}
  speeds: {w: {rate_of: th, unit: rad/s}}
  frames:
    arm: {rotate: [z: th]}
    bob: {parent: arm, translate: [0, -L, 0]}
  bodies:
    bob: {mass: m, inertia: [I, I, I]}
"""
DRIVEN = """
model: DrivenTelescope
parameters:
  L0: {value: 1.0, unit: m}
  a: {value: 0.3, unit: m}
  nu: {value: 2.5, unit: rad/s}
variables:
  L_cmd: {expr: L0 + a*sin(nu*time), unit: m}
components:
  pend: {model: pendulum.yaml}
connect:
  - L_cmd -> pend.L
experiment: {stop_time: 8, rtol: 1e-10, atol: 1e-12, output_interval: 0.01}
"""


def telescoping_reference(times: np.ndarray) -> np.ndarray:
    def rhs(t, y):
        length, rate = L0 + A * np.sin(NU * t), A * NU * np.cos(NU * t)
        th, w = y
        return [w, -(2 * M * length * rate * w + M * G * length * np.sin(th))
                / (M * length**2 + I)]
    return solve_ivp(rhs, (0, times[-1]), [TH0, 0.0], method="DOP853", t_eval=times,
                     rtol=1e-12, atol=1e-13).y[0]


def test_arm_length_from_an_input_driven_from_outside(write_model):
    write_model(PENDULUM, "pendulum.yaml")
    res = simulate(write_model(DRIVEN, "driven.yaml"))
    np.testing.assert_allclose(res["pend.th"], telescoping_reference(res.time), rtol=0, atol=1e-7)


def test_arm_length_from_a_variable_of_time(write_model):
    text = PENDULUM.replace('inputs:\n  L: {unit: m, doc: "the arm\'s length, set from outside"}',
                            "variables:\n  L: {expr: L0 + a*sin(nu*time), unit: m}")
    text += "experiment: {stop_time: 8, rtol: 1e-10, atol: 1e-12, output_interval: 0.01}\n"
    res = simulate(write_model(text))
    np.testing.assert_allclose(res.th, telescoping_reference(res.time), rtol=0, atol=1e-7)


def test_held_input_is_a_fixed_length(write_model):
    """Unconnected, the input holds its value: the plain pendulum of that length."""
    text = PENDULUM.replace("L: {unit: m,", "L: {value: 0.8, unit: m,")
    text += "experiment: {stop_time: 4, rtol: 1e-10, atol: 1e-12, output_interval: 0.01}\n"
    res = simulate(write_model(text))
    reference = solve_ivp(lambda t, y: [y[1], -M * G * 0.8 * np.sin(y[0]) / (M * 0.64 + I)],
                          (0, 4), [TH0, 0.0], method="DOP853", t_eval=res.time, rtol=1e-12,
                          atol=1e-13).y[0]
    np.testing.assert_allclose(res.th, reference, rtol=0, atol=1e-7)


SOLVED = PENDULUM.replace(
    'inputs:\n  L: {unit: m, doc: "the arm\'s length, set from outside"}',
    "variables:\n  L: {unit: m}\nequations:\n  - L^3 = L0^3 + a^3*sin(nu*time)")
OF_SPEED = PENDULUM.replace(
    'inputs:\n  L: {unit: m, doc: "the arm\'s length, set from outside"}',
    "variables:\n  L: {expr: L0 + a*w/nu, unit: m}")


def test_geometry_of_a_solved_variable_is_located(write_model, capsys):
    assert_check_fails_at(write_model(SOLVED), "    bob: {parent: arm", "solved from an equation",
                          capsys)


def test_geometry_of_a_speed_dependent_variable_is_located(write_model, capsys):
    assert_check_fails_at(write_model(OF_SPEED), "    bob: {parent: arm", "depends on w", capsys)


def test_geometry_input_in_the_wrong_unit_is_located(write_model, capsys):
    text = PENDULUM.replace("L: {unit: m,", "L: {value: 0.8, unit: s,")
    assert_check_fails_at(write_model(text), "    bob: {parent: arm", "unit mismatch", capsys)
