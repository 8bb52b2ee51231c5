"""The variational equations Phi' = J(x) Phi that `pipeline.run(..., variational=True)`
appends, against the Jacobian of the Lorenz flow written out by hand."""
import pytest
import sympy

from dynco.compiler.ir.system import derivative_symbol
from dynco.compiler.phases.derive import substituted_assignments
from dynco.compiler.pipeline import run
from dynco.dsl.expr import symbol
from dynco.dsl.source import DyncoError
from tests.conftest import EXAMPLES

LORENZ = EXAMPLES / "lyapunov" / "lorenz.yaml"


def test_lorenz_tangent_equations_are_the_hand_written_jacobian_times_phi():
    system = run(LORENZ, through="structure", variational=True).system
    x, y, z, sigma, rho, beta = (symbol(n) for n in "x y z sigma rho beta".split())
    jacobian = sympy.Matrix([[-sigma, sigma, 0], [rho - z, -1, -x], [y, x, -beta]])
    phi = sympy.Matrix(3, 3, lambda i, j: symbol(f"Phi_{i + 1}_{j + 1}"))
    expected = jacobian * phi
    rates = substituted_assignments(system)
    for i in range(3):
        for j in range(3):
            got = rates[derivative_symbol(f"Phi_{i + 1}_{j + 1}")]
            assert sympy.expand(got - expected[i, j]) == 0
    names = [s.name for s in system.states]
    assert names[:3] == ["x", "y", "z"] and len(names) == 12
    assert [s.start for s in system.states[3:]] == [1, 0, 0, 0, 1, 0, 0, 0, 1]
    assert system.states[0].start == symbol("x__start")
    assert {p.name: float(p.value) for p in system.parameters}["y__start"] == 1.0


def test_a_time_dependent_model_is_refused_with_its_location(write_model):
    path = write_model("""
model: Forced
states:
  x: {start: 0}
equations:
  - der(x) = -x + time
""")
    with pytest.raises(DyncoError) as caught:
        run(path, through="structure", variational=True)
    assert "autonomous" in str(caught.value)
    assert caught.value.loc.file == str(path) and caught.value.loc.line == 1
