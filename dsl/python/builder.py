"""The Python DSL: build the same ModelIR as a YAML file, from Python code.

    m = Model("Tank")
    A = m.parameter("A", 2.0, unit="m^2")
    h = m.state("h", start=1.0, unit="m")
    m.equation(A * der(h), -0.1 * sqrt(h))
"""
from __future__ import annotations

import sys
from pathlib import Path

import sympy

from dynco.dsl.expr import evaluate_constant, parse_equation, parse_expression, symbol
from dynco.dsl.ir import model as ir
from dynco.dsl.ir.solvers import LINEAR_SOLVERS
from dynco.dsl.shapes import (Shape, describe, element_equations, fit, is_matrix, new_shape,
                              parse_matrix, parse_scalar, parse_shaped_equation)
from dynco.dsl.source import DyncoError, SourceLoc
from dynco.dsl.validate import validate
from dynco.dsl.yaml.model import ModelFiles
from dynco.features.events.builder import add_discrete_variable, add_event
from dynco.features.multibody.builder import Multibody
from dynco.features.noise.builder import new_signal
from dynco.features.multibody.ir import MultibodyIR
from dynco.features.ports.builder import PortRef, acausal_connection, new_port
from dynco.features.ports.ir import Port
from dynco.features.tables.builder import TableRef, new_table

Value = float | int | str | sympy.Expr
Shaped = list | tuple | sympy.MatrixBase
"""A shaped declaration's value: a list (of rows), a sympy matrix (or one matrix
expression as text)."""
Declared = sympy.Symbol | sympy.ImmutableMatrix


def _caller() -> SourceLoc:
    """The user's line that called into the DSL."""
    frame = sys._getframe(1)
    here = frame.f_code.co_filename
    while frame is not None and frame.f_code.co_filename == here:
        frame = frame.f_back
    return SourceLoc(frame.f_code.co_filename, frame.f_lineno, 1) if frame else SourceLoc("<python>")


class ComponentRef:
    """A component instance; `plant.y` is the symbol of its member y, `r.p` its port p."""

    def __init__(self, name: str, ports: dict[str, Port]) -> None:
        self._name = name
        self._ports = ports

    def __getattr__(self, member: str) -> sympy.Symbol | PortRef:
        if member.startswith("_"):
            raise AttributeError(member)
        if member in self._ports:
            return PortRef(f"{self._name}.{member}", self._ports[member].domain)
        return symbol(f"{self._name}.{member}")


class Model:
    """A model under construction; `build()` returns the validated ModelIR."""

    def __init__(self, name: str, doc: str = "") -> None:
        self._ir = ir.ModelIR(name=name, loc=_caller(), doc=doc)
        self._files = ModelFiles()
        self._shapes: dict[str, Shape] = {}
        """The vector and matrix names declared so far (dsl/shapes.py)."""

    def parameter(self, name: str, value: Value | Shaped, unit: str | None = None,
                  doc: str = "", shape: tuple[int, ...] | None = None) -> Declared:
        """`shape=(n,)` or `(rows, columns)`: a vector or matrix of scalar parameters
        `name_i` / `name_i_j` (docs/model-format.md, "Vectors and matrices"), given as a
        list (of rows), a sympy matrix or one matrix expression; returned as its matrix."""
        loc = _caller()
        for element, item in self._declare(name, shape, False, value, loc, "parameter"):
            self._ir.parameters[element] = ir.Parameter(element, item, unit, doc, loc)
        return self._declared(name)

    def input(self, name: str, value: Value | None = None, unit: str | None = None,
              doc: str = "") -> sympy.Symbol:
        loc = _caller()
        default = None if value is None else _expr(value, loc)
        self._ir.inputs[name] = ir.Input(name, default, unit, doc, loc)
        return symbol(name)

    def state(self, name: str, start: Value | Shaped = 0, unit: str | None = None,
              doc: str = "", nominal: float = 1.0, shape: tuple[int, ...] | None = None,
              symmetric: bool = False) -> Declared:
        """`shape`, `symmetric`: a vector or (symmetric) matrix state, as parameter()."""
        loc = _caller()
        if symmetric and shape is None:
            raise DyncoError(f"state {name!r} is symmetric but has no shape", loc,
                             "add shape=(n, n)")
        weight = evaluate_constant(nominal, loc)
        for element, item in self._declare(name, shape, symmetric, start, loc, "state"):
            self._ir.states[element] = ir.State(element, item, unit, doc, loc, weight)
        return self._declared(name)

    def variable(self, name: str, expr: Value | Shaped | None = None, unit: str | None = None,
                 doc: str = "", start: Value | None = None,
                 shape: tuple[int, ...] | None = None) -> Declared:
        """`shape`: a vector or matrix variable, which needs `expr`."""
        loc = _caller()
        guess = None if start is None else self._value(start, loc)
        if shape is None:
            value = None if expr is None else self._value(expr, loc)
            self._ir.variables[name] = ir.Variable(name, value, unit, doc, loc, guess)
            return symbol(name)
        if expr is None:
            raise DyncoError(f"the shaped variable {name!r} needs expr", loc)
        for element, item in self._declare(name, shape, False, expr, loc, "variable"):
            self._ir.variables[element] = ir.Variable(element, item, unit, doc, loc, guess)
        return self._declared(name)

    def output(self, name: str, expr: Value, unit: str | None = None) -> sympy.Symbol:
        loc = _caller()
        self._ir.outputs[name] = ir.Output(name, self._value(expr, loc), unit, loc)
        return symbol(name)

    def equation(self, lhs: Value, rhs: Value | None = None) -> None:
        """`equation(lhs, rhs)`, or `equation("lhs = rhs")` in the file syntax."""
        loc = _caller()
        if rhs is None:
            if not isinstance(lhs, str):
                raise DyncoError("equation() takes lhs and rhs, or one string 'lhs = rhs'", loc)
            equations = (parse_shaped_equation(lhs, loc, self._shapes) if self._shapes
                         else [(*parse_equation(lhs, loc), lhs)])
        else:
            left, right = (v if is_matrix(v) else self._value(v, loc) for v in (lhs, rhs))
            text = f"{sympy.sstr(left)} = {sympy.sstr(right)}".replace("**", "^")
            equations = [(left, right, text)]
            if is_matrix(left) or is_matrix(right):
                if not (is_matrix(left) and is_matrix(right)) or left.shape != right.shape:
                    raise DyncoError(f"the left side is {describe(left)}, the right side "
                                     f"{describe(right)}", loc, "equate equal shapes")
                equations = element_equations(left, right, text)
        for left, right, text in equations:
            self._ir.equations.append(ir.Equation(left, right, text, loc))

    def component(self, name: str, model: "Model | str | Path",
                  parameters: dict[str, Value] | None = None,
                  start: dict[str, Value] | None = None) -> ComponentRef:
        """`model`: a Model, or a model file found as a YAML file's `model:` is: beside
        the calling script (the current folder, interactively), else in the library."""
        loc = _caller()
        if isinstance(model, Model):
            sub = model.build()
        else:
            script = Path(loc.file)
            sub, resolution = self._files.include(script, str(model), loc, (script.resolve(),))
            self._ir.resolutions += (resolution,)
        self._ir.components[name] = ir.Component(
            name, sub, {k: ir.Override(_expr(v, loc), loc) for k, v in (parameters or {}).items()},
            {k: ir.Override(_expr(v, loc), loc) for k, v in (start or {}).items()}, loc)
        self._ir.sources = tuple(dict.fromkeys(self._ir.sources + sub.sources))
        self._ir.resolutions = tuple(dict.fromkeys(self._ir.resolutions + sub.resolutions))
        return ComponentRef(name, sub.ports)

    def port(self, name: str, domain: str, doc: str = "") -> PortRef:
        """A physical port of this model (features/ports/ir.py lists the domains)."""
        self._ir.ports[name] = new_port(name, domain, doc, _caller())
        return PortRef(name, self._ir.ports[name].domain)

    def connect(self, source: sympy.Symbol | PortRef | str,
                target: sympy.Symbol | PortRef | str | None = None) -> None:
        """`connect(ctrl.y, plant.u)` for a signal, `connect(r.n, c.p)` between two ports;
        or one line as in a file, `connect("r.n -- c.p")`."""
        loc = _caller()
        acausal = acausal_connection(source, target, loc)
        if acausal is not None:
            self._ir.port_connections.append(acausal)
        else:
            self._ir.connections.append(ir.Connection(_name(source), _name(target), loc))

    def experiment(self, **settings: Value) -> None:
        loc = _caller()
        for key, value in settings.items():
            if key == "solver":
                self._ir.experiment.solver = str(value)
            elif key == "linear_solver":
                if value not in LINEAR_SOLVERS:
                    raise DyncoError(f"unknown linear solver {value!r}", loc,
                                     f"choose one of {', '.join(LINEAR_SOLVERS)}")
                self._ir.experiment.linear_solver = value
            elif hasattr(self._ir.experiment, key):
                setattr(self._ir.experiment, key, evaluate_constant(value, loc))
            else:
                raise DyncoError(f"unknown experiment setting {key!r}", loc,
                                 "use stop_time, rtol, atol, output_interval, solver or "
                                 "linear_solver")

    def discrete_variable(self, name: str, start: Value = 0, unit: str | None = None,
                          doc: str = "") -> sympy.Symbol:
        """Piecewise constant, changed only by events (`discrete_variables:`)."""
        loc = _caller()
        add_discrete_variable(self._ir.events, name, _expr(start, loc), unit, doc, loc)
        return symbol(name)

    def event(self, when: str | sympy.Basic, set: dict[str, Value] | None = None,
              stop: bool = False) -> None:
        """`when` (a comparison) becomes true: apply `set` ({name: value}, pre(x) allowed
        as in the file syntax), and end the run if `stop` (`events:`)."""
        add_event(self._ir.events, when, {_name(k): v for k, v in (set or {}).items()}, stop,
                  _caller(), _expr)

    def noise(self, name: str, band: tuple[float, float], rms: Value, seed: int = 0,
              components: int = 200, unit: str | None = None, doc: str = "") -> sympy.Symbol:
        """A band-limited random signal (`noise:`): band (low, high) in Hz, rms a number
        or an expression of parameters."""
        loc = _caller()
        self._ir.noise[name] = new_signal(name, band, _expr(rms, loc), seed, components,
                                          unit, doc, loc)
        return symbol(name)

    def table(self, name: str, x, y, z=None, interpolation: str = "linear",
              x_unit: str | None = None, y_unit: str | None = None, unit: str | None = None,
              doc: str = "") -> TableRef:
        """A lookup table (`tables:`): y(x), or z(x, y) with a row of z per x knot; the
        result called at a point, `T(x)` or `T(x, y)`, is its lookup."""
        loc = _caller()
        self._ir.tables[name] = new_table(name, x, y, z, interpolation,
                                          (x_unit, y_unit, unit), doc, loc)
        return TableRef(name)

    def multibody(self) -> Multibody:
        """The model's multibody section (created on first use)."""
        if self._ir.multibody is None:
            self._ir.multibody = MultibodyIR(_caller())
        return Multibody(self._ir.multibody, _expr)

    def build(self) -> ir.ModelIR:
        return validate(self._ir)

    def _value(self, value: Value, loc: SourceLoc) -> sympy.Expr:
        """A scalar; text may use the shaped names declared so far."""
        if isinstance(value, str) and self._shapes:
            return parse_scalar(value, loc, self._shapes, numeric=True)
        return _expr(value, loc)

    def _declare(self, name: str, sizes: tuple[int, ...] | None, symmetric: bool,
                 value, loc: SourceLoc, kind: str) -> list[tuple[str, sympy.Expr]]:
        """(name, value), or a shaped declaration's (element, value) pairs, the names
        checked free."""
        if sizes is None:
            if name in self._shapes:
                raise DyncoError(f"{name!r} is shaped and {name!r} is declared too", loc)
            return [(name, self._value(value, loc))]
        shape = new_shape(tuple(sizes), symmetric, name, loc)
        matrix = self._matrix(value, shape, loc, f"the value of {kind} {name}")
        declared = {**self._ir.parameters, **self._ir.states, **self._ir.variables,
                    **self._shapes}
        for element in [name] + [element for _, _, element in shape.elements(name)]:
            if element in declared:
                raise DyncoError(f"{name!r} is shaped and {element!r} is declared too", loc,
                                 "rename one of them")
        self._shapes[name] = shape
        return [(element, matrix[i, j]) for i, j, element in shape.elements(name)]

    def _matrix(self, value, shape: Shape, loc: SourceLoc, what: str) -> sympy.ImmutableMatrix:
        if value is None or (not isinstance(value, (str, list, tuple)) and not is_matrix(value)
                             and value == 0):
            return sympy.ImmutableMatrix(sympy.zeros(shape.rows, shape.columns))
        if isinstance(value, str):
            return parse_matrix(value, loc, self._shapes, shape, what)
        if isinstance(value, (list, tuple)):
            rows = [[item] for item in value] if shape.vector else value
            value = sympy.ImmutableMatrix([[self._value(item, loc) for item in row]
                                           for row in rows])
        return fit(sympy.ImmutableMatrix(value), shape, loc, what)

    def _declared(self, name: str) -> Declared:
        shape = self._shapes.get(name)
        return symbol(name) if shape is None else shape.matrix(name)


def _expr(value: Value, loc: SourceLoc) -> sympy.Expr:
    if isinstance(value, str):
        return parse_expression(value, loc)
    if isinstance(value, sympy.Basic):
        return value
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise DyncoError(f"expected a number or an expression, got {value!r}", loc)
    evaluate_constant(value, loc)
    return sympy.Integer(value) if isinstance(value, int) else sympy.Float(value)


def _name(ref: sympy.Symbol | PortRef | str) -> str:
    return ref if isinstance(ref, str) else ref.name

