"""The Python DSL of the multibody section: `mb = model.multibody()`, then

    q = mb.coordinate("q", start=0.3, unit="rad")
    u = mb.speed("u", rate_of=q, unit="rad/s")
    mb.frame("arm", rotate=[("z", q)])
    mb.body("arm", mass=m, cg=[l / 2, 0, 0], inertia=[0, m * l**2 / 12, m * l**2 / 12])
    mb.gravity(0, -g, 0)

It fills the same MultibodyIR as the YAML `multibody:` section.
"""
from __future__ import annotations

import sys
from pathlib import Path
from typing import Callable, Sequence

import sympy

from dynco.dsl.expr import symbol
from dynco.dsl.source import DyncoError, SourceLoc
from dynco.features.multibody import ir as mb

Value = float | int | str | sympy.Expr
ToExpr = Callable[[Value, SourceLoc], sympy.Expr]
_HERE = str(Path(__file__).resolve().parent)


def _user_line() -> SourceLoc:
    """The first caller outside this package."""
    frame = sys._getframe(1)
    while frame is not None and str(Path(frame.f_code.co_filename).resolve().parent) == _HERE:
        frame = frame.f_back
    return SourceLoc(frame.f_code.co_filename, frame.f_lineno, 1) if frame else SourceLoc("<python>")


def _name(ref: sympy.Symbol | str) -> str:
    return ref if isinstance(ref, str) else ref.name


class Multibody:
    """Adds coordinates, speeds, frames, bodies, forces and measures to one model."""

    def __init__(self, system: mb.MultibodyIR, to_expr: ToExpr) -> None:
        self._system = system
        self._expr = to_expr

    def _vector(self, values: Sequence[Value], loc: SourceLoc, what: str) -> mb.Vector:
        if len(values) != 3:
            raise DyncoError(f"{what} must have three components", loc)
        return (self._expr(values[0], loc), self._expr(values[1], loc), self._expr(values[2], loc))

    def _axis(self, name: str, loc: SourceLoc) -> int:
        if name not in mb.AXES:
            raise DyncoError(f"axis must be x, y or z, not {name!r}", loc)
        return mb.AXES.index(name)

    def gravity(self, x: Value, y: Value, z: Value) -> None:
        self._system.gravity = self._vector((x, y, z), _user_line(), "gravity")

    def coordinate(self, name: str, start: Value = 0, unit: str | None = None,
                   doc: str = "") -> sympy.Symbol:
        loc = _user_line()
        self._system.coordinates[name] = mb.Coordinate(name, self._expr(start, loc), unit, doc, loc)
        return symbol(name)

    def speed(self, name: str, rate_of: sympy.Symbol | str | None = None,
              frame: str | None = None, velocity: str | None = None,
              angular_velocity: str | None = None, start: Value = 0,
              unit: str | None = None, doc: str = "") -> sympy.Symbol:
        """Trivial, `rate_of=q`; or a component of `frame`'s (angular) velocity."""
        loc = _user_line()
        speed = mb.Speed(name, self._expr(start, loc), unit, doc, loc)
        if rate_of is not None and frame is None:
            speed.rate_of = _name(rate_of)
        elif frame is not None and rate_of is None and (velocity is None) != (angular_velocity is None):
            speed.frame = frame
            speed.angular = angular_velocity is not None
            speed.axis = self._axis(angular_velocity or velocity, loc)
        else:
            raise DyncoError(f"speed {name} needs rate_of=, or frame= with velocity= or "
                             "angular_velocity=", loc)
        self._system.speeds[name] = speed
        return symbol(name)

    def frame(self, name: str, parent: str = mb.WORLD,
              rotate: Sequence[tuple[str | Sequence[Value], Value]] = (),
              translate: Sequence[Value] = (0, 0, 0)) -> str:
        loc = _user_line()
        rotations = [self._rotation(axis, angle, loc) for axis, angle in rotate]
        self._system.frames[name] = mb.Frame(name, parent, rotations,
                                             self._vector(translate, loc, "translate"), loc)
        return name

    def _rotation(self, axis: str | Sequence[Value], angle: Value | Sequence[Value],
                  loc: SourceLoc) -> mb.Rotation:
        """("z", q), ((ax, ay, az), q) or ("quaternion", (e0, e1, e2, e3))."""
        if axis == "quaternion":
            if not isinstance(angle, Sequence) or len(angle) != 4:
                raise DyncoError("a quaternion is four coordinates (e0, e1, e2, e3)", loc)
            e0, e1, e2, e3 = (self._expr(e, loc) for e in angle)
            return mb.Rotation(0, sympy.Integer(0), quaternion=(e0, e1, e2, e3))
        if isinstance(axis, str):
            return mb.Rotation(self._axis(axis, loc), self._expr(angle, loc))
        return mb.Rotation(0, self._expr(angle, loc), self._vector(axis, loc, "an axis"))

    def body(self, name: str, mass: Value, inertia: Sequence, cg: Sequence[Value] = (0, 0, 0),
             frame: str | None = None) -> str:
        """`inertia` about the cg: [Ixx, Iyy, Izz] or three rows of a 3x3 tensor."""
        loc = _user_line()
        if all(isinstance(row, (list, tuple)) for row in inertia):
            rows = [self._vector(row, loc, "an inertia row") for row in inertia]
        else:
            d = self._vector(inertia, loc, "inertia")
            zero = sympy.Integer(0)
            rows = [(d[0], zero, zero), (zero, d[1], zero), (zero, zero, d[2])]
        if len(rows) != 3:
            raise DyncoError("inertia needs three rows", loc)
        self._system.bodies[name] = mb.Body(name, frame or name, self._expr(mass, loc),
                                            self._vector(cg, loc, "cg"),
                                            (rows[0], rows[1], rows[2]), loc)
        return name

    def force(self, body: str, force: Sequence[Value] = (0, 0, 0),
              torque: Sequence[Value] = (0, 0, 0), point: Sequence[Value] | None = None,
              resolved_in: str = mb.WORLD, reaction: str | None = None) -> None:
        loc = _user_line()
        self._system.forces.append(mb.Force(
            body, None if point is None else self._vector(point, loc, "point"),
            self._vector(force, loc, "force"), self._vector(torque, loc, "torque"),
            resolved_in, reaction, loc))

    def spring_damper(self, body_a: str, body_b: str,
                      points: tuple[Sequence[Value], Sequence[Value]] = ((0, 0, 0), (0, 0, 0)),
                      stiffness: Value = 0, damping: Value = 0, length: Value = 0) -> None:
        loc = _user_line()
        self._system.springs.append(mb.SpringDamper(
            (body_a, body_b), (self._vector(points[0], loc, "point"),
                               self._vector(points[1], loc, "point")),
            self._expr(stiffness, loc), self._expr(damping, loc), self._expr(length, loc), loc))

    def measure(self, name: str, frame: str, quantity: str, axis: str,
                point: Sequence[Value] = (0, 0, 0), resolved_in: str = mb.WORLD,
                unit: str | None = None, doc: str = "") -> sympy.Symbol:
        """`quantity`: position, velocity (of `point`) or angular_velocity (of `frame`)."""
        loc = _user_line()
        if quantity not in mb.MEASURE_QUANTITIES:
            raise DyncoError(f"quantity must be one of {', '.join(mb.MEASURE_QUANTITIES)}", loc)
        self._system.measures[name] = mb.Measure(
            name, frame, quantity, self._axis(axis, loc), self._vector(point, loc, "point"),
            resolved_in, unit, doc, loc)
        return symbol(name)

    def constraint(self, name: str, position: Value | None = None,
                   velocity: Value | None = None, rolling: str | None = None,
                   radius: Value = 0, tyre_radius: Value = 0, axle: str = "y",
                   height: bool = False) -> None:
        """One of: `position` f(q, t) = 0; `velocity` g(q, z, t) = 0, linear in the speeds;
        `rolling` a wheel body on the ground z = 0 (docs/multibody.md)."""
        loc = _user_line()
        given = {k: v for k, v in (("position", position), ("velocity", velocity),
                                   ("rolling", rolling)) if v is not None}
        if len(given) != 1:
            raise DyncoError(f"constraint {name} needs exactly one of position=, velocity=, "
                             "rolling=", loc)
        kind, value = next(iter(given.items()))
        constraint = mb.Constraint(name, kind, loc)
        if kind == "rolling":
            constraint.body = str(value)
            constraint.radius = self._expr(radius, loc)
            constraint.tyre_radius = self._expr(tyre_radius, loc)
            constraint.axle = self._axis(axle, loc)
            constraint.height = height
        else:
            constraint.expr = self._expr(value, loc)
        self._system.constraints[name] = constraint

    def dependent(self, *names: sympy.Symbol | str) -> None:
        """The coordinates and speeds the constraints determine."""
        self._system.dependent = [_name(n) for n in names]
        self._system.dependent_loc = _user_line()
