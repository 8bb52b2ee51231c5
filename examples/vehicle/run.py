"""Simulate the lane change and the obstacle drive on CVODE and plot them.

    .venv/bin/python examples/vehicle/run.py [output folder, default build/vehicle]
"""
from __future__ import annotations

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from dynco.compiler import simulate  # noqa: E402

HERE = Path(__file__).resolve().parent
PLOTS = {
    "lane_change": [("y", "lateral position [m]"), ("yaw_rate", "yaw rate [rad/s]"),
                    ("roll", "roll [rad]"), (("Fz_front_left", "Fz_front_right"), "tyre load [N]")],
    "obstacle": [("z", "body height [m]"), ("pitch", "pitch [rad]"),
                 (("travel_front_left", "travel_rear_left"), "suspension travel [m]"),
                 (("Fz_front_left", "Fz_rear_left"), "tyre load [N]")],
}


def main(out_dir: Path) -> None:
    out_dir.mkdir(parents=True, exist_ok=True)
    for name, panels in PLOTS.items():
        res = simulate(HERE / f"{name}.yaml", output=out_dir / f"{name}.csv")
        fig, axes = plt.subplots(len(panels), 1, sharex=True, figsize=(7, 2.2 * len(panels)))
        for ax, (columns, label) in zip(axes, panels):
            for column in (columns,) if isinstance(columns, str) else columns:
                ax.plot(res.time, res[column], label=column)
            ax.set_ylabel(label)
            ax.grid(True)
            ax.legend(loc="best", fontsize="small")
        axes[-1].set_xlabel("time [s]")
        fig.suptitle(name.replace("_", " "))
        fig.tight_layout()
        fig.savefig(out_dir / f"{name}.png", dpi=110)
        print(out_dir / f"{name}.png")


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("build/vehicle"))
