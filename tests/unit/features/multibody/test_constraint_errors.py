"""Bad constraints: a located error naming what is wrong, exit status 2, no traceback."""
from __future__ import annotations

import pytest

from dynco.compiler.cli import main
from tests.conftest import EXAMPLES, assert_check_fails_at

FOUR_BAR = (EXAMPLES / "linkages" / "four_bar.yaml").read_text()
DISC = (EXAMPLES / "linkages" / "rolling_disc.yaml").read_text()
LOOP_Y = '    loop_y: {position: "l1*sin(q1) + l2*sin(q1 + q2) - l3*sin(q3)"}'
SLED = """
model: Sled
multibody:
  coordinates: {x: 0, y: 0, th: 0}
  speeds:
    ux: {rate_of: x, start: 1}
    uy: {rate_of: y}
    w: {rate_of: th, start: 0.5}
  frames:
    sled: {translate: [x, y, 0], rotate: [z: th]}
  bodies:
    sled: {mass: 1, cg: [0, 0, 0], inertia: [1, 1, 1]}
  constraints:
    blade: {velocity: "-sin(th)*ux + cos(th)*uy"}
  dependent: [uy]
"""

# (case, text, the line the error must point at, fragment of the message)
CASES = [
    ("position constraint of a speed",
     FOUR_BAR.replace("- l3*sin(q3)\"", "- l3*sin(q3) + u1\""),
     "    loop_y:", "uses 'u1', which is not one of its coordinates"),
    ("position constraint of no coordinate",
     FOUR_BAR.replace(LOOP_Y, '    loop_y: {position: "l1 - d"}'),
     "    loop_y:", "is not a function of the coordinates"),
    ("velocity constraint of an unknown name", SLED.replace("cos(th)*uy", "cos(th)*uy - F"),
     "    blade:", "uses 'F'"),
    ("velocity constraint of no speed", SLED.replace('"-sin(th)*ux + cos(th)*uy"', '"sin(th)"'),
     "    blade:", "is not a function of the speeds"),
    ("velocity constraint not linear", SLED.replace("cos(th)*uy", "cos(th)*uy*ux"),
     "    blade:", "not linear in the speeds"),
    ("redundant position constraints", FOUR_BAR.replace(
        LOOP_Y, LOOP_Y + "\n" + LOOP_Y.replace("loop_y", "loop_y2")).replace(
        "dependent: [q2, q3, u2, u3]", "dependent: [q1, q2, q3, u1, u2, u3]"),
     "    loop_y:", "loop_y, loop_y2 are redundant"),
    ("inconsistent position constraints", FOUR_BAR.replace(
        LOOP_Y, LOOP_Y + "\n" + LOOP_Y.replace("loop_y", "loop_y2").replace('q3)"', 'q3) + 0.1"')
    ).replace("dependent: [q2, q3, u2, u3]", "dependent: [q1, q2, q3, u1, u2, u3]"),
     "    loop_y:", "loop_y, loop_y2 are inconsistent"),
    ("inconsistent velocity constraints", SLED.replace(
        "  dependent: [uy]", '    push: {velocity: "ux - 1"}\n    pull: {velocity: "ux - 2"}\n'
        "  dependent: [uy, ux, w]"), "    push:", "push, pull are inconsistent"),
    ("dependent speed not determined", SLED.replace("dependent: [uy]", "dependent: [ux]"),
     "  dependent:", "do not determine the dependent speeds ux"),
    ("too few dependent",
     FOUR_BAR.replace("dependent: [q2, q3, u2, u3]", "dependent: [q2, u2, u3]"),
     "  dependent:", "determine 2 coordinate(s) but `dependent:` lists 1"),
    ("no dependent", FOUR_BAR.replace("  dependent: [q2, q3, u2, u3]\n", ""),
     "    loop_x:", "no `dependent:`"),
    ("rolling on an unknown body", DISC.replace("rolling: disc", "rolling: wheel"),
     "    contact:", "unknown body 'wheel'"),
    ("rolling wheel off its frame's origin", DISC.replace(
        "disc: {mass: m, inertia", "disc: {mass: m, cg: [0, 0, R], inertia"),
     "    contact:", "has its cg off the origin of its frame disc"),
    ("rolling wheel above the ground",
     DISC.replace("translate: [0, 0, R]", "translate: [0, 0, 2*R]"),
     "    contact:", "above the ground at the start"),
]


@pytest.mark.parametrize("case,text,line_text,fragment", CASES, ids=[c[0] for c in CASES])
def test_bad_constraints_are_located(case, text, line_text, fragment, write_model, capsys):
    assert_check_fails_at(write_model(text), line_text, fragment, capsys)


@pytest.mark.parametrize("text", [FOUR_BAR, DISC, SLED], ids=["four_bar", "disc", "sled"])
def test_good_constraints_check(text, write_model, capsys):
    assert main(["check", str(write_model(text))]) == 0, capsys.readouterr().err
