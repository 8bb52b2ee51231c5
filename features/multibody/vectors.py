"""Small vector algebra on 3-tuples of sympy expressions, for the multibody phase."""
from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping, Set as AbstractSet

import sympy

Vec = tuple[sympy.Expr, sympy.Expr, sympy.Expr]
Mat = tuple[Vec, Vec, Vec]
ZERO = sympy.Integer(0)
ZERO_VEC: Vec = (ZERO, ZERO, ZERO)
IDENTITY: Mat = ((sympy.Integer(1), ZERO, ZERO), (ZERO, sympy.Integer(1), ZERO),
                 (ZERO, ZERO, sympy.Integer(1)))


def add(*vectors: Vec) -> Vec:
    return tuple(sympy.Add(*components) for components in zip(*vectors))  # type: ignore


def scale(factor: sympy.Expr, v: Vec) -> Vec:
    return (factor * v[0], factor * v[1], factor * v[2])


def dot(a: Vec, b: Vec) -> sympy.Expr:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def cross(a: Vec, b: Vec) -> Vec:
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def mat_vec(m: Mat, v: Vec) -> Vec:
    return (dot(m[0], v), dot(m[1], v), dot(m[2], v))


def transpose(m: Mat) -> Mat:
    return ((m[0][0], m[1][0], m[2][0]), (m[0][1], m[1][1], m[2][1]),
            (m[0][2], m[1][2], m[2][2]))


def mat_mat(a: Mat, b: Mat) -> Mat:
    bt = transpose(b)
    return tuple(tuple(dot(row, col) for col in bt) for row in a)  # type: ignore


def elementary_rotation(axis: int, angle: sympy.Expr) -> Mat:
    """The matrix taking components in the rotated frame to the original frame."""
    c, s = sympy.cos(angle), sympy.sin(angle)
    one = sympy.Integer(1)
    if axis == 0:
        return ((one, ZERO, ZERO), (ZERO, c, -s), (ZERO, s, c))
    if axis == 1:
        return ((c, ZERO, s), (ZERO, one, ZERO), (-s, ZERO, c))
    return ((c, -s, ZERO), (s, c, ZERO), (ZERO, ZERO, one))


def axis_rotation(direction: Vec, angle: sympy.Expr) -> Mat:
    """Rodrigues' matrix of a rotation by `angle` about `direction` (normalised here):
    c I + s [n]x + (1 - c) n n^T, components in the rotated frame -> the original."""
    length = sympy.sqrt(dot(direction, direction))
    n = tuple(e / length for e in direction)
    c, s = sympy.cos(angle), sympy.sin(angle)
    cross_matrix = ((ZERO, -n[2], n[1]), (n[2], ZERO, -n[0]), (-n[1], n[0], ZERO))
    return tuple(tuple(c * int(i == j) + s * cross_matrix[i][j] + (1 - c) * n[i] * n[j]
                       for j in range(3)) for i in range(3))  # type: ignore


def step_rotation(axis: int, direction: Vec | None, angle: sympy.Expr) -> Mat:
    """One step of a frame's `rotate:`: about x, y or z, or about a fixed direction."""
    return elementary_rotation(axis, angle) if direction is None else \
        axis_rotation(direction, angle)


def step_axis(axis: int, direction: Vec | None, later: Mat) -> Vec:
    """The step's unit axis in the components of the frame rotated by `later` after it."""
    if direction is None:
        return later[axis]
    length = sympy.sqrt(dot(direction, direction))
    return mat_vec(transpose(later), tuple(e / length for e in direction))  # type: ignore


class Partials(Mapping[int, Vec]):
    """d v / d z_p for a known set of speeds p, each made (and defined) when first read:
    a frame's partials for its ancestors' speeds are O(n^2) in a chain, and the
    articulated-body recursion reads only the joint's own."""

    def __init__(self, speeds: AbstractSet[int], make: Callable[[int], Vec]) -> None:
        self._speeds = frozenset(speeds)
        self._make = make
        self._made: dict[int, Vec] = {}

    def __getitem__(self, p: int) -> Vec:
        if p not in self._speeds:
            raise KeyError(p)
        if p not in self._made:
            self._made[p] = self._make(p)
        return self._made[p]

    def __iter__(self) -> Iterator[int]:
        return iter(sorted(self._speeds))

    def __len__(self) -> int:
        return len(self._speeds)
