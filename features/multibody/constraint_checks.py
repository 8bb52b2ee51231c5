"""Scope checks of a multibody section's `constraints:` and `dependent:` (docs/multibody.md)."""
from __future__ import annotations

import sympy

from dynco.dsl.expr import derivatives_in, names_in, symbol
from dynco.dsl.ir import model as ir
from dynco.dsl.source import DyncoError
from dynco.features.multibody import ir as mb


def check_constraints(model: ir.ModelIR, system: mb.MultibodyIR) -> None:
    """Raise a located DyncoError for a constraint or `dependent:` list that is wrong."""
    for constraint in system.constraints.values():
        if constraint.kind == "rolling":
            _check_rolling(model, system, constraint)
        else:
            _check_expression(model, system, constraint)
    _check_dependent(system)


def velocity_rows(system: mb.MultibodyIR) -> int:
    """How many speeds the constraints determine: one per position and velocity
    constraint, two per rolling wheel (three when its height is a constraint too)."""
    return sum(2 + c.height if c.kind == "rolling" else 1 for c in system.constraints.values())


def position_rows(system: mb.MultibodyIR) -> int:
    """How many coordinates the constraints determine."""
    return sum(c.kind == "position" or c.height for c in system.constraints.values())


def _check_expression(model: ir.ModelIR, system: mb.MultibodyIR, c: mb.Constraint) -> None:
    allowed = set(system.coordinates) | set(model.parameters)
    wanted, what = system.coordinates, "coordinates"
    if c.kind == "velocity":
        allowed |= set(system.speeds)
        wanted, what = system.speeds, "speeds"
    for name in sorted(names_in(c.expr) - allowed):
        raise DyncoError(f"constraint {c.name} uses {name!r}, which is not one of its "
                         f"{what}, a coordinate or a parameter", c.loc,
                         f"a {c.kind} constraint is a function of the {what}"
                         + (" and coordinates" if c.kind == "velocity" else "")
                         + ", parameters and time")
    if derivatives_in(c.expr):
        raise DyncoError(f"constraint {c.name} may not contain der()", c.loc,
                         "write rates as speeds in a velocity constraint")
    if not names_in(c.expr) & set(wanted):
        raise DyncoError(f"constraint {c.name} is not a function of the {what}", c.loc,
                         f"a {c.kind} constraint must use at least one of: {', '.join(wanted)}")
    if c.kind == "velocity":
        speeds = [symbol(s) for s in system.speeds]
        for z in speeds:
            slope = sympy.diff(c.expr, z)
            if slope.free_symbols & set(speeds):
                raise DyncoError(f"constraint {c.name} is not linear in the speeds "
                                 f"(the coefficient of {z} depends on speeds)", c.loc,
                                 "a velocity constraint is sum(a_j(q, t) z_j) + b(q, t) = 0")


def _check_rolling(model: ir.ModelIR, system: mb.MultibodyIR, c: mb.Constraint) -> None:
    body = system.bodies.get(c.body)
    if body is None:
        known = ", ".join(system.bodies) or "none"
        raise DyncoError(f"rolling constraint {c.name} refers to unknown body {c.body!r}",
                         c.loc, f"bodies here: {known}")
    frame = system.frames.get(body.frame)
    if frame is None:
        raise DyncoError(f"rolling constraint {c.name}: body {c.body} has no frame of its own "
                         f"({body.frame!r})", c.loc,
                         "a wheel needs a frame whose origin is the wheel centre and whose "
                         "axle is one of its axes")
    if any(e != 0 for e in body.cg):
        raise DyncoError(f"rolling constraint {c.name}: the wheel {c.body} has its cg off the "
                         f"origin of its frame {body.frame}", c.loc,
                         "the rolling joint needs the wheel's own frame, its origin at the "
                         "wheel centre (and cg), its axle along `axle:`")
    for value, label in ((c.radius, "radius"), (c.tyre_radius, "tyre_radius")):
        for name in sorted(names_in(value) - set(model.parameters)):
            raise DyncoError(f"the {label} of rolling constraint {c.name} uses {name!r}",
                             c.loc, "it may use parameters")


def _check_dependent(system: mb.MultibodyIR) -> None:
    loc = system.dependent_loc or system.loc
    if system.constraints and not system.dependent:
        raise DyncoError("constraints are given but no `dependent:` coordinates and speeds",
                         next(iter(system.constraints.values())).loc,
                         f"list {position_rows(system)} coordinate(s) and "
                         f"{velocity_rows(system)} speed(s) the constraints determine, "
                         "e.g. dependent: [q2, q3, u2, u3]")
    seen: set[str] = set()
    for name in system.dependent:
        if name not in system.coordinates and name not in system.speeds:
            raise DyncoError(f"dependent {name!r} is not a coordinate or speed", loc,
                             "coordinates: " + ", ".join(system.coordinates)
                             + "; speeds: " + ", ".join(system.speeds))
        if name in seen:
            raise DyncoError(f"dependent {name!r} is listed twice", loc)
        seen.add(name)
    coordinates = [n for n in system.dependent if n in system.coordinates]
    speeds = [n for n in system.dependent if n in system.speeds]
    for names, rows, kind, source in (
            (coordinates, position_rows(system), "coordinate", "position"),
            (speeds, velocity_rows(system), "speed", "velocity")):
        if len(names) != rows:
            raise DyncoError(
                f"the constraints determine {rows} {kind}(s) but `dependent:` lists "
                f"{len(names)} ({', '.join(names) or 'none'})", loc,
                f"each {source} row (position constraint; velocity constraint, position "
                f"constraint's rate, rolling contact's two or three) determines one {kind}")
