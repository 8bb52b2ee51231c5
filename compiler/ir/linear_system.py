"""A block of derivatives determined by a linear system A u = b, solved numerically in C.

The mechanics stage hands the mass-matrix equations M(y) z' = Q(y, z) (symmetric
positive definite: Cholesky) and the kinematics K(y) y' = z (general: LU with
pivoting) to the structure stage this way, so that neither is inverted symbolically.
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy

from dynco.dsl.source import SourceLoc

CHOLESKY = "cholesky"
LU = "lu"


@dataclass
class LinearSystem:
    states: list[str]
    """The system determines der(state) for each of these, in this order."""
    matrix: dict[tuple[int, int], sympy.Expr]
    """Nonzero entries (row, col); for CHOLESKY only the lower triangle row >= col."""
    rhs: list[sympy.Expr]
    method: str
    label: str
    loc: SourceLoc

    @property
    def size(self) -> int:
        return len(self.states)

    def expressions(self) -> list[sympy.Expr]:
        return list(self.matrix.values()) + list(self.rhs)
