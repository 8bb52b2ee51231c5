"""The ODE executable's methods: ARKODE's explicit Runge-Kutta (`--erk`, `solver: erk`)
against closed forms and a published orbit, events on it, and `auto`'s choice of
method at the start and its switch to BDF when the run turns stiff."""
from __future__ import annotations

import re
import subprocess

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from dynco.compiler import build_model
from dynco.compiler.api import read_csv
from tests.conftest import EXAMPLES
from tests.integration.test_runtime import solver_counters

OSCILLATOR = """
model: Oscillator
parameters:
  w: {value: 3}
states:
  x: {start: 1}
  v: {start: 0}
equations:
  - der(x) = v
  - der(v) = -w^2*x
experiment: {stop_time: 10, rtol: 1e-11, atol: 1e-13, output_interval: 0.5, solver: erk}
"""

VAN_DER_POL = """
model: VanDerPol
parameters:
  mu: {value: 1000}
states:
  x: {start: 2}
  y: {start: 0}
equations:
  - der(x) = y
  - der(y) = mu*(1 - x^2)*y - x
experiment: {stop_time: 3000, rtol: 1e-6, atol: 1e-8, output_interval: 10, solver: auto}
"""

ARENSTORF_PERIOD = 17.0652165601579625588917206249
ARENSTORF_START = (0.994, 0.0, 0.0, -2.00158510637908252240537862224)


def run(exe, tmp_path, *args):
    out = tmp_path / "r.csv"
    done = subprocess.run([str(exe), "--stats", "--output", str(out), *args],
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    return read_csv(out), done.stderr


def counters(stderr: str) -> dict[str, float]:
    """The last `--stats` line (after a switch, the BDF's)."""
    lines = [line for line in stderr.splitlines() if line.startswith("dynco: steps")]
    return solver_counters(lines[-1])


def test_erk_follows_the_closed_form(write_model, tmp_path):
    res, stderr = run(build_model(write_model(OSCILLATOR)), tmp_path)
    np.testing.assert_allclose(res.x, np.cos(3 * res.time), atol=1e-9)
    np.testing.assert_allclose(res.v, -3 * np.sin(3 * res.time), atol=3e-9)
    stats = counters(stderr)
    assert stats["last order"] in (5, 8) and stats["jacobian evals"] == 0, stats


def test_erk_order_flag_picks_the_table(write_model, tmp_path):
    exe = build_model(write_model(OSCILLATOR))
    low = counters(run(exe, tmp_path, "--erk-order", "3")[1])
    high = counters(run(exe, tmp_path, "--erk-order", "8")[1])
    assert low["last order"] == 3 and high["last order"] == 8, (low, high)
    assert low["steps"] > 10 * high["steps"], (low, high)


PULSE = """
model: Pulse
parameters:
  t0: {value: 1.9}
states:
  x: {start: 0}
  y: {start: 1}
equations:
  - der(x) = if_else(time > t0 and time <= t0 + 0.1, 10, 0)
  - der(y) = -y
experiment: {stop_time: 4, rtol: 1e-11, atol: 1e-12, output_interval: 0.01, solver: erk}
"""


def test_erk_integrates_a_pulse_input_without_an_event(write_model, tmp_path):
    """A pulse of 10 for 0.1 s: x ends at 1. The default table's error estimate must see
    the jump in t (Fehlberg 7(8)'s, from stages at the step's ends only, does not: 0.96
    and no rejected step)."""
    res, _ = run(build_model(write_model(PULSE)), tmp_path)
    assert res.x[-1] == pytest.approx(1.0, abs=1e-8)
    np.testing.assert_allclose(res.y, np.exp(-res.time), rtol=1e-8)


def test_erk_returns_on_the_arenstorf_orbit(tmp_path):
    """The published closed orbit: back at the start after one period, at rtol 1e-12
    more than a digit closer than CVODE Adams."""
    exe = build_model(EXAMPLES / "testset" / "arenstorf.yaml")
    errors = {}
    for method in ("--erk", "--adams"):
        res, _ = run(exe, tmp_path, method)
        assert res.time[-1] == pytest.approx(ARENSTORF_PERIOD, rel=1e-15)
        errors[method] = max(abs(res[name][-1] - start)
                             for name, start in zip("xyuv", ARENSTORF_START))
    assert errors["--erk"] < 1e-7 and errors["--erk"] < errors["--adams"] / 10, errors


def test_events_on_erk_at_the_impact_times(tmp_path):
    """The bouncing ball's impacts: t1 = sqrt(2 h0 / g), then each flight 2 e^k v1 / g."""
    exe = build_model(EXAMPLES / "events" / "bouncing_ball.yaml")
    res, _ = run(exe, tmp_path, "--erk")
    g, e, h0 = 9.81, 0.8, 1.0
    v1 = np.sqrt(2 * g * h0)
    expected = np.sqrt(2 * h0 / g) + np.concatenate(
        [[0.0], np.cumsum([2 * e ** k * v1 / g for k in range(1, 4)])])
    bounces = np.asarray(res.bounces)
    impacts = np.asarray(res.time)[1:][np.diff(bounces) != 0][:4]
    np.testing.assert_allclose(impacts, expected, atol=1e-9)


def test_auto_picks_erk_when_non_stiff_at_a_tight_tolerance(write_model, tmp_path):
    path = write_model(OSCILLATOR.replace("solver: erk", "solver: auto"))
    _, stderr = run(build_model(path), tmp_path)
    assert "dynco: auto: ARKODE ERK" in stderr, stderr
    _, loose = run(build_model(path), tmp_path, "--rtol", "1e-5")
    assert "dynco: auto: CVODE Adams" in loose, loose


def test_auto_picks_bdf_on_a_stiff_model_and_matches_radau(write_model, tmp_path):
    res, stderr = run(build_model(write_model(VAN_DER_POL)), tmp_path)
    assert "dynco: auto: CVODE BDF" in stderr and "stability-limited" not in stderr, stderr
    mu = 1000.0
    ref = solve_ivp(lambda t, z: [z[1], mu * (1 - z[0] ** 2) * z[1] - z[0]], (0, 3000),
                    [2.0, 0.0], method="Radau", rtol=1e-9, atol=1e-11, t_eval=res.time)
    np.testing.assert_allclose(res.x, ref.y[0], atol=2e-3)


MILDLY_STIFF = """
model: MildlyStiff
states:
  x: {start: 1}
  y: {start: 1}
equations:
  - der(x) = -1000*(x - y)
  - der(y) = -y
experiment: {stop_time: 10, rtol: 1e-6, atol: 1e-10, output_interval: 0.1, solver: auto}
"""


def test_auto_picks_bdf_at_the_start_where_stability_would_hold_the_steps(write_model,
                                                                          tmp_path):
    """A fast mode (1000/s) that is not excited, over a run of 10^4 of its time constants:
    the non-stiff method's accurate step (y changes at rate 1) is 100 times its stability
    limit, so auto starts on BDF instead of finding that out after its first steps. The
    result is the closed form."""
    res, stderr = run(build_model(write_model(MILDLY_STIFF)), tmp_path)
    assert "dynco: auto: CVODE BDF" in stderr and "stability-limited" not in stderr, stderr
    t = np.asarray(res.time)
    x = 1000 / 999 * np.exp(-t) - np.exp(-1000 * t) / 999
    np.testing.assert_allclose(res.y, np.exp(-t), rtol=1e-4, atol=1e-9)
    np.testing.assert_allclose(res.x, x, rtol=1e-4, atol=1e-9)


def rober(t, y):
    return [-0.04 * y[0] + 1e4 * y[1] * y[2],
            0.04 * y[0] - 1e4 * y[1] * y[2] - 3e7 * y[1] ** 2, 3e7 * y[1] ** 2]


@pytest.mark.parametrize("rtol, first", [("1e-11", "ARKODE ERK"), ("1e-6", "CVODE Adams")])
def test_auto_switches_to_bdf_when_the_model_turns_stiff(tmp_path, rtol, first):
    """ROBER is not stiff at t = 0 (y2 = y3 = 0): auto starts non-stiff, and moves to BDF
    once the reactions' fast rate (about 2000/s) holds its steps; BDF's Newton steps after
    the switch (jacobian evals) show it. The result is scipy Radau's."""
    res, stderr = run(build_model(EXAMPLES / "testset" / "rober.yaml"), tmp_path, "--rtol", rtol)
    assert f"dynco: auto: {first}" in stderr, stderr
    switch = re.search(r"auto: (.+) is stability-limited at t = ([\d.e+-]+)", stderr)
    assert switch and switch.group(1) == first and float(switch.group(2)) < 5, stderr
    assert counters(stderr)["jacobian evals"] > 0
    ref = solve_ivp(rober, (0, 100), [1.0, 0.0, 0.0], method="Radau", rtol=1e-10,
                    atol=1e-14, t_eval=res.time)
    np.testing.assert_allclose(res.y1, ref.y[0], rtol=float(rtol) * 1e3)
    np.testing.assert_allclose(res.y3, ref.y[2], rtol=float(rtol) * 1e3, atol=1e-9)


@pytest.mark.parametrize("in_process", [True, False], ids=["library", "executable"])
def test_solver_argument_overrides_the_experiment(write_model, tmp_path, in_process):
    """The stiff Van der Pol model written for Adams: solver="adams" is its own run to the
    bit, solver="bdf" another method's, which matches Radau."""
    from dynco.compiler.api import simulate
    path = write_model(VAN_DER_POL.replace("solver: auto", "solver: adams"))
    output = None if in_process else tmp_path / "r.csv"
    adams = simulate(path, output=output, stop_time=300)
    assert np.array_equal(simulate(path, output=output, stop_time=300, solver="adams").x,
                          adams.x)
    res = simulate(path, output=output, stop_time=300, solver="bdf")
    assert not np.array_equal(res.x, adams.x)
    mu = 1000.0
    ref = solve_ivp(lambda t, z: [z[1], mu * (1 - z[0] ** 2) * z[1] - z[0]], (0, 300),
                    [2.0, 0.0], method="Radau", rtol=1e-9, atol=1e-11, t_eval=res.time)
    np.testing.assert_allclose(res.x, ref.y[0], atol=2e-3)


def test_solver_flag_of_simulate_and_a_bad_name(write_model, tmp_path, capsys):
    from dynco.compiler.api import simulate
    from dynco.compiler.cli import main
    from dynco.dsl.source import DyncoError
    path = write_model(VAN_DER_POL.replace("solver: auto", "solver: adams"))
    out = tmp_path / "v.csv"
    assert main(["simulate", str(path), "--stop-time", "300", "--solver", "bdf",
                 "--output", str(out)]) == 0
    assert read_csv(out).time[-1] == pytest.approx(300)
    for output in (None, tmp_path / "r.csv"):
        with pytest.raises(DyncoError, match="--solver must be bdf, adams, erk or auto"):
            simulate(path, output=output, solver="radau")
