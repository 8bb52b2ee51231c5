"""Constraints of a multibody system: position (holonomic), velocity (nonholonomic), rolling.

Coordinate partitioning (docs/multibody.md): the `dependent:` coordinates become algebraic
unknowns solved from the position constraints f(y, t) = 0 (a nonlinear loop: Newton's
method in the generated C, from the last solution), the dependent speeds algebraic
unknowns solved from the velocity rows A(y, t) z + b(y, t) = 0. Both hold to the solver's
tolerance at every right-hand side, so the constraints do not drift. The accelerations
follow from Jourdain's principle with the constraint Jacobian:

    [M  A^T] [z'    ]   [Q         ]
    [A  0  ] [lambda] = [-(A z + b)' without the z' terms]

one LU-solved system whose z' rows of the independent speeds are the state derivatives
(the same as Kane's equations in the independent speeds; lambda are the constraint
forces). Each velocity row is either the rate of a position constraint, a user's velocity
constraint, or the velocity of a wheel's contact point (rolling without slip).
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

import numpy as np
import sympy

from dynco.compiler.ir.flat import FlatEquation, FlatModel, FlatVariable
from dynco.compiler.ir.linear_system import CHOLESKY, LU, LinearSystem
from dynco.compiler.ir.system import derivative_symbol
from dynco.dsl.expr import TIME, der, symbol
from dynco.dsl.source import DyncoError, SourceLoc
from dynco.features.multibody import ir as mb
from dynco.features.multibody.vectors import ZERO, add, cross, dot, scale

NEWTON_TOLERANCE = 1e-10
RANK_TOLERANCE = 1e-9
LAMBDA = "dy_mb.lambda."
SPEED = "dy_mb.dependent."


@dataclass
class VelocityRow:
    """sum_p coefficients[p] z_p + free = 0, and its rate without the z' terms."""

    label: str
    constraint: mb.Constraint
    coefficients: dict[int, sympy.Expr]
    free: sympy.Expr
    rest: sympy.Expr


@dataclass
class PositionRow:
    label: str
    constraint: mb.Constraint
    residual: sympy.Expr


def apply_constraints(flat: FlatModel, builder: Any, values: dict[sympy.Symbol, float]
                      ) -> FlatModel:
    """`flat` (the multibody phase's result) with the dependent coordinates and speeds
    solved from the constraints and the mass-matrix system augmented by them."""
    system: mb.MultibodyIR = builder.system
    positions, velocities = _Rows(builder).all()
    _check_at_start(builder, positions, velocities, values)
    dependent = set(system.dependent)
    states = {n: s for n, s in flat.states.items() if n not in dependent}
    variables = {**flat.variables, **builder.variables}
    for name in system.dependent:
        state = flat.states[name]
        # a dependent speed is the solution of the dependent-speed system below
        expr = derivative_symbol(SPEED + name) if name in system.speeds else None
        variables[name] = FlatVariable(name, expr, state.unit, state.doc, state.loc,
                                       start=state.start)
    removed = {der(symbol(n)) for n in dependent}
    equations = [eq for eq in flat.equations if eq.lhs not in removed]
    equations += [FlatEquation(ZERO, row.residual, f"0 = {row.label}", row.constraint.loc)
                  for row in positions]
    mass = [s for s in flat.linear_systems if s.states == builder.speeds]
    others = [s for s in flat.linear_systems if s.states != builder.speeds]
    return dataclasses.replace(flat, states=states, variables=variables, equations=equations,
                               linear_systems=others + [
                                   _dependent_speeds(velocities, builder.speeds, system),
                                   _augmented(mass[0], velocities, system)])


def _dependent_speeds(rows: list[VelocityRow], speeds: list[str], system: mb.MultibodyIR
                      ) -> LinearSystem:
    """A_d z_d = -(A_i z_i + b), solved by LU with pivoting in C (a symbolic solve would
    pivot on entries that vanish at some configurations, the upright bicycle's)."""
    columns = {speeds.index(n): j for j, n in
               enumerate(n for n in system.dependent if n in system.speeds)}
    matrix: dict[tuple[int, int], sympy.Expr] = {}
    rhs = []
    for i, row in enumerate(rows):
        known = [row.free]
        for p, coefficient in row.coefficients.items():
            if p in columns:
                matrix[i, columns[p]] = coefficient
            else:
                known.append(coefficient * symbol(speeds[p]))
        rhs.append(-sympy.Add(*known))
    names = [SPEED + n for n in system.dependent if n in system.speeds]
    return LinearSystem(names, matrix, rhs, LU, "the dependent speeds A_d z_d = -(A_i z_i + b)",
                        system.loc)


def _augmented(mass: LinearSystem, rows: list[VelocityRow], system: mb.MultibodyIR
               ) -> LinearSystem:
    """[M A^T; A 0] [z'; lambda] = [Q; -rest], solved by LU."""
    n = mass.size
    matrix = dict(mass.matrix)
    if mass.method == CHOLESKY:
        matrix.update({(col, row): e for (row, col), e in mass.matrix.items()})
    for i, row in enumerate(rows):
        for p, coefficient in row.coefficients.items():
            matrix[n + i, p] = coefficient
            matrix[p, n + i] = coefficient
    multipliers = [f"{LAMBDA}{row.label}" for row in rows]
    return LinearSystem(mass.states + multipliers, matrix,
                        mass.rhs + [-row.rest for row in rows], LU,
                        "the constrained dynamics [M A^T; A 0] [z'; lambda] = [Q; -A' z]",
                        system.loc)


class _Rows:
    """The position and velocity rows of every constraint, in declaration order."""

    def __init__(self, builder: Any) -> None:
        self.b = builder
        self.speeds = [symbol(s) for s in builder.speeds]

    def all(self) -> tuple[list[PositionRow], list[VelocityRow]]:
        positions: list[PositionRow] = []
        velocities: list[VelocityRow] = []
        for c in self.b.system.constraints.values():
            if c.kind == "position":
                positions.append(PositionRow(c.name, c, c.expr))
                velocities.append(self.expression_row(c.name, c, self.trivial_rate(c, c.expr)))
            elif c.kind == "velocity":
                velocities.append(self.expression_row(c.name, c, c.expr))
            else:
                self.rolling(c, positions, velocities)
        return positions, velocities

    def trivial_rate(self, c: mb.Constraint, expr: sympy.Expr) -> sympy.Expr:
        rate = self.b.rate(expr)
        for dummy in rate.free_symbols & set(self.b.placeholders.values()):
            coordinate = next(n for n, d in self.b.placeholders.items() if d == dummy)
            raise DyncoError(f"constraint {c.name} uses coordinate {coordinate}, which has no "
                             "trivial speed", c.loc,
                             f"give {coordinate} a speed `{{rate_of: {coordinate}}}`")
        return rate

    def expression_row(self, label: str, c: mb.Constraint, g: sympy.Expr) -> VelocityRow:
        coefficients = {p: sympy.diff(g, z) for p, z in enumerate(self.speeds)
                        if z in g.free_symbols}
        free = g.xreplace({z: ZERO for z in self.speeds})
        return VelocityRow(label, c, coefficients, free, self.trivial_rate(c, g))

    def rolling(self, c: mb.Constraint, positions: list[PositionRow],
                velocities: list[VelocityRow]) -> None:
        """A wheel (disc, or torus with tyre_radius) on the ground z = 0: the material
        point at the contact has no velocity; its height is zero."""
        b = self.b
        frame = b.system.bodies[c.body].frame
        self.require_steady(c, frame)
        name = f"rolling.{c.name}"
        world = b.orientation(frame)
        motion = b.motion(frame)
        up = (world[2][0], world[2][1], world[2][2])  # the world's z in wheel components
        axle = tuple(sympy.Integer(int(i == c.axle)) for i in range(3))
        tilt = up[c.axle]
        across = b.define(f"{name}.n", sympy.sqrt(1 - tilt ** 2))
        down = b.define_vec(f"{name}.u", scale(1 / across, add(up, scale(-tilt, axle))))
        contact = b.define_vec(f"{name}.rc", add(scale(-c.radius, down),
                                                 scale(-c.tyre_radius, up)))
        omega = motion.omega
        up_rate = cross(up, omega)  # the world's z is fixed: its components turn with -omega
        plane_rate = add(up_rate, scale(-up_rate[c.axle], axle))
        down_rate = scale(1 / across, add(plane_rate, scale(-dot(down, plane_rate), down)))
        contact_rate = add(scale(-c.radius, down_rate), scale(-c.tyre_radius, up_rate))
        accel = b.define_vec(f"{name}.a", add(
            motion.accel_rest, cross(motion.alpha_rest, contact),
            cross(omega, cross(omega, contact)), cross(omega, contact_rate)))
        partials = {p: b.define_vec(f"{name}.dv{p}", v)
                    for p, v in b.point_partials(frame, contact).items()}
        for axis in range(3 if c.height else 2):
            direction = world[axis]
            coefficients = {p: b.define(f"{name}.A{axis}_{p}", dot(direction, v))
                            for p, v in partials.items()}
            velocities.append(VelocityRow(f"{c.name}.v{mb.AXES[axis]}", c, coefficients, ZERO,
                                          dot(direction, accel)))
        if c.height:
            height = b.position(frame)[2] + dot(up, contact)
            positions.append(PositionRow(f"{c.name}.height", c, self.expanded(height)))

    def expanded(self, expr: sympy.Expr) -> sympy.Expr:
        """`expr` in the coordinates: the loop solving a position constraint must see the
        dependent coordinates in it, not the named values defined from them."""
        defined = {symbol(n): v.expr for n, v in self.b.variables.items()}
        while expr.free_symbols & defined.keys():
            expr = expr.xreplace(defined)
        return expr

    def require_steady(self, c: mb.Constraint, frame: str) -> None:
        """The rows assume geometry without explicit time (b = 0)."""
        while frame != mb.WORLD:
            f = self.b.system.frames[frame]
            exprs = [r.angle for r in f.rotations] + list(f.translation)
            signals = self.b.signal_rates.variables.keys()
            if any(e.has(TIME) or e.free_symbols & signals for e in exprs):
                raise DyncoError(f"rolling constraint {c.name}: frame {frame} moves with time",
                                 c.loc, "a rolling wheel's frames may use coordinates and "
                                 "parameters only, not time or variables")
            frame = f.parent


# -- checks at the start point ---------------------------------------------------------
class _Partial:
    """Expressions with the named variables and numbers substituted, the dependent
    coordinates left as symbols."""

    def __init__(self, builder: Any, values: dict[sympy.Symbol, float],
                 kept: list[sympy.Symbol]) -> None:
        self.variables = builder.variables  # grows while the checks define positions
        self.known: dict[sympy.Symbol, sympy.Expr] = {
            k: sympy.Float(v) for k, v in values.items() if k not in kept}
        self.known[TIME] = ZERO

    def __call__(self, expr: sympy.Expr) -> sympy.Expr:
        for sym in expr.free_symbols:
            if sym.name in self.variables and sym not in self.known:
                self.known[sym] = self(self.variables[sym.name].expr)
        return expr.xreplace(self.known)


def _check_at_start(builder: Any, positions: list[PositionRow], velocities: list[VelocityRow],
                    values: dict[sympy.Symbol, float]) -> None:
    system: mb.MultibodyIR = builder.system
    coordinates = [symbol(n) for n in system.dependent if n in system.coordinates]
    partial = _Partial(builder, values, coordinates)
    solved = _solve_positions(positions, coordinates, partial, system)
    exact = {k: sympy.Float(v) for k, v in zip(coordinates, solved)}

    def number(expr: sympy.Expr) -> float:
        return float(partial(expr).xreplace(exact))

    for c in system.constraints.values():
        if c.kind == "rolling" and not c.height:
            frame = system.bodies[c.body].frame
            tilt = number(builder.orientation(frame)[2][c.axle])
            height = number(builder.position(frame)[2]) - number(c.radius) * np.sqrt(
                max(1 - tilt ** 2, 0)) - number(c.tyre_radius)
            if abs(height) > 1e-9 * max(abs(number(c.radius + c.tyre_radius)), 1):
                raise DyncoError(f"the wheel of rolling constraint {c.name} is {height:g} above "
                                 "the ground at the start", c.loc,
                                 "set `height: true` and list a dependent coordinate that "
                                 "the contact determines, or change the start values")
    matrix = np.array([[number(row.coefficients.get(p, ZERO)) for p in range(len(builder.speeds))]
                       for row in velocities])
    free = np.array([number(row.free) for row in velocities])
    _check_rank(matrix, free, velocities, builder.speeds, system)


def _solve_positions(rows: list[PositionRow], unknowns: list[sympy.Symbol], partial: _Partial,
                     system: mb.MultibodyIR) -> np.ndarray:
    """Newton's method on the position constraints from the dependent coordinates' starts."""
    guess = np.array([_start(system, u) for u in unknowns])
    if not rows:
        return guess
    residuals = [partial(row.residual) for row in rows]
    jacobian = sympy.Matrix([[sympy.diff(r, u) for u in unknowns] for r in residuals])
    f = sympy.lambdify(unknowns, residuals, "numpy")
    j = sympy.lambdify(unknowns, jacobian, "numpy")
    x = guess
    for _ in range(50):
        value = np.asarray(f(*x), dtype=float)
        if np.max(np.abs(value)) < NEWTON_TOLERANCE:
            return x
        slope = np.asarray(j(*x), dtype=float)
        tol = RANK_TOLERANCE * max(1, np.abs(slope).max())
        rank = np.linalg.matrix_rank(slope, tol)
        if rank < len(rows):
            consistent = np.linalg.matrix_rank(np.column_stack([slope, value]), tol) == rank
            _raise_dependent_rows(slope, [r.label for r in rows],
                                  [r.constraint.loc for r in rows],
                                  "with respect to the dependent coordinates "
                                  f"{', '.join(map(str, unknowns))}",
                                  "redundant" if consistent else "inconsistent")
        x = x - np.linalg.solve(slope, value)
    worst = [r.label for r, v in zip(rows, np.asarray(f(*x), dtype=float))
             if abs(v) > NEWTON_TOLERANCE]
    raise DyncoError(f"the position constraints {', '.join(worst)} cannot be satisfied near the "
                     "start values: they are inconsistent", rows[0].constraint.loc,
                     "check the constraints and the dependent coordinates' start guesses")


def _start(system: mb.MultibodyIR, unknown: sympy.Symbol) -> float:
    value = system.coordinates[unknown.name].start
    return float(value) if value.is_number else 0.0


def _check_rank(matrix: np.ndarray, free: np.ndarray, rows: list[VelocityRow],
                speeds: list[str], system: mb.MultibodyIR) -> None:
    labels = [r.label for r in rows]
    locs = [r.constraint.loc for r in rows]
    loc = locs[0] if rows else system.loc
    scale_ = max(1.0, np.abs(matrix).max()) if matrix.size else 1.0
    tol = RANK_TOLERANCE * scale_
    rank = np.linalg.matrix_rank(matrix, tol) if matrix.size else 0
    if rank < len(rows):
        augmented = np.column_stack([matrix, free])
        consistent = np.linalg.matrix_rank(augmented, tol) == rank
        _raise_dependent_rows(matrix, labels, locs, "in the speeds",
                              "redundant" if consistent else "inconsistent")
    columns = [speeds.index(n) for n in system.dependent if n in system.speeds]
    if np.linalg.matrix_rank(matrix[:, columns], tol) < len(rows):
        chosen = [speeds[i] for i in columns]
        raise DyncoError(f"the constraints do not determine the dependent speeds "
                         f"{', '.join(chosen)} at the start", system.dependent_loc or loc,
                         "choose dependent speeds whose columns of the constraint Jacobian "
                         "are independent (Kane's choice of independent speeds)")


def _raise_dependent_rows(matrix: np.ndarray, labels: list[str], locs: list[SourceLoc],
                          where: str, kind: str) -> None:
    """Name the rows that a combination of the others reproduces (located at the first)."""
    tol = RANK_TOLERANCE * max(1.0, np.abs(matrix).max())
    rank = np.linalg.matrix_rank(matrix, tol)
    involved = [i for i in range(len(labels))
                if np.linalg.matrix_rank(np.delete(matrix, i, axis=0), tol) == rank]
    raise DyncoError(f"the constraints {', '.join(labels[i] for i in involved)} are {kind}: "
                     f"their rows {where} are linearly dependent at the start",
                     locs[involved[0]],
                     "remove one of them" if kind == "redundant" else
                     "they contradict each other; remove or correct one")
