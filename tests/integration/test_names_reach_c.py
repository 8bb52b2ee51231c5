"""Whatever passes `dynco check` compiles, and computes what the model says: names that C
would read as something else, and literals C cannot hold, are caught or printed right."""
from __future__ import annotations

import math
import re
import shutil
import subprocess

import pytest

from dynco.compiler.api import simulate
from dynco.compiler.build import PACKAGE_ROOT
from dynco.compiler.cli import main
from dynco.dsl.names import check_identifier
from dynco.dsl.source import DyncoError, SourceLoc

DECAY = """
model: {name}
inputs:
  {inp}: {{value: 1}}
states:
  x: {{start: 1}}
equations:
  - der(x) = -{inp}*x
outputs:
  {out}: x
embedded: {{dt: 0.01, method: rk4}}
"""


def _check(write_model, text: str, capsys) -> tuple[int, str]:
    status = main(["check", str(write_model(text))])
    return status, capsys.readouterr().err


@pytest.mark.parametrize("output", ["t: t", "NAN: NAN", "y: y", "p: 2*p"])
def test_an_output_defined_by_itself_is_refused(write_model, capsys, output):
    name = output.split(":")[0]
    text = DECAY.format(name="M", inp="k", out="z").replace("  z: x", "  z: x\n  " + output)
    status, err = _check(write_model, text, capsys)
    assert status == 2
    assert re.search(r"model\.yaml:10:3: error: output '.*' is defined by itself", err) or \
        (name == "NAN" and "model.yaml:10:3: error" in err)


def test_outputs_in_a_circle_are_refused(write_model, capsys):
    text = DECAY.format(name="M", inp="k", out="a").replace("  a: x", "  a: b + x\n  b: a")
    status, err = _check(write_model, text, capsys)
    assert status == 2 and "outputs defined in a circle: a -> b -> a" in err


def test_an_output_may_use_another_output(write_model):
    text = DECAY.format(name="M", inp="k", out="a").replace("  a: x", "  a: x\n  b: 2*a + time")
    res = simulate(write_model(text), stop_time=1.0, rtol=1e-10, atol=1e-12)
    assert res.b[-1] == pytest.approx(2 * math.exp(-1.0) + 1.0, rel=1e-8)


@pytest.mark.parametrize("name", ["EOF", "NAN", "INFINITY", "HUGE_VAL", "BUFSIZ"])
@pytest.mark.parametrize("role", ["inp", "out"])
def test_c_library_macro_names_are_refused(write_model, capsys, name, role):
    names = {"inp": "k", "out": "z", role: name}
    status, err = _check(write_model, DECAY.format(name="M", **names), capsys)
    line = 3 if role == "inp" else 9
    assert status == 2
    assert f"model.yaml:{line}:3: error:" in err and "macro of the C standard library" in err


@pytest.mark.parametrize("model_name", ["Dy", "DY", "Dynco_main", "DyCar", "Math", "Stdio"])
def test_model_names_that_clash_with_generated_or_system_files(write_model, capsys,
                                                              model_name):
    status, err = _check(write_model, DECAY.format(name=model_name, inp="k", out="z"), capsys)
    assert status == 2 and "model.yaml:1:8: error: model name" in err


def test_near_miss_names_build_and_run_on_both_targets(write_model, tmp_path, capsys):
    path = write_model(DECAY.format(name="DynamicCar", inp="EOF_", out="NAN_"))
    assert main(["build", str(path), "--target", "embedded", "-o", str(tmp_path / "e")]) == 0
    res = simulate(path, stop_time=1.0, rtol=1e-10, atol=1e-12)
    assert res.NAN_[-1] == pytest.approx(math.exp(-1.0), rel=1e-8)


@pytest.mark.parametrize("factor, rate", [
    ("3^41*1e-19", 3 ** 41 * 1e-19),
    ("2^63*1e-19", 2 ** 63 * 1e-19),
    ("123456789012345678901234567890*1e-29", 1.2345678901234568),
])
def test_integer_literals_beyond_64_bits_reach_c_as_doubles(write_model, tmp_path, factor, rate):
    text = DECAY.format(name="M", inp="k", out="z").replace("-k*x", f"-{factor}*x")
    path = write_model(text)
    res = simulate(path, stop_time=1.0, rtol=1e-10, atol=1e-12)
    assert res.z[-1] == pytest.approx(math.exp(-rate), rel=1e-6)
    assert main(["build", str(path), "--target", "embedded", "-o", str(tmp_path / "e")]) == 0


def _included_standard_headers() -> list[str]:
    found: set[str] = set()
    for folder in ("compiler/templates", "runtime_c"):
        for path in (PACKAGE_ROOT / folder).iterdir():
            if path.is_file():
                found.update(re.findall(r"#include <([a-z0-9_]+\.h)>", path.read_text()))
    return sorted(found)


def test_every_macro_of_the_included_standard_headers_is_refused():
    headers = _included_standard_headers()
    assert "math.h" in headers and "stdio.h" in headers
    source = "".join(f"#include <{h}>\n" for h in headers)
    done = subprocess.run([shutil.which("cc") or "gcc", "-std=c99", "-dM", "-E", "-x", "c", "-"],
                          input=source, capture_output=True, text=True, check=True)
    macros = {line.split()[1].split("(")[0] for line in done.stdout.splitlines()}
    accepted = []
    for name in sorted(m for m in macros if re.fullmatch(r"[A-Za-z][A-Za-z0-9_]*", m)):
        try:
            check_identifier(name, SourceLoc("t"), "input")
            accepted.append(name)
        except DyncoError:
            pass
    assert accepted == []
