"""The equation system after structure analysis: what every target and analysis reads.

x' = f(t, x, p) as blocks in evaluation order: explicit assignments, linear systems solved
numerically and torn nonlinear loops solved by Newton's method in between; the sampled
blocks on one schedule.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import sympy

from dynco.compiler.ir.flat import FlatParameter, FlatState
from dynco.compiler.ir.linear_system import LinearSystem
from dynco.dsl.expr import symbol
from dynco.dsl.ir import model as ir
from dynco.dsl.source import DyncoWarning, SourceLoc
from dynco.features.delays.ir import DelayLine
from dynco.features.events.ir import DiscreteVariable, LocatedEvent


@dataclass
class DiscreteSchedule:
    base_period: float
    states: list[FlatState]
    every: list[int]
    """Per state: base periods between its updates."""
    updates: list[sympy.Expr]
    """Per state: its next value, in terms of the current values."""
    loc: SourceLoc
    """Where the first discrete block is declared."""


@dataclass
class ExplicitBlock:
    """Unknowns computed one after another, each from those before it."""

    assignments: list[tuple[sympy.Symbol, sympy.Expr]]


@dataclass
class TornBlock:
    """A nonlinear algebraic loop, torn: given guesses of the tearing variables, the inner
    assignments compute the other unknowns one after another, and the residuals, zero at
    the solution, are what Newton's method drives to zero by changing the guesses."""

    tearing: list[sympy.Symbol]
    inner: list[tuple[sympy.Symbol, sympy.Expr]]
    """In evaluation order, each from the tearing variables and those before it."""
    residuals: list[sympy.Expr]
    """One per tearing variable: lhs - rhs of the equations left over."""
    start: list[sympy.Expr]
    """The first guess of each tearing variable, from parameters."""
    labels: list[str]
    """The unknowns of the loop as the model names them, for messages."""
    locs: list[SourceLoc]
    """Where each of the loop's equations is written, the first being the block's place."""

    @property
    def loc(self) -> SourceLoc:
        return self.locs[0]


Block = ExplicitBlock | LinearSystem | TornBlock
"""A LinearSystem block determines its derivatives numerically: they have no assignment;
a TornBlock determines its unknowns by Newton's method at run time."""


@dataclass
class ImplicitSystem:
    """F(t, y, y') = 0 for IDA: residuals in the unknowns y, of which the first
    len(derivatives) are differential (their derivative symbols stand in the residuals)
    and the rest algebraic."""

    unknowns: list[sympy.Symbol]
    derivatives: list[sympy.Symbol]
    """The derivative symbol of each differential unknown."""
    residuals: list[sympy.Expr]
    guesses: list[sympy.Expr]
    """Per unknown: its start value (declared, else 0), from the parameters; IDACalcIC
    makes the algebraic ones consistent."""
    declared: list[bool]
    """Per unknown: whether its guess is a declared start value the constraints may
    override (a warning at run time if they do)."""
    definitions: dict[sympy.Symbol, sympy.Expr]
    """The defined variables in terms of the unknowns, for the recorded columns."""
    reduced: bool = False
    """Index reduction made it: the algebraic unknowns (dummy derivatives, demoted states)
    follow from the states by the constraints and are left out of IDA's error test."""


@dataclass
class OdeSystem:
    """x' = f(t, x, p): the blocks, evaluated in order, give every derivative."""

    name: str
    doc: str
    loc: SourceLoc
    states: list[FlatState]
    parameters: list[FlatParameter]
    """Free parameters first (declaration order), then dependent ones in evaluation order."""
    blocks: list[Block]
    """In evaluation order."""
    derivatives: list[sympy.Symbol]
    """The symbol that holds der(x) for each state, in state order."""
    outputs: list[tuple[str, sympy.Expr]]
    """The top-level outputs y = h(t, x, p), by name."""
    variables: list[str]
    """The algebraic variables that are recorded (not the aliases of component inputs and
    outputs, nor port variables): assigned, solved, or eliminated as an alias."""
    experiment: ir.Experiment
    discrete: DiscreteSchedule | None = None
    """The sampled blocks; their states are known symbols here, like parameters."""
    discrete_variables: list[DiscreteVariable] = field(default_factory=list)
    """Changed only by events; known symbols here too."""
    events: list[LocatedEvent] = field(default_factory=list)
    units: dict[str, str | None] = field(default_factory=dict)
    """The declared unit (SI) of every top-level output and algebraic variable."""
    implicit: ImplicitSystem | None = None
    """Set when the model is simulated by IDA: the blocks are then empty, `states` are
    the declared ones (for the recorded columns), and this holds the residuals."""
    warnings: list[DyncoWarning] = field(default_factory=list)
    """What the front doors print, e.g. start values the constraints override."""
    aliases: dict[str, sympy.Expr] = field(default_factory=dict)
    """Recorded variables eliminated as aliases: each is plus or minus another symbol, or 0."""
    locations: dict[sympy.Symbol, SourceLoc] = field(default_factory=dict)
    delays: list[DelayLine] = field(default_factory=list)
    """The delay lines (features/delays): their inputs are variables of the system."""
    """Where the equation (or definition) that determines each unknown is written, for
    messages that name an equation (the switches' events)."""

    @property
    def assignments(self) -> list[tuple[sympy.Symbol, sympy.Expr]]:
        """Every explicit assignment, in evaluation order."""
        return [a for b in self.blocks if isinstance(b, ExplicitBlock) for a in b.assignments]

    @property
    def linear_systems(self) -> list[LinearSystem]:
        return [b for b in self.blocks if isinstance(b, LinearSystem)]

    @property
    def torn_blocks(self) -> list[TornBlock]:
        return [b for b in self.blocks if isinstance(b, TornBlock)]

    @property
    def signal_units(self) -> dict[str, str | None]:
        """The declared unit (SI) of every signal a simulation records: the outputs and
        algebraic variables, the states (sampled ones too) and the discrete variables."""
        units = dict(self.units)
        sampled = self.discrete.states if self.discrete is not None else []
        units.update({s.name: s.unit for s in [*self.states, *sampled, *self.discrete_variables]})
        return units


def derivative_symbol(state: str) -> sympy.Symbol:
    """The symbol standing for der(state) once equations are solved."""
    return symbol(f"der({state})")
