"""Scope checks of the `lyapunov:` and `operating_points:` sections."""
from __future__ import annotations

from typing import Callable

from dynco.dsl.expr import TIME, derivatives_in, names_in
from dynco.dsl.ir.analysis import Definition, LyapunovSection, OperatingPoint
from dynco.dsl.ir.model import ModelIR
from dynco.dsl.names import check_identifier
from dynco.dsl.source import DyncoError

MemberKind = Callable[[ModelIR, str], "str | None"]
"""The validator's member_kind: what a dotted name is inside a model."""


def validate_analysis_sections(model: ModelIR, member_kind: MemberKind) -> None:
    """Scopes: coordinates see every signal and time; constants and decay only parameters."""
    if model.lyapunov is not None:
        _validate_lyapunov(model, model.lyapunov, member_kind)
    for point in model.operating_points.values():
        _validate_operating_point(model, point, member_kind)


def _validate_lyapunov(model: ModelIR, section: LyapunovSection, member_kind: MemberKind) -> None:
    declared = model.signal_names()
    own: set[str] = set()
    for kind, table in (("coordinate", section.coordinates), ("constant", section.constants)):
        for name, item in table.items():
            check_identifier(name, item.loc, kind)
            if name in declared or name in own:
                raise DyncoError(f"the lyapunov {kind} {name!r} clashes with another name of "
                                 f"{model.name}", item.loc, "give it a name of its own")
            own.add(name)
    signal = lambda name: member_kind(model, name) not in (None, "component")  # noqa: E731
    parameter = lambda name: member_kind(model, name) == "parameter"  # noqa: E731
    known_constants: set[str] = set()
    for item in section.constants.values():
        _check_names(item, lambda n: parameter(n) or n in known_constants, False,
                     "parameters and earlier constants")
        known_constants.add(item.name)
    for item in section.coordinates.values():
        _check_names(item, signal, True, "the model's signals")
    _check_names(section.function, lambda n: signal(n) or n in own, True,
                 "coordinates, constants and the model's signals")
    if section.decay is not None:
        _check_names(section.decay, lambda n: parameter(n) or n in section.constants, False,
                     "parameters and constants")
    for name, interval in section.region.items():
        if name != "time" and member_kind(model, name) != "state":
            raise DyncoError(f"region names {name!r}, which is not a state", interval.loc,
                             "a region gives ranges of states (dotted names) and of time")


def _validate_operating_point(model: ModelIR, point: OperatingPoint,
                              member_kind: MemberKind) -> None:
    for kind, table in (("state", point.states), ("input", point.inputs)):
        for name, item in table.items():
            if member_kind(model, name) != kind:
                raise DyncoError(f"operating point {point.name}: {name!r} is not a {kind}",
                                 item.loc, f"list {kind}s by their dotted names")
            _check_names(item, lambda n: member_kind(model, n) == "parameter", False, "parameters")
    if point.time is not None:
        _check_names(point.time, lambda n: member_kind(model, n) == "parameter", False,
                     "parameters")


def _check_names(item: Definition, allowed: Callable[[str], bool], time_ok: bool,
                 scope: str) -> None:
    if derivatives_in(item.expr):
        raise DyncoError(f"der() is not allowed in {item.name}", item.loc,
                         "write the derivative as the signal it equals")
    if not time_ok and item.expr.has(TIME):
        raise DyncoError(f"{item.name} must be constant: no time here", item.loc)
    for name in sorted(names_in(item.expr)):
        if not allowed(name):
            raise DyncoError(f"unknown name {name!r} in {item.name}", item.loc,
                             f"{item.name} may use {scope}")
