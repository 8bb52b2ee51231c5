"""derive drops the assignments nothing reads (derive/unused.py): every top-level output
is a variable of the model, and one that nothing but its own column reads costs no
assignment in the right-hand side, nor, holding a min/max, switch events."""
from __future__ import annotations

import sympy

from dynco.compiler import pipeline
from dynco.compiler.ir.code import AssignStep, NewtonStep, SolveStep
from dynco.compiler.phases.derive import derive
from tests.conftest import MODELS


def _reads(expressions) -> set[sympy.Symbol]:
    return set().union(*(e.free_symbols for e in expressions))


def _step_reads(step) -> set[sympy.Symbol]:
    if isinstance(step, AssignStep):
        return _reads(e for _, e in step.statements)
    blocks = [step.entries] if isinstance(step, SolveStep) else \
        [step.residuals, step.jacobian, step.start]
    reads = _reads(e for b in blocks for _, e in [*b.temporaries, *b.results])
    return reads | (_step_reads(step.inner) if isinstance(step, NewtonStep) else set())


def test_every_value_the_multibody_program_assigns_is_read():
    derived = pipeline.run(MODELS / "vehicle" / "quarter_car.yaml").derived
    program = derived.program
    read = _reads(e for block in (derived.rhs, derived.columns, derived.jacobian)
                  for _, e in [*block.temporaries, *block.results])
    for step in program.steps:
        read |= _step_reads(step)
    by_slot = {slot: sym for sym, slot in program.slots.items()}
    assigned = [by_slot[target] for step in program.steps if isinstance(step, AssignStep)
                for target, _ in step.statements if isinstance(target, int)]
    assert assigned and not [sym for sym in assigned if sym not in read]


def test_an_output_alone_with_a_switch_gives_no_events():
    """The ramp's only output holds min and max: its column evaluates them, no switch."""
    system = pipeline.run(MODELS / "library" / "blocks" / "ramp.yaml", through="structure")
    assert any(sym.name == "y" for sym, _ in system.system.assignments)
    assert derive(system.system, switching=True).events is None
