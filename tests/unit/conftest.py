"""The unit layer needs no C compiler: a test here that tries to run one fails.

Every test gets an empty build cache of its own (a build cached by an earlier test cannot
hide a compilation), and every subprocess is checked: a C or C++ compiler, whatever it is
called (`cc`, `gcc`, `$CC`, `arm-none-eabi-gcc`, `clang++` ...), or an executable out of
the build cache fails the test. Tests that build or run generated C belong in
tests/integration/ or tests/physics/."""
from __future__ import annotations

import os
import re
import subprocess
from pathlib import Path

import pytest

from dynco.compiler import build

_COMPILER = re.compile(r"^(.*-)?(cc|gcc|g\+\+|c\+\+|clang|clang\+\+|cpp)(-[0-9.]+)?$")


def _program(args) -> str:
    if isinstance(args, (str, bytes, os.PathLike)):
        text = os.fsdecode(args)
        return text.split()[0] if text.split() else text
    return os.fsdecode(list(args)[0])


@pytest.fixture(autouse=True)
def _no_c_compiler(monkeypatch, tmp_path_factory, request):
    cache = tmp_path_factory.mktemp("unit-cache")
    monkeypatch.setenv("DYNCO_CACHE_DIR", str(cache))
    compilers = {Path(c).name for c in (os.environ.get("CC"), os.environ.get("CXX"),
                                        build.compiler()) if c}
    tried: list[str] = []

    def refuse(program: str) -> None:
        tried.append(program)
        pytest.fail(f"{request.node.nodeid} runs {program}: a unit test needs no C compiler "
                    "(move it to tests/integration/)", pytrace=False)

    class Guarded(subprocess.Popen):
        def __init__(self, args, *rest, **kwargs):
            program = _program(args)
            name = Path(program).name
            if _COMPILER.match(name) or name in compilers or \
                    Path(program).resolve().is_relative_to(cache):
                refuse(program)
            super().__init__(args, *rest, **kwargs)

    def no_compiler(command, stem):
        refuse(command[0])

    monkeypatch.setattr(subprocess, "Popen", Guarded)
    monkeypatch.setattr(build, "_run_compiler", no_compiler)
    yield
    call = getattr(request.node, "_unit_call_report", None)
    if tried and call is not None and call.passed:  # it caught the failure itself
        pytest.fail(f"{request.node.nodeid} tried to run the C compiler: {tried[0]}",
                    pytrace=False)


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    outcome = yield
    if call.when == "call":
        item._unit_call_report = outcome.get_result()
