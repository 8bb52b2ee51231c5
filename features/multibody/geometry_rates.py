"""Rates of the model's variables and inputs that frame geometry uses (docs/multibody.md).

A frame's offset or angle may be a variable (a telescoping link's length, a steering
angle) or an input. Its velocity and acceleration need the first and second rates:

* a variable defined by an expression: the chain rule through its definition, down to
  coordinates (whose rates are the speeds or the kinematics' unknowns), parameters,
  inputs and time; a connected input of a component is such a variable (its source);
* an input left unconnected is held (zero-order hold, as the embedded loop and the FMU
  feed it): between the instants it is set its rate is zero, so the geometry moves in
  steps, without velocity.

A variable solved from an equation, or defined from speeds or other states, has no rate
known before the accelerations: a located error at the frame.
"""
from __future__ import annotations

from typing import Callable

import sympy

from dynco.compiler.ir.flat import FlatModel
from dynco.dsl.expr import derivatives_in, symbol
from dynco.dsl.source import DyncoError
from dynco.features.multibody import ir as mb

Rate = Callable[[sympy.Expr], sympy.Expr]


class GeometryRates:
    """d/dt of the variables in frame geometry, by the chain rule through definitions."""

    def __init__(self, flat: FlatModel, system: mb.MultibodyIR, internal: str) -> None:
        self.flat = flat
        self.system = system
        self.variables = {symbol(n): v for n, v in flat.variables.items()
                          if not n.startswith(internal)}
        self.moving = {symbol(n) for n in flat.states} | {symbol(n) for n in system.speeds}
        self.rates: dict[sympy.Symbol, sympy.Expr] = {}

    def check(self, frame: mb.Frame) -> None:
        """Every variable the frame's geometry uses reaches a rate: raise at the frame."""
        exprs = [r.angle for r in frame.rotations] + list(frame.translation)
        pending = set().union(*(e.free_symbols for e in exprs)) & self.variables.keys()
        seen: set[sympy.Symbol] = set()
        while pending:
            sym = pending.pop()
            seen.add(sym)
            variable = self.variables[sym]
            coordinates = {symbol(c) for c in self.system.coordinates}
            if variable.expr is None or derivatives_in(variable.expr):
                raise DyncoError(
                    f"the geometry of frame {frame.name} uses {sym}, which is solved from an "
                    "equation: its rate is not known before the accelerations", frame.loc,
                    f"define {sym} by `expr:` of coordinates, parameters, inputs and time")
            moving = (variable.expr.free_symbols & self.moving) - coordinates
            if moving:
                raise DyncoError(
                    f"the geometry of frame {frame.name} uses {sym}, which depends on "
                    f"{', '.join(sorted(map(str, moving)))}: its rate would need their "
                    "derivatives", frame.loc,
                    "frame geometry may follow coordinates, parameters, inputs, time and "
                    "variables of those; make a moving part a coordinate with a speed")
            pending |= (variable.expr.free_symbols & self.variables.keys()) - seen

    def rate_terms(self, expr: sympy.Expr, rate: Rate) -> sympy.Expr:
        """The part of d/dt expr that comes through the variables in it."""
        total = sympy.Integer(0)
        for sym in expr.free_symbols & self.variables.keys():
            if sym not in self.rates:
                self.rates[sym] = rate(self.variables[sym].expr)
            total += sympy.diff(expr, sym) * self.rates[sym]
        return total
