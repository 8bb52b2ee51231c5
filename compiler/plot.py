"""Plots of simulation results (matplotlib, no display needed): one panel per signal or per
group of overlaid signals, axes labelled with the model's units, time in s, min or h."""
from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

from dynco.dsl.source import DyncoError, SourceLoc

# `SimulationResult` below is compiler.api's, named in annotations only: its .plot()
# imports this module, so this one cannot import it back.

MAX_PANELS = 6
"""Panels drawn when no signals are chosen: the first distinct columns (outputs first)."""
TIME_UNITS = ((2 * 3600.0, "h", 3600.0), (3 * 60.0, "min", 60.0))
"""A run at least this long is plotted in this unit (else in s)."""


@dataclass
class Curve:
    """One plotted line: its legend label and its points."""

    label: str
    x: "numpy.ndarray"
    y: "numpy.ndarray"


@dataclass
class Panel:
    """One axes of a plot: its y label and its lines."""

    ylabel: str
    curves: list[Curve]


@dataclass
class Drawn:
    """What a plot shows: its title, the x axis' label and the panels top to bottom."""

    title: str
    xlabel: str
    panels: list[Panel]


def pyplot():
    """matplotlib's pyplot on the file-only backend (no display needed)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def save(fig, path: Path) -> None:
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    pyplot().close(fig)


def parse_panels(arguments: list[str]) -> list[list[str]]:
    """`--plot-signals` values: each argument one panel, its comma-separated names overlaid."""
    panels = [[n.strip() for n in text.split(",") if n.strip()] for text in arguments]
    return [panel for panel in panels if panel]


def plot(result: SimulationResult, path: Path, title: str = "",
         panels: list[list[str]] | None = None,
         units: dict[str, str | None] | None = None) -> Drawn:
    """Draw `panels` (lists of column names overlaid in one panel; default: each distinct
    column in its own, up to MAX_PANELS), time on the shared x axis."""
    names = _checked(result, panels) if panels else \
        [[name] for name in _distinct(result, result.names)[:MAX_PANELS]]
    time_unit, scale = time_scale(result)
    drawn = [Panel(axis_label(panel, units or {}),
                   [Curve(name, result.time / scale, result[name]) for name in panel])
             for panel in names]
    fig, axes = pyplot().subplots(len(drawn), 1, sharex=True, squeeze=False,
                                  figsize=(8, 1.9 * len(drawn) + 0.8))
    for ax, panel in zip(axes[:, 0], drawn):
        for curve in panel.curves:
            ax.plot(curve.x, curve.y, lw=1.2, label=curve.label)
        ax.set_ylabel(panel.ylabel)
        if len(panel.curves) > 1:
            ax.legend(fontsize="small")
        ax.grid(True, alpha=0.3)
    xlabel = f"time [{time_unit}]"
    axes[-1, 0].set_xlabel(xlabel)
    if title:
        fig.suptitle(title)
    save(fig, path)
    return Drawn(title, xlabel, drawn)


def axis_label(panel: list[str], units: dict[str, str | None]) -> str:
    """`name [unit]`; names sharing one unit: `a, b [unit]`; else each with its own."""
    declared = [units.get(name) for name in panel]
    if len(set(declared)) == 1:
        return ", ".join(panel) + (f" [{declared[0]}]" if declared[0] else "")
    return ", ".join(name + (f" [{unit}]" if unit else "") for name, unit in zip(panel, declared))


def time_scale(result: SimulationResult) -> tuple[str, float]:
    """The unit of the time axis and its length in seconds."""
    span = float(result.time[-1] - result.time[0]) if len(result.time) else 0.0
    for least, unit, seconds in TIME_UNITS:
        if span >= least:
            return unit, seconds
    return "s", 1.0


def _checked(result: SimulationResult, panels: list[list[str]]) -> list[list[str]]:
    unknown = [name for panel in panels for name in panel if name not in result.columns]
    if unknown:
        raise DyncoError(f"cannot plot {', '.join(map(repr, unknown))}: no such column in the "
                         "result", SourceLoc("--plot-signals"), "signals: " + ", ".join(result.names))
    return panels


def _distinct(result: SimulationResult, names: list[str]) -> list[str]:
    """Names whose columns differ from every earlier one (outputs often alias states)."""
    import numpy as np
    kept: list[str] = []
    for name in names:
        if not any(np.array_equal(result[name], result[other]) for other in kept):
            kept.append(name)
    return kept


def model_signals(model) -> tuple[str, dict[str, str | None]]:
    """The model's name and the declared unit of every recorded signal (a file or a
    dsl.Model): as the cache entry of its simulation build recorded them, else read
    through the structure phase."""
    if isinstance(model, (str, os.PathLike)):
        from dynco.compiler import cache
        recorded = cache.recorded_signals(model, cache.SIMULATION)
        if recorded is not None:
            return recorded
    from dynco.compiler.pipeline import run
    system = run(model, through="structure").system
    return system.name, system.signal_units
