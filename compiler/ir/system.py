"""The equation system after structure analysis: what every target and analysis reads.

x' = f(t, x, p) as assignments in evaluation order, with the derivatives that numerically
solved linear systems determine in between, and the sampled blocks on one schedule.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import sympy

from dynco.compiler.ir.flat import FlatParameter, FlatState
from dynco.compiler.ir.linear_system import LinearSystem
from dynco.dsl.expr import symbol
from dynco.dsl.ir import model as ir
from dynco.dsl.source import SourceLoc


@dataclass
class DiscreteSchedule:
    base_period: float
    states: list[FlatState]
    every: list[int]
    """Per state: base periods between its updates."""
    updates: list[sympy.Expr]
    """Per state: its next value, in terms of the current values."""
    loc: SourceLoc
    """Where the first discrete block is declared."""


@dataclass
class OdeSystem:
    """x' = f(t, x, p): assignments evaluated in order give every derivative."""

    name: str
    doc: str
    loc: SourceLoc
    states: list[FlatState]
    parameters: list[FlatParameter]
    """Free parameters first (declaration order), then dependent ones in evaluation order."""
    assignments: list[tuple[sympy.Symbol, sympy.Expr]]
    derivatives: list[sympy.Symbol]
    """The symbol that holds der(x) for each state, in state order."""
    outputs: list[tuple[str, sympy.Expr]]
    """The top-level outputs y = h(t, x, p), by name."""
    variables: list[str]
    """The algebraic variables, assigned or solved (not the aliases of component inputs
    and outputs)."""
    experiment: ir.Experiment
    sources: tuple[str, ...]
    linear_systems: list[tuple[int, LinearSystem]] = field(default_factory=list)
    """(position, system): solved numerically after the first `position` assignments;
    the derivatives it determines have no assignment."""
    discrete: DiscreteSchedule | None = None
    """The sampled blocks; their states are known symbols here, like parameters."""


def derivative_symbol(state: str) -> sympy.Symbol:
    """The symbol standing for der(state) once equations are solved."""
    return symbol(f"der({state})")
