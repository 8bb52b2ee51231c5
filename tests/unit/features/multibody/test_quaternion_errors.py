"""Bad quaternion input: a located error with a hint, exit status 2 from the CLI; among
them a quaternion used without its normalisation (a start off the unit sphere, or a
component given a speed of its own, whose rate would not keep |e| = 1)."""
from __future__ import annotations

import pytest

from dynco.compiler.cli import main
from dynco.dsl import Model
from dynco.dsl.source import DyncoError
from tests.conftest import assert_check_fails_at

TOP = """
model: QuaternionTop
parameters:
  a: {value: 0.3, unit: rad}
multibody:
  gravity: [0, 0, -9.81]
  coordinates:
    e0: {start: cos(a/2)}
    e1: {start: sin(a/2)}
    e2: {start: 0}
    e3: {start: 0}
  speeds:
    wx: {frame: top, angular_velocity: x}
    wy: {frame: top, angular_velocity: y}
    wz: {frame: top, angular_velocity: z, start: 20}
  frames:
    top: {rotate: [quaternion: [e0, e1, e2, e3]]}
  bodies:
    top: {mass: 2, cg: [0, 0, 0.5], inertia: [0.4, 0.4, 0.1]}
"""

# (case, text, the line the error must point at, fragment of the message)
CASES = [
    ("start not of unit length", TOP.replace("e1: {start: sin(a/2)}", "e1: {start: 0.3}"),
     "    top: {rotate: [quaternion", "without its normalisation"),
    ("a component with a speed of its own",
     TOP.replace("    wx: {frame: top", "    u1: {rate_of: e1}\n    wx: {frame: top"),
     "    u1: {rate_of: e1}", "would not keep the quaternion's normalisation"),
    ("a component that is not a coordinate",
     TOP.replace("[e0, e1, e2, e3]", "[e0, e1, e2, a]"),
     "    top: {rotate: [quaternion", "a, which is not a coordinate"),
    ("a component that is an expression",
     TOP.replace("[e0, e1, e2, e3]", "[e0, e1, e2, 2*e3]"),
     "    top: {rotate: [quaternion", "which is not a coordinate"),
    ("a component twice", TOP.replace("[e0, e1, e2, e3]", "[e0, e1, e2, e2]"),
     "    top: {rotate: [quaternion", "coordinate e2 is in the quaternion of frame top"),
    ("a quaternion and other steps",
     TOP.replace("[quaternion: [e0, e1, e2, e3]]", "[z: 0.1, quaternion: [e0, e1, e2, e3]]"),
     "    top: {rotate: [z: 0.1", "a quaternion and other rotation steps"),
    ("an angular speed missing", TOP.replace("    wy: {frame: top, angular_velocity: y}\n", ""),
     "    top: {rotate: [quaternion", "no angular speed about y"),
    ("three components", TOP.replace("[e0, e1, e2, e3]", "[e0, e1, e2]"),
     "    top: {rotate: [quaternion", "four coordinates"),
    ("a component with a unit", TOP.replace("e2: {start: 0}", "e2: {start: 0, unit: m}"),
     "    top: {rotate: [quaternion", "unit mismatch in a quaternion component"),
]


@pytest.mark.parametrize("case,text,line_text,fragment", CASES, ids=[c[0] for c in CASES])
def test_bad_quaternion_is_located(case, text, line_text, fragment, write_model, capsys):
    assert_check_fails_at(write_model(text), line_text, fragment, capsys)


def test_good_quaternion_top_checks(write_model, capsys):
    assert main(["check", str(write_model(TOP))]) == 0


def test_python_quaternion_needs_four_coordinates():
    mb = Model("Q").multibody()
    e = [mb.coordinate(f"e{i}", start=1 if i == 0 else 0) for i in range(3)]
    with pytest.raises(DyncoError, match="four coordinates"):
        mb.frame("top", rotate=[("quaternion", e)])
