"""Lyapunov certificates: dV/dt along the closed loop, the matrices W and N, their conditions.

V is a function of error coordinates rho(x, t). When V = rho^T W rho and dV/dt is
identically -rho^T N rho with N free of states and time, the leading principal minors of
W and N give sufficient conditions for V > 0 and dV/dt < 0 on the parameters: proven.
Otherwise V and dV/dt are evaluated on sampled points of a region of the states and time:
sampled, not proven.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg
import sympy
from scipy.stats import qmc

from dynco.compiler.analysis.conditions import (Condition, definiteness_conditions,
                                                diagonal_dominance, sign_assumptions)
from dynco.compiler.analysis.quadratic_form import fit_quadratic_form, quadratic_form_matrix
from dynco.compiler.analysis.system import ClosedLoop
from dynco.dsl.expr import TIME, symbol
from dynco.dsl.ir.analysis import LyapunovSection
from dynco.dsl.source import DyncoError

_SEED = 20240
_NEAR_ZERO = 1e-9
"""Sampled points where V is below this fraction of its largest sampled value are skipped."""
EXACT_LIMIT = 10000
"""dV/dt with more operations than this is sampled: the exact identity would take hours
(the two-link Dawson-Qu-Bridges loop, 44k operations, did not finish in 15 minutes)."""


@dataclass
class SampledCheck:
    region: dict[str, tuple[float, float]]
    samples: int
    min_v: float
    max_dv: float
    v_positive: bool
    dv_negative: bool
    worst_point: dict[str, float]
    too_large: int | None = None
    """The size of dV/dt (operations) when it was sampled for exceeding EXACT_LIMIT."""


@dataclass
class Certificate:
    coordinates: list[str]
    V: sympy.Expr
    dV: sympy.Expr
    """dV/dt in the states and time."""
    W: sympy.Matrix | None = None
    """V = rho^T W rho."""
    N: sympy.Matrix | None = None
    """dV/dt = -rho^T N rho, proven identically."""
    absent: list[str] = field(default_factory=list)
    """Coordinates dV/dt does not depend on: dV/dt is then only negative semidefinite."""
    absent_from_v: list[str] = field(default_factory=list)
    """Coordinates V does not depend on: the conditions cover the others."""
    held_inputs: dict[str, float] = field(default_factory=dict)
    """Inputs dV/dt depends on, held at these values."""
    positivity: list[Condition] = field(default_factory=list)
    decrease: list[Condition] = field(default_factory=list)
    dominance: list[Condition] = field(default_factory=list)
    guaranteed_decay: float | None = None
    """The largest a with dV/dt <= -a V (min generalised eigenvalue of N and W)."""
    claimed_decay: float | None = None
    sampled: SampledCheck | None = None

    @property
    def proven(self) -> bool:
        return self.N is not None

    @property
    def decay_holds(self) -> bool | None:
        if self.claimed_decay is None:
            return None
        return self.guaranteed_decay is not None and self.guaranteed_decay >= self.claimed_decay

    @property
    def valid(self) -> bool:
        if self.sampled is not None:
            return self.sampled.v_positive and self.sampled.dv_negative
        ok = all(c.satisfied for c in self.positivity + self.decrease)
        return ok and self.decay_holds is not False


def check_certificate(loop: ClosedLoop, section: LyapunovSection,
                      values: dict[sympy.Symbol, float]) -> Certificate:
    """Derive dV/dt along `loop` and the conditions for the certificate in `section`."""
    rho = [symbol(name) for name in section.coordinates]
    constants = _constants(loop, section)
    inputs = {u: sympy.Rational(repr(values[u])) for u in loop.inputs}
    coordinate_exprs = [loop.in_free_parameters(c.expr).xreplace(inputs)
                        for c in section.coordinates.values()]
    v_rho = loop.in_free_parameters(section.function.expr.xreplace(constants)).xreplace(inputs)
    v_x = v_rho.xreplace(dict(zip(rho, coordinate_exprs)))
    raw_dv = _derivative(loop, v_x)
    dv = raw_dv.xreplace(inputs)
    certificate = Certificate(list(section.coordinates), v_rho, dv,
                              held_inputs={u.name: values[u] for u in loop.inputs
                                           if raw_dv.has(u)})
    signs = sign_assumptions({p: values[p] for p in loop.parameters})
    if section.decay is not None:
        certificate.claimed_decay = float(loop.numeric(
            loop.in_free_parameters(section.decay.expr.xreplace(constants))))
    W = quadratic_form_matrix(v_rho, rho) if rho else None
    variables = set(loop.states) | {TIME}
    size = sympy.count_ops(dv)
    exact_feasible = W is not None and size <= EXACT_LIMIT
    N = fit_quadratic_form(-dv, coordinate_exprs, variables) if exact_feasible else None
    if N is None:
        certificate.sampled = _sample(loop, section, v_x, dv, values)
        if W is not None and not exact_feasible:
            certificate.sampled.too_large = size
        if not certificate.sampled.v_positive:
            raise DyncoError(f"V is not positive on the sampled region: V = "
                             f"{certificate.sampled.min_v:.4g} at {_point_text(certificate.sampled)}",
                             section.function.loc, "V must be positive away from the equilibrium")
        return certificate
    certificate.W, certificate.N = W, N.applyfunc(sympy.factor)
    _quadratic_conditions(certificate, loop, section, signs, values)
    return certificate


def _constants(loop: ClosedLoop, section: LyapunovSection) -> dict[sympy.Symbol, sympy.Expr]:
    constants: dict[sympy.Symbol, sympy.Expr] = {}
    for name, item in section.constants.items():
        constants[symbol(name)] = loop.in_free_parameters(item.expr.xreplace(constants))
    return constants


def _derivative(loop: ClosedLoop, expr: sympy.Expr) -> sympy.Expr:
    """d/dt of expr(x, t) along x' = f."""
    return sympy.Add(*(sympy.diff(expr, x) * f for x, f in zip(loop.states, loop.rhs)
                       if expr.has(x))) + sympy.diff(expr, TIME)


def _quadratic_conditions(certificate: Certificate, loop: ClosedLoop, section: LyapunovSection,
                          signs: dict, values: dict[sympy.Symbol, float]) -> None:
    W, N = certificate.W, certificate.N
    in_v, in_dv = _active(W), _active(N)
    certificate.absent_from_v = [c for i, c in enumerate(certificate.coordinates) if i not in in_v]
    certificate.absent = [c for i, c in enumerate(certificate.coordinates) if i not in in_dv]
    reduced = N.extract(in_dv, in_dv)
    certificate.positivity = definiteness_conditions(W.extract(in_v, in_v),
                                                     "W (V = rho^T W rho)", signs)
    certificate.decrease = definiteness_conditions(reduced, "N (dV/dt = -rho^T N rho)", signs)
    certificate.dominance = diagonal_dominance(reduced, "N", signs)
    state_dependent = bool(W.free_symbols & set(loop.states))
    points = _region_points(loop, section) if state_dependent else None
    for condition in (*certificate.positivity, *certificate.decrease, *certificate.dominance):
        _evaluate(condition, loop, values, points)
    failed = [c for c in certificate.positivity if not c.satisfied]
    if failed:
        raise DyncoError(
            f"V is not positive definite: {failed[0].source} requires {failed[0].text()}, "
            f"but at the model's values {failed[0].lhs_value:.6g} <= {failed[0].rhs_value:.6g}",
            section.function.loc, "change V or the parameters so that its matrix W is "
            "positive definite")
    if in_v == in_dv and not state_dependent:
        certificate.guaranteed_decay = _decay_rate(W.extract(in_v, in_v), reduced, values)


def _active(matrix: sympy.Matrix) -> list[int]:
    """The rows (coordinates) a quadratic form depends on."""
    return [i for i in range(matrix.rows) if any(e != 0 for e in matrix.row(i))]


def _evaluate(condition: Condition, loop: ClosedLoop, values: dict[sympy.Symbol, float],
              points: list[dict] | None) -> None:
    numbers = {s: sympy.Float(v, 17) for s, v in values.items()}
    lhs, rhs = condition.lhs.xreplace(numbers), condition.rhs.xreplace(numbers)
    if points is None or not (lhs.free_symbols | rhs.free_symbols):
        condition.lhs_value, condition.rhs_value = float(lhs), float(rhs)
        return
    slack = sympy.lambdify(list(points[0]), lhs - rhs, "numpy")
    worst = min(points, key=lambda p: slack(*p.values()))
    condition.lhs_value = float(lhs.xreplace(worst))
    condition.rhs_value = float(rhs.xreplace(worst))
    condition.sampled = True


def _decay_rate(W: sympy.Matrix, N: sympy.Matrix, values: dict[sympy.Symbol, float]) -> float:
    numbers = {s: sympy.Float(v, 17) for s, v in values.items()}
    w = np.array(W.xreplace(numbers).evalf(), dtype=float)
    n = np.array(N.xreplace(numbers).evalf(), dtype=float)
    return float(np.min(scipy.linalg.eigh(n, w, eigvals_only=True)))


def region(loop: ClosedLoop, section: LyapunovSection) -> dict[str, tuple[float, float]]:
    """The sampled box: the section's ranges, else start +- max(1, |start|), time 0..stop."""
    box = {}
    for state, start in zip(loop.states, loop.start()):
        centre = float(loop.numeric(start))
        half = max(1.0, abs(centre))
        box[state.name] = (centre - half, centre + half)
    box["time"] = (0.0, float(loop.ode.experiment.stop_time))
    box.update({name: (i.low, i.high) for name, i in section.region.items()})
    return box


def _region_points(loop: ClosedLoop, section: LyapunovSection) -> list[dict]:
    box = region(loop, section)
    names = list(box)
    power = max(1, math.ceil(math.log2(section.samples)))
    unit = qmc.Sobol(len(names), seed=_SEED).random_base2(power)
    low = np.array([box[n][0] for n in names])
    high = np.array([box[n][1] for n in names])
    points = qmc.scale(unit, low, high)
    keys = [TIME if n == "time" else symbol(n) for n in names]
    return [dict(zip(keys, row)) for row in points]


def _sample(loop: ClosedLoop, section: LyapunovSection, v_x: sympy.Expr, dv: sympy.Expr,
            values: dict[sympy.Symbol, float]) -> SampledCheck:
    points = _region_points(loop, section)
    keys = list(points[0])
    numbers = {s: sympy.Float(v, 17) for s, v in values.items()}
    dummies = sympy.symbols(f"z0:{len(keys)}")
    rename = dict(zip(keys, dummies))
    v_f = sympy.lambdify(dummies, v_x.xreplace(numbers).xreplace(rename), "numpy")
    dv_f = sympy.lambdify(dummies, dv.xreplace(numbers).xreplace(rename), "numpy")
    grid = np.array([list(p.values()) for p in points]).T
    v_values = np.broadcast_to(np.asarray(v_f(*grid), dtype=float), grid.shape[1:])
    dv_values = np.broadcast_to(np.asarray(dv_f(*grid), dtype=float), grid.shape[1:])
    threshold = _NEAR_ZERO * np.max(np.abs(v_values))
    away = v_values > threshold
    v_positive = bool(np.all(v_values > -threshold))
    worst = int(np.argmin(v_values)) if not v_positive else int(np.argmax(
        np.where(away, dv_values, -np.inf)))
    return SampledCheck(
        region=region(loop, section), samples=len(points), min_v=float(np.min(v_values)),
        max_dv=float(np.max(dv_values[away])) if np.any(away) else 0.0,
        v_positive=v_positive, dv_negative=bool(np.all(dv_values[away] < 0)),
        worst_point={k.name: float(v) for k, v in points[worst].items()})


def _point_text(check: SampledCheck) -> str:
    return ", ".join(f"{k} = {v:.4g}" for k, v in check.worst_point.items())

