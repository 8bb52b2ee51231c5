"""Vector- and matrix-valued names in expressions: the whitelisted parser of dsl/expr.py
with matrix values.

A shaped name (a state, parameter or variable declared with `shape:`) stands for the
sympy matrix of its scalar elements `Q_1_2` (row 1, column 2, 1-based; a vector's `a_3`);
a symmetric one shares `Q_1_2` between (1, 2) and (2, 1). Products, sums, transpose,
trace, det, inverse, diag and identity build matrices of scalar expressions; an equation
between matrices is one scalar equation per element, so everything after the reader sees
scalars only and the one storage layout holds the elements.
"""
from __future__ import annotations

import ast
import functools
import operator
from dataclasses import dataclass
from typing import Callable, NoReturn

import sympy
from sympy.matrices import MatrixBase

from dynco.dsl.expr import (MAX_DEPTH, _Builder, _finite_real, der, parse_equation,
                             parse_expression, symbol)
from dynco.dsl.source import DyncoError, SourceLoc

MAX_ELEMENTS = 400
"""Elements of one shaped name: each is a scalar of its own in the generated C."""
MAX_INVERSE = 4
"""inverse() and det() are expanded symbolically: beyond 4 x 4 their size explodes."""
_HINT = ("a shaped name stands for its matrix: + - between equal shapes, * as the matrix "
         "product (or by a number), / by a number, and transpose, trace, det, inverse, "
         "diag, identity; an element is the scalar Q_i_j (1-based)")


@dataclass(frozen=True)
class Shape:
    """The declared shape of a name: rows x columns, a vector being rows x 1."""

    rows: int
    columns: int
    vector: bool = False
    symmetric: bool = False

    def element(self, name: str, row: int, column: int) -> str:
        """The scalar name of element (row, column), 0-based arguments."""
        if self.vector:
            return f"{name}_{row + 1}"
        if self.symmetric and row > column:
            row, column = column, row
        return f"{name}_{row + 1}_{column + 1}"

    def elements(self, name: str) -> list[tuple[int, int, str]]:
        """Each distinct element once (a symmetric matrix's upper triangle), row-major."""
        return [(i, j, self.element(name, i, j)) for i in range(self.rows)
                for j in range(self.columns) if not (self.symmetric and i > j)]

    def matrix(self, name: str) -> sympy.ImmutableMatrix:
        return sympy.ImmutableMatrix(self.rows, self.columns,
                                     lambda i, j: symbol(self.element(name, i, j)))

    def text(self) -> str:
        return f"a vector of {self.rows}" if self.vector else f"a {self.rows}x{self.columns} matrix"


def describe(value: sympy.Basic) -> str:
    if isinstance(value, MatrixBase):
        return f"a {value.rows}x{value.cols} matrix"
    return "a number"


def is_matrix(value: object) -> bool:
    return isinstance(value, MatrixBase)


class ShapedBuilder(_Builder):
    """dsl/expr.py's builder where shaped names are matrices."""

    def __init__(self, source, code, origin, shapes: dict[str, Shape]):
        super().__init__(source, code, origin)
        self.shapes = shapes

    def shape_error(self, node: ast.AST, message: str, hint: str = _HINT) -> NoReturn:
        self.fail(node, message, hint)

    def value(self, node: ast.expr, depth: int):
        # dsl/expr.py's handler table holds _Builder's functions: dispatch the overridden
        override = _OVERRIDDEN.get(type(node))
        if override is None or depth > MAX_DEPTH:
            return super().value(node, depth)
        return override(self, node, depth)

    def number(self, node: ast.expr, depth: int):
        result = self.value(node, depth)
        if is_matrix(result):
            return result
        if not isinstance(result, sympy.Expr):
            return super().number(node, depth)  # the condition's own error
        return result

    def reference(self, node: ast.expr, name: str):
        shape = self.shapes.get(name)
        return shape.matrix(name) if shape is not None else super().reference(node, name)

    def build(self, node, function, *args):
        """Scalar operations: a matrix argument is a located shape error."""
        self._no_matrix(node, args)
        return super().build(node, function, *args)

    def logic(self, node, function, *args):
        self._no_matrix(node, args)
        return super().logic(node, function, *args)

    def _no_matrix(self, node: ast.AST, args: tuple) -> None:
        for arg in args:
            if is_matrix(arg):
                self.shape_error(node, f"{describe(arg)} where a number is needed")

    def matrix_op(self, node: ast.AST, function: Callable, *args) -> sympy.Basic:
        """Apply a matrix operation and check every element of the result."""
        try:
            result = function(*args)
            elements = list(result) if is_matrix(result) else [result]
            ok = all(_finite_real(e) for e in elements)
        except Exception as exc:  # sympy fed user input: report any failure, located
            self.fail(node, f"sympy cannot evaluate this: {type(exc).__name__}: {exc}")
        if not ok:
            self.fail(node, "this is infinite, undefined or complex")
        return sympy.ImmutableMatrix(result) if is_matrix(result) else result

    def unary(self, node: ast.UnaryOp, depth: int):
        if isinstance(node.op, ast.USub):
            operand = self.number(node.operand, depth + 1)
            if is_matrix(operand):
                return self.matrix_op(node, operator.neg, operand)
        return super().unary(node, depth)

    def sum(self, first, links: list[ast.BinOp], depth: int):
        if not is_matrix(first):  # a matrix term after a number: build() refuses it
            return super().sum(first, links, depth)
        total = first
        for link in links:
            term = self.number(link.right, depth + 1)
            if describe(term) != describe(total):
                sign = "subtract" if isinstance(link.op, ast.Sub) else "add"
                self.shape_error(link.right, f"cannot {sign} {describe(term)} and "
                                 f"{describe(total)}: the shapes differ")
            op = operator.sub if isinstance(link.op, ast.Sub) else operator.add
            total = self.matrix_op(link.right, op, total, term)
        return total

    def binary(self, link: ast.BinOp, left, right):
        if not (is_matrix(left) or is_matrix(right)):
            return super().binary(link, left, right)
        if isinstance(link.op, ast.Mult):
            if is_matrix(left) and is_matrix(right) and left.cols != right.rows:
                self.shape_error(link.right, f"cannot multiply {describe(left)} by "
                                 f"{describe(right)}: {left.cols} columns against "
                                 f"{right.rows} rows")
            return self.matrix_op(link.right, operator.mul, left, right)
        if isinstance(link.op, ast.Div) and not is_matrix(right):
            return self.matrix_op(link.right, operator.truediv, left, right)
        if isinstance(link.op, ast.Div):
            self.shape_error(link.right, "cannot divide by a matrix",
                             "multiply by inverse(M) instead")
        self.shape_error(link, "a matrix cannot be raised to a power",
                         "write the product, or inverse(M)")

    def call(self, node: ast.Call, depth: int):
        name = node.func.id if isinstance(node.func, ast.Name) else None
        function = _MATRIX_FUNCTIONS.get(name)
        if function is None:
            return super().call(node, depth)
        for item in node.keywords:
            self.fail(item, "keyword arguments are not allowed")
        return function(self, node, depth)

    def derivative(self, node: ast.Call):
        arg = node.args[0] if len(node.args) == 1 else None
        if isinstance(arg, ast.Name) and arg.id in self.shapes:
            shape = self.shapes[arg.id]
            return sympy.ImmutableMatrix(shape.rows, shape.columns, lambda i, j: der(
                symbol(shape.element(arg.id, i, j))))
        return super().derivative(node)

    def matrix_argument(self, node: ast.Call, depth: int, square: bool = False):
        self.check_arity(node, node.func.id, 1, 1)
        value = self.number(node.args[0], depth + 1)
        if not is_matrix(value):
            self.shape_error(node.args[0], f"{node.func.id}() takes a matrix, got a number")
        if square and value.rows != value.cols:
            self.shape_error(node.args[0], f"{node.func.id}() takes a square matrix, got "
                             f"{describe(value)}")
        return value

    def transpose(self, node: ast.Call, depth: int):
        return self.matrix_op(node, lambda m: m.T, self.matrix_argument(node, depth))

    def trace(self, node: ast.Call, depth: int):
        return self.matrix_op(node, lambda m: m.trace(), self.matrix_argument(node, depth, True))

    def det(self, node: ast.Call, depth: int):
        matrix = self._small(node, self.matrix_argument(node, depth, True))
        return self.matrix_op(node, lambda m: m.det(method="berkowitz"), matrix)

    def inverse(self, node: ast.Call, depth: int):
        matrix = self._small(node, self.matrix_argument(node, depth, True))
        return self.matrix_op(node, lambda m: m.adjugate() / m.det(method="berkowitz"), matrix)

    def _small(self, node: ast.Call, matrix):
        if matrix.rows > MAX_INVERSE:
            self.shape_error(node, f"{node.func.id}() is expanded symbolically and takes at "
                             f"most {MAX_INVERSE}x{MAX_INVERSE}, got {describe(matrix)}",
                             "solve with a smaller block, or write the equations scalar")
        return matrix

    def diag(self, node: ast.Call, depth: int):
        self.check_arity(node, "diag", 1, MAX_ELEMENTS)
        entries = [self.number(arg, depth + 1) for arg in node.args]
        for arg, entry in zip(node.args, entries):
            if is_matrix(entry):
                self.shape_error(arg, "diag() takes numbers, the diagonal's entries")
        return sympy.ImmutableMatrix(sympy.diag(*entries))

    def identity(self, node: ast.Call, depth: int):
        self.check_arity(node, "identity", 1, 1)
        size = self.number(node.args[0], depth + 1)
        if not (isinstance(size, sympy.Integer) and 1 <= int(size) <= MAX_ELEMENTS):
            self.shape_error(node.args[0], "identity() takes a whole number of rows, e.g. "
                             "identity(3)")
        return sympy.ImmutableMatrix(sympy.eye(int(size)))


_OVERRIDDEN: dict[type, Callable[[ShapedBuilder, ast.expr, int], sympy.Basic]] = {
    ast.Call: ShapedBuilder.call, ast.UnaryOp: ShapedBuilder.unary,
}
_MATRIX_FUNCTIONS: dict[str, Callable[[ShapedBuilder, ast.Call, int], sympy.Basic]] = {
    "transpose": ShapedBuilder.transpose, "trace": ShapedBuilder.trace,
    "det": ShapedBuilder.det, "inverse": ShapedBuilder.inverse,
    "diag": ShapedBuilder.diag, "identity": ShapedBuilder.identity,
}
MATRIX_FUNCTIONS = frozenset(_MATRIX_FUNCTIONS)


def _builder(shapes: dict[str, Shape]):
    return functools.partial(ShapedBuilder, shapes=shapes)


def parse_shaped(text: str, loc: SourceLoc, shapes: dict[str, Shape],
                 numeric: bool = False) -> sympy.Basic:
    """An expression that may use shaped names: a number, a condition or a matrix."""
    return parse_expression(text, loc, numeric, _builder(shapes))


def parse_scalar(text: str, loc: SourceLoc, shapes: dict[str, Shape],
                 numeric: bool = False) -> sympy.Basic:
    """An expression that may use shaped names and must give a number (or a condition)."""
    value = parse_shaped(text, loc, shapes, numeric)
    if is_matrix(value) and value.shape == (1, 1):  # x^T M x
        return value[0, 0]
    if is_matrix(value):
        raise DyncoError(f"this is {describe(value)} where a number is needed", loc,
                         "declare the value with `shape:`, or take an element Q_i_j or "
                         "trace(...)")
    return value


def parse_matrix(text: str, loc: SourceLoc, shapes: dict[str, Shape], shape: Shape,
                 what: str) -> sympy.ImmutableMatrix:
    """An expression that must give a matrix of `shape`."""
    value = parse_shaped(text, loc, shapes, numeric=True)
    return fit(value, shape, loc, what)


def fit(value: sympy.Basic, shape: Shape, loc: SourceLoc, what: str) -> sympy.ImmutableMatrix:
    """`value` checked to be `shape` (and symmetric, if declared so)."""
    if not is_matrix(value) or value.shape != (shape.rows, shape.columns):
        raise DyncoError(f"{what} is {describe(value)}, but its shape is {shape.text()}", loc,
                         _HINT)
    if shape.symmetric and value != value.T:
        raise DyncoError(f"{what} is not symmetric, but its declaration says symmetric", loc,
                         "give equal (i, j) and (j, i) entries")
    return value


def parse_shaped_equation(text: str, loc: SourceLoc, shapes: dict[str, Shape]
                          ) -> list[tuple[sympy.Expr, sympy.Expr, str]]:
    """`lhs = rhs` as scalar equations: one per element of a matrix equation, an element
    whose left side repeats an earlier one's (the lower triangle of a symmetric state)
    left out; each with its text and element for messages."""
    lhs, rhs = parse_equation(text, loc, _builder(shapes))
    if not is_matrix(lhs) and not is_matrix(rhs):
        return [(lhs, rhs, text)]
    if not (is_matrix(lhs) and is_matrix(rhs)) or lhs.shape != rhs.shape:
        raise DyncoError(f"the left side is {describe(lhs)}, the right side {describe(rhs)}",
                         loc, _HINT)
    return element_equations(lhs, rhs, text)


def element_equations(lhs: sympy.ImmutableMatrix, rhs: sympy.ImmutableMatrix, text: str
                      ) -> list[tuple[sympy.Expr, sympy.Expr, str]]:
    """One scalar equation per element of equal-shaped sides, a repeated left side left
    out (parse_shaped_equation; the Python DSL's matrix equations)."""
    equations, seen = [], set()
    for i in range(lhs.rows):
        for j in range(lhs.cols):
            if lhs[i, j] in seen:
                continue
            seen.add(lhs[i, j])
            equations.append((lhs[i, j], rhs[i, j], f"{text} (element {i + 1},{j + 1})"))
    return equations


def new_shape(sizes: tuple[int, ...], symmetric: bool, name: str, loc: SourceLoc) -> Shape:
    """A shape from its sizes ((n,) a vector, (rows, columns) a matrix), checked."""
    hint = "shape=(n,) for a vector, shape=(rows, columns) for a matrix"
    if not 1 <= len(sizes) <= 2 or not all(type(n) is int and n >= 1 for n in sizes):
        raise DyncoError(f"the shape of {name!r} must be one or two whole numbers >= 1, "
                         f"got {sizes}", loc, hint)
    rows, columns = sizes[0], sizes[1] if len(sizes) == 2 else 1
    if rows * columns > MAX_ELEMENTS:
        raise DyncoError(f"{name!r} has {rows * columns} elements, more than {MAX_ELEMENTS}",
                         loc, "split it into smaller blocks")
    if symmetric and rows != columns:
        raise DyncoError(f"{name!r} is declared symmetric but is {rows}x{columns}", loc,
                         "only square matrices are symmetric")
    return Shape(rows, columns, vector=len(sizes) == 1, symmetric=symmetric)
