"""Bad multibody input: a located error, exit status 2 from the CLI."""
from __future__ import annotations

import pytest

from dynco.compiler.cli import main
from tests.conftest import assert_check_fails_at

PENDULUM = """
model: Pendulum
parameters:
  m: {value: 1.0, unit: kg}
  l: {value: 0.5, unit: m}
  g: {value: 9.81, unit: m/s^2}
multibody:
  gravity: [0, -g, 0]
  coordinates: {q: 0.3}
  speeds:
    u: {rate_of: q}
  frames:
    arm: {rotate: [z: q]}
    hand: {parent: arm, translate: [l, 0, 0]}
  bodies:
    arm: {mass: m, cg: [l, 0, 0], inertia: [0.01, 0.01, 0.01]}
  forces:
    - {body: arm, torque: [0, 0, -0.1*u]}
"""

FLOATING = """
model: Floating
multibody:
  coordinates: {psi: 0, theta: 1.5707963267948966, phi: 0}
  speeds:
    wx: {frame: body, angular_velocity: x}
    wy: {frame: body, angular_velocity: y}
    wz: {frame: body, angular_velocity: z}
  frames:
    body: {rotate: [z: psi, y: theta, x: phi]}
  bodies:
    body: {mass: 1, inertia: [1, 2, 3]}
"""

# (case, text, the line the error must point at, fragment of the message)
CASES = [
    ("body on unknown frame", PENDULUM.replace("arm: {mass: m", "arm: {frame: elbow, mass: m"),
     "    arm: {frame: elbow", "unknown frame 'elbow'"),
    ("frame cycle", PENDULUM.replace("arm: {rotate: [z: q]}", "arm: {parent: hand, rotate: [z: q]}"),
     "    arm: {parent: hand", "frames form a cycle"),
    ("zero mass", PENDULUM.replace("value: 1.0, unit: kg", "value: 0, unit: kg"),
     "    arm: {mass: m", "has mass 0"),
    ("negative mass", PENDULUM.replace("mass: m,", "mass: -m,"), "    arm: {mass: -m",
     "has mass -1"),
    ("inertia not symmetric", PENDULUM.replace(
        "inertia: [0.01, 0.01, 0.01]", "inertia: [[0.01, 0.002, 0], [0, 0.01, 0], [0, 0, 0.01]]"),
     "    arm: {mass: m", "not symmetric"),
    ("inertia not positive definite", PENDULUM.replace(
        "inertia: [0.01, 0.01, 0.01]", "inertia: [0.01, -0.01, 0.01]"),
     "    arm: {mass: m", "not positive definite"),
    ("kinematics singular at the start", FLOATING, "    wx: {frame: body", "singular"),
    ("force on unknown body", PENDULUM.replace("{body: arm, torque", "{body: hand, torque"),
     "    - {body: hand", "unknown body 'hand'"),
    ("speed of unknown coordinate", PENDULUM.replace("rate_of: q}", "rate_of: qq}"),
     "    u: {rate_of: qq}", "not a coordinate"),
    ("geometry uses a speed", PENDULUM.replace("rotate: [z: q]", "rotate: [z: u]"),
     "    arm: {rotate: [z: u]}", "uses 'u'"),
    ("unknown name in a force", PENDULUM.replace("-0.1*u", "-0.1*w"),
     "    - {body: arm, torque", "unknown name 'w'"),
]


@pytest.mark.parametrize("case,text,line_text,fragment", CASES, ids=[c[0] for c in CASES])
def test_bad_multibody_input_is_located(case, text, line_text, fragment, write_model, capsys):
    assert_check_fails_at(write_model(text), line_text, fragment, capsys)


def test_good_pendulum_checks(write_model, capsys):
    assert main(["check", str(write_model(PENDULUM))]) == 0
