"""Shared by the multibody tests: dynco's M(y) and Q(y, z), evaluated numerically."""
from __future__ import annotations

import numpy as np
import sympy

from dynco.compiler.ir.linear_system import CHOLESKY
from dynco.compiler.pipeline import run
from dynco.dsl.expr import symbol


def _evaluated_assignments(ode, state: dict[str, float]) -> dict[sympy.Symbol, sympy.Expr]:
    """Parameters at defaults, `state`, time 0, and every assignment of `ode` evaluated."""
    env: dict[sympy.Symbol, sympy.Expr] = {}
    for par in ode.parameters:
        env[symbol(par.name)] = sympy.Float(float(par.value.xreplace(env)))
    env.update({symbol(name): sympy.Float(value) for name, value in state.items()})
    env[symbol("time")] = sympy.Float(0)
    for sym, expr in ode.assignments:
        env[sym] = expr.xreplace(env)
    return env


def evaluate_mass_system(model_ir, state: dict[str, float]) -> tuple[np.ndarray, np.ndarray]:
    """dynco's mass matrix and generalized forces at `state` (parameters at defaults)."""
    ode = run(model_ir, through="structure").system
    env = _evaluated_assignments(ode, state)
    system = next(s for s in ode.linear_systems if s.method == CHOLESKY)
    n = system.size
    mass = np.zeros((n, n))
    for (row, col), expr in system.matrix.items():
        mass[row, col] = mass[col, row] = float(expr.xreplace(env))
    forces = np.array([float(e.xreplace(env)) for e in system.rhs])
    return mass, forces


def close(a: np.ndarray, b: np.ndarray, rtol: float = 1e-12) -> bool:
    scale = max(np.abs(b).max(), 1e-300)
    return bool(np.abs(a - b).max() <= rtol * scale)


def evaluate_accelerations(model_ir, state: dict[str, float], speeds: list[str]) -> np.ndarray:
    """dynco's der(speed) at `state` where the model solves no mass matrix (articulated
    bodies: features/multibody/articulated.py)."""
    ode = run(model_ir, through="structure").system
    assert not any(s.method == CHOLESKY for s in ode.linear_systems), "M z' = Q is solved"
    env = _evaluated_assignments(ode, state)
    return np.array([float(env[symbol(f"der({name})")]) for name in speeds])
