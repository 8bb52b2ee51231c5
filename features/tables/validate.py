"""Scope checks of the `tables:` section and of its lookups."""
from __future__ import annotations

from dataclasses import replace

import sympy

from dynco.dsl.expr import lookup
from dynco.dsl.ir.model import ModelIR
from dynco.dsl.names import claim_name
from dynco.dsl.source import DyncoError


def validate_tables(model: ModelIR) -> None:
    """Table names are new and unique."""
    seen = replace(model, tables={}).signal_names()
    for table in model.tables.values():
        claim_name(seen, table.name, table.loc, "table")


def check_lookups(model: ModelIR, expr, loc, what: str) -> None:
    """Every lookup names a table of `model` with as many coordinates as it has, and a
    table's name appears nowhere else (it is not a value)."""
    calls = expr.atoms(lookup)
    for call in sorted(calls, key=str):
        name = call.args[0].name
        table = model.tables.get(name)
        if table is None:
            raise DyncoError(f"lookup of {name!r} in {what}: it is not a table of "
                             f"{model.name}", loc, "declare it under `tables:`" + (
                                 f"; the tables are {', '.join(model.tables)}"
                                 if model.tables else ""))
        wanted = 1 if table.y is None else 2
        if len(call.args) - 1 != wanted:
            raise DyncoError(f"table {name!r} is {wanted}-D: lookup({name}, ...) in {what} "
                             f"needs {wanted} coordinate{'s' if wanted == 2 else ''}", loc,
                             f"write lookup({name}, x)" if wanted == 1 else
                             f"write lookup({name}, x, y)")
    bare = expr.xreplace({call: sympy.Integer(0) for call in calls}) if calls else expr
    for symbol in bare.free_symbols:
        if symbol.name in model.tables:
            raise DyncoError(f"table {symbol.name!r} used as a value in {what}", loc,
                             f"a table is read with lookup({symbol.name}, x)")
