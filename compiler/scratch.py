"""Scratch folders that a killed dynco leaves behind are removed by the next one.

A scratch folder is made beside its final place (so that publishing it is one rename)
and holds the id of the process writing it; one whose process is gone is an orphan.
"""
from __future__ import annotations

import os
import shutil
import tempfile
import time
from pathlib import Path

OWNER = ".dynco-owner"


def scratch_dir(parent: Path, prefix: str, unmarked_after: float | None = None) -> Path:
    """A new folder `parent/<prefix>XXXX` owned by this process, after removing the orphans
    of that prefix: marked by a process that is gone, or (when `unmarked_after` is given)
    unmarked and untouched for that many seconds."""
    parent.mkdir(parents=True, exist_ok=True)
    for folder in parent.glob(f"{prefix}*"):
        if folder.is_dir() and _orphaned(folder, unmarked_after):
            shutil.rmtree(folder, ignore_errors=True)
    folder = Path(tempfile.mkdtemp(prefix=prefix, dir=parent))
    (folder / OWNER).write_text(str(os.getpid()))
    return folder


def release(folder: Path) -> None:
    """Drop the ownership mark before the folder takes its final place."""
    (folder / OWNER).unlink(missing_ok=True)


def _orphaned(folder: Path, unmarked_after: float | None) -> bool:
    try:
        pid = int((folder / OWNER).read_text())
    except (OSError, ValueError):
        if unmarked_after is None:
            return False
        try:
            return time.time() - folder.stat().st_mtime > unmarked_after
        except OSError:
            return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return True
    except PermissionError:  # alive, another user's
        return False
    return False
