"""Plots of simulation results (matplotlib, no display needed)."""
from __future__ import annotations

from pathlib import Path

from dynco.compiler.api import SimulationResult


def plot(result: SimulationResult, path: Path, title: str = "", names: list[str] | None = None,
         max_panels: int = 6) -> None:
    """One panel a column (the model's outputs first), time on the shared x axis."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    shown = _distinct(result, names or result.names)[:max_panels]
    fig, axes = plt.subplots(len(shown), 1, sharex=True, squeeze=False,
                             figsize=(8, 1.9 * len(shown) + 0.8))
    for ax, name in zip(axes[:, 0], shown):
        ax.plot(result.time, result[name], lw=1.2)
        ax.set_ylabel(name)
        ax.grid(True, alpha=0.3)
    axes[-1, 0].set_xlabel("time [s]")
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _distinct(result: SimulationResult, names: list[str]) -> list[str]:
    """Names whose columns differ from every earlier one (outputs often alias states)."""
    import numpy as np
    kept: list[str] = []
    for name in names:
        if not any(np.array_equal(result[name], result[other]) for other in kept):
            kept.append(name)
    return kept
