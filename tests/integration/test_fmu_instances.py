"""FMU instances driven through fmpy's FMI 2.0 and 3.0 wrappers: a saved FMU state,
restored (also serialised and read into another instance), continues exactly as the run
that saved it; two instances with different parameters stepped interleaved give exactly
what each gives alone (the torn loops' guesses are the instance's own)."""
from __future__ import annotations

import ctypes
from functools import lru_cache
from pathlib import Path

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Model, FMU2Slave
from fmpy.fmi3 import FMU3Model, FMU3Slave
from fmpy.validation import validate_fmu

from tests.conftest import EXAMPLES
from tests.integration.test_fmu import fmu_of  # noqa: F401 (the module's FMU builder)

STEP = 0.01
BALL = EXAMPLES / "events" / "bouncing_ball.yaml"
ORIFICES = EXAMPLES / "hydraulic" / "orifices_in_series.yaml"


@lru_cache(maxsize=None)
def _unzipped(fmu: Path) -> str:
    """One folder per FMU: instances load its one library (a folder each would give
    each instance its own copy of the library's globals)."""
    return extract(str(fmu))


class Instance:
    """One co-simulation instance of an FMU in either FMI version, over fmpy."""

    def __init__(self, fmu, fmi: int, parameters: dict[str, float] | None = None,
                 tolerance: float | None = None):
        description = read_model_description(str(fmu))
        self.fmi = fmi
        self.references = {v.name: v.valueReference for v in description.modelVariables}
        self.read = [v.valueReference for v in description.modelVariables
                     if v.name != "time"]
        kind = FMU2Slave if fmi == 2 else FMU3Slave
        guid = description.guid if fmi == 2 else description.instantiationToken
        self.slave = kind(guid=guid, unzipDirectory=_unzipped(fmu),
                          modelIdentifier=description.coSimulation.modelIdentifier)
        self.slave.instantiate()
        if fmi == 2:
            self.slave.setupExperiment(tolerance=tolerance, startTime=0.0)
            self.slave.enterInitializationMode()
        else:
            self.slave.enterInitializationMode(tolerance=tolerance, startTime=0.0)
        for name, value in (parameters or {}).items():
            self.set([self.references[name]], [value])
        self.slave.exitInitializationMode()
        self.t = 0.0

    def set(self, references: list[int], values: list[float]) -> None:
        (self.slave.setReal if self.fmi == 2 else self.slave.setFloat64)(references, values)

    def values(self) -> list[float]:
        return (self.slave.getReal if self.fmi == 2 else self.slave.getFloat64)(self.read)

    def step(self) -> list[float]:
        self.slave.doStep(self.t, STEP)
        self.t += STEP
        return self.values()

    def steps(self, n: int) -> np.ndarray:
        return np.array([self.step() for _ in range(n)])

    def state_functions(self):
        s = self.slave
        return ((s.getFMUstate, s.setFMUstate, s.freeFMUstate, s.serializeFMUstate,
                 s.deSerializeFMUstate) if self.fmi == 2 else
                (s.getFMUState, s.setFMUState, s.freeFMUState, s.serializeFMUState,
                 s.deserializeFMUState))


@pytest.mark.parametrize("fmi", [2, 3])
def test_a_restored_state_repeats_the_run_that_saved_it(fmi, fmu_of):
    """Co-Simulation across the ball's bounces (FMI 2) and the orifices' torn loop: the
    continuation from the state, from the state restored in the same instance and from
    its serialised bytes read into a new instance are identical to the last bit."""
    model = BALL if fmi == 2 else ORIFICES
    fmu = fmu_of(model, fmi)
    assert validate_fmu(str(fmu)) == []
    first = Instance(fmu, fmi)
    get, put, free, serialize, deserialize = first.state_functions()
    first.steps(40)
    saved, t1 = get(), first.t
    continued = first.steps(120)
    assert np.ptp(continued[:, 0]) > 0  # it moves on after the state
    first.t = t1
    put(saved)
    again = first.steps(120)
    data = serialize(saved)
    free(saved)
    second = Instance(fmu, fmi)
    _, put_second, free_second, _, deserialize_second = second.state_functions()
    restored = deserialize_second(data)
    put_second(restored)
    free_second(restored)
    second.t = t1
    elsewhere = second.steps(120)
    np.testing.assert_array_equal(again, continued)
    np.testing.assert_array_equal(elsewhere, continued)
    if fmi == 2:  # the ball bounced after the state: its events were restored with it
        bounces = first.references["bounces"]
        assert continued[-1, first.read.index(bounces)] > continued[0, first.read.index(
            bounces)]


def test_a_state_of_another_fmu_is_refused(fmu_of, capfd):
    from fmpy.fmi1 import FMICallException
    ball, orifices = Instance(fmu_of(BALL), 2), Instance(fmu_of(ORIFICES), 2)
    data = ball.state_functions()[3](ball.state_functions()[0]())
    with pytest.raises(FMICallException):
        orifices.state_functions()[4](data)
    assert "is not one of this FMU's" in capfd.readouterr().out


@pytest.mark.parametrize("fmi", [2, 3])
def test_model_exchange_state_restores_time_states_and_discrete_values(fmi, fmu_of):
    """Model Exchange (the ball in FMI 2, counting a bounce; the orifices in FMI 3): after
    the state, a new time and new states and a round of events; restoring gives back every
    value."""
    fmu = fmu_of(BALL if fmi == 2 else ORIFICES, fmi)
    description = read_model_description(str(fmu))
    kind = FMU2Model if fmi == 2 else FMU3Model
    guid = description.guid if fmi == 2 else description.instantiationToken
    model = kind(guid=guid, unzipDirectory=_unzipped(fmu),
                 modelIdentifier=description.modelExchange.modelIdentifier)
    every = [v.valueReference for v in description.modelVariables if v.name != "time"]
    get_values = model.getReal if fmi == 2 else model.getFloat64
    get_state, set_state, update = (
        (model.getFMUstate, model.setFMUstate, model.newDiscreteStates) if fmi == 2 else
        (model.getFMUState, model.setFMUState, model.updateDiscreteStates))
    model.instantiate()
    if fmi == 2:
        model.setupExperiment(startTime=0.0)
    model.enterInitializationMode()
    model.exitInitializationMode()
    model.enterContinuousTimeMode()
    n = description.numberOfContinuousStates
    buffer = (ctypes.c_double * n)()
    model.getContinuousStates(buffer, n)
    x = np.array(buffer)
    model.setTime(0.3)
    model.setContinuousStates((ctypes.c_double * n)(*(x * 0.5 + 1e5)), n)
    before = get_values(every)
    state = get_state()
    model.setTime(0.7)
    model.setContinuousStates((ctypes.c_double * n)(*(-x - 1.0)), n)
    model.enterEventMode()
    update()
    assert get_values(every) != before
    set_state(state)
    assert get_values(every) == before
    model.freeInstance()


@pytest.mark.parametrize("fmi", [2, 3])
def test_two_instances_interleaved_run_as_each_alone(fmi, fmu_of):
    """The orifices' torn loop in two instances at different supply pressures, stepped
    in turn: each gives to the last bit what it gives alone. At a loose tolerance (Newton's
    at a hundredth of it) the loop's solution depends on Newton's first guess, the
    instance's last solution, not the other instance's."""
    fmu = fmu_of(ORIFICES, fmi)
    pressures, tolerance = (100e5, 20e5), 1e-3
    alone = [Instance(fmu, fmi, {"P0": p}, tolerance).steps(60) for p in pressures]
    pair = [Instance(fmu, fmi, {"P0": p}, tolerance) for p in pressures]
    interleaved = [[], []]
    for _ in range(60):
        for k in (0, 1):
            interleaved[k].append(pair[k].step())
    assert not np.allclose(alone[0], alone[1])
    for k in (0, 1):
        np.testing.assert_array_equal(np.array(interleaved[k]), alone[k])
