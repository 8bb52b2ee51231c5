"""The `tables:` section: 1-D and 2-D lookup tables, inline or from a CSV file.

```yaml
tables:
  torque: {x: [0, 100, 200], y: [0, 50, 40], interpolation: cubic, x_unit: rad/s, unit: N*m}
  eff:    {x: [1, 2], y: [10, 20, 30], z: [[0.1, 0.2, 0.3], [0.2, 0.4, 0.5]]}
  map:    {csv: maps/torque.csv, x_unit: rpm, unit: N*m}
```
A CSV holds two columns x, y (a 1-D table) or a grid: first row a corner cell and the y
knots, then one row per x knot, its z values after it. A first line that is not numbers
is a header. The path is relative to the model file; errors point into the CSV.
"""
from __future__ import annotations

import csv
import math
from pathlib import Path

from yaml.nodes import Node, SequenceNode

from dynco.dsl.source import DyncoError, SourceLoc
from dynco.dsl.yaml.nodes import NodeReader
from dynco.features.tables.ir import Table

TABLE_KEYS = ("x", "y", "z", "csv", "interpolation", "x_unit", "y_unit", "unit", "doc")
INTERPOLATIONS = ("linear", "cubic")
_EXAMPLE = ("e.g. `torque: {x: [0, 100, 200], y: [0, 50, 40], unit: N*m}`, or "
            "`{csv: torque.csv}`; a 2-D table adds `z: [[...], ...]`, a row per x")


def read_tables(reader: NodeReader, node: Node) -> dict[str, Table]:
    return reader.named(node, "tables", _table)


def _table(reader: NodeReader, name: str, loc: SourceLoc, node: Node) -> Table:
    what = f"table {name}"
    fields = reader.mapping(node, what, TABLE_KEYS)
    table = Table(name, [], [], _interpolation(reader, fields, what), loc,
                  doc=reader.doc(fields, what))
    for key in ("x_unit", "y_unit", "unit"):
        if key in fields:
            setattr(table, key, reader.unit({"unit": fields[key]}, f"{key} of {what}"))
    if "csv" in fields:
        extra = [key for key in ("x", "y", "z") if key in fields]
        if extra:
            raise DyncoError(f"{what} has both `csv` and `{extra[0]}`", reader.loc(fields[extra[0]]),
                             "give the data inline or in the CSV file, not both")
        _from_csv(reader, fields["csv"], table)
    else:
        _inline(reader, fields, table, loc)
    check_table(table, loc)
    return table


def _interpolation(reader: NodeReader, fields: dict[str, Node], what: str) -> str:
    if "interpolation" not in fields:
        return "linear"
    text = reader.text(fields["interpolation"], f"interpolation of {what}")
    if text not in INTERPOLATIONS:
        raise DyncoError(f"unknown interpolation {text!r} of {what}",
                         reader.loc(fields["interpolation"]), "choose linear or cubic")
    return text


def _numbers(reader: NodeReader, node: Node, what: str) -> list[float]:
    if not isinstance(node, SequenceNode) or len(node.value) < 2:
        raise DyncoError(f"{what} must be a list of at least 2 numbers", reader.loc(node),
                         _EXAMPLE)
    return [reader.number(item, what) for item in node.value]


def _inline(reader: NodeReader, fields: dict[str, Node], table: Table, loc: SourceLoc) -> None:
    what = f"table {table.name}"
    reader.require(fields, ("x", "y"), what, loc, _EXAMPLE)
    table.x = _numbers(reader, fields["x"], f"x of {what}")
    second = _numbers(reader, fields["y"], f"y of {what}")
    if "z" not in fields:
        table.values = second
        return
    table.y = second
    rows = fields["z"]
    if not isinstance(rows, SequenceNode) or len(rows.value) != len(table.x):
        raise DyncoError(f"z of {what} must be a list of {len(table.x)} rows, one per x",
                         reader.loc(rows), _EXAMPLE)
    for row in rows.value:
        values = _numbers(reader, row, f"a row of z of {what}")
        if len(values) != len(table.y):
            raise DyncoError(f"a row of z of {what} has {len(values)} values, not "
                             f"{len(table.y)} (one per y)", reader.loc(row), _EXAMPLE)
        table.values += values


def _from_csv(reader: NodeReader, node: Node, table: Table) -> None:
    text = reader.text(node, f"csv of table {table.name}")
    path = Path(reader.file).parent / text
    try:
        lines = path.read_text(encoding="utf-8").splitlines()
    except (OSError, UnicodeDecodeError) as exc:
        reason = getattr(exc, "strerror", None) or "not UTF-8 text"
        raise DyncoError(f"cannot read the CSV file of table {table.name}: {path}: {reason}",
                         reader.loc(node), "the path is relative to the model file") from None
    rows = [(number, cells) for number, cells in
            enumerate(csv.reader(lines), start=1) if any(c.strip() for c in cells)]
    if rows and not _numeric(rows[0][1][1:]):
        rows = rows[1:]  # a header line
    grid = bool(rows) and len(rows[0][1]) > 2
    cells = [(number, [math.nan if grid and k == 0 and column == 1 else  # the grid's corner
                       _cell(path, number, _column(row, column), column, value)
                       for column, value in enumerate(row, start=1)])
             for k, (number, row) in enumerate(rows)]
    table.source = str(path)
    if not grid and cells and all(len(row) == 2 for _, row in cells):
        table.x = [row[0] for _, row in cells]
        table.values = [row[1] for _, row in cells]
        return
    _grid_from_csv(path, cells, table)


def _column(row: list[str], cell: int) -> int:
    """The character column where cell `cell` (from 1) starts in a plain CSV line."""
    return sum(len(text) + 1 for text in row[:cell - 1]) + 1


def _grid_from_csv(path: Path, cells: list[tuple[int, list[float]]], table: Table) -> None:
    if len(cells) < 3 or len(cells[0][1]) < 3:
        raise DyncoError("a table's CSV needs two columns x, y, or a grid of at least 2 by 2 "
                         "under a row of y knots", SourceLoc(str(path), 1, 1),
                         "first row: a corner cell, then the y knots; each next row: x, "
                         "then its z values")
    table.y = cells[0][1][1:]
    for number, row in cells[1:]:
        if len(row) != len(table.y) + 1:
            raise DyncoError(f"row {number} has {len(row) - 1} z values, not {len(table.y)}",
                             SourceLoc(str(path), number, 1), "one z value per y knot")
        table.x.append(row[0])
        table.values += row[1:]


def _numeric(cells: list[str]) -> bool:
    try:
        [float(c) for c in cells]
    except ValueError:
        return False
    return True


def _cell(path: Path, line: int, char: int, column: int, text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not math.isfinite(value):
        raise DyncoError(f"cell {column} of the table's CSV is not a finite number: "
                         f"{text.strip()!r}", SourceLoc(str(path), line, char),
                         "every cell after the header is a decimal number")
    return value


def check_table(table: Table, loc: SourceLoc) -> None:
    """Increasing knots, one value per knot (per grid point), at least 2 knots."""
    for axis, knots in (("x", table.x), ("y", table.y)):
        if knots is not None and any(b <= a for a, b in zip(knots, knots[1:])):
            raise DyncoError(f"the {axis} knots of table {table.name} are not increasing",
                             loc, "sort the data by " + axis + "; no knot twice")
    if table.y is None and len(table.values) != len(table.x):
        raise DyncoError(f"table {table.name} has {len(table.x)} x and {len(table.values)} y "
                         "values", loc, "one y per x")
    if len(table.x) < 2:
        raise DyncoError(f"table {table.name} needs at least 2 knots", loc, _EXAMPLE)
