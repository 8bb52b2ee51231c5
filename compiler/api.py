"""The Python API: build and simulate a model file or a DSL model."""
from __future__ import annotations

import os
import subprocess
import sys
import time as _time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

from dynco.compiler import cache
from dynco.compiler.build import (build_executable, build_library, check_klu_linked,
                                  require_klu)
from dynco.compiler.progress import heartbeat
from dynco.compiler.timings import Timings, timed
from dynco.dsl.ir.solvers import METHODS
from dynco.dsl.source import DyncoError, SourceLoc

TARGET = cache.SIMULATION
LIBRARY_TARGET = "library"
Progress = Callable[[str], None]


@dataclass
class SimulationResult:
    """Columns of a simulation: `.time`, and `result["plant.y"]` or `result.y`."""

    time: "numpy.ndarray"
    columns: dict = field(default_factory=dict)
    model: object = None
    """What was simulated (a file path or a dsl.Model): the plot's title and units."""

    @property
    def names(self) -> list[str]:
        return list(self.columns)

    def __getitem__(self, name: str):
        try:
            return self.columns[name]
        except KeyError:
            raise KeyError(f"no column {name!r}; columns: {', '.join(self.columns)}") from None

    def __getattr__(self, name: str):
        columns = self.__dict__.get("columns", {})
        if name in columns:
            return columns[name]
        raise AttributeError(name)

    def plot(self, file: str | Path, signals: list[str | list[str]] | None = None):
        """Write a plot to `file`: a panel per entry of `signals` (a name, a list of names
        or "a,b" overlaid), by default the first distinct columns; units and the title
        from the model. Returns what was drawn (compiler.plot.Drawn)."""
        from dynco.compiler.plot import model_signals, parse_panels, plot
        panels = parse_panels([s if isinstance(s, str) else ",".join(s) for s in signals]
                              ) if signals else None
        name, units = model_signals(self.model) if self.model is not None else ("", {})
        return plot(self, Path(file), title=name, panels=panels, units=units)


class SimulationFailed(DyncoError):
    """The solver stopped; `partial` holds the rows computed before it did."""

    exit_status = 3

    def __init__(self, message: str, partial: SimulationResult | None):
        super().__init__(message, SourceLoc("simulation"))
        self.partial = partial

    def render(self) -> str:
        return self.message


class OutputFailed(DyncoError):
    """The executable could not write its CSV (or ran out of memory): not a solver failure."""

    exit_status = 1

    def render(self) -> str:
        return self.message


EXIT_OUTPUT = 1
EXIT_USAGE = 2
"""The executable's exit statuses (runtime_c/dy_cvode_main.c); 3 is SimulationFailed."""


def build_model(model, progress: Progress | None = None, library: bool = False,
                timings: Timings | None = None, linear_solver: str | None = None) -> Path:
    """The simulation executable of `model` (a file path or a dsl.Model), cached; with
    `library` its shared library instead (runtime_c/dy_library.h); the time of each phase
    into `timings`. KLU asked for (`linear_solver` or the model's experiment) and not in
    the build is an error."""
    built, asked, where = _built(model, progress, library, timings)
    if "klu" in (linear_solver, asked):
        check_klu_linked(built, where if asked == "klu" else SourceLoc("--linear-solver"))
    return built


def _built(model, progress: Progress | None, library: bool, timings: Timings | None
           ) -> tuple[Path, str | None, SourceLoc]:
    """The build, the linear solver its model's experiment asks for (None on a cache hit)
    and where the model is."""
    say = progress or (lambda _msg: None)
    target = LIBRARY_TARGET if library else TARGET
    if isinstance(model, (str, os.PathLike)):
        path = Path(model)
        if not path.is_file():
            raise DyncoError(f"model file {str(path)!r} not found", SourceLoc(str(path)))
        with timed(timings, "cache lookup"):
            hit = cache.lookup(path, target)
        if hit is not None:
            for warning in cache.recorded_warnings(path, target):
                sys.stderr.write(warning + "\n")
            return hit, None, SourceLoc(str(path))
    from dynco.compiler.pipeline import read, run
    from dynco.compiler.targets.simulation import generate
    started = _time.perf_counter()
    model_ir = read(model, timings)
    say(f"deriving {model_ir.name}")
    products = run(model_ir, target=generate, progress=progress, timings=timings)
    warnings = tuple(warning.render() for warning in products.system.warnings)
    for warning in warnings:
        sys.stderr.write(warning + "\n")
    code = products.code
    say(f"compiling {code.stem} ({_time.perf_counter() - started:.2f} s to derive)")
    asked = products.system.experiment.linear_solver
    if asked == "klu":
        require_klu(model_ir.loc)
    build = build_library if library else build_executable
    with heartbeat(progress, f"compiling {code.stem}"), timed(timings, "gcc"):
        built = build(code.stem, code.files, code.runtime)
    if model_ir.sources and isinstance(model, (str, os.PathLike)):
        cache.record(model, target, model_ir.sources, model_ir.resolutions, built, warnings,
                     (products.system.name, products.system.signal_units))
    return built, asked, model_ir.loc


def run_arguments(stop_time: float | None = None, params: dict | None = None,
                  rtol: float | None = None, atol: float | None = None,
                  output_interval: float | None = None, outputs_only: bool = False,
                  max_rows: int | None = None, linear_solver: str | None = None,
                  solver: str | None = None) -> list[str]:
    """Command-line flags of the simulation executable for these settings."""
    args: list[str] = ["--outputs-only"] if outputs_only else []
    if solver is not None:
        if solver not in METHODS:
            raise DyncoError(f"--solver must be {', '.join(METHODS[:-1])} or {METHODS[-1]}, "
                             f"got {solver!r}", SourceLoc("simulate"))
        args.append(f"--{solver}")
    if linear_solver is not None:
        args += ["--linear-solver", linear_solver]
    if max_rows is not None:
        args += ["--max-rows", str(int(max_rows))]
    for flag, value in (("--stop-time", stop_time), ("--rtol", rtol), ("--atol", atol),
                        ("--output-interval", output_interval)):
        if value is not None:
            args += [flag, repr(float(value))]
    for name, value in (params or {}).items():
        args += ["--param", f"{name}={float(value)!r}"]
    return args


def simulate_to_file(model, output: str | Path, stop_time: float | None = None,
                     params: dict | None = None, rtol: float | None = None,
                     atol: float | None = None, output_interval: float | None = None,
                     progress: Progress | None = None, outputs_only: bool = False,
                     max_rows: int | None = None, linear_solver: str | None = None,
                     timings: Timings | None = None, solver: str | None = None) -> None:
    """Build (or reuse) the executable and run it, writing the CSV to `output`."""
    if linear_solver == "klu":
        require_klu(SourceLoc("--linear-solver"))
    executable = build_model(model, progress, timings=timings, linear_solver=linear_solver)
    args = run_arguments(stop_time, params, rtol, atol, output_interval, outputs_only,
                         max_rows, linear_solver, solver)
    with timed(timings, "run"):
        done = subprocess.run([str(executable), *args, "--output", str(output)],
                              capture_output=True, text=True)
    check_status(done.returncode, done.stderr, str(output))


def check_status(status: int, messages: str, output: str) -> None:
    """Raise what the executable's (or the library's) exit status means; on success pass
    its warnings on to stderr."""
    if status == EXIT_USAGE:
        message, _, hint = messages.strip().removeprefix("dynco: ").partition("\n  hint: ")
        raise DyncoError(message, SourceLoc("simulate"), hint or None)
    if status == EXIT_OUTPUT:
        raise OutputFailed(messages.strip(), SourceLoc(output))
    if status != 0:
        raise SimulationFailed(messages.strip(), None)
    if messages:
        sys.stderr.write(messages if messages.endswith("\n") else messages + "\n")


def simulate(model, stop_time: float | None = None, params: dict | None = None,
             rtol: float | None = None, atol: float | None = None,
             output_interval: float | None = None, output: str | Path | None = None,
             progress: Progress | None = None, outputs_only: bool = False,
             max_rows: int | None = None, linear_solver: str | None = None,
             solver: str | None = None) -> SimulationResult:
    """Simulate and read the result; on a solver failure the exception holds the rows so far.
    `outputs_only` writes just the model's outputs, not every state and variable; a run
    writing more than `max_rows` rows (default 10^7) is refused before it starts;
    `linear_solver` ("auto", "dense", "band", "klu") and `solver` ("bdf", "adams", "erk",
    "auto") override the model's experiment.
    Without `output` the run is in this process, through the model's shared library."""
    if output is None:
        result = _simulate_in_process(model, stop_time, params, rtol, atol, output_interval,
                                      progress, outputs_only, max_rows, linear_solver, solver)
        result.model = model
        return result
    import tempfile  # a run to a file only
    with tempfile.TemporaryDirectory() as tmp:
        csv = Path(output) if output else Path(tmp) / "result.csv"
        try:
            simulate_to_file(model, csv, stop_time, params, rtol, atol, output_interval,
                             progress, outputs_only, max_rows, linear_solver, solver=solver)
        except SimulationFailed as exc:
            exc.partial = read_csv(csv) if csv.is_file() and csv.stat().st_size else None
            raise
        result = read_csv(csv)
        result.model = model
        return result


def load_library(model, progress: Progress | None = None, linear_solver: str | None = None):
    """The model's shared library (compiler/library.py), built if needed and loaded."""
    from dynco.compiler import library
    if linear_solver == "klu":
        require_klu(SourceLoc("linear_solver"))
    return library.load(build_model(model, progress, library=True,
                                    linear_solver=linear_solver))


def parameter_slots(lib, params: dict | None) -> dict[int, float]:
    """The slots of p that these names set, by the executable's --param rule."""
    slots = {}
    for name, value in (params or {}).items():
        slot = lib.slot(name)
        if isinstance(slot, str):
            check_status(EXIT_USAGE, slot, "simulate")
        slots[slot] = float(value)
    return slots


def _simulate_in_process(model, stop_time, params, rtol, atol, output_interval, progress,
                         outputs_only, max_rows, linear_solver, solver) -> SimulationResult:
    lib = load_library(model, progress, linear_solver)
    p = lib.parameters(parameter_slots(lib, params))
    options = lib.options(stop_time, rtol, atol, output_interval, outputs_only, max_rows,
                          linear_solver, solver)
    if isinstance(options, str):
        check_status(EXIT_USAGE, options, "simulate")
    run = lib.run(options, p)
    result = SimulationResult(run.rows[:, 0], {n: run.rows[:, i + 1]
                                               for i, n in enumerate(run.names)})
    try:
        check_status(run.status, run.message, "simulate")
    except SimulationFailed as exc:
        exc.partial = result if len(result.time) else None
        raise
    return result


def read_csv(path: str | Path) -> SimulationResult:
    import numpy as np
    with open(path) as handle:
        names = handle.readline().strip().split(",")
        data = np.loadtxt(handle, delimiter=",", ndmin=2)
    if data.size == 0:
        data = np.empty((0, len(names)))
    return SimulationResult(data[:, 0], {n: data[:, i] for i, n in enumerate(names) if i})
