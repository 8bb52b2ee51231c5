"""The right-hand side as a straight-line program when linear systems are solved in C.

Assignments are not substituted into each other: each becomes a value slot v[i],
computed in evaluation order, with the numerical solves (M z' = Q, K y' = z) in
between. Expressions stay the size they were written (or built by compiler.mechanics),
so nothing is expanded; common subexpressions are shared within each step.
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy

from dynco.compiler.derive import CodeBlock, shared_subexpressions
from dynco.compiler.linear_system import CHOLESKY, LinearSystem
from dynco.compiler.structure import OdeSystem, derivative_symbol


@dataclass
class SolveStep:
    """Fill A (column-major, zeroed first) and b from `entries`, solve, store the solution.

    Slots of `entries`: row + n * col for A, n * n + i for b[i].
    """

    system: LinearSystem
    entries: CodeBlock
    solution: list[int]
    """The value slot of each unknown."""

    @property
    def cholesky(self) -> bool:
        return self.system.method == CHOLESKY


@dataclass
class AssignStep:
    statements: list[tuple[sympy.Symbol | int, sympy.Expr]]
    """In order of need: a shared temporary (a symbol) or a value slot, and its value."""


@dataclass
class Program:
    n_values: int
    steps: list[AssignStep | SolveStep]
    slots: dict[sympy.Symbol, int]
    """The value slot of every assigned symbol and every unknown of a system."""


def program_blocks(ode: OdeSystem) -> tuple[CodeBlock, CodeBlock, CodeBlock, Program]:
    """rhs (reading the program's values), an empty Jacobian, columns, and the program."""
    program = build_program(ode)
    rhs = CodeBlock([], list(enumerate(ode.derivatives)))
    columns = CodeBlock([], [(i, e) for i, (_, e) in enumerate(ode.columns)])
    return rhs, CodeBlock([], []), columns, program


def build_program(ode: OdeSystem) -> Program:
    slots: dict[sympy.Symbol, int] = {}
    steps: list[AssignStep | SolveStep] = []
    start = 0
    for position, system in ode.linear_systems + [(len(ode.assignments), None)]:
        segment = ode.assignments[start:position]
        for sym, _ in segment:
            slots[sym] = len(slots)
        if segment:
            steps.append(_assign_step([(slots[s], e) for s, e in segment]))
        if system is not None:
            steps.append(_solve_step(system, slots))
        start = position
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
