"""Directional derivatives of FMUs with respect to states and inputs, of derivatives and
outputs alike: the FMU's [A B; C D] at an equilibrium is dynco's own linearisation
(`analyze`, symbolic), in FMI 2.0 and 3.0; and on the maglev beam the outputs' derivatives
with respect to the states are central differences of the FMU's own outputs."""
from __future__ import annotations

import ctypes
import textwrap

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Model
from fmpy.fmi3 import FMU3Model
from fmpy.validation import validate_fmu

from dynco.compiler import analyze
from dynco.compiler.cli import main
from tests.conftest import EXAMPLES

TANKS = textwrap.dedent("""\
    model: Tanks
    doc: Two tanks in series filled by an input flow; the reading carries the input.
    parameters:
      A: {value: 2, unit: m^2}
      k: {value: 0.5, unit: m^2.5/s}
      c: {value: 0.3, unit: 1/m}
    inputs:
      u: {value: 1, unit: m^3/s}
    states:
      h1: {start: 3, unit: m}
      h2: {start: 1, unit: m}
    variables:
      q1: {expr: k*sqrt(h1), unit: m^3/s}
      q2: {expr: k*sqrt(h2), unit: m^3/s}
    equations:
      - A*der(h1) = u - q1
      - A*der(h2) = q1 - q2
    outputs:
      level: {expr: h2, unit: m}
      reading: {expr: q2 + c*u*h1, unit: m^3/s}
    experiment: {stop_time: 10}
    """)


def _model_exchange(fmu, fmi: int):
    """An instance in continuous-time mode, and its variables by name."""
    description = read_model_description(str(fmu))
    kind = FMU2Model if fmi == 2 else FMU3Model
    guid = description.guid if fmi == 2 else description.instantiationToken
    model = kind(guid=guid, unzipDirectory=extract(str(fmu)),
                 modelIdentifier=description.modelExchange.modelIdentifier)
    model.instantiate()
    if fmi == 2:
        model.setupExperiment(startTime=0.0)
    model.enterInitializationMode()
    model.exitInitializationMode()
    model.enterContinuousTimeMode()
    return model, {v.name: v for v in description.modelVariables}


def _build(model, out) -> str:
    assert main(["build", str(model), "--target", "fmu", "--kind", "me",
                 "--fmi", str(out[1]), "-o", str(out[0])]) == 0
    fmu, = out[0].glob("*.fmu")
    assert validate_fmu(str(fmu)) == []
    return fmu


@pytest.mark.parametrize("fmi", [2, 3])
def test_state_space_matrices_are_dyncos_linearisation(fmi, tmp_path):
    source = tmp_path / "tanks.yaml"
    source.write_text(TANKS)
    report = analyze(source).linearisation
    expected = np.block([[report.A, report.B], [report.C, report.D]])
    fmu = _build(source, (tmp_path / "fmu", fmi))
    model, variables = _model_exchange(fmu, fmi)
    n = len(report.states)
    equilibrium = [4.0, 4.0]  # (u / k)^2 for both tanks
    model.setContinuousStates((ctypes.c_double * n)(*equilibrium), n)
    unknowns = [variables[f"der({s})"].valueReference for s in report.states] + [
        variables[y].valueReference for y in report.outputs]
    knowns = [variables[name].valueReference for name in report.states + report.inputs]
    found = np.column_stack([
        model.getDirectionalDerivative(unknowns, knowns, list(seed))
        for seed in np.eye(len(knowns))])
    assert np.abs(expected).max() > 0 and np.any(report.D != 0)
    np.testing.assert_allclose(found, expected, rtol=1e-8, atol=1e-10)
    # a seed over several knowns at once is the matrix times the seed
    seed = [0.3, -1.5, 2.0]
    np.testing.assert_allclose(model.getDirectionalDerivative(unknowns, knowns, seed),
                               expected @ seed, rtol=1e-8, atol=1e-10)
    model.freeInstance()


def test_outputs_with_respect_to_states_are_difference_quotients(tmp_path):
    fmu = _build(EXAMPLES / "maglev" / "beam_levitation.yaml", (tmp_path, 2))
    model, variables = _model_exchange(fmu, 2)
    description = read_model_description(str(fmu))
    states = [d.variable.derivative.name for d in description.derivatives]
    outputs = [v.valueReference for v in description.modelVariables
               if v.causality == "output" and v.name not in states]
    n = len(states)
    buffer = (ctypes.c_double * n)()
    model.getContinuousStates(buffer, n)
    x = np.array(buffer) * 1.01 + 1e-4
    known = [variables[s].valueReference for s in states]

    def outputs_at(at: np.ndarray) -> np.ndarray:
        model.setContinuousStates((ctypes.c_double * n)(*at), n)
        return np.array(model.getReal(outputs))

    assert outputs
    for j in range(n):
        outputs_at(x)
        column = np.array(model.getDirectionalDerivative(outputs, known, list(np.eye(n)[j])))
        step = 1e-5 * max(abs(x[j]), 1e-3)
        shift = np.eye(n)[j] * step
        difference = (outputs_at(x + shift) - outputs_at(x - shift)) / (2 * step)
        scale = max(np.max(np.abs(difference)), 1e-12)
        assert np.allclose(column, difference, rtol=1e-5, atol=1e-6 * scale), (states[j],
                                                                               column)
    model.freeInstance()


def test_a_parameter_as_known_is_a_located_error(tmp_path, capfd):
    from fmpy.fmi1 import FMICallException
    source = tmp_path / "tanks.yaml"
    source.write_text(TANKS)
    model, variables = _model_exchange(_build(source, (tmp_path / "fmu", 2)), 2)
    with pytest.raises(FMICallException):
        model.getDirectionalDerivative([variables["der(h1)"].valueReference],
                                       [variables["k"].valueReference], [1.0])
    assert "directional derivatives of Tanks: k is not a state or an input" in \
        capfd.readouterr().out
    model.freeInstance()
