"""The `blocks:` section: linear SISO blocks given as a transfer function, zeros-poles-gain
or a state-space realisation, continuous or sampled.

```yaml
blocks:
  lead: {tf: {num: [0.05, 1], den: [0.005, 1]}, input: e, output: u_lead}
  pid:  {zpk: {zeros: [-76], poles: [-250, 0], gain: 2}, input: e, output: u,
         period: 1/3000, discretize: tustin, prewarp: 300}
  G:    {ss: {A: [[0, 1], [-4, -0.4]], B: [0, 1], C: [1, 0], D: 0}, input: u, output: y}
```
Coefficients are constants, read here; flatten.py turns each block into states and
equations, or into a discrete clock.
"""
from __future__ import annotations

import numpy as np
from yaml.nodes import Node, SequenceNode

from dynco.features.blocks.ir import LinearBlock, StateSpace, TransferFunction
from dynco.dsl.limits import MAX_BLOCK_ORDER
from dynco.dsl.source import DyncoError, SourceLoc
from dynco.dsl.yaml.nodes import NodeReader

BLOCK_KEYS = ("tf", "zpk", "ss", "input", "output", "period", "discretize", "prewarp", "doc")
FORMS = ("tf", "zpk", "ss")
TF_KEYS = ("num", "den")
ZPK_KEYS = ("zeros", "poles", "gain")
SS_KEYS = ("A", "B", "C", "D")
INPUT_KEYS = ("expr", "unit")
OUTPUT_KEYS = ("name", "unit")
DISCRETIZATIONS = ("zoh", "tustin", "none")


def read_blocks(reader: NodeReader, node: Node) -> dict[str, LinearBlock]:
    return reader.named(node, "blocks", _block)


def _block(reader: NodeReader, name: str, loc: SourceLoc, node: Node) -> LinearBlock:
    what = f"block {name}"
    fields = reader.mapping(node, what, BLOCK_KEYS)
    reader.require(fields, ("input", "output"), what, loc,
                   "write e.g. `input: e, output: u` (signal names or, for the input, an "
                   "expression)")
    inp = reader.fields(fields["input"], f"input of {what}", INPUT_KEYS, "expr")[0]
    out = reader.fields(fields["output"], f"output of {what}", OUTPUT_KEYS, "name")[0]
    for part, key, given in (("input", "expr", inp), ("output", "name", out)):
        if key not in given:
            raise DyncoError(f"the {part} of {what} has no `{key}`", reader.loc(fields[part]))
    block = LinearBlock(
        name, _system(reader, fields, what, loc),
        reader.expression(inp["expr"], f"the input of {what}"),
        reader.unit(inp, f"the input of {what}"), reader.loc(inp["expr"]),
        reader.text(out["name"], f"the output of {what}"),
        reader.unit(out, f"the output of {what}"), reader.loc(out["name"]),
        loc, doc=reader.doc(fields, what))
    _read_timing(reader, fields, block)
    return block


def _system(reader: NodeReader, fields: dict[str, Node], what: str, loc: SourceLoc
            ) -> TransferFunction | StateSpace:
    given = [form for form in FORMS if form in fields]
    if len(given) != 1:
        raise DyncoError(f"{what} needs exactly one of `tf`, `zpk` and `ss`", loc,
                         "e.g. `tf: {num: [1], den: [0.1, 1]}`")
    form = given[0]
    node = fields[form]
    parts = {key: value for key, _, value in
             reader.entries(node, f"{form} of {what}", {"tf": TF_KEYS, "zpk": ZPK_KEYS,
                                                        "ss": SS_KEYS}[form])}
    read = {"tf": _transfer_function, "zpk": _zero_pole_gain, "ss": _state_space}[form]
    return read(reader, parts, f"{form} of {what}", reader.loc(node))


def _required(parts: dict[str, Node], keys: tuple[str, ...], what: str, loc: SourceLoc) -> None:
    missing = [key for key in keys if key not in parts]
    if missing:
        raise DyncoError(f"{what} has no `{missing[0]}`", loc, f"give {', '.join(keys)}")


def _transfer_function(reader: NodeReader, parts: dict[str, Node], what: str, loc: SourceLoc
                       ) -> TransferFunction:
    _required(parts, TF_KEYS, what, loc)
    num = _numbers(reader, parts["num"], f"num of {what}")
    den = _numbers(reader, parts["den"], f"den of {what}")
    if not den or not num:
        empty = "den" if not den else "num"
        raise DyncoError(f"{empty} of {what} is empty", reader.loc(parts[empty]),
                         "list the coefficients in descending powers, e.g. [0.1, 1]")
    if den[0] == 0:
        raise DyncoError(f"the leading coefficient of den of {what} is zero",
                         reader.loc(parts["den"]), "drop leading zeros: the first "
                         "coefficient multiplies the highest power")
    num = _strip_leading_zeros(num)
    return _proper(TransferFunction(num, den), what, reader.loc(parts["num"]))


def _zero_pole_gain(reader: NodeReader, parts: dict[str, Node], what: str, loc: SourceLoc
                    ) -> TransferFunction:
    _required(parts, ZPK_KEYS, what, loc)
    zeros = _roots(reader, parts["zeros"], f"zeros of {what}")
    poles = _roots(reader, parts["poles"], f"poles of {what}")
    gain = reader.number(parts["gain"], f"gain of {what}")
    num = [gain * c for c in _polynomial(zeros)] if gain else [0.0]
    return _proper(TransferFunction(num, _polynomial(poles)), what,
                   reader.loc(parts["zeros"]))


def _polynomial(roots: list[complex]) -> list[float]:
    return [float(c) for c in np.atleast_1d(np.real(np.poly(roots)))]


def _proper(tf: TransferFunction, what: str, loc: SourceLoc) -> TransferFunction:
    if len(tf.num) > len(tf.den):
        raise DyncoError(f"{what} is improper: the numerator has degree {len(tf.num) - 1}, "
                         f"the denominator {len(tf.den) - 1}", loc,
                         "a block's numerator degree may not exceed its denominator's")
    return tf


def _state_space(reader: NodeReader, parts: dict[str, Node], what: str, loc: SourceLoc
                 ) -> StateSpace:
    _required(parts, SS_KEYS, what, loc)
    a = _matrix(reader, parts["A"], f"A of {what}")
    n = len(a)
    if any(len(row) != n for row in a):
        raise DyncoError(f"A of {what} is not square", reader.loc(parts["A"]))
    b = _vector(reader, parts["B"], f"B of {what}", n)
    c = _vector(reader, parts["C"], f"C of {what}", n)
    d = _vector(reader, parts["D"], f"D of {what}", 1)[0]
    return StateSpace(a, b, c, d)


def _numbers(reader: NodeReader, node: Node, what: str) -> list[float]:
    if not isinstance(node, SequenceNode):
        raise DyncoError(f"{what} must be a list of numbers", reader.loc(node))
    _check_order(reader, node, what, MAX_BLOCK_ORDER + 1)
    return [reader.number(item, f"a coefficient of {what}") for item in node.value]


def _roots(reader: NodeReader, node: Node, what: str) -> list[complex]:
    """Real roots are numbers; `[re, im]` is the conjugate pair re +- im j."""
    if not isinstance(node, SequenceNode):
        raise DyncoError(f"{what} must be a list", reader.loc(node))
    _check_order(reader, node, what, MAX_BLOCK_ORDER)
    roots: list[complex] = []
    for item in node.value:
        if not isinstance(item, SequenceNode):
            roots.append(reader.number(item, f"a root of {what}"))
            continue
        pair = _numbers(reader, item, f"a complex pair of {what}")
        if len(pair) != 2:
            raise DyncoError(f"a complex pair of {what} is [real part, imaginary part]",
                             reader.loc(item))
        roots.extend((complex(pair[0], pair[1]), complex(pair[0], -pair[1])))
    return roots


def _matrix(reader: NodeReader, node: Node, what: str) -> list[list[float]]:
    if not isinstance(node, SequenceNode):
        raise DyncoError(f"{what} must be a list of rows", reader.loc(node))
    _check_order(reader, node, what, MAX_BLOCK_ORDER)
    return [_numbers(reader, row, f"a row of {what}") for row in node.value]


def _vector(reader: NodeReader, node: Node, what: str, n: int) -> list[float]:
    """A number or a list of n, also written as one row [[...]] or one column [[.], [.]]."""
    items = node.value if isinstance(node, SequenceNode) else [node]
    values = [v for item in items for v in (_numbers(reader, item, what)
                                             if isinstance(item, SequenceNode)
                                             else [reader.number(item, what)])]
    if len(values) != n:
        raise DyncoError(f"{what} has {len(values)} entries, expected {n}", reader.loc(node),
                         "SISO blocks: B is n x 1, C is 1 x n, D a number (n = size of A)")
    return values


def _check_order(reader: NodeReader, node: SequenceNode, what: str, most: int) -> None:
    """Before any coefficient is read: realising and discretising a block is cubic in its order."""
    if len(node.value) > most:
        raise DyncoError(f"{what} has {len(node.value)} entries, more than a linear block "
                         f"needs: a block may have at most {MAX_BLOCK_ORDER} states",
                         reader.loc(node), "split it into blocks in series")


def _strip_leading_zeros(coefficients: list[float]) -> list[float]:
    first = next((i for i, c in enumerate(coefficients) if c != 0), len(coefficients) - 1)
    return coefficients[first:]


def _read_timing(reader: NodeReader, fields: dict[str, Node], block: LinearBlock) -> None:
    what = f"block {block.name}"
    if "period" not in fields:
        for key in ("discretize", "prewarp"):
            if key in fields:
                raise DyncoError(f"`{key}` of {what} needs a `period`",
                                 reader.loc(fields[key]), "a block without a period is "
                                 "continuous; give `period: T` to sample it")
        return
    block.period = reader.number(fields["period"], f"period of {what}")
    block.period_loc = reader.loc(fields["period"])
    if not block.period > 0:
        raise DyncoError(f"period of {what} must be positive, got {block.period:g}",
                         block.period_loc)
    if "discretize" not in fields:
        raise DyncoError(f"sampled {what} needs `discretize`", block.period_loc,
                         "zoh or tustin (the coefficients are in s), or none (they are in z)")
    block.discretize = reader.text(fields["discretize"], f"discretize of {what}").lower()
    if block.discretize not in DISCRETIZATIONS:
        raise DyncoError(f"unknown discretisation {block.discretize!r} of {what}",
                         reader.loc(fields["discretize"]),
                         f"choose one of {', '.join(DISCRETIZATIONS)}")
    if "prewarp" in fields:
        _read_prewarp(reader, fields["prewarp"], block)


def _read_prewarp(reader: NodeReader, node: Node, block: LinearBlock) -> None:
    loc = reader.loc(node)
    if block.discretize != "tustin":
        raise DyncoError(f"prewarp of block {block.name} needs `discretize: tustin`", loc)
    block.prewarp = reader.number(node, f"prewarp of block {block.name}")
    if not 0 < block.prewarp < np.pi / block.period:
        raise DyncoError(f"prewarp of block {block.name} must lie between 0 and the Nyquist "
                         f"frequency pi/period = {np.pi / block.period:g} rad/s, got "
                         f"{block.prewarp:g}", loc, "the pre-warping frequency is in rad/s")
