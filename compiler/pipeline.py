"""The pipeline, stage after stage: ModelIR -> ... -> C sources for a target."""
from __future__ import annotations

from dynco.compiler.codegen import GeneratedCode, generate
from dynco.compiler.derive import derive
from dynco.compiler.flatten import FlatModel, flatten
from dynco.compiler.mechanics import equations_of_motion
from dynco.compiler.structure import OdeSystem, analyse_structure
from dynco.compiler.units import check_units
from dynco.dsl.ir import ModelIR
from dynco.dsl.validate import validate


def to_ode(model: ModelIR) -> tuple[FlatModel, OdeSystem]:
    """Validate, flatten, check units, derive the equations of motion, solve the structure."""
    flat = equations_of_motion(check_units(flatten(validate(model))))
    return flat, analyse_structure(flat)


def to_simulation_code(model: ModelIR) -> GeneratedCode:
    """The C sources of the CVODE simulation target."""
    _, ode = to_ode(model)
    return generate(derive(ode))
