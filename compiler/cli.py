"""The `dynco` command: check, build and simulate model files."""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from dynco.compiler.numbers import decimal_number, number_range
from dynco.compiler.targets.embedded.cli import add_embedded_arguments, build_embedded_command
from dynco.compiler.targets.fmu.cli import add_fmu_arguments, build_fmu_command
from dynco.dsl.ir.solvers import LINEAR_SOLVERS, METHODS
from dynco.dsl.source import DyncoError, SourceLoc

EXIT_USER_ERROR = 2
EXIT_CLAIM_FAILED = 1
"""dynco analyze: a model's claimed Lyapunov certificate is not established."""
EXIT_INTERNAL_ERROR = 70


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    try:
        return args.run(args)
    except DyncoError as exc:
        if args.debug:
            raise
        print(exc.render(), file=sys.stderr)
        return getattr(exc, "exit_status", EXIT_USER_ERROR)
    except KeyboardInterrupt:
        return 130
    except Exception as exc:  # a bug in dynco: say so in one line, keep the traceback for --debug
        if args.debug:
            raise
        print(f"dynco: internal error: {type(exc).__name__}: {exc}\n"
              "  hint: this is a bug in dynco; run again with --debug and report the traceback",
              file=sys.stderr)
        return EXIT_INTERNAL_ERROR


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="dynco", description=__doc__)
    parser.add_argument("--debug", action="store_true", help="show tracebacks")
    sub = parser.add_subparsers(dest="command", required=True)

    check = sub.add_parser("check", help="parse, flatten and unit-check; print a summary")
    check.add_argument("model")
    check.set_defaults(run=_check)

    build = sub.add_parser("build", help="generate C and compile the simulation executable")
    build.add_argument("model")
    build.add_argument("-o", "--output-dir", type=Path, help="directory for sources and executable")
    add_embedded_arguments(build)
    add_fmu_arguments(build)
    build.set_defaults(run=_build)

    sim = sub.add_parser("simulate", help="build (cached) and run; write CSV and a plot")
    sim.add_argument("model")
    sim.add_argument("--stop-time", type=decimal_number)
    sim.add_argument("--rtol", type=decimal_number)
    sim.add_argument("--atol", type=decimal_number)
    sim.add_argument("--output-interval", type=decimal_number)
    sim.add_argument("--param", action="append", default=[], metavar="NAME=VALUE")
    sim.add_argument("--output", type=Path, metavar="FILE.csv",
                     help="CSV file (default: <model>.csv beside the current directory)")
    sim.add_argument("--plot", type=Path, metavar="FILE.png")
    sim.add_argument("--plot-signals", action="append", default=[], metavar="A[,B...]",
                     help="with --plot: a panel of these signals (commas overlay them in "
                     "one panel; repeat the flag for more panels)")
    sim.add_argument("--outputs-only", action="store_true",
                     help="write only the model's outputs, not every state and variable")
    sim.add_argument("--max-rows", type=int, metavar="N",
                     help="refuse a run that would write more rows (default 10^7)")
    sim.add_argument("--linear-solver", choices=LINEAR_SOLVERS,
                     help="the Newton iteration's linear solver (default: the experiment's, "
                     "else auto: by size and sparsity)")
    sim.add_argument("--solver", choices=METHODS,
                     help="the integrator (default: the experiment's solver)")
    sim.set_defaults(run=_simulate)

    analyze = sub.add_parser("analyze", help="operating point, linearisation, stability limits, "
                             "Lyapunov certificates (docs/analysis.md)")
    analyze.add_argument("model")
    analyze.add_argument("--json", action="store_true", help="print the report as JSON")
    analyze.add_argument("--param", action="append", default=[], metavar="NAME=VALUE")
    analyze.add_argument("--at", metavar="POINT", help="a named operating point of the model")
    analyze.add_argument("--time", type=decimal_number,
                         help="the frozen time of the linearisation")
    analyze.add_argument("--linearise", action="store_true",
                         help="linearise (the default when no other analysis is asked for)")
    analyze.add_argument("--stability-limit", metavar="PARAM",
                         help="the range of PARAM over which the linearisation is stable")
    analyze.add_argument("--time-budget", type=decimal_number, metavar="SECONDS",
                         default=120.0, help="with --stability-limit: the most a numeric "
                         "search may take (default 120 s)")
    analyze.add_argument("--stability-range", type=_stability_range, metavar="LO:HI",
                         help="with --stability-limit: look for the limits between LO and HI "
                         "only (default: 8 decades either side of the nominal value)")
    analyze.add_argument("--lyapunov", action="store_true",
                         help="check the model's lyapunov section (the default when it has one)")
    analyze.add_argument("--auto", action="store_true",
                         help="solve A^T P + P A = -I for a quadratic Lyapunov function")
    analyze.add_argument("--sample-time", type=decimal_number, metavar="T",
                         help="with --auto: the loop sampled every T s (A_d = exp(A T))")
    analyze.add_argument("--regressor", action="store_true",
                         help="write the equations as Y phi in the unknown parameters")
    analyze.add_argument("--unknown", metavar="P1,P2", help="with --regressor: the unknowns")
    analyze.add_argument("--inputs", metavar="U1,U2", help="the linearisation's inputs "
                         "(unconnected inputs; default: all of them)")
    analyze.add_argument("--outputs", metavar="Y1,Y2", help="the linearisation's outputs "
                         "(top-level outputs or states; default: the top-level outputs)")
    analyze.add_argument("--plot", nargs=2, metavar=("bode|step|poles", "FILE.png"),
                         action="append", default=[], help="plot the linearisation "
                         "(repeatable): Bode diagram, step response or pole map")
    analyze.add_argument("--hz", action="store_true",
                         help="with --plot bode: frequency in Hz (default rad/s)")
    analyze.add_argument("--frf", nargs="?", const="", metavar="LOW:HIGH[:N]",
                         help="frequency response of the linearisation (magnitude, phase) "
                         "over a band in rad/s, or Hz with --hz; bare: from the poles")
    analyze.add_argument("--lyapunov-exponents", action="store_true",
                         help="the flow's Lyapunov exponents from its variational equations, "
                         "by Householder QR (docs/analysis.md)")
    analyze.add_argument("--duration", type=decimal_number, default=1000.0, metavar="T",
                         help="with --lyapunov-exponents: the averaging time (default 1000)")
    analyze.add_argument("--reorthonormalise-every", type=decimal_number, default=1.0,
                         metavar="DT", help="with --lyapunov-exponents: the interval of "
                         "each tangent map (default 1)")
    analyze.add_argument("--transient", type=decimal_number, default=0.0, metavar="T0",
                         help="with --lyapunov-exponents: the time run first and discarded")
    analyze.set_defaults(run=_analyze)
    sweep = _sweep_parser(sub)
    for command in (build, sim):
        command.add_argument("--timings", action="store_true",
                             help="print the time of each phase (read ... gcc, run) on stderr")
    for command in (check, build, sim, analyze, sweep):
        command.add_argument("--debug", action="store_true", default=argparse.SUPPRESS,
                             help=argparse.SUPPRESS)
    return parser


def _sweep_parser(sub) -> argparse.ArgumentParser:
    sweep = sub.add_parser("sweep", help="run a model over a parameter grid or random samples, "
                           "on local processes or Dask (docs/sweeps.md)")
    sweep.add_argument("model")
    sweep.add_argument("--param", action="append", default=[], required=True,
                       metavar="NAME=START:STOP:N", help="a swept parameter: N values from "
                       "START to STOP, or NAME=V1,V2,...; with --samples NAME=A:B (repeatable)")
    sweep.add_argument("--samples", type=int, metavar="N", help="N random runs instead of the "
                       "grid, each parameter drawn from --distribution")
    sweep.add_argument("--distribution", choices=("uniform", "normal"), default="uniform",
                       help="uniform: NAME=LOW:HIGH; normal: NAME=MEAN:SD")
    sweep.add_argument("--seed", type=int, help="of the random samples")
    for flag in ("--stop-time", "--rtol", "--atol", "--output-interval"):
        sweep.add_argument(flag, type=decimal_number)
    sweep.add_argument("--solver", choices=METHODS,
                       help="the integrator of every run (default: the experiment's solver)")
    sweep.add_argument("--linear-solver", choices=LINEAR_SOLVERS,
                       help="the Newton iteration's linear solver of every run (default: the "
                       "experiment's, else auto: by size and sparsity)")
    sweep.add_argument("--output", type=Path, metavar="FILE.csv|FILE.parquet",
                       help="the table (default: <model>-sweep.csv)")
    where = sweep.add_mutually_exclusive_group()
    where.add_argument("--workers", type=int, metavar="N",
                       help="local processes (default: one per core)")
    where.add_argument("--scheduler", metavar="ADDRESS",
                       help="a Dask distributed scheduler, e.g. tcp://127.0.0.1:8786")
    sweep.add_argument("--keep-runs", type=Path, metavar="DIR",
                       help="keep every run's CSV in DIR (its path in the table)")
    sweep.add_argument("--plot", type=Path, metavar="FILE.png", help="a summary plot")
    sweep.set_defaults(run=_sweep)
    return sweep


def _sweep(args) -> int:
    from dynco.compiler.sweeps import failures, plot_table, sweep
    output = args.output or Path(Path(args.model).stem + "-sweep.csv")
    table = sweep(args.model, args.param, samples=args.samples,
                  distribution=args.distribution, seed=args.seed, stop_time=args.stop_time,
                  rtol=args.rtol, atol=args.atol, output_interval=args.output_interval,
                  workers=args.workers, scheduler=args.scheduler, keep_runs=args.keep_runs,
                  output=output, progress=True, solver=args.solver,
                  linear_solver=args.linear_solver)
    failed = failures(table)
    for line in failed:
        _progress(f"failed: {line}")
    _progress(f"{len(table)} runs, {len(failed)} failed; wrote {output}")
    if args.plot:
        _make_folder(args.plot.parent)
        plot_table(table, args.plot, title=f"{Path(args.model).stem}: sweep of {len(table)} runs")
        _progress(f"wrote {args.plot}")
    return 0


def _progress(message: str) -> None:
    print(f"dynco: {message}", file=sys.stderr, flush=True)


def _check(args) -> int:
    from dynco.compiler.pipeline import run
    products = run(args.model, through="structure", progress=_progress)
    flat, ode = products.flat, products.system
    for warning in ode.warnings:
        print(warning.render(), file=sys.stderr)
    free = [p for p in ode.parameters if p.free]
    print(f"model {flat.name}: {len(ode.states)} states, {len(flat.equations)} equations, "
          f"{len(flat.variables)} variables, {len(free)} parameters "
          f"(+{len(ode.parameters) - len(free)} computed), units consistent")
    print("states:     " + ", ".join(s.name + _unit(s.unit) for s in ode.states))
    if ode.implicit is not None:
        dae = ode.implicit
        print(f"solver:     IDA, a DAE in {len(dae.unknowns)} unknowns, differential: "
              + (", ".join(u.name for u in dae.unknowns[:len(dae.derivatives)]) or "none"))
    print("parameters: " + ", ".join(f"{p.name}={float(p.value):g}{_unit(p.unit)}" for p in free))
    print("outputs:    " + (", ".join(flat.outputs) or "(none)"))
    if ode.events or ode.discrete_variables:
        timed = sum(1 for e in ode.events if e.time is not None)
        print(f"events:     {len(ode.events) - timed} state, {timed} time; discrete "
              "variables: " + (", ".join(v.name for v in ode.discrete_variables) or "(none)"))
    for loop in ode.torn_blocks:
        print(f"loop:       {', '.join(loop.labels)} (nonlinear), torn at "
              f"{', '.join(str(z) for z in loop.tearing)}: Newton's method at run time")
    return 0


def _timings(args):
    """A Timings to record into when --timings is given (imported only then)."""
    if not args.timings:
        return None
    from dynco.compiler.timings import Timings
    return Timings()


def _print_timings(timings) -> None:
    if timings is not None:
        print(timings.render(), file=sys.stderr)


def _unit(unit: str | None) -> str:
    return f" [{unit}]" if unit else ""


def _build(args) -> int:
    if args.target == "embedded":
        return build_embedded_command(args, _progress)
    if args.target == "fmu":
        return build_fmu_command(args, _progress)
    from dynco.compiler.api import build_model
    from dynco.compiler.output_dir import check_writable, publish
    if args.output_dir:
        check_writable(args.output_dir)
    timings = _timings(args)
    executable = build_model(args.model, _progress, timings=timings)
    _print_timings(timings)
    out_dir = args.output_dir or Path("build") / executable.name
    publish(out_dir, {item.name: item for item in executable.parent.iterdir()})
    print(out_dir / executable.name)
    return 0


def _simulate(args) -> int:
    from dynco.compiler.api import simulate_to_file
    if args.plot_signals and not args.plot:
        raise DyncoError("--plot-signals chooses what --plot draws, and --plot is missing",
                         SourceLoc("--plot-signals"), "add --plot FILE.png")
    params = dict(_param(text) for text in args.param)
    output = args.output or Path(Path(args.model).stem + ".csv")
    _make_folder(output.parent)
    timings = _timings(args)
    simulate_to_file(args.model, output, stop_time=args.stop_time, params=params,
                     rtol=args.rtol, atol=args.atol, output_interval=args.output_interval,
                     progress=_progress, outputs_only=args.outputs_only,
                     max_rows=args.max_rows, linear_solver=args.linear_solver,
                     timings=timings, solver=args.solver)
    _print_timings(timings)
    _progress(f"wrote {output}")
    if args.plot:
        from dynco.compiler.api import read_csv
        from dynco.compiler.plot import model_signals, parse_panels, plot
        _make_folder(args.plot.parent)
        name, units = model_signals(args.model)
        plot(read_csv(output), args.plot, title=name, panels=parse_panels(args.plot_signals),
             units=units)
        _progress(f"wrote {args.plot}")
    return 0


def _analyze(args) -> int:
    import json
    if args.lyapunov_exponents:
        return _lyapunov_exponents(args)

    from dynco.compiler.analysis.api import analyze
    kinds = [kind for kind, _ in args.plot]
    if kinds:
        from dynco.compiler.analysis.plot import check_kinds
        check_kinds(kinds)
    report = analyze(args.model, params=dict(_param(text) for text in args.param), at=args.at,
                     time=args.time, linearise=args.linearise or _plot_needs_linearising(args),
                     inputs=args.inputs, outputs=args.outputs,
                     stability_limit=args.stability_limit, time_budget=args.time_budget,
                     lyapunov=args.lyapunov, auto=args.auto, sample_time=args.sample_time,
                     regressor=args.regressor, unknown=args.unknown, progress=_progress,
                     frf=_frf_band(args), stability_range=args.stability_range)
    print(json.dumps(report.to_json(), indent=2) if args.json else report.to_text(), end="",
          flush=True)
    for kind, file in args.plot:
        from dynco.compiler.analysis.plot import plot_linearisation
        _make_folder(Path(file).parent)
        plot_linearisation(report.linearisation, kind, Path(file), hz=args.hz,
                           response=report.frf)
        _progress(f"wrote {file}")
    return 0 if report.claims_hold else EXIT_CLAIM_FAILED


def _stability_range(text: str) -> tuple[float, float]:
    """--stability-range LO:HI -> (LO, HI)."""
    try:
        return number_range(text)
    except ValueError as error:
        raise argparse.ArgumentTypeError(str(error)) from None


def _frf_band(args):
    if args.frf is None:
        return None
    from dynco.compiler.analysis.frf import parse_band
    return parse_band(args.frf, hz=args.hz)


def _lyapunov_exponents(args) -> int:
    import json

    from dynco.compiler.analysis.lyapunov_exponents import lyapunov_exponents
    result = lyapunov_exponents(args.model, duration=args.duration,
                                interval=args.reorthonormalise_every, transient=args.transient,
                                params=dict(_param(text) for text in args.param),
                                progress=_progress)
    print(json.dumps(result.to_json(), indent=2) if args.json else result.to_text(), end="",
          flush=True)
    return 0


def _plot_needs_linearising(args) -> bool:
    """--plot with analyses that do not linearise (the default does, so do --auto and
    --stability-limit) asks for the linearisation as well."""
    return bool(args.plot) and bool(args.regressor or args.lyapunov)


def _make_folder(folder: Path) -> None:
    from dynco.compiler.api import OutputFailed
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputFailed(f"dynco: cannot write into '{folder}': {exc.strerror}",
                           SourceLoc(str(folder))) from None


def _param(text: str) -> tuple[str, float]:
    name, sep, value = text.partition("=")
    try:
        if not sep:
            raise ValueError
        return name.strip(), decimal_number(value)
    except ValueError:
        raise DyncoError(f"cannot read --param {text!r}: the value must be a finite decimal "
                         "number", hint="write --param NAME=VALUE, e.g. --param "
                         "ctrl.P=4e-3") from None


if __name__ == "__main__":
    sys.exit(main())
