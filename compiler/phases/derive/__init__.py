"""derive: OdeSystem -> DerivedModel: explicit right-hand side, analytic Jacobian, CSE."""
from __future__ import annotations

from dataclasses import replace

import sympy

from dynco.compiler.ir.code import CodeBlock, DelayCode, DerivedModel, EventCode
from dynco.compiler.ir.system import ExplicitBlock, OdeSystem
from dynco.compiler.phases.derive.cse import shared_subexpressions
from dynco.compiler.phases.derive.layout import storage_layout
from dynco.compiler.phases.derive.program import deeply_nested, program_blocks
from dynco.compiler.phases.derive.residual import residual_model
from dynco.compiler.phases.derive.sparsity import jacobian_code, jacobian_nonzeros, pattern_of
from dynco.compiler.phases.derive.switching import Switching, frozen_switches, switch_events
from dynco.compiler.phases.derive.unused import without_unused_assignments
from dynco.dsl.expr import symbol
from dynco.dsl.source import DyncoError


def derive(ode: OdeSystem, switching: bool = False) -> DerivedModel:
    """Substitute the assignments, differentiate, and share common subexpressions;
    `switching`: moving switches at located events (derive/switching.py), for a target
    that locates events (elsewhere they are evaluated directly)."""
    recorded = recorded_columns(ode)
    _refuse_delays_with_solves(ode)
    if ode.implicit is not None:
        return _residual_model(ode, recorded, switching)
    ode = without_unused_assignments(ode, [e for _, e in recorded])
    switches = frozen_switches(ode) if switching else None
    frozen = ode if switches is None else switches.system
    indicators = None
    if ode.linear_systems or ode.torn_blocks or deeply_nested(ode):
        rhs, jacobian, column_block, program = program_blocks(frozen, recorded)
        values: dict[sympy.Symbol, sympy.Expr] = {}  # the events read the program's values
        analytic = jacobian is not None
        jacobian = jacobian or CodeBlock([], [])
    else:
        program, analytic = None, True
        by_casadi = (_casadi_blocks(frozen, recorded, switches)
                     if uses_casadi(ode) else None)
        if by_casadi:
            rhs, jacobian, column_block, indicators = by_casadi
            values = {}  # the switches' indicators come from CasADi too
        else:
            values = substituted_assignments(frozen)
            rhs, jacobian, column_block = _inlined_blocks(ode, values, recorded)
    params = ode.parameters
    n_free = sum(1 for p in params if p.free)
    return DerivedModel(
        name=ode.name, doc=ode.doc, loc=ode.loc, states=ode.states, parameters=params,
        n_free=n_free, column_names=[name for name, _ in recorded],
        n_outputs=len(ode.outputs),
        dependent=[(i, p.value) for i, p in enumerate(params) if i >= n_free],
        start=shared_subexpressions(list(enumerate(s.start for s in ode.states))),
        rhs=rhs, jacobian=jacobian, columns=column_block,
        experiment=ode.experiment,
        layout=storage_layout([s.name for s in ode.states], params, n_free,
                              discrete_names(ode) + (switches.flags if switches else []),
                              program, [name for name, _ in recorded]),
        program=program, analytic_jacobian=analytic, column_units=column_units(ode, recorded),
        jacobian_pattern=(pattern_of(len(ode.states), [slot for slot, _ in jacobian.results])
                          if analytic else None),
        delays=_delay_code(ode, values, recorded),
        **_discrete_blocks(ode, program, values, switches, indicators))


def _refuse_delays_with_solves(ode: OdeSystem) -> None:
    if ode.delays and (ode.implicit is not None or ode.linear_systems or ode.torn_blocks):
        raise DyncoError(f"{ode.name} uses {ode.delays[0].text} and is solved as a DAE or "
                         "solves linear systems or nonlinear loops numerically, which the "
                         "targets cannot combine with delays yet", ode.loc,
                         "keep delay() to explicit ODE models (no `solver: ida`, multibody "
                         "or algebraic loops)")


def _delay_code(ode: OdeSystem, values: dict[sympy.Symbol, sympy.Expr],
                recorded: list[tuple[str, sympy.Expr]]) -> DelayCode | None:
    """Each line's input as its recorded column computes it, and its times."""
    if not ode.delays:
        return None
    column = dict(recorded)
    inputs = [column[line.input].xreplace(values) for line in ode.delays]
    times = [line.time for line in ode.delays]
    times += [line.longest for line in ode.delays]
    return DelayCode(list(ode.delays), shared_subexpressions(list(enumerate(inputs))),
                     shared_subexpressions(list(enumerate(times))))


def _residual_model(ode: OdeSystem, recorded: list[tuple[str, sympy.Expr]],
                    switching: bool) -> DerivedModel:
    """A DAE for IDA (derive/residual.py) with its sampled blocks and events, the moving
    switches of its residuals frozen on flags where the target locates events."""
    dae = ode.implicit
    # the residuals as one block of named assignments, which the switches freeze in order
    named = ExplicitBlock([(symbol(f"residual {i}"), r) for i, r in enumerate(dae.residuals)])
    switches = frozen_switches(replace(ode, blocks=[named])) if switching else None
    residuals = [r for _, r in (named.assignments if switches is None
                                else switches.assignments)]
    model = residual_model(ode, recorded, column_units(ode, recorded),
                           discrete_names(ode) + (switches.flags if switches else []), residuals)
    return replace(model, **_discrete_blocks(ode, None, dae.definitions, switches, None))


CASADI_STATES = 50
"""From this many states on, a model without discrete parts derives through CasADi
(derive/casadi_ad.py): below, the sympy path is as fast or faster (benchmarks/README.md,
"Scale") and its C, unchanged, stays what the examples were checked with."""


def uses_casadi(ode: OdeSystem) -> bool:
    """Whether `ode` derives through CasADi: large, an ODE by substitution (no numerical
    solves), without discrete parts (switches at events it takes)."""
    return (len(ode.states) >= CASADI_STATES and ode.implicit is None and not ode.delays
            and not ode.linear_systems and not ode.torn_blocks and ode.discrete is None
            and not ode.discrete_variables and not ode.events)


def _casadi_blocks(ode: OdeSystem, recorded: list[tuple[str, sympy.Expr]],
                   switches: Switching | None):
    """casadi_ad.casadi_blocks, imported here: CasADi takes about half a second to load,
    which small models need not pay. The switches' indicators (slot j: flag j's) are
    built with the rest."""
    from dynco.compiler.phases.derive.casadi_ad import casadi_blocks
    return casadi_blocks(ode, recorded, switches.indicators if switches else [])


def recorded_columns(ode: OdeSystem) -> list[tuple[str, sympy.Expr]]:
    """What the targets record, by name: top-level outputs, states, algebraic variables,
    then discrete states."""
    recorded = list(ode.outputs) + [(s.name, symbol(s.name)) for s in ode.states]
    recorded += [(name, ode.aliases.get(name, symbol(name))) for name in ode.variables]
    return recorded + [(name, symbol(name)) for name in discrete_names(ode)]


def discrete_names(ode: OdeSystem) -> list[str]:
    """What the DISCRETE slots hold: the sampled states, then the discrete variables."""
    sampled = ode.discrete.states if ode.discrete is not None else []
    return [st.name for st in sampled] + [v.name for v in ode.discrete_variables]


def column_units(ode: OdeSystem, recorded: list[tuple[str, sympy.Expr]]) -> list[str | None]:
    """The declared unit of each recorded column."""
    units = ode.signal_units
    return [units.get(name) for name, _ in recorded]


def substituted_assignments(ode: OdeSystem) -> dict[sympy.Symbol, sympy.Expr]:
    """Every assigned symbol as an expression of t, x and p alone (and d: discrete
    variables, the switches' flags)."""
    values: dict[sympy.Symbol, sympy.Expr] = {}
    for sym, expr in ode.assignments:
        values[sym] = expr.xreplace(values)
    return values


def _discrete_blocks(ode: OdeSystem, program, values, switches: Switching | None,
                     indicators: CodeBlock | None) -> dict:
    """Start and update code of the discrete states and the events' code (the switches'
    after the model's), every assignment substituted (with a program: read from its
    values); `indicators`: the switches' already built, slot j flag j's (the CasADi
    path, which takes no other events)."""
    if ode.discrete is None and not ode.discrete_variables and not ode.events \
            and switches is None:
        return {}
    sampled = ode.discrete.states if ode.discrete is not None else []
    starts = [s.start for s in sampled] + [v.start for v in ode.discrete_variables]
    events = list(ode.events)
    if switches is not None:
        starts += [sympy.Integer(0)] * len(switches.flags)  # set by the driver at the start
        constant = {symbol(p.name) for p in ode.parameters} | {
            symbol(name) for name in discrete_names(ode) + switches.flags}
        events += switch_events(switches, values, constant, ode.loc,
                                float(ode.experiment.atol))
    blocks = dict(discrete_start=shared_subexpressions(list(enumerate(starts))))
    if ode.discrete is not None:
        blocks.update(discrete=ode.discrete, discrete_update=shared_subexpressions(
            [(j, e.xreplace(values)) for j, e in enumerate(ode.discrete.updates)]))
    if indicators is not None:  # event k: its flag's indicator, shifted by its hysteresis
        by_flag = dict(indicators.results)
        flag_of = {flag: j for j, flag in enumerate(switches.flags)}
        shifted = []
        for k, event in enumerate(events):
            j = flag_of[event.assignments[0][0]]
            shifted.append((k, by_flag[j] + (event.indicator - switches.indicators[j])))
        indicators = CodeBlock(indicators.temporaries, shifted, indicators.in_order)
    if events:
        blocks["events"] = _event_code(events, values, indicators)
    return blocks


def _event_code(events, values: dict[sympy.Symbol, sympy.Expr],
                indicators: CodeBlock | None) -> EventCode:
    if indicators is None:
        indicators = shared_subexpressions(
            [(k, e.indicator.xreplace(values)) for k, e in enumerate(events)])
    return EventCode(
        events, indicators,
        shared_subexpressions([(k, e.time) for k, e in enumerate(events) if e.time is not None]),
        [shared_subexpressions([(j, value.xreplace(values))
                                for j, (_, value) in enumerate(e.assignments)])
         for e in events])


def _inlined_blocks(ode: OdeSystem, values: dict[sympy.Symbol, sympy.Expr],
                    recorded: list[tuple[str, sympy.Expr]]
                    ) -> tuple[CodeBlock, CodeBlock, CodeBlock]:
    """rhs, analytic Jacobian and columns with every assignment substituted."""
    f = [values[d] for d in ode.derivatives]
    x = [symbol(s.name) for s in ode.states]
    jacobian, _ = jacobian_code(len(x), jacobian_nonzeros(f, x))
    return (shared_subexpressions(list(enumerate(f))), jacobian,
            shared_subexpressions(
                [(i, e.xreplace(values)) for i, (_, e) in enumerate(recorded)]))
