"""Vector and matrix states, parameters and variables (`shape:`): read as scalar elements,
matrix expressions expanded element by element, shape errors located."""
import pytest
import sympy

from dynco.compiler.pipeline import run
from dynco.dsl.expr import der, symbol
from dynco.dsl.yaml.model import load_model_file
from tests.conftest import MODELS, assert_check_fails_located

HEADER = """
model: Shaped
parameters:
  A: {shape: [2, 2], value: [[1, 2], [3, 4]]}
  k: {value: 2}
states:
  P: {shape: [2, 2], symmetric: true, start: "k*identity(2)"}
  v: {shape: [2], start: [1, -1]}
"""


def _model(write_model, body):
    return load_model_file(write_model(HEADER + body))


def test_matrix_equations_become_one_scalar_equation_per_distinct_element(write_model):
    model = _model(write_model, """
equations:
  - der(P) = A*P + P*transpose(A) - trace(P)*identity(2)
  - der(v) = A*v
""")
    assert sorted(model.states) == ["P_1_1", "P_1_2", "P_2_2", "v_1", "v_2"]
    assert [model.states[n].start for n in ("P_1_1", "P_1_2", "P_2_2")] == [symbol("k"), 0,
                                                                       symbol("k")]
    A = sympy.Matrix([[1, 2], [3, 4]])
    P = sympy.Matrix([[symbol("P_1_1"), symbol("P_1_2")], [symbol("P_1_2"), symbol("P_2_2")]])
    expected = A * P + P * A.T - P.trace() * sympy.eye(2)
    by_lhs = {eq.lhs: eq.rhs for eq in model.equations}
    assert len(model.equations) == 5  # 3 for symmetric P, 2 for v
    A_symbols = sympy.Matrix(2, 2, lambda i, j: symbol(f"A_{i + 1}_{j + 1}"))
    values = {A_symbols[i, j]: A[i, j] for i in range(2) for j in range(2)}
    for (i, j) in ((0, 0), (0, 1), (1, 1)):
        got = by_lhs[der(symbol(f"P_{i + 1}_{j + 1}"))].xreplace(values)
        assert sympy.expand(got - expected[i, j]) == 0
    assert sympy.expand(by_lhs[der(symbol("v_2"))] - (A_symbols[1, 0] * symbol("v_1")
                                                    + A_symbols[1, 1] * symbol("v_2"))) == 0


def test_inverse_and_quadratic_forms_reach_the_equation_system(write_model):
    path = write_model(HEADER + """
variables:
  G: {shape: [2, 2], expr: "diag(0, k^2)"}
  q: {expr: "sqrt(trace(inverse(P)*G))"}
outputs:
  V: {expr: "transpose(v)*inverse(P)*v"}
equations:
  - der(P) = q*P
  - der(v) = -v
""")
    system = run(path, through="structure").system
    outputs = dict(system.outputs)
    p11, p12, p22, v1, v2 = (symbol(n) for n in "P_1_1 P_1_2 P_2_2 v_1 v_2".split())
    det = p11 * p22 - p12 ** 2
    expected = (p22 * v1 ** 2 - 2 * p12 * v1 * v2 + p11 * v2 ** 2) / det
    assert sympy.simplify(outputs["V"] - expected) == 0


def test_the_chernousko_model_reads_as_three_scalar_q_equations():
    model = load_model_file(MODELS / "uncertain" / "chernousko_ellipsoid.yaml")
    assert [n for n in model.states if n.startswith("Q")] == ["Q_1_1", "Q_1_2", "Q_2_2"]


@pytest.mark.parametrize("equation, line_fragment", [
    ("der(P) = A*v", "the left side is a 2x2 matrix, the right side a 2x1 matrix"),
    ("der(P) = A + v", "cannot add a 2x1 matrix and a 2x2 matrix"),
    ("der(v) = A*transpose(v)", "cannot multiply a 2x2 matrix by a 1x2 matrix"),
    ("der(P) = P + 1", "cannot add a number and a 2x2 matrix"),
    ("der(P) = sin(P)", "a 2x2 matrix where a number is needed"),
    ("der(P) = P^2", "a matrix cannot be raised to a power"),
    ("der(P) = P/P", "cannot divide by a matrix"),
    ("der(P) = trace(v)*P", "trace() takes a square matrix"),
    ("der(v_1) = v", "the left side is a number, the right side a 2x1 matrix"),
])
def test_shape_mismatches_are_located_errors(write_model, capsys, equation, line_fragment):
    path = write_model(HEADER + f"equations:\n  - {equation}\n  - der(v_2) = 0\n")
    assert_check_fails_located(path, 9, line_fragment, capsys)


@pytest.mark.parametrize("declaration, fragment", [
    ("Q: {shape: [2, 3], symmetric: true}", "declared symmetric but is 2x3"),
    ("Q: {shape: [2, 2], start: [[1, 2], [3, 4]], symmetric: true}", "is not symmetric"),
    ("Q: {shape: [2, 2], start: [[1, 2]]}", "is a 1x2 matrix, but its shape is a 2x2 matrix"),
    ("Q: {shape: [0]}", "whole numbers >= 1"),
    ("Q: {shape: 3}", "a list of one or two sizes"),
    ("Q: {start: 1, symmetric: true}", "symmetric but has no shape"),
    ("P_1_1: {start: 0}", "'P_1_1' is declared too"),
    ("A: {start: 0}", "'A' is shaped and 'A' is declared too"),
    ("B: {shape: [2]}", "parameter 'B' has no value"),
])
def test_bad_shaped_declarations_are_located_errors(write_model, capsys, declaration, fragment):
    text = HEADER.replace("states:\n", f"states:\n  {declaration}\n", 1)
    if declaration.startswith(("P_1_1", "B")):  # a parameter, read before P
        parameter = declaration.replace("start", "value")
        text = text.replace(f"  {declaration}\n", "").replace(
            "parameters:\n", f"parameters:\n  {parameter}\n")
    path = write_model(text)
    from dynco.compiler.cli import main
    status = main(["check", str(path)])
    err = capsys.readouterr().err
    assert status == 2 and fragment in err and "Traceback" not in err, err
    assert err.startswith(f"{path}:"), err
