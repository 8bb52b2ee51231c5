"""The derived code blocks: straight-line code per generated function, and the program of
numerical solves (linear systems, Newton iterations of torn loops), ready for a target's
printer."""
from __future__ import annotations

from dataclasses import dataclass, field

import sympy

from dynco.compiler.ir.flat import FlatParameter, FlatState
from dynco.compiler.ir.layout import Layout
from dynco.compiler.ir.linear_system import CHOLESKY, LinearSystem
from dynco.compiler.ir.system import DiscreteSchedule, TornBlock
from dynco.features.delays.ir import DelayLine
from dynco.features.events.ir import LocatedEvent
from dynco.dsl.ir import model as ir
from dynco.dsl.source import SourceLoc


@dataclass
class CodeBlock:
    """Straight-line code: shared temporaries, then one expression per result slot."""

    temporaries: list[tuple[sympy.Symbol, sympy.Expr]]
    results: list[tuple[int, sympy.Expr]]
    """(slot, expression): slot indexes the function's output array."""
    in_order: bool = False
    """The terms and factors print as they stand (the CasADi path's algorithm, already in
    evaluation order), not sorted as sympy sorts them, which costs more than the rest of
    printing."""


@dataclass(frozen=True)
class JacobianPattern:
    """The structural nonzeros of an n x n Jacobian by compressed sparse columns: the rows
    of column j, ascending, are rows[column_start[j]:column_start[j + 1]]; nonzero k of
    that order is the k-th value the simulation target's Jacobian writes."""

    n: int
    column_start: tuple[int, ...]
    rows: tuple[int, ...]

    @property
    def nnz(self) -> int:
        return len(self.rows)

    @property
    def lower_bandwidth(self) -> int:
        """The largest row - col of a nonzero (0 for an upper triangle)."""
        return max((self.rows[k] - j for j in range(self.n)
                    for k in range(self.column_start[j], self.column_start[j + 1])), default=0)

    @property
    def upper_bandwidth(self) -> int:
        """The largest col - row of a nonzero."""
        return max((j - self.rows[k] for j in range(self.n)
                    for k in range(self.column_start[j], self.column_start[j + 1])), default=0)


@dataclass
class EventCode:
    """The events' code, from the current t, x, p and d (the layout's DISCRETE slots)."""

    events: list[LocatedEvent]
    indicators: CodeBlock
    """Slot k: the zero-crossing indicator of event k."""
    times: CodeBlock
    """Slot k: the instant of time event k, from p and d (state events have none)."""
    actions: list[CodeBlock]
    """Per event, slot j: the new value of its j-th assignment's target (pre() inside)."""


@dataclass
class DelayCode:
    """The delay lines' code (features/delays): what each records after a step, from the
    current t, x, p (and d), and how far back each reads."""

    lines: list[DelayLine]
    inputs: CodeBlock
    """Slot k: the input of line k."""
    times: CodeBlock
    """Slot k: T of line k; slot n + k: its T_max (T where none is written); from p."""


@dataclass
class SolveStep:
    """Fill A (column-major, zeroed first) and b from `entries`, solve, store the solution.

    Slots of `entries`: row + n * col for A, n * n + i for b[i].
    """

    system: LinearSystem
    entries: CodeBlock
    solution: list[int]
    """The value slot of each unknown."""

    @property
    def cholesky(self) -> bool:
        return self.system.method == CHOLESKY


@dataclass
class AssignStep:
    statements: list[tuple[sympy.Symbol | int, sympy.Expr]]
    """In order of need: a shared temporary (a symbol) or a value slot, and its value."""


@dataclass
class NewtonStep:
    """Solve a torn loop by damped Newton (runtime_c/dy_newton.h) from the last solution.

    Its residual function sets the tearing variables' value slots to the iterate z, runs
    `inner`, and computes `residuals` (slot i: F_i) and, on request, `jacobian` (slot
    row + m * col: dF_row/dz_col); the last call, at the solution, leaves every value of
    the loop in its slot."""

    block: TornBlock
    index: int
    """Which torn loop of the model: its guesses in the loops' memory, its message."""
    tearing: list[int]
    """The value slot of each tearing variable."""
    inner: AssignStep
    residuals: CodeBlock
    jacobian: CodeBlock
    start: CodeBlock
    """The first guesses from the parameters (slot i: tearing variable i)."""
    offset: int
    """Where the loop's guesses start in the memory all loops share."""

    @property
    def size(self) -> int:
        return len(self.tearing)


Step = AssignStep | SolveStep | NewtonStep


@dataclass
class Program:
    n_values: int
    steps: list[Step]
    slots: dict[sympy.Symbol, int]
    """The value slot of every assigned symbol and every unknown of a system."""

    @property
    def newton_steps(self) -> list[NewtonStep]:
        return [step for step in self.steps if isinstance(step, NewtonStep)]

    @property
    def n_guesses(self) -> int:
        """The reals all torn loops keep between calls: their last solutions."""
        return sum(step.size for step in self.newton_steps)


@dataclass
class ImplicitCode:
    """IDA's residual F(t, x, x') = 0 in the unknowns x (the layout's STATE slots), the
    first n_differential of them differential, and its Jacobian dF/dx + cj dF/dx'."""

    n_differential: int
    residual: CodeBlock
    jacobian: CodeBlock
    """Dense, column-major: slots row + n*col of the structurally nonzero entries; the
    symbol CJ stands for IDA's cj."""
    pattern: JacobianPattern
    declared: list[bool]
    """Per unknown: its start value is declared and may be overridden by the constraints."""
    reduced: bool = False
    """From index reduction: the algebraic unknowns stay out of IDA's error test."""


@dataclass
class DerivedModel:
    name: str
    doc: str
    loc: SourceLoc
    states: list[FlatState]
    parameters: list[FlatParameter]
    n_free: int
    column_names: list[str]
    n_outputs: int
    """The first n_outputs columns are the top-level outputs."""
    dependent: list[tuple[int, sympy.Expr]]
    """(parameter index, value) evaluated in order after the free parameters are set."""
    start: CodeBlock
    rhs: CodeBlock
    jacobian: CodeBlock
    """Slots are column-major indices row + n*col of the structurally nonzero entries."""
    columns: CodeBlock
    experiment: ir.Experiment
    layout: Layout
    """Where every target stores each symbol the code blocks read."""
    program: Program | None = None
    """Set when linear systems or torn loops are solved numerically: rhs, columns and the
    Jacobian then read the program's values."""
    analytic_jacobian: bool = True
    """False: `jacobian` is empty and the solver differences rhs (models that solve linear
    systems at run time, or torn loops of many tearing variables)."""
    discrete: DiscreteSchedule | None = None
    """Sampled blocks; their states are the layout's DISCRETE slots."""
    discrete_start: CodeBlock | None = None
    """Start values from the parameters of every DISCRETE slot j: the sampled states,
    then the discrete variables of events."""
    discrete_update: CodeBlock | None = None
    """Next values of all discrete states from the current t, x, p (slot j: state j)."""
    implicit: ImplicitCode | None = None
    """Set for a DAE on IDA: `start` then holds the guesses of every unknown, and rhs and
    jacobian are empty."""
    events: EventCode | None = None
    column_units: list[str | None] = field(default_factory=list)
    """The unit (SI) of each column, None where none is declared."""
    jacobian_pattern: JacobianPattern | None = None
    """Where `jacobian` writes, by compressed sparse columns (None: no analytic Jacobian,
    or a DAE, whose pattern is `implicit.pattern`)."""
    delays: DelayCode | None = None
