"""The vehicle models: equilibrium, a linear free response against the matrix
exponential of the textbook quarter-car equations, and the symmetry of a straight drive."""
from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp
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
    # at rtol 1e-10: the damper's switch restarts CVODE at every zero of the travel rate
    # (its branches are alike here), and at the model's 1e-8 each restart leaves wheel
    # speed errors of 1e-7 m/s, as large as those the bump itself leaves without events
    res = simulate(QUARTER, params=params, rtol=1e-10, atol=1e-11)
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


def single_track_lane_change(times):
    """y and yaw rate of the linear single-track model with the full vehicle's masses,
    static axle loads, slips (v_eps), tyre lags and sine steering (scipy)."""
    g, corner, m_b, l_f, l_r = 9.81, 22.0 + 20.0, 1350.0, 1.15, 1.55
    mass = m_b + 4 * corner
    yaw_inertia = 2300 + 4 * corner * 0.775**2 + 2 * corner * (l_f**2 + l_r**2) + 4 * 0.8
    front = 10 * (m_b * g * l_r / (l_f + l_r) + 2 * corner * g)   # C_y Fz per axle
    rear = 10 * (m_b * g * l_f / (l_f + l_r) + 2 * corner * g)
    vx, v_eps, sigma = 20.0, 0.5, 0.4

    def rhs(t, state):
        vy, r, yaw, _, f_front, f_rear = state
        steer = 0.025 * np.sin(2 * np.pi * (t - 1) / 2.5) if 1 < t < 3.5 else 0.0
        slip_front = (vx * steer - vy - l_f * r) / (vx + v_eps)
        slip_rear = -(vy - l_r * r) / (vx + v_eps)
        lag = (vx + v_eps) / sigma
        return [(f_front + f_rear) / mass - vx * r, (l_f * f_front - l_r * f_rear) / yaw_inertia,
                r, vx * np.sin(yaw) + vy * np.cos(yaw),
                lag * (front * slip_front - f_front), lag * (rear * slip_rear - f_rear)]
    done = solve_ivp(rhs, (0, times[-1]), np.zeros(6), method="DOP853", t_eval=times,
                     rtol=1e-10, atol=1e-10, max_step=1e-2)
    return done.y[3], done.y[1]


def test_lane_change_moves_one_lane_over():
    res = simulate(EXAMPLES / "vehicle" / "lane_change.yaml")
    y, yaw_rate = single_track_lane_change(res.time)
    # the single-track model has no roll, no load transfer and no roll rate in the
    # wheel-centre slips: 3.50 m against the full model's 3.67 m, 6 % of the yaw rate
    assert res.y[-1] == pytest.approx(y[-1], rel=0.06)
    assert np.abs(res.yaw_rate - yaw_rate).max() < 0.07 * np.abs(yaw_rate).max()
    assert res.y[-1] == pytest.approx(3.67294, abs=1e-4)  # regression: rtol 1e-10 gives 3.672944
    assert abs(res.yaw_rate[-1]) < 1e-3
