"""Lookups replaced by their interpolation (dsl/tables.py) as a model's expressions are
flattened, with the table's data as constants of the expression. A coordinate or value
with a unit is divided or multiplied by a fixed parameter `<table>.x_scale` (`y_scale`,
`scale`) of 1 in that unit: the units phase checks the lookup's arguments against it and
converts it to SI, so the data stay in the units they were written in."""
from __future__ import annotations

from typing import Callable

import numpy as np
import sympy

from dynco.compiler.ir.flat import FlatModel, FlatParameter
from dynco.dsl.expr import lookup, symbol
from dynco.dsl.tables import as_tuple, table1, table2, table2_cubic
from dynco.features.tables.ir import Table

_SCALES = (("x_scale", "x_unit"), ("y_scale", "y_unit"), ("scale", "unit"))


def add_table_scales(flat: FlatModel, tables: dict[str, Table], prefix: str) -> None:
    """The scale parameters of the tables that have units."""
    for table in tables.values():
        for scale, unit_key in _SCALES:
            unit = getattr(table, unit_key)
            if unit is not None:
                name = f"{prefix}{table.name}.{scale}"
                flat.parameters[name] = FlatParameter(
                    name, sympy.Integer(1), unit, f"1 {unit}: the unit of table {table.name}",
                    table.loc)


def with_tables(rename: Callable, tables: dict[str, Table]) -> Callable:
    """`rename` after putting the interpolation in place of the lookups of `tables`."""
    if not tables:
        return rename
    built = {name: _Interpolation(table) for name, table in tables.items()}

    def replace(expr):
        if not expr.has(lookup):
            return rename(expr)
        return rename(expr.replace(lambda e: isinstance(e, lookup),
                                   lambda e: built[e.args[0].name](*e.args[1:])))
    return replace


class _Interpolation:
    def __init__(self, table: Table) -> None:
        self.table = table
        self.data = _data(table)

    def __call__(self, *coordinates: sympy.Expr) -> sympy.Expr:
        scaled = [c / self._scale(s, u) for c, (s, u) in zip(coordinates, _SCALES)]
        function = (table1 if self.table.y is None else
                    table2_cubic if self.table.interpolation == "cubic" else table2)
        return self._scale("scale", "unit") * function(*scaled, *self.data)

    def _scale(self, scale: str, unit_key: str) -> sympy.Expr:
        unit = getattr(self.table, unit_key)
        return sympy.Integer(1) if unit is None else symbol(f"{self.table.name}.{scale}")


def _data(table: Table) -> tuple[sympy.Tuple, ...]:
    x = np.array(table.x)
    if table.y is not None and table.interpolation == "cubic":
        y = np.array(table.y)
        z = np.array(table.values).reshape(x.size, y.size)
        return as_tuple(x), as_tuple(y), as_tuple(bicubic_coefficients(x, y, z))
    if table.y is not None:
        return as_tuple(x), as_tuple(table.y), as_tuple(table.values)
    return as_tuple(x), as_tuple(piecewise_coefficients(x, np.array(table.values),
                                                        table.interpolation))


def bicubic_coefficients(x: np.ndarray, y: np.ndarray, z: np.ndarray) -> np.ndarray:
    """c[i, j, a, b] of dx^a dy^b on cell (i, j) of the tensor-product natural cubic
    spline: the 1-D spline is linear in its data, so each axis's spline is taken of unit
    data (scipy) and the two maps applied to z."""
    along_x, along_y = _spline_maps(x), _spline_maps(y)
    return np.einsum("iak,jbl,kl->ijab", along_x, along_y, z)


def _spline_maps(knots: np.ndarray) -> np.ndarray:
    """[interval, power, datum]: the natural spline's coefficients from its data."""
    if knots.size == 2:  # a line: scipy's natural spline needs no more
        slope = np.array([-1.0, 1.0]) / (knots[1] - knots[0])
        return np.array([[[1.0, 0.0], slope, [0.0, 0.0], [0.0, 0.0]]])
    from scipy.interpolate import CubicSpline
    spline = CubicSpline(knots, np.eye(knots.size), bc_type="natural")
    return np.transpose(spline.c[::-1], (1, 0, 2))


def piecewise_coefficients(x: np.ndarray, y: np.ndarray, interpolation: str) -> np.ndarray:
    """[c0, c1, c2, c3] per interval: linear pieces, or the natural cubic spline (scipy)."""
    if interpolation == "linear":
        slopes = np.diff(y) / np.diff(x)
        return np.column_stack([y[:-1], slopes, np.zeros_like(slopes), np.zeros_like(slopes)])
    from scipy.interpolate import CubicSpline
    spline = CubicSpline(x, y, bc_type="natural")
    return spline.c[::-1].T  # scipy's highest power first
