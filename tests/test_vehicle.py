"""The vehicle models: equilibrium, a linear free response against the matrix
exponential of the textbook quarter-car equations, and the symmetry of a straight drive."""
from __future__ import annotations

import numpy as np
from scipy.linalg import expm

from dynco.compiler import simulate
from tests.conftest import EXAMPLES, MODELS

QUARTER = MODELS / "vehicle" / "quarter_car.yaml"
M_B, M_W, K_S, K_T, D, D_T = 350.0, 45.0, 2.2e4, 2.2e5, 1.2e3, 50.0


def test_quarter_car_rests_in_its_static_equilibrium():
    res = simulate(QUARTER, params={"x_bump": 1e6})
    assert np.abs(res.z_body).max() < 1e-9 and np.abs(res.z_wheel).max() < 1e-9


def test_quarter_car_free_response_is_the_linear_two_mass_oscillator():
    # a 1 mm bump, symmetric damper, no progression: the textbook linear quarter car
    params = {"h_bump": 1e-3, "d_reb": D, "s_prog": 1e3}
    res = simulate(QUARTER, params=params)
    stiffness = np.array([[K_S, -K_S], [-K_S, K_S + K_T]])
    damping = np.array([[D, -D], [-D, D + D_T]])
    mass_inv = np.diag([1 / M_B, 1 / M_W])
    a = np.block([[np.zeros((2, 2)), np.eye(2)], [-mass_inv @ stiffness, -mass_inv @ damping]])
    states = np.stack([res.z_body, res.z_wheel, res.w_body, res.w_wheel], axis=1)
    after = np.searchsorted(res.time, 0.5)  # the bump is over at 5.6 m / 15 m/s
    predicted = np.array([expm(a * (t - res.time[after])) @ states[after]
                          for t in res.time[after:]])
    assert np.abs(res.tyre_load).min() > 0
    assert np.abs(predicted - states[after:]).max() < 1e-6 * np.abs(states[after:]).max()


def test_straight_drive_stays_straight():
    # the obstacle spans both tracks; the random profile (off here) differs left and right
    res = simulate(EXAMPLES / "vehicle" / "obstacle.yaml", stop_time=1.5,
                   params={"car.a_rough": 0})
    assert np.abs(res["car.y"]).max() < 1e-9 and np.abs(res["car.yaw"]).max() < 1e-9
    assert res.Fz_front_left.max() > 1.5 * res.Fz_front_left[0]  # the obstacle is felt


def test_lane_change_moves_one_lane_over():
    res = simulate(EXAMPLES / "vehicle" / "lane_change.yaml")
    assert 3.0 < res.y[-1] < 4.5
    assert abs(res.yaw_rate[-1]) < 1e-3
