"""build: GeneratedCode -> executable, with the system C compiler and SUNDIALS.

Builds are cached by the content of everything that goes into them, so an
unchanged model never calls the compiler twice. This module imports no sympy:
a cache hit must stay cheap.
"""
from __future__ import annotations

import hashlib
import os
import re
import shutil
import subprocess
import tempfile
from dataclasses import dataclass
from pathlib import Path

from dynco.dsl.source import DyncoError, SourceLoc

C_FLAGS = ("-std=c99", "-O2", "-Wall", "-Wextra", "-pedantic")
CVODE_LIBS = ("sundials_cvode", "sundials_nvecserial", "sundials_sunmatrixdense",
              "sundials_sunlinsoldense")
RUNTIME_HEADERS = ("dy_model.h", "dy_csv.h", "dy_dense.h")


@dataclass(frozen=True)
class Sundials:
    include: Path
    lib: Path
    major: int

    def link_args(self) -> list[str]:
        libs = list(CVODE_LIBS) + (["sundials_core"] if self.major >= 7 else [])
        if all((self.lib / f"lib{name}.a").is_file() for name in libs):
            # static SUNDIALS saves the dynamic loader's work at every start
            return [str(self.lib / f"lib{name}.a") for name in libs] + ["-lm"]
        return [f"-L{self.lib}", f"-Wl,-rpath,{self.lib}"] + [f"-l{n}" for n in libs] + ["-lm"]


def cache_root() -> Path:
    """Where builds are kept: $DYNCO_CACHE_DIR, else ~/.cache/dynco."""
    env = os.environ.get("DYNCO_CACHE_DIR")
    return Path(env) if env else Path.home() / ".cache" / "dynco"


PACKAGE_ROOT = Path(__file__).resolve().parent.parent
"""The folder holding compiler/, dsl/ and runtime_c/ (the repository, or site-packages/dynco)."""


def runtime_dir() -> Path:
    return PACKAGE_ROOT / "runtime_c"


def find_sundials() -> Sundials:
    """SUNDIALS from $SUNDIALS_DIR or the standard prefixes."""
    prefixes = [Path(os.environ["SUNDIALS_DIR"])] if os.environ.get("SUNDIALS_DIR") else []
    prefixes += [Path("/usr/local"), Path("/usr"), Path("/opt/sundials")]
    for prefix in prefixes:
        config = prefix / "include" / "sundials" / "sundials_config.h"
        if (prefix / "include" / "cvode" / "cvode.h").is_file() and config.is_file():
            match = re.search(r"SUNDIALS_VERSION_MAJOR\s+(\d+)", config.read_text())
            major = int(match.group(1)) if match else 6
            return Sundials(prefix / "include", _lib_dir(prefix), major)
    raise DyncoError("SUNDIALS (CVODE) was not found", SourceLoc("dynco"),
                     "install it with `sudo apt-get install libsundials-dev`, or set "
                     "SUNDIALS_DIR to its install prefix")


def _lib_dir(prefix: Path) -> Path:
    for candidate in (prefix / "lib" / "x86_64-linux-gnu", prefix / "lib" / "aarch64-linux-gnu",
                      prefix / "lib64", prefix / "lib"):
        if any(candidate.glob("libsundials_cvode.*")):
            return candidate
    return prefix / "lib"


def compiler() -> str:
    return os.environ.get("CC") or shutil.which("cc") or shutil.which("gcc") or "cc"


def build_executable(stem: str, files: dict[str, str], runtime: tuple[str, ...]) -> Path:
    """The cached executable for these sources, compiling only on a cache miss."""
    sundials = find_sundials()
    rt = runtime_dir()
    runtime_files = {name: (rt / name).read_text() for name in runtime + RUNTIME_HEADERS}
    command_tail = [*C_FLAGS, f"-I{sundials.include}", *sundials.link_args()]
    sources = [n for n in list(files) + list(runtime) if n.endswith(".c")]
    return _cached_compile(stem, {**files, **runtime_files}, command_tail, lambda work: [
        compiler(), *C_FLAGS, f"-I{work}", f"-I{sundials.include}", "-o", str(work / stem),
        *[str(work / s) for s in sources], *sundials.link_args()])


def build_embedded_host(stem: str, files: dict[str, str], runtime_headers: tuple[str, ...]
                        ) -> Path:
    """The cached host test harness `<stem>_host` of an embedded target."""
    rt = runtime_dir()
    headers = {name: (rt / name).read_text() for name in runtime_headers}
    sources = [n for n in files if n.endswith(".c")]
    name = f"{stem}_host"
    return _cached_compile(name, {**files, **headers}, C_FLAGS, lambda work: [
        compiler(), *C_FLAGS, f"-I{work}", "-o", str(work / name),
        *[str(work / s) for s in sources], "-lm"])


def _cached_compile(name: str, files: dict[str, str], flags, command) -> Path:
    """Write `files` into a fresh folder, run `command(folder)` to build `name` there, and
    keep the folder in the cache under the digest of the files and flags."""
    key = _digest({**files, "#cc": compiler(), "#flags": " ".join(flags)})
    target = cache_root() / "builds" / key
    executable = target / name
    if executable.is_file():
        return executable
    target.parent.mkdir(parents=True, exist_ok=True)
    work = Path(tempfile.mkdtemp(prefix=f".{key}-", dir=target.parent))
    try:
        for file_name, text in files.items():
            (work / file_name).write_text(text)
        _run_compiler(command(work), name)
        try:
            os.replace(work, target)
        except OSError:  # another process finished the same build first
            shutil.rmtree(work, ignore_errors=True)
    except BaseException:
        shutil.rmtree(work, ignore_errors=True)
        raise
    return executable


def _run_compiler(command: list[str], stem: str) -> None:
    try:
        done = subprocess.run(command, capture_output=True, text=True)
    except OSError as exc:
        raise DyncoError(f"cannot run the C compiler: {exc}", SourceLoc("dynco"),
                         "install gcc, or set CC") from None
    if done.returncode != 0 or done.stderr.strip():
        raise DyncoError(f"the C compiler rejected the generated code for {stem} "
                         f"(a bug in dynco):\n{done.stderr.strip()}", SourceLoc("dynco"),
                         "please report it with the model file")


def export(executable: Path, out_dir: Path) -> Path:
    """Copy a build (sources and executable) into `out_dir`, replacing it as a whole."""
    out_dir = out_dir.resolve()
    out_dir.parent.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(prefix=f".{out_dir.name}-", dir=out_dir.parent))
    for item in executable.parent.iterdir():
        shutil.copy2(item, staging / item.name)
    if out_dir.exists():
        shutil.rmtree(out_dir)
    os.replace(staging, out_dir)
    return out_dir / executable.name


def _digest(parts: dict[str, str]) -> str:
    h = hashlib.sha256()
    for name in sorted(parts):
        h.update(name.encode() + b"\0" + parts[name].encode() + b"\0")
    return h.hexdigest()[:32]


def file_digest(path: str | Path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()
