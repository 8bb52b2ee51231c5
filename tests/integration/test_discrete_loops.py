"""Sampled (`discrete:`) controllers on plants with torn nonlinear loops: the update reads
the loop's solution at the sample instant. Against scipy on the same equations, the
zero-order hold done by hand."""
from __future__ import annotations

import subprocess

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from dynco.compiler import simulate
from dynco.compiler.api import read_csv
from dynco.compiler.targets.embedded.build import build_embedded
from tests.integration.test_embedded import FORBIDDEN, _compile

T, KP, KI, R = 0.1, 2.0, 1.5, 0.8

CUBIC_PI = f"""
model: CubicSampledPI
parameters:
  Kp: {{value: {KP}}}
  Ki: {{value: {KI}}}
  r: {{value: {R}}}
states:
  x: {{start: 0}}
variables:
  z: {{start: 0, doc: "z + z^3 = x, a scalar nonlinear loop torn on z"}}
discrete:
  ctrl:
    period: {T}
    states:
      i: {{start: 0}}
      u: {{start: 0}}
    update:
      i: i + {T}*(r - z)
      u: Kp*(r - z) + Ki*i
equations:
  - z + z^3 = x
  - der(x) = -z + u
experiment: {{stop_time: 3, output_interval: 0.05, rtol: 1e-10, atol: 1e-12}}
"""


def cubic_root(x: float) -> float:
    return brentq(lambda z: z + z**3 - x, -abs(x) - 1, abs(x) + 1, xtol=1e-14)


def sampled_reference(stop: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """x, z, i, u at every sample instant k T (after its update), x integrated with u held."""
    x, i, u = 0.0, 0.0, 0.0
    rows = [(0.0, x, cubic_root(x), i, u)]
    for k in range(1, round(stop / T) + 1):
        x = solve_ivp(lambda t, y: [-cubic_root(y[0]) + u], ((k - 1) * T, k * T), [x],
                      method="LSODA", rtol=1e-12, atol=1e-14).y[0, -1]
        z = cubic_root(x)
        i, u = i + T * (R - z), KP * (R - z) + KI * i  # simultaneous: u reads the old i
        rows.append((k * T, x, z, i, u))
    return tuple(np.array(column) for column in zip(*rows))


def test_sampled_pi_reads_the_torn_loop_at_the_sample(write_model):
    res = simulate(write_model(CUBIC_PI))
    times, x, z, i, u = sampled_reference(3.0)
    at_samples = np.searchsorted(res.time, times - 1e-9)  # the row at a sample: after it
    np.testing.assert_allclose(res.time[at_samples], times, atol=1e-12)
    for name, expected in (("x", x), ("z", z), ("i", i), ("u", u)):
        np.testing.assert_allclose(getattr(res, name)[at_samples], expected, rtol=1e-7,
                                   atol=1e-9, err_msg=name)
    # the loop holds at every row, between samples too
    np.testing.assert_allclose(res.z + res.z**3, res.x, rtol=1e-9, atol=1e-12)
    assert abs(u[-1] - u[-2]) < 0.2 * abs(u[1] - u[0])  # the loop settles toward r


def test_embedded_loop_samples_the_torn_loop(write_model, tmp_path):
    """The fixed-step loop (RK4, 1 ms) runs the same update every 100 steps."""
    build = build_embedded(write_model(CUBIC_PI + "outputs:\n  zo: {expr: z}\n"),
                           tmp_path / "out", measure=False, method="rk4", dt=1e-3)
    assert not [s for s in _compile("cc", [], build.out_dir) if FORBIDDEN.match(s)]
    csv = tmp_path / "rows.csv"
    subprocess.run([str(next(build.out_dir.glob("*_host"))), "--output", str(csv)], check=True)
    rows = read_csv(csv)
    times, x, z, _, _ = sampled_reference(3.0)
    at_samples = np.searchsorted(rows.time, times - 1e-9)
    np.testing.assert_allclose(rows.time[at_samples], times, atol=1e-12)
    np.testing.assert_allclose(rows.x[at_samples], x, rtol=1e-8, atol=1e-10)
    np.testing.assert_allclose(rows.zo[at_samples], z, rtol=1e-8, atol=1e-10)
