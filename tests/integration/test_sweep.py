"""dynco sweep on a local process pool and on a real Dask cluster (scheduler and workers
started here on the loopback address): the table is the same runs done one by one with
simulate, failed runs keep their parameters and messages, and the others are kept."""
import numpy as np
import pandas as pd
import pytest

from dynco.compiler.api import SimulationFailed, simulate
from dynco.compiler.cli import main
from dynco.compiler.sweeps import failures, sweep
from dynco.dsl.source import DyncoError
from tests.conftest import EXAMPLES

P_LOOP = EXAMPLES / "hydraulic/p_polynomial.yaml"
PARAMS = ["P=1e-3:4e-3:3", "plant.M=100,150"]
STOP = 1.0


@pytest.fixture(scope="module")
def cluster():
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  host="127.0.0.1", dashboard_address=None) as local:
        yield local


def _one_by_one(table, names):
    """The table's outputs of each of its runs, by simulate."""
    rows = []
    for _, row in table.iterrows():
        result = simulate(P_LOOP, params={n: row[n] for n in names}, stop_time=STOP,
                          outputs_only=True)
        rows.append({f"{o}.{s}": f(result[o]) for o in result.names
                     for s, f in (("final", lambda v: v[-1]), ("min", np.min),
                                  ("max", np.max))})
    return pd.DataFrame(rows)


def _check_against_simulate(table):
    names = ["ctrl.P", "plant.M"]
    assert list(table.columns[:2]) == names
    assert len(table) == 6 and (table["status"] == "ok").all()
    assert sorted(zip(table["ctrl.P"], table["plant.M"])) == sorted(
        (p, m) for p in (1e-3, 2.5e-3, 4e-3) for m in (100.0, 150.0))
    expected = _one_by_one(table, names)
    assert list(table.columns[2:-1]) == list(expected.columns)
    pd.testing.assert_frame_equal(table[expected.columns], expected, check_exact=True)
    # the swept parameters change the runs: no two rows alike
    assert table["e.min"].nunique() == 6


def test_sweep_on_dask_matches_simulate_one_by_one(cluster):
    _check_against_simulate(sweep(P_LOOP, PARAMS, stop_time=STOP,
                                  scheduler=cluster.scheduler_address))


def test_sweep_on_the_local_pool_matches_simulate_one_by_one():
    _check_against_simulate(sweep(P_LOOP, PARAMS, stop_time=STOP, workers=2))


BLOWUP = """
model: Blowup
parameters: {a: {value: 0}}
states: {x: {start: 1}}
outputs: {y: {expr: x}}
equations: [der(x) = a*x^2]
experiment: {stop_time: 2, output_interval: 0.1, rtol: 1e-8}
"""


def test_failed_runs_keep_their_parameters_and_message(write_model, tmp_path, capsys):
    model = write_model(BLOWUP)
    output = tmp_path / "table.parquet"
    status = main(["sweep", str(model), "--param", "a=-1,1,0.25", "--workers", "2",
                   "--output", str(output), "--plot", str(tmp_path / "sweep.png")])
    err = capsys.readouterr().err
    assert status == 0
    table = pd.read_parquet(output)
    assert list(table.columns) == ["a", "y.final", "y.min", "y.max", "status"]
    assert list(table["status"][[0, 2]]) == ["ok", "ok"]
    # y = 1 / (1 - a t): a = 1 blows up at t = 1
    with pytest.raises(SimulationFailed) as alone:
        simulate(model, params={"a": 1})
    assert table["status"][1] == str(alone.value.message)
    assert np.isnan(table["y.final"][1])
    np.testing.assert_allclose(table["y.final"][[0, 2]], [1 / 3, 2], rtol=1e-5)
    assert f"failed: run 1 (a=1): {alone.value.message.splitlines()[0]}" in err
    assert "3 runs, 1 failed" in err and (tmp_path / "sweep.png").stat().st_size > 0
    assert failures(table) == [f"run 1 (a=1): {table['status'][1]}"]


def test_kept_runs_are_the_runs(tmp_path):
    table = sweep(P_LOOP, {"ctrl.P": [2e-3, 3e-3]}, stop_time=STOP, workers=1,
                  keep_runs=tmp_path / "runs", output=tmp_path / "t.csv")
    assert pd.read_csv(tmp_path / "t.csv").equals(table)
    for _, row in table.iterrows():
        kept = pd.read_csv(row["csv"])
        alone = simulate(P_LOOP, params={"P": row["ctrl.P"]}, stop_time=STOP)
        assert list(kept.columns) == ["time", *alone.names]
        np.testing.assert_array_equal(kept["e"], alone.e)
        assert row["e.min"] == alone.e.min()


def test_an_unknown_parameter_is_the_simulate_message(tmp_path, capsys):
    output = tmp_path / "table.csv"
    assert main(["sweep", str(P_LOOP), "--param", "nope=1:2:3", "--output", str(output)]) == 2
    err = capsys.readouterr().err
    assert "--param nope: error: unknown parameter 'nope'; settable parameters: " in err
    assert "ctrl.P" in err and not output.exists()


def test_an_ambiguous_short_name_is_refused(write_model, capsys):
    write_model("""
model: Gain
parameters: {k: {value: 1}}
inputs: {u: {value: 1}}
outputs: {y: {expr: k*u}}
""", "gain.yaml")
    top = write_model("""
model: Two
components: {a: {model: gain.yaml}, b: {model: gain.yaml}}
states: {x: {start: 0}}
equations: [der(x) = a.y + b.y - x]
""")
    assert main(["sweep", str(top), "--param", "k=1:2:2"]) == 2
    assert "parameter name 'k' is ambiguous: a.k, b.k; use the flattened name" in \
        capsys.readouterr().err


def test_random_samples_are_runs_of_those_values():
    table = sweep(P_LOOP, ["P=1e-3:4e-3"], samples=4, seed=7, stop_time=STOP, workers=1)
    assert len(table) == 4 and table["ctrl.P"].between(1e-3, 4e-3).all()
    assert table["ctrl.P"].nunique() == 4
    pd.testing.assert_frame_equal(table.iloc[:, 1:-1], _one_by_one(table, ["ctrl.P"]),
                                  check_exact=True)


def test_a_sweep_runs_on_the_solver_asked_for(tmp_path):
    """solver="erk": each run is simulate's on ERK to the bit, not the experiment's BDF."""
    table = sweep(P_LOOP, {"ctrl.P": [2e-3]}, stop_time=STOP, workers=1, solver="erk")
    erk = simulate(P_LOOP, params={"P": 2e-3}, stop_time=STOP, solver="erk")
    bdf = simulate(P_LOOP, params={"P": 2e-3}, stop_time=STOP)
    assert table["e.min"][0] == erk.e.min() != bdf.e.min()
    with pytest.raises(DyncoError, match="--solver must be"):
        sweep(P_LOOP, {"ctrl.P": [2e-3]}, stop_time=STOP, workers=1, solver="radau")


def test_the_command_line_sweep_passes_solver_and_linear_solver_to_every_run(tmp_path):
    """--solver bdf --linear-solver klu: each run is simulate's with both to the bit, and
    KLU's trajectory is not the dense solver's (the flag reached the run)."""
    output = tmp_path / "klu.csv"
    assert main(["sweep", str(P_LOOP), "--param", "P=2e-3,3e-3", "--stop-time", str(STOP),
                 "--workers", "1", "--solver", "bdf", "--linear-solver", "klu",
                 "--output", str(output)]) == 0
    table = pd.read_csv(output)
    for gain, e_min in zip(table["ctrl.P"], table["e.min"]):
        runs = {ls: simulate(P_LOOP, params={"P": gain}, stop_time=STOP, solver="bdf",
                             linear_solver=ls).e.min() for ls in ("klu", "dense")}
        assert e_min == runs["klu"] != runs["dense"]
