"""Long runs of conservative multibody models on CVODE: energy and angular momentum,
computed here from the states with their textbook formulas, stay constant."""
from __future__ import annotations

import numpy as np

from dynco.compiler import simulate
from tests.unit.features.multibody.test_mechanics_kane import planar_chain_dynco

RTOL = 1e-12
INERTIA = np.diag([1.0, 2.0, 3.0])

SPINNING_BODY = """
model: IntermediateAxis
doc: torque-free body spun about its intermediate axis (the Dzhanibekov flip)
multibody:
  coordinates: {psi: 0, theta: 0, phi: 1.5707963267948966}
  speeds:
    wx: {frame: body, angular_velocity: x, start: 1e-3}
    wy: {frame: body, angular_velocity: y, start: 2.0}
    wz: {frame: body, angular_velocity: z, start: 1e-3}
  frames:
    body: {rotate: [z: psi, y: theta, x: phi]}
  bodies:
    body: {mass: 1, inertia: [1, 2, 3]}
experiment: {stop_time: 40, rtol: 1e-11, atol: 1e-12, output_interval: 0.01}
"""


def rotation_zyx(psi: float, theta: float, phi: float) -> np.ndarray:
    cz, sz, cy, sy, cx, sx = (np.cos(psi), np.sin(psi), np.cos(theta), np.sin(theta),
                              np.cos(phi), np.sin(phi))
    rz = np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]])
    ry = np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]])
    rx = np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]])
    return rz @ ry @ rx


def test_intermediate_axis_flips_and_conserves_energy_and_momentum(write_model):
    res = simulate(write_model(SPINNING_BODY))
    omega = np.stack([res.wx, res.wy, res.wz], axis=1)
    energy = 0.5 * np.einsum("ij,jk,ik->i", omega, INERTIA, omega)
    momentum = np.array([rotation_zyx(a, b, c) @ INERTIA @ w
                         for a, b, c, w in zip(res.psi, res.theta, res.phi, omega)])
    assert res.wy.min() < -1.9 and res.wy.max() > 1.9  # it does flip
    assert np.abs(energy / energy[0] - 1).max() < 1e-8
    assert np.abs(momentum - momentum[0]).max() / np.linalg.norm(momentum[0]) < 1e-8


def test_chain_conserves_energy():
    lengths, masses, inertias = [0.8, 0.6, 0.5, 0.4], [1.0, 0.8, 0.6, 0.5], [0.05, 0.03, 0.02, 0.01]
    model = planar_chain_dynco(lengths, masses, inertias, starts=[0.4, 0.8, 1.2, 1.6])
    res = simulate(model, stop_time=10.0, rtol=RTOL, atol=1e-12, output_interval=0.01)
    absolute = np.cumsum(np.stack([res[f"q{i + 1}"] for i in range(4)]), axis=0)
    rates = np.cumsum(np.stack([res[f"u{i + 1}"] for i in range(4)]), axis=0)
    energy = np.zeros_like(res.time)
    joint = np.zeros((2, len(res.time)))
    joint_velocity = np.zeros((2, len(res.time)))
    for i, (length, mass, inertia) in enumerate(zip(lengths, masses, inertias)):
        direction = np.array([np.cos(absolute[i]), np.sin(absolute[i])])
        normal = np.array([-np.sin(absolute[i]), np.cos(absolute[i])])
        centre = joint + length / 2 * direction
        velocity = joint_velocity + length / 2 * rates[i] * normal
        energy += 0.5 * mass * (velocity ** 2).sum(axis=0) + 0.5 * inertia * rates[i] ** 2
        energy += mass * 9.81 * centre[1]
        joint = joint + length * direction
        joint_velocity = joint_velocity + length * rates[i] * normal
    assert np.ptp(energy) < 1e-8 * np.abs(energy).max()

