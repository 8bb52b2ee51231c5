"""An analysis that cannot give a trustworthy answer says so, located, with a hint."""
from __future__ import annotations

import json

import pytest

from dynco.compiler.cli import main
from tests.conftest import MODELS


def _analyze(capsys, *args) -> tuple[int, str, str]:
    status = main(["analyze", *map(str, args)])
    captured = capsys.readouterr()
    return status, captured.out, captured.err


def test_newton_leaving_the_domain_is_a_located_error_not_a_crash(capsys):
    path = MODELS / "maglev" / "beam_magnet.yaml"
    status, out, err = _analyze(capsys, path)
    assert status == 2 and out == ""
    assert f"{path}:25:3: error: no equilibrium found near the start values" in err
    assert "division by zero or a NaN" in err and "inputs are held at Ve = 0" in err


def test_the_same_magnet_with_its_input_set_has_the_textbook_pole(capsys):
    # Ve = R i0 holds i0; the gap's open-loop pole is sqrt(2 g / z0) (the model's doc)
    path = MODELS / "maglev" / "beam_magnet.yaml"
    status, out, _ = _analyze(capsys, path, "--param", "Ve=7", "--json")
    assert status == 0
    poles = sorted(re for re, _ in json.loads(out)["linearisation"]["poles"])
    assert poles == pytest.approx([-250.0, -(2 * 9.81 / 5e-3) ** 0.5, (2 * 9.81 / 5e-3) ** 0.5],
                                  rel=1e-9)


def test_an_equilibrium_on_a_singularity_is_refused(capsys):
    path = MODELS / "maglev" / "vehicle.yaml"
    status, out, err = _analyze(capsys, path)
    assert status == 2 and out == ""
    assert f"{path}:44:3: error: the operating point found from the start values is " \
           "singular: der(vz) divides by" in err
    assert "not be trustworthy" in err and "Ve1 = 0" in err
