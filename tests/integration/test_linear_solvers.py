"""The Newton iteration's linear solvers (runtime_c/dy_sundials.c): dense, band and sparse
KLU give the trajectory scipy computes from the same equations, on CVODE and on IDA;
`auto` picks by size and bandwidth; KLU missing and a dense matrix too large are refused
with a hint before anything is allocated."""
from __future__ import annotations

import dataclasses
import resource
import subprocess

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from dynco.compiler.api import build_model, read_csv, simulate
from dynco.compiler.build import C_FLAGS, compiler, find_sundials, runtime_library
from dynco.compiler.targets.simulation import RUNTIME_SOURCES
from tests.conftest import REPO
from tests.integration.test_runtime import solver_counters

MASSES = 60
K, K3, C = 100.0, 10.0, 0.5


def chain_model(n: int, solver: str, grouped: bool = False) -> str:
    """n unit masses between two walls, linear plus cubic springs, dampers to ground;
    the states declared mass by mass, so the Jacobian is banded (lower 3, upper 1), or
    `grouped`, positions before velocities (bandwidth n)."""
    positions = [f"  x{i}: {{start: {0.01 * (i % 7)}}}" for i in range(n)]
    velocities = [f"  v{i}: {{start: 0}}" for i in range(n)]
    states = "\n".join(positions + velocities if grouped else
                       [s for pair in zip(positions, velocities) for s in pair])
    position = [f"x{i}" for i in range(n)]
    springs = []
    for i in range(n + 1):
        left = position[i - 1] if i > 0 else "0"
        right = position[i] if i < n else "0"
        springs.append(f"  F{i}: k*({left} - {right}) + k3*({left} - {right})^3")
    equations = "\n".join(f"  - der(x{i}) = v{i}\n  - der(v{i}) = F{i} - F{i + 1} - c*v{i}"
                          for i in range(n))
    return (f"model: Chain\nparameters:\n  k: {K}\n  k3: {K3}\n  c: {C}\nstates:\n{states}\n"
            f"variables:\n" + "\n".join(springs) + f"\nequations:\n{equations}\n"
            f"experiment: {{stop_time: 2, rtol: 1e-8, atol: 1e-10, output_interval: 0.05, "
            f"solver: {solver}}}\n")


def chain_reference(n: int, times: np.ndarray) -> np.ndarray:
    """The same chain by scipy: rows are times, columns x0, v0, x1, v1, ..."""
    def rhs(_t, y):
        x, v = y[0::2], y[1::2]
        stretch = np.diff(np.concatenate(([0.0], x, [0.0])))  # x_i - x_{i-1}, walls at 0
        force = -(K * stretch + K3 * stretch ** 3)  # F_i = k (x_{i-1} - x_i) + ...
        out = np.empty_like(y)
        out[0::2] = v
        out[1::2] = force[:-1] - force[1:] - C * v
        return out
    y0 = np.zeros(2 * n)
    y0[0::2] = [0.01 * (i % 7) for i in range(n)]
    done = solve_ivp(rhs, (0.0, times[-1]), y0, method="DOP853", t_eval=times,
                     rtol=1e-12, atol=1e-14)
    return done.y.T


def run_with(executable, solver: str, tmp_path, counters: dict | None = None):
    """The CSV of one run with --linear-solver, and the solver its --stats names; the
    solver's counters into `counters`."""
    csv = tmp_path / f"{solver}.csv"
    done = subprocess.run([str(executable), "--linear-solver", solver, "--stats",
                           "--output", str(csv)], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    if counters is not None:
        counters.update(solver_counters(done.stderr))
    return read_csv(csv), done.stderr.rsplit("dynco: linear solver ", 1)[1].strip()


@pytest.fixture(scope="module", params=["bdf", "ida"])
def chain_executable(request, tmp_path_factory):
    path = tmp_path_factory.mktemp("chain") / "chain.yaml"
    path.write_text(chain_model(MASSES, request.param))
    return build_model(path)


def test_dense_band_and_klu_give_the_trajectory_of_scipy(chain_executable, tmp_path):
    """The same iteration matrix whichever solver factors it: the trajectories agree with
    scipy's, and Newton's iterations are those of the dense run (a misplaced entry costs
    iterations long before it moves the trajectory)."""
    results, counters = {}, {}
    for solver in ("dense", "band", "klu"):
        counters[solver] = {}
        result, used = run_with(chain_executable, solver, tmp_path, counters[solver])
        assert used == solver
        results[solver] = np.column_stack([result[f"{s}{i}"] for i in range(MASSES)
                                           for s in ("x", "v")])
    reference = chain_reference(MASSES, result.time)
    for solver, trajectory in results.items():
        np.testing.assert_allclose(trajectory, reference, atol=2e-6, err_msg=solver)
        np.testing.assert_allclose(trajectory, results["dense"], atol=1e-6, err_msg=solver)
        for counter in ("steps", "nonlinear iters", "nonlinear conv fails"):
            assert counters[solver][counter] == pytest.approx(counters["dense"][counter],
                                                              rel=0.03, abs=2), counter


def test_auto_takes_klu_for_the_banded_chain(chain_executable, tmp_path):
    """KLU where linked, ahead of the band LU on a narrow band too (dy_sundials.h)."""
    expected = "klu" if find_sundials().klu is not None else "band"
    assert run_with(chain_executable, "auto", tmp_path)[1] == expected


def test_auto_takes_klu_for_the_chain_not_banded(write_model, tmp_path):
    path = write_model(chain_model(30, "bdf", grouped=True))
    result, used = run_with(build_model(path), "auto", tmp_path)
    assert used == "klu"
    reference = chain_reference(30, result.time)
    np.testing.assert_allclose(result.x29, reference[:, 58], atol=2e-6)


def test_auto_takes_dense_for_a_small_model(write_model, tmp_path):
    path = write_model("model: Decay\nstates:\n  x: {start: 1}\nequations:\n"
                       "  - der(x) = -x\nexperiment: {solver: bdf}\n")
    assert run_with(build_model(path), "auto", tmp_path)[1] == "dense"


def test_the_experiment_names_the_linear_solver(write_model, tmp_path):
    path = write_model("model: Decay\nstates:\n  x: {start: 1}\nequations:\n"
                       "  - der(x) = -x\nexperiment: {solver: bdf, linear_solver: klu}\n")
    done = subprocess.run([str(build_model(path)), "--stats"], capture_output=True, text=True)
    assert done.stderr.rstrip().endswith("dynco: linear solver klu"), done.stderr
    assert simulate(path).x[-1] == pytest.approx(np.exp(-1.0), rel=1e-5)


def test_klu_where_it_is_not_linked_names_the_install_command(write_model, tmp_path):
    from dynco.compiler.pipeline import run
    from dynco.compiler.targets.simulation import generate
    code = run(write_model("model: Decay\nstates:\n  x: {start: 1}\nequations:\n"
                           "  - der(x) = -x\n"), target=generate).code
    for name, text in code.files.items():
        (tmp_path / name).write_text(text)
    without_klu = dataclasses.replace(find_sundials(), klu=None)
    executable = tmp_path / "decay"
    subprocess.run([compiler(), *C_FLAGS, *without_klu.compile_args(), f"-I{tmp_path}",
                    f"-I{REPO / 'runtime_c'}", str(tmp_path / f"{code.stem}_model.c"),
                    str(runtime_library(RUNTIME_SOURCES, without_klu)),
                    *without_klu.link_args(), "-o", str(executable)], check=True)
    done = subprocess.run([str(executable), "--linear-solver", "klu"], capture_output=True,
                          text=True)
    assert done.returncode == 2
    assert "built without KLU" in done.stderr
    assert "sudo apt-get install libsuitesparse-dev" in done.stderr
    assert subprocess.run([str(executable), "--linear-solver", "dense"],
                          capture_output=True).returncode == 0


@pytest.fixture(scope="module")
def large_executable(tmp_path_factory):
    """tests/c/large_model.c: 30000 decays, a dense Jacobian of 7.2 GB."""
    sundials = find_sundials()
    executable = tmp_path_factory.mktemp("large") / "large"
    subprocess.run([compiler(), *C_FLAGS, *sundials.compile_args(), f"-I{REPO / 'runtime_c'}",
                    str(REPO / "tests" / "c" / "large_model.c"),
                    str(runtime_library(RUNTIME_SOURCES, sundials)), *sundials.link_args(),
                    "-o", str(executable)], check=True)
    return executable


def _within_two_gigabytes():
    resource.setrlimit(resource.RLIMIT_AS, (2 << 30, 2 << 30))


def run_large(executable, *args):
    return subprocess.run([str(executable), *args], capture_output=True, text=True,
                          preexec_fn=_within_two_gigabytes)


def test_a_dense_matrix_too_large_is_refused_before_it_is_allocated(large_executable):
    done = run_large(large_executable, "--linear-solver", "dense")
    assert done.returncode == 2
    assert "dense Jacobian of 30000 unknowns would take 7.2 GB" in done.stderr
    assert "--linear-solver klu" in done.stderr
    assert done.stdout == ""


def test_the_large_model_runs_sparse_in_little_memory(large_executable, tmp_path):
    for solver in ("klu", "auto"):
        done = run_large(large_executable, "--linear-solver", solver,
                         "--output", str(tmp_path / "large.csv"))
        assert done.returncode == 0, done.stderr
        result = read_csv(tmp_path / "large.csv")
        np.testing.assert_allclose(result.first, np.exp(-result.time), rtol=1e-4)
        np.testing.assert_allclose(result["last"], np.exp(-3 * result.time), rtol=1e-4)


def test_the_sparse_jacobian_holds_every_diagonal_entry(tmp_path):
    """tests/c/sparse_pattern.c: KLU's J has the model's nonzeros in place and a structural
    zero on every diagonal the model leaves out, so CVODE's I - gamma J stays in J's own
    storage (a missing diagonal rebuilt the matrix at every linear setup: 88 % of a
    5000-unknown run)."""
    sundials = find_sundials()
    if sundials.klu is None:
        pytest.skip("SUNDIALS without KLU")
    executable = tmp_path / "sparse_pattern"
    subprocess.run([compiler(), *C_FLAGS, *sundials.compile_args(), f"-I{REPO / 'runtime_c'}",
                    str(REPO / "tests" / "c" / "sparse_pattern.c"),
                    str(runtime_library(RUNTIME_SOURCES, sundials)), *sundials.link_args(),
                    "-o", str(executable)], check=True)
    done = subprocess.run([str(executable)], capture_output=True, text=True)
    assert done.returncode == 0, done.stdout
