"""The generated executable: flags, CSV, run-time parameters, failures, caching."""
from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pytest

from dynco.compiler import SimulationFailed, build_model, simulate
from dynco.compiler.api import read_csv
from tests.conftest import EXAMPLES

DECAY = """
model: Decay
parameters:
  k: {value: 2.0, unit: 1/s}
  x0: {value: 3.0, unit: m}
  tau: {value: 1/k, unit: s}
states:
  x: {start: x0, unit: m}
variables:
  rate: {expr: -k*x, unit: m/s}
outputs:
  half: {expr: x/2, unit: m}
equations:
  - der(x) = rate
experiment: {stop_time: 1, rtol: 1e-10, atol: 1e-12, output_interval: 0.1}
"""

BLOW_UP = """
model: BlowUp
states:
  x: {start: 1}
  w: {start: 0}
equations:
  - der(x) = x^2
  - der(w) = -w
experiment: {stop_time: 2, output_interval: 0.01}
"""


def run(executable, *args):
    return subprocess.run([str(executable), *args], capture_output=True, text=True)


def test_csv_columns_and_values(write_model, tmp_path):
    exe = build_model(write_model(DECAY))
    done = run(exe, "--output", str(tmp_path / "r.csv"))
    assert done.returncode == 0, done.stderr
    header = (tmp_path / "r.csv").read_text().splitlines()[0]
    assert header == "time,half,x,rate"
    res = read_csv(tmp_path / "r.csv")
    assert len(res.time) == 11 and res.time[-1] == 1.0
    np.testing.assert_allclose(res.x, 3.0 * np.exp(-2.0 * res.time), rtol=1e-8)
    np.testing.assert_allclose(res.rate, -2.0 * res.x, rtol=1e-12)
    np.testing.assert_allclose(res.half, res.x / 2, rtol=1e-12)


def test_flags_override_the_experiment(write_model):
    res = simulate(write_model(DECAY), stop_time=2.5, output_interval=0.5,
                   params={"k": 0.5, "x0": 1.0})
    np.testing.assert_allclose(res.time, [0, 0.5, 1, 1.5, 2, 2.5])
    np.testing.assert_allclose(res.x, np.exp(-0.5 * res.time), rtol=1e-8)


def test_dependent_parameters_follow_an_override_in_dependency_order(write_model):
    path = write_model("""
    model: Chain
    parameters:
      c: b + 1
      b: 2*a
      a: 1
    states:
      x: {start: 0}
    equations:
      - der(x) = c
    experiment: {stop_time: 1, output_interval: 0.5}
    """)
    np.testing.assert_allclose(simulate(path).x, [0, 1.5, 3], rtol=1e-9)
    np.testing.assert_allclose(simulate(path, params={"a": 3}).x, [0, 3.5, 7], rtol=1e-9)


def test_looser_tolerance_is_less_accurate(write_model):
    path = write_model(DECAY)
    exact = 3.0 * math.exp(-2.0)
    tight = abs(simulate(path, rtol=1e-10, atol=1e-12).x[-1] - exact)
    loose = abs(simulate(path, rtol=1e-4, atol=1e-6).x[-1] - exact)
    assert tight < 1e-8 < loose


def solver_counters(stderr: str) -> dict[str, float]:
    """The `--stats` line: 'dynco: steps 12, rhs evals 30, ...' as {'steps': 12, ...}."""
    line = next(line for line in stderr.splitlines() if line.startswith("dynco: steps"))
    pairs = (item.rsplit(" ", 1) for item in line.removeprefix("dynco: ").split(", "))
    return {name: float(value) for name, value in pairs}


def test_adams_solver(write_model):
    exe = build_model(write_model(DECAY))
    done = run(exe, "--adams", "--stats", "--rtol", "1e-10", "--atol", "1e-12")
    assert done.returncode == 0
    last = done.stdout.strip().splitlines()[-1].split(",")
    assert float(last[2]) == pytest.approx(3.0 * math.exp(-2.0), rel=1e-8)
    # Adams runs with fixed-point iteration, BDF with Newton on the dense Jacobian
    adams = solver_counters(done.stderr)
    bdf = solver_counters(run(exe, "--bdf", "--stats", "--rtol", "1e-10", "--atol", "1e-12").stderr)
    assert adams["linear setups"] == adams["jacobian evals"] == 0, adams
    assert bdf["linear setups"] > 0 and bdf["jacobian evals"] > 0, bdf


@pytest.mark.parametrize("args,message", [
    (["--param", "nope=1"], "unknown parameter 'nope'"),
    (["--param", "tau=1"], "tau"),
    (["--param", "k"], "NAME=VALUE"),
    (["--stop-time", "abc"], "--stop-time"),
    (["--rtol", "-1"], "--rtol"),
    (["--output-interval", "0"], "--output-interval"),
    (["--bogus"], "--bogus"),
])
def test_bad_flags_exit_2(write_model, args, message):
    done = run(build_model(write_model(DECAY)), *args)
    assert done.returncode == 2
    assert message in done.stderr


def test_solver_failure_keeps_rows_and_names_time_and_state(write_model, tmp_path):
    csv = tmp_path / "r.csv"
    with pytest.raises(SimulationFailed) as info:
        simulate(write_model(BLOW_UP), output=csv)
    message = str(info.value)
    assert "failed at t = 0.99" in message and "'x'" in message
    rows = csv.read_text().splitlines()
    assert rows[0] == "time,x,w"
    assert len(rows) == 1 + 100  # t = 0 ... 0.99: x = 1/(1 - t) blows up at t = 1
    t, x, _ = map(float, rows[-1].split(","))
    # errors grow like 1/(1 - t)^2 towards the singularity, so only 1 % is owed here
    assert t == pytest.approx(0.99) and x == pytest.approx(1 / (1 - t), rel=1e-2)
    assert info.value.partial is not None and len(info.value.partial.time) == 100


def test_rebuild_of_unchanged_model_skips_derivation_and_compiler(write_model):
    path = write_model(DECAY)
    first = build_model(path)
    code = ("import sys; from dynco.compiler.api import build_model; "
            f"build_model({str(path)!r}); print('sympy' in sys.modules)")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "False"
    assert build_model(path) == first


def test_changed_component_file_invalidates_the_cache(write_model):
    write_model("model: Gain\nparameters:\n  g: 2\ninputs:\n  u: {}\noutputs:\n  y: g*u\n",
                "gain.yaml")
    top = write_model("model: Top\ncomponents:\n  amp: {model: gain.yaml}\nstates:\n  x: {}\n"
                      "connect:\n  - x -> amp.u\nequations:\n  - der(x) = 1 + 0*amp.y\n"
                      "outputs:\n  y: amp.y\nexperiment: {stop_time: 1, output_interval: 1}\n")
    assert simulate(top).y[-1] == pytest.approx(2.0)
    write_model("model: Gain\nparameters:\n  g: 5\ninputs:\n  u: {}\noutputs:\n  y: g*u\n",
                "gain.yaml")
    assert simulate(top).y[-1] == pytest.approx(5.0)


@pytest.mark.parametrize("example", sorted((EXAMPLES / "hydraulic").glob("*.yaml")),
                         ids=lambda p: p.stem)
def test_generated_c_is_warning_free_with_werror(example, tmp_path):
    from dynco.compiler.build import find_sundials
    from dynco.compiler.pipeline import run
    from dynco.compiler.targets.simulation import generate
    code = run(example, target=generate).code
    for name, text in code.files.items():
        (tmp_path / name).write_text(text)
    source = tmp_path / f"{code.stem}_model.c"
    from dynco.compiler.build import runtime_dir
    done = subprocess.run(["cc", "-std=c99", "-Wall", "-Wextra", "-pedantic", "-Werror", "-c",
                           f"-I{runtime_dir()}", f"-I{find_sundials().include}",
                           str(source), "-o", str(tmp_path / "model.o")],
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr


def test_outputs_only_writes_just_the_outputs(write_model):
    path = write_model(DECAY)
    full = simulate(path)
    short = simulate(path, outputs_only=True)
    assert short.names == ["half"]
    np.testing.assert_array_equal(short.half, full.half)
    np.testing.assert_allclose(short.half, 1.5 * np.exp(-2.0 * short.time), rtol=1e-8)
