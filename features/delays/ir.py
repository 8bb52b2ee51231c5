"""A delay line: what a target records after every step and reads back at time - T."""
from __future__ import annotations

from dataclasses import dataclass

import sympy


@dataclass(frozen=True)
class DelayLine:
    input: str
    """The variable holding the delayed expression (dsl/delays.input_name)."""
    time: sympy.Expr
    """T, of parameters and numbers."""
    max_time: sympy.Expr | None
    """T_max as written (the history the embedded loop keeps); None: T."""
    text: str
    """The call as written, for the runtime's messages."""

    @property
    def longest(self) -> sympy.Expr:
        """The longest delay the line's history must cover: T_max, else T."""
        return self.time if self.max_time is None else self.max_time
