"""state_selection: dynamic state selection for one constraint choosing between two states.

Index reduction (index_reduction.py) chooses the dummy derivatives once, at the start
values. Where one constraint chose, at each derivative level, one of exactly two declared
states to demote (the Cartesian pendulum: y and vy demoted, x and vx kept), the other
choice is regular where the first turns singular (at the horizontal, where the rod's
Jacobian 2y vanishes). Both choices then share one residual system for IDA, as Modelica
tools do it: each pair (kept a, demoted b) has a differential slot `a_or_b` (a while the
selection holds, b after a switch), an algebraic slot `b_or_a` and its derivative
`der(b_or_a)`, an algebraic unknown (a dummy derivative); a discrete variable s (1: the
static choice) maps the variables onto them,

    a = s*a_or_b + (1 - s)*b_or_a,   der(a) = s*der(a_or_b) + (1 - s)*der(b_or_a),

and b the other way round. A state event switches when the pivot of the current choice
(the constraint's derivative with respect to the demoted derivative) falls below half of
the other's, |J_b| < |J_a|/2 (and back at |J_a| < |J_b|/2: a hysteresis): it swaps every
pair's slot values and flips s, and IDA re-initialises the algebraic unknowns there as
after any event (with its two CSV rows: as a switching function's event, which writes
none, IDA's sliding-mode look-ahead would step the swapped slots with their old
derivatives).
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy

from dynco.compiler.ir.flat import FlatModel
from dynco.compiler.ir.system import ImplicitSystem, derivative_symbol
from dynco.compiler.phases.structure.index_reduction import Alternative
from dynco.dsl.expr import symbol
from dynco.features.events.ir import DiscreteVariable, LocatedEvent

PIVOT_RATIO = 0.5
"""Switch when the current pivot falls below this fraction of the other's."""


@dataclass
class Selection:
    """The residual system on slots, the selection variable and its switching event."""

    implicit: ImplicitSystem
    variable: DiscreteVariable
    event: LocatedEvent


def dynamic_selection(flat: FlatModel, alternative: Alternative | None,
                      dae: ImplicitSystem) -> Selection | None:
    """The system with both choices of states, or None where there is no alternative or an
    event sets one of the states it would move between slots."""
    if alternative is None:
        return None
    moved = {name for pair in alternative.pairs for name in pair}
    if any(target in moved for event in flat.located_events
           for target, _ in event.assignments):
        return None
    s = symbol(_free_name(flat, "_".join(a for a, _ in alternative.pairs[::-1]) + "_states"))
    mapping, slots = {}, {}
    for kept, demoted in alternative.pairs:
        here = symbol(_free_name(flat, f"{kept}_or_{demoted}"))
        there = symbol(_free_name(flat, f"{demoted}_or_{kept}"))
        rate, dummy = derivative_symbol(here.name), derivative_symbol(there.name)
        mapping.update({symbol(kept): s * here + (1 - s) * there,
                        symbol(demoted): s * there + (1 - s) * here,
                        derivative_symbol(kept): s * rate + (1 - s) * dummy,
                        derivative_symbol(demoted): s * dummy + (1 - s) * rate})
        slots.update({symbol(kept): here, symbol(demoted): there,
                      derivative_symbol(kept): rate, derivative_symbol(demoted): dummy})
    implicit = ImplicitSystem(
        [slots.get(u, u) for u in dae.unknowns], [slots[d] for d in dae.derivatives],
        [r.xreplace(mapping) for r in dae.residuals], dae.guesses, dae.declared,
        {**{sym: e.xreplace(mapping) for sym, e in dae.definitions.items()},
         **{sym: e for sym, e in mapping.items() if sym.name in flat.states}},
        dae.reduced)
    return Selection(implicit, DiscreteVariable(s.name, sympy.Integer(1), None,
                                                "1: the states index reduction chose at "
                                                "the start; 0: the others", flat.loc),
                     _switch(alternative, mapping, slots, s, flat))


def _switch(alternative: Alternative, mapping, slots, s: sympy.Symbol,
            flat: FlatModel) -> LocatedEvent:
    """The event that swaps the slots when the current choice's pivot gets small."""
    kept, demoted = alternative.pairs[-1]
    equation = alternative.pivot_equation
    pivot_kept = sympy.diff(equation, derivative_symbol(kept)).xreplace(mapping)
    pivot_demoted = sympy.diff(equation, derivative_symbol(demoted)).xreplace(mapping)
    ratio = sympy.Rational(PIVOT_RATIO)
    indicator = (s * (pivot_demoted**2 - ratio**2 * pivot_kept**2)
                 + (1 - s) * (pivot_kept**2 - ratio**2 * pivot_demoted**2))
    swaps = [(slots[symbol(a)].name, slots[symbol(b)]) for pair in alternative.pairs
             for a, b in (pair, pair[::-1])]
    kept_states = ", ".join(a for a, _ in alternative.pairs)
    demoted_states = ", ".join(b for _, b in alternative.pairs)
    return LocatedEvent(indicator, -1, False, None, swaps + [(s.name, 1 - s)], False,
                        f"dynamic state selection between {kept_states} and {demoted_states}",
                        flat.loc)


def _free_name(flat: FlatModel, name: str) -> str:
    """`name`, or with underscores appended until no declared name has it."""
    taken = set(flat.states) | set(flat.variables) | set(flat.parameters) | set(
        flat.outputs) | set(flat.events.variables)
    while name in taken:
        name += "_"
    return name
