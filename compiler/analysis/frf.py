"""Frequency response of a linearisation (`dynco analyze --frf`): H(jw) = C (jw I - A)^-1 B + D
solved from the state-space matrices at each frequency (no transfer-function polynomials,
which lose accuracy on lightly damped modal models), with each channel's peak."""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from dynco.compiler.analysis.linearise import Linearisation
from dynco.dsl.source import DyncoError, SourceLoc

DEFAULT_POINTS = 800
_HINT = ("--frf LOW:HIGH[:POINTS] in rad/s, or in Hz with --hz, e.g. --frf 10:30:201 --hz; "
         "a bare --frf chooses the band from the poles")


@dataclass(frozen=True)
class FrequencyBand:
    """Frequencies from `low` to `high` (Hz when `hz`, else rad/s); None: from the poles."""
    low: float | None = None
    high: float | None = None
    points: int = DEFAULT_POINTS
    hz: bool = False


@dataclass
class ChannelResponse:
    input: str
    output: str
    values: np.ndarray
    """The complex response H(jw) at each frequency of the band."""
    peak_frequency: float
    """Where |H| is largest in the band (refined between grid points)."""
    peak_magnitude: float

    @property
    def magnitude(self) -> np.ndarray:
        return np.abs(self.values)

    @property
    def phase_deg(self) -> np.ndarray:
        """The phase in degrees, unwrapped along the band."""
        return np.degrees(np.unwrap(np.angle(self.values)))


@dataclass
class FrequencyResponse:
    frequencies: np.ndarray
    """In Hz when `hz`, else rad/s."""
    hz: bool
    channels: list[ChannelResponse]

    @property
    def unit(self) -> str:
        return "Hz" if self.hz else "rad/s"


def parse_band(text: str | None, hz: bool = False) -> FrequencyBand:
    """`LOW:HIGH[:POINTS]` (the command line's --frf) as a band; empty text: from the poles."""
    if not text:
        return FrequencyBand(hz=hz)
    fields = text.split(":")
    try:
        if len(fields) not in (2, 3):
            raise ValueError
        low, high = float(fields[0]), float(fields[1])
        points = int(fields[2]) if len(fields) == 3 else DEFAULT_POINTS
    except ValueError:
        raise DyncoError(f"cannot read the band {text!r}", SourceLoc("--frf"), _HINT) from None
    if not (0 <= low < high and math.isfinite(high)) or points < 2:
        raise DyncoError(f"the band {text!r} needs 0 <= LOW < HIGH and at least 2 points",
                         SourceLoc("--frf"), _HINT)
    return FrequencyBand(low, high, points, hz)


def frequency_response(lin: Linearisation, band: FrequencyBand) -> FrequencyResponse:
    """Every channel's response over `band` (a logarithmic grid when the band starts above 0
    and spans more than a decade, else a linear one)."""
    if not lin.inputs or not lin.outputs:
        missing = "inputs" if not lin.inputs else "outputs"
        raise DyncoError(f"the linearisation of {lin.name} has no {missing}: a frequency "
                         "response needs a channel from an input to an output",
                         SourceLoc("--frf"), "choose them with --inputs and --outputs "
                         "(an output may be a state)")
    frequencies = _grid(lin, band)
    omega = frequencies * (2 * np.pi if band.hz else 1.0)
    values = _response(lin.A, lin.B, lin.C, lin.D, omega)
    scale = 2 * np.pi if band.hz else 1.0
    channels = []
    for i, y in enumerate(lin.outputs):
        for j, u in enumerate(lin.inputs):
            def magnitude(f: float) -> float:
                return abs(_response(lin.A, lin.B[:, j:j + 1], lin.C[i:i + 1, :],
                                     lin.D[i:i + 1, j:j + 1], np.array([f * scale]))[0, 0, 0])
            channels.append(ChannelResponse(u, y, values[i, j],
                                            *_refined_peak(frequencies, values[i, j], magnitude)))
    return FrequencyResponse(frequencies, band.hz, channels)


def _refined_peak(frequencies: np.ndarray, values: np.ndarray, magnitude) -> tuple[float, float]:
    """The grid's largest |H|, refined by a bounded search between its neighbours."""
    from scipy.optimize import minimize_scalar
    k = int(np.argmax(np.abs(values)))
    if k in (0, frequencies.size - 1):
        return float(frequencies[k]), float(abs(values[k]))
    found = minimize_scalar(lambda f: -magnitude(f), bounds=(frequencies[k - 1],
                            frequencies[k + 1]), method="bounded",
                            options={"xatol": 1e-10 * frequencies[k + 1]})
    return float(found.x), float(-found.fun)


def _response(A, B, C, D, omega: np.ndarray) -> np.ndarray:
    """H(jw) for each w, as an array [output, input, frequency]."""
    A, B, C, D = (np.asarray(m, float) for m in (A, B, C, D))
    n = A.shape[0]
    out = np.empty((C.shape[0], B.shape[1], omega.size), complex)
    for k, w in enumerate(omega):
        solved = np.linalg.solve(1j * w * np.eye(n) - A, B) if n else np.zeros((0, B.shape[1]))
        out[:, :, k] = C @ solved + D
    return out


def _grid(lin: Linearisation, band: FrequencyBand) -> np.ndarray:
    if band.low is None:
        omega = _decades_around_corners(lin, band.points)
        return omega / (2 * np.pi) if band.hz else omega
    if band.low > 0 and band.high / band.low > 10:
        return np.logspace(math.log10(band.low), math.log10(band.high), band.points)
    return np.linspace(band.low, band.high, band.points)


def _decades_around_corners(lin: Linearisation, points: int) -> np.ndarray:
    """rad/s from a decade below the slowest pole or zero to a decade above the fastest."""
    corners = np.abs(np.concatenate([lin.poles, *[c.zeros for c in lin.channels]]))
    corners = corners[corners > 1e-12]
    low, high = (corners.min(), corners.max()) if corners.size else (1.0, 1.0)
    return np.logspace(math.floor(math.log10(low)) - 1, math.ceil(math.log10(high)) + 1, points)
