"""Shared fixtures: a private build cache, and helpers to write model files."""
from __future__ import annotations

import re
import textwrap
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parent.parent
EXAMPLES = REPO / "examples"
MODELS = REPO / "models"


@pytest.fixture(autouse=True, scope="session")
def _private_cache(tmp_path_factory):
    mp = pytest.MonkeyPatch()
    mp.setenv("DYNCO_CACHE_DIR", str(tmp_path_factory.mktemp("dynco-cache")))
    yield
    mp.undo()


@pytest.fixture
def write_model(tmp_path):
    """Write a dedented model file into tmp_path and return its path."""
    def write(text: str, name: str = "model.yaml") -> Path:
        path = tmp_path / name
        path.write_text(textwrap.dedent(text).lstrip("\n"))
        return path
    return write


def assert_check_fails_located(path: Path, line: int, fragment: str, capsys) -> None:
    """`dynco check path` exits 2 with `path:line:col: error: ...fragment...`, no traceback."""
    from dynco.compiler.cli import main
    status = main(["check", str(path)])
    err = capsys.readouterr().err
    assert status == 2, err
    assert re.match(rf"{re.escape(str(path))}:{line}:\d+: error: ", err), err
    assert fragment in err, err
    assert "Traceback" not in err


def assert_check_fails_at(path: Path, line_start: str, fragment: str, capsys) -> None:
    """The same, at the first line of the file that starts with `line_start`."""
    line = next(i for i, t in enumerate(path.read_text().splitlines(), 1)
                if t.startswith(line_start))
    assert_check_fails_located(path, line, fragment, capsys)


@pytest.fixture
def analyze_json(capsys):
    """Run `dynco analyze MODEL ARGS... --json` in-process and return the parsed report."""
    import json

    from dynco.compiler.cli import main

    def analyze(*args) -> dict:
        capsys.readouterr()
        status = main(["analyze", *map(str, args), "--json"])
        captured = capsys.readouterr()
        assert status == 0, captured.err
        return json.loads(captured.out)
    return analyze


def run_host(build):
    """Run an embedded build's host harness over the model's stop time and read its CSV."""
    import subprocess

    from dynco.compiler.api import read_csv

    csv = build.out_dir / "run.csv"
    subprocess.run([str(build.host), "--output", str(csv)], check=True)
    return read_csv(csv)
