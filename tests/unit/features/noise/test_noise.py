"""Noise inputs without a C compiler: the located errors of bad `noise:` sections, the
signal's statistics (mean square rms^2, spectrum on the band only) computed here with
numpy's FFT from dsl/noise.py's evaluation, reproducibility by seed, and the flat model."""
from __future__ import annotations

import numpy as np
import pytest
import sympy

from dynco.compiler.pipeline import read, run
from dynco.compiler.targets.embedded.build import embedded_target, resolve_options
from dynco.dsl.expr import symbol
from dynco.dsl.noise import band_noise, noise_components, noise_value
from tests.conftest import assert_check_fails_located

MODEL = """
model: Shaken
parameters:
  k: {value: 100, unit: 1/s^2}
  A: {value: 2, unit: m/s^2}
noise:
  F: {band: [14, 28], rms: A, seed: 7, components: 64, unit: m/s^2}
states:
  x: {start: 0, unit: m}
  v: {start: 0, unit: m/s}
equations:
  - der(x) = v
  - der(v) = F - k*x
"""
LINE = "  F: {band: [14, 28], rms: A, seed: 7, components: 64, unit: m/s^2}\n"

CASES = [
    ("band not a list", LINE.replace("[14, 28]", "14"), "must be a list [low, high] in Hz"),
    ("band reversed", LINE.replace("[14, 28]", "[28, 14]"), "needs 0 <= low < high"),
    ("band of three", LINE.replace("[14, 28]", "[1, 2, 3]"), "must be a list [low, high]"),
    ("no rms", LINE.replace("rms: A, ", ""), "has no `rms`"),
    ("seed not an integer", LINE.replace("seed: 7", "seed: 1.5"), "seed of noise signal F"),
    ("negative seed", LINE.replace("seed: 7", "seed: -1"), "an integer from 0"),
    ("no components", LINE.replace("components: 64", "components: 0"), "from 1 to 4096"),
    ("unknown key", LINE.replace("seed: 7", "sead: 7"), "unknown key 'sead'"),
    ("rms of a state", LINE.replace("rms: A", "rms: x"), "uses 'x', which is not a parameter"),
]
CLASH = LINE + LINE.replace("  F:", "  k:")


def model_text(line: str) -> str:
    return MODEL.replace(LINE, line)


@pytest.mark.parametrize("case,line,fragment", CASES, ids=[c[0] for c in CASES])
def test_bad_noise_is_a_located_error(write_model, capsys, case, line, fragment):
    path = write_model(model_text(line))
    assert_check_fails_located(path, 6, fragment, capsys)


def test_a_signal_named_as_a_parameter_is_refused(write_model, capsys):
    assert_check_fails_located(write_model(model_text(CLASH)), 7, "duplicate name 'k'", capsys)


def test_mean_square_is_one_and_the_spectrum_is_the_band():
    dt, n = 1e-3, 2**19   # 524 s: 0.0019 Hz resolution
    t = np.arange(n) * dt
    w = noise_value(t, 3, 14.0, 28.0, 200)
    assert np.mean(w**2) == pytest.approx(1.0, rel=2e-2)
    assert abs(np.mean(w)) < 5e-3
    power = np.abs(np.fft.rfft(w)) ** 2
    f = np.fft.rfftfreq(n, dt)
    inside = (f >= 13.9) & (f <= 28.1)
    assert power[~inside].sum() < 1e-3 * power.sum()  # leakage only
    halves = [power[(f >= a) & (f < b)].sum() for a, b in ((14, 21), (21, 28))]
    assert halves[0] == pytest.approx(halves[1], rel=0.15)  # flat, not shaped


def test_components_are_one_per_bin_and_a_seed_gives_the_same_signal():
    f, phi = noise_components(11, 14.0, 28.0, 70)
    bins = np.floor((f - 14.0) / 0.2).astype(int)
    np.testing.assert_array_equal(bins, np.arange(70))
    assert np.all((phi >= 0) & (phi < 2 * np.pi))
    t = np.linspace(0, 3, 301)
    np.testing.assert_array_equal(noise_value(t, 11, 14.0, 28.0, 70),
                                  noise_value(t, 11, 14.0, 28.0, 70))
    other = noise_value(t, 12, 14.0, 28.0, 70)
    assert np.abs(other - noise_value(t, 11, 14.0, 28.0, 70)).max() > 0.5


def test_flat_model_holds_the_scaled_signal_and_evaluates_it(write_model):
    flat = run(write_model(MODEL), through="units").flat
    expr = flat.variables["F"].expr
    (wave,) = expr.atoms(band_noise)
    assert [float(a) for a in wave.args[1:]] == [7, 14, 28, 64]
    assert expr / wave == symbol("A")
    at = wave.subs(wave.args[0], 0.37).evalf()
    assert float(at) == pytest.approx(float(noise_value(0.37, 7, 14, 28, 64)), rel=1e-14)
    assert sympy.diff(expr, sympy.Symbol("x")) == 0


@pytest.mark.parametrize("real,call", [
    ("double", "dy_noise(t, 7, 14.0, 28.0, 64)"),
    ("float", "((float)dy_noise(t, 7, 14.0, 28.0, 64))")])
def test_generated_code_calls_the_runtime_with_the_band_in_double(write_model, real, call):
    """The band as double literals in every precision: a float target's signal is the
    double one rounded once, not a signal of a rounded band."""
    model_ir = read(write_model(MODEL))
    code = run(model_ir, target=embedded_target(resolve_options(model_ir, dt=1e-4,
                                                                real=real))).code
    text = code.files[f"{code.stem}.c"]
    assert '#include "dy_noise.h"' in text and call in text
    assert "cos(" not in text  # five numbers, not the cosines
