"""Lyapunov exponents by Householder QR re-orthonormalisation (von Bremen, Udwadia &
Proskurowski 1997, "HQRB").

The tangent maps J_i of a flow are its variational equations Phi' = J(x) Phi solved over
one re-orthonormalisation interval from Phi = I (the generated C of
compiler/phases/tangent_linear.py, run in process by compiler/library.py); the exponents
are the mean logarithms of |diag R| of B_i = J_i Q_{i-1} = Q_i R_i, where, as in HQRB,
Q is never formed: the Householder reflectors that reduce B_i are applied to J_{i+1} from
the right, and only diag R is kept.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, Iterable

import numpy as np

from dynco.dsl.source import DyncoError, SourceLoc


class HouseholderQR:
    """The HQRB loop over tangent maps pushed one at a time."""

    def __init__(self, n: int):
        self.n = n
        self._pending: np.ndarray | None = None
        self.log_sums = np.zeros(n)
        self.count = 0

    def push(self, tangent_map: np.ndarray) -> None:
        """Take the next tangent map J_{i+1}; reduces the pending B_i = J_i Q_{i-1}."""
        following = np.array(tangent_map, dtype=float)
        if self._pending is not None:
            self._reduce(self._pending, following)
        self._pending = following

    def exponents(self, step: float = 1.0) -> np.ndarray:
        """The exponents per unit time of the maps pushed so far (each map `step` long)."""
        if self._pending is not None:
            self._reduce(self._pending, None)
            self._pending = None
        if self.count == 0:
            raise ValueError("no tangent map was pushed")
        return self.log_sums / (self.count * step)

    def _reduce(self, b: np.ndarray, following: np.ndarray | None) -> None:
        """diag R of b's Householder QR into the sums; following <- following H(1)...H(n-1)."""
        n = self.n
        r = np.empty(n)
        for k in range(n - 1):
            column = b[k:, k]
            sigma = np.sqrt(column @ column)
            sign = 1.0 if b[k, k] >= 0.0 else -1.0
            gamma = sigma * (sigma + abs(b[k, k]))
            r[k] = -sign * sigma
            if gamma == 0.0:
                continue  # column already zero below and on the diagonal: H(k) = I
            b[k, k] -= r[k]
            w = b[k:, k]
            beta = (w @ b[k:, k + 1:]) / gamma
            b[k + 1:, k + 1:] -= np.outer(w[1:], beta)  # row k of R is not needed
            if following is not None:
                following[:, k:] -= np.outer(following[:, k:] @ w / gamma, w)
        r[n - 1] = b[n - 1, n - 1]
        with np.errstate(divide="ignore"):
            self.log_sums += np.log(np.abs(r))
        self.count += 1


def map_exponents(tangent_maps: Iterable[np.ndarray], n: int) -> np.ndarray:
    """The Lyapunov exponents (per iteration) of a map from its tangent maps, by HQRB."""
    qr = HouseholderQR(n)
    for tangent_map in tangent_maps:
        qr.push(tangent_map)
    return qr.exponents()


@dataclass
class LyapunovExponents:
    """The exponents of a model's flow, largest first, with how they were computed."""

    model: str
    states: list[str]
    exponents: np.ndarray
    duration: float
    interval: float
    transient: float
    intervals: int
    start: dict[str, float] = field(default_factory=dict)

    def to_text(self) -> str:
        lines = [f"Lyapunov exponents of {self.model} (Householder QR, {self.intervals} "
                 f"intervals of {self.interval:g} over t = {self.transient:g}.."
                 f"{self.transient + self.duration:g})"]
        lines += [f"  chi_{k + 1} = {value: .6f}" for k, value in enumerate(self.exponents)]
        lines.append(f"  sum     = {self.exponents.sum(): .6f}")
        return "\n".join(lines) + "\n"

    def to_json(self) -> dict:
        return {"model": self.model, "states": self.states,
                "exponents": [float(v) for v in self.exponents],
                "duration": self.duration, "interval": self.interval,
                "transient": self.transient, "intervals": self.intervals}


@dataclass
class _Variational:
    """A loaded variational library and where its values sit in a run's last row."""

    library: object
    name: str
    states: list[str]
    start_slots: list[int]
    state_columns: list[int]
    tangent_columns: np.ndarray


def lyapunov_exponents(model, duration: float = 1000.0, interval: float = 1.0,
                       transient: float = 0.0, params: dict[str, float] | None = None,
                       rtol: float = 1e-10, atol: float = 1e-12,
                       progress: Callable[[str], None] | None = None) -> LyapunovExponents:
    """The Lyapunov exponents of `model`'s flow (a file path or a dsl.Model) from its start
    values: `transient` time first discarded, then the tangent maps of `duration` in
    intervals of `interval` re-orthonormalised by HQRB."""
    _check_times(duration, interval, transient)
    flow = _variational(model, progress)
    lib = flow.library
    p = lib.parameters(_parameter_slots(lib, params))
    options = lib.options(stop_time=interval, output_interval=interval, rtol=rtol, atol=atol)
    if isinstance(options, str):
        raise DyncoError(options, SourceLoc(str(model)))
    x = np.array([p[slot] for slot in flow.start_slots])
    start = dict(zip(flow.states, x))
    n = len(flow.states)
    for _ in range(int(round(transient / interval))):
        x, _tangent = _advance(flow, options, p, x)
    qr = HouseholderQR(n)
    steps = int(round(duration / interval))
    for _ in range(steps):
        x, tangent = _advance(flow, options, p, x)
        qr.push(tangent.reshape(n, n))
    return LyapunovExponents(flow.name, flow.states, qr.exponents(interval),
                             steps * interval, interval, transient, steps, start)


def _check_times(duration: float, interval: float, transient: float) -> None:
    where = SourceLoc("dynco")
    if not (interval > 0 and np.isfinite(interval)):
        raise DyncoError(f"the re-orthonormalisation interval must be positive, got "
                         f"{interval}", where, "e.g. --reorthonormalise-every 1")
    if not (duration >= interval and np.isfinite(duration)):
        raise DyncoError(f"the duration ({duration}) must be at least one interval "
                         f"({interval})", where, "e.g. --duration 1000")
    if not (transient >= 0 and np.isfinite(transient)):
        raise DyncoError(f"the transient must be >= 0, got {transient}", where)


def _advance(flow: _Variational, options, p: np.ndarray, x: np.ndarray
             ) -> tuple[np.ndarray, np.ndarray]:
    """The state after one interval from x, and the interval's tangent map (row-major)."""
    from dynco.compiler.api import check_status
    for slot, value in zip(flow.start_slots, x):
        p[slot] = value
    run = flow.library.run(options, p)
    check_status(run.status, run.message, "analyze --lyapunov-exponents")
    last = run.rows[-1]
    return last[flow.state_columns], last[flow.tangent_columns]


def _parameter_slots(lib, params: dict[str, float] | None) -> dict[int, float]:
    from dynco.compiler.api import parameter_slots
    return parameter_slots(lib, params)


def _variational(model, progress: Callable[[str], None] | None) -> _Variational:
    """The model's variational equations generated, compiled (cached) and loaded."""
    from dynco.compiler import library
    from dynco.compiler.build import build_library
    from dynco.compiler.phases.tangent_linear import start_parameter, tangent_name
    from dynco.compiler.pipeline import read, run
    from dynco.compiler.targets.simulation import generate
    model_ir = read(model)
    products = run(model_ir, target=generate, progress=progress, variational=True)
    code = products.code
    lib = library.load(build_library(code.stem, code.files, code.runtime))
    n = round((np.sqrt(1 + 4 * len(products.system.states)) - 1) / 2)
    states = [s.name for s in products.system.states[:n]]
    column = {name: i + 1 for i, name in enumerate(lib.columns)}  # rows: time first
    slots = [lib.slot(start_parameter(name)) for name in states]
    tangent = [column[tangent_name(i, j)] for i in range(n) for j in range(n)]
    return _Variational(lib, products.system.name, states, slots,
                        [column[name] for name in states], np.array(tangent))
