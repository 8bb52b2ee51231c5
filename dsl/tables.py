"""Interpolated tables as sympy functions that carry their data, for the C printer and
Python alike:

* table1(x, knots, coefficients): a piecewise cubic c0 + c1 d + c2 d^2 + c3 d^3, d = x - x_i
  on [x_i, x_i+1] (linear interpolation has c2 = c3 = 0), held at the end values outside;
  its derivative is table1_slope(x, knots, coefficients).
* table2(x, y, xs, ys, z): bilinear on a grid, z row-major (x along the rows), held
  outside; its partial derivatives are table2_dx and table2_dy.
* table2_cubic(x, y, xs, ys, c): a piecewise bicubic, sum c_ab dx^a dy^b on each cell
  (16 coefficients per cell, a along x, cells row-major), held outside; its partials are
  table2_cubic_dx and table2_cubic_dy.

runtime_c/dy_table.h evaluates the same formulas; the data are sympy Tuples of Floats."""
from __future__ import annotations

import numpy as np
import sympy


def _array(data: sympy.Tuple) -> np.ndarray:
    return np.array([float(v) for v in data])


def _interval(knots: np.ndarray, x: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The held coordinate, its interval's index and whether it was inside the knots."""
    held = np.clip(x, knots[0], knots[-1])
    index = np.clip(np.searchsorted(knots, held, side="right") - 1, 0, knots.size - 2)
    return held, index, (x >= knots[0]) & (x <= knots[-1])


def table1_value(x, knots, coefficients, slope: bool = False):
    knots, c = _array(knots), _array(coefficients).reshape(-1, 4)
    held, i, inside = _interval(knots, np.asarray(x, dtype=float))
    d = held - knots[i]
    if slope:
        return np.where(inside, c[i, 1] + d * (2 * c[i, 2] + 3 * d * c[i, 3]), 0.0)
    return c[i, 0] + d * (c[i, 1] + d * (c[i, 2] + d * c[i, 3]))


def table2_value(x, y, xs, ys, z, partial: str | None = None):
    xs, ys = _array(xs), _array(ys)
    z = _array(z).reshape(xs.size, ys.size)
    hx, i, in_x = _interval(xs, np.asarray(x, dtype=float))
    hy, j, in_y = _interval(ys, np.asarray(y, dtype=float))
    wx, wy = xs[i + 1] - xs[i], ys[j + 1] - ys[j]
    u, v = (hx - xs[i]) / wx, (hy - ys[j]) / wy
    z00, z10, z01, z11 = z[i, j], z[i + 1, j], z[i, j + 1], z[i + 1, j + 1]
    if partial == "x":
        return np.where(in_x, ((z10 - z00) * (1 - v) + (z11 - z01) * v) / wx, 0.0)
    if partial == "y":
        return np.where(in_y, ((z01 - z00) * (1 - u) + (z11 - z10) * u) / wy, 0.0)
    return (z00 * (1 - u) + z10 * u) * (1 - v) + (z01 * (1 - u) + z11 * u) * v


def bicubic_value(x, y, xs, ys, c, partial: str | None = None):
    xs, ys = _array(xs), _array(ys)
    c = _array(c).reshape(xs.size - 1, ys.size - 1, 4, 4)
    hx, i, in_x = _interval(xs, np.asarray(x, dtype=float))
    hy, j, in_y = _interval(ys, np.asarray(y, dtype=float))
    dx, dy = hx - xs[i], hy - ys[j]
    powers = np.arange(4)
    px, py = dx[..., None] ** powers, dy[..., None] ** powers
    if partial == "x":
        px = np.where(powers > 0, powers * dx[..., None] ** np.maximum(powers - 1, 0), 0.0)
    elif partial == "y":
        py = np.where(powers > 0, powers * dy[..., None] ** np.maximum(powers - 1, 0), 0.0)
    value = np.einsum("...a,...ab,...b->...", px, c[i, j], py)
    inside = {"x": in_x, "y": in_y}.get(partial, True)
    return np.where(inside, value, 0.0)


class _Table(sympy.Function):
    """A table function: numeric when its coordinates are numbers."""

    coordinates = 1

    def _eval_evalf(self, prec):
        if all(arg.is_number for arg in self.args[:self.coordinates]):
            return sympy.Float(float(self._imp_(*self.args)), prec)
        return None

    def _eval_derivative(self, s):
        """Through the coordinates only: the data (Tuples) are constants."""
        return sympy.Add(*(self.fdiff(i + 1) * arg.diff(s)
                           for i, arg in enumerate(self.args[:self.coordinates])))

    def fdiff(self, argindex=1):
        raise ValueError("the derivative of a table's derivative is not generated")


class table1_slope(_Table):
    nargs = 3
    _imp_ = staticmethod(lambda x, knots, c: table1_value(x, knots, c, slope=True))


class table1(_Table):
    nargs = 3
    _imp_ = staticmethod(table1_value)

    def fdiff(self, argindex=1):
        if argindex != 1:
            raise ValueError("a table's data are constants")
        return table1_slope(*self.args)


class _SurfacePartial(_Table):
    """A partial derivative of a 2-D table: `axis` of `_value`, which the subclass names."""

    nargs, coordinates = 5, 2
    axis = "x"

    @classmethod
    def _imp_(cls, x, y, xs, ys, data):
        return cls._value(x, y, xs, ys, data, cls.axis)


class _Surface(_Table):
    """A 2-D table; its subclass names its value function and its two partials."""

    nargs, coordinates = 5, 2
    partials: tuple[type, type] = ()

    def fdiff(self, argindex=1):
        if argindex not in (1, 2):
            raise ValueError("a table's data are constants")
        return self.partials[argindex - 1](*self.args)


class table2_dx(_SurfacePartial):
    _value = staticmethod(table2_value)


class table2_dy(table2_dx):
    axis = "y"


class table2(_Surface):
    _imp_ = staticmethod(table2_value)
    partials = (table2_dx, table2_dy)


class table2_cubic_dx(_SurfacePartial):
    _value = staticmethod(bicubic_value)


class table2_cubic_dy(table2_cubic_dx):
    axis = "y"


class table2_cubic(_Surface):
    _imp_ = staticmethod(bicubic_value)
    partials = (table2_cubic_dx, table2_cubic_dy)


def as_tuple(values) -> sympy.Tuple:
    return sympy.Tuple(*(sympy.Float(float(v)) for v in np.ravel(values)))
