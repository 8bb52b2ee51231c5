"""Switching functions at events, for the simulation target: `min`, `max`, `abs`, `sign`
and the comparisons in `if_else` conditions whose switching surface moves (depends on
states or time) are frozen on the branch chosen at the last event.

Each such surface gets a branch flag in a discrete slot (1: the indicator g was positive
at the last event) and events on g: a zero crossing rising sets the flag to 1, falling to
0, so CVODE locates every switch by root finding (a surface linear in time: one exactly
scheduled time event) and never steps across a kink. A switch whose arguments are
parameters, inputs and discrete variables only is constant between events and stays as
written (no event); so does everything inside noevent(...).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import sympy
from sympy.core.relational import GreaterThan, LessThan, StrictGreaterThan, StrictLessThan

from dynco.compiler.ir.system import OdeSystem
from dynco.dsl.expr import noevent, symbol
from dynco.dsl.source import SourceLoc
from dynco.features.events.ir import LocatedEvent
from dynco.features.events.timing import crossing_time

_GREATER = (StrictGreaterThan, GreaterThan)
_ORDERED = _GREATER + (StrictLessThan, LessThan)
_LABEL_CHARS = 60
"""Run-time messages quote a switch's expression up to this length."""


@dataclass
class Switching:
    """The frozen assignments and what the flags need."""

    assignments: list[tuple[sympy.Symbol, sympy.Expr]]
    """The system's assignments in order, each switch on its flag."""
    flags: list[str]
    """The flags' names (discrete slots after the discrete variables; not recorded); the
    simulation driver sets them at the start from their indicators' signs."""
    indicators: list[sympy.Expr]
    """Per flag, the indicator g (reading the assigned symbols)."""
    labels: list[str]


def frozen_switches(ode: OdeSystem) -> Switching | None:
    """The assignments with every moving switch frozen on a flag; None: no such switch."""
    steady = {symbol(p.name) for p in ode.parameters}
    steady |= {symbol(v.name) for v in ode.discrete_variables}
    if ode.discrete is not None:
        steady |= {symbol(s.name) for s in ode.discrete.states}
    freezer = _Freezer(steady, ode.loc)
    assignments = [freezer.assign(sym, expr) for sym, expr in ode.assignments]
    if not freezer.indicators:
        return None
    return Switching(assignments, [f.name for f in freezer.flags], freezer.indicators,
                     freezer.labels)


def switch_events(switching: Switching, values: dict[sympy.Symbol, sympy.Expr],
                  constant: set[sympy.Symbol], loc: SourceLoc) -> list[LocatedEvent]:
    """Per flag: an event setting it to 1 when its indicator rises through zero and one
    setting it to 0 when it falls; a surface rising in time has the one time event its
    slope allows. One falling in time keeps its root-found rising event: the flags start
    at 0 and the driver settles them by the events whose conditions hold at the start,
    so a flag whose indicator is positive then needs it (the slope keeps it from firing
    later)."""
    events = []
    for flag, indicator, label in zip(switching.flags, switching.indicators, switching.labels):
        g = indicator.xreplace(values)
        timed = {d: crossing_time(g, d, constant) for d in (1, -1)}
        directions = [1] if timed[1] is not None else [1, -1]
        events += [LocatedEvent(indicator, d, False, timed[d],
                                [(flag, sympy.Integer(1 if d > 0 else 0))], False, label, loc,
                                switch=True)
                   for d in directions]
    return events


@dataclass
class _Freezer:
    steady: set[sympy.Symbol]
    """Symbols constant between events; an assigned symbol joins when its value is."""
    loc: SourceLoc
    flags: list[sympy.Symbol] = field(default_factory=list)
    indicators: list[sympy.Expr] = field(default_factory=list)
    labels: list[str] = field(default_factory=list)
    target: str = ""

    def assign(self, sym: sympy.Symbol, expr: sympy.Expr) -> tuple[sympy.Symbol, sympy.Expr]:
        self.target = sym.name
        frozen = self.freeze(expr)
        if not self.moving(frozen):
            self.steady.add(sym)
        return sym, frozen

    def moving(self, expr: sympy.Basic) -> bool:
        return bool(expr.free_symbols - self.steady)

    def freeze(self, expr: sympy.Basic) -> sympy.Basic:
        """`expr` with its moving switches on flags, innermost first."""
        if expr.is_Atom or isinstance(expr, noevent) or not self.moving(expr):
            return expr
        args = [self.freeze(arg) for arg in expr.args]
        if isinstance(expr, _ORDERED):
            lhs, rhs = args
            return self.flag(lhs - rhs if isinstance(expr, _GREATER) else rhs - lhs, expr) > 0
        if isinstance(expr, (sympy.Min, sympy.Max)):
            return self.extremum(expr, args)
        if isinstance(expr, sympy.Abs):
            return sympy.Piecewise((args[0], self.flag(args[0], expr) > 0), (-args[0], True))
        if isinstance(expr, sympy.sign):
            return sympy.Piecewise((1, self.flag(args[0], expr) > 0), (-1, True))
        return expr.func(*args) if args != list(expr.args) else expr

    def extremum(self, expr: sympy.Expr, args: list[sympy.Expr]) -> sympy.Expr:
        """min/max of several arguments as a chain of frozen pairwise choices."""
        smaller = isinstance(expr, sympy.Min)
        chosen = args[0]
        for other in args[1:]:
            if not (self.moving(chosen) or self.moving(other)):
                chosen = expr.func(chosen, other)
                continue
            keep = other - chosen if smaller else chosen - other
            chosen = sympy.Piecewise((chosen, self.flag(keep, expr) > 0), (other, True))
        return chosen

    def flag(self, indicator: sympy.Expr, switch: sympy.Basic) -> sympy.Symbol:
        """The flag of a surface, one per indicator."""
        if indicator in self.indicators:
            return self.flags[self.indicators.index(indicator)]
        flag = symbol(f"_switch{len(self.flags)}")
        text = str(switch)
        if len(text) > _LABEL_CHARS:
            text = text[:_LABEL_CHARS - 3] + "..."
        self.flags.append(flag)
        self.indicators.append(indicator)
        self.labels.append(f"switch {text} in {self.target} ({self.loc.in_generated_code()})")
        return flag
