"""`dynco analyze --frf`: the frequency response of the linearisation against the closed
form of a mass-spring-damper written here, its peak against the closed-form resonance,
the band's grid, its JSON and text, and the refusals of a bad band."""
from __future__ import annotations

import json

import numpy as np
import pytest

from dynco.compiler import analyze
from dynco.compiler.analysis.frf import FrequencyBand
from dynco.compiler.cli import main
from dynco.dsl.source import DyncoError
from tests.unit.analysis.test_analysis_api import DAMPING, MASS, STIFFNESS, closed_form, msd  # noqa: F401


def test_response_is_the_closed_form_and_the_peak_the_resonance(msd):
    frf = analyze(msd, inputs=["F"], outputs=["pos"], frf="1:9:41").frf
    np.testing.assert_allclose(frf.frequencies, np.linspace(1, 9, 41))  # < a decade: linear
    (channel,) = frf.channels
    assert (channel.input, channel.output, frf.unit) == ("F", "pos", "rad/s")
    G = closed_form(1j * frf.frequencies)
    np.testing.assert_allclose(channel.values, G, rtol=1e-12)
    np.testing.assert_allclose(channel.phase_deg, np.degrees(np.unwrap(np.angle(G))), atol=1e-9)
    resonance = np.sqrt(STIFFNESS / MASS - DAMPING**2 / (2 * MASS**2))
    assert channel.peak_frequency == pytest.approx(resonance, rel=1e-7)
    assert channel.peak_magnitude == pytest.approx(abs(closed_form(1j * resonance)), rel=1e-12)


def test_a_wide_band_is_logarithmic_and_hz_scales_the_frequency(msd):
    frf = analyze(msd, inputs=["F"], outputs=["pos"],
                  frf=FrequencyBand(0.1, 10, 31, hz=True)).frf
    np.testing.assert_allclose(frf.frequencies, np.logspace(-1, 1, 31))
    assert frf.unit == "Hz"
    np.testing.assert_allclose(frf.channels[0].values,
                               closed_form(2j * np.pi * frf.frequencies), rtol=1e-12)


def test_cli_prints_the_table_and_the_json(msd, capsys):
    assert main(["analyze", str(msd), "--inputs", "F", "--outputs", "pos", "--frf", "4:6:3"]) == 0
    text = capsys.readouterr().out
    assert "frequency response F -> pos (peak " in text
    row = next(line for line in text.splitlines() if line.split()[:1] == ["5"])
    magnitude = abs(closed_form(5j))
    assert float(row.split()[1]) == pytest.approx(magnitude, rel=1e-5)
    assert float(row.split()[2]) == pytest.approx(20 * np.log10(magnitude), abs=1e-3)
    assert main(["analyze", str(msd), "--inputs", "F", "--outputs", "pos", "--json", "--frf",
                 "0.5:1.5:5", "--hz"]) == 0
    data = json.loads(capsys.readouterr().out)["frequency_response"]
    assert data["unit"] == "Hz" and data["frequencies"] == [0.5, 0.75, 1.0, 1.25, 1.5]
    channel = data["channels"][0]
    np.testing.assert_allclose(channel["magnitude"],
                               np.abs(closed_form(2j * np.pi * np.array(data["frequencies"]))))
    assert set(channel["peak"]) == {"frequency", "magnitude"}


def test_bare_frf_spans_the_decades_around_the_poles(msd):
    frf = analyze(msd, inputs=["F"], outputs=["pos"], frf="").frf
    wn = np.sqrt(STIFFNESS / MASS)
    assert frf.frequencies[0] < wn / 10 and frf.frequencies[-1] > 10 * wn


@pytest.mark.parametrize("band,message", [("5:1", "needs 0 <= LOW < HIGH"),
                                          ("a:b", "cannot read the band"),
                                          ("1:2:1", "at least 2 points"),
                                          ("1", "cannot read the band")])
def test_a_bad_band_is_a_located_error(msd, capsys, band, message):
    assert main(["analyze", str(msd), "--inputs", "F", "--frf", band]) == 2
    err = capsys.readouterr().err
    assert f"--frf: error: " in err and message in err and "hint: --frf LOW:HIGH" in err
    assert "Traceback" not in err


def test_a_response_needs_an_input(msd):
    with pytest.raises(DyncoError, match="no inputs: a frequency response needs a channel"):
        analyze(msd, inputs=[], frf="1:2")
