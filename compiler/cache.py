"""The model cache: a model file whose sources are unchanged, and whose component names
still resolve to the same files, maps to its executable.

Consulted before anything is parsed, so a re-run of an unchanged model imports
neither sympy nor the compiler stages.
"""
from __future__ import annotations

import functools
import hashlib
import json
import os
from collections.abc import Callable
from pathlib import Path

from dynco.compiler.build import PACKAGE_ROOT, cache_root, file_digest, runtime_dir
from dynco.compiler.scratch import release, rmtree, scratch_dir
from dynco.dsl.resolve import Resolution

SIMULATION = "simulation"
"""The target of the simulation executable's entries (compiler/api.py)."""


def lookup(model_path: str | Path, target: str) -> Path | None:
    """The executable built from this model file and its includes, if still valid."""
    entry = _entry(model_path, target)
    try:
        record = json.loads(entry.read_text())
    except (OSError, ValueError):
        return None
    if record.get("toolchain") != _running_toolchain():
        return None
    for source, digest in record.get("sources", {}).items():
        try:
            if file_digest(source) != digest:
                return None
        except OSError:
            return None
    try:
        resolutions = [Resolution(*r) for r in record["resolutions"]]
    except (KeyError, TypeError):
        return None
    if not all(r.still_holds() for r in resolutions):
        return None
    executable = Path(record.get("executable", ""))
    return executable if executable.is_file() else None


def recorded_warnings(model_path: str | Path, target: str) -> list[str]:
    """The warnings the build of the entry printed (rendered), for a hit to print again."""
    warnings = _recorded(model_path, target, "warnings")
    return [w for w in warnings if isinstance(w, str)] if isinstance(warnings, list) else []


def recorded_signals(model_path: str | Path, target: str
                     ) -> tuple[str, dict[str, str | None]] | None:
    """The model's name and the declared unit of every recorded signal, as the entry's
    build found them (what a plot labels), or None; None too when the entry is out of
    date."""
    if lookup(model_path, target) is None:
        return None
    signals = _recorded(model_path, target, "signals")
    try:
        name, units = signals["name"], signals["units"]
    except (TypeError, KeyError):
        return None
    if not isinstance(name, str) or not isinstance(units, dict):
        return None
    return name, units


def _recorded(model_path: str | Path, target: str, key: str):
    try:
        return json.loads(_entry(model_path, target).read_text()).get(key)
    except (OSError, ValueError, AttributeError):
        return None


def record(model_path: str | Path, target: str, sources: tuple[str, ...],
           resolutions: tuple[Resolution, ...], executable: Path,
           warnings: tuple[str, ...] = (),
           signals: tuple[str, dict[str, str | None]] | None = None) -> None:
    """Remember the executable of this model file, the (rendered) warnings its build
    printed, which every hit prints again, and `signals` (recorded_signals)."""
    entry = _entry(model_path, target)
    entry.parent.mkdir(parents=True, exist_ok=True)
    data = {"toolchain": _running_toolchain(), "executable": str(executable),
            "sources": {str(Path(s).resolve()): file_digest(s) for s in sources},
            "resolutions": [list(r) for r in resolutions], "warnings": list(warnings)}
    if signals is not None:
        data["signals"] = {"name": signals[0], "units": signals[1]}
    tmp = entry.with_suffix(f".{os.getpid()}.tmp")
    tmp.write_text(json.dumps(data))
    os.replace(tmp, entry)


def _entry(model_path: str | Path, target: str) -> Path:
    key = hashlib.sha256(f"{Path(model_path).resolve()}\0{target}".encode()).hexdigest()[:32]
    return cache_root() / "models" / f"{key}.json"


def _toolchain() -> str:
    """A digest of dynco's own code, templates and runtime: a new dynco invalidates old
    entries. By each file's name, size and modification time, not its content: a cache hit
    stats these files instead of reading them (an edit changes the time)."""
    h = hashlib.sha256()
    sources = [(PACKAGE_ROOT / name, (".py", ".j2")) for name in ("compiler", "dsl", "features")]
    for directory, suffixes in [*sources, (runtime_dir(), (".c", ".h"))]:
        for folder, subfolders, names in os.walk(directory):
            subfolders[:] = sorted(d for d in subfolders if d != "__pycache__")
            for name in sorted(n for n in names if n.endswith(suffixes)):
                stat = os.stat(os.path.join(folder, name))
                h.update(f"{name}\0{stat.st_size}\0{stat.st_mtime_ns}\0".encode())
    return h.hexdigest()[:32]


@functools.cache
def _running_toolchain() -> str:
    """The toolchain digest once per process: the dynco running is the one it imported, and
    an in-process run (the shared library) would pay the walk over dynco's files (about a
    millisecond) on every call."""
    return _toolchain()


def complete_folder(name: str, fill: Callable[[Path], object]) -> Path:
    """The cache's folder `name`, filled once by `fill(folder)` in a scratch folder and
    renamed into place, so that a concurrent build never reads it half-written."""
    folder = cache_root() / name
    if folder.is_dir():
        return folder
    work = scratch_dir(cache_root(), f".dynco-{name}-")
    try:
        fill(work)
        release(work)
        os.replace(work, folder)
    except OSError:  # another process filled it first
        rmtree(work, ignore_errors=True)
    except BaseException:
        rmtree(work, ignore_errors=True)
        raise
    return folder
