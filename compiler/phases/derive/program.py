"""The right-hand side as a straight-line program when linear systems or torn loops are
solved in C.

Assignments are not substituted into each other: each becomes a value slot v[i],
computed in evaluation order, with the numerical solves (M z' = Q, K y' = z, and the
Newton iterations of torn nonlinear loops) in between. Expressions stay the size they
were written (or built by the multibody phase), so nothing is expanded; common
subexpressions are shared within each step.
"""
from __future__ import annotations

import sympy

from dynco.compiler.ir.code import AssignStep, CodeBlock, NewtonStep, Program, SolveStep, Step
from dynco.compiler.ir.linear_system import LinearSystem
from dynco.compiler.ir.system import OdeSystem, TornBlock, derivative_symbol
from dynco.compiler.phases.derive.cse import shared_subexpressions
from dynco.compiler.phases.derive.implicit import implicit_jacobian
from dynco.compiler.phases.derive.regular import regular_derivative


def program_blocks(ode: OdeSystem, recorded: list[tuple[str, sympy.Expr]]
                   ) -> tuple[CodeBlock, CodeBlock | None, CodeBlock, Program]:
    """rhs (reading the program's values), the Jacobian through torn loops (None: the
    solver differences), the recorded columns, and the program."""
    program = build_program(ode)
    rhs = CodeBlock([], list(enumerate(ode.derivatives)))
    columns = CodeBlock([], [(i, e) for i, (_, e) in enumerate(recorded)])
    jacobian = None if deeply_nested(ode) else implicit_jacobian(ode)  # it substitutes
    return rhs, jacobian, columns, program


PROGRAM_DEPTH = 40
"""Assignments nested deeper than this (each reading the one before, as in an
articulated-body recursion) stay a program: substituted into each other they would grow
exponentially with the depth."""


def deeply_nested(ode: OdeSystem) -> bool:
    """Whether the longest chain of assignments reading assignments exceeds PROGRAM_DEPTH."""
    depth: dict[sympy.Symbol, int] = {}
    for sym, expr in ode.assignments:
        depth[sym] = 1 + max((depth[s] for s in expr.free_symbols if s in depth), default=0)
        if depth[sym] > PROGRAM_DEPTH:
            return True
    return False


def build_program(ode: OdeSystem) -> Program:
    """One step per block: an assign step per explicit block, a solve step per system,
    a Newton step per torn loop."""
    slots: dict[sympy.Symbol, int] = {}
    steps: list[Step] = []
    for block in ode.blocks:
        if isinstance(block, LinearSystem):
            steps.append(_solve_step(block, slots))
        elif isinstance(block, TornBlock):
            steps.append(_newton_step(block, slots, steps))
        else:
            steps.append(_assign_step(_slotted(block.assignments, slots)))
    return Program(len(slots), steps, slots)


def _slotted(assignments: list[tuple[sympy.Symbol, sympy.Expr]],
             slots: dict[sympy.Symbol, int]) -> list[tuple[int, sympy.Expr]]:
    """The assignments to new value slots."""
    for sym, _ in assignments:
        slots[sym] = len(slots)
    return [(slots[sym], expr) for sym, expr in assignments]


def _newton_step(block: TornBlock, slots: dict[sympy.Symbol, int], steps: list[Step]
                 ) -> NewtonStep:
    """The torn loop's residual function: inner assignments in value slots, residuals,
    and their Jacobian with respect to the tearing variables, derived symbolically with
    the inner assignments substituted (the total derivative through the loop)."""
    tearing = [slot for slot, _ in _slotted([(z, z) for z in block.tearing], slots)]
    inner = _assign_step(_slotted(block.inner, slots))
    values: dict[sympy.Symbol, sympy.Expr] = {}
    for sym, expr in block.inner:
        values[sym] = expr.xreplace(values)
    total = [r.xreplace(values) for r in block.residuals]
    m = len(block.tearing)
    jacobian = [(row + m * col, regular_derivative(sympy.diff(total[row], z)))
                for col, z in enumerate(block.tearing) for row in range(m)]
    others = [s for s in steps if isinstance(s, NewtonStep)]
    return NewtonStep(
        block, len(others), tearing, inner,
        shared_subexpressions(list(enumerate(block.residuals))),
        shared_subexpressions([(k, e) for k, e in jacobian if e != 0]),
        shared_subexpressions(list(enumerate(block.start))),
        sum(s.size for s in others))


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
