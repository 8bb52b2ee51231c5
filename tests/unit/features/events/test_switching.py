"""Which switching functions get events (compiler/phases/derive/switching.py), without a C
compiler: moving switches frozen on flags with events on their indicators, a switch of
parameters and inputs alone and everything under noevent() left as written, a surface
linear in time one exact time event, the embedded target's derive untouched, and a DAE's
residuals frozen like the ODE's assignments."""
from __future__ import annotations

import sympy

from dynco.compiler.phases.derive import derive
from dynco.compiler.pipeline import run
from dynco.dsl import Model, der, noevent
from dynco.dsl.expr import symbol

MODEL = """
model: Switches
parameters:
  umax: {{value: 2}}
  T: {{value: 3}}
inputs:
  w: {{value: 1}}
states:
  x: {{start: 0}}
  y: {{start: 0}}
variables:
  held: {{expr: "min(w, umax)"}}
equations:
  - der(x) = {rate} + held
  - der(y) = min(time/3, 1) + min(time/T, 2)
"""


def _derived(write_model, rate: str):
    system = run(write_model(MODEL.format(rate=rate)), through="structure").system
    return derive(system, switching=True)


def test_a_moving_switch_is_frozen_on_a_flag_with_an_event_each_way(write_model):
    model = _derived(write_model, "abs(x - 1)")
    events = model.events.events
    state = [e for e in events if e.indicator.has(symbol("x"))]
    assert [e.direction for e in state] == [1, -1]
    assert {e.indicator for e in state} == {symbol("x") - 1}
    flag = state[0].assignments[0][0]
    assert [e.assignments for e in state] == [[(flag, 1)], [(flag, 0)]]
    rhs = dict(model.rhs.results)[0]
    assert not rhs.has(sympy.Abs) and rhs.has(symbol(flag))
    assert rhs.has(sympy.Min)  # min(w, umax) of an input and a parameter: no event


def test_a_surface_linear_in_time_is_one_exact_time_event(write_model):
    (timed,) = [e for e in _derived(write_model, "0").events.events if e.time is not None]
    assert timed.direction == 1 and timed.time == 3
    # a slope of unknown sign (a parameter's): both directions root-found
    assert sum(1 for e in _derived(write_model, "0").events.events if e.time is None) == 2


def test_noevent_keeps_the_switch_as_written(write_model):
    model = _derived(write_model, "noevent(abs(x - 1))")
    assert not any(e.indicator.has(symbol("x")) for e in model.events.events)
    assert dict(model.rhs.results)[0].has(sympy.Abs)


def test_the_embedded_target_derives_no_switches(write_model):
    system = run(write_model(MODEL.format(rate="abs(x - 1)")), through="structure").system
    assert derive(system).events is None


def test_python_dsl_noevent_is_the_files(write_model):
    m = Model("Switches")
    m.parameter("umax", 2)
    m.parameter("T", 3)
    m.input("w", value=1)
    x, y = m.state("x", start=0), m.state("y", start=0)
    held = m.variable("held", expr="min(w, umax)")
    m.equation(der(x), noevent(sympy.Abs(x - 1)) + held)
    m.equation("der(y) = min(time/3, 1) + min(time/T, 2)")
    built = derive(run(m, through="structure").system, switching=True)
    read = _derived(write_model, "noevent(abs(x - 1))")
    assert built.rhs.results == read.rhs.results
    assert [e.indicator for e in built.events.events] == [
        e.indicator for e in read.events.events]


DAE = """
model: SaturatedDae
parameters:
  Fmax: {value: 3}
states:
  x: {start: 0}
  v: {start: 0}
variables:
  F: {}
equations:
  - der(x) = v
  - der(v) = F - v
  - F = min(max(20*(1 - x) - 4*v, -Fmax), Fmax)
experiment: {solver: ida}
"""


def test_a_dae_freezes_its_residuals_switches_on_flags(write_model):
    """On IDA the residuals' moving switches get flags and events each way as the ODE's
    do, the indicators in the unknowns (the inner max's first), the flags in d."""
    model = derive(run(write_model(DAE), through="structure").system, switching=True)
    residuals = [e for _, e in model.implicit.residual.results]
    assert not any(r.has(sympy.Min) or r.has(sympy.Max) for r in residuals)
    events = model.events.events
    assert all(e.switch for e in events) and [e.direction for e in events] == [1, -1, 1, -1]
    inner = -symbol("Fmax") + 4 * symbol("v") + 20 * symbol("x") - 20
    assert events[0].indicator == events[1].indicator == inner
    assert [e.assignments for e in events[:2]] == [[("_switch0", 1)], [("_switch0", 0)]]
    assert model.layout.names["d"] == ["_switch0", "_switch1"]
    assert residuals[2].has(symbol("_switch0")) and residuals[2].has(symbol("_switch1"))
