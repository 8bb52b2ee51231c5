"""Body-fixed speeds on a frame whose parent moves: the velocity and angular velocity of
the frame relative to its parent, resolved in the frame. dynco's M(y) and Q(y, z) of a
2-body chain against sympy.physics.mechanics' KanesMethod, derived independently here, at
random states: a 6-dof joint (Euler angles) and a spherical joint in quaternions on a
swinging link."""
from __future__ import annotations

import numpy as np
from sympy.physics import mechanics as me

from dynco.dsl import load_model_file
from tests.multibody_helpers import close, evaluate_mass_system
from tests.unit.features.multibody.test_mechanics_kane import kane_numeric

RNG = np.random.default_rng(20261215)
INERTIA_2 = ((0.30, 0.04, -0.02), (0.04, 0.22, 0.05), (-0.02, 0.05, 0.41))
CG_2 = (0.3, 0.1, -0.2)

HEADER = """
model: Chain
parameters:
  m1: {value: 1.3, unit: kg}
  m2: {value: 0.8, unit: kg}
  l1: {value: 0.9, unit: m}
  g: {value: 9.81, unit: m/s^2}
  T: {value: 0.7, unit: N*m}
multibody:
  gravity: [0, -g, 0]
"""
BODIES = """
  bodies:
    link1: {mass: m1, cg: [l1/2, 0, 0], inertia: [0.01, 0.05, 0.06]}
    link2:
      mass: m2
      cg: [0.3, 0.1, -0.2]
      inertia: [[0.30, 0.04, -0.02], [0.04, 0.22, 0.05], [-0.02, 0.05, 0.41]]
  forces:
    - {body: link2, torque: [T, 0, -T], in: link2, reaction: link1}
"""
FLOATING_JOINT = HEADER + """
  coordinates: {q1: 0.4, x: 0, y: 0, z: 0, psi: 0.1, theta: 0.2, phi: 0.3}
  speeds:
    u1: {rate_of: q1}
    vx: {frame: link2, velocity: x}
    vy: {frame: link2, velocity: y}
    vz: {frame: link2, velocity: z}
    wx: {frame: link2, angular_velocity: x}
    wy: {frame: link2, angular_velocity: y}
    wz: {frame: link2, angular_velocity: z}
  frames:
    link1: {rotate: [z: q1]}
    link2: {parent: link1, translate: [l1 + x, y, z], rotate: [z: psi, y: theta, x: phi]}
""" + BODIES
SPHERICAL_JOINT = HEADER + """
  coordinates: {q1: 0.4, e0: 1, e1: 0, e2: 0, e3: 0}
  speeds:
    u1: {rate_of: q1}
    wx: {frame: link2, angular_velocity: x}
    wy: {frame: link2, angular_velocity: y}
    wz: {frame: link2, angular_velocity: z}
  frames:
    link1: {rotate: [z: q1]}
    link2: {parent: link1, translate: [l1, 0, 0], rotate: [quaternion: [e0, e1, e2, e3]]}
""" + BODIES


def chain_kane(orient, offset, translation_speeds, q, u, kd):
    """The chain with link2 oriented by `orient(A)` and its origin at `offset` in link1;
    `u` = [u1, (vx, vy, vz,) wx, wy, wz], relative to link1, in link2's axes."""
    frame_n = me.ReferenceFrame("N")
    link1 = frame_n.orientnew("A", "Axis", (q[0], frame_n.z))
    link1.set_ang_vel(frame_n, u[0] * frame_n.z)
    link2 = orient(link1)
    w = u[-3:]
    link2.set_ang_vel(link1, w[0] * link2.x + w[1] * link2.y + w[2] * link2.z)
    origin = me.Point("O")
    origin.set_vel(frame_n, 0)
    centre1 = origin.locatenew("G1", 0.45 * link1.x)
    centre1.v2pt_theory(origin, frame_n, link1)
    joint = origin.locatenew("J", offset(link1))
    relative = sum((s * e for s, e in zip(translation_speeds, (link2.x, link2.y, link2.z))),
                   me.Vector(0))
    joint.set_vel(link1, relative)
    joint.v1pt_theory(origin, frame_n, link1)
    centre2 = joint.locatenew("G2", sum((c * e for c, e in zip(CG_2, (link2.x, link2.y, link2.z))),
                                         me.Vector(0)))
    centre2.v2pt_theory(joint, frame_n, link2)
    inertia2 = me.inertia(link2, INERTIA_2[0][0], INERTIA_2[1][1], INERTIA_2[2][2],
                          INERTIA_2[0][1], INERTIA_2[1][2], INERTIA_2[0][2])
    bodies = [me.RigidBody("b1", centre1, link1, 1.3, (me.inertia(link1, 0.01, 0.05, 0.06),
                                                      centre1)),
              me.RigidBody("b2", centre2, link2, 0.8, (inertia2, centre2))]
    torque = 0.7 * link2.x - 0.7 * link2.z
    loads = [(centre1, -1.3 * 9.81 * frame_n.y), (centre2, -0.8 * 9.81 * frame_n.y),
             (link2, torque), (link1, -torque)]
    kane = me.KanesMethod(frame_n, q, u, kd_eqs=kd(link1, link2))
    kane.kanes_equations(bodies, loads)
    return kane


def joint_kane(translation: bool):
    """link2 turned by z-y-x angles relative to link1, with (`translation`) its origin moved
    by x, y, z from link1's tip; speeds relative to link1 in link2's axes."""
    q = me.dynamicsymbols("q1 x y z psi theta phi" if translation else "q1 psi theta phi")
    u = me.dynamicsymbols("u1 vx vy vz wx wy wz" if translation else "u1 wx wy wz")
    moved = q[1:4] if translation else ()
    holder = {}

    def orient(link1):
        holder["link2"] = link2 = link1.orientnew("B", "Body", tuple(q[-3:]), "ZYX")
        holder["rates"] = link2.ang_vel_in(link1)
        return link2

    def offset(link1):
        return 0.9 * link1.x + sum((c * e for c, e in zip(moved, (link1.x, link1.y, link1.z))),
                                   me.Vector(0))

    def kd(link1, link2):
        velocity = sum((c.diff() * e for c, e in zip(moved, (link1.x, link1.y, link1.z))),
                       me.Vector(0))
        axes = (link2.x, link2.y, link2.z)
        return ([q[0].diff() - u[0]] + [velocity.dot(e) - s for e, s in zip(axes, u[1:-3])]
                + [holder["rates"].dot(e) - s for e, s in zip(axes, u[-3:])])
    return chain_kane(orient, offset, u[1:-3], q, u, kd), q, u


def test_floating_joint_on_a_moving_link_matches_kane(write_model):
    model = load_model_file(write_model(FLOATING_JOINT))
    kane, q, u = joint_kane(translation=True)
    names = ("q1", "x", "y", "z", "psi", "theta", "phi", "u1", "vx", "vy", "vz", "wx", "wy", "wz")
    for _ in range(3):
        numbers = np.concatenate([RNG.uniform(-1, 1, 7), RNG.uniform(-2, 2, 7)])
        mass, forces = evaluate_mass_system(model, dict(zip(names, numbers)))
        kane_mass, kane_forces = kane_numeric(kane, dict(zip(list(q) + list(u), numbers)))
        assert close(mass, kane_mass) and close(forces, kane_forces)


def quaternion_of_zyx(psi: float, theta: float, phi: float) -> np.ndarray:
    """The unit quaternion of turns by psi about z, theta about the new y, phi about x."""
    def turn(axis: int, angle: float) -> np.ndarray:
        e = np.zeros(4)
        e[0], e[1 + axis] = np.cos(angle / 2), np.sin(angle / 2)
        return e

    def product(a: np.ndarray, b: np.ndarray) -> np.ndarray:
        return np.concatenate([[a[0] * b[0] - a[1:] @ b[1:]],
                               a[0] * b[1:] + b[0] * a[1:] + np.cross(a[1:], b[1:])])
    return product(product(turn(2, psi), turn(1, theta)), turn(0, phi))


def test_spherical_joint_in_quaternions_on_a_moving_link_matches_kane(write_model):
    """Kane's side with z-y-x angles; dynco's with the quaternion of the same turn."""
    model = load_model_file(write_model(SPHERICAL_JOINT))
    kane, q, u = joint_kane(translation=False)
    for _ in range(3):
        q1, *angles = RNG.uniform(-1.4, 1.4, 4)
        speeds = RNG.uniform(-2, 2, 4)
        state = {"q1": q1, **dict(zip(("e0", "e1", "e2", "e3"), quaternion_of_zyx(*angles))),
                 **dict(zip(("u1", "wx", "wy", "wz"), speeds))}
        mass, forces = evaluate_mass_system(model, state)
        kane_mass, kane_forces = kane_numeric(kane, dict(zip(q, [q1, *angles])) | dict(zip(u, speeds)))
        assert close(mass, kane_mass) and close(forces, kane_forces)
