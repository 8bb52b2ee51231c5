"""The full vehicle as a real-time model: the embedded loop of a multibody model (the
program with its Cholesky/LU solves in C), partial implicit Euler on the stiff tyre lags."""
from __future__ import annotations

import subprocess

import numpy as np
import pytest
import sympy

from dynco.compiler import simulate
from dynco.compiler.api import read_csv
from dynco.compiler.pipeline import run
from dynco.compiler.targets.embedded.build import build_embedded
from dynco.dsl.expr import symbol
from tests.conftest import EXAMPLES, MODELS, run_host
from tests.integration.test_embedded import FORBIDDEN, _compile
from tests.program_evaluation import program_rhs, stored_values

REALTIME = EXAMPLES / "vehicle" / "lane_change_realtime.yaml"


def test_explicit_euler_at_1ms_is_flagged_and_diverges(tmp_path):
    build = build_embedded(REALTIME, tmp_path, measure=False, method="euler")
    assert not build.stability.stable
    assert {m.state.name.split(".")[1][:2] for m in build.stability.unstable_steps} <= {"Fx", "Fy"}
    with np.errstate(invalid="ignore"):
        final = run_host(build).y[-1]
    assert not abs(final) < 1e3  # nan or far off the road


def test_partial_implicit_euler_at_1ms_follows_the_cvode_lane_change(tmp_path):
    build = build_embedded(REALTIME, tmp_path, measure=False)
    assert build.options.method == "linearly-implicit-euler" and build.options.dt == 1e-3
    assert build.stability.stable
    loop = run_host(build)
    reference = simulate(REALTIME)
    # First order at h = 1 ms: the measured deviation is 3.8 mm in y and 3e-4 rad/s in
    # yaw rate and halves with h (0.5 ms: 1.9 mm), so it is the method's O(h) error; the
    # bounds leave a factor of about 2.5 over it.
    for name, bound in (("y", 1e-2), ("yaw_rate", 1e-3), ("roll", 4e-4)):
        assert deviation(loop, reference, name) < bound, name
    assert 3.0 < loop.y[-1] < 4.5
    half_step = run_host(build_embedded(REALTIME, tmp_path / "half", measure=False, dt=5e-4))
    for name in ("y", "yaw_rate"):
        ratio = deviation(loop, reference, name) / deviation(half_step, reference, name)
        assert ratio == pytest.approx(2, abs=0.05), name  # measured: 2.001


def deviation(loop, reference, name: str) -> float:
    return np.abs(loop[name] - np.interp(loop.time, reference.time, reference[name])).max()


@pytest.mark.parametrize("method", ["rk4", "implicit-euler"])
def test_multibody_loop_in_float_compiles_clean_without_heap_stdio_or_double_math(
        tmp_path, method):
    build = build_embedded(MODELS / "vehicle" / "half_car.yaml", tmp_path, measure=False,
                           method=method, dt=1e-3, real="float")
    symbols = _compile("cc", [], build.out_dir)
    assert not [s for s in symbols if FORBIDDEN.match(s)], symbols
    assert not {"sqrt", "cos", "fabs", "fmax"} & set(symbols), symbols
    assert "dy_dense_cholesky_solve(" in (build.out_dir / "half_car.c").read_text()


def test_partial_implicit_euler_step_is_the_recursion_on_the_lag_block(tmp_path):
    """Each step is x + h f(x) with (I - h J_II) dx_I = h f_I on the tyre lags. The loop
    forms J_II analytically along the program's assignments (the lag rows reach no solve);
    here J_II comes from forward differences of the program evaluated independently
    (tests/program_evaluation.py). One program evaluation per step: the Jacobian block
    costs a few dozen operations, the outputs read states only; the state struct holds
    the 8 x 8 block, not a 36 x 36 scratch."""
    build = build_embedded(REALTIME, tmp_path, measure=True)
    steps = 60
    subprocess.run([str(build.host), "--steps", str(steps), "--output", str(tmp_path / "r.csv")],
                   check=True)
    loop = read_csv(tmp_path / "r.csv")
    derived = run(REALTIME).derived
    f = program_rhs(derived)
    values = {symbol(p.name): p.value for p in derived.parameters}
    for _ in derived.parameters:  # dependent parameters, to numbers
        values = {k: sympy.sympify(v).xreplace(values) for k, v in values.items()}
    stored = stored_values(derived.layout, values | {
        symbol(s.name): 0 for s in derived.states})
    names = [s.name for s in derived.states]
    x = np.array([loop[name][0] for name in names])  # the loop's start
    lags = sorted(names.index(name) for name in build.options.implicit)
    h, epsilon = build.options.dt, 1.4901161193847656e-08
    for _ in range(steps):
        f0 = f(0.0, x, stored)
        perturbed = x.copy()
        increments = epsilon * (np.abs(x[lags]) + 1.0)
        perturbed[lags] += increments  # the lags share no row: one group
        block = np.diag((f(0.0, perturbed, stored) - f0)[lags] / increments)
        delta = h * f0
        delta[lags] = np.linalg.solve(np.eye(len(lags)) - h * block, h * f0[lags])
        x = x + delta
    final = np.array([loop[name][-1] for name in names])
    np.testing.assert_allclose(final, x, rtol=1e-7, atol=1e-9)
    functions = {fn["name"]: fn for fn in build.cost["functions"]}
    assert functions["outputs"]["operations"] == {}
    assert functions["rhs"]["calls_per_step"] == 1
    assert sum(functions["jacobian"]["operations"].values()) < 100
    assert build.cost["state_bytes"] < 2000


@pytest.mark.parametrize("real", ["float", "double"])
def test_realtime_loop_with_analytic_lag_block_compiles_clean_without_heap_or_stdio(
        tmp_path, real):
    build = build_embedded(REALTIME, tmp_path, measure=False, real=real)
    symbols = _compile("cc", [], build.out_dir)
    assert not [s for s in symbols if FORBIDDEN.match(s)], symbols
    source = (build.out_dir / "lane_change_real_time.c").read_text()
    assert "dy_fd_jacobian(" not in source
