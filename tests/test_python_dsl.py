"""The Python DSL builds the same ModelIR as YAML: identical C for the hydraulic actuator."""
from __future__ import annotations

import inspect

import pytest

from dynco.compiler import simulate
from dynco.compiler.pipeline import run
from dynco.compiler.targets.simulation import generate
from dynco.dsl import DyncoError, Model, der
from tests.conftest import MODELS


def hydraulic_actuator() -> Model:
    m = Model("HydraulicActuator")
    M = m.parameter("M", 128.7, unit="kg", doc="moving mass")
    B = m.parameter("B", 162.73, unit="N*s/m")
    A = m.parameter("A", 1.075e-3, unit="m^2")
    V = m.parameter("V", 0.874e-3, unit="m^3")
    beta = m.parameter("beta", 1.4e8, unit="Pa")
    Kc = m.parameter("Kc", 2.5e-12, unit="m^5/(N*s)")
    KQ = m.parameter("KQ", 0.76, unit="m^2/s")
    u = m.input("u", unit="m")
    FL = m.input("FL", value=0, unit="N")
    y = m.state("y", start=0, unit="m")
    v = m.state("v", start=0, unit="m/s")
    pD = m.state("pD", start=0, unit="Pa", nominal=1e6)
    m.output("pos", y)
    m.equation(der(y), v)
    m.equation(M * der(v), -B * v + A * pD - FL)
    m.equation(V / (4 * beta) * der(pD), -A * v - Kc * pD + KQ * u)
    return m


def test_yaml_and_python_generate_identical_c():
    from_yaml = run(MODELS / "hydraulic" / "actuator.yaml", target=generate).code
    from_python = run(hydraulic_actuator(), target=generate).code
    assert from_python.files == from_yaml.files


def test_python_model_simulates_with_components():
    loop = Model("TankLoop")
    tank = loop.component("tank", _tank())
    k = loop.parameter("k", 2.0, unit="1/s")
    loop.connect("inflow", tank.q)
    loop.variable("inflow", k * (1.0 - tank.h), unit="m/s")
    loop.output("level", tank.h, unit="m")
    loop.experiment(stop_time=5.0, output_interval=0.5)
    res = simulate(loop)
    # h' = k (1 - h), h(0) = 0  ->  h = 1 - exp(-k t)
    import numpy as np
    np.testing.assert_allclose(res.level, 1 - np.exp(-2.0 * res.time), atol=1e-5)


def _tank() -> Model:
    tank = Model("Tank")
    q = tank.input("q", unit="m/s")
    h = tank.state("h", start=0.0, unit="m")
    tank.equation(der(h), q)
    return tank


def test_python_dsl_errors_point_at_the_users_line():
    m = Model("Bad")
    m.state("x", unit="m")
    m.equation("der(x) = y")  # the line the error must name
    line = inspect.currentframe().f_lineno - 1
    with pytest.raises(DyncoError) as info:
        m.build()
    assert (info.value.loc.file, info.value.loc.line) == (__file__, line)
    assert "unknown name 'y'" in info.value.message
