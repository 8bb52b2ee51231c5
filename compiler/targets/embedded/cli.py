"""The embedded options of `dynco build` (kept apart from cli.py; no sympy at import)."""
from __future__ import annotations

import argparse
from pathlib import Path

from dynco.dsl.ir.embedded import METHODS, REALS


def add_embedded_arguments(build: argparse.ArgumentParser) -> None:
    build.add_argument("--target", choices=("simulation", "embedded", "fmu"),
                       default="simulation", help="simulation: CVODE executable (default); "
                       "embedded: fixed-step C loop; fmu: an FMI 2.0 or 3.0 FMU")
    group = build.add_argument_group("embedded target (defaults: the model's embedded: section)")
    group.add_argument("--method", choices=METHODS)
    group.add_argument("--dt", metavar="H", help="step in s; a constant expression such as 1/3000")
    group.add_argument("--real", choices=REALS)
    group.add_argument("--newton-iterations", type=int, metavar="N",
                       help="Newton steps per implicit Euler step (fixed)")
    group.add_argument("--implicit", metavar="STATE,...",
                       help="linearly-implicit-euler: the states solved implicitly")
    group.add_argument("--strict", action="store_true",
                       help="fail when the step is unstable at the start point")


def given_options(args) -> dict:
    """The embedded loop's options given on the command line (None: not given)."""
    from dynco.dsl.expr import evaluate_constant
    from dynco.dsl.source import SourceLoc
    dt = evaluate_constant(args.dt, SourceLoc("--dt")) if args.dt is not None else None
    implicit = [n.strip() for n in args.implicit.split(",") if n.strip()] \
        if args.implicit is not None else None
    return dict(method=args.method, dt=dt, real=args.real,
                newton_iterations=args.newton_iterations, implicit=implicit)


def build_embedded_command(args, progress) -> int:
    from dynco.compiler.targets.embedded.build import build_embedded
    out_dir = args.output_dir or Path("build") / f"{Path(args.model).stem}_embedded"
    result = build_embedded(args.model, out_dir, progress, strict=args.strict,
                            **given_options(args))
    progress(f"wrote {', '.join(sorted(result.code.files))}, {result.code.stem}_cost.txt")
    print(result.out_dir)
    return 0
