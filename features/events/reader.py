"""The `discrete_variables:` and `events:` sections of a model file -> EventsIR."""
from __future__ import annotations

import sympy
from yaml.nodes import Node, SequenceNode

from dynco.dsl.source import DyncoError, SourceLoc
from dynco.dsl.yaml.nodes import NodeReader
from dynco.features.events.ir import Assignment, DiscreteVariable, Event, EventsIR

VARIABLE_KEYS = ("start", "unit", "doc")
EVENT_KEYS = ("when", "set", "stop")
RELATIONS = (sympy.StrictLessThan, sympy.LessThan, sympy.StrictGreaterThan, sympy.GreaterThan)
_WHEN_HINT = "write one comparison of continuous expressions, e.g. `when: h < 0`"


def read_discrete_variables(reader: NodeReader, node: Node, events: EventsIR) -> None:
    for name, key_node, value in reader.entries(node, "discrete_variables"):
        fields, _ = reader.fields(value, f"discrete variable {name}", VARIABLE_KEYS, "start")
        start = reader.value_expr(fields, "start", f"discrete variable {name}")
        events.variables[name] = DiscreteVariable(
            name, sympy.Integer(0) if start is None else start, reader.unit(fields, name),
            reader.doc(fields, name), reader.loc(key_node))


def read_events(reader: NodeReader, node: Node, events: EventsIR) -> None:
    if not isinstance(node, SequenceNode):
        raise DyncoError("events must be a list (- when: <comparison>)", reader.loc(node),
                         "e.g.\nevents:\n  - when: h < 0\n    set: {v: -e*pre(v)}")
    for item in node.value:
        events.events.append(_event(reader, item))


def _event(reader: NodeReader, node: Node) -> Event:
    fields = reader.mapping(node, "an event", EVENT_KEYS)
    if "when" not in fields:
        raise DyncoError("an event needs `when: <comparison>`", reader.loc(node), _WHEN_HINT)
    text = reader.text(fields["when"], "the `when` condition")
    condition = reader.expression(fields["when"], "the `when` condition")
    assignments = [Assignment(target, reader.expression(value, f"set of {target}", numeric=True),
                              reader.loc(key_node))
                   for target, key_node, value in
                   (reader.entries(fields["set"], "set") if "set" in fields else [])]
    stop = _stop(reader, fields.get("stop"))
    check_event(condition, text, bool(assignments), stop, reader.loc(fields["when"]),
                "give `set: {variable: value}` or `stop: true`")
    return Event(condition, text, assignments, stop, reader.loc(fields["when"]))


def check_event(condition: object, text: str, sets: bool, stop: bool, loc: SourceLoc,
                hint: str) -> None:
    """`when` must be one comparison <, <=, > or >=, and the event must do something."""
    if not isinstance(condition, RELATIONS):
        raise DyncoError(f"the `when` condition `{text}` is not a comparison", loc,
                         _WHEN_HINT + "; == and != never become true between steps, and "
                         "and/or/not combine several: write one event per comparison")
    if not sets and not stop:
        raise DyncoError(f"the event `when: {text}` does nothing", loc, hint)


def _stop(reader: NodeReader, node: Node | None) -> bool:
    if node is None:
        return False
    value = reader.scalar(node, "stop")
    if not isinstance(value, bool):
        raise DyncoError(f"stop must be true or false, got {node.value!r}", reader.loc(node))
    return value
