"""The vehicle models with their switches evaluated directly and at located events:
CVODE's steps over the whole run (`--stats`), the run's wall time, the event instants,
and how far the recorded signals move.

    .venv/bin/python benchmarks/switching_events.py [quarter_car half_car lane_change ...]
"""
from __future__ import annotations

import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from dynco.compiler.api import read_csv
from dynco.compiler.build import build_executable
from dynco.compiler.pipeline import run
from dynco.compiler.targets.simulation import generate

REPO = Path(__file__).resolve().parent.parent
MODELS = {"quarter_car": "models/vehicle/quarter_car.yaml",
          "half_car": "models/vehicle/half_car.yaml",
          "full_vehicle": "models/vehicle/full_vehicle.yaml",
          "lane_change": "examples/vehicle/lane_change.yaml",
          "obstacle": "examples/vehicle/obstacle.yaml"}


def direct(model):
    """The simulation target without `locates_events`: every switch evaluated directly."""
    return generate(model)


def simulate(path: Path, target, csv: Path) -> tuple[str, float]:
    """The run's --stats summary (steps over all restarts, event instants) and wall time."""
    code = run(path, target=target).code
    exe = build_executable(code.stem, code.files, code.runtime)
    started = time.perf_counter()
    done = subprocess.run([str(exe), "--stats", "--output", str(csv)], capture_output=True,
                          text=True, check=True)
    wall = time.perf_counter() - started
    steps = re.search(r"steps in all (\d+)", done.stderr) or re.search(r"steps (\d+)",
                                                                      done.stderr)
    events = re.search(r"events at (\d+) instants", done.stderr)
    return f"{steps.group(1)} steps, {events.group(1) if events else 0} event instants", wall


def main(names: list[str]) -> None:
    with tempfile.TemporaryDirectory() as folder:
        for name in names or list(MODELS):
            path = REPO / MODELS[name]
            runs = {}
            for label, target in (("direct", direct), ("events", generate)):
                csv = Path(folder) / f"{name}_{label}.csv"
                summary, wall = simulate(path, target, csv)
                runs[label] = read_csv(csv)
                print(f"{name:13s} {label:7s} {summary}, {wall:.2f} s")
            before, after = runs["direct"], runs["events"]
            rows = np.concatenate([[True], np.diff(after.time) > 0])  # an event's second row
            for column in list(before.columns)[1:4]:
                moved = np.interp(before.time, after.time[rows], after[column][rows])
                print(f"{'':13s} {column}: {before[column][-1]:.7g} -> {after[column][-1]:.7g} "
                      f"at the end, {np.abs(moved - before[column]).max():.2g} apart at most")


if __name__ == "__main__":
    main(sys.argv[1:])
