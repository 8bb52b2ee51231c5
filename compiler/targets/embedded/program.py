"""The embedded target for models that solve linear systems or torn loops at run time.

The generated `evaluate()` is the simulation target's straight-line program
(compiler.phases.derive.program) in the loop's precision, with the dense solves of
runtime_c/dy_dense.h; rhs and outputs call it. Such models have no analytic
Jacobian, so the implicit methods get forward differences in the columns they read.
"""
from __future__ import annotations

import sympy

from dynco.compiler.ir.code import AssignStep, CodeBlock, DerivedModel, NewtonStep, SolveStep
from dynco.compiler.ir.layout import STATE, WORK

# sqrt of the precision's machine epsilon: the usual forward-difference increment
FD_EPSILON = {"double": "1.4901161193847656e-08", "float": "3.4526698e-04f"}


Group = tuple[list[int], list[tuple[int, int]]]
Partials = dict[int, sympy.Expr] | None
"""d value / d x_j for the implicit states j it depends on; None: through a solve or loop."""


def fd_groups(model: DerivedModel, implicit: list[int]) -> list[Group]:
    """The implicit columns in groups that share no implicit row of the Jacobian's
    structure, each with its (row, column) entries: one rhs call per group."""
    rows = rhs_dependencies(model)
    entries = {c: [(r, c) for r in implicit if c in rows[r]] for c in implicit}
    groups: list[Group] = []
    for column in implicit:
        taken = {r for r, _ in entries[column]}
        for columns, group_entries in groups:
            if not taken & {r for r, _ in group_entries}:
                columns.append(column)
                group_entries += entries[column]
                break
        else:
            groups.append(([column], list(entries[column])))
    return groups


def rhs_dependencies(model: DerivedModel) -> list[set[int]]:
    """For each derivative, the states it depends on through the program; a solve's
    unknowns depend on everything in its system, a torn loop's values on everything its
    residual function reads."""
    program, slots = model.program, model.layout.slots
    by_slot: dict[int, set[int]] = {}
    temporaries: dict[sympy.Symbol, set[int]] = {}

    def depends(expr: sympy.Expr) -> set[int]:
        found: set[int] = set()
        for sym in expr.free_symbols:
            if sym in temporaries:
                found |= temporaries[sym]
            elif sym in slots and slots[sym].kind == STATE:
                found.add(slots[sym].index)
            elif sym in slots and slots[sym].kind == WORK:
                found |= by_slot.get(slots[sym].index, set())
        return found

    for step in program.steps:
        if isinstance(step, SolveStep):
            for sym, expr in step.entries.temporaries:
                temporaries[sym] = depends(expr)
            system = set().union(*(depends(e) for _, e in step.entries.results))
            by_slot.update({slot: system for slot in step.solution})
        elif isinstance(step, NewtonStep):
            loop: set[int] = set()
            for target, expr in step.inner.statements + step.residuals.temporaries:
                found = depends(expr)
                loop |= found
                if not isinstance(target, int):
                    temporaries[target] = found
            loop |= set().union(*(depends(e) for _, e in step.residuals.results))
            inner = [target for target, _ in step.inner.statements if isinstance(target, int)]
            by_slot.update({slot: loop for slot in step.tearing + inner})
        else:
            for target, expr in step.statements:
                if isinstance(target, int):
                    by_slot[target] = depends(expr)
                else:
                    temporaries[target] = depends(expr)
    for sym, expr in model.rhs.temporaries:
        temporaries[sym] = depends(expr)
    rows = [set() for _ in model.states]
    for slot, expr in model.rhs.results:
        rows[slot] = depends(expr)
    return rows


def block_jacobian(model: DerivedModel, implicit: list[int]) -> CodeBlock | None:
    """df_I/dx_I, the block an implicit method solves, by the chain rule along the
    program's assignments: code of states, parameters and inputs alone that recomputes
    only the values the block needs. None where a row reaches a linear solve or a torn
    loop, or its derivative is not plain code (the difference Jacobian serves those)."""
    definitions, partials, rows = _chain_rule(model, set(implicit))
    position = {state: k for k, state in enumerate(implicit)}
    results = []
    for i, row in enumerate(implicit):
        derivative = _partials_of(rows[row], partials)
        if derivative is None:
            return None
        results += [(i + len(implicit) * position[j], e) for j, e in derivative.items()]
    used = needed(definitions, [e for _, e in results])
    temporaries = [(sym, definitions[sym]) for sym in definitions if sym in used]
    if any(e.has(sympy.Derivative, sympy.Subs, sympy.Heaviside, sympy.DiracDelta)
           for _, e in temporaries + results):
        return None
    return CodeBlock(temporaries, sorted(results, key=lambda r: r[0]))


def _chain_rule(model: DerivedModel, implicit: set[int]) -> tuple[
        dict[sympy.Symbol, sympy.Expr], dict[sympy.Symbol, Partials], dict[int, sympy.Expr]]:
    """Every assigned value as a fresh temporary in evaluation order, its partials, and
    the rows of f in those temporaries. A solve's or loop's values have partials None."""
    slots = model.layout.slots
    work = {slot.index: sym for sym, slot in slots.items() if slot.kind == WORK}
    partials: dict[sympy.Symbol, Partials] = {
        sym: ({slot.index: sympy.Integer(1)} if slot.index in implicit else {})
        for sym, slot in slots.items() if slot.kind == STATE}
    fresh: dict[sympy.Symbol, sympy.Symbol] = {}
    definitions: dict[sympy.Symbol, sympy.Expr] = {}

    def assign(target: sympy.Symbol | int, expr: sympy.Expr) -> None:
        name = sympy.Symbol(f"dy_j{len(definitions)}", real=True)
        definitions[name] = expr.xreplace(fresh)
        partials[name] = _partials_of(definitions[name], partials)
        fresh[work[target] if isinstance(target, int) else target] = name

    for step in model.program.steps:
        if isinstance(step, AssignStep):
            for target, expr in step.statements:
                assign(target, expr)
            continue
        opaque = step.solution if isinstance(step, SolveStep) else step.tearing + [
            target for target, _ in step.inner.statements if isinstance(target, int)]
        for slot in opaque:
            fresh.pop(work[slot], None)
            partials[work[slot]] = None
    for target, expr in model.rhs.temporaries:
        assign(target, expr)
    return definitions, partials, {slot: e.xreplace(fresh) for slot, e in model.rhs.results}


def _partials_of(expr: sympy.Expr, partials: dict[sympy.Symbol, Partials]) -> Partials:
    total: dict[int, sympy.Expr] = {}
    for sym in expr.free_symbols:
        known = partials.get(sym, {})  # parameters, inputs and time: constant here
        if known is None:
            return None
        if known:
            slope = sympy.diff(expr, sym)
            for j, e in known.items():
                total[j] = total.get(j, sympy.Integer(0)) + slope * e
    return {j: e for j, e in total.items() if e != 0}


def needed(definitions: dict[sympy.Symbol, sympy.Expr], exprs: list[sympy.Expr]
           ) -> set[sympy.Symbol]:
    """The temporaries among `definitions` that `exprs` read, directly or through others."""
    found: set[sympy.Symbol] = set()
    pending = set().union(*(e.free_symbols for e in exprs)) if exprs else set()
    while pending:
        sym = pending.pop()
        if sym in definitions and sym not in found:
            found.add(sym)
            pending |= definitions[sym].free_symbols
    return found
