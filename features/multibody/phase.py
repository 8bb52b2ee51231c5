"""The multibody phase: a FlatModel's multibody section -> equations, by Jourdain's principle.

For every frame, in tree order and in the frame's own components (Rill 1997, eqs 11-19):
angular velocity omega, origin velocity v, their partial derivatives with respect to the
generalized speeds z, and the remaining accelerations (the parts without z'). Bodies
then contribute (eqs 26-27)

    M_pq += m vc_p . vc_q + w_p . Theta w_q
    Q_p  += vc_p . (F - m a_R) + w_p . (T - Theta alpha_R - omega x Theta omega)

Every intermediate vector is a named variable defined from its parent's, so expressions
stay small and shared instead of being expanded. M z' = Q and the kinematics K(y) y' = z
of non-trivial speeds leave as LinearSystems, solved numerically in the generated C.
"""
from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
import sympy

from dynco.compiler.ir.flat import FlatEquation, FlatModel, FlatVariable
from dynco.compiler.ir.linear_system import CHOLESKY, LU, LinearSystem
from dynco.dsl.expr import TIME, der, symbol
from dynco.dsl.source import DyncoError, SourceLoc
from dynco.features.multibody import ir as mb
from dynco.features.multibody.articulated import explicit_accelerations
from dynco.features.multibody.composite import CompositeTree
from dynco.features.multibody.constraints import apply_constraints
from dynco.features.multibody.geometry_rates import GeometryRates
from dynco.features.multibody.quaternions import (angular_speeds, check_unit_starts,
                                                  quaternion_frames, quaternion_rates,
                                                  quaternion_rotation)
from dynco.features.multibody.vectors import (IDENTITY, ZERO, ZERO_VEC, Mat, Partials, Vec, add,
                                              cross, dot, mat_mat, mat_vec, scale, step_axis,
                                              step_rotation, transpose)

SINGULAR_CONDITION = 1e12
PREFIX = "dy_mb."


def equations_of_motion(flat: FlatModel) -> FlatModel:
    """Replace `flat.multibody` by kinematic equations, variables and linear systems."""
    system = flat.multibody
    if system is None:
        return flat
    values = numeric_values(flat)
    _check_mass_properties(system, values)
    check_unit_starts(system, values)
    builder = _Jourdain(flat, system)
    builder.assemble()
    measures = builder.measures()
    out = dataclasses.replace(flat, multibody=None,
                              variables={**flat.variables, **builder.variables},
                              equations=flat.equations + builder.kinematic_equations(),
                              linear_systems=flat.linear_systems + builder.linear_systems())
    for name, expr in measures.items():
        out.variables[name] = dataclasses.replace(out.variables[name], expr=expr)
    if system.constraints:
        out = apply_constraints(out, builder, values)
    _check_kinematics_regular(builder, values)
    return out


@dataclass
class _Motion:
    """Kinematics of a frame, all vectors in the frame's own components."""

    rotation: Mat
    """From the parent: components in this frame -> components in the parent."""
    omega: Vec
    velocity: Vec
    omega_partials: Mapping[int, Vec]
    velocity_partials: Mapping[int, Vec]
    """d omega / d z_p and d velocity / d z_p for the speeds p they depend on."""
    alpha_rest: Vec
    accel_rest: Vec
    """Angular and linear acceleration of the origin without the z' terms."""
    orientation: Mat | None = None
    position: Vec | None = None
    """World orientation A_0F and world position of the origin, made when needed."""
    introduced: frozenset[int] = frozenset()
    """The speeds that enter here: the joint's, not carried from the parent."""


class _Jourdain:
    def __init__(self, flat: FlatModel, system: mb.MultibodyIR) -> None:
        self.flat = flat
        self.system = system
        self.variables: dict[str, FlatVariable] = {}
        self.speeds = list(system.speeds)
        self.speed_symbols = [symbol(s) for s in self.speeds]
        trivial = {s.rate_of: symbol(n) for n, s in system.speeds.items() if s.rate_of}
        self.quaternions = quaternion_frames(system)
        quaternion_rate = {e: rate for name, q in self.quaternions.items()
                           for e, rate in zip(q, quaternion_rates(q, angular_speeds(system, name)))}
        self.nontrivial = [c for c in system.coordinates
                           if c not in trivial and symbol(c) not in quaternion_rate]
        self.placeholders = {c: sympy.Dummy(f"rate_{c}", real=True) for c in self.nontrivial}
        self.rates = {symbol(c): trivial.get(c, self.placeholders.get(c))
                      for c in system.coordinates}
        self.rates.update(quaternion_rate)
        self.motions: dict[str, _Motion] = {mb.WORLD: _Motion(
            IDENTITY, ZERO_VEC, ZERO_VEC, {}, {}, ZERO_VEC, ZERO_VEC, IDENTITY, ZERO_VEC)}
        self.kinematic_rows: list[tuple[mb.Speed, sympy.Expr]] = []
        self.mass: dict[tuple[int, int], sympy.Expr] = {}
        self.forces: list[sympy.Expr] = [ZERO] * len(self.speeds)
        self.tree: CompositeTree | None = None
        """Where the speeds enter at one frame each: M and Q by composite bodies."""
        self.accelerations: list[sympy.Expr] | None = None
        """z' by articulated bodies for long trees, instead of M z' = Q."""
        self.signal_rates = GeometryRates(flat, system, PREFIX)

    # -- named intermediate quantities ---------------------------------------------
    def define(self, name: str, expr: sympy.Expr) -> sympy.Expr:
        """A variable for `expr`, unless it is a number or a single name already."""
        if expr.is_Atom or (-expr).is_Atom:
            return expr
        full = PREFIX + name
        self.variables[full] = FlatVariable(full, expr, None, "", self.system.loc, alias=True)
        return symbol(full)

    def define_vec(self, name: str, v: Vec) -> Vec:
        return tuple(self.define(f"{name}_{axis}", e) for e, axis in zip(v, mb.AXES))  # type: ignore

    def define_mat(self, name: str, m: Mat) -> Mat:
        return tuple(tuple(self.define(f"{name}_{i}{j}", e) for j, e in enumerate(row))
                     for i, row in enumerate(m))  # type: ignore

    # -- time derivatives of local expressions ----------------------------------------
    def rate(self, expr: sympy.Expr) -> sympy.Expr:
        """d/dt of an expression of coordinates, speeds, time and geometry variables,
        without the z' terms."""
        total = sympy.diff(expr, TIME) + self.signal_rates.rate_terms(expr, self.rate)
        for coord in expr.free_symbols & self.rates.keys():
            total += sympy.diff(expr, coord) * self.rates[coord]
        return total

    def rate_vec(self, v: Vec) -> Vec:
        return (self.rate(v[0]), self.rate(v[1]), self.rate(v[2]))

    def partials(self, v: Vec) -> dict[int, Vec]:
        used = set().union(*(e.free_symbols for e in v))
        return {p: tuple(sympy.diff(e, z) for e in v)  # type: ignore
                for p, z in enumerate(self.speed_symbols) if z in used}

    # -- frames --------------------------------------------------------------------
    def motion(self, name: str) -> _Motion:
        if name not in self.motions:
            self.motions[name] = self.frame_motion(self.system.frames[name])
        return self.motions[name]

    def frame_motion(self, frame: mb.Frame) -> _Motion:
        parent = self.motion(frame.parent)
        self.signal_rates.check(frame)
        rotation = IDENTITY
        relative_omega = ZERO_VEC
        for step in reversed(frame.rotations):
            if step.quaternion is not None:  # the frame's whole rotation (checked alone)
                relative_omega = angular_speeds(self.system, frame.name)
                rotation = quaternion_rotation(step.quaternion)
                continue
            # omega_rel in this frame's components: each angle rate about its own axis,
            # carried through the rotations that follow it
            axis_in_frame = step_axis(step.axis, step.direction, rotation)
            relative_omega = add(relative_omega, scale(self.rate(step.angle), axis_in_frame))
            rotation = mat_mat(step_rotation(step.axis, step.direction, step.angle), rotation)
        rotation = self.define_mat(f"{frame.name}.R", rotation)
        offset = frame.translation
        offset_rate = self.rate_vec(offset)
        speeds_here = [s for s in self.system.speeds.values() if s.frame == frame.name]
        if speeds_here:
            return self.speed_frame_motion(frame, parent, rotation, relative_omega,
                                           offset_rate, speeds_here)
        self.require_trivial(frame, relative_omega + offset_rate)
        back = transpose(rotation)
        n = frame.name
        parent_omega = self.define_vec(f"{n}.wP", mat_vec(back, parent.omega))
        omega = self.define_vec(f"{n}.w", add(parent_omega, relative_omega))
        relative_partials = self.partials(relative_omega)
        omega_partials = Partials(
            parent.omega_partials.keys() | relative_partials.keys(),
            lambda p: self.define_vec(f"{n}.dw{p}", add(
                mat_vec(back, parent.omega_partials.get(p, ZERO_VEC)),
                relative_partials.get(p, ZERO_VEC))))
        alpha_rest = self.define_vec(f"{n}.aR", add(
            mat_vec(back, parent.alpha_rest), cross(parent_omega, relative_omega),
            self.rate_vec(relative_omega)))
        velocity = self.define_vec(f"{n}.v", mat_vec(back, add(
            parent.velocity, cross(parent.omega, offset), offset_rate)))
        offset_partials = self.partials(offset_rate)
        velocity_partials = Partials(
            parent.velocity_partials.keys() | parent.omega_partials.keys()
            | offset_partials.keys(),
            lambda p: self.define_vec(f"{n}.dv{p}", mat_vec(back, add(
                parent.velocity_partials.get(p, ZERO_VEC),
                cross(parent.omega_partials.get(p, ZERO_VEC), offset),
                offset_partials.get(p, ZERO_VEC)))))
        accel_rest = self.define_vec(f"{n}.accR", mat_vec(back, add(
            parent.accel_rest, cross(parent.alpha_rest, offset),
            cross(parent.omega, cross(parent.omega, offset)),
            scale(sympy.Integer(2), cross(parent.omega, offset_rate)),
            self.rate_vec(offset_rate))))
        return _Motion(rotation, omega, velocity, omega_partials, velocity_partials,
                       alpha_rest, accel_rest,
                       introduced=frozenset(relative_partials.keys() | offset_partials.keys()))

    def require_trivial(self, frame: mb.Frame, rates: tuple[sympy.Expr, ...]) -> None:
        placeholders = set(self.placeholders.values())
        for expr in rates:
            for dummy in expr.free_symbols & placeholders:
                coord = next(c for c, d in self.placeholders.items() if d == dummy)
                raise DyncoError(
                    f"frame {frame.name} moves with coordinate {coord}, which has no trivial "
                    "speed", frame.loc,
                    f"give {coord} a speed `{{rate_of: {coord}}}`, or use it only in the "
                    "geometry of a frame whose body-fixed velocities are speeds")

    def speed_frame_motion(self, frame: mb.Frame, parent: _Motion, rotation: Mat,
                           relative_omega: Vec, offset_rate: Vec, speeds: list[mb.Speed]
                           ) -> _Motion:
        """A frame whose velocity components relative to its parent, resolved in the frame,
        are speeds: v = R^T (v_P + w_P x r) + z_v, omega = R^T w_P + z_w."""
        natural = {False: mat_vec(transpose(rotation), offset_rate), True: relative_omega}
        chosen = {(s.angular, s.axis): s for s in speeds}
        vectors: dict[bool, list[sympy.Expr]] = {False: [], True: []}
        partials: dict[bool, dict[int, Vec]] = {False: {}, True: {}}
        for angular in (False, True):
            for axis in range(3):
                speed = chosen.get((angular, axis))
                component = natural[angular][axis]
                if speed is None:
                    self.require_zero(frame, angular, axis, component)
                    vectors[angular].append(ZERO)
                    continue
                if not (angular and frame.name in self.quaternions):
                    self.kinematic_rows.append((speed, component))
                vectors[angular].append(symbol(speed.name))
                unit = [ZERO, ZERO, ZERO]
                unit[axis] = sympy.Integer(1)
                partials[angular][self.speeds.index(speed.name)] = tuple(unit)  # type: ignore
        own_omega, own_velocity = tuple(vectors[True]), tuple(vectors[False])
        n, back, offset = frame.name, transpose(rotation), frame.translation
        parent_omega = self.define_vec(f"{n}.wP", mat_vec(back, parent.omega))
        omega = self.define_vec(f"{n}.w", add(parent_omega, own_omega))  # type: ignore
        velocity = self.define_vec(f"{n}.v", add(mat_vec(back, add(
            parent.velocity, cross(parent.omega, offset))), own_velocity))  # type: ignore
        omega_partials = {p: self.define_vec(f"{n}.dw{p}", mat_vec(back, w))
                          for p, w in parent.omega_partials.items()}
        velocity_partials = {
            p: self.define_vec(f"{n}.dv{p}", mat_vec(back, add(
                parent.velocity_partials.get(p, ZERO_VEC),
                cross(parent.omega_partials.get(p, ZERO_VEC), offset))))
            for p in parent.velocity_partials.keys() | parent.omega_partials.keys()}
        omega_partials.update(partials[True])
        velocity_partials.update(partials[False])
        alpha_rest = self.define_vec(f"{n}.aR", add(
            mat_vec(back, parent.alpha_rest), cross(parent_omega, own_omega)))  # type: ignore
        accel_rest = self.define_vec(f"{n}.accR", add(
            mat_vec(back, add(parent.accel_rest, cross(parent.alpha_rest, offset),
                              cross(parent.omega, cross(parent.omega, offset)))),
            scale(sympy.Integer(2), cross(parent_omega, own_velocity)),  # type: ignore
            cross(own_omega, own_velocity)))  # type: ignore
        return _Motion(rotation, omega, velocity, omega_partials, velocity_partials,
                       alpha_rest, accel_rest,
                       introduced=frozenset(partials[True].keys() | partials[False].keys()))

    def require_zero(self, frame: mb.Frame, angular: bool, axis: int,
                     component: sympy.Expr) -> None:
        if sympy.simplify(component) != 0:
            kind = "angular_velocity" if angular else "velocity"
            raise DyncoError(
                f"the {kind} of frame {frame.name} along {mb.AXES[axis]} is not a speed but "
                "is not zero either", frame.loc,
                f"declare a speed `{{frame: {frame.name}, {kind}: {mb.AXES[axis]}}}`")

    def orientation(self, name: str) -> Mat:
        motion = self.motion(name)
        if motion.orientation is None:
            parent = self.system.frames[name].parent
            motion.orientation = self.define_mat(
                f"{name}.A0", mat_mat(self.orientation(parent), motion.rotation))
        return motion.orientation

    def position(self, name: str) -> Vec:
        motion = self.motion(name)
        if motion.position is None:
            frame = self.system.frames[name]
            motion.position = self.define_vec(f"{name}.r0", add(
                self.position(frame.parent),
                mat_vec(self.orientation(frame.parent), frame.translation)))
        return motion.position

    def resolve(self, v: Vec, given_in: str, wanted_in: str) -> Vec:
        if given_in == wanted_in:
            return v
        world = v if given_in == mb.WORLD else mat_vec(self.orientation(given_in), v)
        if wanted_in == mb.WORLD:
            return world
        return mat_vec(transpose(self.orientation(wanted_in)), world)

    # -- Jourdain -----------------------------------------------------------------
    def assemble(self) -> None:
        self.tree = CompositeTree.of(self)
        for body in self.system.bodies.values():
            self.add_body(body)
        for force in self.system.forces:
            self.add_force(force)
        for spring in self.system.springs:
            self.add_spring(spring)
        self.accelerations = explicit_accelerations(self.tree)
        if self.tree is not None and self.accelerations is None:
            self.mass = self.tree.mass_matrix()
            self.forces = self.tree.generalized_forces()

    def point_partials(self, frame: str, point: Vec) -> dict[int, Vec]:
        motion = self.motion(frame)
        return {p: add(motion.velocity_partials.get(p, ZERO_VEC),
                       cross(motion.omega_partials.get(p, ZERO_VEC), point))
                for p in motion.velocity_partials.keys() | motion.omega_partials.keys()}

    def add_body(self, body: mb.Body) -> None:
        linear, angular = self.inertial_loads(body)
        if self.tree is not None:
            self.tree.add_load(body.frame, body.cg, linear, angular)
            return
        motion = self.motion(body.frame)
        name = f"{body.frame}.{body.name}"
        cg_partials = {p: self.define_vec(f"{name}.dvc{p}", v)
                       for p, v in self.point_partials(body.frame, body.cg).items()}
        inertia_omega = {p: self.define_vec(f"{name}.Iw{p}", mat_vec(body.inertia, w))
                         for p, w in motion.omega_partials.items()}
        for p in cg_partials.keys() | motion.omega_partials.keys():
            for q in cg_partials.keys() | motion.omega_partials.keys():
                if q > p:
                    continue
                term = body.mass * dot(cg_partials.get(p, ZERO_VEC), cg_partials.get(q, ZERO_VEC))
                term += dot(motion.omega_partials.get(p, ZERO_VEC), inertia_omega.get(q, ZERO_VEC))
                self.mass[p, q] = self.mass.get((p, q), ZERO) + term
        self.add_generalized(cg_partials, motion.omega_partials, linear, angular)

    def inertial_loads(self, body: mb.Body) -> tuple[Vec, Vec]:
        """Gravity less m a_cg, and -(Theta alpha_R + omega x Theta omega), in frame components."""
        motion = self.motion(body.frame)
        name = f"{body.frame}.{body.name}"
        omega = motion.omega
        cg_accel = add(motion.accel_rest, cross(motion.alpha_rest, body.cg),
                       cross(omega, cross(omega, body.cg)))
        applied = ZERO_VEC
        if self.system.gravity is not None:
            applied = scale(body.mass, self.resolve(self.system.gravity, mb.WORLD, body.frame))
        linear = self.define_vec(f"{name}.F", add(applied, scale(-body.mass, cg_accel)))
        angular = self.define_vec(f"{name}.T", scale(-1, add(
            mat_vec(body.inertia, motion.alpha_rest), cross(omega, mat_vec(body.inertia, omega)))))
        return linear, angular

    def add_generalized(self, point_partials: dict[int, Vec], omega_partials: dict[int, Vec],
                        force: Vec, torque: Vec) -> None:
        for p in point_partials.keys() | omega_partials.keys():
            self.forces[p] += (dot(point_partials.get(p, ZERO_VEC), force)
                               + dot(omega_partials.get(p, ZERO_VEC), torque))

    def add_load(self, frame: str, point: Vec, force: Vec, torque: Vec) -> None:
        """Force and torque (frame components) at `point` of `frame`."""
        if frame == mb.WORLD:
            return
        if self.tree is not None:
            self.tree.add_load(frame, point, force, torque)
            return
        self.add_generalized(self.point_partials(frame, point), self.motion(frame).omega_partials,
                             force, torque)

    def add_force(self, force: mb.Force) -> None:
        body = self.system.bodies[force.body]
        point = body.cg if force.point is None else force.point
        f = self.resolve(force.force, force.resolved_in, body.frame)
        t = self.resolve(force.torque, force.resolved_in, body.frame)
        self.add_load(body.frame, point, f, t)
        if force.reaction is None or force.reaction == mb.WORLD:
            return
        other = self.system.bodies[force.reaction].frame
        world_point = add(self.position(body.frame),
                          mat_vec(self.orientation(body.frame), point))
        other_point = self.resolve(add(world_point, scale(-1, self.position(other))),
                                   mb.WORLD, other)
        self.add_load(other, other_point, scale(-1, self.resolve(force.force, force.resolved_in, other)),
                      scale(-1, self.resolve(force.torque, force.resolved_in, other)))

    def world_point(self, body: str, point: Vec) -> tuple[str, Vec, Vec]:
        """(frame, world position, world velocity) of a point given in body coordinates."""
        if body == mb.WORLD:
            return mb.WORLD, point, ZERO_VEC
        frame = self.system.bodies[body].frame
        motion = self.motion(frame)
        position = add(self.position(frame), mat_vec(self.orientation(frame), point))
        velocity = mat_vec(self.orientation(frame),
                           add(motion.velocity, cross(motion.omega, point)))
        return frame, position, velocity

    def add_spring(self, spring: mb.SpringDamper) -> None:
        index = self.system.springs.index(spring)
        frame_a, pos_a, vel_a = self.world_point(spring.bodies[0], spring.points[0])
        frame_b, pos_b, vel_b = self.world_point(spring.bodies[1], spring.points[1])
        name = f"spring{index}"
        gap = self.define_vec(f"{name}.d", add(pos_b, scale(-1, pos_a)))
        length = self.define(f"{name}.l", sympy.sqrt(dot(gap, gap)))
        direction = self.define_vec(f"{name}.e", scale(1 / length, gap))
        length_rate = self.define(f"{name}.ldot", dot(direction, add(vel_b, scale(-1, vel_a))))
        tension = self.define(f"{name}.T", spring.stiffness * (length - spring.length)
                              + spring.damping * length_rate)
        pull = scale(tension, direction)
        for frame, point, sign in ((frame_a, spring.points[0], 1), (frame_b, spring.points[1], -1)):
            self.add_load(frame, point, self.resolve(scale(sign, pull), mb.WORLD, frame), ZERO_VEC)

    # -- results --------------------------------------------------------------------
    def measures(self) -> dict[str, sympy.Expr]:
        out = {}
        for name, measure in self.system.measures.items():
            motion = self.motion(measure.frame)
            if measure.quantity == "angular_velocity":
                vector = self.resolve(motion.omega, measure.frame, measure.resolved_in)
            elif measure.quantity == "velocity":
                local = add(motion.velocity, cross(motion.omega, measure.point))
                vector = self.resolve(local, measure.frame, measure.resolved_in)
            else:
                world = add(self.position(measure.frame),
                            mat_vec(self.orientation(measure.frame), measure.point))
                vector = self.resolve(world, mb.WORLD, measure.resolved_in)
            out[name] = vector[measure.axis]
        return out

    def kinematic_equations(self) -> list[FlatEquation]:
        trivial = [FlatEquation(der(symbol(s.rate_of)), symbol(name),
                                f"der({s.rate_of}) = {name}", s.loc)
                   for name, s in self.system.speeds.items() if s.rate_of is not None]
        return trivial + [
            FlatEquation(der(e), self.rates[e], f"der({e}) = 1/2 ({' '.join(map(str, q))}) "
                         f"(x) w of frame {name}", self.system.frames[name].loc)
            for name, q in self.quaternions.items() for e in q] + [
            FlatEquation(der(symbol(name)), z, f"der({name}) by articulated bodies",
                         self.system.loc)
            for name, z in zip(self.speeds, self.accelerations or [])]

    def kinematics_system(self) -> LinearSystem | None:
        """K(y) y' = z for the coordinates whose speeds are body-fixed velocities."""
        if not self.nontrivial and not self.kinematic_rows:
            return None
        if len(self.kinematic_rows) != len(self.nontrivial):
            raise DyncoError(
                f"{len(self.nontrivial)} coordinates without a trivial speed "
                f"({', '.join(self.nontrivial)}) but {len(self.kinematic_rows)} body-fixed "
                "speeds", self.system.loc,
                "every coordinate needs a speed: `{rate_of: q}`, or one body-fixed "
                "velocity component per coordinate of a floating frame")
        placeholders = [self.placeholders[c] for c in self.nontrivial]
        matrix: dict[tuple[int, int], sympy.Expr] = {}
        rhs = []
        zero_rates = {d: ZERO for d in placeholders}
        for row, (speed, component) in enumerate(self.kinematic_rows):
            for col, dummy in enumerate(placeholders):
                entry = sympy.diff(component, dummy)
                if entry != 0:
                    matrix[row, col] = entry
            rhs.append(symbol(speed.name) - component.xreplace(zero_rates))
        return LinearSystem(list(self.nontrivial), matrix, rhs, LU,
                            "the kinematics K(y) y' = z", self.system.loc)

    def mass_system(self) -> LinearSystem:
        return LinearSystem(list(self.speeds), {k: v for k, v in self.mass.items() if v != 0},
                            self.forces, CHOLESKY, "the mass matrix M(y) z' = Q",
                            self.system.loc)

    def linear_systems(self) -> list[LinearSystem]:
        kinematics = self.kinematics_system()
        dynamics = [self.mass_system()] if self.speeds and self.accelerations is None else []
        return ([kinematics] if kinematics else []) + dynamics


# -- numeric checks at the start point ------------------------------------------------
def numeric_values(flat: FlatModel) -> dict[sympy.Symbol, float]:
    """Parameter values and state starts at the defaults, by substitution."""
    values: dict[sympy.Symbol, sympy.Expr] = {symbol(n): p.value
                                              for n, p in flat.parameters.items()}
    values.update({symbol(n): s.start for n, s in flat.states.items()})
    for _ in range(len(values) + 1):
        pending = {k: v for k, v in values.items() if v.free_symbols}
        if not pending:
            break
        values.update({k: v.xreplace(values) for k, v in pending.items()})
    return {k: float(v) for k, v in values.items() if not v.free_symbols}


def _number(expr: sympy.Expr, values: dict[sympy.Symbol, float]) -> float:
    exact = {k: sympy.Float(v) for k, v in values.items()}
    return float(expr.xreplace(exact).subs(TIME, 0))


def _check_mass_properties(system: mb.MultibodyIR, values: dict[sympy.Symbol, float]) -> None:
    for name, body in system.bodies.items():
        mass = _number(body.mass, values)
        if not mass > 0:
            raise DyncoError(f"body {name} has mass {mass:g}", body.loc,
                             "a body's mass must be positive")
        inertia = np.array([[_number(e, values) for e in row] for row in body.inertia])
        if not np.allclose(inertia, inertia.T, rtol=1e-12, atol=0):
            raise DyncoError(f"the inertia tensor of body {name} is not symmetric", body.loc,
                             "give [[Ixx, Ixy, Ixz], [Ixy, Iyy, Iyz], [Ixz, Iyz, Izz]]")
        smallest = np.linalg.eigvalsh(inertia).min()
        if not smallest > 0:
            raise DyncoError(f"the inertia tensor of body {name} is not positive definite "
                             f"(smallest principal moment {smallest:g})", body.loc,
                             "principal moments about the cg must all be positive")


def _check_kinematics_regular(builder: _Jourdain, values: dict[sympy.Symbol, float]) -> None:
    system = builder.kinematics_system()
    if system is None:
        return
    defined = {symbol(n): v.expr for n, v in builder.variables.items()}
    matrix = np.zeros((system.size, system.size))
    for (row, col), expr in system.matrix.items():
        for _ in range(len(defined) + 1):
            if not expr.free_symbols & defined.keys():
                break
            expr = expr.xreplace(defined)
        matrix[row, col] = _number(expr, values)
    if np.linalg.cond(matrix) > SINGULAR_CONDITION:
        raise DyncoError(
            "the speed definitions are singular at the start: K(y) in K(y) y' = z cannot be "
            f"solved for der({', '.join(system.states)})", _speed_loc(builder.system),
            "body-fixed angular speeds fail where the rotation sequence is singular "
            "(e.g. pitch = 90 deg for yaw-pitch-roll); change the start values")


def _speed_loc(system: mb.MultibodyIR) -> SourceLoc:
    return next((s.loc for s in system.speeds.values() if s.frame is not None), system.loc)
