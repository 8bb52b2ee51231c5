"""Operating points: x' = f(x, u, t*) = 0 with time frozen and inputs held, by Newton's method."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import sympy

from dynco.compiler.analysis.system import ClosedLoop, exact
from dynco.dsl.expr import TIME, symbol
from dynco.dsl.source import DyncoError

MAX_ITERATIONS = 60
TOLERANCE = 1e-10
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
    if _is_identically_equilibrium(loop, guess, held, frozen, values):
        return Equilibrium(point_name, frozen, numeric_guess, values, sympy.Matrix(guess), 0, 0.0)
    states, iterations, residual = _newton(loop, values, frozen, numeric_guess, point_name)
    found = Equilibrium(point_name, frozen, states, values, None, iterations, residual)
    _refuse_singular_point(loop, found, numeric_guess, point_name)
    return found


def _operating_point(loop: ClosedLoop, name: str):
    points = loop.ode.operating_points
    if name not in points:
        known = ", ".join(points) or "none"
        raise DyncoError(f"the model has no operating point {name!r}", loop.ode.loc,
                         f"operating points: {known}")
    return points[name]


def _at(values: dict[sympy.Symbol, float], expr: sympy.Expr) -> sympy.Expr:
    return expr.xreplace({s: sympy.Float(v, 17) for s, v in values.items()})


def _is_identically_equilibrium(loop: ClosedLoop, guess: list[sympy.Expr],
                                held: dict[sympy.Symbol, float], time: float,
                                values: dict[sympy.Symbol, float]) -> bool:
    """Whether f vanishes at the guess for all parameter values (inputs and time as held)."""
    point = dict(zip(loop.states, guess))
    point.update({s: sympy.Rational(repr(v)) for s, v in held.items()})
    point[TIME] = sympy.Rational(repr(time))
    residuals = [exact(f.xreplace(point)) for f in loop.rhs]
    if any(abs(float(_at(values, r))) > 0 for r in residuals):
        return False
    return all(sympy.simplify(r) == 0 for r in residuals)


def _newton(loop: ClosedLoop, values: dict[sympy.Symbol, float], time: float,
            guess: list[float], point_name: str | None) -> tuple[list[float], int, float]:
    fixed = {s: sympy.Float(v, 17) for s, v in values.items()}
    fixed[TIME] = sympy.Float(time, 17)
    rhs = sympy.Matrix([f.xreplace(fixed) for f in loop.rhs])
    args = sympy.symbols(f"x0:{len(loop.states)}")
    rename = dict(zip(loop.states, args))
    f = sympy.lambdify([args], list(rhs.xreplace(rename)), "numpy")
    jac = sympy.lambdify([args], rhs.jacobian(loop.states).xreplace(rename).tolist(), "numpy")
    nominal = np.array([s.nominal for s in loop.ode.states], dtype=float)
    x = np.array(guess, dtype=float)
    with np.errstate(over="ignore", invalid="ignore"):
        return _iterate(loop, f, jac, x, nominal, point_name)


def _iterate(loop: ClosedLoop, f, jac, x: np.ndarray, nominal: np.ndarray,
             point_name: str | None) -> tuple[list[float], int, float]:
    previous = x
    for iteration in range(MAX_ITERATIONS + 1):
        value, slope = np.array(f(x), dtype=float), np.array(jac(x), dtype=float)
        if not np.all(np.isfinite(value)) or not np.all(np.isfinite(slope)):
            _not_finite(loop, previous, np.array(f(previous), dtype=float), point_name)
        scale = np.maximum(nominal, np.abs(x))
        row_scale = np.abs(slope) @ scale + np.finfo(float).tiny
        worst = float(np.max(np.abs(value) / row_scale)) if len(x) else 0.0
        if worst <= TOLERANCE:
            return x.tolist(), iteration, worst
        step = scale * np.linalg.lstsq(slope * scale / row_scale[:, None],
                                       -value / row_scale, rcond=None)[0]
        previous, x = x, _damped(f, x, step, row_scale)
    _no_equilibrium(loop, x, np.array(f(x), dtype=float), point_name)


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


def _not_finite(loop: ClosedLoop, x: np.ndarray, value: np.ndarray,
                point_name: str | None) -> None:
    """Newton's next step leaves the model's domain (a division by zero, a NaN) from `x`."""
    at = ", ".join(f"{s.name} = {v:.6g}" for s, v in zip(loop.ode.states, x))
    bad = [k for k in range(len(value)) if not np.isfinite(value[k])]
    what = f"der({loop.ode.states[bad[0]].name}) is {value[bad[0]]} at {at}" if bad else \
        f"the next step from {at} leaves it"
    state = loop.ode.states[bad[0] if bad else 0]
    raise DyncoError(f"no equilibrium found near {_source(point_name)}: Newton's method "
                     f"left the model's domain (a division by zero or a NaN): {what}",
                     _point_loc(loop, point_name, state), _point_hint(loop))


def _no_equilibrium(loop: ClosedLoop, x: np.ndarray, value: np.ndarray,
                    point_name: str | None) -> None:
    worst = int(np.argmax(np.abs(value))) if len(value) else 0
    state = loop.ode.states[worst]
    raise DyncoError(
        f"no equilibrium found near {_source(point_name)}: after {MAX_ITERATIONS} Newton "
        f"steps der({state.name}) is still {value[worst]:.4g} at {state.name} = "
        f"{x[worst]:.6g}", _point_loc(loop, point_name, state), _point_hint(loop))


def _point_loc(loop: ClosedLoop, point_name: str | None, state):
    return loop.ode.operating_points[point_name].loc if point_name else state.loc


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
    at_point = found.substitution(loop)
    at_start = dict(at_point) | dict(zip(loop.states, guess))
    for k, rhs in enumerate(loop.rhs):
        for divisor in _divisors(rhs):
            here, there = _value(divisor, at_point), _value(divisor, at_start)
            if abs(here) <= SINGULAR * max(abs(there), np.finfo(float).tiny):
                state = loop.ode.states[k]
                raise DyncoError(
                    f"the operating point found from {_source(point_name)} is singular: "
                    f"der({state.name}) divides by {sympy.sstr(divisor)}, which is {here:.3g} "
                    f"there ({there:.3g} at the start); its linearisation would not be "
                    "trustworthy", _point_loc(loop, point_name, state), _point_hint(loop))


def _source(point_name: str | None) -> str:
    return f"operating point {point_name!r}" if point_name else "the start values"


def _divisors(expr: sympy.Expr) -> set[sympy.Expr]:
    return {p.base for p in expr.atoms(sympy.Pow) if p.exp.is_negative}


def _value(expr: sympy.Expr, point: dict) -> float:
    return float(expr.xreplace({s: sympy.Float(v, 17) for s, v in point.items()}))
