"""Parameter sweeps: one build of the model's shared library, many runs in process on a
local process pool or a Dask distributed cluster, one table with a row per run."""
from __future__ import annotations

import math
import os
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

from dynco.dsl.source import DyncoError, SourceLoc

DISTRIBUTIONS = ("uniform", "normal")
TABLE_SUFFIXES = (".csv", ".parquet")
CHUNKS_PER_WORKER = 4
"""Runs go out in chunks: a few per worker balances the load, and one task per run would
cost the scheduler more than a small model's run."""
CONNECT_TIMEOUT = "10s"
STATISTICS = ("final", "min", "max")


@dataclass(frozen=True)
class ParamRange:
    """One `--param` of a sweep: its values on a grid, or the two numbers a sample is drawn
    with (uniform: low, high; normal: mean, standard deviation)."""

    name: str
    values: tuple[float, ...] = ()
    bounds: tuple[float, float] | None = None


def _where(text: str) -> SourceLoc:
    return SourceLoc(f"--param {text}")


def parse_range(text: str, sampled: bool = False) -> ParamRange:
    """NAME=START:STOP:N (N values, both ends included), NAME=V1,V2,... or, for sampling,
    NAME=A:B."""
    name, sep, spec = text.partition("=")
    name, spec = name.strip(), spec.strip()
    form = "NAME=A:B" if sampled else "NAME=START:STOP:N or NAME=V1,V2,..."
    if not sep or not name or not spec:
        raise DyncoError(f"expected {form}", _where(text), "e.g. --param ctrl.P=1e-3:5e-3:9")
    parts = spec.split(":")
    if sampled:
        if len(parts) != 2:
            raise DyncoError(f"with --samples each parameter is {form}", _where(text),
                             "uniform: NAME=LOW:HIGH, normal: NAME=MEAN:SD")
        return ParamRange(name, bounds=(_number(parts[0], text), _number(parts[1], text)))
    if len(parts) == 3:
        start, stop, count = _number(parts[0], text), _number(parts[1], text), parts[2].strip()
        if not count.isdigit() or int(count) < 1:
            raise DyncoError(f"the number of values N must be a whole number >= 1, got "
                             f"{count!r}", _where(text), "e.g. NAME=1:2:5 for 1, 1.25 ... 2")
        import numpy as np
        values = np.linspace(start, stop, int(count))
        return ParamRange(name, tuple(float(v) for v in values))
    if len(parts) == 1:
        return ParamRange(name, tuple(_number(v, text) for v in spec.split(",")))
    raise DyncoError(f"expected {form}", _where(text), "e.g. --param ctrl.P=1e-3:5e-3:9")


def _number(text: str, spec: str) -> float:
    from dynco.compiler.numbers import decimal_number
    try:
        return decimal_number(text.strip())
    except ValueError:
        raise DyncoError(f"{text.strip()!r} is not a finite decimal number", _where(spec),
                         "write numbers such as 4e-3 or 0.5") from None


def design(ranges: Sequence[ParamRange], samples: int | None = None,
           distribution: str = "uniform", seed: int | None = None) -> list[tuple[float, ...]]:
    """The runs' values, one tuple a run in the order of `ranges`: every combination of the
    grids, or `samples` random draws."""
    import itertools

    import numpy as np
    if samples is None:
        return list(itertools.product(*(r.values for r in ranges)))
    if distribution not in DISTRIBUTIONS:
        raise DyncoError(f"unknown distribution {distribution!r}", SourceLoc("--distribution"),
                         f"choose {' or '.join(DISTRIBUTIONS)}")
    if samples < 1:
        raise DyncoError(f"--samples must be at least 1, got {samples}", SourceLoc("--samples"))
    rng = np.random.default_rng(seed)
    draw = rng.uniform if distribution == "uniform" else rng.normal
    columns = [draw(*r.bounds, size=samples) for r in ranges]
    return [tuple(float(c[i]) for c in columns) for i in range(samples)]


@dataclass(frozen=True)
class RunSettings:
    """What every run of a sweep shares; picklable, for the workers."""

    library: str
    slots: tuple[int, ...]
    stop_time: float | None = None
    rtol: float | None = None
    atol: float | None = None
    output_interval: float | None = None
    keep_runs: str | None = None
    solver: str | None = None
    linear_solver: str | None = None


def run_chunk(settings: RunSettings, first: int, points: list[tuple[float, ...]]
              ) -> list[dict]:
    """The table's outputs and status of runs first, first + 1, ... (a worker's task)."""
    lib = _load_on_worker(Path(settings.library))
    options = lib.options(settings.stop_time, settings.rtol, settings.atol,
                          settings.output_interval, outputs_only=settings.keep_runs is None,
                          linear_solver=settings.linear_solver, solver=settings.solver)
    n_outputs = lib.sizes.n_outputs
    records = []
    for index, point in enumerate(points, first):
        run = lib.run(options, lib.parameters(dict(zip(settings.slots, point))))
        record = _statistics(lib.columns[:n_outputs], run.rows[:, 1:n_outputs + 1],
                             run.status == 0)
        record["status"] = "ok" if run.status == 0 else (run.message or
                                                         f"exit status {run.status}")
        if settings.keep_runs is not None:
            record["csv"] = _keep(Path(settings.keep_runs) / f"run_{index:05d}.csv", run)
        records.append(record)
    return records


def _load_on_worker(path: Path):
    import socket

    from dynco.compiler import library
    try:
        return library.load(path)
    except OSError as exc:
        raise DyncoError(f"a worker on {socket.gethostname()} cannot load the model's library "
                         f"{path} ({exc}): workers need the dynco cache on a shared file "
                         "system (docs/sweeps.md)") from None


def _statistics(names: list[str], values, ok: bool) -> dict:
    import numpy as np
    record = {}
    for k, name in enumerate(names):
        column = values[:, k] if ok and len(values) else np.array([math.nan])
        record.update({f"{name}.final": float(column[-1]), f"{name}.min": float(column.min()),
                       f"{name}.max": float(column.max())})
    return record


def _keep(path: Path, run) -> str:
    import numpy as np
    np.savetxt(path, run.rows, delimiter=",", fmt="%.17g", header=",".join(["time", *run.names]),
               comments="")
    return str(path)


def sweep(model, params: Sequence[str] | dict, samples: int | None = None,
          distribution: str = "uniform", seed: int | None = None,
          stop_time: float | None = None, rtol: float | None = None,
          atol: float | None = None, output_interval: float | None = None,
          workers: int | None = None, scheduler: str | None = None,
          keep_runs: str | Path | None = None, output: str | Path | None = None,
          progress: bool = False, solver: str | None = None,
          linear_solver: str | None = None):
    """Run `model` over a parameter design and return a pandas DataFrame, one row per run:
    the swept parameters under their flattened names, `<output>.final/.min/.max` of every
    top-level output, `status` ("ok" or the failure message) and, with `keep_runs`, `csv`.
    `params`: "NAME=START:STOP:N" or "NAME=V1,V2,..." texts (with `samples`: "NAME=A:B"),
    or a dict NAME -> values. Runs on `workers` local processes (default: one per core),
    or on the Dask scheduler at `scheduler`; `output` (.csv or .parquet) is written whole
    or not at all; `solver` ("bdf", "adams", "erk", "auto") and `linear_solver` ("auto",
    "dense", "band", "klu") override the experiment's, as for `simulate`."""
    from dynco.compiler.api import load_library
    if workers is not None and workers < 1:
        raise DyncoError(f"--workers must be at least 1, got {workers}", SourceLoc("--workers"))
    ranges = _ranges(params, samples is not None)
    points = design(ranges, samples, distribution, seed)
    if output is not None:
        _check_table_path(Path(output))
    client = _connect(scheduler) if scheduler else None
    try:
        lib = load_library(model, _say if progress else None, linear_solver)
        names, slots = _resolve(lib, ranges)
        settings = RunSettings(str(lib.path), tuple(slots), stop_time, rtol, atol,
                               output_interval, _run_folder(keep_runs), solver, linear_solver)
        _check_settings(lib, settings)
        records = _execute(settings, points, workers, client, progress)
    finally:
        if client is not None:
            client.close()
    table = _table(names, points, records)
    if output is not None:
        write_table(table, Path(output))
    return table


def _ranges(params, sampled: bool) -> list[ParamRange]:
    if isinstance(params, dict):
        texts = [f"{name}={','.join(repr(float(v)) for v in values)}" if not sampled else
                 f"{name}={values[0]!r}:{values[1]!r}" for name, values in params.items()]
    else:
        texts = list(params)
    if not texts:
        raise DyncoError("a sweep needs at least one --param", SourceLoc("dynco sweep"),
                         "e.g. --param ctrl.P=1e-3:5e-3:9")
    return [parse_range(text, sampled) for text in texts]


def _resolve(lib, ranges: list[ParamRange]) -> tuple[list[str], list[int]]:
    """The flattened names and slots of the swept parameters, by the executable's rule."""
    names, slots = [], []
    for r in ranges:
        slot = lib.slot(r.name)
        if isinstance(slot, str):
            message, _, hint = slot.removeprefix("dynco: ").partition("\n  hint: ")
            raise DyncoError(message, SourceLoc(f"--param {r.name}"), hint or None)
        if slot in slots:
            raise DyncoError(f"{lib.values[slot]} is swept twice", SourceLoc(f"--param {r.name}"),
                             "give each parameter one --param")
        names.append(lib.values[slot])
        slots.append(slot)
    return names, slots


def _check_settings(lib, settings: RunSettings) -> None:
    """Refused settings (a bad tolerance, too many rows) fail the sweep before any run."""
    from dynco.compiler.api import EXIT_USAGE, check_status
    options = lib.options(settings.stop_time, settings.rtol, settings.atol,
                          settings.output_interval, linear_solver=settings.linear_solver,
                          solver=settings.solver)
    if isinstance(options, str):
        check_status(EXIT_USAGE, options, "sweep")
    if lib.grid_rows(options) < 0:
        check_status(EXIT_USAGE, lib.last_message(), "sweep")


def _run_folder(keep_runs) -> str | None:
    if keep_runs is None:
        return None
    folder = Path(keep_runs).resolve()
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise DyncoError(f"cannot make the folder for the runs: {exc.strerror}",
                         SourceLoc(str(keep_runs))) from None
    return str(folder)


def _check_table_path(path: Path) -> None:
    if path.suffix not in TABLE_SUFFIXES:
        raise DyncoError(f"cannot write a table as {path.suffix or 'a file without suffix'}",
                         SourceLoc(str(path)), "name it .csv or .parquet")
    if not path.parent.is_dir() or not os.access(path.parent, os.W_OK):
        raise DyncoError("the folder does not exist or cannot be written", SourceLoc(str(path)))


def _connect(address: str):
    """A Dask client of the scheduler at `address`; a located error when it cannot be
    reached."""
    try:
        from distributed import Client
    except ImportError:
        raise DyncoError("--scheduler needs Dask distributed", SourceLoc("--scheduler"),
                         "install it with `pip install 'dask[distributed]'`") from None
    try:
        return Client(address, timeout=CONNECT_TIMEOUT)
    except (OSError, TimeoutError, ValueError) as exc:
        raise DyncoError(f"cannot reach the Dask scheduler at {address}: {exc}",
                         SourceLoc("--scheduler"),
                         "start one with `dask scheduler` and `dask worker ADDRESS`, check "
                         "the address (tcp://HOST:PORT), or drop --scheduler for the local "
                         "process pool") from None


def _chunks(n_runs: int, n_workers: int) -> list[tuple[int, int]]:
    count = max(1, min(n_runs, n_workers * CHUNKS_PER_WORKER))
    edges = [round(i * n_runs / count) for i in range(count + 1)]
    return [(a, b) for a, b in zip(edges, edges[1:]) if b > a]


def _execute(settings: RunSettings, points, workers, client, progress: bool) -> list[dict]:
    """The records of every run, in the order of `points`."""
    bar = _ProgressBar(len(points)) if progress else None
    results: dict[int, list[dict]] = {}

    def done(first: int, records: list[dict]) -> None:
        results[first] = records
        if bar is not None:
            bar.advance(len(records), sum(r["status"] != "ok" for r in records))

    if client is not None:
        from distributed import as_completed
        n_workers = max(1, len(client.scheduler_info().get("workers", {})))
        futures = {client.submit(run_chunk, settings, a, points[a:b], pure=False): a
                   for a, b in _chunks(len(points), n_workers)}
        for future in as_completed(futures):
            done(futures[future], future.result())
    elif (workers or os.cpu_count() or 1) == 1:
        for a, b in _chunks(len(points), 1):
            done(a, run_chunk(settings, a, points[a:b]))
    else:
        from concurrent.futures import ProcessPoolExecutor, as_completed
        n_workers = workers or os.cpu_count() or 1
        with ProcessPoolExecutor(n_workers) as pool:
            futures = {pool.submit(run_chunk, settings, a, points[a:b]): a
                       for a, b in _chunks(len(points), n_workers)}
            for future in as_completed(futures):
                done(futures[future], future.result())
    if bar is not None:
        bar.close()
    return [record for first in sorted(results) for record in results[first]]


def _table(names: list[str], points, records: list[dict]):
    import pandas as pd
    parameters = pd.DataFrame(points, columns=names)
    return pd.concat([parameters, pd.DataFrame.from_records(records)], axis=1)


def write_table(table, path: Path) -> None:
    """The table as .csv or .parquet, whole or not at all (written beside, then renamed)."""
    _check_table_path(path)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        if path.suffix == ".parquet":
            table.to_parquet(tmp, index=False)
        else:
            table.to_csv(tmp, index=False)  # repr: the shortest text that reads back
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def failures(table) -> list[str]:
    """One line per failed run: its parameters and the message."""
    swept = [c for c in table.columns if not _is_result_column(c)]
    lines = []
    for index, row in table[table["status"] != "ok"].iterrows():
        values = ", ".join(f"{name}={row[name]:.6g}" for name in swept)
        lines.append(f"run {index} ({values}): {row['status']}")
    return lines


def _is_result_column(name: str) -> bool:
    return name in ("status", "csv") or name.rsplit(".", 1)[-1] in STATISTICS


def plot_table(table, path: Path, title: str = "") -> None:
    """One panel per top-level output: its final value against the first swept parameter,
    the run's min-max range as a bar, failed runs marked on the axis."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    swept = [c for c in table.columns if not _is_result_column(c)]
    outputs = [c[:-len(".final")] for c in table.columns if c.endswith(".final")]
    x = table[swept[0]]
    ok = table["status"] == "ok"
    fig, axes = plt.subplots(max(len(outputs), 1), 1, sharex=True, squeeze=False,
                             figsize=(8, 1.9 * max(len(outputs), 1) + 0.8))
    for ax, name in zip(axes[:, 0], outputs):
        final, low, high = (table[f"{name}.{s}"][ok] for s in STATISTICS)
        ax.errorbar(x[ok], final, yerr=[final - low, high - final], fmt="o", ms=3, lw=0.8,
                    capsize=2, label="final (bar: min to max)")
        if (~ok).any():
            ax.plot(x[~ok], [final.min() if len(final) else 0.0] * int((~ok).sum()), "rx",
                    label="failed")
        ax.set_ylabel(name)
        ax.grid(True, alpha=0.3)
    axes[0, 0].legend(loc="best", fontsize="small")
    axes[-1, 0].set_xlabel(swept[0])
    fig.suptitle(title or f"sweep of {len(table)} runs")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _say(message: str) -> None:
    print(f"dynco: {message}", file=sys.stderr, flush=True)


class _ProgressBar:
    """`[#####     ] 50/100 runs, 2 failed, 12 s` on stderr, redrawn in place."""

    WIDTH = 30

    def __init__(self, total: int):
        self.total, self.done, self.failed = total, 0, 0
        self.started = time.perf_counter()
        self._draw()

    def advance(self, runs: int, failed: int) -> None:
        self.done += runs
        self.failed += failed
        self._draw()

    def close(self) -> None:
        sys.stderr.write("\n")

    def _draw(self) -> None:
        filled = self.WIDTH * self.done // max(self.total, 1)
        sys.stderr.write(f"\r[{'#' * filled}{' ' * (self.WIDTH - filled)}] {self.done}/"
                         f"{self.total} runs, {self.failed} failed, "
                         f"{time.perf_counter() - self.started:.1f} s")
        sys.stderr.flush()
