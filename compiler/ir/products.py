"""What one pipeline run hands to its consumers: every IR it produced, in pipeline order."""
from __future__ import annotations

from dataclasses import dataclass

from dynco.compiler.ir.code import DerivedModel
from dynco.compiler.ir.flat import FlatModel
from dynco.compiler.ir.system import OdeSystem
from dynco.dsl.ir.model import ModelIR


@dataclass
class Products:
    """The model as read, the flat model and the equation system; `derived` and `code`
    only when the run went that far."""

    model: ModelIR
    flat: FlatModel
    system: OdeSystem
    derived: DerivedModel | None = None
    code: object | None = None
    """What the target generated from `derived` (GeneratedCode, EmbeddedCode)."""
