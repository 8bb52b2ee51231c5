"""The range of one parameter over which the linearised loop is stable.

Routh-Hurwitz on the characteristic polynomial, symbolic in the parameter, when its
coefficients are rational in it (and the equilibrium does not move with it); otherwise a
search over a logarithmic grid with bisection. Either way every interval is checked
against the eigenvalues of A at a point inside it, and every boundary just inside and
just outside.
"""
from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import dataclass, field
from typing import Callable

import numpy as np
import scipy.linalg
import sympy

from dynco.compiler.analysis.equilibrium import Equilibrium, find_equilibrium
from dynco.compiler.analysis.jacobian import jacobians, state_matrix_function
from dynco.compiler.analysis.system import ClosedLoop, exact, model_file, resolve_parameter, \
    without_closed_form
from dynco.dsl.expr import TIME, symbol
from dynco.dsl.source import DyncoError

ROUTH = "routh-hurwitz"
_S = sympy.Symbol("s")
SEARCH = "numeric search"
MAX_ROUTH_ORDER = 12
_GRID_DECADES = 8
_GRID_POINTS_PER_DECADE = 12
_BISECTIONS = 80
_TRUST_FACTOR = 100.0
"""An eigenvalue's real part decides stability only when it exceeds this many times its
rounding bound, condition number x machine epsilon x |A| (Wilkinson)."""
_VERIFY_OFFSET = 1e-4
"""Verification points lie this far inside and outside a limit, relative to its scale."""
DEFAULT_TIME_BUDGET = 120.0
"""Seconds the numeric search may take (a few hundred eigenvalue tests, each with an
equilibrium solve when the operating point moves; minutes on switching models)."""
_PROGRESS_SECONDS = 2.0
"""A progress line at most this often."""
Progress = Callable[[str], None]


@dataclass
class StabilityLimit:
    parameter: str
    nominal: float
    method: str
    intervals: list[tuple[float, float]]
    """Open intervals of the parameter where every pole has a negative real part."""
    conditions: list[str] = field(default_factory=list)
    """The Routh conditions (first column > 0), as inequalities in the parameter."""
    characteristic_polynomial: str | None = None
    verified: bool = False
    searched: tuple[float, float] | None = None
    """For the numeric search: the range searched (limits at its ends are not limits)."""
    note: str | None = None
    """Why the symbolic method was not tried, when it was not."""
    distrusted: str | None = None
    """For the numeric search: where the eigenvalues could not decide, and what was left
    out because of it."""

    @property
    def nominal_interval(self) -> tuple[float, float] | None:
        for low, high in self.intervals:
            if low < self.nominal < high:
                return low, high
        return None


def stability_limit(loop: ClosedLoop, equilibrium: Equilibrium, name: str,
                    time_budget: float = DEFAULT_TIME_BUDGET,
                    progress: Progress | None = None,
                    search_range: tuple[float, float] | None = None) -> StabilityLimit:
    """Where the loop linearised at `equilibrium` is stable, as `name` varies (within
    `search_range`, when given); a numeric search stops after `time_budget` seconds with an
    error saying what it found so far, and reports how far it is to `progress`."""
    flat_name = resolve_parameter(loop.ode, name, model_file(loop.model), free_only=True)
    parameter = symbol(flat_name)
    nominal = loop.values[parameter]
    if not loop.states:
        raise DyncoError("the model has no states, so no stability limit", loop.ode.loc)
    def clock() -> _Clock:  # started when the search starts
        return _Clock(time_budget, progress or (lambda _line: None), parameter.name)
    reason = without_closed_form(loop)
    if reason is not None:
        moving = not _stays_an_equilibrium(loop, equilibrium, parameter)
        result = _search(loop, equilibrium, parameter, nominal, moving, clock(), search_range)
        result.note = f"Routh-Hurwitz not tried: {reason}"
        return result
    general = jacobians(frozen_switching(loop, equilibrium))["A"]
    moving = equilibrium.exact is None and general.free_symbols & (
        set(loop.states) | set(loop.inputs) | {TIME}) and \
        not _stays_an_equilibrium(loop, equilibrium, parameter)
    if not moving and general.shape[0] <= MAX_ROUTH_ORDER:
        result = _routh(loop, equilibrium, general, parameter, nominal)
        if result is not None:
            return _within(result, search_range)
    return _search(loop, equilibrium, parameter, nominal, moving, clock(), search_range)


def _within(result: StabilityLimit, search_range: tuple[float, float] | None
            ) -> StabilityLimit:
    """The exact intervals cut to the range asked for."""
    if search_range is None:
        return result
    low, high = search_range
    result.intervals = [(max(a, low), min(b, high)) for a, b in result.intervals
                        if a < high and b > low]
    result.searched = search_range
    return result


_SWITCHING = (sympy.Min, sympy.Max, sympy.Piecewise, sympy.Abs, sympy.sign)
_SAME_POINT = 1e-6
"""Relative distance below which two operating points count as one (Newton stops at a
scaled residual of 1e-10, so the same point found twice differs in about the 9th digit)."""
_INSIDE = 1e-6
"""How far inside its branch, relative to the sizes compared, an operating point must be
for a saturation (min, max, if_else, abs) to count as inactive near it."""


def frozen_switching(loop: ClosedLoop, equilibrium: Equilibrium) -> ClosedLoop:
    """`loop` with every switching term replaced by the branch active at `equilibrium`,
    where the point is clearly inside it: the linearisation there is exact, and its
    characteristic polynomial rational, so Routh-Hurwitz applies."""
    point = {s: sympy.Float(v, 17) for s, v in equilibrium.substitution(loop).items()}

    def active(expr: sympy.Expr) -> sympy.Expr:
        branch = _active_branch(expr, point)
        return expr if branch is None else branch

    return loop.with_rhs([f.replace(lambda e: isinstance(e, _SWITCHING), active)
                          for f in loop.rhs])


def _active_branch(expr: sympy.Expr, point: dict) -> sympy.Expr | None:
    """The argument of min/max/abs/sign or the branch of if_else that holds near `point`,
    or None on (or too near) a switching point."""
    def at(e: sympy.Expr) -> float:
        return float(e.xreplace(point))
    try:
        if isinstance(expr, (sympy.Min, sympy.Max)):
            values = [at(arg) for arg in expr.args]
            order = sorted(range(len(values)), key=values.__getitem__,
                           reverse=isinstance(expr, sympy.Max))
            first, second = values[order[0]], values[order[1]]
            clear = abs(first - second) > _INSIDE * max(abs(first), abs(second), 1e-300)
            return expr.args[order[0]] if clear else None
        if isinstance(expr, (sympy.Abs, sympy.sign)):
            value = at(expr.args[0])
            if value == 0:
                return None
            sign = 1 if value > 0 else -1
            return sign * expr.args[0] if isinstance(expr, sympy.Abs) else sympy.Integer(sign)
        for value, condition in expr.args:
            if condition is sympy.true or bool(condition.xreplace(point)):
                return value if _clear_condition(condition, point) else None
    except (TypeError, ValueError):
        return None
    return None


def _clear_condition(condition, point: dict) -> bool:
    """Every comparison in `condition` holds or fails with a margin at `point`."""
    for relation in condition.atoms(sympy.core.relational.Relational):
        left, right = (float(side.xreplace(point)) for side in relation.args)
        if abs(left - right) <= _INSIDE * max(abs(left), abs(right), 1e-300):
            return False
    return True


def _stays_an_equilibrium(loop: ClosedLoop, equilibrium: Equilibrium,
                          parameter: sympy.Symbol) -> bool:
    """Whether the operating point stays where it is as `parameter` changes (a controller's
    gain with the set point reached): then A can be taken there, whatever the value."""
    nominal = loop.values[parameter] or 1.0
    scale = np.array([max(s.nominal, abs(v)) for s, v in
                      zip(loop.ode.states, equilibrium.states)])
    for factor in (0.5, 2.0):
        values = dict(equilibrium.values)
        values[parameter] = nominal * factor
        moved = dataclasses.replace(loop, values=values)
        try:
            states = find_equilibrium(moved, equilibrium.name, equilibrium.time).states
        except DyncoError:
            return False
        if np.any(np.abs(np.subtract(states, equilibrium.states)) > _SAME_POINT * scale):
            return False
    return True


def _matrix_at(loop: ClosedLoop, equilibrium: Equilibrium, general: sympy.Matrix,
               parameter: sympy.Symbol) -> sympy.Matrix:
    """A with everything but `parameter` replaced by exact numbers."""
    numbers = {s: sympy.Rational(repr(v)) for s, v in equilibrium.substitution(loop).items()
               if s != parameter}
    if equilibrium.exact is not None:
        numbers.update({s: exact(v).xreplace(numbers)
                        for s, v in zip(loop.states, equilibrium.exact)})
    return exact(general.xreplace(numbers))


def _routh(loop: ClosedLoop, equilibrium: Equilibrium, general: sympy.Matrix,
           parameter: sympy.Symbol, nominal: float) -> StabilityLimit | None:
    matrix = _matrix_at(loop, equilibrium, general, parameter)
    s = sympy.Dummy("s")
    polynomial = matrix.charpoly(s)
    coefficients = [sympy.cancel(c) for c in polynomial.all_coeffs()]
    if not all(c.is_rational_function(parameter) for c in coefficients):
        return None
    column = routh_column(coefficients)
    if column is None:
        return None
    entries = [e for e in column if e.has(parameter)]
    constants_ok = all(float(e) > 0 for e in column if not e.has(parameter))
    intervals = _sign_intervals(entries, parameter) if constants_ok else []
    stable_at = _eigen_test(loop, equilibrium, parameter, moving=False)
    result = StabilityLimit(
        parameter.name, nominal, ROUTH, intervals,
        conditions=[_condition_text(e, parameter) for e in entries],
        characteristic_polynomial=_poly_text(polynomial.as_expr(_S), _S))
    result.verified = _verify(result, stable_at)
    return result


def routh_column(coefficients: list[sympy.Expr]) -> list[sympy.Expr] | None:
    """The first column of the Routh array (leading coefficient first); None if degenerate."""
    rows = [coefficients[0::2], coefficients[1::2]]
    width = len(rows[0])
    rows = [row + [sympy.Integer(0)] * (width - len(row)) for row in rows]
    while len(rows) < len(coefficients):
        upper, lower = rows[-2], rows[-1]
        if lower[0] == 0:
            return None
        rows.append([sympy.cancel((lower[0] * upper[k + 1] - upper[0] * lower[k + 1]) / lower[0])
                     for k in range(width - 1)] + [sympy.Integer(0)])
    return [row[0] for row in rows]


def _sign_intervals(entries: list[sympy.Expr], parameter: sympy.Symbol
                    ) -> list[tuple[float, float]]:
    """Where every entry is positive: test each interval between the real roots."""
    roots: set[float] = set()
    for entry in entries:
        for part in sympy.fraction(sympy.cancel(entry)):
            if part.has(parameter):
                roots.update(float(r) for r in sympy.Poly(part, parameter).real_roots())
    points = sorted(roots)
    edges = [-math.inf, *points, math.inf]
    pieces = list(zip(edges, edges[1:]))
    return _merge([(a, b) for a, b in pieces
                   if all(float(e.subs(parameter, _inside(a, b))) > 0 for e in entries)])


def _inside(low: float, high: float) -> float:
    if math.isinf(low) and math.isinf(high):
        return 0.0
    if math.isinf(low):
        return high - max(1.0, abs(high))
    if math.isinf(high):
        return low + max(1.0, abs(low))
    return (low + high) / 2


def _merge(intervals: list[tuple[float, float]]) -> list[tuple[float, float]]:
    """Join intervals that meet at a point (a root of even multiplicity)."""
    merged: list[tuple[float, float]] = []
    for low, high in intervals:
        if merged and merged[-1][1] == low:
            merged[-1] = (merged[-1][0], high)
        else:
            merged.append((low, high))
    return merged


def _eigen_test(loop: ClosedLoop, equilibrium: Equilibrium, parameter: sympy.Symbol,
                moving: bool, distrusted: set[float] | None = None) -> Callable[[float], bool]:
    """stable(value): all eigenvalues of A in the left half-plane at that parameter value;
    the values where rounding could flip the answer go into `distrusted`."""
    evaluate = state_matrix_function(loop)
    states = list(equilibrium.states)

    def stable(value: float, restart: bool = False) -> bool:
        """`restart`: solve for the moved equilibrium from the operating point's states, not
        from the last value's (continuation)."""
        nonlocal states
        if restart:
            states = list(equilibrium.states)
        values = dict(equilibrium.values)
        values[parameter] = value
        if moving:
            moved = dataclasses.replace(loop, values=values)
            states = find_equilibrium(moved, equilibrium.name, equilibrium.time).states
        try:
            matrix = evaluate({**dict(zip(loop.states, states)), **values,
                               TIME: equilibrium.time})
        except (RuntimeError, np.linalg.LinAlgError):  # a singular block there: no linearisation
            return False
        kept = [i for i in range(len(states)) if i not in equilibrium.drifting]
        matrix = matrix[np.ix_(kept, kept)]  # a steady motion: the states at rest, as linearised
        if not np.all(np.isfinite(matrix)):
            return False
        real_parts, trusted = _decisive_eigenvalues(matrix)
        if not trusted and distrusted is not None:
            distrusted.add(value)
        return bool(np.max(real_parts) < 0)
    return stable


def _decisive_eigenvalues(matrix: np.ndarray) -> tuple[np.ndarray, bool]:
    """The eigenvalues' real parts, and whether each is farther from zero than its
    rounding error (its condition number |y||x|/|y^H x| x eps x |A|_F, times a margin)."""
    if matrix.size == 0:
        return np.array([-np.inf]), True
    values, left, right = scipy.linalg.eig(matrix, left=True, right=True)
    overlap = np.abs(np.sum(left.conj() * right, axis=0))
    lengths = np.linalg.norm(left, axis=0) * np.linalg.norm(right, axis=0)
    with np.errstate(divide="ignore"):
        condition = np.where(overlap > 0, lengths / overlap, np.inf)
    bound = _TRUST_FACTOR * condition * np.finfo(float).eps * np.linalg.norm(matrix)
    return values.real, bool(np.all(np.abs(values.real) > bound))


def _verify(result: StabilityLimit, stable: Callable[[float], bool]) -> bool:
    """Inside every interval stable, just outside every finite end unstable."""
    scale = abs(result.nominal) or 1.0
    for low, high in result.intervals:
        if not stable(_inside(low, high)):
            return False
        for end, outward in ((low, -1), (high, 1)):
            if math.isinf(end) or (result.searched and end in result.searched):
                continue
            step = _VERIFY_OFFSET * max(abs(end), scale)
            if stable(end + outward * step) or not stable(end - outward * step):
                return False
    return True


class _OutOfTime(Exception):
    pass


class _Clock:
    """The numeric search's time budget and its progress line."""

    def __init__(self, budget: float, progress: Progress, name: str) -> None:
        self.budget = budget
        self.progress = progress
        self.name = name
        self.started = self.reported = time.monotonic()

    def tick(self, doing: str) -> None:
        """Raise _OutOfTime past the budget; report `doing` every _PROGRESS_SECONDS."""
        now = time.monotonic()
        if now - self.started > self.budget:
            raise _OutOfTime
        if now - self.reported >= _PROGRESS_SECONDS:
            self.reported = now
            self.progress(f"stability search over {self.name}: {doing} "
                          f"({now - self.started:.0f} of {self.budget:g} s)")


def _search(loop: ClosedLoop, equilibrium: Equilibrium, parameter: sympy.Symbol,
            nominal: float, moving: bool, clock: _Clock,
            search_range: tuple[float, float] | None = None) -> StabilityLimit:
    distrusted: set[float] = set()
    stable = _eigen_test(loop, equilibrium, parameter, bool(moving), distrusted)
    scale = abs(nominal) if nominal else 1.0
    grid = _grid(nominal, scale, search_range)
    start = min(range(len(grid)), key=lambda i: abs(grid[i] - nominal))
    status: dict[int, bool] = {}
    try:
        _scan_outward(grid, start, stable, status, clock)
        undecided = {i for i in status if grid[i] in distrusted}
        intervals = _stable_runs(grid, [status[i] for i in range(len(grid))], stable, clock)
        snap = lambda v: 0.0 if abs(v) < 1e-12 * scale else float(v)  # noqa: E731
        intervals = [(snap(low), snap(high)) for low, high in intervals]
        kept = [(a, b) for a, b in intervals if _decided(grid, undecided, a, b)]
        result = StabilityLimit(parameter.name, nominal, SEARCH, kept,
                                searched=(float(grid[0]), float(grid[-1])),
                                distrusted=_distrust_note(grid, undecided, len(intervals) - len(kept),
                                                          parameter.name))
        result.verified = _verify(result, lambda v: _safe(stable, v, clock))
    except _OutOfTime:
        raise DyncoError(_out_of_time(grid, status, clock), model_file(loop.model),
                         f"raise the budget with --time-budget SECONDS, or analyse at an "
                         f"operating point (--at) where no min, max, abs or if_else switches, "
                         f"so that the exact Routh-Hurwitz path applies") from None
    return result


def _grid(nominal: float, scale: float, search_range: tuple[float, float] | None
          ) -> list[float]:
    """A logarithmic grid of 12 values a decade over 8 decades either side of the nominal
    value's scale, both signs and 0, cut to `search_range` (its ends added)."""
    magnitudes = scale * np.logspace(-_GRID_DECADES, _GRID_DECADES,
                                     2 * _GRID_DECADES * _GRID_POINTS_PER_DECADE + 1)
    grid = {*(-magnitudes), 0.0, *magnitudes, nominal}
    if search_range is not None:
        low, high = search_range
        grid = {v for v in grid if low <= v <= high} | {low, high}
    return sorted(float(v) for v in grid)


def _decided(grid: list[float], undecided: set[int], low: float, high: float) -> bool:
    """Whether some grid value inside (low, high) was judged stable by eigenvalues whose
    real parts are clear of their rounding: an interval only of undecided values may be
    an artefact of rounding."""
    inside = [i for i, v in enumerate(grid) if low <= v <= high]
    return not inside or any(i not in undecided for i in inside)


def _distrust_note(grid: list[float], undecided: set[int], dropped: int, name: str
                   ) -> str | None:
    if not undecided:
        return None
    values = [abs(grid[i]) for i in undecided]
    text = (f"at {len(undecided)} of {len(grid)} values ({name} with |{name}| from "
            f"{min(values):.3g} to {max(values):.3g}) an eigenvalue's real part is within its "
            "rounding error of zero, so stability there is not decided")
    if dropped:
        text += (f"; {dropped} interval{'s' if dropped > 1 else ''} found only at such values "
                 "not reported")
    return text + "; narrow the search with --stability-range LO:HI"


def _scan_outward(grid: list[float], start: int, stable: Callable, status: dict[int, bool],
                  clock: _Clock) -> None:
    """Stability at every grid value, from the nominal value up, then from it down: what a
    search cut short has found is the neighbourhood of the nominal value."""
    for indices in (range(start, len(grid)), range(start - 1, -1, -1)):
        for count, i in enumerate(indices):
            status[i] = _safe(stable, grid[i], restart=count == 0)
            clock.tick(f"{len(status)} of {len(grid)} values tried")


def _stable_runs(grid: list[float], status: list[bool], stable: Callable, clock: _Clock
                 ) -> list[tuple[float, float]]:
    """The stable intervals, each end bisected between the grid values that bracket it."""
    intervals = []
    start = None
    for i, ok in enumerate(status):
        if ok and start is None:
            start = grid[0] if i == 0 else _bisect(stable, grid[i - 1], grid[i], clock)
        if not ok and start is not None:
            intervals.append((start, _bisect(stable, grid[i - 1], grid[i], clock)))
            start = None
    if start is not None:
        intervals.append((start, grid[-1]))
    return intervals


def _out_of_time(grid: list[float], status: dict[int, bool], clock: _Clock) -> str:
    """What a search cut short found: stable stretches of the values it tried."""
    name = clock.name
    tried = sorted(status)
    text = (f"the stability search over {name} ran out of its time budget of {clock.budget:g} "
            f"s after {len(tried)} of {len(grid)} values" +
            (", while bisecting the limits" if len(tried) == len(grid) else ""))
    if not tried:
        return text
    stretches = []
    for i in tried:
        if status[i] and (stretches and stretches[-1][1] == i - 1):
            stretches[-1][1] = i
        elif status[i]:
            stretches.append([i, i])
    found = "; ".join(f"{name} = {grid[a]:.6g} .. {grid[b]:.6g}" for a, b in stretches)
    return (f"{text} ({name} from {grid[tried[0]]:.6g} to {grid[tried[-1]]:.6g}); found so "
            f"far: " + (f"stable at every value tried in {found}" if stretches else
                        "no stable value"))


def _safe(stable: Callable, value: float, clock: _Clock | None = None,
          restart: bool = False) -> bool:
    if clock is not None:
        clock.tick(f"testing {clock.name} = {value:.6g}")
    try:
        return stable(value, restart)
    except DyncoError:  # no equilibrium at this value: not a stable operating point
        return False


def _bisect(stable: Callable, a: float, b: float, clock: _Clock) -> float:
    """The boundary between a and b, which differ in stability."""
    status_a = _safe(stable, a, clock)
    for _ in range(_BISECTIONS):
        middle = (a + b) / 2
        if middle in (a, b):
            break
        if _safe(stable, middle, clock) == status_a:
            a = middle
        else:
            b = middle
    return (a + b) / 2


def _condition_text(entry: sympy.Expr, parameter: sympy.Symbol) -> str:
    numerator, denominator = sympy.fraction(sympy.cancel(entry))
    if sympy.degree(numerator, parameter) == 1 and not denominator.has(parameter):
        slope = sympy.Poly(numerator, parameter).coeffs()[0]
        root = sympy.solve(numerator, parameter)[0]
        sign = float(slope) * float(denominator)
        return f"{parameter.name} {'>' if sign > 0 else '<'} {float(root):.6g}"
    return f"{_poly_text(entry, parameter)} > 0"


def _poly_text(expr: sympy.Expr, variable: sympy.Symbol) -> str:
    return str(sympy.N(sympy.collect(sympy.expand(expr), variable), 6)).replace("**", "^")
