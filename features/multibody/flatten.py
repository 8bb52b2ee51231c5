"""Flattening of multibody sections: prefixed names, one merged system for the model."""
from __future__ import annotations

import dataclasses
from typing import Callable

import sympy

from dynco.features.multibody import ir as mb

Rename = Callable[[sympy.Expr], sympy.Expr]


def prefixed_multibody(system: mb.MultibodyIR, prefix: str, rename: Rename) -> mb.MultibodyIR:
    """A copy of `system` with every name and expression under `prefix` (world stays world)."""
    def frame(name: str) -> str:
        return name if name == mb.WORLD else prefix + name

    def vector(v: mb.Vector) -> mb.Vector:
        return (rename(v[0]), rename(v[1]), rename(v[2]))

    coordinates = {prefix + n: dataclasses.replace(c, name=prefix + n, start=rename(c.start))
                   for n, c in system.coordinates.items()}
    speeds = {prefix + n: dataclasses.replace(
        s, name=prefix + n, start=rename(s.start),
        rate_of=None if s.rate_of is None else prefix + s.rate_of,
        frame=None if s.frame is None else frame(s.frame)) for n, s in system.speeds.items()}
    frames = {frame(n): mb.Frame(frame(n), frame(f.parent),
                                 [mb.Rotation(r.axis, rename(r.angle),
                                              None if r.direction is None else vector(r.direction),
                                              None if r.quaternion is None else
                                              tuple(rename(e) for e in r.quaternion))
                                  for r in f.rotations],
                                 vector(f.translation), f.loc)
              for n, f in system.frames.items()}
    bodies = {prefix + n: mb.Body(prefix + n, frame(b.frame), rename(b.mass), vector(b.cg),
                                  (vector(b.inertia[0]), vector(b.inertia[1]),
                                   vector(b.inertia[2])), b.loc)
              for n, b in system.bodies.items()}
    forces = [mb.Force(prefix + f.body, None if f.point is None else vector(f.point),
                       vector(f.force), vector(f.torque), frame(f.resolved_in),
                       None if f.reaction is None else frame(f.reaction), f.loc)
              for f in system.forces]
    springs = [mb.SpringDamper((frame(s.bodies[0]), frame(s.bodies[1])),
                               (vector(s.points[0]), vector(s.points[1])), rename(s.stiffness),
                               rename(s.damping), rename(s.length), s.loc)
               for s in system.springs]
    measures = {prefix + n: dataclasses.replace(m, name=prefix + n, frame=frame(m.frame),
                                                point=vector(m.point),
                                                resolved_in=frame(m.resolved_in))
                for n, m in system.measures.items()}
    constraints = {prefix + n: dataclasses.replace(c, name=prefix + n, expr=rename(c.expr),
                                                   body=prefix + c.body if c.body else "",
                                                   radius=rename(c.radius),
                                                   tyre_radius=rename(c.tyre_radius))
                   for n, c in system.constraints.items()}
    return mb.MultibodyIR(system.loc, coordinates, speeds, frames, bodies, forces, springs,
                          measures, None if system.gravity is None else vector(system.gravity),
                          constraints, [prefix + n for n in system.dependent],
                          system.dependent_loc)


def merge_multibody(into: mb.MultibodyIR | None, other: mb.MultibodyIR) -> mb.MultibodyIR:
    """One system of two; the first gravity given applies to every body."""
    if into is None:
        return other
    into.coordinates.update(other.coordinates)
    into.speeds.update(other.speeds)
    into.frames.update(other.frames)
    into.bodies.update(other.bodies)
    into.forces.extend(other.forces)
    into.springs.extend(other.springs)
    into.measures.update(other.measures)
    into.constraints.update(other.constraints)
    into.dependent.extend(other.dependent)
    into.dependent_loc = into.dependent_loc or other.dependent_loc
    into.gravity = into.gravity or other.gravity
    return into
