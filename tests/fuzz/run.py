"""The fuzz campaign: mutants of every shipped model file, each checked in a forked child.

    python -m tests.fuzz.run -n 10000 [--jobs 2] [--seed 0] [--keep DIR]

Prints counts by outcome, by cause and by strategy; exits 1 on any crash, hang, memory
blow-up or unlocated error.
"""
from __future__ import annotations

import argparse
import random
import shutil
import sys
import tempfile
import time
from collections import Counter
from dataclasses import dataclass
from pathlib import Path

from tests.fuzz.mutations import REPO, mutate, seed_files
from tests.fuzz.runner import FAILURES, OUTCOMES, TIME_LIMIT, Result, mirror, start_check, warm_up


@dataclass(frozen=True)
class Case:
    path: Path
    seed: Path
    strategies: tuple[str, ...]
    data: bytes


def make_cases(root: Path, count: int, seed: int) -> list[Case]:
    """`count` mutants, written beside their seed in the mirrored tree under `root`."""
    seeds = seed_files()
    cases = []
    for i in range(count):
        rng = random.Random(seed * 1_000_003 + i)
        original = seeds[i % len(seeds)]
        data, names = mutate(rng, original.read_bytes())
        path = root / original.relative_to(REPO).parent / f"fuzz_{i:05d}.yaml"
        path.write_bytes(data)
        cases.append(Case(path, original, tuple(names), data))
    return cases


def run_cases(cases: list[Case], jobs: int, time_limit: float = TIME_LIMIT,
              progress: bool = False) -> list[tuple[Case, Result]]:
    results: list[tuple[Case, Result]] = []
    pending = list(reversed(cases))
    running = []
    while pending or running:
        while pending and len(running) < jobs:
            case = pending.pop()
            running.append((case, start_check(case.path, time_limit)))
        still = []
        for case, child in running:
            result = child.poll()
            if result is None:
                still.append((case, child))
            else:
                results.append((case, result))
                if progress and len(results) % 1000 == 0:
                    print(f"{len(results)} of {len(cases)} files checked", file=sys.stderr)
        running = still
        time.sleep(0.002)
    return results


def run_campaign(count: int, jobs: int, seed: int, time_limit: float = TIME_LIMIT,
                 progress: bool = False) -> list[tuple[Case, Result]]:
    warm_up()
    with tempfile.TemporaryDirectory(prefix="dynco-fuzz-") as tmp:
        cases = make_cases(mirror(Path(tmp)), count, seed)
        return run_cases(cases, jobs, time_limit, progress)


def report(results: list[tuple[Case, Result]], keep: Path | None) -> str:
    outcomes = Counter(result.outcome for _, result in results)
    lines = ["outcome    count"]
    lines += [f"{name:<10} {outcomes.get(name, 0)}" for name in OUTCOMES]
    for outcome in ("located",) + FAILURES:
        causes = Counter(r.cause for _, r in results if r.outcome == outcome)
        if causes:
            lines.append(f"\n{outcome}, by cause:")
            lines += [f"  {n:6d}  {cause}" for cause, n in causes.most_common(40 if outcome
                                                                              != "located" else 25)]
    by_strategy: dict[str, Counter] = {}
    for case, result in results:
        for name in case.strategies:
            by_strategy.setdefault(name, Counter())[result.outcome] += 1
    lines.append("\nby strategy: " + "  ".join(OUTCOMES))
    for name, counts in sorted(by_strategy.items()):
        lines.append(f"  {name:<20} " + " ".join(f"{counts.get(o, 0):5d}" for o in OUTCOMES))
    lines.append("\nslowest files:")
    for case, result in sorted(results, key=lambda item: -item[1].seconds)[:3]:
        lines.append(f"  {result.seconds:5.2f} s  {case.seed.relative_to(REPO)} "
                     f"{'+'.join(case.strategies)}: {result.outcome}")
    failures = [(c, r) for c, r in results if r.outcome in FAILURES]
    if keep is not None and failures:
        keep.mkdir(parents=True, exist_ok=True)
        for case, result in failures:
            kept = keep / f"{result.outcome}_{case.path.name}"
            kept.write_bytes(case.data)
            kept.with_suffix(".txt").write_text(
                f"seed: {case.seed}\nstrategies: {case.strategies}\n{result.message}")
        lines.append(f"failing inputs kept in {keep}/")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("-n", type=int, default=1000, help="number of mutated files")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--time-limit", type=float, default=TIME_LIMIT)
    parser.add_argument("--keep", type=Path, default=REPO / "build" / "fuzz",
                        help="where failing inputs are copied")
    args = parser.parse_args(argv)
    began = time.monotonic()
    results = run_campaign(args.n, args.jobs, args.seed, args.time_limit, progress=True)
    if args.keep.exists():
        shutil.rmtree(args.keep)
    print(report(results, args.keep))
    print(f"{len(results)} files in {time.monotonic() - began:.0f} s")
    return 1 if any(r.outcome in FAILURES for _, r in results) else 0


if __name__ == "__main__":
    sys.exit(main())
