"""M(y) and Q(y, z) from dynco's Jourdain generator against sympy.physics.mechanics'
KanesMethod, derived independently here, at random states."""
from __future__ import annotations

import numpy as np
import pytest
from sympy.physics import mechanics as me

from dynco.dsl import Model
from dynco.dsl import load_model_file
from tests.multibody_helpers import close, evaluate_mass_system

RNG = np.random.default_rng(20240601)


def kane_numeric(kane: me.KanesMethod, values: dict) -> tuple[np.ndarray, np.ndarray]:
    mass = np.array(kane.mass_matrix.xreplace(values).evalf(), dtype=float)
    forcing = np.array(kane.forcing.xreplace(values).evalf(), dtype=float).ravel()
    return mass, forcing


def planar_chain_dynco(lengths, masses, inertias, g=9.81, starts=None) -> Model:
    m = Model(f"Chain{len(lengths)}")
    gravity = m.parameter("g", g, unit="m/s^2")
    mb = m.multibody()
    mb.gravity(0, -gravity, 0)
    parent, offset = "world", 0
    for i, (length, mass, inertia) in enumerate(zip(lengths, masses, inertias), start=1):
        q = mb.coordinate(f"q{i}", start=starts[i - 1] if starts else 0, unit="rad")
        mb.speed(f"u{i}", rate_of=q, unit="rad/s")
        mb.frame(f"link{i}", parent=parent, translate=[offset, 0, 0], rotate=[("z", q)])
        mb.body(f"link{i}", mass=mass, cg=[length / 2, 0, 0], inertia=[inertia, inertia, inertia])
        parent, offset = f"link{i}", length
    return m


def planar_chain_kane(lengths, masses, inertias, g=9.81):
    n = len(lengths)
    q = me.dynamicsymbols(f"q1:{n + 1}")
    u = me.dynamicsymbols(f"u1:{n + 1}")
    frame_n = me.ReferenceFrame("N")
    joint = me.Point("O")
    joint.set_vel(frame_n, 0)
    parent = frame_n
    bodies, loads = [], []
    for i in range(n):
        link = me.ReferenceFrame(f"L{i}")
        link.orient_axis(parent, parent.z, q[i])
        link.set_ang_vel(parent, u[i] * parent.z)
        centre = joint.locatenew(f"G{i}", lengths[i] / 2 * link.x)
        centre.v2pt_theory(joint, frame_n, link)
        inertia = me.inertia(link, inertias[i], inertias[i], inertias[i])
        bodies.append(me.RigidBody(f"B{i}", centre, link, masses[i], (inertia, centre)))
        loads.append((centre, -masses[i] * g * frame_n.y))
        tip = joint.locatenew(f"J{i}", lengths[i] * link.x)
        tip.v2pt_theory(joint, frame_n, link)
        joint, parent = tip, link
    kane = me.KanesMethod(frame_n, q, u, kd_eqs=[qi.diff() - ui for qi, ui in zip(q, u)])
    kane.kanes_equations(bodies, loads)
    return kane, q, u


@pytest.mark.parametrize("n", [2, 5])
def test_planar_chain_matches_kane(n):
    lengths = list(RNG.uniform(0.3, 1.2, n))
    masses = list(RNG.uniform(0.5, 3.0, n))
    inertias = list(RNG.uniform(0.01, 0.2, n))
    model = planar_chain_dynco(lengths, masses, inertias).build()
    kane, q, u = planar_chain_kane(lengths, masses, inertias)
    for _ in range(3):
        qs, us = RNG.uniform(-np.pi, np.pi, n), RNG.uniform(-3, 3, n)
        state = {f"q{i + 1}": qs[i] for i in range(n)} | {f"u{i + 1}": us[i] for i in range(n)}
        mass, forces = evaluate_mass_system(model, state)
        values = dict(zip(q, qs)) | dict(zip(u, us))
        kane_mass, kane_forces = kane_numeric(kane, values)
        assert close(mass, kane_mass) and close(forces, kane_forces)


DOUBLE_PENDULUM = """
model: DoublePendulum
parameters:
  m1: {value: 1.3, unit: kg}
  m2: {value: 0.7, unit: kg}
  l1: {value: 0.9, unit: m}
  l2: {value: 0.6, unit: m}
  g: {value: 9.81, unit: m/s^2}
multibody:
  gravity: [0, -g, 0]
  coordinates: {q1: 0.5, q2: -0.3}
  speeds:
    u1: {rate_of: q1}
    u2: {rate_of: q2}
  frames:
    link1: {rotate: [z: q1]}
    link2: {parent: link1, translate: [l1, 0, 0], rotate: [z: q2]}
  bodies:
    link1: {mass: m1, cg: [l1, 0, 0], inertia: [0.01, 0.02, 0.03]}
    link2: {mass: m2, cg: [l2, 0, 0], inertia: [0.01, 0.02, 0.03]}
"""


def test_double_pendulum_yaml_matches_kane(write_model):
    model = load_model_file(write_model(DOUBLE_PENDULUM))
    kane, q, u = planar_chain_kane_with_point_masses()
    for _ in range(3):
        state = dict(zip(("q1", "q2", "u1", "u2"), RNG.uniform(-2, 2, 4)))
        mass, forces = evaluate_mass_system(model, state)
        values = {q[0]: state["q1"], q[1]: state["q2"], u[0]: state["u1"], u[1]: state["u2"]}
        kane_mass, kane_forces = kane_numeric(kane, values)
        assert close(mass, kane_mass) and close(forces, kane_forces)


def planar_chain_kane_with_point_masses():
    """The double pendulum above: masses at the link ends, small diagonal inertias."""
    q, u = me.dynamicsymbols("q1:3"), me.dynamicsymbols("u1:3")
    frame_n = me.ReferenceFrame("N")
    a = frame_n.orientnew("A", "Axis", (q[0], frame_n.z))
    b = a.orientnew("B", "Axis", (q[1], a.z))
    a.set_ang_vel(frame_n, u[0] * frame_n.z)
    b.set_ang_vel(a, u[1] * a.z)
    origin = me.Point("O")
    origin.set_vel(frame_n, 0)
    elbow = origin.locatenew("E", 0.9 * a.x)
    elbow.v2pt_theory(origin, frame_n, a)
    end = elbow.locatenew("P", 0.6 * b.x)
    end.v2pt_theory(elbow, frame_n, b)
    bodies = [me.RigidBody("b1", elbow, a, 1.3, (me.inertia(a, 0.01, 0.02, 0.03), elbow)),
              me.RigidBody("b2", end, b, 0.7, (me.inertia(b, 0.01, 0.02, 0.03), end))]
    loads = [(elbow, -1.3 * 9.81 * frame_n.y), (end, -0.7 * 9.81 * frame_n.y)]
    kane = me.KanesMethod(frame_n, q, u, kd_eqs=[q[0].diff() - u[0], q[1].diff() - u[1]])
    kane.kanes_equations(bodies, loads)
    return kane, q, u


FREE_BODY = """
model: FreeBody
parameters:
  m: {value: 2.5, unit: kg}
  g: {value: 9.81, unit: m/s^2}
  F: {value: 3.0, unit: N}
  T: {value: 0.4, unit: N*m}
multibody:
  gravity: [0, 0, -g]
  coordinates: {x: 0, y: 0, z: 0, psi: 0, theta: 0, phi: 0}
  speeds:
    vx: {frame: body, velocity: x}
    vy: {frame: body, velocity: y}
    vz: {frame: body, velocity: z}
    wx: {frame: body, angular_velocity: x}
    wy: {frame: body, angular_velocity: y}
    wz: {frame: body, angular_velocity: z}
  frames:
    body: {translate: [x, y, z], rotate: [z: psi, y: theta, x: phi]}
  bodies:
    body:
      mass: m
      cg: [0.1, 0.2, -0.05]
      inertia: [[0.5, 0.02, -0.01], [0.02, 0.7, 0.03], [-0.01, 0.03, 0.9]]
  forces:
    - {body: body, point: [0.3, 0, 0.1], force: [F, -F, 0.5*F], in: world}
    - {body: body, torque: [0, 0, T], in: body}
"""


def free_body_kane():
    q = me.dynamicsymbols("x y z psi theta phi")
    u = me.dynamicsymbols("vx vy vz wx wy wz")
    frame_n = me.ReferenceFrame("N")
    body = frame_n.orientnew("B", "Body", (q[3], q[4], q[5]), "ZYX")
    rates = body.ang_vel_in(frame_n)
    body.set_ang_vel(frame_n, u[3] * body.x + u[4] * body.y + u[5] * body.z)
    origin = me.Point("O")
    origin.set_vel(frame_n, 0)
    base = origin.locatenew("Bo", q[0] * frame_n.x + q[1] * frame_n.y + q[2] * frame_n.z)
    base.set_vel(frame_n, u[0] * body.x + u[1] * body.y + u[2] * body.z)
    centre = base.locatenew("G", 0.1 * body.x + 0.2 * body.y - 0.05 * body.z)
    centre.v2pt_theory(base, frame_n, body)
    point = base.locatenew("P", 0.3 * body.x + 0.1 * body.z)
    point.v2pt_theory(base, frame_n, body)
    inertia = me.inertia(body, 0.5, 0.7, 0.9, 0.02, 0.03, -0.01)
    bodies = [me.RigidBody("b", centre, body, 2.5, (inertia, centre))]
    loads = [(centre, -2.5 * 9.81 * frame_n.z),
             (point, 3.0 * frame_n.x - 3.0 * frame_n.y + 1.5 * frame_n.z), (body, 0.4 * body.z)]
    velocity = sum((qd.diff() * e for qd, e in zip(q[:3], (frame_n.x, frame_n.y, frame_n.z))),
                   me.Vector(0))
    kd = [velocity.dot(e) - ui for e, ui in zip((body.x, body.y, body.z), u[:3])]
    kd += [rates.dot(e) - ui for e, ui in zip((body.x, body.y, body.z), u[3:])]
    kane = me.KanesMethod(frame_n, q, u, kd_eqs=kd)
    kane.kanes_equations(bodies, loads)
    return kane, q, u


def test_free_body_with_body_fixed_speeds_matches_kane(write_model):
    model = load_model_file(write_model(FREE_BODY))
    kane, q, u = free_body_kane()
    names = ("x", "y", "z", "psi", "theta", "phi", "vx", "vy", "vz", "wx", "wy", "wz")
    for _ in range(3):
        numbers = np.concatenate([RNG.uniform(-1, 1, 6), RNG.uniform(-2, 2, 6)])
        state = dict(zip(names, numbers))
        mass, forces = evaluate_mass_system(model, state)
        kane_mass, kane_forces = kane_numeric(kane, dict(zip(list(q) + list(u), numbers)))
        assert close(mass, kane_mass) and close(forces, kane_forces)


HEAVY_TOP = """
model: HeavyTop
parameters:
  m: {value: 0.8, unit: kg}
  h: {value: 0.12, unit: m}
  A: {value: 2.1e-3, unit: kg*m^2}
  C: {value: 3.4e-3, unit: kg*m^2}
  g: {value: 9.81, unit: m/s^2}
multibody:
  gravity: [0, 0, -g]
  coordinates: {psi: 0, theta: 0.3, phi: 0}
  speeds:
    dpsi: {rate_of: psi}
    dtheta: {rate_of: theta}
    dphi: {rate_of: phi, start: 150}
  frames:
    top: {rotate: [z: psi, x: theta, z: phi]}
  bodies:
    top: {mass: m, cg: [0, 0, h], inertia: [A, A, C]}
"""


def heavy_top_kane():
    q = me.dynamicsymbols("psi theta phi")
    u = me.dynamicsymbols("dpsi dtheta dphi")
    frame_n = me.ReferenceFrame("N")
    top = frame_n.orientnew("T", "Body", tuple(q), "ZXZ")
    origin = me.Point("O")
    origin.set_vel(frame_n, 0)
    centre = origin.locatenew("G", 0.12 * top.z)
    centre.v2pt_theory(origin, frame_n, top)
    inertia = me.inertia(top, 2.1e-3, 2.1e-3, 3.4e-3)
    bodies = [me.RigidBody("top", centre, top, 0.8, (inertia, centre))]
    loads = [(centre, -0.8 * 9.81 * frame_n.z)]
    kane = me.KanesMethod(frame_n, q, u, kd_eqs=[qi.diff() - ui for qi, ui in zip(q, u)])
    kane.kanes_equations(bodies, loads)
    return kane, q, u


def test_heavy_top_matches_kane(write_model):
    model = load_model_file(write_model(HEAVY_TOP))
    kane, q, u = heavy_top_kane()
    names = ("psi", "theta", "phi", "dpsi", "dtheta", "dphi")
    for _ in range(3):
        numbers = np.concatenate([RNG.uniform(-3, 3, 3), RNG.uniform(-5, 5, 3)])
        numbers[1] = RNG.uniform(0.2, 2.9)  # away from the Euler-angle singularity
        mass, forces = evaluate_mass_system(model, dict(zip(names, numbers)))
        kane_mass, kane_forces = kane_numeric(kane, dict(zip(list(q) + list(u), numbers)))
        assert close(mass, kane_mass) and close(forces, kane_forces)
