"""Co-Simulation FMUs on the embedded fixed-step loop (`--target fmu --method ...`):
fmpy's Co-Simulation run reproduces the embedded target's own host harness, the states
to the last bit (the same loop steps them), with events, samples and a torn loop; a
communication step that is not a whole number of dt, and Model Exchange asked with
`--method`, are errors that say so."""
from __future__ import annotations

import io
import subprocess

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

from dynco.compiler.cli import main
from dynco.compiler.targets.embedded.build import build_embedded
from tests.conftest import EXAMPLES

CASES = [  # model, method, FMI version, steps per communication interval
    (EXAMPLES / "events" / "bouncing_ball.yaml", "rk4", 2, 10),
    (EXAMPLES / "hydraulic" / "orifices_in_series.yaml", "rk4", 3, 10),
    (EXAMPLES / "maglev" / "beam_n3_3khz.yaml", "euler", 2, 30),
]


def _fmu(model, method: str, fmi: int, out) -> str:
    assert main(["build", str(model), "--target", "fmu", "--method", method,
                 "--fmi", str(fmi), "-o", str(out)]) == 0
    fmu, = out.glob("*.fmu")
    return str(fmu)


@pytest.mark.parametrize("case", CASES, ids=lambda c: f"{c[0].stem}-{c[1]}-fmi{c[2]}")
def test_fmpy_co_simulation_is_the_embedded_loop(case, tmp_path):
    model, method, fmi, every = case
    fmu = _fmu(model, method, fmi, tmp_path / "fmu")
    assert validate_fmu(fmu) == []
    description = read_model_description(fmu)
    assert description.modelExchange is None and description.coSimulation is not None
    embedded = build_embedded(model, tmp_path / "embedded", measure=False, method=method)
    written = subprocess.run([str(embedded.host), "--every", str(every)], check=True,
                             capture_output=True, text=True).stdout
    reference = np.genfromtxt(io.StringIO(written), delimiter=",", names=True,
                              deletechars="")
    names = [n for n in reference.dtype.names if n != "time"]
    result = simulate_fmu(fmu, fmi_type="CoSimulation", output=names,
                          output_interval=every * embedded.options.dt,
                          stop_time=float(reference["time"][-1]))
    assert len(result) == len(reference)
    np.testing.assert_allclose(result["time"], reference["time"], rtol=1e-12, atol=1e-15)
    states = {d.variable.derivative.name for d in description.derivatives}
    assert states
    for name in names:
        if name in states:  # the same loop, the same arithmetic
            np.testing.assert_array_equal(result[name], reference[name], err_msg=name)
        else:  # the simulation's outputs at the loop's states, against the loop's own
            scale = max(np.max(np.abs(reference[name])), 1e-300)
            assert np.max(np.abs(result[name] - reference[name])) <= 1e-12 * scale, name


def test_a_step_that_is_not_a_multiple_of_dt_is_an_error(tmp_path, capfd):
    fmu = _fmu(EXAMPLES / "hydraulic" / "orifices_in_series.yaml", "rk4", 2, tmp_path)
    with pytest.raises(Exception):
        simulate_fmu(fmu, fmi_type="CoSimulation", output_interval=1.5e-4, stop_time=1e-3)
    assert "is not a whole number of the fixed step dt = 0.0001" in capfd.readouterr().out


def test_model_exchange_with_a_method_is_refused(tmp_path, capsys):
    model = EXAMPLES / "hydraulic" / "orifices_in_series.yaml"
    assert main(["build", str(model), "--target", "fmu", "--method", "rk4", "--kind", "me",
                 "-o", str(tmp_path / "out")]) == 2
    assert "use --kind cs with --method" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()
