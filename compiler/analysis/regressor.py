"""Linear parameterisation: each equation as Y(q, q', q'') phi + known terms = 0.

phi collects the products of unknown constant parameters that the equation's terms carry
(M, m*l^2, ...); Y holds their coefficients, functions of the signals. A state s with
an equation der(q) = s is written q', and der(s) is q''.
"""
from __future__ import annotations

from collections import defaultdict
from dataclasses import dataclass

import sympy

from dynco.compiler.analysis.system import ClosedLoop, model_file, resolve_parameter
from dynco.compiler.ir.flat import FlatEquation
from dynco.dsl.expr import der, symbol


@dataclass
class RegressorRow:
    equation: FlatEquation
    Y: list[sympy.Expr]
    phi: list[sympy.Expr]
    known: sympy.Expr
    """The terms without unknown parameters (inputs, known parameters)."""


def regressor(loop: ClosedLoop, unknown: list[str] | None = None) -> list[RegressorRow]:
    """Y phi for every equation that involves an unknown parameter."""
    if unknown:
        file = model_file(loop.model)
        names = [resolve_parameter(loop.ode, n, file, free_only=True) for n in unknown]
    else:
        names = [p.name for p in loop.ode.parameters if p.free and not p.is_input]
    unknowns = {symbol(n) for n in names}
    primes = _derivative_names(loop)
    rows = []
    for equation in loop.equations:
        residual = (equation.lhs - equation.rhs).xreplace(loop.parameter_definitions)
        residual = sympy.expand(residual.xreplace(primes))
        if not residual.free_symbols & unknowns:
            continue
        rows.append(_row(equation, residual, unknowns))
    return rows


def _derivative_names(loop: ClosedLoop) -> dict[sympy.Expr, sympy.Expr]:
    """der(s) and velocity states written as derivatives of the coordinate they integrate."""
    velocity = {}
    for equation in loop.equations:
        lhs, rhs = equation.lhs, equation.rhs
        if isinstance(lhs, type(der(symbol("x")))) and rhs in loop.states:
            velocity[rhs] = lhs.args[0]
    primes: dict[sympy.Expr, sympy.Expr] = {}
    for speed, position in velocity.items():
        primes[der(speed)] = symbol(f"{position.name}''")
        primes[speed] = symbol(f"{position.name}'")
        primes[der(position)] = symbol(f"{position.name}'")
    for state in loop.states:
        primes.setdefault(der(state), symbol(f"{state.name}'"))
    return primes


def _row(equation: FlatEquation, residual: sympy.Expr, unknowns: set[sympy.Symbol]
         ) -> RegressorRow:
    columns: dict[sympy.Expr, sympy.Expr] = defaultdict(lambda: sympy.Integer(0))
    known = sympy.Integer(0)
    for term in sympy.Add.make_args(residual):
        parameters, signal = _split(term, unknowns)
        if parameters == 1:
            known += term
        else:
            coefficient, product = parameters.as_coeff_Mul()
            columns[product] += coefficient * signal
    phi = sorted(columns, key=sympy.default_sort_key)
    return RegressorRow(equation, [sympy.factor(columns[p]) for p in phi], phi, known)


def _split(term: sympy.Expr, unknowns: set[sympy.Symbol]) -> tuple[sympy.Expr, sympy.Expr]:
    """term = (numeric factor * product of unknown parameters) * (the rest)."""
    factors = sympy.Mul.make_args(term)
    mine = [f for f in factors if f.is_number or f.free_symbols <= unknowns]
    rest = [f for f in factors if not (f.is_number or f.free_symbols <= unknowns)]
    parameters = sympy.Mul(*mine)
    if not parameters.free_symbols:
        return sympy.Integer(1), term
    return parameters, sympy.Mul(*rest)
