"""Every model in models/ and examples/: its generated C is the same whatever PYTHONHASHSEED,
and its embedded loop builds warning-free (-std=c99 -Wall -Wextra -pedantic, -Werror) with
every embedded method, stateless models included."""
from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from dynco.compiler import pipeline
from dynco.compiler.build import C_FLAGS, compiler, runtime_dir
from dynco.compiler.targets.embedded.build import resolve_options
from dynco.compiler.targets.embedded.codegen import generate_embedded
from dynco.dsl.ir.embedded import METHODS
from dynco.dsl.source import DyncoError
from tests.conftest import EXAMPLES, MODELS, REPO

EVERY_MODEL = sorted([*MODELS.glob("*/*.yaml"), *EXAMPLES.glob("*/*.yaml")])
_DEFAULT_DT = 1e-3

_DIGESTS = """
import hashlib, json, sys
from dynco.compiler import pipeline
from dynco.compiler.targets.simulation import generate
from dynco.compiler.targets.embedded.build import embedded_target
from dynco.compiler.targets.embedded.codegen import EmbeddedOptions
from tests.integration.test_every_model_generates import EVERY_MODEL, embedded_options

def digest(files):
    return hashlib.sha256(json.dumps(files, sort_keys=True).encode()).hexdigest()

found = {}
for path in EVERY_MODEL:
    derived = pipeline.run(path).derived
    found[str(path)] = [digest(generate(derived).files), None if derived.implicit else
                        digest(embedded_target(embedded_options(
                            pipeline.read(path), derived, "rk4"))(derived).files)]
print(json.dumps(found))
"""


def embedded_options(model_ir, derived, method: str):
    """The model's embedded section with `method`; a model without a step steps at about
    1 ms, an integer fraction of its sample period."""
    dt = None
    if model_ir.embedded is None or model_ir.embedded.dt is None:
        period = derived.discrete.base_period if derived.discrete is not None else _DEFAULT_DT
        dt = period / max(1, round(period / _DEFAULT_DT))
    return resolve_options(model_ir, method=method, dt=dt)


def test_generated_c_does_not_depend_on_the_hash_seed():
    """Sets of symbols iterate in an order that changes with PYTHONHASHSEED; the C must not."""
    runs = [subprocess.Popen([sys.executable, "-c", _DIGESTS], cwd=REPO, text=True,
                             env={**os.environ, "PYTHONHASHSEED": seed},
                             stdout=subprocess.PIPE) for seed in ("1", "2")]
    first, second = (json.loads(run.communicate(timeout=900)[0]) for run in runs)
    assert all(run.returncode == 0 for run in runs)
    assert len(first) == len(EVERY_MODEL)
    assert {p for p in first if first[p] != second[p]} == set()


@pytest.mark.parametrize("path", EVERY_MODEL, ids=lambda p: f"{p.parent.name}/{p.stem}")
def test_every_embedded_method_builds_warning_free(path: Path, tmp_path: Path):
    model_ir = pipeline.read(path)
    derived = pipeline.run(model_ir).derived
    if derived.implicit is not None:  # simulated by IDA: there is no fixed-step loop
        with pytest.raises(DyncoError, match="is a DAE simulated by IDA"):
            generate_embedded(derived, derived.column_names[:derived.n_outputs],
                              embedded_options(model_ir, derived, METHODS[0]))
        return
    for method in METHODS:
        code = generate_embedded(derived, derived.column_names[:derived.n_outputs],
                                 embedded_options(model_ir, derived, method))
        folder = tmp_path / method
        folder.mkdir()
        for name, text in code.files.items():
            (folder / name).write_text(text)
        for name in code.runtime:
            (folder / name).write_text((runtime_dir() / name).read_text())
        sources = [str(folder / name) for name in code.files if name.endswith(".c")]
        done = subprocess.run([compiler(), *C_FLAGS, "-Werror", f"-I{folder}", "-o",
                               str(folder / "host"), *sources, "-lm"],
                              capture_output=True, text=True)
        assert done.returncode == 0 and not done.stderr, f"{method}:\n{done.stderr}"

