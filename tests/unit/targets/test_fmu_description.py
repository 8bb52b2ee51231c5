"""The FMU's modelDescription.xml against the one storage layout: every variable under the
value reference the layout gives it and the generated header prints, with its unit, start,
causality and variability; and the models an FMU cannot hold refused, located, nothing
written."""
from __future__ import annotations

import re
import xml.etree.ElementTree as ET

import pytest

from dynco.compiler.cli import main
from dynco.compiler.pipeline import run
from dynco.compiler.targets.fmu.target import FmuOptions, fmu_target
from tests.conftest import EXAMPLES, MODELS


def _described(path):
    products = run(path, target=fmu_target(FmuOptions()))
    root = ET.fromstring(products.code.description)
    variables = root.find("ModelVariables").findall("ScalarVariable")
    return products, root, variables


@pytest.mark.parametrize("path", [EXAMPLES / "hydraulic" / "p_polynomial.yaml",
                                  EXAMPLES / "events" / "bouncing_ball.yaml",
                                  MODELS / "maglev" / "discrete_compensator.yaml"])
def test_value_references_are_the_layouts_and_the_headers(path):
    products, _, variables = _described(path)
    layout = products.derived.layout
    described = {v.get("name"): int(v.get("valueReference")) for v in variables}
    assert described == layout.value_references
    header = products.code.files[f"{products.code.stem}_model.h"]
    printed = sorted(int(n) for n in re.findall(r"_VR_\w+ = (\d+)", header))
    assert printed == sorted(described.values())


def test_attributes_follow_the_model():
    products, root, variables = _described(EXAMPLES / "hydraulic" / "p_polynomial.yaml")
    by_name = {v.get("name"): v for v in variables}
    index = {v.get("name"): i for i, v in enumerate(variables, start=1)}
    mass = by_name["plant.M"]
    assert (mass.get("causality"), mass.get("variability"), mass.get("initial")) == \
        ("parameter", "fixed", "exact")
    assert mass.find("Real").attrib == {"unit": "kg", "start": "128.7"}
    assert by_name["y"].get("causality") == "output"
    assert by_name["plant.y"].get("causality") == "local"
    assert by_name["der(plant.v)"].find("Real").get("derivative") == str(index["plant.v"])
    units = {u.get("name"): u.find("BaseUnit").attrib for u in root.iter("Unit")}
    assert units["Pa"] == {"kg": "1", "m": "-1", "s": "-2"}
    structure = root.find("ModelStructure")
    assert [int(u.get("index")) for u in structure.find("Outputs")] == \
        [index[name] for name in ("y", "yd", "e")]
    assert [int(u.get("index")) for u in structure.find("Derivatives")] == \
        [index[f"der({s})"] for s in ("plant.y", "plant.v", "plant.pD")]


def test_events_are_counted_and_discrete_variables_discrete():
    _, root, variables = _described(EXAMPLES / "events" / "bouncing_ball.yaml")
    assert root.get("numberOfEventIndicators") == "2"
    bounces = next(v for v in variables if v.get("name") == "bounces")
    assert (bounces.get("variability"), bounces.find("Real").get("start")) == ("discrete", "0.0")


def test_a_dae_is_refused_located_and_nothing_written(tmp_path, capsys):
    model = EXAMPLES / "dae" / "cartesian_pendulum.yaml"
    out = tmp_path / "out"
    status = main(["build", str(model), "--target", "fmu", "-o", str(out)])
    err = capsys.readouterr().err
    assert status == 2
    assert re.search(rf"{re.escape(str(model))}:\d+:\d+: error: .*a DAE solved by IDA", err), err
    assert "hint:" in err and "Traceback" not in err
    assert not out.exists()


def test_fmi3_lists_the_same_references_and_time_under_0():
    path = EXAMPLES / "hydraulic" / "p_polynomial.yaml"
    products = run(path, target=fmu_target(FmuOptions(fmi=3)))
    root = ET.fromstring(products.code.description)
    assert root.get("fmiVersion") == "3.0"
    variables = root.find("ModelVariables")
    described = {v.get("name"): int(v.get("valueReference")) for v in variables}
    assert described.pop("time") == 0
    assert described == products.derived.layout.value_references
    derivative = variables.find("Float64[@name='der(plant.v)']")
    assert derivative.get("derivative") == str(described["plant.v"])
    assert "dy_fmi3.c" in products.code.runtime and "dy_fmi2.c" not in products.code.runtime


def test_fmi3_lists_event_indicators_after_the_layouts_references():
    path = EXAMPLES / "events" / "bouncing_ball.yaml"
    products = run(path, target=fmu_target(FmuOptions(fmi=3)))
    root = ET.fromstring(products.code.description)
    references = products.derived.layout.value_references
    events = products.derived.events.events
    indicators = root.findall("ModelStructure/EventIndicator")
    assert [int(e.get("valueReference")) for e in indicators] == [
        max(references.values()) + 1 + k for k in range(len(events))]
    for k, event in enumerate(events):
        variable = root.find(f"ModelVariables/Float64[@name='_event_indicator[{k + 1}]']")
        assert variable.get("valueReference") == indicators[k].get("valueReference")
        assert variable.get("description") == event.label
