"""units: dimension check of every equation (pint), values converted to coherent SI.

Literal numbers, however they are spelled (4, 4.0, 1/2, 0.5, 1e-3):
* a number in a product or a power is dimensionless (4*beta, 0.5*m*v^2, 0.31*x/L);
* a bare number in a sum, comparison, if_else, min or max (x + 1, time <= 1)
  takes the unit of the other operands.
A coefficient that carries a unit is a parameter with that unit. Symbols without a
declared unit take whatever unit they need.
"""
from __future__ import annotations

from dataclasses import replace
from fractions import Fraction
from functools import lru_cache
from hashlib import sha256

import pint
import sympy

from dynco.compiler.cache import complete_folder
from dynco.compiler.ir.flat import FlatModel
from dynco.dsl.delays import delayed, input_name
from dynco.dsl.expr import TIME, der, noevent, pre, symbol
from dynco.dsl.source import DyncoError, SourceLoc, text_loc
from dynco.dsl.unit_grammar import canonical_unit, unit_names, where_in

Dim = tuple[tuple[str, Fraction], ...]
"""A dimension: sorted (base dimension, exponent) pairs; () is dimensionless."""
DIMENSIONLESS: Dim = ()
FREE = None
"""The dimension of something whose unit is open (an undeclared symbol, a decimal factor)."""

_SI_SYMBOLS = {"[length]": "m", "[mass]": "kg", "[time]": "s", "[current]": "A",
               "[temperature]": "K", "[substance]": "mol", "[luminosity]": "cd"}
_SAME_DIM_FUNCS = (sympy.Abs, sympy.Min, sympy.Max, sympy.floor, sympy.ceiling, noevent)


@lru_cache(maxsize=1)
def _registry() -> pint.UnitRegistry:
    """pint's units, its parsed definitions kept in the build cache: parsing them took
    0.35 s of every cold build, loading them takes 0.04 s."""
    def parse(folder):
        return pint.UnitRegistry(cache_folder=folder)
    return parse(complete_folder(pint_cache_name(), parse))


def pint_cache_name(pint_file: str = pint.__file__) -> str:
    """The cache folder of this pint installation: pint's cache names the definition files
    it read by their path, so a folder shared with another installation (another venv,
    since removed) would send it to files that are gone."""
    where = sha256(str(pint_file).encode()).hexdigest()[:16]
    return f"pint-{pint.__version__}-{where}"


def check_units(flat: FlatModel) -> FlatModel:
    """Raise a located DyncoError on any dimension mismatch; return the model in SI."""
    dims = {TIME.name: (("[time]", Fraction(1)),)}
    flat = replace(flat, parameters=_in_si(flat.parameters, dims),
                   states=_in_si(flat.states, dims), variables=_in_si(flat.variables, dims),
                   outputs=_in_si(flat.outputs, dims),
                   discrete=[replace(clock, states=_in_si(clock.states, dims))
                             for clock in flat.discrete],
                   events=replace(flat.events, variables=_in_si(flat.events.variables, dims)))
    checker = _Checker(dims)
    _check_delays(checker, flat)
    for eq in flat.equations:
        checker.equal(eq.lhs, eq.rhs, f"equation `{eq.text}`", eq.loc)
    for name, var in flat.variables.items():
        if var.expr is not None:
            checker.equal(symbol(name), var.expr, var.definition or f"the definition of {name}",
                          var.loc)
    for name, out in flat.outputs.items():
        checker.equal(symbol(name), out.expr, f"output {name}", out.loc)
    for clock in flat.discrete:
        for name, update in clock.updates.items():
            checker.equal(update.lhs, update.rhs, f"the update of {name}", update.loc)
    _check_events(checker, flat)
    _check_multibody(checker, flat)
    for name, par in flat.parameters.items():
        if not par.free:
            checker.equal(symbol(name), par.value, f"the value of {name}",
                          par.loc)
    return flat


def _check_delays(checker: "_Checker", flat: FlatModel) -> None:
    """A delay's time in seconds; its read (delayed) in its input's unit, which a line's
    input variable takes from its expression (lines in order: inner ones first)."""
    for line in flat.delays:
        checker.require(line.time, checker.dims[TIME.name], f"the delay time of {line.text}",
                        flat.variables[line.input].loc)
        if line.max_time is not None:
            checker.require(line.max_time, checker.dims[TIME.name],
                            f"the maximum delay of {line.text}", flat.variables[line.input].loc)
        try:
            dim = checker.dim(flat.variables[line.input].expr)
        except (_Mismatch, ValueError, TypeError):
            continue  # reported with the input's definition below
        if dim is not FREE:
            checker.dims[line.input] = dim


def _check_events(checker: "_Checker", flat: FlatModel) -> None:
    """Both sides of a `when` comparison alike; a set value in its target's unit."""
    for event in flat.events.events:
        checker.equal(event.condition.lhs, event.condition.rhs,
                      f"the `when` condition `{event.text}`", event.loc)
        for a in event.assignments:
            checker.equal(symbol(a.target), a.value.replace(pre, lambda x: x),
                          f"the set of {a.target}", a.loc)


MULTIBODY_UNITS = {"mass": "kg", "length": "m", "inertia": "kg*m^2", "angle": "rad",
                   "force": "N", "torque": "N*m", "stiffness": "N/m", "damping": "N*s/m",
                   "acceleration": "m/s^2", "velocity": "m/s", "angular_velocity": "rad/s",
                   "quaternion": "1"}
"""What each quantity of a `multibody:` section is measured in (its dimension counts)."""


def _check_multibody(checker: "_Checker", flat: FlatModel) -> None:
    """Masses, lengths, inertias, loads, gravity and measures in their dimensions, and a
    speed in its coordinate's unit per second (bare numbers adapt: they are SI)."""
    system = flat.multibody
    if system is None:
        return
    dims = {kind: parse_unit(unit, system.loc)[0] for kind, unit in MULTIBODY_UNITS.items()}

    def require(exprs, kind: str, what: str, loc: SourceLoc) -> None:
        for expr in exprs:
            checker.require(expr, dims[kind], f"{what} ({MULTIBODY_UNITS[kind]})", loc)

    for speed in system.speeds.values():
        if speed.rate_of is not None:
            checker.equal(symbol(speed.name), der(symbol(speed.rate_of)),
                          f"speed {speed.name} = der({speed.rate_of})", speed.loc)
        else:
            kind = "angular_velocity" if speed.angular else "velocity"
            require([symbol(speed.name)], kind, f"speed {speed.name}", speed.loc)
    for frame in system.frames.values():
        require(frame.translation, "length", f"the translation of frame {frame.name}", frame.loc)
        require([r.angle for r in frame.rotations], "angle",
                f"a rotation angle of frame {frame.name}", frame.loc)
        require([e for r in frame.rotations for e in r.quaternion or ()], "quaternion",
                f"a quaternion component of frame {frame.name}", frame.loc)
    for body in system.bodies.values():
        require([body.mass], "mass", f"the mass of body {body.name}", body.loc)
        require(body.cg, "length", f"the cg of body {body.name}", body.loc)
        require([e for row in body.inertia for e in row], "inertia",
                f"the inertia of body {body.name}", body.loc)
    for force in system.forces:
        require(force.force, "force", f"the force on {force.body}", force.loc)
        require(force.torque, "torque", f"the torque on {force.body}", force.loc)
        require(force.point or (), "length", f"the point of the force on {force.body}",
                force.loc)
    for spring in system.springs:
        what = f"the spring-damper {spring.bodies[0]} -- {spring.bodies[1]}"
        require([spring.stiffness], "stiffness", f"the stiffness of {what}", spring.loc)
        require([spring.damping], "damping", f"the damping of {what}", spring.loc)
        require([spring.length, *spring.points[0], *spring.points[1]], "length",
                f"the length or a point of {what}", spring.loc)
    require(system.gravity or (), "acceleration", "gravity", system.loc)
    for measure in system.measures.values():
        kind = "length" if measure.quantity == "position" else measure.quantity
        require(measure.point, "length", f"the point of measure {measure.name}", measure.loc)
        require([symbol(measure.name)], kind, f"measure {measure.name}", measure.loc)


def parse_unit(text: str, loc: SourceLoc) -> tuple[Dim, float]:
    """The dimension of a unit string and its factor to coherent SI."""
    reg = _registry()
    pint_text = canonical_unit(text, loc)
    for name, index in unit_names(text, loc):
        if not _known(reg, name):
            raise DyncoError(f"unknown unit {name!r} in {text!r}{where_in(text, index)}",
                             text_loc(text, index, loc),
                             "write units like kg, N*s/m, m^3, Pa, rad/s")
    try:
        quantity = reg.Quantity(1.0, pint_text)
        base = quantity.to_base_units()
    except (pint.errors.PintError, AttributeError, TypeError, ValueError, SyntaxError) as exc:
        raise DyncoError(f"unknown unit {text!r}: {exc}", text_loc(text, 0, loc),
                         "write units like kg, N*s/m, m^3, Pa, rad/s") from None
    if reg.Quantity(0.0, pint_text).to_base_units().magnitude != 0:
        raise DyncoError(f"unit {text!r} has an offset from SI", text_loc(text, 0, loc),
                         "use K instead")
    dim = tuple(sorted((name, Fraction(exp).limit_denominator(1000))
                       for name, exp in quantity.dimensionality.items() if exp))
    return dim, float(base.magnitude)


def _known(reg: pint.UnitRegistry, name: str) -> bool:
    try:
        return name in reg
    except (pint.errors.PintError, AttributeError, TypeError, ValueError):  # `_`, say
        return False


def _in_si(table: dict, dims: dict[str, Dim]) -> dict:
    """The table with each declared unit parsed into `dims` and its item converted to SI."""
    converted = {}
    for key, item in table.items():
        if item.unit is not None:
            dims[item.name], factor = parse_unit(item.unit, item.loc)
            if factor != 1.0:
                item = _to_si(item, factor, dims[item.name])
        converted[key] = item
    return converted


def _to_si(item, factor: float, dim: Dim):
    """A copy with a numeric value or start value scaled to SI, and the unit in SI."""
    changes = {"unit": describe(dim) if dim else "1"}
    if hasattr(item, "nominal"):
        changes["nominal"] = item.nominal * factor
    for attr in ("value", "start"):
        value = getattr(item, attr, None)
        if value is not None and not value.free_symbols:
            changes[attr] = sympy.Float(float(value) * factor, 17)
    return replace(item, **changes)


def describe(dim: Dim) -> str:
    """A dimension in SI base units, e.g. kg*m/s^2."""
    if not dim:
        return "dimensionless (1)"
    num = [_power(_SI_SYMBOLS.get(b, b), e) for b, e in dim if e > 0]
    den = [_power(_SI_SYMBOLS.get(b, b), -e) for b, e in dim if e < 0]
    text = "*".join(num) or "1"
    if den:
        text += "/" + (den[0] if len(den) == 1 else "(" + "*".join(den) + ")")
    return text


def _power(symbol: str, exp: Fraction) -> str:
    if exp == 1:
        return symbol
    return f"{symbol}^{exp}" if exp.denominator == 1 else f"{symbol}^({exp})"


def _mul(a: Dim, b: Dim, scale: Fraction = Fraction(1)) -> Dim:
    total: dict[str, Fraction] = dict(a)
    for name, exp in b:
        total[name] = total.get(name, Fraction(0)) + exp * scale
    return tuple(sorted((n, e) for n, e in total.items() if e))


def _pow(a: Dim, exp: Fraction) -> Dim:
    return tuple((n, e * exp) for n, e in a if e * exp)


UNIT_HINT = ("check the units declared for the names in it; a numeric coefficient that "
             "carries a unit can be written as a parameter with that unit")


class _Mismatch(Exception):
    def __init__(self, left: sympy.Expr, left_dim: Dim, right: sympy.Expr, right_dim: Dim):
        super().__init__()
        self.sides = ((left, left_dim), (right, right_dim))


class _Checker:
    def __init__(self, dims: dict[str, Dim]) -> None:
        self.dims = dims

    def equal(self, lhs: sympy.Expr, rhs: sympy.Expr, what: str, loc: SourceLoc) -> None:
        try:
            self.same([lhs, rhs])
        except _Mismatch as exc:
            (a, da), (b, db) = exc.sides
            raise DyncoError(
                f"unit mismatch in {what}: `{_show(a)}` is {describe(da)} but `{_show(b)}` is "
                f"{describe(db)}", loc, UNIT_HINT) from None
        except (ValueError, TypeError):
            raise DyncoError(f"cannot work out the units of {what}", loc,
                             "powers of quantities with units need constant exponents") from None

    def require(self, expr: sympy.Expr, dim: Dim, what: str, loc: SourceLoc) -> None:
        """`expr` of dimension `dim`, where its dimension is known."""
        try:
            found = self.same([expr])
        except _Mismatch as exc:  # inside expr
            (a, da), (b, db) = exc.sides
            raise DyncoError(f"unit mismatch in {what}: `{_show(a)}` is {describe(da)} but "
                             f"`{_show(b)}` is {describe(db)}", loc, UNIT_HINT) from None
        except (ValueError, TypeError):
            raise DyncoError(f"cannot work out the units of {what}", loc,
                             "powers of quantities with units need constant exponents") from None
        if found is not FREE and found != dim:
            raise DyncoError(f"unit mismatch in {what}: `{_show(expr)}` is {describe(found)}",
                             loc, UNIT_HINT)

    def same(self, exprs) -> Dim | None:
        """The common dimension of `exprs` (bare numbers adapt), or raise _Mismatch."""
        found: tuple[sympy.Expr, Dim] | None = None
        for expr in exprs:
            if expr.is_Number:
                continue
            dim = self.dim(expr)
            if dim is FREE:
                continue
            if found is None:
                found = (expr, dim)
            elif found[1] != dim:
                raise _Mismatch(found[0], found[1], expr, dim)
        return found[1] if found else FREE

    def dim(self, expr: sympy.Expr) -> Dim | None:
        if expr.is_Number:
            return DIMENSIONLESS
        if expr.is_Symbol:
            return self.dims.get(expr.name, FREE)
        if isinstance(expr, sympy.NumberSymbol) or expr in (sympy.true, sympy.false):
            return DIMENSIONLESS
        if isinstance(expr, der):
            inner = self.dim(expr.args[0])
            return FREE if inner is FREE else _mul(inner, self.dims[TIME.name], Fraction(-1))
        if expr.is_Add:
            return self.same(expr.args)
        if expr.is_Mul:
            return self.product(expr.args)
        if expr.is_Pow:
            return self.power(*expr.args)
        if isinstance(expr, sympy.Piecewise):
            for _, cond in expr.args:
                self.dim(cond)
            return self.same([value for value, _ in expr.args])
        if isinstance(expr, sympy.core.relational.Relational):
            self.same(expr.args)
            return DIMENSIONLESS
        if isinstance(expr, (sympy.And, sympy.Or, sympy.Not)):
            for arg in expr.args:
                self.dim(arg)
            return DIMENSIONLESS
        if isinstance(expr, _SAME_DIM_FUNCS):
            return self.same(expr.args)
        if isinstance(expr, delayed):
            return self.dims.get(input_name(int(expr.args[0])), FREE)
        if isinstance(expr, sympy.atan2):
            self.same(expr.args)
            return DIMENSIONLESS
        if isinstance(expr, sympy.sign):
            self.dim(expr.args[0])
            return DIMENSIONLESS
        for arg in expr.args:
            self.require_dimensionless(arg, expr)
        return DIMENSIONLESS

    def product(self, factors) -> Dim | None:
        dims = [self.dim(factor) for factor in factors]  # every factor checked inside
        if any(dim is FREE for dim in dims):
            return FREE
        total: Dim = DIMENSIONLESS
        for dim in dims:
            total = _mul(total, dim)
        return total

    def power(self, base: sympy.Expr, exponent: sympy.Expr) -> Dim | None:
        self.require_dimensionless(exponent, base ** exponent)
        base_dim = self.dim(base)
        if base_dim is FREE or base_dim == DIMENSIONLESS:
            return base_dim
        if not exponent.is_Number:
            raise ValueError("symbolic exponent of a quantity with a unit")
        return _pow(base_dim, Fraction(str(exponent)) if exponent.is_Rational
                    else Fraction(float(exponent)).limit_denominator(1000))

    def require_dimensionless(self, arg: sympy.Expr, context: sympy.Expr) -> None:
        dim = self.dim(arg)
        if dim not in (FREE, DIMENSIONLESS):
            raise _Mismatch(arg, dim, context, DIMENSIONLESS)


def _show(expr: sympy.Expr) -> str:
    text = sympy.sstr(expr).replace("**", "^")
    return text if len(text) <= 60 else text[:57] + "..."
