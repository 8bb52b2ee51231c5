"""build: GeneratedCode -> executable, with the system C compiler and SUNDIALS.

Builds are cached by the content of everything that goes into them, so an
unchanged model never calls the compiler twice. This module imports no sympy:
a cache hit must stay cheap.
"""
from __future__ import annotations

import hashlib
import os
import re
import subprocess
import time
from dataclasses import dataclass
from pathlib import Path

from dynco.compiler.scratch import release, remove_unmarked_leftovers, rmtree, scratch_dir
from dynco.dsl.source import DyncoError, SourceLoc

C_FLAGS = ("-std=c99", "-O2", "-Wall", "-Wextra", "-pedantic")
SOLVER_LIBS = ("sundials_nvecserial", "sundials_sunmatrixdense", "sundials_sunlinsoldense",
               "sundials_sunmatrixband", "sundials_sunlinsolband", "sundials_sunmatrixsparse")
CVODE_LIBS = ("sundials_cvode", "sundials_arkode", *SOLVER_LIBS)
IDA_LIBS = ("sundials_ida", *SOLVER_LIBS)
KLU_LIBS = ("sundials_sunlinsolklu",)
SUITESPARSE_LIBS = ("klu", "amd", "colamd", "btf", "suitesparseconfig")
"""What KLU needs beyond SUNDIALS' wrapper, in link order (libsuitesparse-dev)."""
SUITESPARSE_INCLUDES = (Path("/usr/include/suitesparse"), Path("/usr/include"),
                        Path("/usr/local/include/suitesparse"), Path("/usr/local/include"))
IDA_DRIVER = "dy_ida_main.c"
RUNTIME_LIBRARY = "libdy_runtime.a"
LIBRARY_ENTRY = "dy_library.c"
RUNTIME_PIC_LIBRARY = "libdy_runtime_pic.a"
"""The runtime compiled for the shared library: position-independent, without main."""
PIC_FLAGS = ("-fPIC", "-DDY_LIBRARY")
LIBRARY_FLAGS = ("-shared", *PIC_FLAGS, "-Wl,-Bsymbolic")
"""The shared library (runtime_c/dy_library.h): the drivers without main; -Bsymbolic binds
its own symbols (dy_main_model, ...) inside it when several models' libraries are loaded."""
RUNTIME_HEADERS = ("dy_model.h", "dy_csv.h", "dy_dense.h", "dy_costs.h", "dy_newton.h",
                   "dy_driver.h", "dy_sundials.h", "dy_ode.h", "dy_library.h", "dy_events.h",
                   "dy_noise.h", "dy_table.h", "dy_nvector.h", "dy_delay.h", "dy_delays.h")


@dataclass(frozen=True)
class Sundials:
    include: Path
    lib: Path
    major: int
    mpi: tuple[str, ...] = ()
    """Compile and link flags of MPI, which SUNDIALS 7 built with MPI needs (mpi.h in its
    types, MPI calls in sundials_core)."""
    klu: Path | None = None
    """The folder of klu.h when SUNDIALS has its KLU solver and SuiteSparse is installed."""

    def compile_args(self) -> list[str]:
        klu = [f"-I{self.klu}", "-DDY_HAVE_KLU"] if self.klu else []
        return [f"-I{self.include}", *(f for f in self.mpi if f.startswith("-I")), *klu]

    def link_args(self, solver_libs: tuple[str, ...] = CVODE_LIBS, shared: bool = False
                  ) -> list[str]:
        """`shared`: for a shared library, which links SUNDIALS' shared libraries (its static
        ones are not position-independent)."""
        # each archive before those it calls: KLU's wrapper needs the sparse matrix
        libs = [solver_libs[0], *(KLU_LIBS if self.klu else ()), *solver_libs[1:],
                *(["sundials_core"] if self.major >= 7 else [])]
        mpi = [f for f in self.mpi if not f.startswith("-I")]
        if shared and not all(any(self.lib.glob(f"lib{name}.so*")) for name in libs):
            raise DyncoError(f"SUNDIALS in {self.lib} has no shared libraries, which a run in "
                             "process (the model's shared library) links", SourceLoc("dynco"),
                             "install libsundials-dev, or build SUNDIALS with "
                             "-DBUILD_SHARED_LIBS=ON; simulate(..., output=FILE) runs the "
                             "executable instead")
        libs += list(SUITESPARSE_LIBS) if self.klu else []
        if not shared and all((self.lib / f"lib{name}.a").is_file() for name in libs):
            # static SUNDIALS saves the dynamic loader's work at every start
            return [str(self.lib / f"lib{name}.a") for name in libs] + mpi + ["-lm"]
        return [f"-L{self.lib}", f"-Wl,-rpath,{self.lib}"] + [f"-l{n}" for n in libs] + \
            mpi + ["-lm"]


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
            text = config.read_text()
            match = re.search(r"SUNDIALS_VERSION_MAJOR\s+(\d+)", text)
            major = int(match.group(1)) if match else 6
            with_mpi = major >= 7 and re.search(r"^#define SUNDIALS_MPI_ENABLED 1", text, re.M)
            lib = _lib_dir(prefix)
            return Sundials(prefix / "include", lib, major,
                            _mpi_flags(prefix) if with_mpi else (), _klu_headers(text, lib))
    raise DyncoError("SUNDIALS (CVODE) was not found", SourceLoc("dynco"),
                     "install it with `sudo apt-get install libsundials-dev`, or set "
                     "SUNDIALS_DIR to its install prefix")


def _klu_headers(config: str, lib: Path) -> Path | None:
    """Where klu.h is, when SUNDIALS (its config and library) has KLU; else None."""
    if not re.search(r"^#define SUNDIALS_SUNLINSOL_KLU\b", config, re.M) or \
            not any(lib.glob("libsundials_sunlinsolklu.*")):
        return None
    return next((d for d in SUITESPARSE_INCLUDES if (d / "klu.h").is_file()), None)


def _mpi_flags(prefix: Path) -> tuple[str, ...]:
    try:
        done = subprocess.run(["pkg-config", "--cflags", "--libs", "mpi-c"], capture_output=True,
                              text=True)
    except OSError:
        done = None
    if done is None or done.returncode != 0:
        raise DyncoError(f"SUNDIALS in {prefix} was built with MPI, and MPI's development "
                         "files were not found (pkg-config mpi-c)", SourceLoc("dynco"),
                         "install them with `sudo apt-get install libopenmpi-dev`, or set "
                         "SUNDIALS_DIR to a SUNDIALS built without MPI")
    return tuple(done.stdout.split())


def _lib_dir(prefix: Path) -> Path:
    for candidate in (prefix / "lib" / "x86_64-linux-gnu", prefix / "lib" / "aarch64-linux-gnu",
                      prefix / "lib64", prefix / "lib"):
        if any(candidate.glob("libsundials_cvode.*")):
            return candidate
    return prefix / "lib"


KLU_HINT = ("install SuiteSparse's KLU (`sudo apt-get install libsuitesparse-dev`; SUNDIALS "
            "needs its sunlinsol_klu library too) and build again, or use --linear-solver "
            "band or dense")


def require_klu(where: SourceLoc) -> None:
    """Refuse, before any compiling, a build asked for KLU when this toolchain cannot
    link it."""
    sundials = find_sundials()
    if sundials.klu is None:
        raise DyncoError(f"the linear solver KLU was asked for, and SUNDIALS in {sundials.lib} "
                         "has no KLU solver or SuiteSparse's klu.h is missing", where, KLU_HINT)


def check_klu_linked(built: Path, where: SourceLoc) -> None:
    """A built executable or library asked for KLU has SUNDIALS' KLU solver in it (its
    symbol table names SUNLinSol_KLU, statically or dynamically linked)."""
    if b"SUNLinSol_KLU" not in built.read_bytes():
        raise DyncoError(f"the linear solver KLU was asked for, and {built} was built "
                         "without it", where, KLU_HINT)


def compiler() -> str:
    import shutil
    return os.environ.get("CC") or shutil.which("cc") or shutil.which("gcc") or "cc"


def build_executable(stem: str, files: dict[str, str], runtime: tuple[str, ...]) -> Path:
    """The cached executable for these sources, compiling only on a cache miss: the model's
    files, linked with the runtime's sources compiled once into a cached library."""
    return _build_simulation(stem, files, runtime, shared=False)


def build_library(stem: str, files: dict[str, str], runtime: tuple[str, ...]) -> Path:
    """The cached shared library `lib<stem>.so` of these sources (runtime_c/dy_library.h)."""
    return _build_simulation(stem, files, runtime, shared=True)


def _build_simulation(stem: str, files: dict[str, str], runtime: tuple[str, ...],
                      shared: bool) -> Path:
    sundials = find_sundials()
    if IDA_DRIVER in runtime and not (sundials.include / "ida" / "ida.h").is_file():
        raise DyncoError(f"the model is a DAE for IDA, and SUNDIALS in {sundials.include.parent} "
                         "has no IDA", SourceLoc("dynco"),
                         "install libsundials-dev, or set SUNDIALS_DIR to a SUNDIALS with IDA")
    if IDA_DRIVER not in runtime and not (sundials.include / "arkode" / "arkode_erkstep.h"
                                          ).is_file():
        raise DyncoError(f"SUNDIALS in {sundials.include.parent} has no ARKODE, which the ODE "
                         "executable links (solver: erk and auto)", SourceLoc("dynco"),
                         "install libsundials-dev, or set SUNDIALS_DIR to a SUNDIALS with ARKODE")
    # the runtime's sources come along (uncompiled), so that `build -o DIR` stays complete;
    # the shared library's entry point is compiled with the model's file, so that the
    # linker takes what it calls from the runtime's archive
    entry = (LIBRARY_ENTRY,) if shared else ()
    runtime_files = _runtime_files(runtime + entry + RUNTIME_HEADERS)
    library = runtime_library(runtime, sundials, shared)
    link = [*(LIBRARY_FLAGS if shared else ()), str(library),
            *sundials.link_args(IDA_LIBS if IDA_DRIVER in runtime else CVODE_LIBS, shared)]
    flags = [*C_FLAGS, *sundials.compile_args()]
    sources = [n for n in files if n.endswith(".c")] + list(entry)
    name = f"lib{stem}.so" if shared else stem
    everything = {**files, **runtime_files}
    if len(sources) > len(entry) + 1:  # a large model's parts: compiled apart, then linked
        objects = parallel_objects(sources, everything,
                                   [*flags, *(PIC_FLAGS if shared else ())])
        return _cached_compile(name, everything, [*flags, *link], lambda work: [[
            compiler(), *flags, "-o", str(work / name), *map(str, objects), *link]])
    return _cached_compile(name, everything, [*flags, *link], lambda work: [[
        compiler(), *flags, f"-I{work}", "-o", str(work / name),
        *[str(work / s) for s in sources], *link]])


def parallel_objects(sources: list[str], files: dict[str, str], flags: list[str]
                     ) -> list[Path]:
    """Each source compiled to its own cached object (keyed by its text, every header
    and the flags), as many at once as the machine has cores; gcc's time counts once,
    as the wall time of the whole."""
    headers = {n: text for n, text in files.items() if n.endswith(".h")}

    def compiled(source: str) -> Path:
        stem = Path(source).stem
        return _cached_compile(f"{stem}.o", {source: files[source], **headers}, flags,
                               lambda work: [[compiler(), *flags, f"-I{work}", "-c", source,
                                              "-o", f"{stem}.o"]], counted=False)

    from concurrent.futures import ThreadPoolExecutor  # a large model's build only
    began = time.perf_counter()
    try:
        with ThreadPoolExecutor(max_workers=min(len(sources), os.cpu_count() or 1)) as pool:
            return list(pool.map(compiled, sources))
    finally:
        _COMPILER_SECONDS[0] += time.perf_counter() - began


def runtime_library(runtime: tuple[str, ...], sundials: Sundials, shared: bool = False
                    ) -> Path:
    """The runtime's C files compiled once into a static library, cached by their content,
    the headers and the compiler flags (a model's build then compiles only its own file);
    `shared`: position-independent and without main, for the shared library."""
    files = _runtime_files(runtime + RUNTIME_HEADERS)
    flags = [*C_FLAGS, *(PIC_FLAGS if shared else ()), *sundials.compile_args()]
    sources = [n for n in runtime if n.endswith(".c")]
    objects = [str(Path(s).with_suffix(".o")) for s in sources]
    name = RUNTIME_PIC_LIBRARY if shared else RUNTIME_LIBRARY
    return _cached_compile(name, files, flags, lambda work: [
        [compiler(), *flags, f"-I{work}", "-c", *sources],
        [archiver(), "rcs", name, *objects]])


def _runtime_files(names: tuple[str, ...]) -> dict[str, str]:
    rt = runtime_dir()
    return {name: (rt / name).read_text() for name in names}


def archiver() -> str:
    import shutil
    return os.environ.get("AR") or shutil.which("ar") or "ar"


def compiler_seconds() -> float:
    """The wall time this process has spent in the C compiler and archiver (cache hits
    spend none): what a `--timings` report names as gcc."""
    return _COMPILER_SECONDS[0]


_COMPILER_SECONDS = [0.0]


def build_embedded_host(stem: str, files: dict[str, str], runtime_headers: tuple[str, ...]
                        ) -> Path:
    """The cached host test harness `<stem>_host` of an embedded target."""
    rt = runtime_dir()
    headers = {name: (rt / name).read_text() for name in runtime_headers}
    sources = [n for n in files if n.endswith(".c")]
    name = f"{stem}_host"
    return _cached_compile(name, {**files, **headers}, C_FLAGS, lambda work: [[
        compiler(), *C_FLAGS, f"-I{work}", "-o", str(work / name),
        *[str(work / s) for s in sources], "-lm"]])


def build_shared_library(name: str, files: dict[str, str], runtime: tuple[str, ...],
                         include_dirs: tuple[Path, ...]) -> Path:
    """The cached shared library `name` (an FMU's binary): these sources and the runtime
    files, SUNDIALS linked in statically where it can be, only the FMI functions exported."""
    sundials = find_sundials()
    rt = runtime_dir()
    runtime_files = {n: (rt / n).read_text() for n in runtime + RUNTIME_HEADERS}
    flags = (*C_FLAGS, "-fPIC", "-fvisibility=hidden")
    link = ["-shared", "-Wl,--exclude-libs,ALL", "-Wl,--no-undefined",
            *sundials.link_args(CVODE_LIBS)]
    headers = [f"-I{d}" for d in include_dirs]
    sources = [n for n in list(files) + list(runtime) if n.endswith(".c")]
    return _cached_compile(name, {**files, **runtime_files}, [*flags, *headers, *link],
                           lambda work: [[compiler(), *flags, f"-I{work}", *headers,
                                          *sundials.compile_args(), "-o", str(work / name),
                                          *[str(work / s) for s in sources], *link]])


_SCRATCH_PREFIX = ".dynco-build-"
_UNMARKED_SCRATCH = re.compile(r"\.(dynco-build-|[0-9a-f]{32}-)[a-z0-9_]{8}")
"""Build scratch folders left unmarked: by dynco versions before the owner mark
(`.<key>-XXXXXXXX`), or by one killed between making the folder and marking it."""
_SCRATCH_SUFFIXES = frozenset({".c", ".h", ".o", ".a", ".so", ""})
"""What a build scratch folder holds: sources, headers, objects, libraries and executables."""
_UNMARKED_ORPHAN_SECONDS = 3600.0
"""Unmarked scratch folders are orphans once this old (no build takes an hour)."""


def _cached_compile(name: str, files: dict[str, str], flags, commands, counted: bool = True
                    ) -> Path:
    """Write `files` into a fresh folder, run `commands(folder)` there in turn to build
    `name`, and keep the folder in the cache under the digest of the files and flags;
    `counted`: the compiler's time goes into compiler_seconds()."""
    key = _digest({**files, "#cc": compiler(), "#flags": " ".join(flags)})
    target = cache_root() / "builds" / key
    executable = target / name
    if executable.is_file():
        return executable
    remove_unmarked_leftovers(target.parent, _UNMARKED_SCRATCH, _SCRATCH_SUFFIXES,
                              _UNMARKED_ORPHAN_SECONDS)
    work = scratch_dir(target.parent, _SCRATCH_PREFIX)
    try:
        for file_name, text in files.items():
            (work / file_name).write_text(text)
        for command in commands(work):
            _run_compiler(command, name, work, counted)
        release(work)
        try:
            os.replace(work, target)
        except OSError:  # another process finished the same build first
            rmtree(work, ignore_errors=True)
    except BaseException:
        rmtree(work, ignore_errors=True)
        raise
    return executable


def _run_compiler(command: list[str], stem: str, folder: Path, counted: bool = True) -> None:
    began = time.perf_counter()
    try:
        done = subprocess.run(command, capture_output=True, text=True, cwd=folder)
    except OSError as exc:
        raise DyncoError(f"cannot run the C compiler: {exc}", SourceLoc("dynco"),
                         "install gcc, or set CC") from None
    finally:
        if counted:
            _COMPILER_SECONDS[0] += time.perf_counter() - began
    if done.returncode != 0 or done.stderr.strip():
        raise DyncoError(f"the C compiler rejected the generated code for {stem} "
                         f"(a bug in dynco):\n{done.stderr.strip()}", SourceLoc("dynco"),
                         "please report it with the model file")


def _digest(parts: dict[str, str]) -> str:
    h = hashlib.sha256()
    for name in sorted(parts):
        h.update(name.encode() + b"\0" + parts[name].encode() + b"\0")
    return h.hexdigest()[:32]


def file_digest(path: str | Path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()
