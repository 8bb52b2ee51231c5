"""Numbers as the command line takes them (dynco and the simulation executable alike)."""
from __future__ import annotations

import math
import re

_DECIMAL = re.compile(r"[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?")


def decimal_number(text: str) -> float:
    """A finite number written in decimal, as the simulation executable reads it: no hex,
    inf, nan or digit separators (a subnormal such as 1e-320 is a number)."""
    value = float(text) if _DECIMAL.fullmatch(text) else None
    if value is None or not math.isfinite(value):
        raise ValueError(text)
    return value


def number_range(text: str) -> tuple[float, float]:
    """"LO:HI" -> (LO, HI), two decimal numbers with LO < HI (ValueError otherwise)."""
    parts = text.split(":")
    try:
        low, high = (decimal_number(p) for p in parts)
    except ValueError:
        raise ValueError(f"expected LO:HI (two numbers), got {text!r}") from None
    if not low < high:
        raise ValueError(f"expected LO < HI, got {text!r}")
    return low, high
