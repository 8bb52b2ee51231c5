"""The `embedded:` section as read (dsl/yaml/embedded.py): defaults of the embedded target.

No sympy here: the CLI offers METHODS and REALS before anything is parsed.
"""
from __future__ import annotations

from dataclasses import dataclass

from dynco.dsl.source import SourceLoc

METHODS = ("euler", "rk4", "implicit-euler", "linearly-implicit-euler")
REALS = ("float", "double")


@dataclass
class EmbeddedSection:
    loc: SourceLoc
    method: str | None = None
    dt: float | None = None
    real: str | None = None
    newton_iterations: int | None = None
    implicit: tuple[str, ...] | None = None
    implicit_loc: SourceLoc | None = None
