"""The FMU options of `dynco build` (kept apart from cli.py; no sympy at import)."""
from __future__ import annotations

import argparse
from pathlib import Path

from dynco.compiler.targets.embedded.cli import given_options

KIND_CHOICES = {"me": ("me",), "cs": ("cs",), "both": ("me", "cs")}


def add_fmu_arguments(build: argparse.ArgumentParser) -> None:
    group = build.add_argument_group("fmu target (docs/fmu.md)")
    group.add_argument("--fmi", type=int, choices=(2, 3), default=2,
                       help="the FMI version (default 2)")
    group.add_argument("--kind", choices=tuple(KIND_CHOICES), default=None,
                       help="Model Exchange, Co-Simulation (CVODE inside, or the embedded "
                       "fixed-step loop with --method) or both (default; with --method: cs)")


def build_fmu_command(args, progress) -> int:
    from dynco.compiler.targets.fmu.build import build_fmu
    from dynco.compiler.targets.fmu.target import FmuOptions
    from dynco.dsl.source import DyncoError, SourceLoc
    out_dir = args.output_dir or Path("build")
    fixed_step = args.method is not None
    kind = args.kind or ("cs" if fixed_step else "both")
    if fixed_step and kind != "cs":
        raise DyncoError(f"--method {args.method} steps a Co-Simulation FMU on the embedded "
                         f"loop; --kind {kind} asks for Model Exchange, which the importer "
                         "integrates", SourceLoc("--kind"), "use --kind cs with --method")
    embedded = given_options(args) if fixed_step else None
    fmu = build_fmu(args.model, out_dir, progress,
                    FmuOptions(fmi=args.fmi, kinds=KIND_CHOICES[kind]), embedded)
    print(fmu)
    return 0

