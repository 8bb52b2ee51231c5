"""Dynamic state selection (structure/state_selection.py): the Cartesian pendulum's two
choices of states in one residual system, switched by an event on the pivots."""
from __future__ import annotations

import sympy

from dynco.compiler.pipeline import run
from dynco.dsl.expr import symbol
from tests.unit.structure.test_index_reduction import PENDULUM

X, Y, VX, VY = (symbol(n) for n in ("x", "y", "vx", "vy"))


def _slots(s: int) -> dict[sympy.Symbol, sympy.Symbol]:
    """The variables each slot holds with the selection at s (1: x and vx are states)."""
    names = {"x_or_y": "x", "y_or_x": "y", "vx_or_vy": "vx", "vy_or_vx": "vy"}
    if not s:
        names = {slot: {"x": "y", "y": "x", "vx": "vy", "vy": "vx"}[n] for slot, n in names.items()}
    slots = {symbol(slot): symbol(name) for slot, name in names.items()}
    slots.update({symbol(f"der({slot})"): symbol(f"der({name})") for slot, name in names.items()})
    return slots


def _written(s: int) -> set[sympy.Expr]:
    """The pendulum's reduced equations as a set, each up to its sign."""
    g, m, L = symbol("g"), symbol("m"), symbol("L")
    dx, dy, dvx, dvy = (symbol(f"der({n})") for n in ("x", "y", "vx", "vy"))
    ddx, ddy, tension = symbol("der(der(x))"), symbol("der(der(y))"), symbol("tension")
    equations = {dx - VX, dy - VY, m * dvx + tension * X, m * dvy + tension * Y + m * g,
                 X**2 + Y**2 - L**2, 2 * X * dx + 2 * Y * dy, ddx - dvx, ddy - dvy,
                 2 * ddx * X + 2 * ddy * Y + 2 * dx**2 + 2 * dy**2}
    return {sympy.expand(e) for e in equations}


def test_both_choices_share_one_residual_system(write_model):
    system = run(write_model(PENDULUM), through="structure").system
    dae = system.implicit
    selection = system.discrete_variables[-1]
    assert selection.name == "x_vx_states" and selection.start == 1
    s = symbol(selection.name)
    for value in (1, 0):
        residuals = {sympy.expand(r.xreplace({s: value}).xreplace(_slots(value)))
                     for r in dae.residuals}
        assert {r if r in _written(value) else -r for r in residuals} == _written(value)
        # the recorded states read the slots the selection puts them in
        for name in ("x", "y", "vx", "vy"):
            held = sympy.expand(dae.definitions[symbol(name)].xreplace({s: value}))
            assert _slots(value)[held] == symbol(name)


def test_the_switch_fires_when_the_pivot_falls_below_half_the_other(write_model):
    system = run(write_model(PENDULUM), through="structure").system
    event = system.events[-1]
    s = symbol("x_vx_states")
    assert event.direction == -1 and event.time is None and not event.stop
    at = {symbol("x_or_y"): 0.9, symbol("y_or_x"): -0.44}
    # x, vx states (s = 1): the pivot is 2y; switch once |y| < |x|/2
    assert float(event.indicator.xreplace({**at, s: 1})) < 0
    assert float(event.indicator.xreplace({symbol("y_or_x"): -0.46, symbol("x_or_y"): 0.9,
                                           s: 1})) > 0
    # after the swap (y, vy states, x in y_or_x): no switch back until |x| < |y|/2
    assert float(event.indicator.xreplace({symbol("x_or_y"): -0.44, symbol("y_or_x"): 0.9,
                                           s: 0})) > 0
    targets = dict(event.assignments)
    assert targets["x_or_y"] == symbol("y_or_x") and targets["y_or_x"] == symbol("x_or_y")
    assert targets["vx_or_vy"] == symbol("vy_or_vx") and targets["x_vx_states"] == 1 - s


def test_an_event_setting_a_candidate_keeps_the_static_choice(write_model):
    text = PENDULUM.replace("experiment:", "events:\n  - when: x < -0.9\n    set: {vx: 0}\n"
                            "experiment:")
    dae = run(write_model(text), through="structure").system.implicit
    assert [u.name for u in dae.unknowns[:2]] == ["x", "vx"]

