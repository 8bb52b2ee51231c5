"""The `tables:` section as read (reader.py); flatten.py puts the interpolation in place of
every lookup(table, ...)."""
from __future__ import annotations

from dataclasses import dataclass

from dynco.dsl.source import SourceLoc


@dataclass
class Table:
    """y(x) on increasing knots `x`, or z(x, y) on the grid x by y (`z` row-major, a row
    per x). Units: of the coordinates and of the value; None: dimensionless."""

    name: str
    x: list[float]
    values: list[float]
    """y for a 1-D table; z flattened row by row for a 2-D one."""
    interpolation: str
    """`linear` (bilinear in 2-D) or `cubic`: the natural cubic spline, in 2-D its tensor
    product (natural in x and in y)."""
    loc: SourceLoc
    y: list[float] | None = None
    """The second coordinate's knots of a 2-D table; None for a 1-D one."""
    x_unit: str | None = None
    y_unit: str | None = None
    unit: str | None = None
    doc: str = ""
    source: str | None = None
    """The CSV file the data came from (a source of the model, for build caching)."""
