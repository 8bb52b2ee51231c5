"""Scope checks of the `noise:` section."""
from __future__ import annotations

from dataclasses import replace
from typing import Callable

from dynco.dsl.ir.model import ModelIR
from dynco.dsl.names import claim_name

ParameterCheck = Callable[..., None]
"""The validator's check that an expression uses parameters only: (expr, model, loc, what)."""


def validate_noise(model: ModelIR, require_parameters: ParameterCheck) -> None:
    """Signal names are new and unique; an rms uses parameters only."""
    seen = replace(model, noise={}).signal_names()
    for signal in model.noise.values():
        claim_name(seen, signal.name, signal.loc, "noise signal")
        require_parameters(signal.rms, model, signal.rms_loc, f"the rms of {signal.name}")
