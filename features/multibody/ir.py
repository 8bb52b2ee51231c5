"""The `multibody:` section of a model: coordinates, speeds, frames, bodies, forces.

Vectors are 3-tuples of expressions. Frame geometry is relative to a parent frame;
`world` is the inertial frame. Every frame and body name lives in the model's own
multibody namespace; flattening prefixes them like any other name.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import sympy

from dynco.dsl.source import SourceLoc

WORLD = "world"
AXES = ("x", "y", "z")
Vector = tuple[sympy.Expr, sympy.Expr, sympy.Expr]
Matrix3 = tuple[Vector, Vector, Vector]


@dataclass
class Coordinate:
    """A generalized coordinate y_i; a state of the model."""

    name: str
    start: sympy.Expr
    unit: str | None
    doc: str
    loc: SourceLoc


@dataclass
class Speed:
    """A generalized speed z_j; a state of the model.

    Trivial (`rate_of` set): z_j = der(rate_of). Non-trivial (`frame` set): z_j is the
    component `axis` of the frame's velocity (or angular velocity) relative to the
    world, resolved in the frame itself: Rill's body-fixed speeds of a floating base.
    """

    name: str
    start: sympy.Expr
    unit: str | None
    doc: str
    loc: SourceLoc
    rate_of: str | None = None
    frame: str | None = None
    angular: bool = False
    axis: int = 0


@dataclass
class Rotation:
    """One rotation by `angle` about an axis of the frame rotated so far: x, y or z (`axis`
    0, 1, 2), or, with `direction` set, the fixed axis of those components (any length).

    With `quaternion` set (four coordinates e0..e3, the Euler parameters), the frame's whole
    rotation instead: the rotation of the unit quaternion e / |e|, whose rates follow from
    the frame's angular-velocity speeds (features/multibody/quaternions.py)."""

    axis: int
    angle: sympy.Expr
    direction: Vector | None = None
    quaternion: tuple[sympy.Expr, sympy.Expr, sympy.Expr, sympy.Expr] | None = None


@dataclass
class Frame:
    """Origin at `translation` (parent components), then rotated by `rotations` in order."""

    name: str
    parent: str
    rotations: list[Rotation]
    translation: Vector
    loc: SourceLoc


@dataclass
class Body:
    """A rigid body fixed in `frame`; cg in frame components, inertia about the cg likewise."""

    name: str
    frame: str
    mass: sympy.Expr
    cg: Vector
    inertia: Matrix3
    loc: SourceLoc


@dataclass
class Force:
    """Force and torque on `body` at `point` (body-frame components; None: the cg).

    `force` and `torque` are resolved in frame `resolved_in`. A `reaction` body takes the
    opposite force at the same point in space and the opposite torque.
    """

    body: str
    point: Vector | None
    force: Vector
    torque: Vector
    resolved_in: str
    reaction: str | None
    loc: SourceLoc


@dataclass
class SpringDamper:
    """A point-to-point spring and damper: tension k (l - length) + d l' along the line."""

    bodies: tuple[str, str]
    points: tuple[Vector, Vector]
    stiffness: sympy.Expr
    damping: sympy.Expr
    length: sympy.Expr
    loc: SourceLoc


@dataclass
class Measure:
    """A model variable holding a kinematic quantity of a point of a frame.

    `quantity` is position (of the point, from the world origin), velocity (of the point)
    or angular_velocity (of the frame), all relative to the world, resolved in `resolved_in`.
    """

    name: str
    frame: str
    quantity: str
    axis: int
    point: Vector
    resolved_in: str
    unit: str | None
    doc: str
    loc: SourceLoc


MEASURE_QUANTITIES = ("position", "velocity", "angular_velocity")


@dataclass
class Constraint:
    """A constraint on the motion (features/multibody/constraints.py).

    position: `expr` = f(y, t) = 0 (holonomic); velocity: `expr` = g(y, z, t) = 0, linear
    in the speeds (nonholonomic); rolling: the wheel `body` (its frame's origin the wheel
    centre, `axle` an axis of that frame) rolls without slip on the ground z = 0 of the
    world; `height` also makes its contact height a position constraint.
    """

    name: str
    kind: str
    loc: SourceLoc
    expr: sympy.Expr = sympy.Integer(0)
    body: str = ""
    radius: sympy.Expr = sympy.Integer(0)
    tyre_radius: sympy.Expr = sympy.Integer(0)
    axle: int = 1
    height: bool = False


CONSTRAINT_KINDS = ("position", "velocity", "rolling")


@dataclass
class MultibodyIR:
    loc: SourceLoc
    coordinates: dict[str, Coordinate] = field(default_factory=dict)
    speeds: dict[str, Speed] = field(default_factory=dict)
    frames: dict[str, Frame] = field(default_factory=dict)
    bodies: dict[str, Body] = field(default_factory=dict)
    forces: list[Force] = field(default_factory=list)
    springs: list[SpringDamper] = field(default_factory=list)
    measures: dict[str, Measure] = field(default_factory=dict)
    gravity: Vector | None = None
    """Gravitational acceleration in world components, applied to every body."""
    constraints: dict[str, Constraint] = field(default_factory=dict)
    dependent: list[str] = field(default_factory=list)
    """Coordinates and speeds solved from the constraints instead of integrated."""
    dependent_loc: SourceLoc | None = None

    def member_kind(self, name: str) -> str | None:
        """What `name` is to the rest of the model: coordinates and speeds are states."""
        if name in self.coordinates or name in self.speeds:
            return "state"
        return "variable" if name in self.measures else None

    def signal_names(self) -> dict[str, SourceLoc]:
        names: dict[str, SourceLoc] = {}
        for table in (self.coordinates, self.speeds, self.measures):
            names.update({name: item.loc for name, item in table.items()})
        return names
