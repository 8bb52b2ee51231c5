"""Identifier rules: what a model may call things, and how names reach C."""
from __future__ import annotations

import re

from dynco.dsl.source import DyncoError, SourceLoc

IDENTIFIER = re.compile(r"[A-Za-z][A-Za-z0-9_]*\Z")

C_KEYWORDS = frozenset("""
auto break case char const continue default do double else enum extern float for goto if
inline int long register restrict return short signed sizeof static struct switch typedef
union unsigned void volatile while _Bool _Complex _Imaginary bool true false NULL main
""".split())

BUILTIN_NAMES = frozenset("""
time pi der sin cos tan asin acos atan atan2 sinh cosh tanh exp log log10 sqrt abs sign
min max floor ceil if_else and or not
""".split())

GENERATED_PREFIXES = ("dy_", "dynco", "DY_", "DYNCO")


def check_identifier(name: str, loc: SourceLoc, what: str) -> None:
    """Raise a located error unless `name` may name a model element."""
    if not isinstance(name, str) or not IDENTIFIER.match(name):
        raise DyncoError(
            f"{what} name {name!r} is not a valid identifier", loc,
            "use letters, digits and single underscores, starting with a letter")
    if "__" in name:
        raise DyncoError(
            f"{what} name {name!r} contains a double underscore", loc,
            "double underscores are reserved: dynco joins component names with them in C")
    if name in C_KEYWORDS:
        raise DyncoError(f"{what} name {name!r} is a C keyword", loc,
                         f"rename it, e.g. {name}_")
    if name in BUILTIN_NAMES:
        raise DyncoError(f"{what} name {name!r} is a built-in of the expression language",
                         loc, f"rename it, e.g. {name}_")
    if name.startswith(GENERATED_PREFIXES):
        raise DyncoError(f"{what} name {name!r} clashes with dynco's generated identifiers",
                         loc, "names may not start with dy_ or dynco")


def c_identifier(flat_name: str) -> str:
    """The C identifier of a flattened dotted name: `plant.y` -> `plant__y` (injective)."""
    return flat_name.replace(".", "__")
