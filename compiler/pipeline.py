"""The pipeline: the one place where phases are chained (docs/architecture.md).

Every front door (the CLI, the Python API, the embedded target, `dynco analyze`) calls
`run`; no other module calls two phases in a row.
"""
from __future__ import annotations

import os
from typing import Callable, Literal

from dynco.compiler.ir.code import DerivedModel
from dynco.compiler.ir.products import Products
from dynco.compiler.ir.system import OdeSystem
from dynco.compiler.phases.derive import derive
from dynco.compiler.phases.flatten import flatten
from dynco.compiler.phases.structure import analyse_structure
from dynco.compiler.phases.tangent_linear import tangent_linear
from dynco.compiler.phases.units import check_units
from dynco.compiler.progress import Progress, heartbeat
from dynco.compiler.size_limit import check_derivation_time, derivation_seconds, model_size
from dynco.compiler.timings import Timings, stage, timed
from dynco.dsl.ir.model import ModelIR
from dynco.dsl.python.builder import Model
from dynco.dsl.validate import validate
from dynco.dsl.yaml.model import load_model_file
from dynco.features.events.phase import locate_events
from dynco.features.multibody.phase import equations_of_motion

ModelSource = str | os.PathLike | Model | ModelIR
"""A model file, a Python DSL model, or a model already read."""
ANNOUNCE_SECONDS = 2.0
"""A derivation estimated to take at least this long is announced with its size."""


def read(source: ModelSource, timings: Timings | None = None) -> ModelIR:
    """The model as read from a file or built by the Python DSL."""
    if isinstance(source, ModelIR):
        return source
    if isinstance(source, Model):
        return stage(timings, "read", source.build)
    return stage(timings, "read", load_model_file, source)


def run(source: ModelSource, through: Literal["structure", "derive"] = "derive",
        target: Callable[[DerivedModel], object] | None = None,
        progress: Progress | None = None, timings: Timings | None = None,
        variational: bool = False) -> Products:
    """Validate, flatten, check units, derive the equations of motion, solve the structure,
    (with `variational`) append the tangent map's equations Phi' = J Phi,
    then (through="derive") derive the code blocks and hand them to `target`. A long
    derivation reports through `progress`: its size first, then every few seconds; each
    phase's time goes into `timings`."""
    model = stage(timings, "validate", validate, read(source, timings))
    with heartbeat(progress, f"analysing the structure of {model.name}"):
        flat = stage(timings, "flatten", flatten, model)
        flat = stage(timings, "units", check_units, flat)
        flat = stage(timings, "multibody", equations_of_motion, flat)
        flat = stage(timings, "events", locate_events, flat)
        system = stage(timings, "structure", analyse_structure, flat)
        if variational:
            system = stage(timings, "tangent linear", tangent_linear, system)
    if through == "structure":
        return Products(model, flat, system)
    check_derivation_time(system, model.loc)
    _announce(system, progress)
    with heartbeat(progress, f"deriving {system.name}"):
        # a target that locates events (`locates_events`) gets the switches at events
        switching = getattr(target, "locates_events", False)
        with timed(timings, "derive"):
            derived = derive(system, switching=switching)
    code = stage(timings, "generate", target, derived) if target else None
    return Products(model, flat, system, derived, code)


def _announce(system: OdeSystem, progress: Progress | None) -> None:
    estimate = derivation_seconds(system)
    if progress is not None and estimate >= ANNOUNCE_SECONDS:
        progress(f"{system.name}: {len(system.states)} states and "
                 f"{model_size(system) - len(system.states)} assigned values to derive "
                 f"(at least {estimate:.0f} s)")
