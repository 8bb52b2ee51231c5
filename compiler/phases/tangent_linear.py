"""tangent_linear: OdeSystem -> OdeSystem with the variational equations appended.

For x' = f(x, p) it adds the tangent map Phi (n x n states, Phi(0) = I) with
Phi' = J(x) Phi, J = df/dx the analytic Jacobian of the substituted right-hand side, so
that Phi(t) maps a perturbation of x(0) to the perturbation of x(t). Each original
state's start becomes a free parameter `<state>__start` (default: its start value), so a
caller can restart the flow where a previous interval ended (compiler/analysis/
lyapunov_exponents.py does, once per re-orthonormalisation interval).
"""
from __future__ import annotations

import dataclasses

import sympy

from dynco.compiler.ir.flat import FlatParameter, FlatState
from dynco.compiler.ir.system import ExplicitBlock, OdeSystem, derivative_symbol
from dynco.dsl.expr import TIME, symbol
from dynco.dsl.source import DyncoError

START_SUFFIX = "__start"
"""`x__start` is the parameter that the variational model's state x starts from."""
_HINT = ("the variational equations are generated for explicit ODEs x' = f(x, p); "
         "write the model without algebraic loops, linear systems, sampled blocks or events")


def tangent_name(row: int, column: int) -> str:
    """The state holding Phi[row, column] (0-based), d x_row(t) / d x_column(0)."""
    return f"Phi_{row + 1}_{column + 1}"


def start_parameter(state: str) -> str:
    return state.replace(".", "__") + START_SUFFIX


def tangent_linear(system: OdeSystem) -> OdeSystem:
    """`system` with the states Phi_i_j (row-major) and Phi' = J(x) Phi appended."""
    _check_supported(system)
    states = [symbol(s.name) for s in system.states]
    rates = _rates(system)
    jacobian = sympy.Matrix([rates[d] for d in system.derivatives]).jacobian(states)
    if TIME in jacobian.free_symbols or any(TIME in rates[d].free_symbols
                                            for d in system.derivatives):
        raise DyncoError(f"{system.name} depends on time: its Lyapunov exponents need an "
                         "autonomous model", system.loc,
                         "make the time-dependent input a state (a clock s' = 1)")
    n = len(states)
    _check_names(system, n)
    phi = sympy.Matrix(n, n, lambda i, j: symbol(tangent_name(i, j)))
    product = jacobian * phi
    tangent_states = [FlatState(tangent_name(i, j), sympy.Integer(int(i == j)), None,
                                f"d {system.states[i].name}(t) / d "
                                f"{system.states[j].name}(0)", system.loc)
                      for i in range(n) for j in range(n)]
    block = ExplicitBlock([(derivative_symbol(tangent_name(i, j)), product[i, j])
                           for i in range(n) for j in range(n)])
    return dataclasses.replace(
        system, states=_restartable(system) + tangent_states,
        parameters=_with_start_parameters(system),
        blocks=[*system.blocks, block],
        derivatives=[*system.derivatives, *(derivative_symbol(s.name) for s in tangent_states)])


def _check_supported(system: OdeSystem) -> None:
    if system.implicit is not None or system.linear_systems or system.torn_blocks:
        raise DyncoError(f"{system.name} is not an explicit ODE (it solves algebraic "
                         "equations numerically)", system.loc, _HINT)
    if system.discrete is not None or system.discrete_variables or system.events:
        raise DyncoError(f"{system.name} has sampled blocks or events, across which the "
                         "tangent map jumps", system.loc, _HINT)


def _check_names(system: OdeSystem, n: int) -> None:
    taken = {s.name for s in system.states} | {p.name for p in system.parameters}
    taken |= set(system.variables) | {name for name, _ in system.outputs}
    added = [tangent_name(i, j) for i in range(n) for j in range(n)]
    added += [start_parameter(s.name) for s in system.states]
    clash = sorted(taken.intersection(added))
    if clash:
        raise DyncoError(f"{system.name} already names {clash[0]!r}, which the variational "
                         "equations need", system.loc, "rename it")


def _rates(system: OdeSystem) -> dict[sympy.Symbol, sympy.Expr]:
    """Every assigned symbol as an expression of x, p and u alone."""
    values: dict[sympy.Symbol, sympy.Expr] = {}
    for target, expr in system.assignments:
        values[target] = expr.xreplace(values)
    return values


def _numeric_starts(system: OdeSystem) -> list[sympy.Expr]:
    """Each state's start with the parameters' values substituted."""
    values = {symbol(p.name): p.value for p in system.parameters}
    starts = []
    for state in system.states:
        start = state.start
        for _ in range(len(values) + 1):
            if not start.free_symbols & values.keys():
                break
            start = start.xreplace(values)
        starts.append(sympy.sympify(start))
    return starts


def _restartable(system: OdeSystem) -> list[FlatState]:
    return [dataclasses.replace(s, start=symbol(start_parameter(s.name)))
            for s in system.states]


def _with_start_parameters(system: OdeSystem) -> list[FlatParameter]:
    """The free parameters, the start parameters (free too), then the dependent ones."""
    free = [p for p in system.parameters if p.free]
    dependent = [p for p in system.parameters if not p.free]
    starts = []
    for state, value in zip(system.states, _numeric_starts(system)):
        if value.free_symbols:
            raise DyncoError(f"the start of {state.name} is not a number once the "
                             "parameters are substituted", state.loc, _HINT)
        starts.append(FlatParameter(start_parameter(state.name), value, state.unit,
                                    f"where {state.name} starts", state.loc))
    return free + starts + dependent
