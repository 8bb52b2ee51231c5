"""modelDescription.xml of an FMU: every variable of the one storage layout, under the
value reference the descriptor (runtime_c/dy_model.h) and the headers give it."""
from __future__ import annotations

import hashlib
import uuid
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from functools import lru_cache

import pint

from dynco.compiler.ir.code import DerivedModel
from dynco.compiler.ir.layout import DERIVATIVE, DISCRETE, INPUT, PARAMETER, RECORDED, STATE
from dynco.compiler.targets.simulation import Variable, declared_variables
from dynco.dsl.source import SourceLoc
from dynco.dsl.unit_grammar import canonical_unit

ME, CS = "me", "cs"
GENERATION_TOOL = "dynco"
LOG_CATEGORIES = ("logStatusError", "logAll")
"""What dy_fmi2.c and dy_fmi3.c log: errors, and (never yet) everything else."""
_BASE_UNITS = {"[mass]": "kg", "[length]": "m", "[time]": "s", "[current]": "A",
               "[temperature]": "K", "[substance]": "mol", "[luminosity]": "cd"}


@dataclass(frozen=True)
class Scalar:
    """One variable as FMI declares it."""

    variable: Variable
    name: str
    causality: str
    variability: str
    initial: str | None
    """None: FMI's default for the causality (inputs take none)."""
    start: float | None
    description: str


def scalars(model: DerivedModel) -> list[Scalar]:
    """The layout's variables in value-reference order, each with its FMI attributes."""
    outputs = set(model.column_names[:model.n_outputs])
    docs = {s.name: s.doc for s in model.states} | {p.name: p.doc for p in model.parameters}
    free = set(model.layout.names[PARAMETER][:model.layout.n_free])
    return [_scalar(v, outputs, free, docs) for v in declared_variables(model)]


def _scalar(v: Variable, outputs: set[str], free: set[str], docs: dict[str, str]) -> Scalar:
    kind, name = v.slot.kind, v.slot.name
    exact_or_calculated = "exact" if v.start is not None else "calculated"
    if kind == PARAMETER and name in free:
        attributes = ("parameter", "fixed", "exact", v.start)
    elif kind == PARAMETER:
        attributes = ("calculatedParameter", "fixed", "calculated", None)
    elif kind == INPUT:
        attributes = ("input", "continuous", None, v.start or 0.0)
    elif kind in (STATE, DISCRETE):
        causality = "output" if name in outputs else "local"
        attributes = (causality, "continuous" if kind == STATE else "discrete",
                      exact_or_calculated, v.start)
    else:  # RECORDED, DERIVATIVE: computed
        causality = "output" if kind == RECORDED and name in outputs else "local"
        attributes = (causality, "continuous", "calculated", None)
    return Scalar(v, name, *attributes, docs.get(name, ""))


def guid(text: str) -> str:
    """A GUID that changes with the description it is computed from."""
    return "{" + str(uuid.UUID(hashlib.sha256(text.encode()).hexdigest()[:32])) + "}"


def fmi2_description(model: DerivedModel, stem: str, kinds: tuple[str, ...],
                     sources: list[str]) -> tuple[str, str]:
    """(modelDescription.xml, its guid) for FMI 2.0."""
    variables = scalars(model)
    root = ET.Element("fmiModelDescription", _attributes(
        fmiVersion="2.0", modelName=model.name, guid="@GUID@", description=model.doc.strip(),
        generationTool=GENERATION_TOOL, variableNamingConvention="structured",
        numberOfEventIndicators=str(_event_count(model))))
    capabilities = dict(modelIdentifier=stem, canNotUseMemoryManagementFunctions="true",
                        canGetAndSetFMUstate="true", canSerializeFMUstate="true",
                        providesDirectionalDerivative="true")
    if ME in kinds:
        _source_files(ET.SubElement(root, "ModelExchange", capabilities), sources)
    if CS in kinds:
        _source_files(ET.SubElement(root, "CoSimulation", {
            **capabilities, "canHandleVariableCommunicationStepSize": "true"}), sources)
    _common_sections(root, variables, model)
    _model_variables(ET.SubElement(root, "ModelVariables"), variables, model)
    _model_structure(ET.SubElement(root, "ModelStructure"), variables)
    return _with_guid(root)


def fmi3_description(model: DerivedModel, stem: str, kinds: tuple[str, ...]
                     ) -> tuple[str, str]:
    """(modelDescription.xml, its instantiation token) for FMI 3.0: the variables as
    Float64 under the same value references, time under 0."""
    variables = scalars(model)
    root = ET.Element("fmiModelDescription", _attributes(
        fmiVersion="3.0", modelName=model.name, instantiationToken="@GUID@",
        description=model.doc.strip(), generationTool=GENERATION_TOOL,
        variableNamingConvention="structured"))
    capabilities = dict(modelIdentifier=stem, canGetAndSetFMUState="true",
                        canSerializeFMUState="true",
                        providesDirectionalDerivatives="true")
    if ME in kinds:
        ET.SubElement(root, "ModelExchange", capabilities)
    if CS in kinds:
        ET.SubElement(root, "CoSimulation", {
            **capabilities, "canHandleVariableCommunicationStepSize": "true"})
    _common_sections(root, variables, model)
    listed = ET.SubElement(root, "ModelVariables")
    ET.SubElement(listed, "Float64", name="time", valueReference="0",
                  causality="independent", variability="continuous")
    references = {s.name: str(s.variable.reference) for s in variables}
    states = model.layout.names[STATE]
    for s in variables:
        element = ET.SubElement(listed, "Float64", _attributes(
            name=s.name, valueReference=references[s.name], description=s.description
            or None, causality=s.causality, variability=s.variability, initial=s.initial,
            unit=s.variable.unit, start=None if s.start is None else repr(s.start)))
        if s.variable.slot.kind == DERIVATIVE:
            element.set("derivative", references[states[s.variable.slot.index]])
    indicators = _event_indicators(model, variables)
    for name, reference, label in indicators:
        ET.SubElement(listed, "Float64", name=name, valueReference=str(reference),
                      description=label, causality="local", variability="continuous",
                      initial="calculated")
    structure = ET.SubElement(root, "ModelStructure")
    for tag, chosen in (("Output", _outputs(variables)),
                        ("ContinuousStateDerivative", _derivatives(variables)),
                        ("InitialUnknown", _initial_unknowns(variables))):
        for s in chosen:
            ET.SubElement(structure, tag, valueReference=references[s.name])
    for _, reference, _ in indicators:
        ET.SubElement(structure, "EventIndicator", valueReference=str(reference))
    return _with_guid(root)


EVENT_INDICATOR = "_event_indicator[{}]"
"""FMI 3's name of the k-th (from 1) event indicator, a variable of its own."""


def _event_indicators(model: DerivedModel, variables: list[Scalar]
                      ) -> list[tuple[str, int, str]]:
    """FMI 3's event indicators as variables: (name, value reference, the clause), under
    the references after the layout's last, as dy_fmu.c reads them."""
    first = max((s.variable.reference for s in variables), default=0) + 1
    events = model.events.events if model.events is not None else []
    return [(EVENT_INDICATOR.format(k + 1), first + k, event.label)
            for k, event in enumerate(events)]


def _common_sections(root: ET.Element, variables: list[Scalar], model: DerivedModel) -> None:
    """Units, log categories and the default experiment, alike in FMI 2 and 3."""
    _unit_definitions(root, variables)
    categories = ET.SubElement(root, "LogCategories")
    for category in LOG_CATEGORIES:
        ET.SubElement(categories, "Category", name=category)
    experiment = model.experiment
    ET.SubElement(root, "DefaultExperiment", _attributes(
        startTime="0.0", stopTime=repr(float(experiment.stop_time)),
        tolerance=repr(float(experiment.rtol)),
        stepSize=repr(float(experiment.output_interval)) if experiment.output_interval
        else None))


def _with_guid(root: ET.Element) -> tuple[str, str]:
    ET.indent(root)
    text = ET.tostring(root, encoding="unicode", xml_declaration=False)
    identity = guid(text)
    return ('<?xml version="1.0" encoding="UTF-8"?>\n' + text.replace("@GUID@", identity) +
            "\n", identity)


def _model_variables(parent: ET.Element, variables: list[Scalar], model: DerivedModel) -> None:
    index = _indices(variables)
    states = model.layout.names[STATE]
    for s in variables:
        element = ET.SubElement(parent, "ScalarVariable", _attributes(
            name=s.name, valueReference=str(s.variable.reference), description=s.description
            or None, causality=s.causality, variability=s.variability, initial=s.initial))
        real = _attributes(unit=s.variable.unit, start=None if s.start is None
                           else repr(s.start))
        if s.variable.slot.kind == DERIVATIVE:
            real["derivative"] = str(index[states[s.variable.slot.index]])
        ET.SubElement(element, "Real", real)


def _model_structure(parent: ET.Element, variables: list[Scalar]) -> None:
    """Outputs, derivatives and the unknowns of initialisation, each depending on every
    known (no dependency lists)."""
    index = _indices(variables)
    for tag, chosen in (("Outputs", _outputs(variables)),
                        ("Derivatives", _derivatives(variables)),
                        ("InitialUnknowns", _initial_unknowns(variables))):
        if chosen:
            group = ET.SubElement(parent, tag)
            for s in chosen:
                ET.SubElement(group, "Unknown", index=str(index[s.name]))


def _outputs(variables: list[Scalar]) -> list[Scalar]:
    return [s for s in variables if s.causality == "output"]


def _derivatives(variables: list[Scalar]) -> list[Scalar]:
    return [s for s in variables if s.variable.slot.kind == DERIVATIVE]


def _initial_unknowns(variables: list[Scalar]) -> list[Scalar]:
    """What initialisation computes: outputs, calculated parameters, states and
    derivatives not given exactly (in variable order)."""
    return [s for s in variables if s.initial == "calculated" and (
        s.causality in ("output", "calculatedParameter") or
        s.variable.slot.kind in (STATE, DERIVATIVE))]


def _unit_definitions(root: ET.Element, variables: list[Scalar]) -> None:
    units = sorted({s.variable.unit for s in variables if s.variable.unit})
    if not units:
        return
    definitions = ET.SubElement(root, "UnitDefinitions")
    for unit in units:
        element = ET.SubElement(definitions, "Unit", name=unit)
        base = _base_unit(unit)
        if base is not None:
            ET.SubElement(element, "BaseUnit", base)


@lru_cache(maxsize=None)
def _base_unit(unit: str) -> dict[str, str] | None:
    """FMI's BaseUnit: the SI exponents and the factor; None where pint cannot say or an
    exponent is not whole."""
    try:
        quantity = _registry().Quantity(1.0, canonical_unit(unit, SourceLoc("unit")))
        base = quantity.to_base_units()
    except Exception:  # a unit the model's check accepted, which pint reads otherwise
        return None
    exponents = {}
    for dimension, exponent in quantity.dimensionality.items():
        if dimension not in _BASE_UNITS or exponent != int(exponent):
            return None
        exponents[_BASE_UNITS[dimension]] = str(int(exponent))
    if float(base.magnitude) != 1.0:
        exponents["factor"] = repr(float(base.magnitude))
    return exponents


@lru_cache(maxsize=1)
def _registry() -> pint.UnitRegistry:
    return pint.UnitRegistry()


def _source_files(parent: ET.Element, sources: list[str]) -> None:
    files = ET.SubElement(parent, "SourceFiles")
    for name in sources:
        if name.endswith(".c"):
            ET.SubElement(files, "File", name=name)


def _indices(variables: list[Scalar]) -> dict[str, int]:
    """FMI's 1-based index of each ScalarVariable, by name."""
    return {s.name: i for i, s in enumerate(variables, start=1)}


def _event_count(model: DerivedModel) -> int:
    return len(model.events.events) if model.events is not None else 0


def _bool(value: bool) -> str:
    return "true" if value else "false"


def _attributes(**values: str | None) -> dict[str, str]:
    return {key: value for key, value in values.items() if value is not None}
