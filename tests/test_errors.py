"""Bad input: a located one-paragraph error, exit status 2, and nothing that looks built."""
from __future__ import annotations

import re
import subprocess
import sys

import pytest

from dynco.compiler.cli import main

GOOD = """
model: Tank
parameters:
  A: {value: 2.0, unit: m^2}
  k: {value: 0.1, unit: m^2.5/s}
states:
  h: {start: 1.0, unit: m}
equations:
  - A*der(h) = -k*sqrt(h)
"""

# (case, file text, expected line, expected message fragment)
CASES = [
    ("yaml syntax", "model: X\nstates:\n  h: {start: 1\n", 4, "YAML syntax error"),
    ("unknown top-level key", GOOD + "solver_options: {}\n", 9, "unknown key 'solver_options'"),
    ("unknown name", GOOD.replace("-k*sqrt(h)", "-k*sqrt(hh)"), 8, "unknown name 'hh'"),
    ("import", GOOD.replace("-k*sqrt(h)", "__import__('os').system('true')"), 8,
     "strings are not allowed"),
    ("import without a string", GOOD.replace("-k*sqrt(h)", "__import__(h)"), 8,
     "names may not start with '_' ('__import__')"),
    ("attribute access", GOOD.replace("-k*sqrt(h)", "h.__class__"), 8,
     "names may not start with '_' ('__class__')"),
    # quoted: unquoted, YAML reads `q: q` as a mapping before the expression parser sees it
    ("lambda", GOOD.replace("- A*der(h) = -k*sqrt(h)", '- "A*der(h) = (lambda q: q)(h)"'), 8,
     "the Python keyword 'lambda' is not part of the expression language"),
    ("comprehension", GOOD.replace("-k*sqrt(h)", "sum([h for h in (1, 2)])"), 8,
     "square brackets are not allowed"),
    ("duplicate name", GOOD.replace("states:\n", "states:\n  A: {start: 0}\n"), 6,
     "duplicate name 'A'"),
    ("duplicate key", GOOD.replace("  k: {", "  A: {value: 1}\n  k: {"), 4, "duplicate name 'A'"),
    ("C keyword", GOOD.replace("  k: {value", "  int: {value").replace("-k*", "-int*"), 4,
     "C keyword"),
    ("generated identifier", GOOD.replace("  k: {value", "  dy_k: {value").replace("-k*", "-dy_k*"),
     4, "generated identifiers"),
    ("state without equation", GOOD.replace("states:\n", "states:\n  z: {start: 0}\n"), 6,
     "state z has no equation"),
    ("state with two equations", GOOD + "  - der(h) = 1\n", 9, "two equations"),
    ("not solvable for derivative", GOOD.replace("A*der(h) = -k*sqrt(h)", "A*der(h)^2 = k*sqrt(h)*der(h)"), 8,
     "cannot be solved"),
    ("algebraic cycle", GOOD.replace("equations:", "variables:\n  a: b + h\n  b: a - h\nequations:"),
     8, "algebraic loop"),
    ("unit mismatch", GOOD.replace("-k*sqrt(h)", "-k*h"), 8, "unit mismatch"),
    ("non-numeric parameter", GOOD.replace("value: 2.0", "value: two"), 3, "'two'"),
    ("non-finite parameter", GOOD.replace("value: 2.0", "value: .inf"), 3,
     "value of parameter A is not a finite number, got '.inf'"),
]


def _run_check(path, capsys) -> tuple[int, str]:
    status = main(["check", str(path)])
    return status, capsys.readouterr().err


@pytest.mark.parametrize("case,text,line,fragment", CASES, ids=[c[0] for c in CASES])
def test_bad_input_is_located(case, text, line, fragment, write_model, capsys):
    path = write_model(text)
    status, err = _run_check(path, capsys)
    assert status == 2, err
    assert re.match(rf"{re.escape(str(path))}:{line}:\d+: error: ", err), err
    assert fragment in err
    assert "Traceback" not in err
    assert len(err.strip().splitlines()) <= 4


def test_algebraic_cycle_names_the_variables(write_model, capsys):
    path = write_model(GOOD.replace("equations:", "variables:\n  a: b + h\n  b: a - h\nequations:"))
    _, err = _run_check(path, capsys)
    assert "a, b" in err


def test_unit_mismatch_names_both_dimensions(write_model, capsys):
    path = write_model(GOOD.replace("-k*sqrt(h)", "-k*h"))
    _, err = _run_check(path, capsys)
    assert "m^3/s" in err and "m^(7/2)/s" in err


def test_missing_component_file(write_model, capsys):
    path = write_model("model: Loop\ncomponents:\n  plant: {model: nowhere.yaml}\n")
    status, err = _run_check(path, capsys)
    assert status == 2
    assert f"{path}:3:" in err and "not found" in err


def test_component_including_itself(write_model, capsys):
    path = write_model("model: Loop\ncomponents:\n  me: {model: model.yaml}\n")
    status, err = _run_check(path, capsys)
    assert status == 2 and "includes itself" in err


def test_failed_build_leaves_no_output(write_model, tmp_path, capsys):
    path = write_model(GOOD.replace("-k*sqrt(h)", "-k*h"))
    out = tmp_path / "out"
    assert main(["build", str(path), "-o", str(out)]) == 2
    assert not out.exists()
    assert main(["simulate", str(path), "--output", str(tmp_path / "r.csv")]) == 2
    assert not (tmp_path / "r.csv").exists()


def test_cli_prints_no_traceback_as_a_process(write_model):
    path = write_model(GOOD.replace("sqrt(h)", "sqrt(h"))
    done = subprocess.run([sys.executable, "-m", "dynco.compiler.cli", "check", str(path)],
                          capture_output=True, text=True)
    assert done.returncode == 2
    assert "error:" in done.stderr and "Traceback" not in done.stderr


def test_a_flow_mapping_broken_by_a_comma_hints_at_quoting(write_model, capsys):
    path = write_model(GOOD + "outputs:\n  s: {expr: min(max(h, -A), A), unit: m}\n")
    status, err = _run_check(path, capsys)
    assert status == 2
    assert f"{path}:10:24: error: unknown key '-A)' in output s" in err
    assert 'quote an expression that has commas, e.g. {expr: "min(max(v, -V), V)"' in err
