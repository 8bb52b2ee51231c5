"""FMUs checked by an independent importer, fmpy: their model descriptions validate, and
fmpy's own CVODE on Model Exchange and the FMU's CVODE on Co-Simulation reproduce dynco's
executable (and the bouncing ball its closed form), in FMI 2.0 and 3.0; the directional
derivatives agree with difference quotients of the FMU's derivatives."""
from __future__ import annotations

import ctypes
import math
from pathlib import Path

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Model
from fmpy.validation import validate_fmu

from dynco.compiler.api import simulate
from dynco.compiler.cli import main
from tests.conftest import EXAMPLES, MODELS

KINDS = ("ModelExchange", "CoSimulation")
COMPARED = {  # model -> (the experiment's rtol and atol, the largest error allowed)
    EXAMPLES / "hydraulic" / "p_polynomial.yaml": (1e-8, 1e-10, 1e-7),
    EXAMPLES / "maglev" / "beam_levitation.yaml": (1e-6, 1e-8, 1e-5),
    EXAMPLES / "vehicle" / "lane_change.yaml": (1e-6, 1e-8, 1e-5),
    EXAMPLES / "maglev" / "beam_n3_3khz.yaml": (1e-10, 1e-12, 1e-7),
}
"""The error is the largest difference from dynco's executable over the signal's largest
magnitude: ten times the rtol both runs use, dynco's own error at it (the FMU's CVODE on
Co-Simulation and fmpy's at a tighter tolerance agree with each other better than with
dynco). The sampled beam_n3_3khz allows more: fmpy restarts its CVODE at each of its 6000
samples. fmpy's absolute tolerance is its relative one times the state's nominal (1), so
Model Exchange runs at the model's atol as fmpy's relative tolerance."""


@pytest.fixture(scope="module")
def fmu_of(tmp_path_factory):
    built: dict[tuple[Path, int], Path] = {}

    def build(model: Path, fmi: int = 2) -> Path:
        if (model, fmi) not in built:
            out = tmp_path_factory.mktemp(f"{model.stem}-fmi{fmi}")
            assert main(["build", str(model), "--target", "fmu", "--fmi", str(fmi),
                         "-o", str(out)]) == 0
            built[model, fmi], = out.glob("*.fmu")
        return built[model, fmi]
    return build


def _outputs(fmu: Path) -> list[str]:
    return [v.name for v in read_model_description(str(fmu)).modelVariables
            if v.causality == "output"]


def _on_grid(times: np.ndarray, grid: np.ndarray) -> np.ndarray:
    """The rows at the grid's times, the last where an event doubled one (a row at an event
    shows the values after it)."""
    rows = np.searchsorted(times, grid * (1 + 1e-12) + 1e-15, side="right") - 1
    assert np.allclose(times[rows], grid, rtol=1e-9, atol=1e-12)
    return rows


FMI_3 = [EXAMPLES / "hydraulic" / "p_polynomial.yaml", EXAMPLES / "maglev" / "beam_levitation.yaml",
         EXAMPLES / "maglev" / "beam_n3_3khz.yaml"]
"""FMI 3.0 (the events' models below); the vehicle left out for time, its FMI 2.0 run
covers the same C."""
CASES = [(model, 2) for model in COMPARED] + [(model, 3) for model in FMI_3]


def _case_id(case) -> str:
    return f"{case[0].stem}-fmi{case[1]}"


@pytest.mark.parametrize("case", CASES, ids=_case_id)
def test_fmpy_validates(case, fmu_of):
    assert validate_fmu(str(fmu_of(*case))) == []


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("case", CASES, ids=_case_id)
def test_fmpy_reproduces_dynco(case, kind, fmu_of):
    model = case[0]
    fmu, (rtol, atol, allowed) = fmu_of(*case), COMPARED[model]
    reference = simulate(model)
    result = simulate_fmu(str(fmu), fmi_type=kind, output=_outputs(fmu),
                          output_interval=float(reference.time[1] - reference.time[0]),
                          relative_tolerance=atol if kind == "ModelExchange" else rtol)
    rows = result[_on_grid(result["time"], reference.time)]
    for name in _outputs(fmu):
        error = np.max(np.abs(rows[name] - reference[name])) / np.max(np.abs(reference[name]))
        assert error < allowed, (name, error)


def _ball(t: np.ndarray, g=9.81, e=0.8, h0=1.0) -> tuple[np.ndarray, list[float]]:
    """The bouncing ball's height in closed form, and its impact instants."""
    impacts, speed = [math.sqrt(2 * h0 / g)], e * math.sqrt(2 * g * h0)
    while impacts[-1] < t[-1]:
        impacts.append(impacts[-1] + 2 * speed / g)
        speed *= e
    h = np.where(t < impacts[0], h0 - g * t ** 2 / 2, 0.0)
    speed = e * math.sqrt(2 * g * h0)
    for start, end in zip(impacts, impacts[1:]):
        inside = (t >= start) & (t < end)
        h = np.where(inside, speed * (t - start) - g * (t - start) ** 2 / 2, h)
        speed *= e
    return h, impacts


@pytest.mark.parametrize("fmi", [2, 3])
@pytest.mark.parametrize("kind", KINDS)
def test_bouncing_ball_events(kind, fmi, fmu_of):
    fmu = fmu_of(EXAMPLES / "events" / "bouncing_ball.yaml", fmi)
    assert validate_fmu(str(fmu)) == []
    result = simulate_fmu(str(fmu), fmi_type=kind, output=["h", "v", "bounces"],
                          output_interval=0.01, relative_tolerance=1e-8)
    h, impacts = _ball(result["time"])
    assert np.max(np.abs(result["h"] - h)) < 1e-6
    assert result["bounces"][-1] == sum(1 for t in impacts if t <= 3.0)


@pytest.mark.parametrize("fmi", [2, 3])
def test_thermostat_stops_at_its_time_event_in_both_kinds(fmi, fmu_of):
    model = EXAMPLES / "events" / "thermostat.yaml"
    fmu = fmu_of(model, fmi)
    assert validate_fmu(str(fmu)) == []
    # at the declared rtol 1e-8 dynco's run is 8e-4 K from its converged one; compared
    # converged, both sides at tight tolerances
    reference = simulate(model, rtol=1e-12, atol=1e-10)
    grid = np.arange(0.0, 7200.0 + 1.0, 60.0)
    expected = reference["temperature"][_on_grid(reference.time, grid)]
    for kind in KINDS:
        result = simulate_fmu(str(fmu), fmi_type=kind, output=["temperature", "heating"],
                              output_interval=60.0, relative_tolerance=1e-12)
        assert result["time"][-1] == reference.time[-1] == 7200.0
        rows = result[_on_grid(result["time"], grid)]
        assert np.max(np.abs(rows["temperature"] - expected)) < 1e-6, kind
        assert set(np.unique(result["heating"])) == {0.0, 1.0}


def test_directional_derivatives_are_the_jacobian(fmu_of):
    fmu = fmu_of(EXAMPLES / "maglev" / "beam_levitation.yaml")
    description = read_model_description(str(fmu))
    variables = {v.name: v for v in description.modelVariables}
    states = [d.variable.derivative.name for d in description.derivatives]
    model = FMU2Model(guid=description.guid, unzipDirectory=_unzipped(fmu),
                      modelIdentifier=description.modelExchange.modelIdentifier)
    model.instantiate()
    model.setupExperiment(startTime=0.0)
    model.enterInitializationMode()
    model.exitInitializationMode()
    model.enterContinuousTimeMode()
    n = len(states)
    buffer = (ctypes.c_double * n)()
    model.getContinuousStates(buffer, n)
    x = np.array(buffer) * 1.01 + 1e-4  # away from the equilibrium
    known = [variables[s].valueReference for s in states]
    unknown = [d.variable.valueReference for d in description.derivatives]

    def derivatives(at: np.ndarray) -> np.ndarray:
        model.setContinuousStates((ctypes.c_double * n)(*at), n)
        model.getDerivatives(buffer, n)
        return np.array(buffer)

    for j in range(n):
        derivatives(x)
        column = np.array(model.getDirectionalDerivative(unknown, known, list(np.eye(n)[j])))
        step = 1e-6 * max(abs(x[j]), 1e-3)
        shift = np.eye(n)[j] * step
        difference = (derivatives(x + shift) - derivatives(x - shift)) / (2 * step)
        assert np.allclose(column, difference, rtol=1e-5,
                           atol=1e-6 * np.max(np.abs(difference))), (states[j], column)
    model.terminate()
    model.freeInstance()


def _unzipped(fmu: Path) -> str:
    from fmpy import extract
    return extract(str(fmu))


@pytest.mark.parametrize("fmi", [2, 3])
def test_functions_not_provided_are_errors_that_name_themselves(fmi, fmu_of, capfd):
    from fmpy.fmi1 import FMICallException
    from fmpy.fmi2 import FMU2Slave
    from fmpy.fmi3 import FMU3Slave
    fmu = fmu_of(EXAMPLES / "hydraulic" / "p_polynomial.yaml", fmi)
    description = read_model_description(str(fmu))
    identifier = description.coSimulation.modelIdentifier
    kind, real = (FMU2Slave, "Real") if fmi == 2 else (FMU3Slave, "Float64")
    guid = description.guid if fmi == 2 else description.instantiationToken
    model = kind(guid=guid, unzipDirectory=_unzipped(fmu), modelIdentifier=identifier)
    model.instantiate()
    output_derivatives, get_integers = ((model.getRealOutputDerivatives, model.getInteger)
                                        if fmi == 2 else
                                        (model.getOutputDerivatives, model.getInt32))
    with pytest.raises(FMICallException):
        output_derivatives([1], [1])
    assert get_integers([]) == []  # no values of a type without variables: ok
    with pytest.raises(FMICallException):
        get_integers([1])
    log = capfd.readouterr().out
    name = "fmi2GetRealOutputDerivatives" if fmi == 2 else "fmi3GetOutputDerivatives"
    assert f"{name} is not provided by this FMU" in log
    assert f"fmi{fmi}Get{'Integer' if fmi == 2 else 'Int32'}: " in log
    assert f"has only {real} variables" in log
    model.freeInstance()
