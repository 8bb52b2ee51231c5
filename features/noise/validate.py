"""Scope checks of the `noise:` section."""
from __future__ import annotations

from dataclasses import replace
from typing import Callable

from dynco.dsl.ir.model import ModelIR
from dynco.dsl.names import check_identifier
from dynco.dsl.source import DyncoError

ParameterCheck = Callable[..., None]
"""The validator's check that an expression uses parameters only: (expr, model, loc, what)."""


def validate_noise(model: ModelIR, require_parameters: ParameterCheck) -> None:
    """Signal names are new and unique; an rms uses parameters only."""
    seen = replace(model, noise={}).signal_names()
    for signal in model.noise.values():
        check_identifier(signal.name, signal.loc, "noise signal")
        if signal.name in seen:
            raise DyncoError(f"duplicate name {signal.name!r}: the noise signal clashes with a "
                             f"declaration at line {seen[signal.name].line}", signal.loc,
                             "every name of a model must be unique")
        seen[signal.name] = signal.loc
        require_parameters(signal.rms, model, signal.rms_loc, f"the rms of {signal.name}")
