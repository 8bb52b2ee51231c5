"""The experiment's `solver` reaches the executable as its default method
(dy_model.method), `bdf` (CVODE BDF) unless the model says otherwise."""
import pytest

from dynco.compiler.pipeline import run
from dynco.compiler.targets.simulation import generate
from dynco.dsl.source import DyncoError

MODEL = """
model: Decay
states:
  x: {start: 1}
equations:
  - der(x) = -x
experiment: {stop_time: 1%s}
"""


def _method(write_model, experiment: str) -> str:
    code = generate(run(write_model(MODEL % experiment)).derived)
    text = code.files[f"{code.stem}_model.c"]
    return text.split(".method = ", 1)[1].split(",", 1)[0]


@pytest.mark.parametrize("experiment, method", [
    ("", "DY_METHOD_BDF"), (", solver: auto", "DY_METHOD_AUTO"),
    (", solver: bdf", "DY_METHOD_BDF"), (", solver: adams", "DY_METHOD_ADAMS"),
    (", solver: ERK", "DY_METHOD_ERK")])
def test_the_experiments_solver_is_the_executables_default(write_model, experiment, method):
    assert _method(write_model, experiment) == method


def test_an_unknown_solver_lists_the_choices(write_model):
    with pytest.raises(DyncoError) as info:
        run(write_model(MODEL % ", solver: rk45"), through="flatten")
    assert "auto, bdf, adams, erk, ida" in info.value.hint
