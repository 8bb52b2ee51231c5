"""The linearisation says when the operating point lies on a switch surface and which
switches' slopes it averaged: the quarter car at rest sits on its damper's compression /
rebound switch (travel rate 0), where A is the two-mass oscillator with the mean of the
two damping rates, closed form written out in test_one_linearisation."""
from __future__ import annotations

import json

import numpy as np

from dynco.compiler.analysis.api import analyze
from dynco.compiler.analysis.jacobian import averaged_switches
from dynco.compiler.cli import main
from tests.unit.analysis.test_implicit_linearisation import loop_and_point
from tests.unit.analysis.test_one_linearisation import D_COMP, D_REB, PENDULUM, QUARTER_CAR, \
    by_name, quarter_car_a

ORDER = ["z_body", "z_wheel", "w_body", "w_wheel"]


def test_quarter_car_at_rest_reports_the_averaged_damper_switch():
    report = analyze(QUARTER_CAR)
    lin = report.linearisation
    np.testing.assert_allclose(by_name(lin.A, lin.states, ORDER),
                               quarter_car_a((D_COMP + D_REB) / 2), rtol=1e-9, atol=1e-9)
    assert lin.averaged_switches == ["travel_rate > 0"]
    data = report.to_json()["linearisation"]
    assert data["on_switch_surface"] is True
    assert data["averaged_switches"] == ["travel_rate > 0"]


def test_the_text_report_and_cli_json_say_so(capsys):
    assert main(["analyze", str(QUARTER_CAR)]) == 0
    text = capsys.readouterr().out
    assert "lies on a switch surface" in text and "travel_rate > 0" in text
    assert main(["analyze", str(QUARTER_CAR), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)["linearisation"]
    assert data["on_switch_surface"] is True


def test_off_the_surface_no_switch_is_averaged():
    loop, point = loop_and_point(QUARTER_CAR, {"w_wheel": 0.1})
    assert averaged_switches(loop, point) == []
    loop, point = loop_and_point(QUARTER_CAR, {})
    assert averaged_switches(loop, point) == ["travel_rate > 0"]


def test_an_explicit_model_says_nothing(capsys):
    report = analyze(PENDULUM)
    assert report.linearisation.averaged_switches == []
    assert report.to_json()["linearisation"]["on_switch_surface"] is False
    assert main(["analyze", str(PENDULUM)]) == 0
    assert "switch surface" not in capsys.readouterr().out
