"""The `multibody:` section of a model file -> MultibodyIR (see docs/multibody.md)."""
from __future__ import annotations

from typing import Iterator

import sympy
from yaml.nodes import MappingNode, Node, ScalarNode, SequenceNode

from dynco.dsl.source import DyncoError, SourceLoc
from dynco.dsl.yaml.nodes import NodeReader
from dynco.features.multibody import ir as mb

SECTION_KEYS = ("gravity", "coordinates", "speeds", "frames", "bodies", "forces", "measures",
                "constraints", "dependent")
COORDINATE_KEYS = ("start", "unit", "doc")
SPEED_KEYS = ("start", "unit", "doc", "rate_of", "frame", "velocity", "angular_velocity")
FRAME_KEYS = ("parent", "rotate", "translate")
BODY_KEYS = ("frame", "mass", "cg", "inertia", "doc")
FORCE_KEYS = ("body", "point", "force", "torque", "in", "reaction")
SPRING_KEYS = ("between", "points", "stiffness", "damping", "length")
CONSTRAINT_KEYS = mb.CONSTRAINT_KINDS + ("radius", "tyre_radius", "axle", "height")
MEASURE_KEYS = ("frame", "point", "in", "unit", "doc") + mb.MEASURE_QUANTITIES
ZERO: mb.Vector = (sympy.Integer(0),) * 3


def read_multibody_section(reader: NodeReader, node: Node) -> mb.MultibodyIR:
    section = _Section(reader)
    system = mb.MultibodyIR(reader.loc(node))
    for key, _, value in reader.entries(node, "multibody", SECTION_KEYS):
        getattr(section, key)(system, value)
    return system


class _Section:
    def __init__(self, reader: NodeReader) -> None:
        self.r = reader

    # -- values -------------------------------------------------------------
    def vector(self, node: Node, what: str) -> mb.Vector:
        if not isinstance(node, SequenceNode) or len(node.value) != 3:
            raise DyncoError(f"{what} must be a list of three expressions [x, y, z]",
                             self.r.loc(node))
        x, y, z = (self.r.expression(item, what, numeric=True) for item in node.value)
        return (x, y, z)

    def axis(self, node: Node, what: str) -> int:
        name = self.r.text(node, what)
        if name not in mb.AXES:
            raise DyncoError(f"{what} must be x, y or z, not {name!r}", self.r.loc(node))
        return mb.AXES.index(name)

    def inertia(self, node: Node, what: str) -> mb.Matrix3:
        """[Ixx, Iyy, Izz] (principal axes along the frame) or a full 3x3 list of rows."""
        if isinstance(node, SequenceNode) and len(node.value) == 3 and all(
                isinstance(row, SequenceNode) for row in node.value):
            rows = [self.vector(row, what) for row in node.value]
            return (rows[0], rows[1], rows[2])
        diagonal = self.vector(node, what)
        zero = sympy.Integer(0)
        return ((diagonal[0], zero, zero), (zero, diagonal[1], zero), (zero, zero, diagonal[2]))

    def start(self, fields: dict[str, Node], what: str) -> sympy.Expr:
        value = self.r.value_expr(fields, "start", what)
        return sympy.Integer(0) if value is None else value

    # -- sections -----------------------------------------------------------
    def gravity(self, system: mb.MultibodyIR, node: Node) -> None:
        system.gravity = self.vector(node, "gravity")

    def coordinates(self, system: mb.MultibodyIR, node: Node) -> None:
        for name, key_node, value in self.r.entries(node, "coordinates"):
            fields, _ = self.r.fields(value, f"coordinate {name}", COORDINATE_KEYS, "start")
            system.coordinates[name] = mb.Coordinate(
                name, self.start(fields, f"coordinate {name}"), self.r.unit(fields, name),
                self.r.doc(fields, name), self.r.loc(key_node))

    def speeds(self, system: mb.MultibodyIR, node: Node) -> None:
        for name, key_node, value in self.r.entries(node, "speeds"):
            what = f"speed {name}"
            fields, _ = self.r.fields(value, what, SPEED_KEYS, "rate_of")
            speed = mb.Speed(name, self.start(fields, what), self.r.unit(fields, name),
                             self.r.doc(fields, name), self.r.loc(key_node))
            kinds = [k for k in ("rate_of", "velocity", "angular_velocity") if k in fields]
            if len(kinds) != 1 or ("rate_of" in fields) == ("frame" in fields):
                raise DyncoError(f"{what} needs either `rate_of: <coordinate>` or `frame:` "
                                 "with one of `velocity:` / `angular_velocity:`",
                                 speed.loc, "e.g. `w: {rate_of: phi}` or "
                                 "`vx: {frame: chassis, velocity: x}`")
            if "rate_of" in fields:
                speed.rate_of = self.r.text(fields["rate_of"], f"rate_of of {name}")
            else:
                speed.frame = self.r.text(fields["frame"], f"frame of {name}")
                speed.angular = kinds[0] == "angular_velocity"
                speed.axis = self.axis(fields[kinds[0]], f"{kinds[0]} of {name}")
            system.speeds[name] = speed

    def frames(self, system: mb.MultibodyIR, node: Node) -> None:
        for name, key_node, value in self.r.entries(node, "frames"):
            fields = {k: v for k, _, v in self.r.entries(value, f"frame {name}", FRAME_KEYS)}
            parent = self.r.text(fields["parent"], "parent") if "parent" in fields else mb.WORLD
            rotations = self.rotations(fields["rotate"], name) if "rotate" in fields else []
            translation = (self.vector(fields["translate"], f"translate of frame {name}")
                           if "translate" in fields else ZERO)
            system.frames[name] = mb.Frame(name, parent, rotations, translation,
                                           self.r.loc(key_node))

    def rotations(self, node: Node, frame: str) -> list[mb.Rotation]:
        what = f"rotate of frame {frame}"
        if not isinstance(node, SequenceNode):
            raise DyncoError(f"{what} must be a list of `axis: angle`, e.g. [z: psi, y: theta]",
                             self.r.loc(node))
        rotations = []
        for item in node.value:
            entries = self.r.entries(item, what) if isinstance(item, MappingNode) else []
            keys = {key for key, _, _ in entries}
            if keys == {"axis", "angle"}:
                fields = {key: value for key, _, value in entries}
                rotations.append(mb.Rotation(0, self.r.expression(
                    fields["angle"], f"angle in {what}", numeric=True),
                    self.vector(fields["axis"], f"axis in {what}")))
                continue
            if len(entries) != 1:
                raise DyncoError(f"each step of {what} is one `axis: angle`, or "
                                 "`{axis: [ax, ay, az], angle: ...}`", self.r.loc(item),
                                 "write e.g. [z: psi, y: theta, x: phi] or "
                                 "[{axis: [1, 1, 0], angle: q}]")
            axis_name, axis_node, angle = entries[0]
            if axis_name == "quaternion":
                rotations.append(self.quaternion(angle, what))
                continue
            rotations.append(mb.Rotation(self.axis(axis_node, what),
                                         self.r.expression(angle, f"angle in {what}", numeric=True)))
        return rotations

    def quaternion(self, node: Node, what: str) -> mb.Rotation:
        """`quaternion: [e0, e1, e2, e3]`: the four coordinates of the Euler parameters."""
        if not isinstance(node, SequenceNode) or len(node.value) != 4:
            raise DyncoError(f"the quaternion in {what} must be a list of four coordinates "
                             "[e0, e1, e2, e3]", self.r.loc(node),
                             "e0 the scalar part; declare the four under `coordinates:`")
        e0, e1, e2, e3 = (self.r.expression(item, f"quaternion in {what}")
                          for item in node.value)
        return mb.Rotation(0, sympy.Integer(0), quaternion=(e0, e1, e2, e3))

    def bodies(self, system: mb.MultibodyIR, node: Node) -> None:
        for name, key_node, value in self.r.entries(node, "bodies"):
            fields = {k: v for k, _, v in self.r.entries(value, f"body {name}", BODY_KEYS)}
            loc = self.r.loc(key_node)
            for key in ("mass", "inertia"):
                if key not in fields:
                    raise DyncoError(f"body {name!r} has no {key}", loc,
                                     "a body needs `mass:` and `inertia:` (about its cg)")
            frame = self.r.text(fields["frame"], "frame") if "frame" in fields else name
            cg = self.vector(fields["cg"], f"cg of body {name}") if "cg" in fields else ZERO
            mass = self.r.expression(fields["mass"], f"mass of body {name}", numeric=True)
            system.bodies[name] = mb.Body(
                name, frame, mass, cg, self.inertia(fields["inertia"], f"inertia of body {name}"),
                loc)

    def forces(self, system: mb.MultibodyIR, node: Node) -> None:
        if not isinstance(node, SequenceNode):
            raise DyncoError("forces must be a list of force elements", self.r.loc(node))
        for item in node.value:
            keys = item.value if isinstance(item, MappingNode) else []
            if any(isinstance(k, ScalarNode) and k.value == "between" for k, _ in keys):
                system.springs.append(self.spring(item))
            else:
                system.forces.append(self.force(item))

    def force(self, node: Node) -> mb.Force:
        fields = {k: v for k, _, v in self.r.entries(node, "a force", FORCE_KEYS)}
        loc = self.r.loc(node)
        if "body" not in fields or not ({"force", "torque"} & fields.keys()):
            raise DyncoError("a force element needs `body:` and `force:` or `torque:`", loc,
                             "e.g. {body: link1, point: [l, 0, 0], force: [0, 0, F], in: world}")
        optional = {key: self.vector(fields[key], f"{key} of a force") if key in fields
                    else None for key in ("point", "force", "torque")}
        return mb.Force(
            self.r.text(fields["body"], "body"), optional["point"], optional["force"] or ZERO,
            optional["torque"] or ZERO,
            self.r.text(fields["in"], "in") if "in" in fields else mb.WORLD,
            self.r.text(fields["reaction"], "reaction") if "reaction" in fields else None, loc)

    def spring(self, node: Node) -> mb.SpringDamper:
        fields = {k: v for k, _, v in self.r.entries(node, "a spring-damper", SPRING_KEYS)}
        loc = self.r.loc(node)
        between = fields["between"]
        if not isinstance(between, SequenceNode) or len(between.value) != 2:
            raise DyncoError("`between:` of a spring-damper names two bodies, [a, b]", loc)
        bodies = tuple(self.r.text(item, "a body of a spring-damper") for item in between.value)
        points = (ZERO, ZERO)
        if "points" in fields:
            pair = fields["points"]
            if not isinstance(pair, SequenceNode) or len(pair.value) != 2:
                raise DyncoError("`points:` of a spring-damper is [[xa, ya, za], [xb, yb, zb]]",
                                 self.r.loc(pair))
            points = tuple(self.vector(p, "a point of a spring-damper") for p in pair.value)
        law = {key: self.r.expression(fields[key], f"{key} of a spring-damper", numeric=True)
               if key in fields else sympy.Integer(0)
               for key in ("stiffness", "damping", "length")}
        return mb.SpringDamper((bodies[0], bodies[1]), (points[0], points[1]), law["stiffness"],
                               law["damping"], law["length"], loc)

    def kinded(self, node: Node, item: str, allowed: tuple[str, ...], kinds: tuple[str, ...]
               ) -> Iterator[tuple[str, str, dict[str, Node], SourceLoc, list[str]]]:
        """(name, what, fields, location, the kinds given) of each entry of a section whose
        entries are each of one kind (a measure's quantity, a constraint's kind)."""
        for name, key_node, value in self.r.entries(node, f"{item}s"):
            what = f"{item} {name}"
            fields = {k: v for k, _, v in self.r.entries(value, what, allowed)}
            yield name, what, fields, self.r.loc(key_node), [k for k in kinds if k in fields]

    def measures(self, system: mb.MultibodyIR, node: Node) -> None:
        for name, what, fields, loc, kinds in self.kinded(node, "measure", MEASURE_KEYS,
                                                          mb.MEASURE_QUANTITIES):
            if "frame" not in fields or len(kinds) != 1:
                raise DyncoError(f"{what} needs `frame:` and one of "
                                 f"{', '.join(mb.MEASURE_QUANTITIES)} (an axis)", loc,
                                 "e.g. `h: {frame: wheel, position: z}`")
            system.measures[name] = mb.Measure(
                name, self.r.text(fields["frame"], "frame"), kinds[0],
                self.axis(fields[kinds[0]], f"{kinds[0]} of {name}"),
                self.vector(fields["point"], f"point of {name}") if "point" in fields else ZERO,
                self.r.text(fields["in"], "in") if "in" in fields else mb.WORLD,
                self.r.unit(fields, name), self.r.doc(fields, name), loc)

    def constraints(self, system: mb.MultibodyIR, node: Node) -> None:
        for name, what, fields, loc, kinds in self.kinded(node, "constraint", CONSTRAINT_KEYS,
                                                          mb.CONSTRAINT_KINDS):
            if len(kinds) != 1:
                raise DyncoError(f"{what} needs exactly one of "
                                 f"{', '.join(mb.CONSTRAINT_KINDS)}", loc,
                                 "e.g. `loop: {position: \"l1*cos(q1) - l3*cos(q3) - d\"}`, "
                                 "`blade: {velocity: \"-sin(th)*ux + cos(th)*uy\"}` or "
                                 "`contact: {rolling: wheel, radius: R}`")
            constraint = mb.Constraint(name, kinds[0], loc)
            if kinds[0] != "rolling":
                constraint.expr = self.r.expression(fields[kinds[0]], f"{kinds[0]} of {what}")
                system.constraints[name] = constraint
                continue
            if "radius" not in fields:
                raise DyncoError(f"rolling {what} has no radius", loc,
                                 "give the wheel's `radius:` (and `tyre_radius:` for a torus)")
            constraint.body = self.r.text(fields["rolling"], f"body of {what}")
            constraint.radius = self.r.expression(fields["radius"], f"radius of {what}",
                                                  numeric=True)
            if "tyre_radius" in fields:
                constraint.tyre_radius = self.r.expression(
                    fields["tyre_radius"], f"tyre_radius of {what}", numeric=True)
            if "axle" in fields:
                constraint.axle = self.axis(fields["axle"], f"axle of {what}")
            if "height" in fields:
                constraint.height = self.flag(fields["height"], f"height of {what}")
            system.constraints[name] = constraint

    def flag(self, node: Node, what: str) -> bool:
        value = self.r.scalar(node, what)
        if not isinstance(value, bool):
            raise DyncoError(f"{what} must be true or false", self.r.loc(node))
        return value

    def dependent(self, system: mb.MultibodyIR, node: Node) -> None:
        if not isinstance(node, SequenceNode):
            raise DyncoError("dependent must be a list of coordinates and speeds",
                             self.r.loc(node), "e.g. dependent: [q2, q3, u2, u3]")
        system.dependent = [self.r.text(item, "a dependent coordinate or speed")
                            for item in node.value]
        system.dependent_loc = self.r.loc(node)
