"""Lowering of delay(e, T[, T_max]) as a model's expressions are renamed: e becomes a
variable of its own (the delay line's input, which the targets record after each step)
and the call the read delayed(k, T) of line k (dsl/delays.py)."""
from __future__ import annotations

from dataclasses import replace
from typing import Callable

import sympy

from dynco.compiler.ir.flat import FlatModel, FlatVariable
from dynco.dsl.delays import delayed, input_name
from dynco.dsl.expr import delay
from dynco.dsl.source import SourceLoc
from dynco.features.delays.ir import DelayLine


def with_delays(rename: Callable, flat: FlatModel, loc: SourceLoc) -> Callable:
    """`rename`, then every delay call replaced by the read of a new delay line of `flat`
    (inner calls first: a delay of a delay reads a line whose input reads another)."""
    def replace(expr):
        expr = rename(expr)
        if not isinstance(expr, sympy.Basic) or not expr.has(delay):
            return expr
        return expr.replace(lambda e: isinstance(e, delay), lambda e: _line(flat, e, loc))
    return replace


def _line(flat: FlatModel, call: sympy.Expr, loc: SourceLoc) -> sympy.Expr:
    value, time, *rest = call.args
    index = len(flat.delays)
    name = input_name(index)
    # recorded (not an alias): structure then keeps its value, eliminated or assigned
    flat.variables[name] = FlatVariable(name, value, None, f"the input of {call}", loc,
                                        definition=f"the delayed value in {call}")
    flat.delays.append(DelayLine(name, time, rest[0] if rest else None,
                                 str(call).replace("**", "^")))
    return delayed(sympy.Integer(index), time)



def locate_inputs(flat: FlatModel) -> None:
    """Each line's input where its first reader is written (an equation, a variable or an
    output), for the messages about it."""
    readers = [(eq.lhs - eq.rhs, eq.loc) for eq in flat.equations]
    readers += [(item.expr, item.loc) for item in (*flat.variables.values(),
                                                   *flat.outputs.values())
                if item.expr is not None]
    located: set[str] = set()
    for expr, loc in readers:
        for call in expr.atoms(delayed):
            name = input_name(int(call.args[0]))
            if name not in located:
                located.add(name)
                flat.variables[name] = replace(flat.variables[name], loc=loc)
