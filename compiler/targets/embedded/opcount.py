"""Floating-point operation counts of generated C expressions, read from the C text itself."""
from __future__ import annotations

import re
from collections import Counter

_TOKEN = re.compile(r"""
    (?P<number>(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?[fFlL]?)
  | (?P<name>[A-Za-z_][A-Za-z0-9_]*)
  | (?P<op>==|!=|<=|>=|&&|\|\||->|[-+*/<>?:()\[\],.!=])
  | (?P<space>\s+)
""", re.VERBOSE)
_OPERAND_END = {"number", "name", ")", "]"}
_COMPARISONS = {"<", ">", "<=", ">=", "==", "!="}


def count_operations(expressions: list[str]) -> Counter:
    """Counts over C expressions: 'add' (binary + and -), 'mul', 'div', 'compare',
    'select' (?:), and one entry per called function ('sqrtf', 'sin', ...).
    Unary minus is not counted (it folds into the neighbouring operation)."""
    counts: Counter = Counter()
    for text in expressions:
        previous = None
        tokens = [m for m in _TOKEN.finditer(text) if m.lastgroup != "space"]
        for index, match in enumerate(tokens):
            kind, value = match.lastgroup, match.group()
            following = tokens[index + 1].group() if index + 1 < len(tokens) else ""
            if kind == "name" and following == "(":
                counts[value] += 1
            elif value in ("+", "-") and previous in _OPERAND_END:
                counts["add"] += 1
            elif value == "*" and previous in _OPERAND_END:
                counts["mul"] += 1
            elif value == "/":
                counts["div"] += 1
            elif value in _COMPARISONS:
                counts["compare"] += 1
            elif value == "?":
                counts["select"] += 1
            previous = kind if kind in ("number", "name") else value
    return counts


def scaled(counts: Counter, factor: int) -> Counter:
    return Counter({key: value * factor for key, value in counts.items()})
