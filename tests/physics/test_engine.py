"""The Fleury et al. engine on its water-brake dynamometer (examples/engine/engine.yaml):
physical properties, the closed forms written here from the model's laws (the paper gives
no numbers to compare with: examples/engine/README.md)."""
from __future__ import annotations

import math

import numpy as np
import pytest

from dynco.compiler import simulate
from tests.conftest import EXAMPLES

MODEL = EXAMPLES / "engine" / "engine.yaml"
SPEED_TRACKING = {"mode": 0, "t_r0": 5, "t_r1": 25, "t_a": 10, "da": math.radians(10),
                  "w_e": 300}
# the model's parameters, for the closed forms
P0, T0, R, K = 101325.0, 300.0, 287.0, 1.4
CD, D_TH, A_LEAK = 0.8, 0.030, 2e-6
N_CYL, V_CYL, ETA_V = 6, 2e-3, 0.85


def throttle_area(a):
    return math.pi * D_TH**2 / 16 * (3 - 2 * np.cos(a) - np.cos(2 * a)) + A_LEAK


def subsonic(pr):
    return pr ** (1 / K) * np.sqrt(2 * K / (K - 1) * (1 - pr ** ((K - 1) / K)))


CHOKED = math.sqrt(K) * (2 / (K + 1)) ** ((K + 1) / (2 * (K - 1)))
CRITICAL = (2 / (K + 1)) ** (K / (K - 1))


def at(res, t: float) -> int:
    return int(np.argmin(abs(res.time - t)))


@pytest.fixture(scope="module")
def torque_case():
    return simulate(MODEL)


def test_the_flow_function_joins_smoothly_at_the_critical_ratio():
    """Subsonic (eq. 2) meets choked (eq. 3) with equal value, and the subsonic branch's
    maximum is there (its slope vanishes), so the event changes no value."""
    assert subsonic(CRITICAL) == pytest.approx(CHOKED, rel=1e-12)
    h = 1e-6
    slope = (subsonic(CRITICAL + h) - subsonic(CRITICAL - h)) / (2 * h)
    assert abs(slope) < 1e-5


def test_choked_manifold_pressure_is_the_mass_balance_closed_form(torque_case):
    """At the steady state before the ramp the flow is choked: the throttle passes a mass
    flow independent of P, and P is where the cylinders draw it,
    P = m_at 4 pi R T / (N w V eta_v)."""
    i = at(torque_case, 9.9)
    p, w, a = torque_case.P[i], torque_case.w[i], torque_case.a[i]
    assert p / P0 < CRITICAL
    m_at = CD * throttle_area(a) * P0 / math.sqrt(R * T0) * CHOKED
    closed = m_at * 4 * math.pi * R * T0 / (N_CYL * w * V_CYL * ETA_V)
    assert p == pytest.approx(closed, rel=1e-6)


def test_subsonic_manifold_balances_after_the_ramp(torque_case):
    """After the ramp the manifold is above the critical ratio (the branch switched at an
    event) and the subsonic throttle flow equals the cylinders' flow."""
    i = at(torque_case, 27.9)
    p, w, a = torque_case.P[i], torque_case.w[i], torque_case.a[i]
    assert p / P0 > CRITICAL
    m_at = CD * throttle_area(a) * P0 / math.sqrt(R * T0) * subsonic(p / P0)
    m_ap = N_CYL * w * p * V_CYL * ETA_V / (4 * math.pi * R * T0)
    assert m_at == pytest.approx(m_ap, rel=1e-4)  # still settling: P' ~ 1e-5 relative


def test_torque_tracking_holds_the_set_point_and_the_paper_trends(torque_case):
    res = torque_case
    before, after_ramp, after_step = at(res, 9.9), at(res, 27.9), at(res, 39.9)
    for i in (before, after_ramp, after_step):
        assert res.load_torque[i] == pytest.approx(res.T_ref[i], abs=0.5)
        assert res.engine_torque[i] == pytest.approx(res.load_torque[i], abs=0.5)
    # the paper's case 1: over the ramp the speed falls, the manifold pressure and the
    # water level rise, the valve closes; after the throttle opens the speed rises
    assert res.w[after_ramp] < res.w[before] - 20
    assert res.P[after_ramp] > res.P[before] and res.Dh[after_ramp] > res.Dh[before]
    assert res.valve[after_ramp] < res.valve[before]
    assert res.w[after_step] > res.w[after_ramp] + 20


def test_speed_tracking_settles_on_the_set_point():
    res = simulate(MODEL, params=SPEED_TRACKING, stop_time=30.0)
    assert res.w[at(res, 4.9)] * 30 / math.pi == pytest.approx(2100, abs=2)  # settling
    assert res.w[at(res, 29.9)] * 30 / math.pi == pytest.approx(2400, abs=0.5)
    during = (res.time > 10) & (res.time < 14)
    deviation = np.max(np.abs(res.w - res.w_ref)[during]) * 30 / math.pi
    assert 20 < deviation < 150  # the paper: the PID allows about 100 rpm


def test_anti_windup_keeps_the_integrator_bounded():
    """A speed the engine cannot reach saturates the valve open (y = 1). Back-calculation
    holds the integral where der(I) = e/ti + (y - v)/(kp Ni ti) = 0 with v = kp (e + I)
    (the derivative filter settled), I = 1/kp + (Ni - 1) e; without it (Ni huge) the
    integral winds up by the integral of e/ti."""
    unreachable = {"mode": 0, "n_ref0": 600, "n_ref1": 600, "w_e": 300, "t_a": 100}
    bounded = simulate(MODEL, params=unreachable, stop_time=20.0)
    wound = simulate(MODEL, params={**unreachable, "pid.Ni": 1e9}, stop_time=20.0)
    late = bounded.time > 1
    assert np.all(bounded.valve[late] == pytest.approx(1.0, abs=1e-12))
    e = (600 - bounded.w) / 300
    held = 1 / 1.2 + (0.9 - 1) * e
    np.testing.assert_allclose(bounded["pid.I"][bounded.time > 15], held[bounded.time > 15],
                               atol=2e-3)
    wound_up = wound["pid.I"][0] + np.concatenate(
        [[0], np.cumsum(np.diff(wound.time) * ((600 - wound.w[1:]) / 300) / 1.5)])
    np.testing.assert_allclose(wound["pid.I"][late], wound_up[late], rtol=2e-2)
    assert wound["pid.I"][-1] > 5 * bounded["pid.I"][-1]
