"""Where a component's `model:` name leads: beside the including file, else the library.

Light on purpose (no sympy): the build cache re-resolves every name before it trusts
an earlier build, so a file that now shadows a library model is seen.
"""
from __future__ import annotations

from pathlib import Path
from typing import NamedTuple

LIBRARY = Path(__file__).resolve().parent.parent / "models"


class Resolution(NamedTuple):
    """One component name as written in `including`, and the file it led to."""

    including: str
    target: str
    resolved: str

    def still_holds(self) -> bool:
        found = resolve_component(Path(self.including), self.target)
        return found is not None and str(found.resolve()) == self.resolved


def resolve_component(including: Path, target: str) -> Path | None:
    """The model file `target` names from `including`, or None."""
    for base in (including.parent, LIBRARY):
        for candidate in (base / target, base / f"{target}.yaml"):
            if _is_file(candidate):
                return candidate
    return None


def _is_file(path: Path) -> bool:
    try:
        return path.is_file()
    except OSError:  # a name too long for the file system, say: no such model file
        return False
