"""The read of a transport delay's history, `delayed(k, T)`: delay line k of the model
(features/delays) at time - T. The value comes from the runtime's buffer
(runtime_c/dy_delay.h), so sympy keeps the function opaque; it does not depend on the
current states (the history is fixed by the steps already taken), and T is a constant:
every derivative of it is zero."""
from __future__ import annotations

import sympy


def input_name(index: int, prefix: str = "") -> str:
    """The variable holding delay line `index`'s input (a leading '_': no model file can
    declare it)."""
    return f"{prefix}_delay{index}"


class delayed(sympy.Function):
    """delayed(k, T): delay line k, read at time - T."""

    nargs = 2
    is_real = True

    def _eval_derivative(self, s):
        return sympy.Integer(0)

    def fdiff(self, argindex=1):
        return sympy.Integer(0)
