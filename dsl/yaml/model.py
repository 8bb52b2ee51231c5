"""The YAML front end: a model file (and the component files it names) -> ModelIR."""
from __future__ import annotations

from pathlib import Path

import sympy
from yaml.nodes import MappingNode, Node, SequenceNode

from dynco.dsl.expr import parse_equation, parse_expression, symbol
from dynco.dsl.ir import model as ir
from dynco.dsl.ir.solvers import LINEAR_SOLVERS
from dynco.dsl.resolve import Resolution, resolve_component
from dynco.dsl.source import DyncoError, SourceLoc
from dynco.dsl.yaml.analysis import read_lyapunov_section, read_operating_points
from dynco.features.blocks.reader import read_blocks
from dynco.dsl.yaml.embedded import read_embedded_section
from dynco.dsl.yaml.nodes import NodeReader, node_loc
from dynco.dsl.yaml.shapes import read_matrix_value, read_shape
from dynco.dsl.shapes import Shape, parse_scalar, parse_shaped_equation
from dynco.dsl.yaml_guard import compose_file
from dynco.features.events.reader import read_discrete_variables, read_events
from dynco.features.multibody.reader import read_multibody_section
from dynco.features.noise.reader import read_noise
from dynco.features.tables.reader import read_tables
from dynco.features.ports.reader import is_port_connection, port_connection, \
    read_ports_section

TOP_LEVEL_KEYS = ("model", "doc", "parameters", "inputs", "states", "variables", "outputs",
                  "equations", "components", "connect", "experiment", "multibody", "embedded",
                  "lyapunov", "operating_points", "discrete", "blocks", "discrete_variables",
                  "events", "ports", "noise", "tables")
PARAMETER_KEYS = ("value", "unit", "doc", "shape")
INPUT_KEYS = ("value", "unit", "doc")
STATE_KEYS = ("start", "unit", "doc", "nominal", "shape", "symmetric")
VARIABLE_KEYS = ("expr", "unit", "doc", "start", "shape")
DECLARATIONS_FIRST = ("parameters", "inputs", "states", "variables")
"""Read before the other sections, so that every expression knows the shaped names."""
OUTPUT_KEYS = ("expr", "unit")
COMPONENT_KEYS = ("model", "parameters", "start", "doc")
CONNECT_KEYS = ("from", "to")
DISCRETE_KEYS = ("period", "rate", "states", "update", "doc")
DISCRETE_STATE_KEYS = ("start", "unit", "doc")
EXPERIMENT_KEYS = ("stop_time", "rtol", "atol", "output_interval", "solver", "max_step",
                   "linear_solver")
SOLVERS = ("auto", "bdf", "adams", "erk", "ida")


def load_model_file(path: str | Path) -> ir.ModelIR:
    """Parse a model file and every component file it includes."""
    return ModelFiles().read(Path(path), stack=())


class ModelFiles:
    """Reads model files once each and resolves the component files they name; the
    Python DSL includes its components through one too. `stack` is the chain of files
    being included."""

    def __init__(self) -> None:
        self._done: dict[Path, ir.ModelIR] = {}

    def read(self, path: Path, stack: tuple[Path, ...]) -> ir.ModelIR:
        resolved = path.resolve()
        if resolved in self._done:
            return self._done[resolved]
        root = _compose(path)
        model = _Model(self, path, stack + (resolved,)).build(root)
        self._done[resolved] = model
        return model

    def include(self, including: Path, target: str, loc: SourceLoc,
                stack: tuple[Path, ...] = ()) -> tuple[ir.ModelIR, Resolution]:
        """The component model `target` names from the file `including` (at `loc`), read,
        and the resolution to record for the build cache."""
        path = resolve_component(including, target)
        if path is None:
            raise DyncoError(f"component model file {target!r} not found", loc,
                             f"paths are relative to {including.parent}/ or to the model library")
        if path.resolve() in stack:
            chain = " -> ".join(p.name for p in stack + (path.resolve(),))
            raise DyncoError(f"model file includes itself: {chain}", loc,
                             "a component may not contain the model that contains it")
        resolution = Resolution(str(including.resolve()), target, str(path.resolve()))
        return self.read(path, stack), resolution


def _compose(path: Path) -> MappingNode:
    root = compose_file(path)
    if not isinstance(root, MappingNode):
        raise DyncoError("a model file must be a mapping with a `model:` key",
                         node_loc(str(path), root) if root else SourceLoc(str(path), 1, 1))
    return root


class _Model(NodeReader):
    """Turns the node tree of one file into a ModelIR."""

    def __init__(self, reader: ModelFiles, path: Path, stack: tuple[Path, ...]):
        super().__init__(str(path))
        self.reader = reader
        self.path = path
        self.stack = stack
        self.resolutions: tuple[Resolution, ...] = ()
        self.shapes: dict[str, Shape] = {}
        """The vector and matrix names declared so far (dsl/shapes.py)."""

    # -- sections -----------------------------------------------------------
    def build(self, root: MappingNode) -> ir.ModelIR:
        sections = {key: (key_node, value) for key, key_node, value in
                    self.entries(root, "the model file", TOP_LEVEL_KEYS)}
        if "model" not in sections:
            raise DyncoError("the model file has no `model:` key naming the model",
                             self.loc(root), "start the file with `model: MyModel`")
        name = self.text(sections["model"][1], "the model name")
        model = ir.ModelIR(name=name, loc=self.loc(sections["model"][1]))
        order = sorted(sections, key=lambda key: key not in DECLARATIONS_FIRST)
        for key, (_, node) in ((key, sections[key]) for key in order):
            if key != "model":
                getattr(self, f"read_{key}")(model, node)
        files = [str(p) for p in self.stack[-1:]]
        files += [t.source for t in model.tables.values() if t.source and t.source not in files]
        for component in model.components.values():
            files.extend(f for f in component.model.sources if f not in files)
            model.resolutions += component.model.resolutions
        model.sources = tuple(files)
        model.resolutions = tuple(dict.fromkeys(self.resolutions + model.resolutions))
        return model

    def read_doc(self, model: ir.ModelIR, node: Node) -> None:
        model.doc = self.text(node, "doc")

    def expression(self, node: Node, what: str, numeric: bool = False):
        if not self.shapes:
            return super().expression(node, what, numeric)
        return parse_scalar(self.text(node, what), self.loc(node), self.shapes, numeric)

    def shaped(self, model: ir.ModelIR, name: str, key_node: Node, fields: dict[str, Node],
               value_key: str, what: str) -> list[tuple[str, sympy.Expr]]:
        """A shaped declaration's (element name, value) pairs, the names checked free."""
        shape = read_shape(self, fields, name)
        if what == "parameter" and "value" not in fields:
            raise DyncoError(f"parameter {name!r} has no value", self.loc(key_node),
                             "write `value: [[...], ...]` (rows) or a matrix expression")
        value = read_matrix_value(self, fields.get(value_key), shape, self.shapes,
                                  f"{value_key} of {what} {name}")
        declared = {**model.parameters, **model.states, **model.variables, **self.shapes}
        for element in [name] + [element for _, _, element in shape.elements(name)]:
            if element in declared:
                raise DyncoError(f"{name!r} is shaped and {element!r} is declared too",
                                 self.loc(key_node), "rename one of them")
        self.shapes[name] = shape
        return [(element, value[i, j]) for i, j, element in shape.elements(name)]

    def check_not_shaped(self, name: str, key_node: Node) -> None:
        """A scalar declaration may not reuse a shaped name (which expressions read as its
        matrix)."""
        if name in self.shapes:
            raise DyncoError(f"{name!r} is shaped and {name!r} is declared too",
                             self.loc(key_node), "rename one of them")

    def read_parameters(self, model: ir.ModelIR, node: Node) -> None:
        for name, key_node, value in self.entries(node, "parameters"):
            fields, loc = self.fields(value, f"parameter {name}", PARAMETER_KEYS, "value")
            if "shape" in fields:
                for element, value in self.shaped(model, name, key_node, fields, "value",
                                                  "parameter"):
                    model.parameters[element] = ir.Parameter(
                        element, value, self.unit(fields, name), self.doc(fields, name),
                        self.loc(key_node))
                continue
            self.check_not_shaped(name, key_node)
            if "value" not in fields:
                raise DyncoError(f"parameter {name!r} has no value", self.loc(key_node),
                                 "write `value: <number>`")
            model.parameters[name] = ir.Parameter(
                name, self.value_expr(fields, "value", f"parameter {name}"),
                self.unit(fields, name), self.doc(fields, name), self.loc(key_node))

    def read_inputs(self, model: ir.ModelIR, node: Node) -> None:
        for name, key_node, value in self.entries(node, "inputs"):
            fields, _ = self.fields(value, f"input {name}", INPUT_KEYS, "value")
            model.inputs[name] = ir.Input(
                name, self.value_expr(fields, "value", f"input {name}"),
                self.unit(fields, name), self.doc(fields, name), self.loc(key_node))

    def read_states(self, model: ir.ModelIR, node: Node) -> None:
        for name, key_node, value in self.entries(node, "states"):
            fields, _ = self.fields(value, f"state {name}", STATE_KEYS, "start")
            if "shape" in fields:
                for element, start in self.shaped(model, name, key_node, fields, "start", "state"):
                    model.states[element] = ir.State(
                        element, start, self.unit(fields, name), self.doc(fields, name),
                        self.loc(key_node), self.nominal(fields, name))
                continue
            if "symmetric" in fields:
                raise DyncoError(f"state {name!r} is symmetric but has no shape",
                                 self.loc(fields["symmetric"]), "add `shape: [n, n]`")
            self.check_not_shaped(name, key_node)
            start = self.value_expr(fields, "start", f"state {name}")
            model.states[name] = ir.State(
                name, sympy.Integer(0) if start is None else start,
                self.unit(fields, name), self.doc(fields, name), self.loc(key_node),
                self.nominal(fields, name))

    def read_variables(self, model: ir.ModelIR, node: Node) -> None:
        for name, key_node, value in self.entries(node, "variables"):
            fields, _ = self.fields(value, f"variable {name}", VARIABLE_KEYS, "expr")
            if "shape" in fields:
                self.read_shaped_variable(model, name, key_node, fields)
                continue
            self.check_not_shaped(name, key_node)
            expr = self.expression(fields["expr"], f"variable {name}") if "expr" in fields else None
            model.variables[name] = ir.Variable(
                name, expr, self.unit(fields, name), self.doc(fields, name), self.loc(key_node),
                self.value_expr(fields, "start", f"variable {name}"))

    def read_shaped_variable(self, model: ir.ModelIR, name: str, key_node: Node,
                             fields: dict[str, Node]) -> None:
        if "expr" not in fields or "start" in fields:
            raise DyncoError(f"the shaped variable {name!r} needs `expr:` (and no `start:`)",
                             self.loc(key_node), "define it, e.g. expr: diag(0, g^2)")
        for element, expr in self.shaped(model, name, key_node, fields, "expr", "variable"):
            model.variables[element] = ir.Variable(
                element, expr, self.unit(fields, name), self.doc(fields, name),
                self.loc(key_node))

    def read_outputs(self, model: ir.ModelIR, node: Node) -> None:
        for name, key_node, value in self.entries(node, "outputs"):
            fields, _ = self.fields(value, f"output {name}", OUTPUT_KEYS, "expr")
            if "expr" not in fields:
                raise DyncoError(f"output {name!r} has no expression", self.loc(key_node),
                                 f"write `{name}: <expression>`")
            model.outputs[name] = ir.Output(
                name, self.expression(fields["expr"], f"output {name}"),
                self.unit(fields, name), self.loc(key_node))

    def read_equations(self, model: ir.ModelIR, node: Node) -> None:
        if not isinstance(node, SequenceNode):
            raise DyncoError("equations must be a list (- lhs = rhs)", self.loc(node))
        for item in node.value:
            text = self.text(item, "an equation")
            if self.shapes:
                for lhs, rhs, element in parse_shaped_equation(text, self.loc(item),
                                                               self.shapes):
                    model.equations.append(ir.Equation(lhs, rhs, element, self.loc(item)))
                continue
            lhs, rhs = parse_equation(text, self.loc(item))
            model.equations.append(ir.Equation(lhs, rhs, text, self.loc(item)))

    def read_components(self, model: ir.ModelIR, node: Node) -> None:
        for name, key_node, value in self.entries(node, "components"):
            fields, _ = self.fields(value, f"component {name}", COMPONENT_KEYS, "model")
            if "model" not in fields:
                raise DyncoError(f"component {name!r} names no model file", self.loc(key_node),
                                 "write `model: path/to/model.yaml`")
            sub = self.include(fields["model"])
            model.components[name] = ir.Component(
                name, sub, self.overrides(fields.get("parameters"), f"parameters of {name}"),
                self.overrides(fields.get("start"), f"start values of {name}"), self.loc(key_node))

    def overrides(self, node: Node | None, what: str) -> dict[str, ir.Override]:
        if node is None:
            return {}
        return {key: ir.Override(self.expression(value, f"{key} in {what}"), self.loc(key_node))
                for key, key_node, value in self.entries(node, what)}

    def include(self, node: Node) -> ir.ModelIR:
        target = self.text(node, "a component's model file")
        model, resolution = self.reader.include(self.path, target, self.loc(node), self.stack)
        self.resolutions += (resolution,)
        return model

    def read_connect(self, model: ir.ModelIR, node: Node) -> None:
        if not isinstance(node, SequenceNode):
            raise DyncoError("connect must be a list of `source -> target` or `a.p -- b.p`",
                             self.loc(node))
        for item in node.value:
            if not isinstance(item, MappingNode):
                text = self.text(item, "a connection")
                if is_port_connection(text):
                    model.port_connections.append(port_connection(text, self.loc(item)))
                    continue
            model.connections.append(self.connection(item))

    def connection(self, item: Node) -> ir.Connection:
        if isinstance(item, MappingNode):
            fields = {key: value for key, _, value in self.entries(item, "a connection", CONNECT_KEYS)}
            if set(fields) != set(CONNECT_KEYS):
                raise DyncoError("a connection needs both `from` and `to`", self.loc(item))
            ends = [fields["from"], fields["to"]]
            return ir.Connection(self.text(ends[0], "from"), self.text(ends[1], "to"),
                                 self.loc(ends[0]))
        text = self.text(item, "a connection")
        parts = [part.strip() for part in text.split("->")]
        if len(parts) != 2 or not all(parts):
            raise DyncoError(f"cannot read connection {text!r}", self.loc(item),
                             "write `source -> component.input`, e.g. `ctrl.u -> plant.u`")
        return ir.Connection(parts[0], parts[1], self.loc(item))

    def read_ports(self, model: ir.ModelIR, node: Node) -> None:
        model.ports = read_ports_section(self, node)

    def read_multibody(self, model: ir.ModelIR, node: Node) -> None:
        model.multibody = read_multibody_section(self, node)

    def read_discrete_variables(self, model: ir.ModelIR, node: Node) -> None:
        read_discrete_variables(self, node, model.events)

    def read_events(self, model: ir.ModelIR, node: Node) -> None:
        read_events(self, node, model.events)

    def read_embedded(self, model: ir.ModelIR, node: Node) -> None:
        model.embedded = read_embedded_section(self, node)

    def read_lyapunov(self, model: ir.ModelIR, node: Node) -> None:
        model.lyapunov = read_lyapunov_section(self, node)

    def read_operating_points(self, model: ir.ModelIR, node: Node) -> None:
        model.operating_points = read_operating_points(self, node)

    def read_discrete(self, model: ir.ModelIR, node: Node) -> None:
        for name, key_node, value in self.entries(node, "discrete"):
            fields, loc = self.fields(value, f"discrete block {name}", DISCRETE_KEYS, "period")
            model.discrete[name] = self.discrete_clock(name, fields, self.loc(key_node))

    def discrete_clock(self, name: str, fields: dict[str, Node], loc: SourceLoc
                       ) -> ir.DiscreteClock:
        if ("period" in fields) == ("rate" in fields):
            raise DyncoError(f"discrete block {name!r} needs exactly one of `period` (s) and "
                             "`rate` (Hz)", loc, "e.g. `period: 1/3000` or `rate: 3000`")
        key = "period" if "period" in fields else "rate"
        number = self.number(fields[key], f"{key} of discrete block {name}")
        if not number > 0:
            raise DyncoError(f"{key} of discrete block {name!r} must be positive, got "
                             f"{number:g}", self.loc(fields[key]))
        period = number if key == "period" else 1.0 / number
        states: dict[str, ir.State] = {}
        if "states" in fields:
            for st_name, st_key, st_value in self.entries(fields["states"],
                                                          f"states of discrete block {name}"):
                st_fields, _ = self.fields(st_value, f"discrete state {st_name}",
                                           DISCRETE_STATE_KEYS, "start")
                start = self.value_expr(st_fields, "start", f"discrete state {st_name}")
                states[st_name] = ir.State(
                    st_name, sympy.Integer(0) if start is None else start,
                    self.unit(st_fields, st_name), self.doc(st_fields, st_name),
                    self.loc(st_key))
        updates: dict[str, ir.Equation] = {}
        if "update" in fields:
            for st_name, st_key, expr_node in self.entries(fields["update"],
                                                           f"update of discrete block {name}"):
                text = self.text(expr_node, f"the update of {st_name}")
                expr = parse_expression(text, self.loc(expr_node))
                updates[st_name] = ir.Equation(symbol(st_name), expr,
                                               f"{st_name}(k+1) = {text}", self.loc(st_key))
        return ir.DiscreteClock(name, period, states, updates, loc, self.loc(fields[key]))

    def read_blocks(self, model: ir.ModelIR, node: Node) -> None:
        model.blocks = read_blocks(self, node)

    def read_noise(self, model: ir.ModelIR, node: Node) -> None:
        model.noise = read_noise(self, node)

    def read_tables(self, model: ir.ModelIR, node: Node) -> None:
        model.tables = read_tables(self, node)

    def _choice(self, node: Node, key: str, choices: tuple[str, ...]) -> str:
        text = self.text(node, key).lower()
        if text not in choices:
            raise DyncoError(f"unknown {key.replace('_', ' ')} {text!r}", self.loc(node),
                             f"choose one of {', '.join(choices)}")
        return text

    def read_experiment(self, model: ir.ModelIR, node: Node) -> None:
        exp = model.experiment
        for key, _, value in self.entries(node, "experiment", EXPERIMENT_KEYS):
            if key in ("solver", "linear_solver"):
                setattr(exp, key, self._choice(value, key, SOLVERS if key == "solver"
                                               else LINEAR_SOLVERS))
                continue
            number = self.number(value, key)
            if number <= 0:
                raise DyncoError(f"{key} must be positive, got {number:g}", self.loc(value))
            setattr(exp, key, number)
