"""Checks of every delay(e, T[, T_max]): T and T_max constant (numbers and parameters of
the model) and positive where their values are known here, T_max no less than T."""
from __future__ import annotations

import sympy

from dynco.dsl.expr import TIME, delay, symbol
from dynco.dsl.ir.model import ModelIR
from dynco.dsl.source import DyncoError, SourceLoc

_HINT = ("the delay time is a constant: a positive number or an expression of parameters "
         "(a varying delay is not supported)")


def check_delays(model: ModelIR, expr: sympy.Basic, loc: SourceLoc, what: str) -> None:
    for call in sorted(expr.atoms(delay), key=str):
        times = call.args[1:]
        for time in times:
            _require_constant(model, time, call, loc, what)
        values = [_value(model, time) for time in times]
        for time, value in zip(times, values):
            if value is not None and value <= 0:
                raise DyncoError(f"the delay time {time} of {_shown(call)} in {what} is "
                                 f"{value:g}; it must be positive", loc, _HINT)
        if len(values) == 2 and None not in values and values[0] > values[1]:
            raise DyncoError(f"{_shown(call)} in {what}: the delay {values[0]:g} exceeds "
                             f"the maximum delay {values[1]:g}", loc,
                             "the third argument bounds the delay: make it at least T")


def _require_constant(model: ModelIR, time: sympy.Expr, call, loc: SourceLoc,
                      what: str) -> None:
    if time.has(delay) or time.has(TIME):
        raise DyncoError(f"the delay time of {_shown(call)} in {what} varies in time",
                         loc, _HINT)
    varying = sorted(s.name for s in time.free_symbols if s.name not in model.parameters)
    if varying:
        raise DyncoError(f"the delay time of {_shown(call)} in {what} uses "
                         f"{', '.join(varying)}, which is not a parameter of {model.name}",
                         loc, _HINT)


def _value(model: ModelIR, expr: sympy.Expr, depth: int = 0) -> float | None:
    """The value of a constant from the parameters' own values; None where one is not
    known here (a parameter set by a component's override, or a circle)."""
    if not isinstance(expr, sympy.Basic):
        return float(expr)
    if depth > 50:
        return None
    values = {}
    for s in expr.free_symbols:
        value = _value(model, model.parameters[s.name].value, depth + 1) \
            if s.name in model.parameters and model.parameters[s.name].value is not None \
            else None
        if value is None:
            return None
        values[symbol(s.name)] = sympy.Float(value)
    number = expr.xreplace(values).evalf()
    return float(number) if number.is_Number else None


def _shown(call: sympy.Expr) -> str:
    return str(call).replace("**", "^")
