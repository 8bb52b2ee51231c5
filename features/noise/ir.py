"""The `noise:` section as read (reader.py); flatten.py lowers each signal to a variable."""
from __future__ import annotations

from dataclasses import dataclass

import sympy

from dynco.dsl.source import SourceLoc


@dataclass
class NoiseSignal:
    """A stationary random signal of flat one-sided spectrum on [low, high] Hz and root mean
    square `rms`, realised by `components` cosines of seeded frequencies and phases."""

    name: str
    low: float
    high: float
    rms: sympy.Expr
    """A constant or an expression of parameters (so that --param can scale it)."""
    seed: int
    components: int
    unit: str | None
    loc: SourceLoc
    rms_loc: SourceLoc
    doc: str = ""
