"""Events against closed forms: a bouncing ball's impacts and apexes, a thermostat's
switching times (CVODE root finding, and the embedded loop within its step)."""
from __future__ import annotations

import math
import subprocess

import numpy as np
import pytest

from dynco.compiler import simulate
from dynco.compiler.api import read_csv
from dynco.compiler.targets.embedded.build import build_embedded
from tests.conftest import EXAMPLES

BALL = EXAMPLES / "events" / "bouncing_ball.yaml"
THERMOSTAT = EXAMPLES / "events" / "thermostat.yaml"
G, E, H0 = 9.81, 0.8, 1.0
TAU, T_AMB, DT, T_ON, T_OFF, T0, T_STOP = 600.0, 278.15, 30.0, 292.15, 294.15, 288.15, 7200.0


def _event_rows(result) -> np.ndarray:
    """Index i of each event: rows i (just before) and i + 1 (just after) share a time."""
    return np.flatnonzero(np.diff(result.time) == 0)


def test_bouncing_ball_impacts_and_apexes_match_the_closed_form():
    res = simulate(BALL, rtol=1e-8, atol=1e-10)
    events = _event_rows(res)
    impacts = events[res.bounces[events + 1] != res.bounces[events]]
    apexes = events[res.apex[events + 1] != res.apex[events]]
    # impact k at t1 (1 + 2e + ... + 2e^k), speed sqrt(2 g h0) e^k; apex k at h0 e^(2k)
    t1, v1 = math.sqrt(2 * H0 / G), math.sqrt(2 * G * H0)
    k = np.arange(len(impacts))
    exact_times = t1 * (1 + 2 * np.array([sum(E ** j for j in range(1, n + 1)) for n in k]))
    assert len(impacts) == 6 and len(apexes) == 6  # in 3 s
    np.testing.assert_allclose(res.time[impacts], exact_times, rtol=0, atol=1e-6)
    np.testing.assert_allclose(res.v[impacts], -v1 * E ** k, rtol=1e-6)        # just before
    np.testing.assert_allclose(res.v[impacts + 1], v1 * E ** (k + 1), rtol=1e-6)  # just after
    np.testing.assert_allclose(res.h[impacts], 0, atol=1e-9)
    np.testing.assert_allclose(res.apex[apexes + 1], H0 * E ** (2 * (k + 1)), rtol=1e-6)
    np.testing.assert_allclose(res.time[apexes], exact_times + v1 * E ** (k + 1) / G,
                               rtol=0, atol=1e-6)


def _switching_times(n: int) -> np.ndarray:
    """Heating from T0 to T_off, then cooling to T_on and heating to T_off alternately."""
    first = TAU * math.log((T_AMB + DT - T0) / (T_AMB + DT - T_OFF))
    cooling = TAU * math.log((T_OFF - T_AMB) / (T_ON - T_AMB))
    heating = TAU * math.log((T_AMB + DT - T_ON) / (T_AMB + DT - T_OFF))
    return first + np.array([(k + 1) // 2 * cooling + k // 2 * heating for k in range(n)])


def test_thermostat_switches_at_the_closed_form_times_and_stops_exactly():
    res = simulate(THERMOSTAT, rtol=1e-11, atol=1e-9)
    events = _event_rows(res)
    switches = events[res.heat[events + 1] != res.heat[events]]
    np.testing.assert_allclose(res.time[switches], _switching_times(len(switches)),
                               rtol=0, atol=1e-4)
    assert len(switches) == 88
    np.testing.assert_array_equal(res.heat[switches + 1], 1 - res.heat[switches])
    np.testing.assert_allclose(res.T[switches], np.where(res.heat[switches] == 1, T_OFF, T_ON),
                               atol=1e-6)
    assert res.time[-1] == T_STOP and res.time[-2] == T_STOP  # the stop event's two rows


def test_embedded_thermostat_switches_within_one_step_of_the_closed_form(tmp_path):
    build = build_embedded(THERMOSTAT, tmp_path / "out", measure=False)
    dt = build.options.dt
    csv = tmp_path / "run.csv"
    subprocess.run([str(build.host), "--every", "1", "--output", str(csv)], check=True)
    res = read_csv(csv)
    switched = np.flatnonzero(np.diff(res.heating)) + 1   # first step in the new mode
    assert len(switched) >= 87  # each one up to a step late: 87 or 88 by t_stop
    previous_time, previous_T, heat = 0.0, T0, 1.0
    for row in switched:
        # from the loop's own state at the last switching, the closed form's crossing
        target, limit = (T_OFF, T_AMB + DT) if heat == 1 else (T_ON, T_AMB)
        crossing = previous_time + TAU * math.log((limit - previous_T) / (limit - target))
        assert crossing <= res.time[row] < crossing + dt + 1e-6
        previous_time, previous_T, heat = res.time[row], res.T[row], res.heating[row]
    held = res.time >= T_STOP
    assert held.any() and np.ptp(res.T[held]) == 0  # stopped at the first step past t_stop
    assert res.time[held][0] == pytest.approx(T_STOP)


def test_thermostat_at_its_declared_tolerance_adds_no_error_at_its_events():
    """At the example's rtol 1e-8 the 88 switchings drift from the closed form by about
    3e-4 s each (7.6e-4 K at t_stop): one segment's own integration error, which a fresh
    start of CVODE between the same thresholds makes alike. The events add none: the
    temperature at every switching is its threshold, and every heating (cooling) segment
    from the same threshold takes the same time, to the 1e-5 s by which CVODE's first
    step (chosen from the distance to the next output time) varies."""
    res = simulate(THERMOSTAT)
    events = _event_rows(res)
    switches = events[res.heat[events + 1] != res.heat[events]]
    assert len(switches) == 88
    np.testing.assert_allclose(res.T[switches], np.where(res.heat[switches] == 1, T_OFF, T_ON),
                               rtol=0, atol=1e-9)
    durations = np.diff(res.time[switches])
    exact = np.diff(_switching_times(len(switches)))
    # one segment's error: a few local tolerances rtol |T| over the rate |T'| >= 14 K/600 s
    bound = 5 * 1e-8 * T_OFF / ((T_AMB + DT - T_OFF) / TAU)
    np.testing.assert_allclose(durations, exact, rtol=0, atol=bound)
    cooling, heating = durations[0::2], durations[1::2]
    assert np.ptp(cooling) < 0.05 * bound and np.ptp(heating) < 0.05 * bound
