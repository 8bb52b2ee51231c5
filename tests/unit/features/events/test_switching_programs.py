"""Switches and events in models that solve torn loops or linear systems in C, and on the
CasADi path (compiler/phases/derive/switching.py, without a C compiler): frozen in every
block, events named by their equation's line, the embedded events reading the loops."""
from __future__ import annotations

import sympy
import pytest

from dynco.compiler.phases import derive as derive_phase
from dynco.compiler.phases.derive import derive
from dynco.compiler.pipeline import run
from dynco.compiler.targets.embedded.build import embedded_target
from dynco.compiler.targets.embedded.codegen import EmbeddedOptions
from dynco.compiler.targets.simulation import generate
from dynco.dsl.expr import symbol

LOOP = """\
model: LoopSwitch
parameters:
  a: {value: 1}
  c: {value: 0.5}
states:
  x: {start: 0}
discrete_variables:
  k: {start: 0}
variables:
  y: {start: 1}
equations:
  - y + y^3/3 + c*abs(y) = a - x + k
  - der(x) = 1 + 0.5*max(y, 0)
events:
  - when: x > 1.5
    set: {k: 1}
experiment: {stop_time: 3}
"""


def test_a_torn_loop_freezes_its_switches_and_names_their_equations(write_model):
    path = write_model(LOOP)
    derived = run(path, target=generate).derived
    (newton,) = derived.program.newton_steps
    residual = dict(newton.residuals.results)[0]
    assert not residual.has(sympy.Abs) and residual.has(sympy.Piecewise)
    switches = [e for e in derived.events.events if e.switch]
    assert len(switches) == 4  # abs(y) in the loop, max(y, 0) after it: two ways each
    labels = {e.label for e in switches}
    name = path.name
    assert labels == {f"switch Abs(y) in the loop of y ({name}:12:5)",
                      f"switch Max(0, y) in der(x) ({name}:13:5)"}
    # the indicators read the loop's solution (a value slot), not a copy of the loop
    assert all(e.indicator.has(symbol("y")) for e in switches)


def test_a_when_event_in_a_model_with_a_torn_loop_is_derived(write_model):
    derived = run(write_model(LOOP), target=generate).derived
    (when,) = [e for e in derived.events.events if not e.switch]
    assert when.indicator == symbol("x") - 1.5 and when.assignments == [("k", 1)]


def test_the_embedded_events_of_a_torn_loop_solve_it_where_they_read_it(write_model):
    """A condition on the loop's y solves the loop first, the program taking the discrete
    slots (tests/integration/test_embedded_event_loops.py runs such loops)."""
    options = EmbeddedOptions(method="rk4", dt=0.01)
    text = LOOP.replace("when: x > 1.5", "when: y < 0.2")
    code = run(write_model(text), target=embedded_target(options)).code.files["loop_switch.c"]
    indicators = code[code.index("static void event_indicators"):]
    indicators = indicators[:indicators.index("\n}\n")]
    assert "evaluate(p, d, u, t, x, &s->loops, v);" in indicators
    assert "static void evaluate(const loop_switch_real *p, const loop_switch_real *d," in code

def test_a_multibody_models_switches_get_events(write_model):
    derived = run("models/vehicle/quarter_car.yaml", target=generate).derived
    labels = [e.label for e in derived.events.events]
    assert "switch travel_rate > 0 in F_damper (quarter_car.yaml:35:3)" in labels
    assert derived.program is not None and derived.program.steps


def _chain(n: int) -> str:
    lines = [f"  - der(x{i}) = {0.5 + i / n} - 2*max(x{i} - 1, 0)" for i in range(n)]
    states = "\n".join(f"  x{i}: {{start: 0}}" for i in range(n))
    return f"model: Chain\nstates:\n{states}\nequations:\n" + "\n".join(lines) + \
        "\nexperiment: {stop_time: 3}\n"


def test_the_casadi_path_takes_switches_with_their_indicators(write_model, monkeypatch):
    system = run(write_model(_chain(6)), through="structure").system
    by_sympy = derive(system, switching=True)
    monkeypatch.setattr(derive_phase, "CASADI_STATES", 5)
    derived = derive(system, switching=True)
    assert derived.rhs.in_order and not by_sympy.rhs.in_order  # CasADi's algorithm
    assert len(derived.events.events) == 12
    # max(x0 - 1, 0) keeps 0 while 1 - x0 > 0: rising through +atol, falling through -atol
    casadi = dict(derived.events.indicators.results)
    assert sympy.simplify(casadi[0] - (1 - symbol("x0") - 1e-8)) == 0
    assert sympy.simplify(casadi[1] - (1 - symbol("x0") + 1e-8)) == 0
    for k, expr in by_sympy.events.indicators.results:
        assert sympy.simplify(casadi[k] - expr) == 0
    assert dict(derived.rhs.results)[0].has(sympy.Piecewise)
