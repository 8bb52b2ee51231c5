"""ModelIR: the hierarchical model as written, with source locations kept."""
from __future__ import annotations

from dataclasses import dataclass, field

import sympy

from dynco.dsl.expr import names_in
from dynco.dsl.ir.analysis import LyapunovSection, OperatingPoint
from dynco.features.blocks.ir import LinearBlock
from dynco.features.noise.ir import NoiseSignal
from dynco.features.tables.ir import Table
from dynco.dsl.ir.embedded import EmbeddedSection
from dynco.dsl.resolve import Resolution
from dynco.dsl.source import SourceLoc
from dynco.features.events.ir import EventsIR
from dynco.features.multibody.ir import MultibodyIR
from dynco.features.ports.ir import Port, PortConnection


@dataclass
class Parameter:
    name: str
    value: sympy.Expr
    unit: str | None
    doc: str
    loc: SourceLoc


@dataclass
class Input:
    """A signal the model receives; `value` (if any) is held when it is not connected."""

    name: str
    value: sympy.Expr | None
    unit: str | None
    doc: str
    loc: SourceLoc


@dataclass
class State:
    name: str
    start: sympy.Expr
    unit: str | None
    doc: str
    loc: SourceLoc
    nominal: float = 1.0
    """Typical magnitude: the solver's absolute tolerance for the state is atol * nominal."""


@dataclass
class Variable:
    """An algebraic unknown: defined by `expr`, or solved from the equations when None."""

    name: str
    expr: sympy.Expr | None
    unit: str | None
    doc: str
    loc: SourceLoc
    start: sympy.Expr | None = None
    """The first guess of a solved variable that a nonlinear loop is torn at."""


@dataclass
class Output:
    name: str
    expr: sympy.Expr
    unit: str | None
    loc: SourceLoc


@dataclass
class Equation:
    lhs: sympy.Expr
    rhs: sympy.Expr
    text: str
    loc: SourceLoc


@dataclass
class Override:
    """A value given to a component's parameter or state start by its parent."""

    value: sympy.Expr
    loc: SourceLoc


@dataclass
class Component:
    name: str
    model: "ModelIR"
    parameters: dict[str, Override]
    starts: dict[str, Override]
    loc: SourceLoc


@dataclass
class Connection:
    """`source -> target`: target is a component input, source any signal in scope."""

    source: str
    target: str
    loc: SourceLoc


@dataclass
class Experiment:
    stop_time: float = 1.0
    rtol: float = 1e-6
    atol: float = 1e-8
    output_interval: float | None = None
    solver: str = "bdf"
    max_step: float | None = None
    """Largest solver step, so that short road obstacles or pulses are not stepped over."""
    linear_solver: str = "auto"
    """One of LINEAR_SOLVERS (dsl/ir/solvers.py): auto picks by size and sparsity at run time."""


@dataclass
class DiscreteClock:
    """A `discrete:` block: states sampled every `period` seconds, held in between."""

    name: str
    period: float
    states: dict[str, State]
    updates: dict[str, "Equation"]
    """state name -> Equation(symbol(state), next value, text, loc)."""
    loc: SourceLoc
    period_loc: SourceLoc


@dataclass
class ModelIR:
    name: str
    loc: SourceLoc
    doc: str = ""
    parameters: dict[str, Parameter] = field(default_factory=dict)
    inputs: dict[str, Input] = field(default_factory=dict)
    states: dict[str, State] = field(default_factory=dict)
    variables: dict[str, Variable] = field(default_factory=dict)
    outputs: dict[str, Output] = field(default_factory=dict)
    equations: list[Equation] = field(default_factory=list)
    components: dict[str, Component] = field(default_factory=dict)
    connections: list[Connection] = field(default_factory=list)
    ports: dict[str, Port] = field(default_factory=dict)
    """Physical ports (features/ports/ir.py), each a potential and a flow variable."""
    port_connections: list[PortConnection] = field(default_factory=list)
    """The acausal `a -- b` lines of `connect:`."""
    experiment: Experiment = field(default_factory=Experiment)
    sources: tuple[str, ...] = ()
    """Every file the model was read from, itself first (for build caching)."""
    resolutions: tuple[Resolution, ...] = ()
    """How every component name in those files resolved (for build caching)."""
    multibody: MultibodyIR | None = None
    embedded: EmbeddedSection | None = None
    """Defaults of the embedded target (dsl/ir/embedded.py)."""
    lyapunov: LyapunovSection | None = None
    """A candidate Lyapunov function for `dynco analyze` (dsl/ir/analysis.py)."""
    operating_points: dict[str, OperatingPoint] = field(default_factory=dict)
    discrete: dict[str, DiscreteClock] = field(default_factory=dict)
    """Sampled blocks (docs/model-format.md, `discrete`)."""
    blocks: dict[str, LinearBlock] = field(default_factory=dict)
    """Linear transfer-function and state-space blocks (features/blocks/ir.py)."""
    events: EventsIR = field(default_factory=EventsIR)
    """Discrete variables and `when` clauses (features/events/ir.py)."""
    noise: dict[str, NoiseSignal] = field(default_factory=dict)
    """Band-limited random signals (features/noise/ir.py)."""
    tables: dict[str, Table] = field(default_factory=dict)
    """Lookup tables (features/tables/ir.py)."""

    def outputs_used(self) -> dict[str, set[str]]:
        """For each output, the other outputs its expression uses."""
        return {name: names_in(out.expr) & self.outputs.keys()
                for name, out in self.outputs.items()}

    def discrete_states(self) -> dict[str, State]:
        """Every discrete state of every clock of this model, by local name."""
        return {name: st for clock in self.discrete.values() for name, st in clock.states.items()}

    def signal_names(self) -> dict[str, SourceLoc]:
        """Every name this model declares, with where it was declared."""
        names: dict[str, SourceLoc] = {}
        for table in (self.parameters, self.inputs, self.states, self.variables,
                      self.outputs, self.components, self.ports):
            names.update({name: item.loc for name, item in table.items()})
        if self.multibody is not None:
            names.update(self.multibody.signal_names())
        names.update({name: st.loc for name, st in self.discrete_states().items()})
        names.update({b.output: b.output_loc for b in self.blocks.values()})
        names.update({name: signal.loc for name, signal in self.noise.items()})
        names.update({name: table.loc for name, table in self.tables.items()})
        names.update(self.events.signal_names())
        return names
