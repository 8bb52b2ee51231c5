"""The right-hand side as a straight-line program when linear systems are solved in C.

Assignments are not substituted into each other: each becomes a value slot v[i],
computed in evaluation order, with the numerical solves (M z' = Q, K y' = z) in
between. Expressions stay the size they were written (or built by the multibody phase),
so nothing is expanded; common subexpressions are shared within each step.
"""
from __future__ import annotations

import sympy

from dynco.compiler.ir.code import AssignStep, CodeBlock, Program, SolveStep
from dynco.compiler.ir.linear_system import LinearSystem
from dynco.compiler.ir.system import OdeSystem, derivative_symbol
from dynco.compiler.phases.derive.cse import shared_subexpressions


def program_blocks(ode: OdeSystem, recorded: list[tuple[str, sympy.Expr]]
                   ) -> tuple[CodeBlock, CodeBlock, CodeBlock, Program]:
    """rhs (reading the program's values), an empty Jacobian, the recorded columns, and
    the program."""
    program = build_program(ode)
    rhs = CodeBlock([], list(enumerate(ode.derivatives)))
    columns = CodeBlock([], [(i, e) for i, (_, e) in enumerate(recorded)])
    return rhs, CodeBlock([], []), columns, program


def build_program(ode: OdeSystem) -> Program:
    """One step per block: an assign step per explicit block, a solve step per system."""
    slots: dict[sympy.Symbol, int] = {}
    steps: list[AssignStep | SolveStep] = []
    for block in ode.blocks:
        if isinstance(block, LinearSystem):
            steps.append(_solve_step(block, slots))
            continue
        for sym, _ in block.assignments:
            slots[sym] = len(slots)
        steps.append(_assign_step([(slots[s], e) for s, e in block.assignments]))
    return Program(len(slots), steps, slots)


def _solve_step(system: LinearSystem, slots: dict[sympy.Symbol, int]) -> SolveStep:
    n = system.size
    entries = [(row + n * col, e) for (row, col), e in sorted(system.matrix.items())]
    entries += [(n * n + i, e) for i, e in enumerate(system.rhs)]
    solution = []
    for state in system.states:
        slots[derivative_symbol(state)] = len(slots)
        solution.append(slots[derivative_symbol(state)])
    return SolveStep(system, shared_subexpressions(entries), solution)


def _assign_step(results: list[tuple[int, sympy.Expr]]) -> AssignStep:
    """Shared temporaries placed just before their first use: they may read values
    assigned earlier in the same step."""
    block = shared_subexpressions(results)
    pending = dict(block.temporaries)
    statements: list[tuple[sympy.Symbol | int, sympy.Expr]] = []

    def emit_needed(expr: sympy.Expr) -> None:
        for sym in sorted(expr.free_symbols & pending.keys(), key=str):
            if sym in pending:
                value = pending.pop(sym)
                emit_needed(value)
                statements.append((sym, value))

    for slot, expr in block.results:
        emit_needed(expr)
        statements.append((slot, expr))
    return AssignStep(statements)
