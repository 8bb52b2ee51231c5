"""The ODE executable's methods side by side: CVODE BDF, CVODE Adams, ARKODE ERK (order 8)
and `auto`, on Test Set problems at their experiment blocks' tolerances.

For each problem (examples/testset/: Pleiades and Arenstorf, non-stiff, rtol 1e-12; ROBER,
stiff after its first hundredth of a second, rtol 1e-8), this builds the executable once
and runs it with --bdf, --adams, --erk and --auto, printing per method:

* steps: CVODE's or ARKODE's step count (--stats; auto after a switch: the sum of both);
* time: the median CPU time (user + system; --wall: wall time) of the subprocess over
  --repeats rounds, CSV written (each
  round runs every method once, so that load from other processes falls on all alike);
* error: the largest error over the states at the stop time, against a reference that
  does not come from dynco: Arenstorf's orbit is closed (back at its start after the
  published period), Pleiades and ROBER against scipy (DOP853 at rtol 1e-14, Radau at
  1e-12) on the equations written below by hand.

With --examples it also runs every ODE model under examples/ with --bdf and --auto and
prints the method auto picks, both median times and the largest difference between the two trajectories
(|a - b| over the rows, relative to the column's largest |b|, the largest over the
columns): where auto leaves BDF, that is how far the published results move.

Run: .venv/bin/python benchmarks/solvers.py [--repeats N] [--examples | --only-examples]
[--wall]
"""
from __future__ import annotations

import argparse
import re
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

from dynco.compiler import build_model
from dynco.compiler.api import read_csv
from dynco.dsl.source import DyncoError

ROOT = Path(__file__).resolve().parent.parent
TESTSET = ROOT / "examples" / "testset"
METHODS = ("--bdf", "--adams", "--erk", "--auto")
WALL = False
ARENSTORF_START = np.array([0.994, 0.0, 0.0, -2.00158510637908252240537862224])
MU = 0.012277471


def pleiades(t, z):
    x, y = z[0:28:4], z[1:28:4]
    dx, dy = x[None, :] - x[:, None], y[None, :] - y[:, None]
    r3 = (dx ** 2 + dy ** 2) ** 1.5
    np.fill_diagonal(r3, np.inf)
    mass = np.arange(1, 8)
    out = np.empty(28)
    out[0::4], out[1::4] = z[2::4], z[3::4]
    out[2::4] = (mass[None, :] * dx / r3).sum(axis=1)
    out[3::4] = (mass[None, :] * dy / r3).sum(axis=1)
    return out


def rober(t, y):
    return [-0.04 * y[0] + 1e4 * y[1] * y[2],
            0.04 * y[0] - 1e4 * y[1] * y[2] - 3e7 * y[1] ** 2, 3e7 * y[1] ** 2]


def pleiades_reference() -> tuple[list[str], np.ndarray]:
    start = np.array([3, 3, 0, 0, 3, -3, 0, 0, -1, 2, 0, 0, -3, 0, 0, -1.25, 2, 0, 0, 1,
                      -2, -4, 1.75, 0, 2, 4, -1.5, 0], dtype=float)
    end = solve_ivp(pleiades, (0, 3), start, method="DOP853", rtol=2.3e-14, atol=1e-14).y[:, -1]
    names = [f"{v}{k}" for k in range(1, 8) for v in "xyuv"]
    return names, end


def rober_reference() -> tuple[list[str], np.ndarray]:
    end = solve_ivp(rober, (0, 100), [1.0, 0.0, 0.0], method="Radau", rtol=1e-12,
                    atol=1e-16).y[:, -1]
    return ["y1", "y2", "y3"], end


PROBLEMS = {
    "pleiades": pleiades_reference,
    "arenstorf": lambda: (list("xyuv"), ARENSTORF_START),
    "rober": rober_reference,
}


def cpu_seconds() -> float:
    """The CPU time of this process's finished children: on a loaded machine it moves far
    less than the wall time."""
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def run(exe: Path, csv: Path, *args: str) -> tuple[float, str]:
    """The run's CPU seconds (wall seconds with --wall) and its stderr."""
    clock = time.perf_counter if WALL else cpu_seconds
    start = clock()
    done = subprocess.run([str(exe), "--output", str(csv), *args], capture_output=True,
                          text=True)
    elapsed = clock() - start
    if done.returncode != 0:
        sys.exit(f"{exe.name} {' '.join(args)} failed: {done.stderr}")
    return elapsed, done.stderr


def steps(stderr: str) -> int:
    return sum(int(n) for n in re.findall(r"^dynco: steps (\d+)", stderr, re.M))


def picked(stderr: str) -> str:
    start = re.search(r"^dynco: auto: (.+?) \(", stderr, re.M)
    switch = re.search(r"(?:stability-limited|failed) at t = (\S+)", stderr)
    text = start.group(1) if start else "?"
    return text + (f" -> CVODE BDF at t = {float(switch.group(1)):.3g}" if switch else "")


def testset_table(repeats: int, work: Path) -> None:
    print("| problem | method | steps | time (median) | error at the stop time |")
    print("|---|---|---|---|---|")
    for name, reference in PROBLEMS.items():
        exe = build_model(TESTSET / f"{name}.yaml")
        columns, expected = reference()
        times: dict[str, list[float]] = {m: [] for m in METHODS}
        for _ in range(repeats):
            for method in METHODS:
                times[method].append(run(exe, work / "r.csv", method)[0])
        for method in METHODS:
            _, stderr = run(exe, work / "r.csv", method, "--stats")
            result = read_csv(work / "r.csv")
            error = max(abs(result[c][-1] - e) for c, e in zip(columns, expected))
            label = method[2:] + (f" ({picked(stderr)})" if method == "--auto" else "")
            print(f"| {name} | {label} | {steps(stderr)} | "
                  f"{1e3 * statistics.median(times[method]):.1f} ms | {error:.2g} |")


def deviation(a, b) -> float:
    """Largest |a - b| over every row, relative to the column's largest |b|, over the
    columns."""
    worst = 0.0
    for column in b.columns:
        x, y = np.asarray(a[column]), np.asarray(b[column])
        if x.shape != y.shape:
            return float("inf")
        scale = float(np.max(np.abs(y)))
        if scale > 0.0:
            worst = max(worst, float(np.max(np.abs(x - y))) / scale)
    return worst


def examples_table(repeats: int, work: Path) -> None:
    import yaml
    print("\n| example | rtol | auto picks | bdf | auto | auto / bdf "
          "| largest difference from BDF (of the column's size) |")
    print("|---|---|---|---|---|---|---|")
    for path in sorted((ROOT / "examples").rglob("*.yaml")):
        text = yaml.safe_load(path.read_text())
        if not isinstance(text, dict) or "model" not in text or "testset" in path.parts:
            continue
        try:
            exe = build_model(path)
        except DyncoError:
            continue  # a component file or a model that does not build alone
        if "IDA" in subprocess.run([str(exe), "--help"], capture_output=True,
                                   text=True).stdout:
            continue
        rtol = float(text.get("experiment", {}).get("rtol", 1e-6))
        times: dict[str, list[float]] = {"bdf": [], "auto": []}
        for _ in range(repeats):
            for method in times:
                times[method].append(run(exe, work / f"{method}.csv", f"--{method}")[0])
        _, stderr = run(exe, work / "auto.csv", "--auto", "--stats")
        off = deviation(read_csv(work / "auto.csv"), read_csv(work / "bdf.csv"))
        bdf, auto = (statistics.median(times[m]) for m in ("bdf", "auto"))
        print(f"| {path.relative_to(ROOT)} | {rtol:g} | {picked(stderr)} | "
              f"{1e3 * bdf:.1f} ms | {1e3 * auto:.1f} ms | {auto / bdf:.2f} | {off:.2g} |")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--only-examples", action="store_true",
                        help="skip the Test Set table")
    parser.add_argument("--examples", action="store_true",
                        help="also compare auto with BDF on every example")
    parser.add_argument("--wall", action="store_true",
                        help="time wall seconds instead of the runs' CPU seconds")
    args = parser.parse_args()
    global WALL
    WALL = args.wall
    with tempfile.TemporaryDirectory() as work:
        if not args.only_examples:
            testset_table(args.repeats, Path(work))
        if args.examples or args.only_examples:
            examples_table(args.repeats, Path(work))


if __name__ == "__main__":
    main()
