"""The Python DSL's tables (dsl/python/builder.py's Model.table): the same Table as a
`tables:` entry, checked as the reader checks one."""
from __future__ import annotations

import math
from typing import Sequence

import sympy

from dynco.dsl.expr import lookup, symbol
from dynco.dsl.source import DyncoError, SourceLoc
from dynco.features.tables.ir import Table
from dynco.features.tables.reader import INTERPOLATIONS, check_table


class TableRef:
    """A table of the model: `T(x)` or `T(x, y)` is lookup(T, x[, y])."""

    def __init__(self, name: str) -> None:
        self.name = name

    def __call__(self, *coordinates: sympy.Expr) -> sympy.Expr:
        return lookup(symbol(self.name), *coordinates)


def new_table(name: str, x: Sequence[float], y: Sequence[float],
              z: Sequence[Sequence[float]] | None, interpolation: str,
              units: tuple[str | None, str | None, str | None], doc: str,
              loc: SourceLoc) -> Table:
    """y(x), or z(x, y) with a row of z per x knot; `units`: x_unit, y_unit, unit."""
    if interpolation not in INTERPOLATIONS:
        raise DyncoError(f"unknown interpolation {interpolation!r} of table {name}", loc,
                         "choose linear or cubic")
    x_unit, y_unit, unit = units
    table = Table(name, _numbers(x, f"x of table {name}", loc), [], interpolation, loc,
                  x_unit=x_unit, y_unit=y_unit, unit=unit, doc=doc)
    second = _numbers(y, f"y of table {name}", loc)
    if z is None:
        table.values = second
    else:
        table.y = second
        if len(z) != len(table.x) or any(len(row) != len(second) for row in z):
            raise DyncoError(f"z of table {name} must be {len(table.x)} rows of "
                             f"{len(second)} values, a row per x", loc,
                             "z[i][j] is the value at x[i], y[j]")
        table.values = [v for row in z for v in _numbers(row, f"z of table {name}", loc)]
    check_table(table, loc)
    return table


def _numbers(values: Sequence[float], what: str, loc: SourceLoc) -> list[float]:
    try:
        numbers = [float(v) for v in values]
    except (TypeError, ValueError):
        raise DyncoError(f"{what} must be a list of numbers", loc) from None
    if not all(math.isfinite(v) for v in numbers):
        raise DyncoError(f"{what} holds a value that is not a finite number", loc)
    return numbers
