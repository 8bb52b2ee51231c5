"""Units inside `multibody:` are checked like the rest of a model (masses, lengths,
inertias, loads, gravity, speeds and measures), and a component's coordinates and speeds
take start overrides."""
from __future__ import annotations

import pytest

from dynco.compiler.cli import main
from dynco.compiler.pipeline import run
from tests.conftest import assert_check_fails_located

PENDULUM = """
model: Pendulum
parameters:
  m: {value: 1.5, unit: kg}
  l: {value: 0.5, unit: m}
  g: {value: 9.81, unit: m/s^2}
  c: {value: 0.2, unit: N*m*s/rad}
multibody:
  gravity: [0, -g, 0]
  coordinates: {q: {start: 0.1, unit: rad}}
  speeds: {u: {rate_of: q, unit: rad/s}}
  frames: {link: {rotate: [z: q]}}
  bodies: {link: {mass: m, cg: [l, 0, 0], inertia: [0.01, 0.01, 0.01]}}
  forces:
    - {body: link, torque: [0, 0, -c*u]}
  measures:
    tip_y: {frame: link, position: y, point: [2*l, 0, 0], unit: m}
"""


def test_a_consistent_pendulum_checks(write_model, capsys):
    assert main(["check", str(write_model(PENDULUM))]) == 0, capsys.readouterr().err


@pytest.mark.parametrize("old, new, line, fragment", [
    ("m: {value: 1.5, unit: kg}", "m: {value: 1.5, unit: m}", 12,
     "unit mismatch in the mass of body link (kg): `m` is m"),
    ("cg: [l, 0, 0]", "cg: [m, 0, 0]", 12, "the cg of body link (m): `m` is kg"),
    ("gravity: [0, -g, 0]", "gravity: [0, -l, 0]", 8, "gravity (m/s^2)"),
    ("torque: [0, 0, -c*u]", "torque: [0, 0, -c]", 14, "the torque on link (N*m)"),
    ("rotate: [z: q]", "rotate: [z: l]", 11, "a rotation angle of frame link (rad)"),
    ("u: {rate_of: q, unit: rad/s}", "u: {rate_of: q, unit: m/s}", 10,
     "speed u = der(q)"),
    ("position: y, point: [2*l, 0, 0], unit: m}", "position: y, point: [2*l, 0, 0], unit: s}",
     16, "measure tip_y (m)"),
])
def test_a_wrong_unit_in_the_multibody_section_is_located(write_model, capsys, old, new,
                                                          line, fragment):
    assert old in PENDULUM
    path = write_model(PENDULUM.replace(old, new))
    assert_check_fails_located(path, line, fragment, capsys)


def test_a_component_coordinate_takes_a_start_override(write_model):
    write_model(PENDULUM, "pendulum.yaml")
    top = write_model("""
        model: Top
        components:
          p: {model: pendulum.yaml, start: {q: 0.7, u: -0.2}}
        """)
    states = run(top, through="structure").flat.states
    assert float(states["p.q"].start) == 0.7 and float(states["p.u"].start) == -0.2


def test_a_start_override_of_a_measure_is_refused(write_model, capsys):
    write_model(PENDULUM, "pendulum.yaml")
    top = write_model("""
        model: Top
        components:
          p: {model: pendulum.yaml, start: {tip_y: 0.7}}
        """)
    assert_check_fails_located(top, 3, "has no state 'tip_y'", capsys)
