"""Transport delays without a C compiler: the located errors of bad delay() calls (a
delay time that varies, is not positive or exceeds its maximum, has the wrong unit, or is
shorter than the embedded step), the lowering to a recorded input and the read of a delay
line, and its zero derivative in the Jacobian."""
from __future__ import annotations

import pytest
import sympy

from dynco.compiler.pipeline import read, run
from dynco.compiler.targets.embedded.build import embedded_target, resolve_options
from dynco.dsl.delays import delayed
from dynco.dsl.expr import symbol
from dynco.dsl.source import DyncoError
from tests.conftest import assert_check_fails_located

MODEL = """
model: Delayed
parameters:
  T: {value: 1, unit: s}
  k: {value: 2, unit: 1/s}
states:
  x: {start: 1}
equations:
  - der(x) = -k*delay(x, T)
"""
CALL = "delay(x, T)"
CASES = [
    ("a state as the delay", "delay(x, x)", "uses x, which is not a parameter"),
    ("time as the delay", "delay(x, time)", "varies in time"),
    ("zero delay", "delay(x, 0)", "is 0; it must be positive"),
    ("negative delay", "delay(x, -T)", "is -1; it must be positive"),
    ("delay beyond its maximum", "delay(x, T, 0.5)", "exceeds the maximum delay 0.5"),
    ("a delay of a delay's time", "delay(x, delay(T, T))", "varies in time"),
    ("no delay time", "delay(x)", "delay() takes 2 to 3 arguments"),
    ("a delay in metres", "delay(x, T*k*T*k)", "the delay time of delay(x, T^2*k^2)"),
]


@pytest.mark.parametrize("case,call,fragment", CASES, ids=[c[0] for c in CASES])
def test_bad_delay_is_a_located_error(write_model, capsys, case, call, fragment):
    assert_check_fails_located(write_model(MODEL.replace(CALL, call)), 8, fragment, capsys)


def test_the_call_becomes_a_recorded_input_and_the_read_of_its_line(write_model):
    products = run(write_model(MODEL.replace(CALL, "delay(2*x, T, 3)")), through="derive")
    line, = products.system.delays
    assert (line.input, line.time, line.max_time) == ("_delay0", symbol("T"), 3)
    derived = products.derived
    assert derived.rhs.results == [(0, -symbol("k") * delayed(0, symbol("T")))]
    assert derived.delays.inputs.results == [(0, 2 * symbol("x"))]
    assert [e for _, e in derived.delays.times.results] == [symbol("T"), 3]
    assert derived.jacobian.results == []  # the history does not move with x
    assert "_delay0" in derived.column_names


def test_nested_delays_read_inner_lines_first(write_model):
    products = run(write_model(MODEL.replace(CALL, "delay(delay(x, T), 2*T)")),
                   through="derive")
    inner, outer = products.system.delays
    assert (inner.time, outer.time) == (symbol("T"), 2 * symbol("T"))
    assert products.derived.delays.inputs.results[1] == (1, delayed(0, symbol("T")))


def test_a_delay_keeps_the_unit_of_what_it_delays(write_model, capsys):
    text = MODEL.replace("  x: {start: 1}", "  x: {start: 1, unit: m}").replace(
        "-k*delay(x, T)", "-k*delay(x/T, T)")
    assert_check_fails_located(write_model(text), 8, "unit mismatch", capsys)


def test_embedded_step_longer_than_the_delay_is_refused(write_model):
    path = write_model(MODEL)
    options = resolve_options(read(path), method="rk4", dt=2.0)
    with pytest.raises(DyncoError, match="shorter than the step dt = 2 s"):
        run(path, target=embedded_target(options))


def test_embedded_ring_holds_the_maximum_delay(write_model):
    path = write_model(MODEL.replace(CALL, "delay(x, T, 2.5)"))
    options = resolve_options(read(path), method="rk4", dt=0.01)
    code = run(path, target=embedded_target(options)).code
    header = next(text for name, text in code.files.items() if name.endswith(".h"))
    assert "double delay_v[1][254];" in header  # 2.5 s / 0.01 s + 4
    assert {"delayed.c", "delayed.h"} <= code.files.keys()
    assert not any("alloc(" in text for name, text in code.files.items()
                   if name in ("delayed.c", "delayed.h"))


def test_delays_refused_in_a_dae(write_model):
    text = MODEL + "experiment: {solver: ida}\n"
    with pytest.raises(DyncoError, match="cannot combine with delays"):
        run(write_model(text), through="derive")


def test_delay_derivative_is_zero():
    line = delayed(sympy.Integer(0), symbol("T"))
    assert sympy.diff(line, symbol("T")) == 0 and sympy.diff(3 * line, symbol("x")) == 0


def test_analyses_and_fmus_refuse_delays(write_model, capsys):
    from dynco.compiler.cli import main
    path = write_model(MODEL)
    assert main(["analyze", str(path)]) == 2
    assert "analyses evaluate the right-hand side without a history" in capsys.readouterr().err
    assert main(["build", "--target", "fmu", str(path), "-o", str(path.parent / "f")]) == 2
    assert "whose history dynco's FMUs do not keep" in capsys.readouterr().err
