"""--stability-range LO:HI bounds the numeric stability search, and the search does not
decide (nor report intervals) where an eigenvalue's real part is within its rounding error
of zero: it says so instead."""
from __future__ import annotations

import json
import math

import numpy as np
import pytest

from importlib import import_module
from dynco.compiler.cli import main
from tests.unit.analysis.test_stability_budget import MOVING

limit_module = import_module("dynco.compiler.analysis.stability_limit")

# an oscillator of frequency k^3 damped at a = 1e-3, its operating point moving with k
# (a numeric search): stable at every k, but from |k| ~ 1e4 on |A| ~ k^3 makes the
# rounding of the eigenvalues (eps |A|) larger than their real part -a
SPINNING = """
model: Spinning
parameters:
  k: 1
  a: 1e-3
states:
  x1: {start: 0}
  x2: {start: 0}
equations:
  - der(x1) = -a*x1 + k^3*x2 + 1 - 0.1*x1^2
  - der(x2) = -k^3*x1 - a*x2
"""


@pytest.fixture
def run_json(capsys):
    def run(path, *extra) -> dict:
        status = main(["analyze", str(path), "--stability-limit", "k", "--json", *extra])
        out, err = capsys.readouterr()
        assert status == 0, err
        return json.loads(out)["stability_limit"]
    return run


def test_the_range_bounds_the_search(write_model, run_json):
    result = run_json(write_model(MOVING.replace("SWITCH", "")), "--stability-range", "0.5:10")
    assert result["method"] == "numeric search" and result["searched"] == [0.5, 10]
    (low, high), = result["intervals"]
    assert low == 0.5 and high == pytest.approx(math.sqrt(35.6), rel=1e-9)


def test_undecided_eigenvalues_are_named_and_a_range_avoids_them(write_model, run_json):
    path = write_model(SPINNING)
    result = run_json(path)
    assert "within its rounding error of zero" in result["distrusted"]
    assert "--stability-range" in result["distrusted"]
    assert result["nominal_interval"] is not None
    narrow = run_json(path, "--stability-range", "0.1:100")
    assert narrow["distrusted"] is None and narrow["intervals"] == [[0.1, 100]]


def test_an_interval_of_undecided_values_only_is_not_reported():
    grid = [1.0, 2.0, 3.0, 4.0, 5.0]
    assert limit_module._decided(grid, {3, 4}, 1.5, 3.5)
    assert not limit_module._decided(grid, {3, 4}, 3.5, 5.0)


def test_rounding_bound_of_the_eigenvalues():
    decide = limit_module._decisive_eigenvalues
    assert decide(np.array([[-1.0, 2.0], [-2.0, -1.0]]))[1]
    assert not decide(np.array([[-1e-3, 1e12], [-1e12, -1e-3]]))[1]
    assert not decide(np.array([[0.0, 1.0], [0.0, 0.0]]))[1]  # defective: no bound


def test_a_bad_range_is_refused(write_model, capsys):
    with pytest.raises(SystemExit) as exit_:
        main(["analyze", str(write_model(MOVING.replace("SWITCH", ""))),
              "--stability-limit", "k", "--stability-range", "3:1"])
    assert exit_.value.code == 2 and "expected LO < HI" in capsys.readouterr().err
