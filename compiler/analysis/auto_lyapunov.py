"""A quadratic Lyapunov function for the linearisation: A^T P + P A = -Q, or A_d^T P A_d - P = -Q.

Q is the identity in balanced state coordinates z = S^-1 x (S diagonal, from LAPACK's
balancing of A): in SI units states differ by many orders of magnitude (pressures in Pa
beside positions in m) and Q = I in x would make P too ill-conditioned to compute. In x,
Q = S^-2 and P = S^-1 P_z S^-1; both are reported. For a loop sampled every T seconds,
A_d = exp(A T): the closed loop observed at its sampling instants.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg


@dataclass
class AutoLyapunov:
    P: np.ndarray | None
    Q: np.ndarray
    sample_time: float | None
    decay_rate: float | None
    """The largest a with dV/dt <= -a V (continuous), or its equivalent -ln(1 - c)/T."""
    step_factor: float | None
    """Sampled loops: V(k+1) <= step_factor V(k)."""
    reason: str = ""
    """Why there is no P (the linearisation is not asymptotically stable)."""


def auto_lyapunov(A: np.ndarray, sample_time: float | None = None) -> AutoLyapunov:
    """P > 0 for x' = A x (or x(k+1) = exp(A T) x(k)), with Q = I."""
    _, (scale, _) = scipy.linalg.matrix_balance(A, permute=False, separate=True)
    inverse = 1.0 / scale
    Q = np.diag(inverse**2)
    A = A * scale[None, :] / scale[:, None]
    if sample_time is None:
        abscissa = np.max(np.linalg.eigvals(A).real)
        if abscissa >= 0:
            return AutoLyapunov(None, Q, None, None, None,
                                f"A has an eigenvalue with real part {abscissa:.6g} >= 0")
        P = scipy.linalg.solve_continuous_lyapunov(A.T, -np.eye(len(A)))
    else:
        A_d = scipy.linalg.expm(A * sample_time)
        radius = np.max(np.abs(np.linalg.eigvals(A_d)))
        if radius >= 1:
            return AutoLyapunov(None, Q, sample_time, None, None,
                                f"exp(A T) has spectral radius {radius:.6g} >= 1")
        P = scipy.linalg.solve_discrete_lyapunov(A_d.T, np.eye(len(A)))
    P = (P + P.T) / 2
    if np.min(np.linalg.eigvalsh(P)) <= 0:
        return AutoLyapunov(None, Q, sample_time, None, None,
                            "the Lyapunov equation is too ill-conditioned: P is not positive")
    c = float(np.min(scipy.linalg.eigh(np.eye(len(A)), P, eigvals_only=True)))
    P = P * inverse[None, :] * inverse[:, None]
    if sample_time is None:
        return AutoLyapunov(P, Q, None, c, None)
    factor = 1.0 - c
    rate = -math.log(factor) / sample_time if factor > 0 else math.inf
    return AutoLyapunov(P, Q, sample_time, rate, factor)
