"""`shape:` declarations of the YAML front end: a vector or matrix state, parameter or
variable read as its scalar elements (dsl/shapes.py names them and parses the
expressions that use them)."""
from __future__ import annotations

import sympy
from yaml.nodes import Node, ScalarNode, SequenceNode

from dynco.dsl.shapes import MAX_ELEMENTS, Shape, fit, parse_matrix
from dynco.dsl.source import DyncoError
from dynco.dsl.yaml.nodes import NodeReader

_SHAPE_HINT = "write `shape: [n]` for a vector or `shape: [rows, columns]` for a matrix"


def read_shape(reader: NodeReader, fields: dict[str, Node], name: str) -> Shape:
    """The declared shape, checked: one or two positive sizes, symmetric only if square."""
    node = fields["shape"]
    if not isinstance(node, SequenceNode) or not 1 <= len(node.value) <= 2:
        raise DyncoError(f"the shape of {name!r} must be a list of one or two sizes",
                         reader.loc(node), _SHAPE_HINT)
    sizes = [reader.scalar(item, f"a size in the shape of {name}") for item in node.value]
    if not all(type(size) is int and size >= 1 for size in sizes):
        raise DyncoError(f"the sizes of {name!r} must be whole numbers >= 1, got {sizes}",
                         reader.loc(node), _SHAPE_HINT)
    rows, columns = sizes[0], sizes[1] if len(sizes) == 2 else 1
    if rows * columns > MAX_ELEMENTS:
        raise DyncoError(f"{name!r} has {rows * columns} elements, more than {MAX_ELEMENTS}",
                         reader.loc(node), "split it into smaller blocks")
    symmetric = _symmetric(reader, fields, name)
    if symmetric and rows != columns:
        raise DyncoError(f"{name!r} is declared symmetric but is {rows}x{columns}",
                         reader.loc(fields["symmetric"]), "only square matrices are symmetric")
    return Shape(rows, columns, vector=len(sizes) == 1, symmetric=symmetric)


def _symmetric(reader: NodeReader, fields: dict[str, Node], name: str) -> bool:
    if "symmetric" not in fields:
        return False
    value = reader.scalar(fields["symmetric"], f"symmetric of {name}")
    if not isinstance(value, bool):
        raise DyncoError(f"symmetric of {name!r} must be true or false",
                         reader.loc(fields["symmetric"]))
    return value


def read_matrix_value(reader: NodeReader, node: Node | None, shape: Shape,
                      shapes: dict[str, Shape], what: str) -> sympy.ImmutableMatrix:
    """A shaped value: absent (zeros), a list (of rows for a matrix) of expressions, or
    one expression of matrix value such as `eps^2*identity(2)`."""
    if node is None:
        return sympy.ImmutableMatrix(sympy.zeros(shape.rows, shape.columns))
    if isinstance(node, ScalarNode):
        return parse_matrix(reader.text(node, what), reader.loc(node), shapes, shape, what)
    rows = node.value if isinstance(node, SequenceNode) else None
    if shape.vector and rows is not None:
        rows = [SequenceNode("tag:yaml.org,2002:seq", [item]) for item in rows]
    if rows is None or not all(isinstance(row, SequenceNode) for row in rows):
        raise DyncoError(f"{what} must be a list of rows (a list for a vector) or one "
                         "matrix expression", reader.loc(node), "e.g. [[1, 0], [0, 1]] or "
                         "identity(2)")
    entries = [[reader.expression(item, what, numeric=True) for item in row.value]
               for row in rows]
    if len({len(row) for row in entries}) > 1:
        raise DyncoError(f"the rows of {what} differ in length", reader.loc(node))
    return fit(sympy.ImmutableMatrix(entries), shape, reader.loc(node), what)
