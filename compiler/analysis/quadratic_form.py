"""Exact identities target(x, t) == rho(x, t)^T N rho(x, t) with N free of x and t.

Every function application (sin(q), Min(t/T, 1), ...) is treated as an independent
variable, and both sides are brought to one rational function over the rationals. The
identity holds when the numerator vanishes coefficient by coefficient, a condition linear
in the unknown entries of N. A numeric pass picks independent equations, they are solved
exactly, and the identity is then checked exactly with that N: the result is proven, not
estimated.
"""
from __future__ import annotations

import random
from collections import defaultdict

import numpy as np
import scipy.linalg
import sympy
from sympy.polys.domains import QQ
from sympy.polys.fields import field

from dynco.compiler.analysis.system import exact

_RANK_TOLERANCE = 1e-9


def quadratic_form_matrix(expr: sympy.Expr, coordinates: list[sympy.Symbol]) -> sympy.Matrix | None:
    """W with expr == c^T W c for the symbols c, or None if expr is not such a form."""
    try:
        poly = sympy.Poly(sympy.expand(expr), *coordinates)
    except sympy.PolynomialError:
        return None
    if any(sum(monomial) != 2 for monomial in poly.monoms()) or not poly.monoms():
        return None
    if any(c.has(*coordinates) for c in poly.coeffs()):
        return None
    return sympy.hessian(expr, coordinates).applyfunc(lambda e: sympy.cancel(e / 2))


def fit_quadratic_form(target: sympy.Expr, coordinates: list[sympy.Expr],
                       variables: set[sympy.Symbol]) -> sympy.Matrix | None:
    """N (symmetric, free of `variables`) with target == rho^T N rho identically, or None."""
    n = len(coordinates)
    unknowns = {(i, j): sympy.Dummy(f"n{i}{j}") for i in range(n) for j in range(i, n)}
    form = sum((1 if i == j else 2) * u * coordinates[i] * coordinates[j]
               for (i, j), u in unknowns.items())
    residual, generators, constants = _independent_atoms(exact(target - form), variables)
    equations = _coefficient_equations(residual, generators, list(unknowns.values()))
    if equations is None:
        return None
    solution = _solve(equations, list(unknowns.values()))
    if solution is None:
        return None
    matrix = sympy.zeros(n, n)
    for (i, j), u in unknowns.items():
        matrix[i, j] = matrix[j, i] = solution[u].xreplace(constants)
    if not is_identically_zero(exact(target) - _form(matrix, coordinates), variables):
        return None
    return matrix


def _form(matrix: sympy.Matrix, coordinates: list[sympy.Expr]) -> sympy.Expr:
    vector = sympy.Matrix(coordinates)
    return (vector.T * matrix * vector)[0, 0]


def is_identically_zero(expr: sympy.Expr, variables: set[sympy.Symbol]) -> bool:
    """Whether expr vanishes for all values of the variables and of its function atoms."""
    residual, _, _ = _independent_atoms(exact(expr), variables)
    symbols = sorted(residual.free_symbols, key=lambda s: s.name)
    if not symbols:
        return sympy.simplify(residual) == 0
    ring, *_ = field(symbols, QQ)
    return ring.from_expr(residual).numer == 0


def _independent_atoms(expr: sympy.Expr, variables: set[sympy.Symbol]
                       ) -> tuple[sympy.Expr, set[sympy.Symbol], dict[sympy.Symbol, sympy.Expr]]:
    """expr with every non-rational atom a fresh symbol; the generators (variables and the
    atoms that depend on them); and the map back for atoms of parameters only."""
    replacements = {atom: sympy.Dummy(f"atom{k}")
                    for k, atom in enumerate(sorted(_non_rational_atoms(expr), key=str))}
    replaced = expr.xreplace(replacements)
    generators = set(variables)
    constants = {}
    for atom, name in replacements.items():
        if atom.free_symbols & variables:
            generators.add(name)
        else:
            constants[name] = atom
    return replaced, generators, constants


def _non_rational_atoms(expr: sympy.Expr) -> set[sympy.Expr]:
    found = set()
    for node in sympy.preorder_traversal(expr):
        if isinstance(node, sympy.Function) or isinstance(node, sympy.Piecewise):
            found.add(node)
        elif isinstance(node, sympy.Pow) and not node.exp.is_Integer:
            found.add(node)
    return found


def _coefficient_equations(residual: sympy.Expr, generators: set[sympy.Symbol],
                           unknowns: list[sympy.Symbol]) -> list[dict] | None:
    """For each monomial of the generators: {unknown or 1: coefficient} that must vanish."""
    symbols = sorted(residual.free_symbols, key=lambda s: s.name)
    ring, *_ = field(symbols, QQ)
    numerator = ring.from_expr(residual).numer
    position = {s: k for k, s in enumerate(symbols)}
    generator_slots = [position[g] for g in generators if g in position]
    unknown_slots = {position[u]: u for u in unknowns if u in position}
    groups: dict[tuple, dict] = defaultdict(lambda: defaultdict(list))
    for monomial, coefficient in numerator.terms():
        key = tuple(monomial[k] for k in generator_slots)
        which = [u for k, u in unknown_slots.items() if monomial[k]]
        if len(which) > 1 or any(monomial[k] > 1 for k in unknown_slots):
            return None
        rest = sympy.Mul(*(symbols[k] ** e for k, e in enumerate(monomial)
                           if e and k not in unknown_slots and k not in generator_slots))
        groups[key][which[0] if which else 1].append(QQ.to_sympy(coefficient) * rest)
    return [{k: sympy.Add(*terms) for k, terms in group.items()} for group in groups.values()]


def _solve(equations: list[dict], unknowns: list[sympy.Symbol]) -> dict | None:
    """The exact solution of the linear equations, from an independent subset; None if none."""
    parameters = sorted(set().union(*(e.free_symbols for eq in equations for e in eq.values())),
                        key=lambda s: s.name)
    point = {p: sympy.Rational(random.Random(k).randint(1000, 9999), 997)
             for k, p in enumerate(parameters)}
    rows = [[float(eq.get(u, sympy.Integer(0)).xreplace(point)) for u in unknowns] +
            [float(eq.get(1, sympy.Integer(0)).xreplace(point))] for eq in equations]
    augmented = np.array(rows, dtype=float).reshape(len(rows), len(unknowns) + 1)
    scale = np.maximum(np.abs(augmented).max(axis=1, keepdims=True), 1e-300)
    augmented = augmented / scale
    coefficients = augmented[:, :-1]
    rank = np.linalg.matrix_rank(coefficients, tol=_RANK_TOLERANCE) if coefficients.size else 0
    if np.linalg.matrix_rank(augmented, tol=_RANK_TOLERANCE) > rank:
        return None
    chosen = _independent_rows(coefficients, rank)
    system = sympy.Matrix([[equations[r].get(u, sympy.Integer(0)) for u in unknowns] for r in chosen])
    constants = sympy.Matrix([-equations[r].get(1, sympy.Integer(0)) for r in chosen])
    solution = dict.fromkeys(unknowns, sympy.Integer(0))
    if rank:
        solved = sympy.linsolve((system, constants), unknowns)
        if not solved:
            return None
        free = {u: 0 for u in unknowns}
        values = next(iter(solved))
        solution.update({u: sympy.factor(sympy.cancel(v.xreplace(free)))
                         for u, v in zip(unknowns, values)})
    return solution


def _independent_rows(matrix: np.ndarray, rank: int) -> list[int]:
    if rank == 0:
        return []
    _, _, pivots = scipy.linalg.qr(matrix.T, pivoting=True, mode="economic")
    return sorted(int(p) for p in pivots[:rank])
