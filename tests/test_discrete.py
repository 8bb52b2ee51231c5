"""Discrete (sampled) blocks: exact sample instants, zero-order hold, multirate, errors."""
from __future__ import annotations

import math
import subprocess

import numpy as np
import pytest

from dynco.compiler import build_model, simulate
from dynco.compiler.api import read_csv
from dynco.compiler.targets.embedded.build import build_embedded
from dynco.dsl.source import DyncoError

COUNTER = """
model: Counter
states:
  x: {start: 0}
discrete:
  clk:
    period: 0.1
    states:
      n: {start: 0}
    update:
      n: n + 1
equations:
  - der(x) = -x
experiment: {stop_time: 1, output_interval: 0.025}
"""


def _ticks(time: np.ndarray, period: float) -> np.ndarray:
    """Samples done by each time: k*period for k >= 1, rows at a sample after it."""
    return np.floor(time / period + 1e-9)


def test_sample_instants_are_exact(write_model):
    res = simulate(write_model(COUNTER))
    assert len(res.time) == 41
    np.testing.assert_array_equal(res.n, _ticks(res.time, 0.1))
    # rows just before and just after a sample straddle it
    row = int(np.argmin(abs(res.time - 0.3)))
    assert (res.n[row - 1], res.n[row], res.n[row + 1]) == (2, 3, 3)


def test_counter_without_continuous_states(write_model):
    text = COUNTER.replace("states:\n  x: {start: 0}\n", "").replace(
        "equations:\n  - der(x) = -x\n", "")
    res = simulate(write_model(text), output_interval=0.05)
    np.testing.assert_array_equal(res.n, _ticks(res.time, 0.1))
    assert list(res.columns) == ["n"]


HOLD = """
model: Hold
parameters:
  c: {value: 1, unit: m/s^2}
states:
  x: {start: 0, unit: m}
discrete:
  zoh:
    rate: 10
    states:
      u: {start: 0.5, unit: m/s}
    update:
      u: c*time
equations:
  - der(x) = u
experiment: {stop_time: 1, output_interval: 0.01, rtol: 1e-10, atol: 1e-12}
"""


def test_hold_gives_piecewise_linear_integral(write_model):
    res = simulate(write_model(HOLD))
    period = 0.1

    def closed_form(t: float) -> float:
        k = math.floor(t / period + 1e-9)
        held = [0.5] + [j * period for j in range(1, k + 1)]   # value on [j T, (j+1) T)
        done = sum(period * v for v in held[:k])
        return done + (t - k * period) * held[k]

    expected = np.array([closed_form(t) for t in res.time])
    np.testing.assert_allclose(res.x, expected, rtol=0, atol=1e-9)
    np.testing.assert_allclose(res.u, [0.5 if t < period - 1e-9 else
                                       period * math.floor(t / period + 1e-9)
                                       for t in res.time], atol=1e-12)


MULTIRATE = """
model: Multirate
states:
  x: {start: 1}
discrete:
  fast:
    period: 0.01
    states:
      a: {start: 0}
      fa: {start: 0}
    update:
      a: a + 1
      fa: b
  slow:
    rate: 1/0.03
    states:
      b: {start: 0}
      sb: {start: 0}
    update:
      b: b + 1
      sb: a
equations:
  - der(x) = -a*x/100
experiment: {stop_time: 0.3, output_interval: 0.005}
"""


def test_multirate(write_model):
    res = simulate(write_model(MULTIRATE))
    a, b = _ticks(res.time, 0.01), _ticks(res.time, 0.03)
    np.testing.assert_array_equal(res.a, a)
    np.testing.assert_array_equal(res.b, b)
    # simultaneous update: at a common instant each reads the other's old value
    assert res.sb[-1] == 29          # a just before t = 0.3
    assert res.fa[-1] == 9           # b just before t = 0.3
    assert res.x[-1] < 1.0


PLANT = """
model: SampledP
parameters:
  tau: {value: 0.2, unit: s}
  K: {value: 2.0}
  Kp: {value: 1.5}
  r: {value: 1.0}
states:
  x: {start: 0}
discrete:
  ctrl:
    period: 0.05
    states:
      u: {start: 0}
    update:
      u: Kp*(r - x)
equations:
  - tau*der(x) = -x + K*u
experiment: {stop_time: 2, output_interval: 0.05, rtol: 1e-11, atol: 1e-13}
"""


def sampled_p_loop(n: int) -> tuple[list[float], list[float]]:
    """x(k+1) = a x(k) + (1 - a) K u(k), u(k) = Kp (r - x(k)): the exact sampled-data loop."""
    T, tau, K, Kp, r = 0.05, 0.2, 2.0, 1.5, 1.0
    a = math.exp(-T / tau)
    x, u = [0.0], [0.0]
    for _ in range(1, n):
        x.append(a * x[-1] + (1 - a) * K * u[-1])
        u.append(Kp * (r - x[-1]))
    return x, u


def test_discrete_p_controller_matches_sampled_recursion(write_model):
    res = simulate(write_model(PLANT))
    x, u = sampled_p_loop(len(res.time))
    np.testing.assert_allclose(res.x, x, rtol=1e-8, atol=1e-10)
    np.testing.assert_allclose(res.u, u, rtol=1e-8, atol=1e-10)


def test_discrete_start_from_parameter_and_param_flag(write_model, tmp_path):
    text = PLANT.replace("u: {start: 0}", "u: {start: r}")
    exe = build_model(write_model(text))
    out = tmp_path / "r.csv"
    done = subprocess.run([str(exe), "--param", "r=2", "--output", str(out),
                           "--stop-time", "0.1"], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    rows = out.read_text().splitlines()
    assert rows[0] == "time,x,u"
    assert rows[1].split(",")[2] == "2"


BAD_RATES = COUNTER.replace("""equations:""", """  other:
    period: 0.25
    states:
      m: 0
    update:
      m: m + 1
equations:""")

CASES = [
    ("non-integer multiple", BAD_RATES, 12, "not an integer multiple"),
    ("unknown name", COUNTER.replace("n: n + 1", "n: nn + 1"), 10, "unknown name 'nn'"),
    ("undeclared state", COUNTER.replace("n: n + 1", "n: n + 1\n      q: 1"), 11,
     "update for 'q'"),
    ("no update", COUNTER.replace("      n: {start: 0}\n", "      n: {start: 0}\n      w: 1\n"),
     9, "has no update"),
    ("clash", COUNTER.replace("n: {start: 0}", "x: {start: 0}").replace("n: n + 1", "x: x+1"), 8,
     "duplicate name 'x'"),
    ("period and rate", COUNTER.replace("period: 0.1", "period: 0.1\n    rate: 10"), 5,
     "exactly one of"),
    ("der in update", COUNTER.replace("n: n + 1", "n: der(x)"), 10, "der(x) may appear only"),
]


@pytest.mark.parametrize("case,text,line,fragment", CASES, ids=[c[0] for c in CASES])
def test_bad_input_is_located(write_model, case, text, line, fragment):
    path = write_model(text)
    with pytest.raises(DyncoError) as info:
        build_model(path)
    assert info.value.loc.file == str(path)
    assert info.value.loc.line == line, info.value.render()
    assert fragment in info.value.message


def test_embedded_target_updates_every_n_steps(write_model, tmp_path):
    text = PLANT.replace("equations:", "outputs:\n  y: x\n  uo: u\nequations:")
    build = build_embedded(write_model(text), tmp_path / "emb", measure=False,
                           method="rk4", dt=1e-3)
    csv = tmp_path / "run.csv"
    subprocess.run([str(build.host), "--output", str(csv)], check=True)
    res = read_csv(csv)
    T = 0.05
    xs, us = sampled_p_loop(40)
    expected = {k: (xs[k], us[k]) for k in range(1, 40)}
    for k, (xk, uk) in expected.items():
        row = int(np.argmin(abs(res.time - k * T)))
        assert res.time[row] == pytest.approx(k * T)
        assert res.y[row] == pytest.approx(xk, rel=1e-9, abs=1e-10)
        assert res.uo[row] == pytest.approx(uk, rel=1e-9, abs=1e-10)
        assert res.uo[row - 1] == pytest.approx(expected.get(k - 1, (0.0, 0.0))[1], abs=1e-10)


def test_embedded_target_needs_period_multiple_of_dt(write_model, tmp_path):
    path = write_model(COUNTER)
    with pytest.raises(DyncoError) as info:
        build_embedded(path, tmp_path / "emb", measure=False, dt=0.03)
    assert "not an integer multiple of the step" in info.value.message
    assert info.value.loc.line == 5


CONTROLLER = """
model: SampledGain
parameters:
  Kp: {value: 1.5}
inputs:
  e: {}
discrete:
  clk:
    period: 0.05
    states:
      u: {start: 0}
    update:
      u: Kp*e
outputs:
  out: u
"""

LOOP = """
model: Loop
parameters:
  tau: {value: 0.2, unit: s}
  K: {value: 2.0}
  r: {value: 1.0}
components:
  ctrl: {model: controller.yaml}
states:
  x: {start: 0}
connect:
  - err -> ctrl.e
variables:
  err: {expr: r - x}
equations:
  - tau*der(x) = -x + K*ctrl.out
experiment: {stop_time: 1, output_interval: 0.05, rtol: 1e-11, atol: 1e-13}
"""


def test_discrete_block_in_a_component(write_model):
    write_model(CONTROLLER, "controller.yaml")
    res = simulate(write_model(LOOP))
    assert "ctrl.u" in res.columns
    x, u = sampled_p_loop(len(res.time))
    np.testing.assert_allclose(res.x, x, rtol=1e-8, atol=1e-10)
    np.testing.assert_allclose(res["ctrl.u"], u, rtol=1e-8, atol=1e-10)
