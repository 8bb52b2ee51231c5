"""The Python DSL: a model with components simulates."""
from __future__ import annotations

from dynco.compiler import simulate
from dynco.dsl import Model, der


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
