"""The Python DSL's noise signals (dsl/python/builder.py's Model.noise): the same
NoiseSignal as a `noise:` entry, with the reader's limits."""
from __future__ import annotations

import sympy

from dynco.dsl.limits import MAX_NOISE_COMPONENTS
from dynco.dsl.noise import MAX_SEED
from dynco.dsl.source import DyncoError, SourceLoc
from dynco.features.noise.ir import NoiseSignal


def new_signal(name: str, band: tuple[float, float], rms: sympy.Expr, seed: int,
               components: int, unit: str | None, doc: str, loc: SourceLoc) -> NoiseSignal:
    low, high = (float(f) for f in band)
    if not 0 <= low < high:
        raise DyncoError(f"the band of noise signal {name} needs 0 <= low < high, got "
                         f"[{low:g}, {high:g}]", loc, "band=(low, high) in Hz")
    for key, value, most in (("seed", seed, MAX_SEED),
                             ("components", components, MAX_NOISE_COMPONENTS)):
        least = 0 if key == "seed" else 1
        if isinstance(value, bool) or not isinstance(value, int) or not least <= value <= most:
            raise DyncoError(f"{key} of noise signal {name} must be an integer from {least} "
                             f"to {most}, got {value!r}", loc)
    return NoiseSignal(name, low, high, rms, seed, components, unit, loc, loc, doc)
