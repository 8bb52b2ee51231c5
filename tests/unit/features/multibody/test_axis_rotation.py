"""A rotation about a skewed fixed axis, `{axis: [ax, ay, az], angle: q}`, against the same
rotation written as elementary steps R_z(a) R_y(-b) R_x(q) R_y(b) R_z(-a), where the axis
has azimuth a and elevation b, each followed by a further step: the same mass matrix and
forces at several states."""
from __future__ import annotations

import numpy as np
import pytest

from dynco.dsl import load_model_file
from tests.conftest import assert_check_fails_at
from tests.multibody_helpers import close, evaluate_mass_system

PENDULUM = """
model: SkewedPendulum
parameters:
  g: {value: 9.81, unit: m/s^2}
multibody:
  gravity: [0, 0, -g]
  coordinates: {q: 0.3, p: 0.2}
  speeds:
    u: {rate_of: q, start: 0.7}
    w: {rate_of: p, start: -0.4}
  frames:
    arm: {rotate: ROTATION}
    hand: {parent: arm, translate: [0.5, 0.1, -0.2], rotate: [{axis: [0, 2, 1], angle: p}]}
  bodies:
    arm: {mass: 1.5, cg: [0.3, -0.1, 0.2], inertia: [[0.05, 0.01, 0], [0.01, 0.04, 0.005], [0, 0.005, 0.03]]}
    hand: {mass: 0.7, cg: [0.1, 0.05, 0], inertia: [0.01, 0.02, 0.015]}
"""
AXIS = np.array([1.0, 2.0, 2.0])
AZIMUTH = np.arctan2(AXIS[1], AXIS[0])
ELEVATION = np.arctan2(AXIS[2], np.hypot(AXIS[0], AXIS[1]))


def model(rotation: str, write_model):
    return load_model_file(write_model(PENDULUM.replace("ROTATION", rotation)))


@pytest.mark.parametrize("state", [{"q": 0.3, "p": 0.2, "u": 0.7, "w": -0.4},
                                   {"q": -1.2, "p": 2.0, "u": -2.0, "w": 1.5}])
def test_skewed_axis_is_the_elementary_steps(state, write_model):
    skewed = model("[{axis: [1, 2, 2], angle: q}, y: 0.5*p]", write_model)
    a, b = float(AZIMUTH), float(ELEVATION)
    steps = model(f"[z: {a!r}, y: {-b!r}, x: q, y: {b!r}, z: {-a!r}, y: 0.5*p]", write_model)
    mass, forces = evaluate_mass_system(skewed, state)
    mass_ref, forces_ref = evaluate_mass_system(steps, state)
    assert close(mass, mass_ref, 1e-12) and close(forces, forces_ref, 1e-12)
    assert np.abs(forces).max() > 0.1


def test_zero_axis_is_located(write_model, capsys):
    path = write_model(PENDULUM.replace("ROTATION", "[{axis: [0, 0, 0], angle: q}]"))
    assert_check_fails_at(path, "    arm: {rotate:", "rotation axis of frame arm is [0, 0, 0]",
                          capsys)
