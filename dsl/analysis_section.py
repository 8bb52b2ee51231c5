"""The `lyapunov:` and `operating_points:` sections of a model file (read by `dynco analyze`).

```yaml
lyapunov:
  doc: cascade certificate (eqs 16-33)
  coordinates:                 # error coordinates: expressions of states, signals and time
    e:   plant.y - ref.yd
    e_d: plant.v - ref.yd_d
  constants:                   # named expressions of the model's parameters
    P: 2*lam*(B + KD)
  V: 1/2*(M*(e_d + lam*e)^2 + P*e^2)
  decay: 1                     # optional claim: dV/dt <= -decay*V
  region: {plant.y: [-0.1, 0.1], time: [0, 4]}   # where a non-quadratic V is sampled
  samples: 4000
operating_points:
  hold: {time: 2, states: {plant.y: 0.1}, inputs: {plant.FL: 0}}
```
Only the top-level model's sections are analysed.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Callable

import sympy
from yaml.nodes import Node, SequenceNode

from dynco.dsl.expr import TIME, derivatives_in, names_in
from dynco.dsl.names import check_identifier
from dynco.dsl.source import DyncoError, SourceLoc

if TYPE_CHECKING:
    from dynco.dsl.ir import ModelIR
    from dynco.dsl.yaml_front import _Model

LYAPUNOV_KEYS = ("doc", "coordinates", "constants", "V", "decay", "region", "samples")
OPERATING_POINT_KEYS = ("doc", "time", "states", "inputs")
DEFAULT_SAMPLES = 4000


@dataclass
class Definition:
    name: str
    expr: sympy.Expr
    loc: SourceLoc


@dataclass
class Interval:
    low: float
    high: float
    loc: SourceLoc


@dataclass
class LyapunovSection:
    """A candidate Lyapunov function V of error coordinates, and what is claimed of it."""

    loc: SourceLoc
    function: Definition
    coordinates: dict[str, Definition] = field(default_factory=dict)
    constants: dict[str, Definition] = field(default_factory=dict)
    decay: Definition | None = None
    region: dict[str, Interval] = field(default_factory=dict)
    samples: int = DEFAULT_SAMPLES
    doc: str = ""


@dataclass
class OperatingPoint:
    """Where to linearise: a frozen time, guesses for states, held values of inputs."""

    name: str
    loc: SourceLoc
    time: Definition | None = None
    states: dict[str, Definition] = field(default_factory=dict)
    inputs: dict[str, Definition] = field(default_factory=dict)
    doc: str = ""


def read_lyapunov_section(reader: "_Model", node: Node) -> LyapunovSection:
    fields = {key: (key_node, value) for key, key_node, value in
              reader.entries(node, "lyapunov", LYAPUNOV_KEYS)}
    if "V" not in fields:
        raise DyncoError("the lyapunov section has no candidate function `V:`", reader.loc(node),
                         "write `V: <expression of the coordinates>`")
    section = LyapunovSection(reader.loc(node), _definition(reader, "V", *fields["V"]))
    if "doc" in fields:
        section.doc = reader.text(fields["doc"][1], "doc of lyapunov")
    if "coordinates" in fields:
        section.coordinates = _definitions(reader, fields["coordinates"][1], "coordinates")
    if "constants" in fields:
        section.constants = _definitions(reader, fields["constants"][1], "constants")
    if "decay" in fields:
        section.decay = _definition(reader, "decay", *fields["decay"])
    if "region" in fields:
        section.region = _region(reader, fields["region"][1])
    if "samples" in fields:
        samples = reader.number(fields["samples"][1], "samples")
        if samples < 10 or samples != int(samples):
            raise DyncoError(f"samples must be an integer of at least 10, got {samples:g}",
                             reader.loc(fields["samples"][1]))
        section.samples = int(samples)
    return section


def read_operating_points(reader: "_Model", node: Node) -> dict[str, OperatingPoint]:
    points = {}
    for name, key_node, value in reader.entries(node, "operating_points"):
        point = OperatingPoint(name, reader.loc(key_node))
        for key, field_node, item in reader.entries(value, f"operating point {name}",
                                                    OPERATING_POINT_KEYS):
            if key == "doc":
                point.doc = reader.text(item, f"doc of {name}")
            elif key == "time":
                point.time = _definition(reader, "time", field_node, item)
            else:
                setattr(point, key, _definitions(reader, item, f"{key} of {name}"))
        points[name] = point
    return points


def _definition(reader: "_Model", name: str, key_node: Node, value: Node) -> Definition:
    return Definition(name, reader.expression(value, name), reader.loc(value))


def _definitions(reader: "_Model", node: Node, what: str) -> dict[str, Definition]:
    return {name: _definition(reader, name, key_node, value)
            for name, key_node, value in reader.entries(node, what)}


def _region(reader: "_Model", node: Node) -> dict[str, Interval]:
    region = {}
    for name, key_node, value in reader.entries(node, "region"):
        if not isinstance(value, SequenceNode) or len(value.value) != 2:
            raise DyncoError(f"the region of {name} must be [low, high]", reader.loc(value))
        low, high = (reader.number(item, f"region of {name}") for item in value.value)
        if not low < high:
            raise DyncoError(f"the region of {name} is empty: {low:g} is not below {high:g}",
                             reader.loc(value))
        region[name] = Interval(low, high, reader.loc(key_node))
    return region


MemberKind = Callable[["ModelIR", str], "str | None"]


def validate_analysis_sections(model: "ModelIR", member_kind: MemberKind) -> None:
    """Scopes: coordinates see every signal and time; constants and decay only parameters."""
    if model.lyapunov is not None:
        _validate_lyapunov(model, model.lyapunov, member_kind)
    for point in model.operating_points.values():
        _validate_operating_point(model, point, member_kind)


def _validate_lyapunov(model: "ModelIR", section: LyapunovSection, member_kind: MemberKind) -> None:
    declared = model.signal_names()
    own: set[str] = set()
    for kind, table in (("coordinate", section.coordinates), ("constant", section.constants)):
        for name, item in table.items():
            check_identifier(name, item.loc, kind)
            if name in declared or name in own:
                raise DyncoError(f"the lyapunov {kind} {name!r} clashes with another name of "
                                 f"{model.name}", item.loc, "give it a name of its own")
            own.add(name)
    signal = lambda name: member_kind(model, name) not in (None, "component")  # noqa: E731
    parameter = lambda name: member_kind(model, name) == "parameter"  # noqa: E731
    known_constants: set[str] = set()
    for item in section.constants.values():
        _check_names(item, lambda n: parameter(n) or n in known_constants, False,
                     "parameters and earlier constants")
        known_constants.add(item.name)
    for item in section.coordinates.values():
        _check_names(item, signal, True, "the model's signals")
    _check_names(section.function, lambda n: signal(n) or n in own, True,
                 "coordinates, constants and the model's signals")
    if section.decay is not None:
        _check_names(section.decay, lambda n: parameter(n) or n in section.constants, False,
                     "parameters and constants")
    for name, interval in section.region.items():
        if name != "time" and member_kind(model, name) != "state":
            raise DyncoError(f"region names {name!r}, which is not a state", interval.loc,
                             "a region gives ranges of states (dotted names) and of time")


def _validate_operating_point(model: "ModelIR", point: OperatingPoint,
                              member_kind: MemberKind) -> None:
    for kind, table in (("state", point.states), ("input", point.inputs)):
        for name, item in table.items():
            if member_kind(model, name) != kind:
                raise DyncoError(f"operating point {point.name}: {name!r} is not a {kind}",
                                 item.loc, f"list {kind}s by their dotted names")
            _check_names(item, lambda n: member_kind(model, n) == "parameter", False, "parameters")
    if point.time is not None:
        _check_names(point.time, lambda n: member_kind(model, n) == "parameter", False,
                     "parameters")


def _check_names(item: Definition, allowed: Callable[[str], bool], time_ok: bool,
                 scope: str) -> None:
    if derivatives_in(item.expr):
        raise DyncoError(f"der() is not allowed in {item.name}", item.loc,
                         "write the derivative as the signal it equals")
    if not time_ok and item.expr.has(TIME):
        raise DyncoError(f"{item.name} must be constant: no time here", item.loc)
    for name in sorted(names_in(item.expr)):
        if not allowed(name):
            raise DyncoError(f"unknown name {name!r} in {item.name}", item.loc,
                             f"{item.name} may use {scope}")
