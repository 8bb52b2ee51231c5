"""libyaml's composer (dsl/yaml_guard.py `_compose_quickly`) gives the guarded pure-Python
composer's tree, node for node with marks and styles, on every model file of the
repository, and declines every input the guarded composer refuses, which then says what is
wrong as before."""
from __future__ import annotations

import pytest
import yaml

from dynco.dsl import yaml_guard
from dynco.dsl.source import DyncoError
from tests.conftest import REPO
from tests.unit.cli.test_limits import CASES

pytestmark = pytest.mark.skipif(not yaml.__with_libyaml__, reason="PyYAML without libyaml")

MODEL_FILES = sorted(p for folder in ("examples", "models") for p in (REPO / folder).rglob("*.yaml"))


def shape(node):
    """Everything of a node the readers use, recursively."""
    if node is None:
        return None
    marks = (node.start_mark.line, node.start_mark.column, node.start_mark.index,
             node.end_mark.line, node.end_mark.column, node.end_mark.index)
    head = (type(node).__name__, node.tag, getattr(node, "style", None),
            getattr(node, "flow_style", None), marks)
    if isinstance(node, yaml.ScalarNode):
        return head + (node.value,)
    if isinstance(node, yaml.SequenceNode):
        return head + tuple(shape(item) for item in node.value)
    return head + tuple((shape(key), shape(value)) for key, value in node.value)


def test_there_are_model_files():
    assert len(MODEL_FILES) > 50


@pytest.mark.parametrize("path", MODEL_FILES, ids=lambda p: str(p.relative_to(REPO)))
def test_libyaml_gives_the_guarded_tree(path):
    text = path.read_text()
    certain, root = yaml_guard._compose_quickly(text)
    assert certain or "!" in text
    if certain:
        assert shape(root) == shape(yaml_guard._compose_guarded(text, str(path)))


REFUSED = [(case, data) for case, data, *_ in CASES if isinstance(data, str)] + [
    ("syntax error", "model: X\ndoc: [1, 2\n"), ("two documents", "model: X\n---\nmodel: Y\n"),
    ("nested 40 deep, within libyaml's own limit", f"model: X\ndoc: {'[' * 40}1{']' * 40}\n")]
ACCEPTED = {case for case, *_ in CASES if case.startswith("unit ") or case.startswith("long ")
            and "name" in case or case in ("ss block too big", "huge literal in an expression")}
"""Cases refused later, by the readers, not by the composer."""


@pytest.mark.parametrize("case,text", REFUSED, ids=[case for case, _ in REFUSED])
def test_the_quick_path_declines_what_the_guarded_composer_refuses(case, text):
    if case in ACCEPTED:
        certain, root = yaml_guard._compose_quickly(text)
        assert certain and shape(root) == shape(yaml_guard._compose_guarded(text, "m.yaml"))
        return
    with pytest.raises(DyncoError):
        yaml_guard._compose_guarded(text, "model.yaml")
    assert yaml_guard._compose_quickly(text) == (False, None)


def test_an_alias_inside_its_own_anchor_is_left_to_the_guarded_composer():
    text = "model: X\ndoc: &a [1, *a]\n"
    assert yaml_guard._compose_quickly(text) == (False, None)
    assert shape(yaml_guard._compose(text, "m.yaml").value[1][1].value[0]) == \
        shape(yaml_guard._compose_guarded(text, "m.yaml").value[1][1].value[0])
