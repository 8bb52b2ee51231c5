"""The embedded target: generated fixed-step loops, their accuracy, cost and stability."""
from __future__ import annotations

import math
import re
import shutil
import subprocess

import numpy as np
import pytest

from dynco.compiler import build
from dynco.compiler.api import read_csv
from dynco.compiler.cli import main
from dynco.compiler.targets.embedded.build import build_embedded
from dynco.dsl.source import DyncoError

FORCED_AND_OSCILLATOR = """
model: Known
doc: x' = -x + sin t, x(0) = 1; and q'' = -w^2 q, q(0) = 1, p = q'
parameters:
  r: {value: 1, unit: 1/s}
  w: {value: 2, unit: 1/s}
states:
  x: {start: 1}
  q: {start: 1}
  p: {start: 0, unit: 1/s}
outputs:
  xo: x
equations:
  - der(x) = r*(-x + sin(r*time))
  - der(q) = p
  - der(p) = -w^2*q
experiment: {stop_time: 2}
"""


def exact_known(t: float) -> dict[str, float]:
    return {"x": 1.5 * math.exp(-t) + (math.sin(t) - math.cos(t)) / 2,
            "q": math.cos(2 * t), "p": -2 * math.sin(2 * t)}


def run_host(build, *args: str):
    csv = build.out_dir / "run.csv"
    subprocess.run([str(build.host), *args, "--output", str(csv)], check=True)
    return read_csv(csv)


def final_error(path, tmp_path, method: str, dt: float, **options) -> float:
    build = build_embedded(path, tmp_path / f"{method}-{dt}", measure=False, method=method,
                           dt=dt, **options)
    result = run_host(build)
    assert result.time[-1] == pytest.approx(2.0)
    exact = exact_known(2.0)
    return max(abs(result[name][-1] - exact[name]) for name in exact)


@pytest.mark.parametrize("method, order, options", [
    ("euler", 1, {}),
    ("rk4", 4, {}),
    ("implicit-euler", 1, {}),
    ("linearly-implicit-euler", 1, {}),
    ("linearly-implicit-euler", 1, {"implicit": ["x", "p"]}),
])
def test_order_of_accuracy(write_model, tmp_path, method, order, options):
    path = write_model(FORCED_AND_OSCILLATOR)
    coarse = final_error(path, tmp_path, method, 0.02, **options)
    fine = final_error(path, tmp_path, method, 0.01, **options)
    assert math.log2(coarse / fine) == pytest.approx(order, abs=0.15)


STIFF_LINEAR = """
model: StiffLinear
states:
  a: {start: 1}
  b: {start: -0.5}
  c: {start: 0.25}
equations:
  - der(a) = -50*a + 2*b
  - der(b) = 3*a - b + c
  - der(c) = b - 0.2*c
"""
STIFF_A = np.array([[-50.0, 2, 0], [3, -1, 1], [0, 1, -0.2]])


def linearly_implicit_recursion(x0, h: float, steps: int, implicit: list[int]) -> np.ndarray:
    """x(k+1) = x(k) + h f, with (I - h A_II) solved on the implicit rows I: the cross
    terms A_IE dropped; all rows implicit, this is (I - h A)^-1 x(k)."""
    rows, x = [np.array(x0, float)], np.array(x0, float)
    block = np.ix_(implicit, implicit)
    for _ in range(steps):
        delta = h * STIFF_A @ x
        delta[implicit] = np.linalg.solve(np.eye(len(implicit)) - h * STIFF_A[block],
                                          delta[implicit])
        x = x + delta
        rows.append(x)
    return np.array(rows)


@pytest.mark.parametrize("method, implicit", [
    ("implicit-euler", None),
    ("linearly-implicit-euler", None),
    ("linearly-implicit-euler", ["a"]),
])
def test_implicit_steps_are_the_exact_recursion(write_model, tmp_path, method, implicit):
    """h = 0.05: explicit Euler on the -50 row would be |1 - 2.5| > 1 per step."""
    options = {"implicit": implicit} if implicit else {}
    build = build_embedded(write_model(STIFF_LINEAR), tmp_path / "out", measure=False,
                           method=method, dt=0.05, **options)
    result = run_host(build, "--steps", "20")
    rows = [0] if implicit else [0, 1, 2]
    expected = linearly_implicit_recursion([1, -0.5, 0.25], 0.05, 20, rows)
    np.testing.assert_allclose(result.time, 0.05 * np.arange(21), rtol=1e-12)
    computed = np.stack([result.a, result.b, result.c], axis=1)
    np.testing.assert_allclose(computed, expected, rtol=1e-12, atol=1e-14)


def test_float_build_agrees_with_double_to_single_precision(write_model, tmp_path):
    path = write_model(FORCED_AND_OSCILLATOR)
    results = [run_host(build_embedded(path, tmp_path / real, measure=False, method="rk4",
                                       dt=0.01, real=real)) for real in ("float", "double")]
    for name in ("x", "q", "p"):
        np.testing.assert_allclose(results[0][name], results[1][name], atol=2e-6)
    source = (tmp_path / "float" / "known.c").read_text()
    assert "sinf(" in source and not re.search(r"\bsin\(", source)


COUNTED = """
model: Counted
parameters: {a: 2, b: 3, c: 5}
states:
  x: {start: 1}
  y: {start: 2}
outputs:
  z: x*y
equations:
  - der(x) = a*x + sin(b*y)
  - der(y) = sqrt(x)/c - y
"""


def test_cost_report_counts_match_the_equations_and_the_c_text(write_model, tmp_path):
    build = build_embedded(write_model(COUNTED), tmp_path / "out", method="euler", dt=1e-3)
    cost = build.cost
    rhs = next(f for f in cost["functions"] if f["name"] == "rhs")
    # from the equations: a*x + sin(b*y) and sqrt(x)/c - y
    assert rhs["operations"] == {"add": 2, "mul": 2, "div": 1, "sin": 1, "sqrt": 1}
    # explicit Euler, n = 2: one rhs call, x += h*f (n mul, n add), t = tick*dt (1 mul),
    # and the output x*y
    assert cost["per_step"] == {"add": 2 + 2, "mul": 2 + 2 + 1 + 1, "div": 1, "sin": 1,
                                "sqrt": 1}
    body = re.search(r"static void rhs\(.*?\n}", (build.out_dir / "counted.c").read_text(),
                     re.S).group()
    assert len(re.findall(r"\bsin\(", body)) == 1 and len(re.findall(r"\bsqrt\(", body)) == 1
    assert cost["state_bytes"] > 0 and cost["host_ns_per_step"] > 0
    text = (build.out_dir / "counted_cost.txt").read_text()
    assert "host time per step" in text and "state struct" in text


def test_cost_report_and_work_array_follow_the_runtime_header(write_model, tmp_path,
                                                              monkeypatch):
    """The runtime's sizes and counts come from dy_costs.h as the C compiler reads it: a
    different macro there changes the report and the state struct."""
    path = write_model(COUNTED)
    stock = build_embedded(path, tmp_path / "stock", measure=False, method="rk4", dt=1e-3)
    package = tmp_path / "package"
    shutil.copytree(build.runtime_dir(), package / "runtime_c")
    header = package / "runtime_c" / "dy_costs.h"
    text = header.read_text()
    planted = text.replace("X(add, (k) * (7 * (n) + 3))", "X(add, (k) * (7 * (n) + 1003))") \
        .replace("#define DY_STEP_RK4_WORK(n) (5 * (n))", "#define DY_STEP_RK4_WORK(n) (6 * (n))")
    assert planted.count("1003") == 1 and "(6 * (n))" in planted
    header.write_text(planted)
    monkeypatch.setattr(build, "PACKAGE_ROOT", package)
    changed = build_embedded(path, tmp_path / "planted", measure=False, method="rk4", dt=1e-3)
    for key in ("method_operations", "per_step"):
        assert changed.cost[key] == stock.cost[key] | {"add": stock.cost[key]["add"] + 1000}
    assert changed.cost["functions"] == stock.cost["functions"]

    def state_bytes(result) -> int:
        done = subprocess.run([str(result.host), "--benchmark", "1"], capture_output=True,
                              text=True, check=True)
        return int(done.stdout.split("state_bytes")[1])
    assert state_bytes(changed) == state_bytes(stock) + 2 * 8  # n more doubles of work


STIFF = """
model: Stiff
parameters: {k: 1000}
states:
  fast: {start: 1}
  slow: {start: 1}
equations:
  - der(fast) = -k*fast + slow
  - der(slow) = -slow
"""


def test_stability_check_flags_explicit_euler_on_a_stiff_mode(write_model, tmp_path):
    path = write_model(STIFF)
    with pytest.raises(DyncoError) as caught:
        build_embedded(path, tmp_path / "e", measure=False, method="euler", dt=0.01, strict=True)
    error = caught.value
    assert "state fast" in error.message and error.loc.line == 4
    assert "implicit-euler" in error.hint
    # explicit Euler is stable for real lambda iff h < 2/|lambda|
    assert "dt < 0.002 s" in error.hint
    report = build_embedded(path, tmp_path / "e2", measure=False, method="euler", dt=0.01
                            ).stability
    assert report.largest_stable_dt == pytest.approx(2 / 1000, rel=1e-6)
    # RK4's real stability interval ends at -2.785293563...
    rk4 = build_embedded(path, tmp_path / "r", measure=False, method="rk4", dt=0.01).stability
    assert rk4.largest_stable_dt == pytest.approx(2.785293563 / 1000, rel=1e-6)
    implicit = build_embedded(path, tmp_path / "i", measure=False, method="implicit-euler",
                              dt=0.01, strict=True)
    assert implicit.stability.stable


def test_partitioned_stability_names_the_explicit_stiff_state(write_model, tmp_path):
    path = write_model(STIFF)
    ok = build_embedded(path, tmp_path / "a", measure=False, method="linearly-implicit-euler",
                        dt=0.01, implicit=["fast"], strict=True)
    assert ok.stability.stable
    with pytest.raises(DyncoError, match="state fast") as caught:
        build_embedded(path, tmp_path / "b", measure=False, method="linearly-implicit-euler",
                       dt=0.01, implicit=["slow"], strict=True)
    assert "add fast to `implicit:`" in caught.value.hint


def test_cli_strict_exits_2(write_model, tmp_path, capsys):
    path = write_model(STIFF)
    status = main(["build", str(path), "--target", "embedded", "--method", "euler",
                   "--dt", "1/100", "--strict", "-o", str(tmp_path / "cli")])
    assert status == 2
    assert "unstable" in capsys.readouterr().err


DRIVEN = """
model: Driven
inputs:
  u: {value: 1}
states:
  x: {start: 0}
outputs:
  rate: u
equations:
  - der(x) = u
embedded: {method: euler, dt: 0.1}
experiment: {stop_time: 1}
"""


def test_host_harness_holds_inputs_from_a_csv(write_model, tmp_path):
    build = build_embedded(write_model(DRIVEN), tmp_path / "out", measure=False)
    assert build.options.method == "euler" and build.options.dt == 0.1
    inputs = tmp_path / "u.csv"
    inputs.write_text("time,u\n0,2\n0.5,-1\n")
    result = run_host(build, "--inputs", str(inputs))
    # x' = u with u = 2 on [0, 0.5) and -1 after: Euler is exact for a held input
    expected = np.where(result.time <= 0.5, 2 * result.time, 1.0 - (result.time - 0.5))
    np.testing.assert_allclose(result.x, expected, atol=1e-12)
    held = run_host(build)
    np.testing.assert_allclose(held.x, held.time, atol=1e-12)


def test_embedded_section_errors_are_located(write_model, tmp_path):
    bad_key = write_model(DRIVEN.replace("{method: euler, dt: 0.1}", "{method: euler, step: 1}"))
    with pytest.raises(DyncoError, match="unknown key 'step'"):
        build_embedded(bad_key, tmp_path / "a", measure=False)
    bad_state = write_model(DRIVEN.replace("{method: euler, dt: 0.1}",
                                           "{method: linearly-implicit-euler, dt: 0.1, "
                                           "implicit: [y]}"), "bad_state.yaml")
    with pytest.raises(DyncoError, match="'y' in the implicit group") as caught:
        build_embedded(bad_state, tmp_path / "b", measure=False)
    assert caught.value.loc.line == 10


FORBIDDEN = re.compile(r"^(malloc|calloc|realloc|free|printf|fprintf|sprintf|snprintf|puts|"
                       r"fputs|putchar|fputc|fopen|fclose|fwrite|fread|fflush|stdout|stderr|"
                       r"scanf|sscanf|exit|abort)$")


def _compile(compiler: str, flags: list[str], folder) -> list[str]:
    obj = folder / "object.o"
    stem = next(folder.glob("*_host.c")).name.removesuffix("_host.c")
    done = subprocess.run([compiler, "-std=c99", "-O2", "-Wall", "-Wextra", "-Werror",
                           "-pedantic", *flags, "-c", str(folder / f"{stem}.c"), "-o", str(obj)],
                          capture_output=True, text=True)
    assert done.returncode == 0 and not done.stderr, done.stderr
    nm = "arm-none-eabi-nm" if compiler.startswith("arm") else "nm"
    listing = subprocess.run([nm, "-u", str(obj)], capture_output=True, text=True, check=True)
    return [line.split()[-1] for line in listing.stdout.splitlines() if line.strip()]


@pytest.mark.parametrize("method", ["rk4", "implicit-euler", "linearly-implicit-euler"])
@pytest.mark.parametrize("real", ["float", "double"])
def test_generated_code_compiles_clean_on_host_and_uses_no_heap_or_stdio(
        write_model, tmp_path, method, real):
    build = build_embedded(write_model(COUNTED), tmp_path / "out", measure=False,
                           method=method, dt=1e-3, real=real)
    symbols = _compile("cc", [], build.out_dir)
    assert not [s for s in symbols if FORBIDDEN.match(s)], symbols


@pytest.mark.parametrize("real", ["float", "double"])
def test_generated_code_cross_compiles_for_cortex_m4(write_model, tmp_path, real):
    assert shutil.which("arm-none-eabi-gcc"), \
        "arm-none-eabi-gcc is not installed: `make setup` installs gcc-arm-none-eabi"
    build = build_embedded(write_model(COUNTED), tmp_path / "out", measure=False,
                           method="linearly-implicit-euler", dt=1e-3, real=real)
    symbols = _compile("arm-none-eabi-gcc", ["-mcpu=cortex-m4", "-mthumb", "-mfloat-abi=hard",
                                             "-mfpu=fpv4-sp-d16"], build.out_dir)
    assert not [s for s in symbols if FORBIDDEN.match(s)], symbols
    soft_double = [s for s in symbols if s.startswith("__aeabi_d")]
    # the M4's FPU is single precision: float code must not fall back to double emulation
    assert bool(soft_double) == (real == "double"), symbols
    make = subprocess.run(["make", "-C", str(build.out_dir)], capture_output=True, text=True)
    assert make.returncode == 0, make.stderr


def test_a_squared_denominator_is_printed_in_parentheses(write_model, tmp_path):
    path = write_model("""
    model: InverseSquare
    parameters: {k: 8}
    states:
      x: {start: 2}
    equations:
      - der(x) = k/x^2
    """)
    build = build_embedded(path, tmp_path / "out", measure=False, method="euler", dt=0.1)
    result = run_host(build, "--steps", "1")
    assert result.x[-1] == pytest.approx(2 + 0.1 * 8 / 2**2, rel=1e-15)
