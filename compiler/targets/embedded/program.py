"""The embedded target for models that solve linear systems at run time (multibody).

The generated `evaluate()` is the simulation target's straight-line program
(compiler.phases.derive.program) in the loop's precision, with the dense solves of
runtime_c/dy_dense.h; rhs and outputs call it. Such models have no analytic
Jacobian, so the implicit methods get forward differences in the columns they read.
"""
from __future__ import annotations

import re

import sympy

from dynco.compiler.ir.code import DerivedModel, Program, SolveStep
from dynco.compiler.targets.embedded.opcount import count_operations
from dynco.compiler.targets.simulation import solve_step
from dynco.dsl.expr import symbol

# sqrt of the precision's machine epsilon: the usual forward-difference increment
FD_EPSILON = {"double": "1.4901161193847656e-08", "float": "3.4526698e-04f"}


def program_context(printer, program: Program, real: str) -> dict:
    """The printed steps of `program` (real: the C type), the arguments they read and
    the operation count of their expressions (the solves' is the runtime's)."""
    steps = [solve_step(printer, step) if isinstance(step, SolveStep)
             else _assign_step(printer, step, real) for step in program.steps]
    expressions = [expr for step in steps for _, expr in step["temps"] + step["results"]]
    text = " ".join(expressions)
    return {"n_values": program.n_values, "steps": steps,
            "operations": count_operations(expressions),
            "uses_t": re.search(r"(?<![\w>.])t\b", text) is not None, "uses_x": "x[" in text,
            "uses_p": "p[" in text, "uses_u": "u->" in text}


def _assign_step(printer, step, real: str) -> dict:
    """Shared temporaries interleave with the values, in order of need."""
    results = [(f"v[{target}]" if isinstance(target, int)
                else f"const {real} {printer.doprint(target)}", printer.doprint(expr))
               for target, expr in step.statements]
    return {"n": 0, "temps": [], "results": results}


Group = tuple[list[int], list[tuple[int, int]]]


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
    unknowns depend on everything in its system."""
    program = model.program
    state_index = {symbol(s.name): i for i, s in enumerate(model.states)}
    by_slot: dict[int, set[int]] = {}
    temporaries: dict[sympy.Symbol, set[int]] = {}

    def depends(expr: sympy.Expr) -> set[int]:
        found: set[int] = set()
        for sym in expr.free_symbols:
            if sym in state_index:
                found.add(state_index[sym])
            elif sym in temporaries:
                found |= temporaries[sym]
            elif sym in program.slots:
                found |= by_slot.get(program.slots[sym], set())
        return found

    for step in program.steps:
        if isinstance(step, SolveStep):
            for sym, expr in step.entries.temporaries:
                temporaries[sym] = depends(expr)
            system = set().union(*(depends(e) for _, e in step.entries.results))
            by_slot.update({slot: system for slot in step.solution})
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
