"""Lookup tables in generated C (runtime_c/dy_table.h): the CVODE run (which uses the
tables' analytic Jacobian) and the embedded loop against scipy's solve_ivp on the same
equations with scipy's interpolators, written here."""
from __future__ import annotations

import subprocess

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.interpolate import CubicSpline, RegularGridInterpolator

from dynco.compiler import simulate
from dynco.compiler.api import read_csv
from dynco.compiler.targets.embedded.build import build_embedded
from tests.integration.test_torn_loops import c_jacobian

MODEL = """
model: Tabled
parameters:
  k: {value: 2, unit: 1/s}
tables:
  gain: {x: [0, 100, 200, 400], y: [0, 1, 0.5, 3], interpolation: cubic, x_unit: mm, unit: m/s}
  grid: {csv: grid.csv, x_unit: m, y_unit: s}
states:
  x: {start: 0.05, unit: m}
  z: {start: 0, unit: m}
outputs:
  g: {expr: "lookup(gain, x)", unit: m/s}
equations:
  - der(x) = lookup(gain, x) - k*x
  - der(z) = lookup(grid, x, time)*k*x
experiment: {stop_time: 3, output_interval: 0.01, rtol: 1e-10, atol: 1e-12}
"""
GRID = "x \\\\ t,0,1,3\n0,0,1,2\n0.2,2,4,1\n1,1,0,3\n"
SPLINE = CubicSpline([0, 100, 200, 400], [0, 1, 0.5, 3], bc_type="natural")
SURFACE = RegularGridInterpolator(([0, 0.2, 1], [0, 1, 3]),
                                  [[0, 1, 2], [2, 4, 1], [1, 0, 3]])


@pytest.fixture
def tabled(write_model, tmp_path):
    (tmp_path / "grid.csv").write_text(GRID)
    return write_model(MODEL)


def reference(times: np.ndarray) -> np.ndarray:
    def rhs(t, state):
        x = state[0]
        return [SPLINE(np.clip(1e3 * x, 0, 400)) - 2 * x,
                SURFACE([[np.clip(x, 0, 1), np.clip(t, 0, 3)]])[0] * 2 * x]
    return solve_ivp(rhs, (0, times[-1]), [0.05, 0.0], t_eval=times, method="DOP853",
                     rtol=1e-12, atol=1e-14).y


def test_cvode_and_the_embedded_loop_follow_scipy(tabled, tmp_path):
    run = simulate(tabled)
    x, z = reference(run.time)
    np.testing.assert_allclose(run["x"], x, atol=1e-8)
    np.testing.assert_allclose(run["z"], z, atol=1e-8)
    np.testing.assert_allclose(run["g"], SPLINE(np.clip(1e3 * run["x"], 0, 400)), rtol=1e-9)
    assert run["x"].max() > 0.2  # crosses a knot of both tables
    build = build_embedded(tabled, tmp_path / "loop", measure=False, real="double",
                           method="rk4", dt=1e-3)
    subprocess.run([str(build.host), "--every", "10", "--output", str(tmp_path / "loop.csv")],
                   check=True)
    loop = read_csv(tmp_path / "loop.csv")
    np.testing.assert_allclose(loop["x"], x, atol=1e-6)
    np.testing.assert_allclose(loop["z"], z, atol=1e-6)


def test_generated_jacobian_is_scipys_derivative_of_the_tables(tabled, tmp_path):
    """The C Jacobian (dy_table1_slope, dy_table2_part's partials) at a state inside the
    tables, through tests/c/jacobian_pattern.c, against scipy's spline derivative and the
    bilinear surface's slopes."""
    t, x = 1.7, 0.1234  # the probe adds its offsets to the start values (x0 = 0.05)
    jacobian = c_jacobian(tabled, tmp_path, t, [x - 0.05, 0.0])
    u, v = (x - 0.0) / 0.2, (t - 1.0) / 2.0   # the cell [0, 0.2] x [1, 3]
    surface = SURFACE([[x, t]])[0]
    d_surface = ((4 - 1) * (1 - v) + (1 - 2) * v) / 0.2   # (z10 - z00, z11 - z01) / dx
    assert surface == pytest.approx((1 * (1 - u) + 4 * u) * (1 - v) + (2 * (1 - u) + 1 * u) * v)
    expected = [[1e3 * SPLINE(1e3 * x, 1) - 2, 0.0], [d_surface * 2 * x + surface * 2, 0.0]]
    np.testing.assert_allclose(jacobian, expected, rtol=1e-12, atol=1e-12)


BICUBIC_MODEL = MODEL.replace("  grid: {csv: grid.csv, x_unit: m, y_unit: s}",
                              "  grid: {csv: grid.csv, x_unit: m, y_unit: s, "
                              "interpolation: cubic}")


def natural_bicubic(x: float, t: float) -> float:
    """scipy's natural CubicSpline along t on each x knot, then along x through those values:
    the tensor-product natural spline, held at the grid's edges."""
    xs, ts, z = [0, 0.2, 1], [0, 1, 3], [[0, 1, 2], [2, 4, 1], [1, 0, 3]]
    x, t = np.clip(x, 0, 1), np.clip(t, 0, 3)
    along_t = [CubicSpline(ts, row, bc_type="natural")(t) for row in z]
    return float(CubicSpline(xs, along_t, bc_type="natural")(x))


def test_a_bicubic_table_follows_scipys_natural_splines(write_model, tmp_path):
    (tmp_path / "grid.csv").write_text(GRID)
    path = write_model(BICUBIC_MODEL)
    run = simulate(path)

    def rhs(t, state):
        x = state[0]
        return [SPLINE(np.clip(1e3 * x, 0, 400)) - 2 * x, natural_bicubic(x, t) * 2 * x]
    reference = solve_ivp(rhs, (0, run.time[-1]), [0.05, 0.0], t_eval=run.time,
                          method="DOP853", rtol=1e-12, atol=1e-14).y
    np.testing.assert_allclose(run["z"], reference[1], atol=1e-8)
    build = build_embedded(path, tmp_path / "loop", measure=False, real="double",
                           method="rk4", dt=1e-3)
    subprocess.run([str(build.host), "--every", "10", "--output", str(tmp_path / "loop.csv")],
                   check=True)
    np.testing.assert_allclose(read_csv(tmp_path / "loop.csv")["z"], reference[1], atol=1e-6)


def test_a_bicubic_tables_jacobian_is_the_splines_derivative(write_model, tmp_path):
    (tmp_path / "grid.csv").write_text(GRID)
    t, x, h = 1.7, 0.1234, 1e-6
    jacobian = c_jacobian(write_model(BICUBIC_MODEL), tmp_path, t, [x - 0.05, 0.0])
    d_surface = (natural_bicubic(x + h, t) - natural_bicubic(x - h, t)) / (2 * h)
    assert jacobian[1, 0] == pytest.approx(d_surface * 2 * x + natural_bicubic(x, t) * 2,
                                           rel=1e-8)
