"""Numeric evaluation of a derived model's own code: its straight-line blocks, and the
program of assignments and linear solves lambdified step by step (numpy solves)."""
from __future__ import annotations

from typing import Callable

import numpy as np
import sympy

from dynco.compiler.ir.code import AssignStep, CodeBlock, DerivedModel, SolveStep
from dynco.dsl.expr import TIME, symbol

Rhs = Callable[[float, np.ndarray, np.ndarray], np.ndarray]
_Step = Callable[[float, np.ndarray, np.ndarray, list], None]


def evaluate(block: CodeBlock, values: dict) -> dict[int, float]:
    """The block's results at `values` (symbol -> number), exactly as sympy evaluates them."""
    local = dict(values)
    for sym, expr in block.temporaries:
        local[sym] = expr.xreplace(local)
    return {slot: float(expr.xreplace(local)) for slot, expr in block.results}


class _Arguments:
    """Plain argument names for t, x, p and the program's values: dotted model names are
    not Python identifiers."""

    def __init__(self, model: DerivedModel):
        self.t = sympy.Symbol("t")
        self.x = sympy.symbols(f"x0:{len(model.states)}")
        self.p = sympy.symbols(f"p0:{len(model.parameters)}")
        self.v = sympy.symbols(f"v0:{model.program.n_values}")
        self.rename = {TIME: self.t}
        self.rename.update({symbol(s.name): x for s, x in zip(model.states, self.x)})
        self.rename.update({symbol(p.name): q for p, q in zip(model.parameters, self.p)})
        self.rename.update({sym: self.v[slot] for sym, slot in model.program.slots.items()})

    def function(self, statements: list[tuple[sympy.Symbol, sympy.Expr]],
                 results: list[sympy.Expr]) -> Callable:
        """f(t, x, p, v) -> results, after the statements in order. The math module, not
        numpy: scalar C library calls, the numbers the generated C computes."""
        cses = [(target.xreplace(self.rename), expr.xreplace(self.rename))
                for target, expr in statements]
        outputs = [expr.xreplace(self.rename) for expr in results]
        return sympy.lambdify([self.t, self.x, self.p, self.v], outputs, "math",
                              cse=lambda exprs: (cses, exprs))


def program_rhs(model: DerivedModel) -> Rhs:
    """f(t, x, p) of a program model; p holds every parameter (inputs too) in model order."""
    arguments = _Arguments(model)
    steps = [_step(arguments, step) for step in model.program.steps]
    rhs = arguments.function(model.rhs.temporaries, [e for _, e in model.rhs.results])
    slots = [slot for slot, _ in model.rhs.results]
    n_values, n_states = model.program.n_values, len(model.states)

    def f(t: float, x: np.ndarray, p: np.ndarray) -> np.ndarray:
        v = [0.0] * n_values
        for step in steps:
            step(t, x, p, v)
        xdot = np.zeros(n_states)
        xdot[slots] = rhs(t, x, p, v)
        return xdot
    return f


def _step(arguments: _Arguments, step: AssignStep | SolveStep) -> _Step:
    if isinstance(step, SolveStep):
        return _solve(arguments, step)
    slots = [target for target, _ in step.statements if isinstance(target, int)]
    values = arguments.function(
        [(arguments.v[t] if isinstance(t, int) else t, e) for t, e in step.statements],
        [arguments.v[slot] for slot in slots])

    def assign(t: float, x: np.ndarray, p: np.ndarray, v: list) -> None:
        for slot, value in zip(slots, values(t, x, p, v)):
            v[slot] = value
    return assign


def _solve(arguments: _Arguments, step: SolveStep) -> _Step:
    n = step.system.size
    entries = arguments.function(step.entries.temporaries, [e for _, e in step.entries.results])
    slots = [slot for slot, _ in step.entries.results]

    def solve(t: float, x: np.ndarray, p: np.ndarray, v: list) -> None:
        filled = np.zeros(n * n + n)
        filled[slots] = entries(t, x, p, v)
        A, b = filled[:n * n].reshape(n, n, order="F"), filled[n * n:]
        if step.cholesky:  # only the lower triangle is given
            A = A + np.tril(A, -1).T
        for slot, value in zip(step.solution, np.linalg.solve(A, b)):
            v[slot] = value
    return solve
