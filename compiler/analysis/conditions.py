"""Sufficient conditions on the parameters for a symmetric matrix to be positive definite.

Sylvester's criterion: every leading principal minor positive. Each minor is factored;
factors that are positive whenever the parameters have the signs of their values (a sum
of positive parameters, a square) are set aside as holding, and what is left is the
condition, written `lhs > rhs` with positive terms on each side.
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy

LEADING_MINOR = "leading principal minor"
GERSHGORIN = "diagonal dominance (Gershgorin)"


@dataclass
class Condition:
    lhs: sympy.Expr
    rhs: sympy.Expr
    source: str
    """Where it comes from, e.g. 'leading principal minor 3 of N'."""
    lhs_value: float | None = None
    rhs_value: float | None = None
    sampled: bool = False
    """Evaluated on sampled states (the matrix depends on them), not for all states."""

    @property
    def satisfied(self) -> bool | None:
        if self.lhs_value is None or self.rhs_value is None:
            return None
        return self.lhs_value > self.rhs_value

    @property
    def margin(self) -> float | None:
        """lhs / rhs: how many times over the condition holds (None when rhs is not positive)."""
        if self.lhs_value is None or self.rhs_value is None or self.rhs_value <= 0:
            return None
        return self.lhs_value / self.rhs_value

    def text(self) -> str:
        return f"{expression_text(self.lhs)} > {expression_text(self.rhs)}"


def expression_text(expr: sympy.Expr) -> str:
    return sympy.sstr(expr).replace("**", "^")


def sign_assumptions(values: dict[sympy.Symbol, float]) -> dict[sympy.Symbol, sympy.Symbol]:
    """Each parameter as a symbol that carries the sign of its value."""
    signed = {}
    for sym, value in values.items():
        if value > 0:
            signed[sym] = sympy.Symbol(sym.name, positive=True)
        elif value < 0:
            signed[sym] = sympy.Symbol(sym.name, negative=True)
    return signed


def definiteness_conditions(matrix: sympy.Matrix, name: str,
                            signs: dict[sympy.Symbol, sympy.Symbol]) -> list[Condition]:
    """Conditions for `matrix` > 0 from its leading principal minors, duplicates removed."""
    conditions: list[Condition] = []
    for k in range(1, matrix.rows + 1):
        minor = sympy.cancel(matrix[:k, :k].det(method="berkowitz"))
        condition = _essential(minor, signs)
        source = f"{LEADING_MINOR} {k} of {name}"
        if condition is None:
            continue
        if not any(_same(condition, c) for c in conditions):
            conditions.append(Condition(*_sides(condition), source))
    return conditions


def diagonal_dominance(matrix: sympy.Matrix, name: str,
                       signs: dict[sympy.Symbol, sympy.Symbol]) -> list[Condition]:
    """Gershgorin: N_ii > sum of |N_ij| over j != i, for each row (sufficient for N > 0)."""
    back = {v: k for k, v in signs.items()}
    conditions = []
    for i in range(matrix.rows):
        off = sympy.Add(*(sympy.Abs(matrix[i, j].xreplace(signs))
                          for j in range(matrix.cols) if j != i))
        off = sympy.simplify(off).xreplace(back)
        diagonal = matrix[i, i]
        if off == 0 and (diagonal.xreplace(signs).is_positive):
            continue
        conditions.append(Condition(diagonal, off, f"{GERSHGORIN}, row {i + 1} of {name}"))
    return conditions


def _essential(minor: sympy.Expr, signs: dict[sympy.Symbol, sympy.Symbol]) -> sympy.Expr | None:
    """What must be positive for `minor` > 0 once factors of known sign are set aside."""
    if minor == 0:
        return sympy.Integer(0)
    numerator, denominator = sympy.fraction(sympy.factor(minor))
    sign = 1
    essential = []
    for part, power in (*_factors(numerator), *_factors(denominator)):
        if part.is_number:
            sign *= 1 if part > 0 else (-1) ** power
            continue
        if power % 2 == 0:
            continue
        signed = part.xreplace(signs)
        if signed.is_positive:
            continue
        if signed.is_negative:
            sign = -sign
            continue
        essential.append(part)
    if not essential:
        return None if sign > 0 else sympy.Integer(-1)
    return sign * sympy.Mul(*essential)


def _factors(expr: sympy.Expr) -> list[tuple[sympy.Expr, int]]:
    constant, factors = sympy.factor_list(expr)
    return [(constant, 1), *factors]


def _sides(condition: sympy.Expr) -> tuple[sympy.Expr, sympy.Expr]:
    """condition > 0 as lhs > rhs: positive terms left, negated negative terms right."""
    terms = sympy.Add.make_args(sympy.expand(condition))
    positive = sympy.Add(*(t for t in terms if t.as_coeff_Mul()[0] > 0))
    negative = -sympy.Add(*(t for t in terms if t.as_coeff_Mul()[0] < 0))
    lhs, rhs = sympy.factor(positive), sympy.factor(negative)
    coefficient, rest = lhs.as_coeff_Mul()
    if coefficient > 0 and rest != 1:
        lhs, rhs = rest, sympy.factor(rhs / coefficient)
    return lhs, rhs


def _same(condition: sympy.Expr, known: Condition) -> bool:
    """The same inequality up to a positive constant factor."""
    difference = known.lhs - known.rhs
    if difference == 0 or condition == 0:
        return difference == condition
    ratio = sympy.cancel(condition / difference)
    return bool(ratio.is_number and ratio > 0)
