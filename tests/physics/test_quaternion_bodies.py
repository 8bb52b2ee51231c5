"""Quaternion (Euler-parameter) orientation: a free body with a full inertia tensor in
torque-free motion (its invariants), and the heavy top on a spherical joint against the
Euler-angle top and against scipy on the quaternion equations written out here, over a
run through the vertical, where the z-x-z Euler angles are singular."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from dynco.compiler import simulate
from dynco.compiler.cli import main
from tests.conftest import MODELS

RIGID = MODELS / "rigid"
MGL, I1, I3 = 20.0, 5.0, 1.0


def attitude(e: np.ndarray) -> np.ndarray:
    """Rotation matrices (body -> world) of the rows of e, normalised."""
    e = e / np.linalg.norm(e, axis=1, keepdims=True)
    e0, e1, e2, e3 = e.T
    return np.stack([
        np.stack([1 - 2 * (e2**2 + e3**2), 2 * (e1 * e2 - e0 * e3), 2 * (e1 * e3 + e0 * e2)], -1),
        np.stack([2 * (e1 * e2 + e0 * e3), 1 - 2 * (e1**2 + e3**2), 2 * (e2 * e3 - e0 * e1)], -1),
        np.stack([2 * (e1 * e3 - e0 * e2), 2 * (e2 * e3 + e0 * e1), 1 - 2 * (e1**2 + e2**2)], -1),
    ], 1)


def quaternion_rate(e: np.ndarray, w: np.ndarray) -> np.ndarray:
    """e' = 1/2 e (x) (0, w): the Hamilton product written out."""
    e0, v = e[0], e[1:]
    return 0.5 * np.concatenate([[-v @ w], e0 * w + np.cross(v, w)])


def states(res, *names: str) -> np.ndarray:
    return np.stack([res[n] for n in names], axis=1)


def test_free_body_keeps_energy_momentum_and_an_orthonormal_attitude():
    res = simulate(RIGID / "free_body_quaternion.yaml")
    mass, cg = 2.5, np.array([0.05, -0.02, 0.03])
    inertia = np.array([[0.30, 0.06, -0.08], [0.06, 0.25, 0.10], [-0.08, 0.10, 0.36]])
    e = states(res, "e0", "e1", "e2", "e3")
    rotation = attitude(e)
    omega = states(res, "wx", "wy", "wz")
    cg_velocity = states(res, "vx", "vy", "vz") + np.cross(omega, cg)  # body components
    energy = 0.5 * mass * (cg_velocity**2).sum(1) + 0.5 * np.einsum(
        "ni,ij,nj->n", omega, inertia, omega)
    world_cg = states(res, "x", "y", "z") + np.einsum("nij,j->ni", rotation, cg)
    momentum = np.einsum("nij,nj->ni", rotation, omega @ inertia) + mass * np.cross(
        world_cg, np.einsum("nij,nj->ni", rotation, cg_velocity))
    assert np.ptp(energy) / energy[0] < 1e-9
    assert np.abs(momentum - momentum[0]).max() / np.linalg.norm(momentum[0]) < 1e-8
    linear = np.einsum("nij,nj->ni", rotation, cg_velocity)
    assert np.abs(linear - linear[0]).max() < 1e-8  # the cg moves on a straight line
    assert np.abs(np.einsum("nki,nkj->nij", rotation, rotation) - np.eye(3)).max() < 1e-12
    assert np.abs(np.linalg.norm(e, axis=1) - 1).max() < 1e-9  # the norm is kept, unforced
    assert rotation[:, 2, 2].min() < -0.9 and rotation[:, 2, 2].max() > 0.9  # it tumbles


def quaternion_top(times: np.ndarray, e_start, w_start) -> np.ndarray:
    """(e, w) of the top on its fixed point: Euler's equations with the gravity torque
    l e3 x (R^T (0, 0, -M g)) and e' = 1/2 e (x) (0, w), by DOP853."""
    inertia = np.array([I1, I1, I3])

    def rhs(t, y):
        e, w = y[:4], y[4:]
        down = attitude(e[None])[0].T @ np.array([0.0, 0.0, -MGL])
        torque = np.cross([0.0, 0.0, 1.0], down)
        return np.concatenate([quaternion_rate(e, w),
                               (torque - np.cross(w, inertia * w)) / inertia])
    done = solve_ivp(rhs, (0, times[-1]), np.concatenate([e_start, w_start]), method="DOP853",
                     t_eval=times, rtol=1e-12, atol=1e-13)
    return done.y.T


def test_quaternion_top_matches_the_euler_angle_top():
    quaternion, euler = (simulate(RIGID / f"{name}.yaml")
                         for name in ("heavy_top_quaternion", "heavy_top"))
    for name in ("tilt_angle", "wx", "wy", "wz", "energy"):
        np.testing.assert_allclose(quaternion[name], euler[name], rtol=0, atol=5e-7)
    axis = attitude(states(quaternion, "e0", "e1", "e2", "e3"))[:, :, 2]
    euler_axis = np.stack([np.sin(euler.psi) * np.sin(euler.theta),
                           -np.cos(euler.psi) * np.sin(euler.theta), np.cos(euler.theta)], 1)
    assert np.abs(axis - euler_axis).max() < 1e-6


UPRIGHT_SPIN, NUDGE = 50.0, 1.5


def upright_top(tmp_path: Path, name: str) -> Path:
    """A top of `name` started with its axis vertical and a transverse rate of NUDGE."""
    text = (RIGID / f"{name}.yaml").read_text()
    text = text.replace("tilt:  {value: 0.3", "tilt:  {value: 0")
    text = text.replace("wx: {frame: top, angular_velocity: x, start: 0",
                        f"wx: {{frame: top, angular_velocity: x, start: {NUDGE}")
    path = tmp_path / f"{name}.yaml"
    path.write_text(text)
    return path


def test_top_through_the_vertical_with_quaternions(tmp_path, capsys):
    """Started upright (h3 = I3 w3): the axis loops out and back through the vertical each
    nutation. The Euler-angle top cannot even start there; the quaternion top follows
    scipy's quaternion equations through every pass."""
    assert main(["check", str(upright_top(tmp_path, "heavy_top"))]) == 2
    assert "singular at the start" in capsys.readouterr().err
    res = simulate(upright_top(tmp_path, "heavy_top_quaternion"))
    reference = quaternion_top(res.time, [1.0, 0, 0, 0], [NUDGE, 0, UPRIGHT_SPIN])
    e = states(res, "e0", "e1", "e2", "e3")
    np.testing.assert_allclose(e, reference[:, :4], rtol=0, atol=1e-6)
    np.testing.assert_allclose(states(res, "wx", "wy", "wz"), reference[:, 4:], rtol=0, atol=1e-5)
    later = res.time > 1.0
    passes = np.nonzero(later[1:-1] & (res.tilt_angle[1:-1] < res.tilt_angle[:-2])
                        & (res.tilt_angle[1:-1] <= res.tilt_angle[2:]))[0]
    assert len(passes) >= 5 and res.tilt_angle[1:-1][passes].max() < 2e-3  # back through
    assert res.tilt_angle.max() > 0.05
    assert np.ptp(res.energy) / res.energy[0] < 1e-8
    assert np.abs(res.quaternion_length - 1).max() < 1e-9
