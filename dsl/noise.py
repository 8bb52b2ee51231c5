"""The band-limited noise signal as a sympy function, `band_noise(t, seed, low, high, n)`:

    sqrt(2/n) sum_{k<n} cos(2 pi f_k t + phi_k),   f_k = low + (k + u_k) (high - low)/n,
                                                   phi_k = 2 pi v_k,

a unit-rms signal of flat spectrum on [low, high] Hz (the spectral representation), with
(u_k, v_k) the k-th pair of SplitMix64 draws from `seed`. runtime_c/dy_noise.h computes the
same numbers in the same order, so the generated code carries five numbers, not n cosines,
and Python (the analyses, the tests) evaluates the signal as C does. The function has no
time derivative: it stays opaque to sympy and is constant for the Jacobian."""
from __future__ import annotations

from functools import lru_cache

import numpy as np
import sympy

MAX_SEED = 2**31 - 1
"""Seeds reach C as int literals."""
_MASK = 2**64 - 1
_UNIT = 2.0 ** -53


def _splitmix64(state: int) -> tuple[int, int]:
    state = (state + 0x9E3779B97F4A7C15) & _MASK
    z = state
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & _MASK
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & _MASK
    return state, z ^ (z >> 31)


@lru_cache(maxsize=64)
def noise_components(seed: int, low: float, high: float, n: int) -> tuple[np.ndarray, np.ndarray]:
    """The frequencies in Hz and the phases in rad of the n cosines."""
    state, width = seed, (high - low) / n
    frequencies, phases = np.empty(n), np.empty(n)
    for k in range(n):
        state, first = _splitmix64(state)
        state, second = _splitmix64(state)
        frequencies[k] = low + (k + (first >> 11) * _UNIT) * width
        phases[k] = 2.0 * np.pi * ((second >> 11) * _UNIT)
    return frequencies, phases


def noise_value(t, seed, low, high, n):
    """The signal at time(s) t, as numpy (lambdify calls this through `_imp_`)."""
    frequencies, phases = noise_components(int(seed), float(low), float(high), int(n))
    times = np.asarray(t, dtype=float)
    waves = np.cos(2.0 * np.pi * frequencies * times[..., None] + phases)
    return np.sqrt(2.0 / int(n)) * waves.sum(axis=-1)


class band_noise(sympy.Function):
    """band_noise(t, seed, low, high, n); see the module docstring."""

    nargs = 5
    _imp_ = staticmethod(noise_value)

    def _eval_evalf(self, prec):
        if all(arg.is_number for arg in self.args):
            return sympy.Float(float(noise_value(*(float(a) for a in self.args))), prec)
        return None

    def _eval_derivative(self, s):
        if s in self.args[0].free_symbols:
            raise ValueError("a noise signal has no time derivative")
        return sympy.Integer(0)
