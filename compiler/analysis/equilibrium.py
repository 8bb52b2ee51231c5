"""Operating points: x' = f(x, u, t*) = 0 with time frozen and inputs held, by Newton's method."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import numpy as np
import sympy

from dynco.compiler.analysis.implicit import ResidualBlock
from dynco.compiler.analysis.jacobian import state_matrix
from dynco.compiler.analysis.system import ClosedLoop, exact
from dynco.compiler.ir.system import derivative_symbol
from dynco.dsl.expr import TIME, symbol
from dynco.dsl.source import DyncoError, SourceLoc

MAX_ITERATIONS = 60
TOLERANCE = 1e-10
ROUNDING = 1e-14
"""Largest residual, relative to the size of the terms of f, that counts as zero."""


@dataclass
class Equilibrium:
    name: str | None
    time: float
    states: list[float]
    values: dict[sympy.Symbol, float]
    """Parameter and input values at this point (inputs held as the point says)."""
    exact: sympy.Matrix | None
    """The symbolic state values when the guess is an equilibrium for every parameter value."""
    iterations: int
    residual: float
    drifting: dict[int, float] = field(default_factory=dict)
    """A steady motion rather than an equilibrium: the states (by index) that drift at
    these rates (a vehicle's position, heading and wheel angles), on which no other
    state's derivative depends; the others are at rest."""

    def substitution(self, loop: ClosedLoop) -> dict[sympy.Symbol, float]:
        """Numbers for states, time, parameters and inputs at this point."""
        point = dict(zip(loop.states, self.states))
        point.update(self.values)
        point[TIME] = self.time
        return point


def find_equilibrium(loop: ClosedLoop, point_name: str | None = None,
                     time: float | None = None) -> Equilibrium:
    """The equilibrium nearest the start values, or the named operating point's guesses."""
    guess = loop.start()
    values = dict(loop.values)
    frozen = 0.0
    point = None
    if point_name is not None:
        point = _operating_point(loop, point_name)
        for name, item in point.states.items():
            guess[[s.name for s in loop.states].index(name)] = loop.in_free_parameters(item.expr)
        for name, item in point.inputs.items():
            values[symbol(name)] = float(loop.numeric(loop.in_free_parameters(item.expr)))
        if point.time is not None:
            frozen = float(loop.numeric(loop.in_free_parameters(point.time.expr)))
    if time is not None:
        frozen = time
    numeric_guess = [float(_at(values, g)) for g in guess]
    held = {s: v for s, v in values.items() if s in loop.inputs}
    if _is_identically_equilibrium(loop, guess, numeric_guess, held, frozen, values):
        return Equilibrium(point_name, frozen, numeric_guess, values, sympy.Matrix(guess), 0, 0.0)
    states, iterations, residual, drifting = _newton(loop, values, frozen, numeric_guess,
                                                     point_name)
    found = Equilibrium(point_name, frozen, states, values, None, iterations, residual,
                        drifting)
    _refuse_singular_point(loop, found, numeric_guess, point_name)
    return found


def _operating_point(loop: ClosedLoop, name: str):
    points = loop.model.operating_points
    if name not in points:
        known = ", ".join(points) or "none"
        raise DyncoError(f"the model has no operating point {name!r}", loop.ode.loc,
                         f"operating points: {known}")
    return points[name]


def _at(values: dict[sympy.Symbol, float], expr: sympy.Expr) -> sympy.Expr:
    return expr.xreplace({s: sympy.Float(v, 17) for s, v in values.items()})


def _is_identically_equilibrium(loop: ClosedLoop, guess: list[sympy.Expr],
                                numeric_guess: list[float], held: dict[sympy.Symbol, float],
                                time: float, values: dict[sympy.Symbol, float]) -> bool:
    """Whether f vanishes at the guess for all parameter values (inputs and time as held)."""
    compiled = _compiled(loop)
    numeric = compiled.f(numeric_guess, compiled.arguments(values, time))
    if any(v != 0 for v in np.atleast_1d(np.asarray(numeric, dtype=float))):
        return False  # cheap, and the usual answer: the exact test below is slow
    if loop.implicit:
        return False  # the exact test needs the closed form; Newton confirms the point
    point = dict(zip(loop.states, guess))
    point.update({s: sympy.Rational(repr(v)) for s, v in held.items()})
    point[TIME] = sympy.Rational(repr(time))
    residuals = [exact(f.xreplace(point)) for f in loop.rhs]
    if any(abs(float(_at(values, r))) > 0 for r in residuals):
        return False
    return all(sympy.simplify(r) == 0 for r in residuals)


def _newton(loop: ClosedLoop, values: dict[sympy.Symbol, float], time: float,
            guess: list[float], point_name: str | None
            ) -> tuple[list[float], int, float, dict[int, float]]:
    """Newton's method on the states something depends on; those nothing else depends on
    (`_ignorable`) stay at their guesses. Where these then drift, the point is a steady
    motion: their rates are returned by state index."""
    held = _compiled(loop)
    point = held.arguments(values, time)
    nominal = np.array([s.nominal for s in loop.ode.states], dtype=float)
    x = np.array(guess, dtype=float)
    with np.errstate(over="ignore", invalid="ignore"):
        scale = np.maximum(nominal, np.abs(x))
        nearby = x + _NEARBY * scale * np.where(np.arange(len(x)) % 2, -1.0, 1.0)
        ignorable = _ignorable([np.array(held.jac(at, point), dtype=float).reshape(
            len(x), len(x)) for at in (x, nearby)], scale)
        kept = [i for i in range(len(x)) if i not in ignorable]

        def full(y: np.ndarray) -> np.ndarray:
            whole = x.copy()
            whole[kept] = y
            return whole
        found, iterations, residual = _iterate(
            loop, [loop.ode.states[i] for i in kept],
            lambda y: np.asarray(held.f(full(y), point), dtype=float)[kept],
            lambda y: np.asarray(held.jac(full(y), point), dtype=float).reshape(
                len(x), len(x))[np.ix_(kept, kept)], x[kept], nominal[kept], point_name)
        states = full(_rounding_noise_to_zero(np.array(found), scale[kept]))
        rates = np.asarray(held.f(states, point), dtype=float)
        slope = np.asarray(held.jac(states, point), dtype=float).reshape(len(x), len(x))
    row_scale = np.abs(slope) @ np.maximum(nominal, np.abs(states)) + np.finfo(float).tiny
    drifting = {i: float(rates[i]) for i in ignorable}
    if all(abs(rates[i]) <= TOLERANCE * row_scale[i] for i in ignorable):
        drifting = {}  # at rest: an equilibrium with neutral directions, as before
    return states.tolist(), iterations, residual, drifting


def _rounding_noise_to_zero(x: np.ndarray, scale: np.ndarray) -> np.ndarray:
    """States that Newton left at rounding noise (a damper's speed at 1e-23 m/s) exactly
    zero: a switching condition then sees the point on its surface (and the linearisation
    takes the mean of the two slopes) instead of the side the noise happens to fall on."""
    return np.where(np.abs(x) <= np.finfo(float).eps * scale, 0.0, x)


_NEGLIGIBLE = 1e-9
"""A Jacobian entry this small relative to its row (states scaled) counts as zero."""


_NEARBY = 1e-3
"""How far from the guess (relative to each state's scale) the dependences are checked
again: a slope that vanishes at the guess only (x' = x^2 + 1 at 0) is not a drift."""


def _ignorable(slopes: list[np.ndarray], scale: np.ndarray) -> list[int]:
    """The states no other state's derivative depends on, at the guess and near it: those
    whose Jacobian column is negligible, then, in turn, those that only these depend on (a
    position, a wheel angle, then the heading that only the position depends on)."""
    depends = np.zeros((len(scale), len(scale)), dtype=bool)
    for slope in slopes:
        weighted = np.abs(slope) * scale[None, :]
        # negligible within its row, or rounding noise of the whole Jacobian (a row that
        # is all noise: the upright bicycle's wheel speed, which its wheel angles move
        # by 1e-15 through the frames they turn)
        floor = ROUNDING * float(np.nanmax(weighted, initial=0.0))
        depends |= ~(weighted <= np.maximum(_NEGLIGIBLE * weighted.sum(axis=1)[:, None],
                                            floor))  # NaN depends
    dependents = {j: {int(i) for i in np.flatnonzero(depends[:, j])} for j in range(len(scale))}
    ignorable: set[int] = set()
    grown = True
    while grown:
        grown_by = {j for j, rows in dependents.items() if j not in ignorable and
                    rows <= ignorable}
        ignorable |= grown_by
        grown = bool(grown_by)
    return sorted(ignorable)


@dataclass
class _Compiled:
    values: list[sympy.Symbol]
    f: Callable
    jac: Callable
    divisor_of: list[tuple[str, SourceLoc, sympy.Expr]]
    """(what divides, where it is declared, divisor) for every division in f."""
    divisors: Callable

    def arguments(self, values: dict[sympy.Symbol, float], time: float) -> list[float]:
        """The second argument of f, jac and divisors: the held values, then time."""
        return [values[s] for s in self.values] + [time]


_COMPILED: dict[int, tuple[object, _Compiled]] = {}
_COMPILED_KEPT = 8


def _compiled(loop: ClosedLoop) -> _Compiled:
    """f and df/dx of the loop as functions of (states, values + time), compiled once per
    right-hand side (a stability search solves for equilibria at hundreds of values):
    lambdified from the closed form, or the loop's blocks evaluated numerically."""
    source = loop.chain if loop.implicit else loop.rhs
    entry = _COMPILED.get(id(source))
    if entry is not None and entry[0] is source:  # kept so that its id is not reused
        return entry[1]
    compiled = _chain_compiled(loop) if loop.implicit else _closed_form_compiled(loop)
    if len(_COMPILED) >= _COMPILED_KEPT:
        _COMPILED.pop(next(iter(_COMPILED)))
    _COMPILED[id(source)] = (source, compiled)
    return compiled


def _closed_form_compiled(loop: ClosedLoop) -> _Compiled:
    names = list(loop.values)
    states = sympy.symbols(f"x0:{len(loop.states)}")
    others = sympy.symbols(f"a0:{len(names) + 1}")
    rename = {**dict(zip(loop.states, states)), **dict(zip([*names, TIME], others))}
    rhs = sympy.Matrix(loop.rhs)
    divisor_of = [(f"der({s.name})", s.loc, d) for s, f in zip(loop.ode.states, loop.rhs)
                  for d in _divisors(f)]

    def vector(exprs: list[sympy.Expr]) -> Callable:
        return sympy.lambdify([states, others], [e.xreplace(rename) for e in exprs], "numpy")
    jacobian = state_matrix(loop).xreplace(rename).tolist()
    return _Compiled(names, vector(list(rhs)),
                     sympy.lambdify([states, others], jacobian, "numpy"), divisor_of,
                     vector([d for _, _, d in divisor_of]))


def _chain_compiled(loop: ClosedLoop) -> _Compiled:
    """f, df/dx (implicit differentiation) and the divisors of every block, numerically."""
    chain, names = loop.chain, list(loop.values)
    order = [*loop.states, *names, TIME]
    known = [order.index(s) for s in chain.symbols[:chain.n_known]]
    derivatives = [derivative_symbol(s.name) for s in loop.ode.states]
    rows = [chain.index[d] for d in derivatives]
    divisor_of = [(sym.name, loop.ode.loc, d) for sym, expr in _chain_expressions(loop)
                  for d in _divisors(expr)]
    divisor_values = chain.function([d for _, _, d in divisor_of])

    def values(x, others) -> np.ndarray:
        return chain.values(np.concatenate([x, others])[known], strict=False)

    def divisors(x, others) -> np.ndarray:
        return np.array(divisor_values(values(x, others)), dtype=float)
    return _Compiled(names, lambda x, others: values(x, others)[rows],
                     lambda x, others: chain.derivatives(values(x, others), derivatives,
                                                         loop.states),
                     divisor_of, divisors)


def _chain_expressions(loop: ClosedLoop) -> list[tuple[sympy.Symbol, sympy.Expr]]:
    """Each block's expressions by the unknown they determine (a block's residuals by its
    first unknown)."""
    found = []
    for step in loop.steps:
        if isinstance(step, ResidualBlock):
            found += [(step.unknowns[0], r) for r in step.residuals]
        else:
            found += step
    return found


def _iterate(loop: ClosedLoop, states: list, f, jac, x: np.ndarray, nominal: np.ndarray,
             point_name: str | None) -> tuple[list[float], int, float]:
    previous = x
    for iteration in range(MAX_ITERATIONS + 1):
        value, slope = np.array(f(x), dtype=float), np.array(jac(x), dtype=float)
        if not np.all(np.isfinite(value)) or not np.all(np.isfinite(slope)):
            _not_finite(loop, states, previous, np.array(f(previous), dtype=float),
                        point_name)
        scale = np.maximum(nominal, np.abs(x))
        row_scale = np.abs(slope) @ scale + np.finfo(float).tiny
        worst = float(np.max(np.where(_rounding(value, slope, scale), 0.0,
                                      np.abs(value) / row_scale))) if len(x) else 0.0
        if worst <= TOLERANCE:
            return x.tolist(), iteration, worst
        step = scale * np.linalg.lstsq(slope * scale / row_scale[:, None],
                                       -value / row_scale, rcond=None)[0]
        previous, x = x, _damped(f, x, step, row_scale)
    _no_equilibrium(loop, states, x, np.array(f(x), dtype=float), point_name)


def _rounding(value: np.ndarray, slope: np.ndarray, scale: np.ndarray) -> np.ndarray:
    """Rows at rounding noise of the model's magnitude: a rate that no state moves at the
    point (a rolling bicycle's wheel speed upright: slope row zero) keeps the 1e-17 of its
    cancelling terms, which no Newton step can lower."""
    magnitude = max(1.0, float(np.abs(slope).max(initial=0.0)) * float(scale.max(initial=1.0)))
    return np.abs(value) <= ROUNDING * magnitude


def _damped(f, x: np.ndarray, step: np.ndarray, row_scale: np.ndarray) -> np.ndarray:
    """The longest step of step, step/2, ... that lowers the scaled residual."""
    before = np.linalg.norm(np.array(f(x), dtype=float) / row_scale)
    length = 1.0
    for _ in range(40):
        trial = x + length * step
        after = np.linalg.norm(np.array(f(trial), dtype=float) / row_scale)
        if np.isfinite(after) and after < before:
            return trial
        length /= 2
    return x + length * step


def _not_finite(loop: ClosedLoop, states: list, x: np.ndarray, value: np.ndarray,
                point_name: str | None) -> None:
    """Newton's next step leaves the model's domain (a division by zero, a NaN) from `x`."""
    at = ", ".join(f"{s.name} = {v:.6g}" for s, v in zip(states, x))
    bad = [k for k in range(len(value)) if not np.isfinite(value[k])]
    what = f"der({states[bad[0]].name}) is {value[bad[0]]} at {at}" if bad else \
        f"the next step from {at} leaves it"
    state = states[bad[0] if bad else 0]
    raise DyncoError(f"no equilibrium found near {_source(point_name)}: Newton's method "
                     f"left the model's domain (a division by zero or a NaN): {what}",
                     _point_loc(loop, point_name, state.loc), _point_hint(loop))


def _no_equilibrium(loop: ClosedLoop, states: list, x: np.ndarray, value: np.ndarray,
                    point_name: str | None) -> None:
    worst = int(np.argmax(np.abs(value))) if len(value) else 0
    state = states[worst]
    raise DyncoError(
        f"no equilibrium found near {_source(point_name)}: after {MAX_ITERATIONS} Newton "
        f"steps der({state.name}) is still {value[worst]:.4g} at {state.name} = "
        f"{x[worst]:.6g}", _point_loc(loop, point_name, state.loc), _point_hint(loop))


def _point_loc(loop: ClosedLoop, point_name: str | None, loc: SourceLoc) -> SourceLoc:
    return loop.model.operating_points[point_name].loc if point_name else loc


def _point_hint(loop: ClosedLoop) -> str:
    held = ", ".join(f"{u.name} = {loop.values[u]:g}" for u in loop.inputs)
    inputs = f"the inputs are held at {held}; set them (--param NAME=VALUE) or " if held else ""
    return (f"the model may have no equilibrium with the inputs held and time frozen: "
            f"{inputs}give a better guess in an operating point (operating_points:), "
            "or another --time")


SINGULAR = 1e-8
"""A divisor this small relative to its size at the start values counts as zero."""


def _refuse_singular_point(loop: ClosedLoop, found: Equilibrium, guess: list[float],
                           point_name: str | None) -> None:
    """Newton may converge onto a singularity (a magnet's gap and current both at zero):
    there the linearisation is meaningless, so say so instead of printing it."""
    held = _compiled(loop)
    values = held.arguments(found.values, found.time)
    here = np.atleast_1d(np.asarray(held.divisors(found.states, values), dtype=float))
    there = np.atleast_1d(np.asarray(held.divisors(guess, values), dtype=float))
    for (what, loc, divisor), at_point, at_start in zip(held.divisor_of, here, there):
        if abs(at_point) <= SINGULAR * max(abs(at_start), np.finfo(float).tiny):
            raise DyncoError(
                f"the operating point found from {_source(point_name)} is singular: "
                f"{what} divides by {sympy.sstr(divisor)}, which is "
                f"{at_point:.3g} there ({at_start:.3g} at the start); its linearisation would "
                "not be trustworthy",
                _point_loc(loop, point_name, loc), _point_hint(loop))


def _source(point_name: str | None) -> str:
    return f"operating point {point_name!r}" if point_name else "the start values"


def _divisors(expr: sympy.Expr) -> list[sympy.Expr]:
    return sorted({p.base for p in expr.atoms(sympy.Pow) if p.exp.is_negative}, key=str)
