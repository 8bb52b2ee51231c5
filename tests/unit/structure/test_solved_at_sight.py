"""A residual `u + rest` solved at sight gives what the matrix route gives
(sympy.linear_eq_to_matrix, then the division by the coefficient): the same expression,
so the generated C does not change; other residuals are left to that route."""
from __future__ import annotations

import pytest
import sympy

from dynco.compiler.phases.structure import solved_at_sight

u, x, v, k, c, m = sympy.symbols("u x v k c m", real=True)


def by_matrix(residual: sympy.Expr) -> sympy.Expr:
    matrix, rhs = sympy.linear_eq_to_matrix([residual], [u])
    return rhs[0] / matrix[0, 0]


@pytest.mark.parametrize("residual", [
    u - v, u - (k * (x - v) + c * (x - v) ** 3) / m, u + 2 * x - sympy.sin(v) * k,
    u - (x - v) * (x + v), u - sympy.Rational(1, 3) * x - 1.5, u + sympy.exp(-x / m) - c,
    u - (-(k * x) - c * v) / m])
def test_the_same_expression_as_the_matrix_route(residual):
    solved = solved_at_sight(residual, u)
    assert solved is not None
    assert solved == by_matrix(residual)
    assert sympy.srepr(solved) == sympy.srepr(by_matrix(residual))


@pytest.mark.parametrize("residual", [2 * u - v, -u + v, u * x - v, u - v * u, u ** 2 - v,
                                      u - sympy.sin(u) - v])
def test_other_residuals_go_the_matrix_route(residual):
    assert solved_at_sight(residual, u) is None
