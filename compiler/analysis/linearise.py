"""Linearisation at an equilibrium: A, B, C, D (from compiler.analysis.jacobian, symbolic where
the loop is explicit), poles, zeros, gains."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.linalg
import sympy

from dynco.compiler.analysis.equilibrium import Equilibrium
from dynco.compiler.analysis.jacobian import averaged_switches, jacobians, numeric_jacobians
from dynco.compiler.analysis.system import ClosedLoop, model_file
from dynco.dsl.expr import TIME
from dynco.dsl.source import DyncoError, SourceLoc

_SIMPLIFY_OPS = 300
"""Entries bigger than this are only cancelled, not simplified (simplify is slow)."""
_CANCEL = 1e-6
"""Relative distance below which a pole and a zero of a channel cancel."""


@dataclass
class Channel:
    """The transfer function from one input to one output: gain * prod(s - z) / prod(s - p)."""

    output: str
    input: str
    gain: float
    zeros: np.ndarray
    poles: np.ndarray
    dc_gain: float | None
    """None when a pole at the origin is left after cancellation."""

    def numerator(self) -> np.ndarray:
        """Coefficients, highest power first."""
        return self.gain * np.atleast_1d(np.real_if_close(np.poly(self.zeros)))

    def denominator(self) -> np.ndarray:
        return np.atleast_1d(np.real_if_close(np.poly(self.poles)))


@dataclass
class Linearisation:
    states: list[str]
    inputs: list[str]
    outputs: list[str]
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    symbolic: dict[str, sympy.Matrix] | None
    """A, B, C, D in the free parameters, when they do not depend on the numeric equilibrium."""
    poles: np.ndarray
    transmission_zeros: np.ndarray | None
    """For square systems with inputs; None otherwise."""
    channels: list[Channel]
    name: str = ""
    """The model's name (the python-control system's)."""
    averaged_switches: list[str] = field(default_factory=list)
    """The switches on whose surface the operating point lies: their conditions, as text.
    A, B, C, D take the mean of the slopes on either side there (as the simulation's
    difference Jacobian does), not either branch's."""

    @property
    def stable(self) -> bool:
        return bool(np.all(self.poles.real < 0))

    def to_control(self, tf: bool = False):
        """This linearisation as a python-control `StateSpace` (with `tf=True` its
        `TransferFunction`), signals named as in the model with `.` written `_`."""
        if tf:
            return self.transfer_function()
        import control
        return control.ss(self.A, self.B, self.C, self.D, name=self.name or None,
                          **self._control_names())

    def transfer_function(self):
        """The channels' transfer functions (pole-zero pairs cancelled, as printed) as one
        python-control `TransferFunction`, outputs by inputs."""
        import control
        by_pair = {(c.output, c.input): c for c in self.channels}
        numerators = [[list(by_pair[y, u].numerator()) if by_pair[y, u].gain else [0.0]
                       for u in self.inputs] for y in self.outputs]
        denominators = [[list(by_pair[y, u].denominator()) if by_pair[y, u].gain else [1.0]
                         for u in self.inputs] for y in self.outputs]
        names = self._control_names()
        return control.tf(numerators, denominators, name=self.name or None,
                          inputs=names["inputs"], outputs=names["outputs"])

    def _control_names(self) -> dict[str, list[str]]:
        names = {"states": self.states, "inputs": self.inputs, "outputs": self.outputs}
        return {kind: control_names(kind, signals) for kind, signals in names.items()}


def control_names(kind: str, names: list[str]) -> list[str]:
    """python-control reserves `.` for `system.signal`: `plant.y` becomes `plant_y`."""
    renamed = [n.replace(".", "_") for n in names]
    if len(set(renamed)) < len(renamed):
        clash = sorted({n for n, r in zip(names, renamed) if renamed.count(r) > 1})
        raise DyncoError(f"the {kind} {', '.join(clash)} have the same python-control name "
                         "once `.` is written `_`", SourceLoc("python-control"),
                         "rename one of them in the model")
    return renamed


def linearise(loop: ClosedLoop, equilibrium: Equilibrium, inputs: list[str] | None = None,
              outputs: list[str] | None = None) -> Linearisation:
    """The linearisation of `loop` at `equilibrium`: symbolic when every block is explicit,
    else by implicit differentiation at the point (then without symbolic entries).
    `inputs` (unconnected inputs) and `outputs` (top-level outputs or states) choose the
    channels; by default every unconnected input and every top-level output."""
    kept = [i for i in range(len(loop.states)) if i not in equilibrium.drifting]
    states = [loop.states[i].name for i in kept]
    columns, rows = _chosen_inputs(loop, inputs), _chosen_outputs(loop, states, outputs)
    switches: list[str] = []
    if loop.implicit:
        general = None
        numeric = numeric_jacobians(loop, equilibrium.substitution(loop))
        switches = averaged_switches(loop, equilibrium.substitution(loop))
    else:
        general = jacobians(loop)
        point = {s: sympy.Float(v, 17) for s, v in equilibrium.substitution(loop).items()}
        numeric = {k: _to_array(m.xreplace(point)) for k, m in general.items()}
    if equilibrium.drifting:  # a steady motion: the deviations of the states at rest
        numeric = _of_states(numeric, kept)
        general = _of_states(general, kept) if general else None
    A, B, C, D = _select(numeric, columns, rows, np.vstack, np.eye,
                         lambda r, c: np.zeros((r, c)))
    symbolic = _symbolic(loop, general, equilibrium) if general else None
    if symbolic:
        symbolic = dict(zip("ABCD", _select(symbolic, columns, rows,
                                            lambda blocks: sympy.Matrix.vstack(*blocks),
                                            sympy.eye, sympy.zeros)))
    input_names = [loop.inputs[j].name for j in columns]
    output_names = [(loop.output_names + states)[row] for row in rows]
    poles = np.linalg.eigvals(A) if A.size else np.zeros(0, complex)
    return Linearisation(
        states=states, inputs=input_names, outputs=output_names,
        A=A, B=B, C=C, D=D, symbolic=symbolic, poles=poles,
        transmission_zeros=_transmission_zeros(A, B, C, D),
        channels=[_channel(A, B[:, [j]], C[[i], :], D[i, j], out, inp, poles)
                  for i, out in enumerate(output_names) for j, inp in enumerate(input_names)],
        name=loop.ode.name, averaged_switches=switches)


def _chosen_inputs(loop: ClosedLoop, names: list[str] | None) -> list[int]:
    available = [u.name for u in loop.inputs]
    if names is None:
        return list(range(len(available)))
    return [_index(name, available, "unconnected input", "inputs", loop)
            for name in _once(names, "inputs", loop)]


def _chosen_outputs(loop: ClosedLoop, states: list[str], names: list[str] | None
                    ) -> list[int]:
    """Rows of [C; I]: a top-level output's index, or len(outputs) + a state's index."""
    available = loop.output_names + states
    if names is None:
        return list(range(len(loop.output_names)))
    return [_index(name, available, "top-level output or state", "outputs", loop)
            for name in _once(names, "outputs", loop)]


def _once(names: list[str], flag: str, loop: ClosedLoop) -> list[str]:
    twice = sorted({n for n in names if names.count(n) > 1})
    if twice:
        raise DyncoError(f"--{flag} names {', '.join(twice)} more than once",
                         model_file(loop.model), "name each signal once")
    return names


def _index(name: str, available: list[str], kind: str, flag: str, loop: ClosedLoop) -> int:
    if name in available:
        return available.index(name)
    raise DyncoError(f"the model has no {kind} {name!r} to linearise with", model_file(loop.model),
                     f"--{flag} takes " + (", ".join(available) if available else
                                           f"no names: the model has no {kind}"))


def _select(matrices: dict, columns: list[int], rows: list[int], stack, eye, zeros) -> tuple:
    """A, B, C, D for the chosen input columns and output rows (rows of [C; I], [D; 0])."""
    A, B, C, D = (matrices[k] for k in "ABCD")
    n, m = A.shape[0], B.shape[1]
    C_all, D_all = stack([C, eye(n)]), stack([D, zeros(n, m)])

    def pick(matrix, r: list[int], c: list[int]):
        return matrix[r, :][:, c] if r and c else zeros(len(r), len(c))

    return (A, pick(B, list(range(n)), columns), pick(C_all, rows, list(range(n))),
            pick(D_all, rows, columns))


def _of_states(matrices: dict, kept: list[int]) -> dict:
    """A, B, C, D (numbers or sympy) restricted to the states `kept`."""
    def rows(m):
        return m[kept, :] if isinstance(m, np.ndarray) else m.extract(kept, list(range(m.cols)))

    def columns(m):
        return m[:, kept] if isinstance(m, np.ndarray) else m.extract(list(range(m.rows)), kept)
    return {"A": columns(rows(matrices["A"])), "B": rows(matrices["B"]),
            "C": columns(matrices["C"]), "D": matrices["D"]}


def _to_array(matrix: sympy.Matrix) -> np.ndarray:
    return np.array(matrix.evalf(), dtype=float).reshape(matrix.shape)


def _symbolic(loop: ClosedLoop, general: dict[str, sympy.Matrix],
              equilibrium: Equilibrium) -> dict[str, sympy.Matrix] | None:
    varying = set(loop.states) | set(loop.inputs) | {TIME}
    if equilibrium.exact is not None:
        point = dict(zip(loop.states, equilibrium.exact))
        point.update({u: sympy.Rational(repr(equilibrium.values[u])) for u in loop.inputs})
        point[TIME] = sympy.Rational(repr(equilibrium.time))
        general = {k: m.xreplace(point) for k, m in general.items()}
    elif any(m.free_symbols & varying for m in general.values()):
        return None
    return {k: m.applyfunc(simplify_entry) for k, m in general.items()}


def simplify_entry(expr: sympy.Expr) -> sympy.Expr:
    expr = sympy.cancel(expr)
    return sympy.simplify(expr) if sympy.count_ops(expr) < _SIMPLIFY_OPS else expr


def _balanced(A: np.ndarray, B: np.ndarray, C: np.ndarray
              ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A state scaling that evens out the magnitudes (pressures in Pa beside positions in m)."""
    if not A.size:
        return A, B, C
    _, scale = scipy.linalg.matrix_balance(A, permute=False, separate=True)
    s = scale[0]
    return A * s[None, :] / s[:, None], B / s[:, None], C * s[None, :]


def _finite_generalised_eigenvalues(a: np.ndarray, b: np.ndarray, bound: float) -> np.ndarray:
    if not a.size:
        return np.zeros(0, complex)
    alpha, beta = scipy.linalg.eig(a, b, right=False, homogeneous_eigvals=True)
    finite = np.abs(beta) > 1e-12 * np.abs(alpha)
    values = alpha[finite] / beta[finite]
    return np.sort_complex(values[np.abs(values) < bound])


def _zero_bound(A: np.ndarray) -> float:
    return 1e8 * (1.0 + (np.max(np.abs(np.linalg.eigvals(A))) if A.size else 0.0))


def _pencil_zeros(A, B, C, D) -> np.ndarray:
    A, B, C = _balanced(A, B, C)
    B = B / np.maximum(np.linalg.norm(B, axis=0), 1e-300)[None, :]
    C = C / np.maximum(np.linalg.norm(C, axis=1), 1e-300)[:, None]
    n, m = B.shape
    pencil = np.block([[A, B], [C, D]])
    mass = np.zeros_like(pencil)
    mass[:n, :n] = np.eye(n)
    return _finite_generalised_eigenvalues(pencil, mass, _zero_bound(A))


def _transmission_zeros(A, B, C, D) -> np.ndarray | None:
    if B.shape[1] == 0 or B.shape[1] != C.shape[0]:
        return None
    return _pencil_zeros(A, B, C, D * 1.0)


def _channel(A, b, c, d: float, output: str, input_: str, poles: np.ndarray) -> Channel:
    if d == 0 and not (np.any(c) and np.any(b)):
        return Channel(output, input_, 0.0, np.zeros(0), np.zeros(0), 0.0)
    zeros = _pencil_zeros(A, b, c, np.array([[d]]))
    poles, zeros = _cancel(list(poles), list(zeros))
    probe = 1j * (1.0 + np.max(np.abs(np.concatenate([poles, zeros, [0]]))))
    value = (c @ np.linalg.solve(probe * np.eye(len(A)) - A, b))[0, 0] + d
    gain = float(np.real(value * np.prod(probe - poles) / np.prod(probe - zeros)))
    at_origin = np.abs(poles) <= 1e-9 * (1.0 + np.max(np.abs(poles), initial=0.0))
    dc = None if np.any(at_origin) else float(np.real(gain * np.prod(-zeros) / np.prod(-poles)))
    return Channel(output, input_, gain, zeros, poles, dc)


def _cancel(poles: list[complex], zeros: list[complex]) -> tuple[np.ndarray, np.ndarray]:
    """Remove pole-zero pairs that coincide (modes the channel does not see)."""
    kept = []
    for z in zeros:
        distances = [abs(z - p) for p in poles]
        nearest = int(np.argmin(distances)) if poles else -1
        if nearest >= 0 and distances[nearest] <= _CANCEL * (1.0 + abs(z)):
            poles.pop(nearest)
        else:
            kept.append(z)
    return np.array(poles, complex), np.array(kept, complex)
