"""Scope checks of a model's `multibody:` section: names, frame tree, references."""
from __future__ import annotations

from typing import Callable, Iterable

import networkx as nx
import sympy

from dynco.dsl.expr import TIME, derivatives_in, names_in
from dynco.dsl.ir import model as ir
from dynco.dsl.names import check_identifier
from dynco.dsl.source import DyncoError, SourceLoc
from dynco.features.multibody import ir as mb
from dynco.features.multibody.constraint_checks import check_constraints
from dynco.features.multibody.quaternions import check_quaternions

MemberKind = Callable[[ir.ModelIR, str], "str | None"]


def validate_multibody(model: ir.ModelIR, member_kind: MemberKind) -> None:
    """Raise a located DyncoError for anything wrong in `model.multibody`."""
    system = model.multibody
    if system is None:
        return
    _Checker(model, system, member_kind).run()


class _Checker:
    def __init__(self, model: ir.ModelIR, system: mb.MultibodyIR, member_kind: MemberKind):
        self.model = model
        self.system = system
        self.member_kind = member_kind

    def run(self) -> None:
        self.names()
        self.frame_tree()
        self.speeds()
        self.geometry()
        check_quaternions(self.system)
        self.bodies()
        self.forces()
        self.measures()
        check_constraints(self.model, self.system)

    def names(self) -> None:
        declared = {name: loc for name, loc in self.model.signal_names().items()
                    if self.system.member_kind(name) is None}
        for kind, table in (("coordinate", self.system.coordinates), ("speed", self.system.speeds),
                            ("measure", self.system.measures)):
            for name, item in table.items():
                check_identifier(name, item.loc, kind)
                if name in declared:
                    raise DyncoError(f"duplicate name {name!r}: the {kind} here is also declared "
                                     f"at line {declared[name].line}", item.loc,
                                     "coordinates, speeds and measures are model variables "
                                     "and need their own names")
                declared[name] = item.loc
        for name, frame in self.system.frames.items():
            check_identifier(name, frame.loc, "frame")
            if name == mb.WORLD:
                raise DyncoError("`world` is the inertial frame and cannot be redefined",
                                 frame.loc, "give the frame another name")

    def frame(self, name: str, loc: SourceLoc, what: str) -> None:
        if name != mb.WORLD and name not in self.system.frames:
            known = ", ".join([mb.WORLD, *self.system.frames])
            raise DyncoError(f"{what} refers to unknown frame {name!r}", loc,
                             f"frames here: {known}")

    def body(self, name: str, loc: SourceLoc, what: str, world_allowed: bool = False) -> None:
        if name in self.system.bodies or (world_allowed and name == mb.WORLD):
            return
        known = ", ".join(self.system.bodies) or "none"
        raise DyncoError(f"{what} refers to unknown body {name!r}", loc, f"bodies here: {known}")

    def frame_tree(self) -> None:
        graph = nx.DiGraph()
        for name, frame in self.system.frames.items():
            self.frame(frame.parent, frame.loc, f"frame {name}")
            graph.add_edge(frame.parent, name)
        try:
            cycle = nx.find_cycle(graph)
        except nx.NetworkXNoCycle:
            return
        names = [edge[0] for edge in cycle]
        order = list(self.system.frames)
        first = names.index(min(names, key=order.index))
        names = names[first:] + names[:first]  # start at the frame declared first
        raise DyncoError(f"frames form a cycle: {' -> '.join(names + names[:1])}",
                         self.system.frames[names[0]].loc,
                         "every frame needs a chain of parents that ends at `world`")

    def speeds(self) -> None:
        trivial: dict[str, str] = {}
        defined: set[tuple[str, bool, int]] = set()
        for name, speed in self.system.speeds.items():
            if speed.rate_of is not None:
                if speed.rate_of not in self.system.coordinates:
                    raise DyncoError(f"speed {name} is the rate of {speed.rate_of!r}, which is "
                                     "not a coordinate", speed.loc,
                                     "coordinates: " + ", ".join(self.system.coordinates))
                if speed.rate_of in trivial:
                    raise DyncoError(f"coordinate {speed.rate_of} has two speeds: "
                                     f"{trivial[speed.rate_of]} and {name}", speed.loc)
                trivial[speed.rate_of] = name
                continue
            self.frame(speed.frame, speed.loc, f"speed {name}")
            key = (speed.frame, speed.angular, speed.axis)
            if key in defined:
                raise DyncoError(f"speed {name} repeats a component of frame {speed.frame} "
                                 "that another speed already is", speed.loc)
            defined.add(key)

    def geometry(self) -> None:
        """Frame geometry may depend on coordinates, parameters, inputs, variables and time
        (the rates of inputs and variables: features/multibody/geometry_rates.py)."""
        allowed = set(self.system.coordinates) | set(self.model.parameters) | set(
            self.model.inputs) | set(self.model.variables)
        for name, frame in self.system.frames.items():
            exprs = [r.angle for r in frame.rotations] + list(frame.translation)
            self.restricted(exprs, allowed, frame.loc, f"the geometry of frame {name}",
                            "coordinates, parameters, inputs, variables and time")
            for step in frame.rotations:
                if step.direction is None:
                    continue
                self.restricted(step.direction, set(self.model.parameters), frame.loc,
                                f"a rotation axis of frame {name}", "parameters")
                if all(e == 0 for e in step.direction):
                    raise DyncoError(f"a rotation axis of frame {name} is [0, 0, 0]",
                                     frame.loc, "give the axis' direction, e.g. [1, 1, 0]")

    def bodies(self) -> None:
        for name, body in self.system.bodies.items():
            self.frame(body.frame, body.loc, f"body {name}")
            if body.frame == mb.WORLD:
                raise DyncoError(f"body {name} is fixed in the world frame", body.loc,
                                 "a body fixed in the world does not move; leave it out")
            exprs = [body.mass, *body.cg, *[e for row in body.inertia for e in row]]
            self.restricted(exprs, set(self.model.parameters), body.loc,
                            f"the mass properties of body {name}", "parameters")

    def forces(self) -> None:
        for force in self.system.forces:
            self.body(force.body, force.loc, "a force")
            if force.reaction is not None:
                self.body(force.reaction, force.loc, "a force's reaction", world_allowed=True)
            self.frame(force.resolved_in, force.loc, "a force's `in`")
            exprs = list(force.force) + list(force.torque) + list(force.point or ())
            self.signals(exprs, force.loc, f"the force on {force.body}")
        for spring in self.system.springs:
            for body in spring.bodies:
                self.body(body, spring.loc, "a spring-damper", world_allowed=True)
            exprs = [*spring.points[0], *spring.points[1], spring.stiffness, spring.damping,
                     spring.length]
            self.signals(exprs, spring.loc, "a spring-damper")

    def measures(self) -> None:
        for name, measure in self.system.measures.items():
            self.frame(measure.frame, measure.loc, f"measure {name}")
            self.frame(measure.resolved_in, measure.loc, f"measure {name}")
            self.restricted(measure.point, set(self.model.parameters), measure.loc,
                            f"the point of measure {name}", "parameters")

    def restricted(self, exprs: Iterable[sympy.Expr], allowed: set[str], loc: SourceLoc,
                   what: str, allowed_text: str) -> None:
        for expr in exprs:
            for name in sorted(names_in(expr) - allowed):
                raise DyncoError(f"{what} uses {name!r}", loc, f"it may use {allowed_text}")
            if derivatives_in(expr):
                raise DyncoError(f"{what} may not contain der()", loc,
                                 "velocities follow from the coordinates")
            if "time" not in allowed_text and expr.has(TIME):
                raise DyncoError(f"{what} must be constant", loc, f"it may use {allowed_text}")

    def signals(self, exprs: Iterable[sympy.Expr], loc: SourceLoc, what: str) -> None:
        for expr in exprs:
            for name in sorted(names_in(expr)):
                kind = self.member_kind(self.model, name)
                if kind is None or kind == "component":
                    raise DyncoError(f"unknown name {name!r} in {what}", loc,
                                     "names in scope: " + ", ".join(self.model.signal_names()))
            if derivatives_in(expr):
                raise DyncoError(f"{what} may not contain der()", loc,
                                 "use the speeds, or a variable")
