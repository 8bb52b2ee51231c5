"""Dead-assignment elimination: the explicit assignments that nothing the targets print
reads, directly or through later blocks, are dropped before derivation.

Every top-level output is a variable of the model (its column prints its own
expression), as are component outputs, connected inputs and port variables; those nobody
reads would otherwise cost an assignment in every right-hand side of a model solved as a
program (derive/program.py), and a moving switch in one would become events
(derive/switching.py). Recorded variables are read by their columns and so always stay.
"""
from __future__ import annotations

from dataclasses import replace

import sympy

from dynco.compiler.ir.system import Block, ExplicitBlock, OdeSystem, TornBlock


def without_unused_assignments(ode: OdeSystem, recorded: list[sympy.Expr]) -> OdeSystem:
    """`ode` with only the explicit assignments that the derivatives, the `recorded`
    columns, the discrete updates or the events read; linear systems and torn loops stay
    whole (their unknowns are solved together)."""
    live = _free_symbols([*ode.derivatives, *recorded, *_discrete_reads(ode)])
    kept: list[Block] = []
    for block in reversed(ode.blocks):
        if isinstance(block, ExplicitBlock):
            block = _needed(block, live)
            if not block.assignments:
                continue
        else:
            live |= _free_symbols(_block_reads(block))
        kept.append(block)
    return replace(ode, blocks=kept[::-1])


def _needed(block: ExplicitBlock, live: set[sympy.Symbol]) -> ExplicitBlock:
    """The block's assignments that `live` reads, backwards, adding what they read."""
    needed = []
    for sym, expr in reversed(block.assignments):
        if sym in live:
            needed.append((sym, expr))
            live |= expr.free_symbols
    return ExplicitBlock(needed[::-1])


def _discrete_reads(ode: OdeSystem) -> list[sympy.Expr]:
    updates = list(ode.discrete.updates) if ode.discrete is not None else []
    for event in ode.events:
        updates += [event.indicator, *(value for _, value in event.assignments)]
        updates += [] if event.time is None else [event.time]
    return updates


def _block_reads(block: Block) -> list[sympy.Expr]:
    if isinstance(block, TornBlock):
        return [*(e for _, e in block.inner), *block.residuals, *block.start]
    return block.expressions()


def _free_symbols(exprs: list[sympy.Expr]) -> set[sympy.Symbol]:
    return set().union(*(e.free_symbols for e in exprs))
