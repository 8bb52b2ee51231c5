"""Lowering of noise signals (ir.py) to variables of time: `rms * band_noise(t, seed, low,
high, n)` (dsl/noise.py), a stationary signal of flat spectrum on the band whose time-
averaged square is rms^2. The C of every target computes it with runtime_c/dy_noise.h
from those five numbers, so the CVODE executable, the in-process library and the embedded
loop give the same signal; it is smooth, so the solver needs no events."""
from __future__ import annotations

import sympy

from dynco.compiler.ir.flat import FlatModel, FlatVariable
from dynco.dsl.expr import TIME, symbol
from dynco.dsl.noise import band_noise
from dynco.features.noise.ir import NoiseSignal


def lower_noise(flat: FlatModel, signals: dict[str, NoiseSignal], prefix: str, rename) -> None:
    """Add every noise signal of a model (its name under `prefix`) to `flat` as a variable."""
    for signal in signals.values():
        name = prefix + signal.name
        # the time under a unit-free name: the band's frequencies are plain numbers in Hz
        clock = symbol(f"{name}.clock")
        flat.variables[clock.name] = FlatVariable(clock.name, TIME, None, "", signal.loc,
                                                  alias=True)
        wave = band_noise(clock, sympy.Integer(signal.seed), sympy.Float(signal.low),
                          sympy.Float(signal.high), sympy.Integer(signal.components))
        flat.variables[name] = FlatVariable(name, rename(signal.rms) * wave, signal.unit,
                                            signal.doc, signal.loc)
