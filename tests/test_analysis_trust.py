"""An analysis that cannot give a trustworthy answer says so, located, with a hint."""
from __future__ import annotations

import json

import numpy as np
import pytest
import scipy.optimize

from dynco.compiler.cli import main
from tests.conftest import EXAMPLES, MODELS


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


def _levitation_matrix(kp: float) -> np.ndarray:
    """The beam magnet with its PD gap controller linearised by hand at z0, i0 (states z, v,
    i, zf): F = k1 (i/z)^2 gives 2g/z0 and -2g/i0; the coil lag pole/R per volt."""
    g, z0, i0, R, pole, kd, Tf = 9.81, 5e-3, 0.7, 10.0, 250.0, 34.142, 1e-3
    return np.array([[0, 1, 0, 0],
                     [2 * g / z0, 0, -2 * g / i0, 0],
                     [pole / R * (kp + kd / Tf), 0, -pole, -pole / R * kd / Tf],
                     [1 / Tf, 0, 0, -1 / Tf]])


def _stable(kp: float) -> bool:
    return bool(np.max(np.linalg.eigvals(_levitation_matrix(kp)).real) < 0)


def test_a_saturation_inactive_at_the_operating_point_takes_the_exact_routh_path(capsys):
    # min(max(Vpd, -Vmax), Vmax) is at Vpd = 7 V of 55 V: the limits are those of the PD loop
    path = EXAMPLES / "maglev" / "beam_levitation.yaml"
    status, out, _ = _analyze(capsys, path, "--stability-limit", "kp", "--json")
    assert status == 0
    limit = json.loads(out)["stability_limit"]
    assert limit["method"] == "routh-hurwitz" and limit["verified"]
    (low, high), = limit["intervals"]
    # the static loop gain c kp must beat pole w0^2: kp > R w0^2 i0 / (2 g) = 1400 V/m
    assert low == pytest.approx(10.0 * (2 * 9.81 / 5e-3) * 0.7 / (2 * 9.81), rel=1e-9)
    upper = scipy.optimize.brentq(lambda kp: 1.0 if _stable(kp) else -1.0, 3000, 20000,
                                  xtol=1e-9)
    assert high == pytest.approx(upper, rel=1e-8)
