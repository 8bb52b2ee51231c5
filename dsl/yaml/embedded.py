"""The `embedded:` section of a model file: defaults of the fixed-step embedded target.

```yaml
embedded:
  method: linearly-implicit-euler   # euler | rk4 | implicit-euler | linearly-implicit-euler
  dt: 1/3000                        # s
  real: float                       # float | double
  newton_iterations: 2              # implicit-euler only
  implicit: [plant.v, plant.i]      # linearly-implicit-euler: the stiff states (default all)
```
Command-line options override these. Only the top-level model's section is used.
"""
from __future__ import annotations

from yaml.nodes import Node, SequenceNode

from dynco.dsl.ir.embedded import EmbeddedSection
from dynco.dsl.source import DyncoError
from dynco.dsl.yaml.nodes import NodeReader

SECTION_KEYS = ("method", "dt", "real", "newton_iterations", "implicit")


def read_embedded_section(reader: NodeReader, node: Node) -> EmbeddedSection:
    section = EmbeddedSection(reader.loc(node))
    for key, _, value in reader.entries(node, "embedded", SECTION_KEYS):
        if key in ("method", "real"):
            setattr(section, key, reader.text(value, key))
        elif key == "implicit":
            section.implicit = _names(reader, value)
            section.implicit_loc = reader.loc(value)
        else:
            number = reader.number(value, key)
            whole = key == "newton_iterations"
            if number <= 0 or (whole and number != int(number)):
                raise DyncoError(f"{key} must be a positive {'integer' if whole else 'number'}, "
                                 f"got {number:g}", reader.loc(value))
            setattr(section, key, int(number) if key == "newton_iterations" else number)
    return section


def _names(reader: NodeReader, node: Node) -> tuple[str, ...]:
    if not isinstance(node, SequenceNode):
        raise DyncoError("implicit must be a list of state names, e.g. [plant.v, plant.i]",
                         reader.loc(node))
    return tuple(reader.text(item, "a state name") for item in node.value)
