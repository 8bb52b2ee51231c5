"""The node reader every section reader shares: located keys, scalars, expressions, numbers."""
from __future__ import annotations

import difflib
import math
from typing import Callable, TypeVar

from yaml.constructor import SafeConstructor
from yaml.nodes import MappingNode, Node, ScalarNode

from dynco.dsl.expr import evaluate_constant, parse_expression
from dynco.dsl.source import DyncoError, LocatedText, SourceLoc

T = TypeVar("T")


def node_loc(file: str, node: Node) -> SourceLoc:
    quoted = isinstance(node, ScalarNode) and node.style in ("'", '"')
    return SourceLoc(file, node.start_mark.line + 1, node.start_mark.column + 1 + quoted)


class NodeReader:
    """Reads the nodes of one file, every value with its location."""

    def __init__(self, file: str) -> None:
        self.file = file

    def loc(self, node: Node) -> SourceLoc:
        return node_loc(self.file, node)

    def entries(self, node: Node, what: str, allowed: tuple[str, ...] | None = None
                ) -> list[tuple[str, Node, Node]]:
        """The (key, key node, value node) triples of a mapping, keys unique."""
        if isinstance(node, ScalarNode) and node.value == "" and node.tag.endswith("null"):
            return []
        if not isinstance(node, MappingNode):
            raise DyncoError(f"{what} must be a mapping (name: ...)", self.loc(node))
        seen: dict[str, Node] = {}
        out = []
        for key_node, value_node in node.value:
            key = self.scalar(key_node, f"a key in {what}")
            if not isinstance(key, str):
                key = str(key)
            if key in seen:
                first = self.loc(seen[key])
                raise DyncoError(f"duplicate name {key!r} in {what}", self.loc(key_node),
                                 f"it is first defined at line {first.line}")
            if allowed is not None and key not in allowed:
                raise DyncoError(f"unknown key {key!r} in {what}", self.loc(key_node),
                                 _comma_hint(node, key) or _suggest(key, allowed))
            seen[key] = key_node
            out.append((key, key_node, value_node))
        return out

    def mapping(self, node: Node, what: str, allowed: tuple[str, ...]) -> dict[str, Node]:
        """A mapping's value nodes by key, keys unique and among `allowed`."""
        return {key: value for key, _, value in self.entries(node, what, allowed)}

    @staticmethod
    def require(fields: dict[str, Node], keys: tuple[str, ...], what: str, loc: SourceLoc,
                hint: str) -> None:
        """A located error naming the first of `keys` missing from a declaration's fields."""
        for key in keys:
            if key not in fields:
                raise DyncoError(f"{what} has no `{key}`", loc, hint)

    def named(self, node: Node, section: str,
              read: Callable[["NodeReader", str, SourceLoc, Node], T]) -> dict[str, T]:
        """A section of named declarations, each read by `read(reader, name, loc, node)`."""
        return {name: read(self, name, self.loc(key_node), value)
                for name, key_node, value in self.entries(node, section)}

    def scalar(self, node: Node, what: str):
        if not isinstance(node, ScalarNode):
            raise DyncoError(f"{what} must be a single value, not a list or mapping",
                             self.loc(node))
        return SafeConstructor().construct_object(node)

    def text(self, node: Node, what: str) -> str:
        value = self.scalar(node, what)
        if isinstance(value, bool) or value is None:
            raise DyncoError(f"{what} must be an expression, got {node.value!r}", self.loc(node))
        if isinstance(value, float) and not math.isfinite(value):  # str() would give a name
            raise DyncoError(f"{what} is not a finite number, got {node.value!r}", self.loc(node))
        return str(value)

    def expression(self, node: Node, what: str, numeric: bool = False):
        return parse_expression(self.text(node, what), self.loc(node), numeric)

    def number(self, node: Node, what: str) -> float:
        value = self.scalar(node, what)
        return evaluate_constant(value, self.loc(node))

    def fields(self, node: Node, what: str, allowed: tuple[str, ...], shorthand: str
               ) -> tuple[dict[str, Node], SourceLoc]:
        """A declaration's fields; a bare scalar is shorthand for the field `shorthand`."""
        if isinstance(node, MappingNode):
            return self.mapping(node, what, allowed), self.loc(node)
        if isinstance(node, ScalarNode) and node.tag.endswith("null"):
            return {}, self.loc(node)
        return {shorthand: node}, self.loc(node)

    def doc(self, fields: dict[str, Node], what: str) -> str:
        return self.text(fields["doc"], f"doc of {what}") if "doc" in fields else ""

    def unit(self, fields: dict[str, Node], what: str) -> str | None:
        """The unit text, located where the characters read are the characters written (a
        scalar on one line, without escapes) so that unit errors point inside it."""
        if "unit" not in fields:
            return None
        node = fields["unit"]
        text = self.text(node, f"unit of {what}")
        verbatim = node.start_mark.line == node.end_mark.line and (
            node.style is None and node.value == text or
            node.style in ("'", '"') and node.end_mark.index - node.start_mark.index ==
            len(text) + 2)
        return LocatedText(text, self.loc(node)) if verbatim else text

    def nominal(self, fields: dict[str, Node], name: str) -> float:
        if "nominal" not in fields:
            return 1.0
        value = self.number(fields["nominal"], f"nominal of {name}")
        if value <= 0:
            raise DyncoError(f"nominal of state {name!r} must be positive, got {value:g}",
                             self.loc(fields["nominal"]), "give the state's typical magnitude")
        return value

    def value_expr(self, fields: dict[str, Node], key: str, what: str):
        """A numeric field that may also be an expression of parameters; None if absent."""
        if key not in fields:
            return None
        return self.expression(fields[key], f"{key} of {what}")


def _comma_hint(node: MappingNode, key: str) -> str | None:
    """In `{expr: min(x, 0)}` YAML's comma ends the value: `0)` reads as a key."""
    if not node.flow_style or not any(c in key for c in "()[]"):
        return None
    return ("a comma inside {...} separates keys in YAML: quote an expression that has "
            "commas, e.g. {expr: \"min(max(v, -V), V)\", unit: V}")


def _suggest(key: str, allowed: tuple[str, ...]) -> str:
    close = difflib.get_close_matches(key, allowed, n=1)
    known = ", ".join(allowed)
    return f"did you mean {close[0]!r}? allowed keys: {known}" if close else f"allowed keys: {known}"
