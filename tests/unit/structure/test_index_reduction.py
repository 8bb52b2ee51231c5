"""Index reduction (Pantelides, dummy derivatives) and structural singularity, through
the pipeline: which states stay states, which models stay ODEs, the located errors.

The model texts are shared with tests/physics/test_dae.py, which simulates them."""
from __future__ import annotations

import re

import pytest

from dynco.compiler.cli import main
from dynco.compiler.pipeline import run

PENDULUM = """
model: CartesianPendulum
parameters:
  m: {value: 1.0, unit: kg}
  L: {value: 1.0, unit: m}
  g: {value: 9.81, unit: m/s^2}
  theta0: {value: 0.5}
states:
  x: {start: L*sin(theta0), unit: m}
  y: {start: -L*cos(theta0), unit: m}
  vx: {start: 0, unit: m/s}
  vy: {start: 0, unit: m/s}
variables:
  tension: {unit: N/m}
equations:
  - der(x) = vx
  - der(y) = vy
  - m*der(vx) = -tension*x
  - m*der(vy) = -tension*y - m*g
  - x^2 + y^2 = L^2
experiment: {stop_time: 6, output_interval: 0.01, rtol: 1e-10, atol: 1e-12}
"""

RIGID_INERTIAS = """
model: RigidInertias
parameters:
  J1: {value: 0.5, unit: kg*m^2}
  J2: {value: 1.5, unit: kg*m^2}
  tau: {value: 2.0, unit: N*m}
states:
  phi1: {start: 0, unit: rad}
  w1: {start: 0, unit: rad/s}
  phi2: {start: 0, unit: rad}
  w2: {start: 0, unit: rad/s}
variables:
  coupling: {unit: N*m}
outputs:
  a1: {expr: (tau + coupling)/J1, unit: rad/s^2}
equations:
  - der(phi1) = w1
  - J1*der(w1) = tau + coupling
  - der(phi2) = w2
  - J2*der(w2) = -coupling
  - phi1 = phi2
experiment: {stop_time: 2, output_interval: 0.5, rtol: 1e-10, atol: 1e-12}
"""

GEAR = RIGID_INERTIAS.replace("model: RigidInertias", "model: Gear").replace(
    "  tau: {", "  ratio: {value: 3.0}\n  tau: {").replace(
    "J2*der(w2) = -coupling", "J2*der(w2) = -ratio*coupling").replace(
    "phi1 = phi2", "phi1 = ratio*phi2")
"""The rigid inertias joined by a gear: phi1 = ratio*phi2, the second inertia's torque
ratio times the first's."""

PRESCRIBED_POSITION = """
model: PrescribedMass
parameters:
  m: {value: 3.0, unit: kg}
  A: {value: 1.0, unit: m}
  omega: {value: 1.0, unit: 1/s}
states:
  s: {start: 0, unit: m}
  v: {start: 1, unit: m/s}
variables:
  f: {unit: N}
equations:
  - der(s) = v
  - m*der(v) = f
  - s = A*sin(omega*time)
experiment: {stop_time: 4, output_interval: 0.1, rtol: 1e-10, atol: 1e-12}
"""

INDEX_ONE = """
model: Robertson
states:
  y1: {start: 1}
  y2: {start: 0}
variables:
  y3: {}
equations:
  - der(y1) = -0.04*y1 + 1e4*y2*y3
  - der(y2) = 0.04*y1 - 1e4*y2*y3 - 3e7*y2^2
  - y1 + y2 + y3 = 1
experiment: {stop_time: 40, output_interval: 0.5, rtol: 1e-8, atol: 1e-12, solver: ida}
"""


def test_pendulum_keeps_x_and_vx_as_states_and_goes_to_ida(write_model):
    """|y| > |x| at the start: the dummies are der(y) and der(vy), the states x and vx
    (in the slots x_or_y, vx_or_vy of dynamic state selection, which swap them with y
    and vy: structure/state_selection.py), and the constraint stays nonlinear in y, so
    IDA solves it."""
    system = run(write_model(PENDULUM), through="structure").system
    dae = system.implicit
    assert dae is not None and dae.reduced
    assert [u.name for u in dae.unknowns[:2]] == ["x_or_y", "vx_or_vy"]
    assert [d.name for d in dae.derivatives] == ["der(x_or_y)", "der(vx_or_vy)"]
    algebraic = {u.name for u in dae.unknowns[2:]}
    assert {"y_or_x", "vy_or_vx", "tension", "der(y_or_x)", "der(vy_or_vx)", "der(der(y))",
            "der(der(x))"} == algebraic
    assert len(dae.residuals) == len(dae.unknowns) == 9
    assert dae.declared == [False, False, True, True] + [False] * 5


def test_pendulum_started_near_the_horizontal_keeps_y(write_model):
    """The pivot follows the start values: with |x| > |y| y and vy stay states."""
    text = PENDULUM.replace("theta0: {value: 0.5}", "theta0: {value: 1.4}")
    dae = run(write_model(text), through="structure").system.implicit
    assert [u.name for u in dae.unknowns[:2]] == ["y_or_x", "vy_or_vx"]


def test_rigid_inertias_become_an_ode_in_the_first_inertia(write_model):
    system = run(write_model(RIGID_INERTIAS), through="structure").system
    assert system.implicit is None
    assert [s.name for s in system.states] == ["phi1", "w1"]
    assert system.variables[:2] == ["phi2", "w2"]
    assert not system.warnings


def test_a_gear_between_inertias_becomes_an_ode(write_model):
    system = run(write_model(GEAR), through="structure").system
    assert system.implicit is None
    assert [s.name for s in system.states] == ["phi1", "w1"]


def test_prescribed_position_leaves_no_state(write_model):
    system = run(write_model(PRESCRIBED_POSITION), through="structure").system
    assert system.implicit is None and system.states == []
    assert system.variables[:2] == ["s", "v"]


def test_a_start_value_the_constraint_overrides_is_a_warning(write_model, capsys):
    path = write_model(PRESCRIBED_POSITION)
    assert main(["check", str(path)]) == 0
    err = capsys.readouterr().err
    assert "warning" not in err  # v(0) = A*omega*cos(0) = 1 as declared
    text = PRESCRIBED_POSITION.replace("s: {start: 0,", "s: {start: 0.25,")
    path = write_model(text, "moved.yaml")
    assert main(["check", str(path)]) == 0
    err = capsys.readouterr().err
    assert re.search(rf"{re.escape(str(path))}:7:3: warning: the start value 0.25 of s "
                     r"cannot be honoured: the constraints determine s, which is 0 at t = 0",
                     err), err


def test_index_one_dae_forced_to_ida(write_model):
    dae = run(write_model(INDEX_ONE), through="structure").system.implicit
    assert dae is not None and not dae.reduced
    assert [u.name for u in dae.unknowns] == ["y1", "y2", "y3"]
    assert len(dae.derivatives) == 2


def test_without_solver_ida_the_index_one_dae_is_an_ode(write_model):
    system = run(write_model(INDEX_ONE.replace(", solver: ida", "")), through="structure").system
    assert system.implicit is None and [s.name for s in system.states] == ["y1", "y2"]


SINGULAR = [
    ("over-determined", """
model: Over
states:
  x: {start: 0}
variables:
  a: {}
equations:
  - der(x) = -x + a
  - a = 2*x
  - a = 3
""", 9, ["over-determined: three equations `der(x) = -x + a` (line 7), `a = 2*x` (line 8), "
         "`a = 3` (line 9) for two unknowns a, x"]),
    ("over- and under-determined", """
model: OverUnder
states:
  x: {start: 0}
variables:
  a: {}
  b: {}
  c: {}
equations:
  - der(x) = -x
  - x = 2
  - a + b + c = 1
  - a = 2*b
""", 10, ["over-determined: two equations `der(x) = -x` (line 9), `x = 2` (line 10) for "
          "one unknown x",
          "under-determined: two equations `a + b + c = 1` (line 11), `a = 2*b` (line 12) for "
          "three unknowns a, b, c"]),
    ("under-determined", """
model: Under
states:
  x: {start: 0}
variables:
  a: {}
  b: {}
equations:
  - der(x) = -x + a*b
  - a*b = 1
""", 3, ["under-determined: two equations `der(x) = -x + a*b` (line 8), `a*b = 1` (line 9) "
         "for three unknowns a, b, x"]),
]


@pytest.mark.parametrize("case,text,line,fragments", SINGULAR, ids=[c[0] for c in SINGULAR])
def test_structurally_singular_is_located(case, text, line, fragments, write_model, capsys):
    path = write_model(text)
    assert main(["check", str(path)]) == 2
    err = capsys.readouterr().err
    assert re.match(rf"{re.escape(str(path))}:{line}:\d+: error: the system is structurally "
                    "singular", err), err
    for fragment in fragments:
        assert fragment in err, err
    assert "Traceback" not in err


CONSTRAINED = """
model: Constrained
states:
  x: {start: 0}
  v: {start: 0}
variables:
  f: {}
equations:
  - der(x) = v
  - der(v) = f
  - CONSTRAINT
"""


@pytest.mark.parametrize("constraint,message,hint", [
    ("x^3 = time^3", "index reduction needs dummy derivatives among", "dynamic state selection"),
    ("abs(x) = 1 + time", "index reduction has to differentiate `abs(x) = 1 + time` in time",
     "smooth functions")], ids=["singular at the start", "through a kink"])
def test_a_constraint_index_reduction_cannot_take_is_located(constraint, message, hint,
                                                             write_model, capsys):
    path = write_model(CONSTRAINED.replace("CONSTRAINT", constraint))
    assert main(["check", str(path)]) == 2
    err = capsys.readouterr().err
    assert re.match(rf"{re.escape(str(path))}:10:\d+: error: {re.escape(message)}", err), err
    assert hint in err


@pytest.mark.parametrize("command,fragment", [
    (["analyze"], "the analyses work on explicit ODEs"),
    (["build", "--target", "embedded", "--dt", "0.001"],
     "the embedded target integrates explicit ODEs only")])
def test_what_takes_odes_only_refuses_a_dae(command, fragment, write_model, capsys, tmp_path):
    path = write_model(PENDULUM)
    extra = ["-o", str(tmp_path / "out")] if "build" in command else []
    assert main([*command, str(path), *extra]) == 2
    err = capsys.readouterr().err
    assert re.match(rf"{re.escape(str(path))}:1:\d+: error: CartesianPendulum is a DAE "
                    "simulated by IDA", err), err
    assert fragment in err
