"""Validation of a ModelIR: names, scopes and connections, before anything is flattened."""
from __future__ import annotations

import networkx as nx
import sympy

from dynco.dsl.expr import TIME, derivatives_in, names_in, pre
from dynco.dsl.ir import model as ir
from dynco.dsl.names import check_identifier, check_model_name, check_new_name
from dynco.dsl.source import DyncoError, SourceLoc
from dynco.dsl.validate.analysis import validate_analysis_sections
from dynco.features.blocks.validate import validate_blocks
from dynco.features.delays.validate import check_delays
from dynco.features.noise.validate import validate_noise
from dynco.features.tables.validate import check_lookups, validate_tables
from dynco.features.events.validate import validate_events
from dynco.features.multibody.validate import validate_multibody
from dynco.features.ports.validate import port_member_kind, port_name_hint, \
    refuse_causal_port, validate_ports

_KINDS = (("parameter", "parameters"), ("input", "inputs"), ("state", "states"),
          ("variable", "variables"), ("output", "outputs"), ("component", "components"),
          ("port", "ports"))


def validate(model: ir.ModelIR) -> ir.ModelIR:
    """Check `model` and every component model; return it unchanged or raise DyncoError."""
    _Validator().model(model)
    return model


def member_kind(model: ir.ModelIR, dotted: str) -> str | None:
    """What `dotted` names inside `model` ('parameter', 'state', ...), or None."""
    head, _, rest = dotted.partition(".")
    if head in model.ports:
        return port_member_kind(model.ports, head, rest)
    if rest:
        component = model.components.get(head)
        return member_kind(component.model, rest) if component else None
    for kind, table in _KINDS:
        if head in getattr(model, table):
            return kind
    if head in model.discrete_states():
        return "discrete state"
    if any(block.output == head for block in model.blocks.values()):
        return "block output"
    if head in model.noise:
        return "noise signal"
    if head in model.tables:
        return "table"
    if model.multibody is not None and model.multibody.member_kind(head):
        return model.multibody.member_kind(head)
    return model.events.member_kind(head)


class _Validator:
    def __init__(self) -> None:
        self._checked: set[int] = set()

    def model(self, model: ir.ModelIR) -> None:
        if id(model) in self._checked:
            return
        self._checked.add(id(model))
        for component in model.components.values():
            self.model(component.model)
        check_model_name(model.name, model.loc)
        self.declarations(model)
        self.parameter_values(model)
        self.signals(model)
        self.components(model)
        validate_ports(model, member_kind)
        self.connections(model)
        validate_multibody(model, member_kind)
        self.discrete(model)
        validate_events(model, member_kind, self.expression, _require_parameters,
                        _declared(model) | {name: st.loc for name, st in
                                            model.discrete_states().items()})
        validate_blocks(model, self.expression)
        validate_noise(model, _require_parameters)
        validate_tables(model)
        validate_analysis_sections(model, member_kind)

    def declarations(self, model: ir.ModelIR) -> None:
        seen: dict[str, tuple[str, SourceLoc]] = {}
        for kind, table in _KINDS:
            for name, item in getattr(model, table).items():
                check_identifier(name, item.loc, kind)
                if name in seen:
                    other_kind, other_loc = seen[name]
                    raise DyncoError(
                        f"duplicate name {name!r}: declared as {kind} here and as "
                        f"{other_kind} at line {other_loc.line}", item.loc,
                        "every parameter, input, state, variable, output and component "
                        "of a model needs its own name")
                seen[name] = (kind, item.loc)

    def discrete(self, model: ir.ModelIR) -> None:
        """Discrete states: own names, constant starts, one update each from known names."""
        seen = _declared(model)
        for clock in model.discrete.values():
            check_identifier(clock.name, clock.loc, "discrete block")
            for name, st in clock.states.items():
                check_new_name(name, st.loc, "discrete state", seen)
                seen[name] = st.loc
                _require_parameters(st.start, model, st.loc, f"the start value of {name}")
            for name, update in clock.updates.items():
                if name not in clock.states:
                    raise DyncoError(f"update for {name!r}, which is not a discrete state of "
                                     f"block {clock.name}", update.loc,
                                     f"declare it under `discrete: {clock.name}: states:`; "
                                     + _choices(clock.states))
                self.expression(model, update.rhs, update.loc, f"the update of {name}",
                                allow_der=False)
            for name, st in clock.states.items():
                if name not in clock.updates:
                    raise DyncoError(f"discrete state {name!r} has no update", st.loc,
                                     f"add `{name}: <next value>` under `update:` of "
                                     f"block {clock.name}")

    def parameter_values(self, model: ir.ModelIR) -> None:
        """Parameter values, input values and start values may use parameters only."""
        graph = nx.DiGraph()
        for table, attribute in ((model.parameters, "value"), (model.inputs, "value"),
                                 (model.states, "start"), (model.variables, "start")):
            for name, item in table.items():
                value = getattr(item, attribute)
                if value is None:
                    continue
                used = _require_parameters(value, model, item.loc, f"the value of {name}")
                if table is model.parameters:
                    graph.add_node(name)
                    graph.add_edges_from((name, dep) for dep in used)
        for cycle in nx.simple_cycles(graph):
            loc = model.parameters[cycle[0]].loc
            raise DyncoError(f"parameters defined in a circle: {' -> '.join(cycle + cycle[:1])}",
                             loc, "give one of them a number")

    def signals(self, model: ir.ModelIR) -> None:
        for name, var in model.variables.items():
            if var.expr is not None:
                self.expression(model, var.expr, var.loc, f"variable {name}", allow_der=False)
        for name, out in model.outputs.items():
            self.expression(model, out.expr, out.loc, f"output {name}", allow_der=False)
        _refuse_circular_outputs(model)
        for eq in model.equations:
            self.expression(model, eq.lhs - eq.rhs, eq.loc, f"equation `{eq.text}`", allow_der=True)

    def expression(self, model: ir.ModelIR, expr: sympy.Expr, loc: SourceLoc, what: str,
                   allow_der: bool) -> None:
        if expr.has(pre):
            raise DyncoError(f"pre() outside an event, in {what}", loc,
                             "pre(x) is the value just before an event: use it in an "
                             "event's `set:` only")
        check_lookups(model, expr, loc, what)
        check_delays(model, expr, loc, what)
        for name in sorted(names_in(expr)):
            kind = member_kind(model, name)
            if kind is None or kind in ("component", "port"):
                raise DyncoError(f"unknown name {name!r} in {what}", loc,
                                 port_name_hint(model, name) or _known_names_hint(model))
        for name in sorted(derivatives_in(expr)):
            if not allow_der:
                raise DyncoError(f"der({name}) may appear only in equations, not in {what}", loc,
                                 "introduce a state or use the variable the derivative equals")
            if name not in model.states and member_kind(model, name) != "port variable":
                raise DyncoError(f"der({name}) in {what}: {name!r} is not a state of "
                                 f"{model.name}", loc,
                                 "declare it under states:, or write the equation in the "
                                 "component that owns it (der() also takes the variables "
                                 "of the model's own ports)")

    def components(self, model: ir.ModelIR) -> None:
        for name, component in model.components.items():
            sub = component.model
            for key, override in component.parameters.items():
                if key not in sub.parameters:
                    raise DyncoError(f"component {name!r} ({sub.name}) has no parameter {key!r}",
                                     override.loc, _choices(sub.parameters))
                _require_parameters(override.value, model, override.loc, f"{name}.{key}")
            states = {**sub.states, **({**sub.multibody.coordinates, **sub.multibody.speeds}
                                       if sub.multibody else {})}
            for key, override in component.starts.items():
                if key not in states:
                    raise DyncoError(f"component {name!r} ({sub.name}) has no state {key!r}",
                                     override.loc, _choices(states))
                _require_parameters(override.value, model, override.loc, f"start of {name}.{key}")

    def connections(self, model: ir.ModelIR) -> None:
        connected: dict[str, SourceLoc] = {}
        for conn in model.connections:
            refuse_causal_port(model, conn.source, conn.target, conn.loc, member_kind)
            comp, _, member = conn.target.partition(".")
            component = model.components.get(comp)
            if component is None or member not in component.model.inputs:
                raise DyncoError(f"connection target {conn.target!r} is not an input of a "
                                 "component", conn.loc,
                                 "connect a signal to `component.input`; " + _inputs_hint(model))
            if conn.target in connected:
                raise DyncoError(f"{conn.target} is connected twice (first at line "
                                 f"{connected[conn.target].line})", conn.loc,
                                 "an input takes exactly one source")
            kind = member_kind(model, conn.source)
            if kind is None or kind in ("component", "port"):
                raise DyncoError(f"unknown connection source {conn.source!r}", conn.loc,
                                 _known_names_hint(model))
            connected[conn.target] = conn.loc
        for name, component in model.components.items():
            for inp_name, inp in component.model.inputs.items():
                target = f"{name}.{inp_name}"
                if inp.value is None and target not in connected:
                    raise DyncoError(f"input {target} is not connected", component.loc,
                                     f"add `- <signal> -> {target}` under connect:, or give "
                                     f"the input a default `value:` in {component.model.name}")


def _refuse_circular_outputs(model: ir.ModelIR) -> None:
    graph = nx.DiGraph(model.outputs_used())
    order = list(model.outputs)
    for found in sorted(nx.simple_cycles(graph)):
        start = min(range(len(found)), key=lambda i: order.index(found[i]))
        cycle = found[start:] + found[:start]  # from the first declared, whatever the hashing
        out = model.outputs[cycle[0]]
        if len(cycle) == 1:
            raise DyncoError(f"output {cycle[0]!r} is defined by itself", out.loc,
                             "an output's expression may use other names of the model, "
                             "not the output")
        raise DyncoError(f"outputs defined in a circle: {' -> '.join(cycle + cycle[:1])}",
                         out.loc, "define one of them from states, variables or inputs")


def _require_parameters(expr: sympy.Expr, model: ir.ModelIR, loc: SourceLoc,
                        what: str) -> set[str]:
    used = names_in(expr)
    for name in sorted(used):
        if name not in model.parameters:
            raise DyncoError(f"{what} uses {name!r}, which is not a parameter of {model.name}",
                             loc, "values and start values may use numbers, pi and parameters")
    if derivatives_in(expr) or expr.has(TIME):
        raise DyncoError(f"{what} must be constant", loc, "no der() or time here")
    return used


def _declared(model: ir.ModelIR) -> dict[str, SourceLoc]:
    """The names of the declaration tables and the multibody section, with where."""
    names = {name: item.loc for _, table in _KINDS for name, item in getattr(model, table).items()}
    if model.multibody is not None:
        names.update(model.multibody.signal_names())
    return names


def _choices(table: dict) -> str:
    return "it has: " + (", ".join(table) if table else "none")


def _known_names_hint(model: ir.ModelIR) -> str:
    local = list(model.signal_names())
    for comp_name, component in model.components.items():
        local.extend(f"{comp_name}.{n}" for n in component.model.signal_names()
                     if n not in component.model.components)
    shown = ", ".join(local[:24]) + (", ..." if len(local) > 24 else "")
    return f"names in scope: {shown}" if local else "this model declares no names"


def _inputs_hint(model: ir.ModelIR) -> str:
    inputs = [f"{c}.{i}" for c, comp in model.components.items() for i in comp.model.inputs]
    return "inputs here: " + (", ".join(inputs) if inputs else "none")
