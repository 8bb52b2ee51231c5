"""Scratch folders that a killed dynco leaves behind are removed by the next one.

A scratch folder is made beside its final place (so that publishing it is one rename)
and holds the id of the process writing it; one whose process is gone is an orphan.
"""
from __future__ import annotations

import os
import re
import time
from pathlib import Path

OWNER = ".dynco-owner"


def rmtree(folder: Path, ignore_errors: bool = False) -> None:
    """shutil.rmtree, imported when a folder is removed: a cache hit removes none, and
    shutil pulls in the compression modules (bz2, lzma) for its archives."""
    import shutil
    shutil.rmtree(folder, ignore_errors=ignore_errors)


def scratch_dir(parent: Path, prefix: str) -> Path:
    """A new folder `parent/<prefix>XXXX` owned by this process, after removing the orphans
    of that prefix (marked by a process that is gone)."""
    parent.mkdir(parents=True, exist_ok=True)
    for folder in parent.glob(f"{prefix}*"):
        if folder.is_dir() and _orphaned(folder):
            rmtree(folder, ignore_errors=True)
    import tempfile  # a build only
    folder = Path(tempfile.mkdtemp(prefix=prefix, dir=parent))
    (folder / OWNER).write_text(str(os.getpid()))
    return folder


def remove_unmarked_leftovers(parent: Path, name: re.Pattern, suffixes: frozenset[str],
                              older_than: float) -> None:
    """Remove the folders in `parent` that an earlier dynco left without a mark: named by
    the pattern `name`, untouched for `older_than` seconds, and holding nothing but plain
    files with these suffixes ("" for executables). Anything else may be a user's."""
    now = time.time()
    for folder in parent.iterdir() if parent.is_dir() else ():
        try:
            if name.fullmatch(folder.name) and folder.is_dir() and not folder.is_symlink() \
                    and not (folder / OWNER).exists() \
                    and now - folder.stat().st_mtime > older_than \
                    and _only_files(folder, suffixes):
                rmtree(folder, ignore_errors=True)
        except OSError:
            continue


def _only_files(folder: Path, suffixes: frozenset[str]) -> bool:
    return all(entry.is_file() and not entry.is_symlink() and entry.suffix in suffixes
               for entry in folder.iterdir())


def release(folder: Path) -> None:
    """Drop the ownership mark before the folder takes its final place."""
    (folder / OWNER).unlink(missing_ok=True)


def _orphaned(folder: Path) -> bool:
    try:
        pid = int((folder / OWNER).read_text())
    except (OSError, ValueError):
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return True
    except PermissionError:  # alive, another user's
        return False
    return False
