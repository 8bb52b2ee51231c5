"""A program model's right-hand side as a Python function, and its numeric Jacobian.

Models that solve linear systems at run time (multibody: M z' = Q) have no analytic
Jacobian (compiler.phases.derive.program), so the step-stability check linearises them by
differencing this function: the same straight-line program as the generated C, printed
as Python, with numpy solving the systems.
"""
from __future__ import annotations

import math
from typing import Callable

import numpy as np
import sympy
from sympy.printing.pycode import PythonCodePrinter

from dynco.compiler.ir.code import CodeBlock, DerivedModel
from dynco.compiler.ir.code import Program, SolveStep
from dynco.dsl.expr import TIME, symbol

Rhs = Callable[[float, np.ndarray, np.ndarray], np.ndarray]


class _NamedPrinter(PythonCodePrinter):
    def __init__(self, names: dict[sympy.Symbol, str]):
        super().__init__({"fully_qualified_modules": True})
        self._names = names

    def _print_Symbol(self, expr):
        return self._names.get(expr) or super()._print_Symbol(expr)


def program_rhs(model: DerivedModel) -> Rhs:
    """f(t, x, p) of a program model; p holds every parameter (inputs too) in model order."""
    names: dict[sympy.Symbol, str] = {TIME: "t"}
    names.update({symbol(s.name): f"x[{i}]" for i, s in enumerate(model.states)})
    names.update({symbol(p.name): f"p[{i}]" for i, p in enumerate(model.parameters)})
    names.update({sym: f"v[{slot}]" for sym, slot in model.program.slots.items()})
    printer = _NamedPrinter(names)
    lines = ["def rhs(t, x, p):", f"    v = [0.0] * {model.program.n_values}"]
    lines += _program_lines(printer, model.program)
    lines += _block_lines(printer, model.rhs, "xdot[{slot}]", len(model.states))
    lines.append("    return xdot")
    namespace = {"math": math, "np": np}
    exec(compile("\n".join(lines), f"<{model.name} rhs>", "exec"), namespace)  # noqa: S102
    return namespace["rhs"]


def _program_lines(printer: _NamedPrinter, program: Program) -> list[str]:
    lines: list[str] = []
    for step in program.steps:
        if isinstance(step, SolveStep):
            lines += _solve_lines(printer, step)
        else:
            lines += [f"    {_target(printer, target)} = {printer.doprint(expr)}"
                      for target, expr in step.statements]
    return lines


def _target(printer: _NamedPrinter, target) -> str:
    return f"v[{target}]" if isinstance(target, int) else printer.doprint(target)


def _solve_lines(printer: _NamedPrinter, step: SolveStep) -> list[str]:
    n = step.system.size
    lines = [f"    A = np.zeros(({n}, {n}))", f"    b = np.zeros({n})"]
    lines += [f"    {printer.doprint(s)} = {printer.doprint(e)}"
              for s, e in step.entries.temporaries]
    for slot, expr in step.entries.results:
        target = f"A[{slot // n}, {slot % n}]" if slot < n * n else f"b[{slot - n * n}]"
        lines.append(f"    {target} = {printer.doprint(expr)}")
    if step.cholesky:  # only the lower triangle is given
        lines.append("    A = A + np.tril(A, -1).T")
    lines.append("    u = np.linalg.solve(A, b)")
    lines += [f"    v[{slot}] = u[{i}]" for i, slot in enumerate(step.solution)]
    return lines


def _block_lines(printer: _NamedPrinter, block: CodeBlock, target: str, size: int) -> list[str]:
    lines = [f"    xdot = np.zeros({size})"]
    lines += [f"    {printer.doprint(s)} = {printer.doprint(e)}" for s, e in block.temporaries]
    lines += [f"    {target.format(slot=slot)} = {printer.doprint(e)}"
              for slot, e in block.results]
    return lines


def numeric_jacobian(model: DerivedModel, values: dict[sympy.Symbol, sympy.Expr]) -> np.ndarray:
    """df/dx at the point `values` (time, parameters, states) by central differences.

    A kink (a damper's rate switching at zero speed) is then linearised with the mean
    of its two slopes."""
    f = program_rhs(model)
    t = float(values[TIME])
    p = np.array([float(values[symbol(par.name)]) for par in model.parameters])
    x = np.array([float(values[symbol(s.name)]) for s in model.states])
    n = len(x)
    J = np.zeros((n, n))
    for j in range(n):
        step = 1e-6 * max(abs(x[j]), 1.0)
        plus, minus = x.copy(), x.copy()
        plus[j] += step
        minus[j] -= step
        J[:, j] = (f(t, plus, p) - f(t, minus, p)) / (2 * step)
    return J
