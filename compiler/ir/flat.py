"""The flat model: one namespace of dotted names, components and connections expanded."""
from __future__ import annotations

from dataclasses import dataclass, field

import sympy

from dynco.compiler.ir.linear_system import LinearSystem
from dynco.dsl.ir import model as ir
from dynco.dsl.source import SourceLoc
from dynco.features.delays.ir import DelayLine
from dynco.features.events.ir import EventsIR, LocatedEvent
from dynco.features.multibody.ir import MultibodyIR


@dataclass
class FlatParameter:
    name: str
    value: sympy.Expr
    """A number for a free parameter, an expression of other parameters otherwise."""
    unit: str | None
    doc: str
    loc: SourceLoc
    is_input: bool = False
    """An unconnected input, held at `value` in simulation (the u of a linearisation)."""

    @property
    def free(self) -> bool:
        return not self.value.free_symbols


FlatState = ir.State
"""A flat state is a State under its dotted name."""


@dataclass
class FlatVariable:
    """An algebraic unknown; `alias` ones (component inputs and outputs) are not written out."""

    name: str
    expr: sympy.Expr | None
    unit: str | None
    doc: str
    loc: SourceLoc
    alias: bool = False
    definition: str = ""
    """What defines it, for messages (a connected input: its connect line); default
    "the definition of <name>"."""
    start: sympy.Expr | None = None
    """The first guess when a nonlinear loop is torn at this variable (default 0)."""


FlatOutput = ir.Output
"""A flat output, equation or discrete block (below) is the one read, in dotted names."""
FlatEquation = ir.Equation
FlatClock = ir.DiscreteClock
"""Its states and updates are flattened too (updates: dotted state name ->
FlatEquation(symbol(state), next value, text, loc))."""


@dataclass
class FlatModel:
    name: str
    doc: str
    loc: SourceLoc
    parameters: dict[str, FlatParameter] = field(default_factory=dict)
    states: dict[str, FlatState] = field(default_factory=dict)
    variables: dict[str, FlatVariable] = field(default_factory=dict)
    outputs: dict[str, FlatOutput] = field(default_factory=dict)
    equations: list[FlatEquation] = field(default_factory=list)
    experiment: ir.Experiment = field(default_factory=ir.Experiment)
    multibody: MultibodyIR | None = None
    """Every component's multibody section under prefixed names, merged; the multibody
    phase (features/multibody/phase.py) turns it into equations and linear systems."""
    linear_systems: list[LinearSystem] = field(default_factory=list)
    """Derivatives determined by numerically solved linear systems (from the multibody
    phase)."""
    discrete: list[FlatClock] = field(default_factory=list)
    """Every discrete block of every component (phases.structure.discrete schedules them)."""
    events: EventsIR = field(default_factory=EventsIR)
    """Every component's discrete variables and events under dotted names (the events
    phase, features/events/phase.py, turns them into indicators and actions)."""
    located_events: list[LocatedEvent] = field(default_factory=list)
    """One per event, in declaration order (from the events phase)."""
    delays: list[DelayLine] = field(default_factory=list)
    """Every delay() call, replaced by the read of its line (features/delays/flatten.py)."""
    parts: dict[str, tuple[SourceLoc, str]] = field(default_factory=dict)
    """Per top-level component: the line that instantiates it, and its model's file (for
    an error inside a library part, located at the user's line)."""

