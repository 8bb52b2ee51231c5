"""The C printer's direct path for in-order blocks (the CasADi path's algorithm) writes
exactly what sympy's printer writes for the same expressions, in double and in float."""
from __future__ import annotations

import importlib
from pathlib import Path

import pytest
import sympy

from dynco.compiler import pipeline
from dynco.compiler.targets import c_printer, simulation
from tests.unit.derive.test_casadi_path import nonlinear_chain

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"
derive_phase = importlib.import_module("dynco.compiler.phases.derive")


def in_order_expressions(path: Path, monkeypatch) -> tuple:
    monkeypatch.setattr(derive_phase, "CASADI_STATES", 0)
    derived = pipeline.run(path).derived
    blocks = [derived.rhs, derived.jacobian, derived.columns]
    assert all(block.in_order for block in blocks)
    return derived.layout, [e for block in blocks for pair in block.temporaries + block.results
                            for e in pair if isinstance(e, sympy.Basic)]


def printed_both_ways(layout, expressions, real_type: str) -> tuple[list, list, int]:
    printer = c_printer.CPrinter(layout, simulation._access(layout), real_type)
    printer._settings["order"] = "none"  # as block() prints an in-order block
    direct = 0
    for expr in expressions:
        try:
            printer._direct(expr)
            direct += 1
        except c_printer._Indirect:
            pass
    return ([printer.in_order(e) for e in expressions],
            [printer.doprint(e) for e in expressions], direct)


@pytest.mark.parametrize("real_type", ["double", "float"])
@pytest.mark.parametrize("model", ["testset/pleiades.yaml", "testset/arenstorf.yaml",
                                   "hydraulic/cascade_sine.yaml", "nonlinear chain"])
def test_direct_printing_equals_sympys(model, real_type, write_model, monkeypatch):
    path = write_model(nonlinear_chain(4)) if model == "nonlinear chain" else EXAMPLES / model
    layout, expressions = in_order_expressions(path, monkeypatch)
    ours, sympys, direct = printed_both_ways(layout, expressions, real_type)
    assert ours == sympys
    assert direct >= 0.5 * len(expressions)  # the direct path is the one compared


def test_products_signs_and_powers_print_as_sympy_prints_them(write_model, monkeypatch):
    layout, expressions = in_order_expressions(write_model(nonlinear_chain(2)), monkeypatch)
    x, v = sorted((s for s in layout.slots if s.name in ("x0", "v0")), key=str)
    cases = [sympy.Mul(-1, x, v, evaluate=False), sympy.Mul(-2, x, evaluate=False),
             sympy.Mul(-1, sympy.Add(x, v, evaluate=False), evaluate=False),
             sympy.Mul(x, sympy.Pow(sympy.Mul(x, v, evaluate=False), -1, evaluate=False),
                       evaluate=False),
             sympy.Mul(x, sympy.Pow(v, sympy.Rational(-3, 2), evaluate=False),
                       sympy.Pow(x, -2, evaluate=False), evaluate=False),
             sympy.Add(x, sympy.Mul(-1, v, evaluate=False), sympy.Integer(-3), evaluate=False),
             sympy.Pow(sympy.Add(x, v, evaluate=False), sympy.Float(-1.5), evaluate=False),
             sympy.Pow(x, sympy.Rational(1, 3), evaluate=False),
             sympy.Pow(sympy.Mul(-1, x, evaluate=False), 3, evaluate=False),
             sympy.Mul(sympy.Rational(-1, 2), sympy.sin(x, evaluate=False), evaluate=False),
             sympy.Mul(sympy.Float(-0.25), x, evaluate=False)]
    ours, sympys, direct = printed_both_ways(layout, cases, "double")
    assert ours == sympys
    assert direct == len(cases)
