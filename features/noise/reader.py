"""The `noise:` section: band-limited random signals with a seed.

```yaml
noise:
  F1: {band: [14, 28], rms: F_rms, seed: 7, components: 400, unit: N}
```
`band` in Hz, `rms` a number or an expression of parameters, `seed` and `components`
integers (default 0 and 200).
"""
from __future__ import annotations

from yaml.nodes import Node, SequenceNode

from dynco.dsl.limits import MAX_NOISE_COMPONENTS
from dynco.dsl.noise import MAX_SEED
from dynco.dsl.source import DyncoError, SourceLoc
from dynco.dsl.yaml.nodes import NodeReader
from dynco.features.noise.ir import NoiseSignal

NOISE_KEYS = ("band", "rms", "seed", "components", "unit", "doc")
DEFAULT_COMPONENTS = 200
_EXAMPLE = "e.g. `F: {band: [14, 28], rms: 2.5, seed: 7, unit: N}` (band in Hz)"


def read_noise(reader: NodeReader, node: Node) -> dict[str, NoiseSignal]:
    return reader.named(node, "noise", _signal)


def _signal(reader: NodeReader, name: str, loc: SourceLoc, node: Node) -> NoiseSignal:
    what = f"noise signal {name}"
    fields = reader.mapping(node, what, NOISE_KEYS)
    reader.require(fields, ("band", "rms"), what, loc, _EXAMPLE)
    low, high = _band(reader, fields["band"], what)
    return NoiseSignal(
        name, low, high, reader.expression(fields["rms"], f"rms of {what}"),
        _integer(reader, fields, "seed", what, 0, 0, MAX_SEED),
        _integer(reader, fields, "components", what, DEFAULT_COMPONENTS, 1,
                 MAX_NOISE_COMPONENTS),
        reader.unit(fields, what), loc, reader.loc(fields["rms"]), reader.doc(fields, what))


def _band(reader: NodeReader, node: Node, what: str) -> tuple[float, float]:
    if not isinstance(node, SequenceNode) or len(node.value) != 2:
        raise DyncoError(f"the band of {what} must be a list [low, high] in Hz",
                         reader.loc(node), _EXAMPLE)
    low, high = (reader.number(item, f"the band of {what}") for item in node.value)
    if not 0 <= low < high:
        raise DyncoError(f"the band of {what} needs 0 <= low < high, got [{low:g}, {high:g}]",
                         reader.loc(node), _EXAMPLE)
    return low, high


def _integer(reader: NodeReader, fields: dict[str, Node], key: str, what: str, default: int,
             least: int, most: int) -> int:
    if key not in fields:
        return default
    value = reader.scalar(fields[key], f"{key} of {what}")
    if isinstance(value, bool) or not isinstance(value, int) or not least <= value <= most:
        raise DyncoError(f"{key} of {what} must be an integer from {least} to {most}, got "
                         f"{fields[key].value!r}", reader.loc(fields[key]), _EXAMPLE)
    return value
