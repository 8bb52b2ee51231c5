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

from yaml.nodes import Node, SequenceNode

from dynco.dsl.ir.analysis import Definition, Interval, LyapunovSection, OperatingPoint
from dynco.dsl.source import DyncoError
from dynco.dsl.yaml.nodes import NodeReader

LYAPUNOV_KEYS = ("doc", "coordinates", "constants", "V", "decay", "region", "samples")
OPERATING_POINT_KEYS = ("doc", "time", "states", "inputs")


def read_lyapunov_section(reader: NodeReader, node: Node) -> LyapunovSection:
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


def read_operating_points(reader: NodeReader, node: Node) -> dict[str, OperatingPoint]:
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


def _definition(reader: NodeReader, name: str, key_node: Node, value: Node) -> Definition:
    return Definition(name, reader.expression(value, name), reader.loc(value))


def _definitions(reader: NodeReader, node: Node, what: str) -> dict[str, Definition]:
    return {name: _definition(reader, name, key_node, value)
            for name, key_node, value in reader.entries(node, what)}


def _region(reader: NodeReader, node: Node) -> dict[str, Interval]:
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
