"""A bead sliding on a rod that turns: a sliding joint in a rotating frame, where the
Coriolis acceleration 2 w x r' enters, against KanesMethod and the closed forms."""
from __future__ import annotations

import numpy as np
import pytest
from sympy.physics import mechanics as me

from dynco.compiler import simulate
from dynco.dsl import load_model_file
from tests.multibody_helpers import close, evaluate_mass_system
from tests.test_mechanics_kane import RNG, kane_numeric

M_BEAD, J_ROD, I_BEAD = 0.3, 0.05, 1e-4

FREE_ROD = f"""
model: BeadOnFreeRod
doc: the rod turns freely about the vertical; no gravity in the plane
parameters:
  m: {{value: {M_BEAD}, unit: kg}}
  J: {{value: {J_ROD}, unit: kg*m^2}}
  Ib: {{value: {I_BEAD}, unit: kg*m^2}}
multibody:
  coordinates: {{theta: 0, r: 0.2}}
  speeds:
    w: {{rate_of: theta, start: 2.0}}
    u: {{rate_of: r}}
  frames:
    rod: {{rotate: [z: theta]}}
    bead: {{parent: rod, translate: [r, 0, 0]}}
  bodies:
    rod: {{mass: 1, inertia: [J, J, J]}}
    bead: {{mass: m, inertia: [Ib, Ib, Ib]}}
experiment: {{stop_time: 1, rtol: 1e-11, atol: 1e-12, output_interval: 0.01}}
"""

SPUN_ROD = """
model: BeadOnSpunRod
doc: the rod's rotation is prescribed, W t
parameters:
  W: {value: 3.0, unit: rad/s}
multibody:
  coordinates: {r: 0.2}
  speeds:
    u: {rate_of: r}
  frames:
    rod: {rotate: [z: W*time]}
    bead: {parent: rod, translate: [r, 0, 0]}
  bodies:
    bead: {mass: 0.3, inertia: [1e-4, 1e-4, 1e-4]}
experiment: {stop_time: 1, rtol: 1e-11, atol: 1e-12, output_interval: 0.01}
"""


def free_rod_kane():
    q, u = me.dynamicsymbols("theta r"), me.dynamicsymbols("w u")
    frame_n = me.ReferenceFrame("N")
    rod = frame_n.orientnew("R", "Axis", (q[0], frame_n.z))
    rod.set_ang_vel(frame_n, u[0] * frame_n.z)
    axis = me.Point("O")
    axis.set_vel(frame_n, 0)
    bead = axis.locatenew("P", q[1] * rod.x)
    bead.set_vel(rod, u[1] * rod.x)
    bead.v1pt_theory(axis, frame_n, rod)
    bodies = [me.RigidBody("rod", axis, rod, 1, (me.inertia(rod, J_ROD, J_ROD, J_ROD), axis)),
              me.RigidBody("bead", bead, rod, M_BEAD,
                           (me.inertia(rod, I_BEAD, I_BEAD, I_BEAD), bead))]
    kane = me.KanesMethod(frame_n, q, u, kd_eqs=[qi.diff() - ui for qi, ui in zip(q, u)])
    kane.kanes_equations(bodies, [])
    return kane, q, u


def test_free_rod_matches_kane(write_model):
    """The Coriolis force on the bead is all of the rod's generalized force,
    Q_theta = -2 m r u w."""
    model = load_model_file(write_model(FREE_ROD))
    kane, q, u = free_rod_kane()
    for _ in range(3):
        numbers = np.concatenate([RNG.uniform(-3, 3, 1), RNG.uniform(0.1, 1, 1),
                                  RNG.uniform(-4, 4, 2)])
        mass, forces = evaluate_mass_system(model, dict(zip(("theta", "r", "w", "u"), numbers)))
        kane_mass, kane_forces = kane_numeric(kane, dict(zip(list(q) + list(u), numbers)))
        assert close(mass, kane_mass) and close(forces, kane_forces)
        _, r, w, speed = numbers
        assert forces[0] == pytest.approx(-2 * M_BEAD * r * speed * w, rel=1e-12)


def test_free_rod_conserves_angular_momentum_and_energy(write_model):
    res = simulate(write_model(FREE_ROD))
    inertia = J_ROD + I_BEAD + M_BEAD * res.r**2
    momentum = inertia * res.w
    energy = 0.5 * inertia * res.w**2 + 0.5 * M_BEAD * res.u**2
    assert res.r[-1] > 2 * res.r[0]  # the bead is flung outwards
    assert np.abs(momentum / momentum[0] - 1).max() < 1e-8
    assert np.abs(energy / energy[0] - 1).max() < 1e-8


def test_bead_on_a_spun_rod_from_rest_follows_cosh(write_model):
    """r'' = W^2 r: r = r0 cosh(W t), r' = r0 W sinh(W t)."""
    res = simulate(write_model(SPUN_ROD))
    np.testing.assert_allclose(res.r, 0.2 * np.cosh(3.0 * res.time), rtol=1e-8)
    np.testing.assert_allclose(res.u, 0.6 * np.sinh(3.0 * res.time), rtol=1e-8, atol=1e-10)
