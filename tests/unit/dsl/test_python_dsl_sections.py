"""Noise signals, lookup tables and shaped (vector and matrix) declarations in the Python
DSL: the same model written in YAML and in Python generates the same C, and bad arguments
are located at the calling line."""
from __future__ import annotations

import pytest
import sympy

from dynco.compiler.pipeline import run
from dynco.compiler.targets.simulation import generate
from dynco.dsl import Model
from dynco.dsl.expr import der, symbol
from dynco.dsl.source import DyncoError

YAML = """
model: Shaken
parameters:
  k: {value: 100, unit: 1/s^2}
  A: {value: 2, unit: m/s^2}
noise:
  F: {band: [14, 28], rms: A, seed: 7, components: 64, unit: m/s^2}
tables:
  gain: {x: [0, 0.1, 0.3], y: [1, 2, 1.5], interpolation: cubic, x_unit: m}
  grid: {x: [0, 1], y: [0, 1, 2], z: [[0, 1, 2], [2, 4, 1]], interpolation: cubic,
         x_unit: m/s, y_unit: s}
states:
  x: {start: 0, unit: m}
  v: {start: 0, unit: m/s}
equations:
  - der(x) = v
  - der(v) = lookup(gain, x)*F - k*x*lookup(grid, v*1, time)
"""


def python_model() -> Model:
    m = Model("Shaken")
    m.parameter("k", 100, unit="1/s^2")
    A = m.parameter("A", 2, unit="m/s^2")
    F = m.noise("F", band=(14, 28), rms=A, seed=7, components=64, unit="m/s^2")
    gain = m.table("gain", [0, 0.1, 0.3], [1, 2, 1.5], interpolation="cubic", x_unit="m")
    grid = m.table("grid", [0, 1], [0, 1, 2], [[0, 1, 2], [2, 4, 1]], interpolation="cubic",
                   x_unit="m/s", y_unit="s")
    x = m.state("x", 0, unit="m")
    v = m.state("v", 0, unit="m/s")
    m.equation(der(x), v)
    m.equation("der(v) = lookup(gain, x)*F - k*x*lookup(grid, v*1, time)")
    m.output("g", gain(x) * F * grid(v, symbol("time")), unit="m/s^2")
    return m


def test_the_same_model_both_ways_generates_the_same_c(write_model):
    output = '  g: {expr: "lookup(gain, x)*F*lookup(grid, v, time)", unit: m/s^2}\n'
    from_file = run(write_model(YAML + "outputs:\n" + output), target=generate).code
    from_python = run(python_model(), target=generate).code
    assert from_file.files.keys() == from_python.files.keys()
    for name, text in from_file.files.items():
        assert from_python.files[name] == text, name
    model_c = from_python.files["shaken_model.c"]
    assert "dy_noise(" in model_c and "dy_table2_cubic(" in model_c


@pytest.mark.parametrize("call,fragment", [
    (lambda m: m.noise("w", band=(5, 1), rms=1), "needs 0 <= low < high"),
    (lambda m: m.noise("w", band=(1, 5), rms=1, seed=-1), "seed of noise signal w"),
    (lambda m: m.noise("w", band=(1, 5), rms=1, components=0), "components of noise signal w"),
    (lambda m: m.table("t", [0, 1], [1, 2], interpolation="spline"), "unknown interpolation"),
    (lambda m: m.table("t", [1, 0], [1, 2]), "not increasing"),
    (lambda m: m.table("t", [0, 1], [0, 1], [[1, 2]]), "must be 2 rows of 2 values"),
])
def test_bad_noise_and_tables_are_located_at_the_call(call, fragment):
    m = Model("Bad")
    with pytest.raises(DyncoError, match=fragment) as error:
        call(m)
    assert error.value.loc.file == __file__


SHAPED_YAML = """
model: Ellipsoid
parameters:
  eps: 0.5
  C0: {shape: [2, 2], value: [[0, 1], [-1, 0]]}
  g: {shape: [2], value: [0, 2]}
states:
  a: {shape: [2], start: [1, 0]}
  Q: {shape: [2, 2], symmetric: true, start: "eps^2*identity(2)"}
variables:
  G: {shape: [2, 2], expr: "diag(0, g_2^2)"}
  q: {expr: "sqrt(trace(inverse(Q)*G)/2)"}
outputs:
  V: {expr: "transpose(a)*inverse(Q)*a"}
equations:
  - der(a) = C0*a
  - der(Q) = C0*Q + Q*transpose(C0) + q*Q + G/q
"""


def shaped_python_model() -> Model:
    m = Model("Ellipsoid")
    eps = m.parameter("eps", 0.5)
    C0 = m.parameter("C0", [[0, 1], [-1, 0]], shape=(2, 2))
    g = m.parameter("g", [0, 2], shape=(2,))
    a = m.state("a", [1, 0], shape=(2,))
    Q = m.state("Q", eps**2 * sympy.eye(2), shape=(2, 2), symmetric=True)
    G = m.variable("G", sympy.diag(0, g[1]**2), shape=(2, 2))
    q = m.variable("q", "sqrt(trace(inverse(Q)*G)/2)")
    m.output("V", "transpose(a)*inverse(Q)*a")
    m.equation(a.applyfunc(der), C0 * a)
    m.equation(Q.applyfunc(der), C0 * Q + Q * C0.T + q * Q + G / q)
    return m


def test_a_shaped_model_both_ways_generates_the_same_c(write_model):
    from_file = run(write_model(SHAPED_YAML), target=generate).code
    from_python = run(shaped_python_model(), target=generate).code
    for name, text in from_file.files.items():
        assert from_python.files[name] == text, name
    assert "Q_1_2" in from_python.files["ellipsoid_model.c"]


@pytest.mark.parametrize("call,fragment", [
    (lambda m: m.state("Q", [[1, 2], [3, 4]], shape=(2, 2), symmetric=True), "not symmetric"),
    (lambda m: m.state("Q", 0, shape=(2, 3), symmetric=True), "symmetric but is 2x3"),
    (lambda m: m.parameter("C", [[1, 2]], shape=(2, 2)), "is a 1x2 matrix, but its shape"),
    (lambda m: m.parameter("C", 0, shape=(0,)), "whole numbers >= 1"),
    (lambda m: (m.parameter("C_1", 1), m.parameter("C", [1, 2], shape=(2,))),
     "'C' is shaped and 'C_1' is declared too"),
    (lambda m: m.equation(m.state("x", [0, 0], shape=(2,)), 1), "the right side a number"),
])
def test_bad_shapes_are_located_at_the_call(call, fragment):
    m = Model("Bad")
    with pytest.raises(DyncoError, match=fragment) as error:
        call(m)
    assert error.value.loc.file == __file__
