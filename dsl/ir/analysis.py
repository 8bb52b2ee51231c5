"""The `lyapunov:` and `operating_points:` sections as read (dsl/yaml/analysis.py)."""
from __future__ import annotations

from dataclasses import dataclass, field

import sympy

from dynco.dsl.source import SourceLoc

DEFAULT_SAMPLES = 4000


@dataclass
class Definition:
    name: str
    expr: sympy.Expr
    loc: SourceLoc


@dataclass
class Interval:
    low: float
    high: float
    loc: SourceLoc


@dataclass
class LyapunovSection:
    """A candidate Lyapunov function V of error coordinates, and what is claimed of it."""

    loc: SourceLoc
    function: Definition
    coordinates: dict[str, Definition] = field(default_factory=dict)
    constants: dict[str, Definition] = field(default_factory=dict)
    decay: Definition | None = None
    region: dict[str, Interval] = field(default_factory=dict)
    samples: int = DEFAULT_SAMPLES
    doc: str = ""


@dataclass
class OperatingPoint:
    """Where to linearise: a frozen time, guesses for states, held values of inputs."""

    name: str
    loc: SourceLoc
    time: Definition | None = None
    states: dict[str, Definition] = field(default_factory=dict)
    inputs: dict[str, Definition] = field(default_factory=dict)
    doc: str = ""
