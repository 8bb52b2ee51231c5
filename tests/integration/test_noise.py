"""A noise input is the same signal in the CVODE executable, the in-process library, the
embedded loop and dsl/noise.py's Python evaluation (runtime_c/dy_noise.h against numpy),
and the responses agree to the integrators' accuracy."""
from __future__ import annotations

import subprocess

import numpy as np
import pytest

from dynco.compiler import simulate
from dynco.compiler.api import read_csv
from dynco.compiler.targets.embedded.build import build_embedded
from dynco.dsl.noise import noise_value

OSCILLATOR = """
model: NoisyOscillator
parameters:
  m: {value: 1, unit: kg}
  c: {value: 4, unit: N*s/m}
  k: {value: 15791.367, unit: N/m}
  F_rms: {value: 2, unit: N}
noise:
  F: {band: [10, 30], rms: F_rms, seed: 3, components: 300, unit: N}
states:
  x: {start: 0, unit: m}
  v: {start: 0, unit: m/s}
outputs:
  force: {expr: F, unit: N}
  position: {expr: x, unit: m}
equations:
  - der(x) = v
  - m*der(v) = F - c*v - k*x
experiment: {stop_time: 2, output_interval: 1e-3, rtol: 1e-9, atol: 1e-12}
"""


@pytest.fixture
def oscillator(write_model):
    return write_model(OSCILLATOR)


def test_every_target_computes_the_same_signal(oscillator, tmp_path):
    executable = simulate(oscillator, output=tmp_path / "run.csv")
    library = simulate(oscillator)
    build = build_embedded(oscillator, tmp_path / "loop", measure=False, real="double",
                           method="rk4", dt=1e-4)
    subprocess.run([str(build.host), "--every", "10", "--output", str(tmp_path / "loop.csv")],
                   check=True)
    loop = read_csv(tmp_path / "loop.csv")
    python = 2.0 * noise_value(executable.time, 3, 10.0, 30.0, 300)
    assert np.sqrt(np.mean(python**2)) > 1.5  # a signal of about 2 N rms, not zero
    for run in (executable, library, loop):
        np.testing.assert_allclose(run.time, executable.time, atol=1e-12)
        np.testing.assert_allclose(run["force"], python, rtol=0, atol=1e-10)
    # the executable's CSV carries 12 significant digits, the library's result all of them
    np.testing.assert_allclose(library["force"], executable["force"], rtol=1e-11, atol=1e-11)
    scale = np.abs(executable["position"]).max()
    np.testing.assert_allclose(loop["position"], executable["position"], atol=1e-5 * scale)
    np.testing.assert_allclose(library["position"], executable["position"], rtol=1e-11,
                               atol=1e-11 * scale)


def test_rms_is_a_parameter_of_the_run(oscillator):
    base = simulate(oscillator, stop_time=0.2)
    doubled = simulate(oscillator, stop_time=0.2, params={"F_rms": 4})
    np.testing.assert_allclose(doubled["force"], 2 * base["force"], rtol=1e-14, atol=1e-14)
    np.testing.assert_allclose(doubled["position"], 2 * base["position"], rtol=1e-6,
                               atol=1e-9 * np.abs(base["position"]).max())
