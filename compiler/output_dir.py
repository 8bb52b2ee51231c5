"""The folder a build writes into (`-o DIR`): dynco never deletes or overwrites a file it
did not write.

A folder is dynco's own when it was new or empty, or when it holds the manifest of an
earlier build (the files written and their digests); only those files may be replaced,
and only while they are as dynco wrote them. The manifest is removed first and written
last, so a folder whose build was interrupted is not taken for a finished one.
"""
from __future__ import annotations

import hashlib
import json
import os
import shutil
from pathlib import Path

from dynco.compiler.scratch import release, scratch_dir
from dynco.dsl.source import DyncoError, SourceLoc

MANIFEST = ".dynco-build.json"
FORMAT = "dynco-build/1"

Content = Path | bytes
"""A file to publish: a file to copy (mode kept) or the bytes to write."""


def publish(out_dir: Path, files: dict[str, Content]) -> Path:
    """Write `files` into `out_dir`, which must be new, empty or dynco's own."""
    out_dir = Path(out_dir).absolute()
    owned = _owned_files(out_dir)
    clashes = sorted(name for name in files if (out_dir / name).exists() and name not in owned)
    if clashes:
        raise _refusal(out_dir, f"{out_dir / clashes[0]} exists and was not written by dynco")
    if not out_dir.exists():
        return _publish_new(out_dir, files)
    (out_dir / MANIFEST).unlink(missing_ok=True)
    for stale in set(owned) - set(files):
        (out_dir / stale).unlink(missing_ok=True)
    for name, content in files.items():
        _write_atomically(out_dir / name, content)
    _write_manifest(out_dir, files)
    return out_dir


def check_writable(out_dir: Path) -> None:
    """Refuse now, before any work, a folder that `publish` would refuse."""
    _owned_files(Path(out_dir).absolute())


def _publish_new(out_dir: Path, files: dict[str, Content]) -> Path:
    staging = scratch_dir(out_dir.parent, f".{out_dir.name}-")
    try:
        for name, content in files.items():
            _write(staging / name, content)
        _write_manifest(staging, files)
        release(staging)
        os.replace(staging, out_dir)
    except BaseException:
        shutil.rmtree(staging, ignore_errors=True)
        raise
    return out_dir


def _owned_files(out_dir: Path) -> dict[str, str]:
    """The files of `out_dir` dynco may replace (name -> digest); refuses a folder that
    is not dynco's, or whose files were changed since dynco wrote them."""
    if not out_dir.exists():
        return {}
    if not out_dir.is_dir():
        raise _refusal(out_dir, f"{out_dir} exists and is not a folder")
    entries = [p.name for p in out_dir.iterdir()]
    if not entries:
        return {}
    if MANIFEST not in entries:
        raise _refusal(out_dir, f"{out_dir} is not empty and was not written by a dynco build")
    try:
        record = json.loads((out_dir / MANIFEST).read_text())
        files = dict(record["files"]) if record.get("format") == FORMAT else None
    except (OSError, ValueError, KeyError, TypeError):
        files = None
    if files is None:
        raise _refusal(out_dir, f"{out_dir / MANIFEST} is not a dynco build manifest")
    for name, digest in files.items():
        path = out_dir / name
        if Path(name).name != name:
            raise _refusal(out_dir, f"{out_dir / MANIFEST} names a file outside the folder")
        if path.is_file() and _digest(path.read_bytes()) != digest:
            raise _refusal(out_dir, f"{path} was changed since dynco wrote it")
    return files


def _refusal(out_dir: Path, reason: str) -> DyncoError:
    return DyncoError(f"refusing to write the build into {out_dir}: {reason}",
                      SourceLoc("-o"), "choose a new or empty folder, e.g. "
                      f"`-o {out_dir.name}_build`; dynco replaces only files it wrote itself")


def _write_atomically(path: Path, content: Content) -> None:
    temporary = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        _write(temporary, content)
        os.replace(temporary, path)
    except BaseException:
        temporary.unlink(missing_ok=True)
        raise


def _write(path: Path, content: Content) -> None:
    if isinstance(content, bytes):
        path.write_bytes(content)
    else:
        shutil.copy2(content, path)


def _write_manifest(folder: Path, files: dict[str, Content]) -> None:
    digests = {name: _digest((folder / name).read_bytes()) for name in sorted(files)}
    (folder / MANIFEST).write_text(json.dumps({"format": FORMAT, "files": digests}, indent=1)
                                   + "\n")


def _digest(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()
