"""Units: values in other units reach the simulation converted to SI."""
from __future__ import annotations

import pytest

from dynco.compiler import simulate
from tests.unit.units.test_units import HELD_SPEED, SPRING


def test_values_in_other_units_are_converted_to_si(write_model):
    # omega = 2 rad/s: at t = pi/4 the mass passes through zero with speed omega * x0
    res = simulate(write_model(SPRING))
    assert res.x[0] == pytest.approx(0.1)
    assert res.x[-1] == pytest.approx(0.0, abs=1e-9)
    assert res.v[-1] == pytest.approx(-0.2, rel=1e-8)


def test_a_coefficient_with_a_unit_is_a_parameter(write_model):
    path = write_model("""
        model: Poly
        parameters:
          T: {value: 1, unit: s}
        states:
          x: {start: 0, unit: 1}
        equations:
          - T*der(x) = -2.0*(time/T)^7 + 7*(time/T)^6
        experiment: {stop_time: 1, rtol: 1e-10, atol: 1e-12}
        """)
    assert simulate(path).x[-1] == pytest.approx(-2 / 8 + 1, rel=1e-8)


def test_a_discrete_state_is_converted_to_si(write_model):
    assert simulate(write_model(HELD_SPEED)).x[-1] == pytest.approx(0.5, rel=1e-9)
