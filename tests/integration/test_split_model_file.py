"""A large model file's functions compiled as translation units of their own (in
parallel, each object cached) give the same executable's and shared library's results,
to the last bit, as the same code compiled as one file."""
from __future__ import annotations

import numpy as np

from dynco.compiler import api
from dynco.compiler.targets import simulation
from tests.unit.derive.test_casadi_path import derive_phase, nonlinear_chain


def both_ways(text: str, write_model, monkeypatch, tmp_path) -> list:
    """(CSV of the executable, in-process result, file names) as one file, then split."""
    monkeypatch.setattr(derive_phase, "CASADI_STATES", 0)
    monkeypatch.setattr(simulation, "QUICK_COMPILE_STATEMENTS", 20)  # large: -O0, split
    one_file = simulation._parts
    runs = []
    for name, parts in (("whole.yaml", lambda model, context: {}), ("split.yaml", one_file)):
        monkeypatch.setattr(simulation, "_parts", parts)
        path = write_model(text, name)
        csv = tmp_path / f"{name}.csv"
        api.simulate_to_file(path, csv, rtol=1e-9, atol=1e-11)
        executable = api.build_model(path)
        runs.append((csv.read_text(), api.simulate(path, rtol=1e-9, atol=1e-11),
                     sorted(p.name for p in executable.parent.glob("*.c"))))
    return runs


def test_split_translation_units_give_identical_results(write_model, monkeypatch, tmp_path):
    text = nonlinear_chain(6, switch=lambda e: f"noevent({e})")
    (whole_csv, whole, whole_files), (split_csv, split, split_files) = both_ways(
        text, write_model, monkeypatch, tmp_path)
    assert {"chain_rhs.c", "chain_jac.c", "chain_columns.c"} <= set(split_files)
    assert "chain_rhs.c" not in whole_files
    assert split_csv == whole_csv
    assert len(whole.time) > 10 and np.ptp(whole["x0"]) > 1e-3  # the chain moves
    for name in whole.names:
        assert np.array_equal(split[name], whole[name]), name
