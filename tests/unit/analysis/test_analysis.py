"""dynco analyze: operating points, linearisation, stability limits, regressors, the report."""
from __future__ import annotations

import json

import numpy as np
import pytest
import sympy

from dynco.compiler.analysis import AnalysisRequest, analyse
from dynco.compiler.analysis.report import SCHEMA, to_json
from dynco.compiler.cli import main
from dynco.compiler import pipeline
from dynco.dsl.expr import symbol
from dynco.dsl.source import DyncoError
from tests.conftest import EXAMPLES, MODELS

M, B, A, V, BETA, KC, KQ = 128.7, 162.73, 1.075e-3, 0.874e-3, 1.4e8, 2.5e-12, 0.76
# The actuator's characteristic polynomial s (s^2 + a1 s + a0) and gain K (paper 1, eq 6).
A1 = B / M + 4 * BETA * KC / V
A0 = 4 * BETA * (A**2 + B * KC) / (V * M)
GAIN = 4 * BETA * A * KQ / (V * M)


def run(path, **request) -> dict:
    products = pipeline.run(path, through="structure")
    return to_json(analyse(products, AnalysisRequest(**request)))


def poles(report: dict) -> np.ndarray:
    return np.array([complex(re, im) for re, im in report["linearisation"]["poles"]])


def test_actuator_poles_match_the_closed_form():
    report = run(MODELS / "hydraulic" / "actuator.yaml")
    pair = np.roots([1, A1, A0])
    expected = np.sort_complex(np.array([0, *pair]))
    np.testing.assert_allclose(poles(report), expected, rtol=1e-9, atol=1e-9)
    upper = poles(report)[np.argmax(poles(report).imag)]
    assert upper.real == pytest.approx(-1.43, abs=0.01)  # digest: w_n 75.9, zeta 0.019
    assert upper.imag == pytest.approx(75.85, abs=0.01)
    assert report["operating_point"]["exact"]
    channel = next(c for c in report["linearisation"]["channels"] if c["input"] == "u")
    assert channel["gain"] == pytest.approx(GAIN, rel=1e-9)
    assert channel["dc_gain"] is None  # the integrator


@pytest.mark.parametrize("name", ["P", "ctrl.P"])
def test_p_controller_stability_limit_from_routh(name):
    report = run(EXAMPLES / "hydraulic" / "p_polynomial.yaml", stability_parameter=name)
    limit = report["stability_limit"]
    assert limit["parameter"] == "ctrl.P"
    assert limit["method"] == "routh-hurwitz" and limit["verified"]
    low, high = limit["nominal_interval"]
    assert low == 0.0
    assert high == pytest.approx(A1 * A0 / GAIN, rel=1e-9)
    assert high == pytest.approx(4.06e-3, abs=1e-5)
    assert limit["nominal_stable"]


def test_pd_limit_of_the_derivative_gain():
    """s^3 + a1 s^2 + (a0 + K D) s + K P: Hurwitz iff a1 (a0 + K D) > K P."""
    report = run(EXAMPLES / "hydraulic" / "pd_polynomial.yaml", stability_parameter="D")
    low, high = report["stability_limit"]["nominal_interval"]
    assert low == pytest.approx((GAIN * 9e-3 / A1 - A0) / GAIN, rel=1e-9)
    assert high is None  # no upper limit


def test_rotor_pair_linearisation_is_symbolic():
    products = pipeline.run(MODELS / "maglev" / "rotor_electromagnet_pair.yaml",
                            through="structure")
    report = analyse(products, AnalysisRequest())
    Km, I, Mr, x0 = (symbol(n) for n in ("Km", "I", "Mr", "x0"))
    A_sym, B_sym = report.linearisation.symbolic["A"], report.linearisation.symbolic["B"]
    assert sympy.simplify(A_sym[1, 0] - 4 * Km * I**2 / (Mr * x0**3)) == 0
    assert sympy.simplify(B_sym[1, 0] - 4 * Km * I / (Mr * x0**2)) == 0
    a21 = 4 * 1.78e-4 / (75 * 1.5e-3**3)
    assert report.linearisation.A[1, 0] == pytest.approx(a21, rel=1e-12)
    assert report.linearisation.A[1, 0] == pytest.approx(2813, abs=1)  # reference README
    assert report.linearisation.B[1, 0] == pytest.approx(4 * 1.78e-4 / (75 * 1.5e-3**2))
    np.testing.assert_allclose(np.sort(report.linearisation.poles.real),
                               [-np.sqrt(a21), np.sqrt(a21)], rtol=1e-12)


def test_newton_finds_a_shifted_equilibrium(write_model):
    path = write_model("""
        model: Tank
        parameters: {k: 0.5, q: 2}
        states: {h: {start: 1}}
        outputs: {level: h}
        equations:
          - der(h) = q - k*sqrt(h)
        operating_points:
          full: {states: {h: 10}}
        """)
    report = run(path, operating_point="full")
    assert report["operating_point"]["states"]["h"] == pytest.approx((2 / 0.5) ** 2, rel=1e-10)
    assert poles(report)[0].real == pytest.approx(-0.5 / (2 * 4.0), rel=1e-8)


def test_regressor_of_the_actuator():
    report = run(MODELS / "hydraulic" / "actuator.yaml", linearise=False, regressor=True,
                 unknown=["M", "B", "A"])
    row = report["regressor"][0]
    assert row["equation"] == "M*der(v) = -B*v + A*pD - FL"
    assert dict(zip(row["phi"], row["Y"])) == {"A": "-pD", "B": "y'", "M": "y''"}
    assert row["known"] == "FL"


def test_json_report_follows_the_schema(capsys):
    code = main(["analyze", str(EXAMPLES / "hydraulic" / "p_polynomial.yaml"), "--json",
                 "--stability-limit", "P", "--auto", "--regressor"])
    data = json.loads(capsys.readouterr().out)
    assert code == 0 and data["schema"] == SCHEMA
    assert set(data) == {"schema", "model", "file", "parameters", "inputs", "operating_point",
                         "linearisation", "stability_limit", "auto_lyapunov", "regressor"}
    lin = data["linearisation"]
    assert set(lin) == {"states", "inputs", "outputs", "A", "B", "C", "D", "symbolic", "poles",
                        "stable", "transmission_zeros", "channels", "on_switch_surface",
                        "averaged_switches"}
    assert np.array(lin["A"]).shape == (3, 3) and np.array(lin["B"]).shape == (3, 1)
    assert all(len(p) == 2 for p in lin["poles"])
    assert set(lin["channels"][0]) == {"output", "input", "gain", "zeros", "poles", "numerator",
                                       "denominator", "dc_gain"}
    P, Q = np.array(data["auto_lyapunov"]["P"]), np.array(data["auto_lyapunov"]["Q"])
    A_cl = np.array(lin["A"])
    residual = (A_cl.T @ P + P @ A_cl + Q) / np.sqrt(np.outer(np.diag(Q), np.diag(Q)))
    assert np.abs(residual).max() < 1e-6
    assert np.all(np.linalg.eigvalsh(P) > 0)


def test_no_equilibrium_is_refused_with_a_location(write_model, capsys):
    path = write_model("""
        model: Runaway
        states:
          x: {start: 0}
        equations:
          - der(x) = x^2 + 1
        """)
    assert main(["analyze", str(path)]) == 2
    err = capsys.readouterr().err
    assert f"{path}:3:3: error: no equilibrium found near the start values" in err


def test_unknown_stability_parameter_lists_the_parameters():
    products = pipeline.run(EXAMPLES / "hydraulic" / "p_polynomial.yaml", through="structure")
    with pytest.raises(DyncoError, match="no parameter 'Q'"):
        analyse(products, AnalysisRequest(stability_parameter="Q"))
