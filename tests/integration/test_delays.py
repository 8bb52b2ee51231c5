"""Transport delays in generated C: x' = -x(t - T) with the history x = 1 before the
start, in CVODE (BDF and ARKODE's explicit method) and the embedded loop, against the
method of steps in scipy written here (solve_ivp over [0, T], [T, 2T], ..., each interval
reading the previous one's dense output) and its closed form on [0, 3]."""
from __future__ import annotations

import subprocess

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from dynco.compiler import simulate
from dynco.compiler.api import read_csv
from dynco.compiler.targets.embedded.build import build_embedded
from dynco.dsl.source import DyncoError

MODEL = """
model: Delayed
parameters:
  T: {value: 1, unit: s}
states:
  x: {start: 1}
outputs:
  late: {expr: "delay(2*x, T/2, 2)"}
equations:
  - der(x) = -delay(x, T)
experiment: {stop_time: 3, output_interval: 0.01, rtol: 1e-10, atol: 1e-12}
"""


def method_of_steps(delay: float, stop: float):
    """x(t) on [0, stop] as a function: interval k solved with x(t - delay) read from
    interval k - 1 (the constant history 1 before the start)."""
    pieces = []

    def x(t):
        t = np.asarray(t, dtype=float)
        out = np.ones_like(t)
        for start, solution in pieces:
            inside = t >= start
            out = np.where(inside, solution(np.clip(t, start, start + delay))[0], out)
        return out

    start, x0 = 0.0, 1.0
    while start < stop:
        solution = solve_ivp(lambda t, _: [-float(x(t - delay))], (start, start + delay),
                             [x0], dense_output=True, rtol=1e-12, atol=1e-14).sol
        pieces.append((start, solution))
        start, x0 = start + delay, float(solution(start + delay)[0])
    return x


def closed_form(t: np.ndarray) -> np.ndarray:
    """The method of steps by hand for T = 1: 1 - t, + (t-1)^2/2, - (t-2)^3/6."""
    return (1 - t + np.where(t > 1, (t - 1) ** 2 / 2, 0)
            - np.where(t > 2, (t - 2) ** 3 / 6, 0))


@pytest.fixture
def delayed(write_model):
    return write_model(MODEL)


def test_scipys_method_of_steps_is_the_closed_form():
    t = np.linspace(0, 3, 301)
    np.testing.assert_allclose(method_of_steps(1.0, 3.0)(t), closed_form(t), atol=1e-10)


@pytest.mark.parametrize("solver", ["bdf", "erk"])
def test_cvode_and_arkode_follow_the_method_of_steps(delayed, solver):
    run = simulate(delayed, solver=solver)
    x = method_of_steps(1.0, 3.0)
    np.testing.assert_allclose(run["x"], x(run.time), atol=1e-8)
    np.testing.assert_allclose(run["late"], 2 * x(run.time - 0.5), atol=1e-8)


def test_a_delay_set_at_run_time_moves_the_history(delayed):
    run = simulate(delayed, params={"T": 0.7})
    np.testing.assert_allclose(run["x"], method_of_steps(0.7, 3.0)(run.time), atol=1e-8)


def test_a_delay_beyond_its_maximum_at_run_time_is_refused(delayed):
    with pytest.raises(DyncoError, match=r"delay\(2\*x, T/2, 2\): the delay time is 2.5 s"):
        simulate(delayed, params={"T": 5})


@pytest.mark.parametrize("real,atol", [("double", 1e-7), ("float", 5e-6)])
def test_the_embedded_loop_follows_the_method_of_steps(delayed, tmp_path, real, atol):
    build = build_embedded(delayed, tmp_path / real, measure=False, real=real, method="rk4",
                           dt=0.01)
    subprocess.run([str(build.host), "--steps", "300", "--output", str(tmp_path / "loop.csv")],
                   check=True)
    loop = read_csv(tmp_path / "loop.csv")
    x = method_of_steps(1.0, 3.0)
    np.testing.assert_allclose(loop["x"], x(loop.time), atol=atol)
    np.testing.assert_allclose(loop["late"], 2 * x(loop.time - 0.5), atol=atol)
