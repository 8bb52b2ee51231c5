"""The composite-body mass matrix and forces (features/multibody/composite.py): a branched
tree and a coupled joint against KanesMethod, and the growth of the equations with n."""
from __future__ import annotations

import numpy as np
import sympy
from sympy.physics import mechanics as me

from dynco.compiler.pipeline import run
from dynco.dsl import Model
from tests.multibody_helpers import close, evaluate_mass_system
from tests.unit.features.multibody.test_mechanics_kane import kane_numeric, planar_chain_dynco

RNG = np.random.default_rng(20261215)
# link i: parent link (-1: the world), joint offset along the parent's x, angle factor
TREE = [(-1, 0.0, 1), (0, 0.8, 1), (0, 0.5, 1), (2, 0.6, 1), (2, 0.4, 1)]
COUPLED = [(-1, 0.0, 1), (0, 0.7, 1), (1, 0.5, 2)]
"""The third link turns by 2 q2 relative to the second (as through a gear): speed u2
enters at two frames, so the body-by-body sums are used."""


def tree_dynco(links, coordinate_of, masses, inertias, cgs) -> Model:
    m = Model("Tree")
    mb = m.multibody()
    mb.gravity(0, -9.81, 0)
    for k in sorted(set(coordinate_of)):
        mb.speed(f"u{k}", rate_of=mb.coordinate(f"q{k}", unit="rad"), unit="rad/s")
    for i, (parent, offset, factor) in enumerate(links):
        mb.frame(f"l{i}", parent="world" if parent < 0 else f"l{parent}",
                 translate=[offset, 0, 0], rotate=[("z", f"{factor}*q{coordinate_of[i]}")])
        mb.body(f"l{i}", mass=masses[i], cg=[cgs[i], 0.1 * cgs[i], 0],
                inertia=[inertias[i], 2 * inertias[i], 3 * inertias[i]])
    return m


def tree_kane(links, coordinate_of, masses, inertias, cgs):
    count = len(set(coordinate_of))
    q, u = me.dynamicsymbols(f"q0:{count}"), me.dynamicsymbols(f"u0:{count}")
    world = me.ReferenceFrame("N")
    origin = me.Point("O")
    origin.set_vel(world, 0)
    frames, joints, bodies, loads = [], [], [], []
    for i, (parent, offset, factor) in enumerate(links):
        parent_frame = world if parent < 0 else frames[parent]
        parent_point = origin if parent < 0 else joints[parent]
        frame = parent_frame.orientnew(f"L{i}", "Axis", (factor * q[coordinate_of[i]],
                                                          parent_frame.z))
        frame.set_ang_vel(parent_frame, factor * u[coordinate_of[i]] * parent_frame.z)
        joint = parent_point.locatenew(f"J{i}", offset * parent_frame.x)
        joint.v2pt_theory(parent_point, world, parent_frame)
        centre = joint.locatenew(f"G{i}", cgs[i] * frame.x + 0.1 * cgs[i] * frame.y)
        centre.v2pt_theory(joint, world, frame)
        inertia = me.inertia(frame, inertias[i], 2 * inertias[i], 3 * inertias[i])
        bodies.append(me.RigidBody(f"B{i}", centre, frame, masses[i], (inertia, centre)))
        loads.append((centre, -masses[i] * 9.81 * world.y))
        frames.append(frame)
        joints.append(joint)
    kane = me.KanesMethod(world, q, u, kd_eqs=[a.diff() - b for a, b in zip(q, u)])
    kane.kanes_equations(bodies, loads)
    return kane, q, u


def assert_matches_kane(links, coordinate_of):
    n = len(links)
    masses, inertias = RNG.uniform(0.5, 3, n), RNG.uniform(0.01, 0.2, n)
    cgs = RNG.uniform(0.1, 0.6, n)
    model = tree_dynco(links, coordinate_of, masses, inertias, cgs).build()
    kane, q, u = tree_kane(links, coordinate_of, masses, inertias, cgs)
    for _ in range(2):
        qs, us = RNG.uniform(-np.pi, np.pi, len(q)), RNG.uniform(-3, 3, len(q))
        state = {f"q{k}": qs[k] for k in range(len(q))} | {f"u{k}": us[k] for k in range(len(q))}
        mass, forces = evaluate_mass_system(model, state)
        kane_mass, kane_forces = kane_numeric(kane, dict(zip(q, qs)) | dict(zip(u, us)))
        assert close(mass, kane_mass) and close(forces, kane_forces)


def test_branched_tree_matches_kane():
    assert_matches_kane(TREE, list(range(len(TREE))))


def test_speed_entering_at_two_frames_matches_kane():
    assert_matches_kane(COUPLED, [0, 1, 1])


def equation_size(n: int) -> int:
    """Operations in the chain's multibody variables and its mass system."""
    model = planar_chain_dynco([0.5] * n, [1.0] * n, [0.02] * n).build()
    flat = run(model, through="structure").flat
    exprs = [v.expr for name, v in flat.variables.items() if name.startswith("dy_mb.")]
    for system in flat.linear_systems:
        exprs += list(system.matrix.values()) + list(system.rhs)
    return sum(sympy.count_ops(e) for e in exprs)


def test_chain_equations_grow_like_the_mass_matrix_entries():
    """n^2 entries of O(1) each: doubling n about quadruples the work (body by body: 8x)."""
    assert equation_size(16) / equation_size(8) < 4
