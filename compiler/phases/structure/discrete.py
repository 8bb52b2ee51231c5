"""discrete: the flat model's sampled blocks -> one schedule on a common base period.

Every block's period must be an integer multiple of the shortest one (the base
period). Samples are at t_k = k * base_period for k = 1, 2, ...; a state whose
block runs every N base periods is updated at the ticks k divisible by N, all
due states at once from the values just before the sample.
"""
from __future__ import annotations

from dynco.compiler.ir.flat import FlatModel
from dynco.compiler.ir.system import DiscreteSchedule
from dynco.dsl.source import DyncoError, SourceLoc

MULTIPLE_TOLERANCE = 1e-9
"""Relative slack when checking that a period is an integer multiple of the base."""


def schedule(flat: FlatModel) -> DiscreteSchedule | None:
    """The common schedule of all discrete blocks, or None if the model has none."""
    clocks = [c for c in flat.discrete if c.states]
    if not clocks:
        return None
    base = min(clocks, key=lambda c: c.period)
    states, every, updates = [], [], []
    for clock in clocks:
        ratio = clock.period / base.period
        n = round(ratio)
        if abs(ratio - n) > MULTIPLE_TOLERANCE * ratio:
            raise DyncoError(
                f"the period {clock.period:g} s of discrete block {clock.name} is not an "
                f"integer multiple of the base period {base.period:g} s (block {base.name}); "
                f"the ratio is {ratio:.6g}", clock.period_loc,
                "several rates may coexist only when each period is an integer multiple "
                "of the shortest one")
        for name, state in clock.states.items():
            states.append(state)
            every.append(n)
            updates.append(clock.updates[name].rhs)
    return DiscreteSchedule(base.period, states, every, updates, clocks[0].loc)
