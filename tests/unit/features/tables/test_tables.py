"""Lookup tables without a C compiler: the interpolation and its derivatives against scipy
(np.interp, a natural CubicSpline, RegularGridInterpolator, central differences), the
data from CSV, the lookups in the flat model with their units, and the located errors."""
from __future__ import annotations

import numpy as np
import pytest
import sympy
from scipy.interpolate import CubicSpline, RegularGridInterpolator

from dynco.compiler.pipeline import run
from dynco.dsl.expr import symbol
from dynco.dsl.tables import as_tuple, table1, table1_value, table2, table2_value
from dynco.features.tables.flatten import piecewise_coefficients
from tests.conftest import assert_check_fails_located

X = np.array([0.0, 1.0, 2.0, 4.0, 4.5])
Y = np.array([0.0, 1.0, 0.5, 3.0, 2.0])
POINTS = np.linspace(-1, 5.5, 1301)  # beyond both ends: held


def coefficients(kind: str) -> sympy.Tuple:
    return as_tuple(piecewise_coefficients(X, Y, kind))


def test_linear_table_is_numpy_interp_and_its_slope_the_secant():
    values = table1_value(POINTS, as_tuple(X), coefficients("linear"))
    np.testing.assert_allclose(values, np.interp(POINTS, X, Y), rtol=1e-14, atol=1e-14)
    inner = POINTS[(POINTS > 0) & (POINTS < 4.5) & ~np.isin(POINTS, X)]
    slope = table1_value(inner, as_tuple(X), coefficients("linear"), slope=True)
    secant = np.diff(Y) / np.diff(X)
    np.testing.assert_allclose(slope, secant[np.searchsorted(X, inner) - 1], rtol=1e-14)


def test_cubic_table_is_scipys_natural_spline_with_its_derivative():
    spline = CubicSpline(X, Y, bc_type="natural")
    inside = POINTS[(POINTS >= 0) & (POINTS <= 4.5)]
    c = coefficients("cubic")
    np.testing.assert_allclose(table1_value(inside, as_tuple(X), c), spline(inside), atol=1e-13)
    np.testing.assert_allclose(table1_value(inside, as_tuple(X), c, slope=True),
                               spline(inside, 1), atol=1e-12)
    outside = np.array([-1.0, -0.1, 4.6, 9.0])
    np.testing.assert_allclose(table1_value(outside, as_tuple(X), c), [0, 0, 2, 2], atol=1e-13)
    assert np.all(table1_value(outside, as_tuple(X), c, slope=True) == 0)


def test_bilinear_table_is_scipys_grid_interpolator_and_its_partials_differences():
    xs, ys = np.array([0.0, 1.0, 3.0]), np.array([-1.0, 0.0, 2.0, 2.5])
    z = np.arange(12.0).reshape(3, 4) ** 1.5
    reference = RegularGridInterpolator((xs, ys), z)
    rng = np.random.default_rng(1)
    px, py = rng.uniform(0, 3, 200), rng.uniform(-1, 2.5, 200)
    data = as_tuple(xs), as_tuple(ys), as_tuple(z)
    np.testing.assert_allclose(table2_value(px, py, *data), reference(np.column_stack([px, py])),
                               rtol=1e-13)
    h = 1e-6
    for axis, dx, dy in (("x", h, 0), ("y", 0, h)):
        central = (table2_value(px + dx, py + dy, *data) - table2_value(px - dx, py - dy, *data)) / (2 * h)
        np.testing.assert_allclose(table2_value(px, py, *data, partial=axis), central, rtol=1e-6)
    assert table2_value(5.0, 9.0, *data) == pytest.approx(z[-1, -1])  # held at the corner


def test_sympy_differentiates_through_the_coordinates():
    x = sympy.Symbol("x")
    f = table1(x**2, as_tuple(X), coefficients("cubic"))
    derivative = sympy.diff(f, x).subs(x, 1.3).evalf()
    spline = CubicSpline(X, Y, bc_type="natural")
    assert float(derivative) == pytest.approx(2 * 1.3 * spline(1.69, 1), rel=1e-12)
    g = table2(x, 2 * x, as_tuple([0, 1, 2]), as_tuple([0, 4]), as_tuple([0, 1, 2, 3, 4, 5]))
    assert float(sympy.diff(g, x).subs(x, 0.5).evalf()) == pytest.approx(2 + 2 * 1 / 4)


MODEL = """
model: Tabled
parameters:
  k: {value: 2, unit: 1/s}
tables:
  gain: {x: [0, 100, 200], y: [0, 1, 0.5], interpolation: cubic, x_unit: mm, unit: m/s}
  grid: {csv: grid.csv, x_unit: m, y_unit: s}
states:
  x: {start: 0.05, unit: m}
  z: {start: 0, unit: m}
equations:
  - der(x) = lookup(gain, x) - k*x
  - der(z) = lookup(grid, x, time)*(1 m/s)
"""
GRID = "x \\ t,0,10\n0,0,1\n0.1,2,4\n1,1,0\n"


@pytest.fixture
def tabled(write_model, tmp_path):
    (tmp_path / "grid.csv").write_text(GRID)
    return write_model(MODEL.replace("*(1 m/s)", "*k*x"))


def test_lookups_become_the_interpolation_in_si(tabled, tmp_path):
    model = run(tabled, through="units")
    assert str(tmp_path / "grid.csv") in model.model.sources
    flat = model.flat
    assert flat.parameters["gain.x_scale"].value == pytest.approx(1e-3)  # 1 mm in SI
    rhs = {str(eq.lhs): eq.rhs for eq in flat.equations}
    (gain,) = rhs["der(x)"].atoms(table1)
    assert gain.args[0] == symbol("x") / symbol("gain.x_scale")
    x = 0.0437  # m: 43.7 mm on the table's axis
    spline = CubicSpline([0, 100, 200], [0, 1, 0.5], bc_type="natural")
    value = rhs["der(x)"].subs({symbol("x"): x, symbol("gain.x_scale"): 1e-3,
                                symbol("gain.scale"): 1, symbol("k"): 2}).evalf()
    assert float(value) == pytest.approx(spline(43.7) - 2 * x, rel=1e-12)
    (grid,) = rhs["der(z)"].atoms(table2)
    assert [list(map(float, a)) for a in grid.args[2:]] == [[0, 0.1, 1], [0, 10],
                                                            [0, 1, 2, 4, 1, 0]]


LINE = "  gain: {x: [0, 100, 200], y: [0, 1, 0.5], interpolation: cubic, x_unit: mm, unit: m/s}\n"
CASES = [
    ("knots not increasing", LINE.replace("[0, 100, 200]", "[0, 200, 100]"), 5, "not increasing"),
    ("sizes differ", LINE.replace("[0, 1, 0.5]", "[0, 1]"), 5, "has 3 x and 2 y"),
    ("unknown interpolation", LINE.replace("cubic", "akima"), 5, "unknown interpolation"),
    ("one knot", LINE.replace("[0, 100, 200]", "[0]"), 5, "at least 2 numbers"),
    ("lookup of a state", MODEL.replace("lookup(gain, x)", "lookup(x, x)"), 11,
     "lookup of 'x' in equation"),
    ("two coordinates for 1-D", MODEL.replace("lookup(gain, x)", "lookup(gain, x, x)"), 11,
     "table 'gain' is 1-D"),
    ("table as a value", MODEL.replace("lookup(gain, x) - k*x", "gain*x"), 11,
     "table 'gain' used as a value"),
    ("csv and inline", "  grid: {csv: grid.csv, x: [1, 2], x_unit: m, y_unit: s}\n", 6,
     "has both `csv` and `x`"),
    ("missing csv", "  grid: {csv: none.csv, x_unit: m, y_unit: s}\n", 6,
     "cannot read the CSV file of table grid"),
]


@pytest.mark.parametrize("case,text,line,fragment", CASES, ids=[c[0] for c in CASES])
def test_bad_tables_are_located_errors(write_model, tmp_path, capsys, case, text, line,
                                       fragment):
    (tmp_path / "grid.csv").write_text(GRID)
    model = MODEL.replace("*(1 m/s)", "*k*x")
    if text.startswith("  grid:"):
        model = model.replace("  grid: {csv: grid.csv, x_unit: m, y_unit: s}\n", text)
    elif text.startswith("  gain:"):
        model = model.replace(LINE, text)
    else:
        model = text.replace("*(1 m/s)", "*k*x")
    assert_check_fails_located(write_model(model), line, fragment, capsys)


def test_a_bad_csv_cell_is_located_in_the_csv(tabled, tmp_path, capsys):
    (tmp_path / "grid.csv").write_text(GRID.replace("0.1,2,4", "0.1,2,x4"))
    from dynco.compiler.cli import main
    assert main(["check", str(tabled)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"{tmp_path / 'grid.csv'}:3:7: error: cell 3 of the table's CSV is "
                          "not a finite number: 'x4'"), err
