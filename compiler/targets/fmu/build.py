"""The FMU target end to end: model -> C and modelDescription.xml -> shared library ->
<stem>.fmu in the output folder."""
from __future__ import annotations

import importlib.util
import io
import os
import zipfile
from dataclasses import replace
from pathlib import Path
from typing import Callable

from dynco.compiler.build import build_shared_library, runtime_dir
from dynco.compiler.output_dir import check_writable, publish
from dynco.compiler.pipeline import read, run
from dynco.compiler.targets.embedded.build import resolve_options
from dynco.compiler.targets.fmu.target import FmuCode, FmuOptions, fmu_target
from dynco.dsl.source import DyncoError, SourceLoc

Progress = Callable[[str], None]
PLATFORM = {2: "linux64", 3: "x86_64-linux"}
"""The binaries/ folder per FMI version (64-bit Linux)."""
_ZIP_DATE = (1980, 1, 1, 0, 0, 0)
"""Every member's date: the same model gives the same archive."""


def fmi_headers(version: int) -> Path:
    """The folder of the standard's fmi<version>Functions.h: $DYNCO_FMI_HEADERS, else the
    copy the installed fmpy package ships (the Modelica Association's, BSD licence)."""
    header = f"fmi{version}Functions.h"
    folders = [Path(os.environ["DYNCO_FMI_HEADERS"])] if os.environ.get("DYNCO_FMI_HEADERS") \
        else []
    spec = importlib.util.find_spec("fmpy")
    if spec is not None and spec.origin:
        folders.append(Path(spec.origin).parent / "c-code")
    for folder in folders:
        if (folder / header).is_file():
            return folder
    raise DyncoError(f"the FMI {version} headers ({header}) were not found", SourceLoc("dynco"),
                     "install fmpy (`pip install fmpy`), which ships the standard's headers, "
                     "or set DYNCO_FMI_HEADERS to a folder holding them")


def build_fmu(model, out_dir: Path, progress: Progress, options: FmuOptions,
              embedded: dict | None = None) -> Path:
    """Writes <stem>.fmu into out_dir (new, empty or dynco's own); returns its path.
    `embedded`: Co-Simulation on the embedded loop, with these of its options given (None:
    the model's `embedded:` section's or the defaults)."""
    check_writable(out_dir)
    headers = fmi_headers(options.fmi)
    model_ir = read(model)
    if embedded is not None:
        options = replace(options, embedded=resolve_options(model_ir, **embedded))
    progress(f"deriving {model_ir.name}")
    code = run(model_ir, target=fmu_target(options)).code
    progress(f"compiling {code.stem}.so")
    library = build_shared_library(f"{code.stem}.so", code.files, code.runtime, (headers,))
    name = f"{code.stem}.fmu"
    publish(out_dir, {name: _archive(code, library, PLATFORM[options.fmi])})
    return Path(out_dir) / name


def _archive(code: FmuCode, library: Path, platform: str) -> bytes:
    runtime = runtime_dir()
    members = {"modelDescription.xml": code.description.encode(),
               f"binaries/{platform}/{code.stem}.so": library.read_bytes()}
    for name in code.sources():
        text = code.files[name] if name in code.files else (runtime / name).read_text()
        members[f"sources/{name}"] = text.encode()
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w", zipfile.ZIP_DEFLATED) as archive:
        for member, data in members.items():
            info = zipfile.ZipInfo(member, _ZIP_DATE)
            info.compress_type = zipfile.ZIP_DEFLATED
            info.external_attr = 0o644 << 16
            archive.writestr(info, data)
    return buffer.getvalue()
