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

    def parameter(self, name: str, value: Value, unit: str | None = None,
                  doc: str = "") -> sympy.Symbol:
        loc = _caller()
        self._ir.parameters[name] = ir.Parameter(name, _expr(value, loc), unit, doc, loc)
        return symbol(name)

    def input(self, name: str, value: Value | None = None, unit: str | None = None,
              doc: str = "") -> sympy.Symbol:
        loc = _caller()
        default = None if value is None else _expr(value, loc)
        self._ir.inputs[name] = ir.Input(name, default, unit, doc, loc)
        return symbol(name)

    def state(self, name: str, start: Value = 0, unit: str | None = None,
              doc: str = "", nominal: float = 1.0) -> sympy.Symbol:
        loc = _caller()
        self._ir.states[name] = ir.State(name, _expr(start, loc), unit, doc, loc,
                                         evaluate_constant(nominal, loc))
        return symbol(name)

    def variable(self, name: str, expr: Value | None = None, unit: str | None = None,
                 doc: str = "", start: Value | None = None) -> sympy.Symbol:
        loc = _caller()
        value = None if expr is None else _expr(expr, loc)
        guess = None if start is None else _expr(start, loc)
        self._ir.variables[name] = ir.Variable(name, value, unit, doc, loc, guess)
        return symbol(name)

    def output(self, name: str, expr: Value, unit: str | None = None) -> sympy.Symbol:
        loc = _caller()
        self._ir.outputs[name] = ir.Output(name, _expr(expr, loc), unit, loc)
        return symbol(name)

    def equation(self, lhs: Value, rhs: Value | None = None) -> None:
        """`equation(lhs, rhs)`, or `equation("lhs = rhs")` in the file syntax."""
        loc = _caller()
        if rhs is None:
            if not isinstance(lhs, str):
                raise DyncoError("equation() takes lhs and rhs, or one string 'lhs = rhs'", loc)
            left, right = parse_equation(lhs, loc)
            text = lhs
        else:
            left, right = _expr(lhs, loc), _expr(rhs, loc)
            text = f"{sympy.sstr(left)} = {sympy.sstr(right)}".replace("**", "^")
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

