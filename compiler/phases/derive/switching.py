"""Switching functions at events, for the simulation target: `min`, `max`, `abs`, `sign`
and the comparisons in `if_else` conditions whose switching surface moves (depends on
states or time) are frozen on the branch chosen at the last event.

Switches are frozen in every block: explicit assignments, the entries of linear systems and
the inner assignments and residuals of torn loops, whose Newton iterations then solve on
the flags' branches; the indicators read the program's values, evaluated after the loops
are solved.

Each such surface gets a branch flag in a discrete slot (1: the indicator g was positive
at the last event) and events on g: a crossing rising through +eps sets the flag to 1,
falling through -eps to 0, with eps the experiment's absolute tolerance (closer to the
surface the integrator cannot tell its sides apart: the hysteresis keeps a model resting
on a kink, a damper at zero speed, from switching on rounding noise), so CVODE locates
every switch by root finding (a surface linear in time: one exactly
scheduled time event) and never steps across a kink. A switch whose arguments are
parameters, inputs and discrete variables only is constant between events and stays as
written (no event); so does everything inside noevent(...).
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace

import sympy
from sympy.core.relational import GreaterThan, LessThan, StrictGreaterThan, StrictLessThan

from dynco.compiler.ir.linear_system import LinearSystem
from dynco.compiler.ir.system import Block, ExplicitBlock, OdeSystem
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

    system: OdeSystem
    """The system with every moving switch of its blocks on its flag."""
    flags: list[str]
    """The flags' names (discrete slots after the discrete variables; not recorded); the
    simulation driver sets them at the start from their indicators' signs."""
    indicators: list[sympy.Expr]
    """Per flag, the indicator g (reading the assigned symbols)."""
    labels: list[str]
    inclusive: list[bool]
    """Per flag, whether its relation holds on the surface (`>=`, `<=`): the branch it
    takes there at the start, as a Modelica tool initialises (runtime_c/dy_events.c)."""

    @property
    def assignments(self) -> list[tuple[sympy.Symbol, sympy.Expr]]:
        """The explicit assignments in order, each switch on its flag."""
        return self.system.assignments


def frozen_switches(ode: OdeSystem) -> Switching | None:
    """The system with every moving switch frozen on a flag; None: no such switch."""
    steady = {symbol(p.name) for p in ode.parameters}
    steady |= {symbol(v.name) for v in ode.discrete_variables}
    if ode.discrete is not None:
        steady |= {symbol(s.name) for s in ode.discrete.states}
    freezer = _Freezer(steady, ode.loc, ode.locations)
    blocks = [freezer.block(block) for block in ode.blocks]
    if not freezer.indicators:
        return None
    return Switching(replace(ode, blocks=blocks), [f.name for f in freezer.flags],
                     freezer.indicators, freezer.labels, freezer.inclusive)


def switch_events(switching: Switching, values: dict[sympy.Symbol, sympy.Expr],
                  constant: set[sympy.Symbol], loc: SourceLoc, hysteresis: float
                  ) -> list[LocatedEvent]:
    """Per flag: an event setting it to 1 when its indicator rises through +hysteresis and
    one setting it to 0 when it falls through -hysteresis (root-found), in that order (the
    driver reads the indicator at the start as their mean; the rising one inclusive for a
    relation that holds on the surface); a surface rising in
    time has the one exact time event its slope allows. One falling in time keeps its
    root-found rising event: the flags start at 0 and the driver settles them by the
    events whose conditions hold at the start, so a flag whose indicator is positive then
    needs it (the slope keeps it from firing later)."""
    events = []
    for flag, indicator, label, inclusive in zip(switching.flags, switching.indicators,
                                                 switching.labels, switching.inclusive):
        g = indicator.xreplace(values)
        timed = {d: crossing_time(g, d, constant) for d in (1, -1)}
        directions = [1] if timed[1] is not None else [1, -1]
        events += [LocatedEvent(indicator if timed[d] is not None
                                else indicator - d * sympy.Float(hysteresis),
                                d, inclusive and d > 0 and timed[d] is None, timed[d],
                                [(flag, sympy.Integer(1 if d > 0 else 0))], False, label, loc,
                                switch=True)
                   for d in directions]
    return events


@dataclass
class _Freezer:
    steady: set[sympy.Symbol]
    """Symbols constant between events; an assigned symbol joins when its value is."""
    loc: SourceLoc
    """The model's: where a switch's equation is not known."""
    locations: dict[sympy.Symbol, SourceLoc]
    """Where the equation of each assigned or solved symbol is written."""
    flags: list[sympy.Symbol] = field(default_factory=list)
    indicators: list[sympy.Expr] = field(default_factory=list)
    labels: list[str] = field(default_factory=list)
    inclusive: list[bool] = field(default_factory=list)
    target: str = ""
    where: SourceLoc | None = None

    def block(self, block: Block) -> Block:
        """The block with its moving switches frozen, in evaluation order (a solved value
        is moving: the unknowns of linear systems and torn loops are never steady)."""
        if isinstance(block, ExplicitBlock):
            return ExplicitBlock([self.assign(sym, expr) for sym, expr in block.assignments])
        if isinstance(block, LinearSystem):
            self.target, self.where = block.label, block.loc
            return replace(block, matrix={k: self.freeze(e) for k, e in block.matrix.items()},
                           rhs=[self.freeze(e) for e in block.rhs])
        inner = [self.assign(sym, expr) for sym, expr in block.inner]
        self.target, self.where = f"the loop of {', '.join(block.labels)}", block.loc
        return replace(block, inner=inner, residuals=[self.freeze(r) for r in block.residuals])

    def assign(self, sym: sympy.Symbol, expr: sympy.Expr) -> tuple[sympy.Symbol, sympy.Expr]:
        self.target, self.where = sym.name, self.locations.get(sym)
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
        self.inclusive.append(isinstance(switch, (GreaterThan, LessThan)))
        where = self.where or self.loc
        self.labels.append(f"switch {text} in {self.target} ({where.in_generated_code()})")
        return flag
