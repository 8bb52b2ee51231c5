"""The Python DSL's constraints build the same system as the YAML four-bar."""
from __future__ import annotations

from dynco.compiler.pipeline import run
from dynco.dsl import Model
from tests.conftest import EXAMPLES


def four_bar() -> Model:
    m = Model("FourBar")
    g = m.parameter("g", 9.81, unit="m/s^2")
    l1, l2, l3, d = (m.parameter(n, v, unit="m") for n, v in
                     (("l1", 0.4), ("l2", 1.0), ("l3", 0.8), ("d", 1.0)))
    masses = [m.parameter(n, v, unit="kg") for n, v in (("m1", 1.0), ("m2", 2.0), ("m3", 1.5))]
    mb = m.multibody()
    mb.gravity(0, -g, 0)
    q1 = mb.coordinate("q1", start=1.0, unit="rad")
    q2 = mb.coordinate("q2", start=-0.5, unit="rad")
    q3 = mb.coordinate("q3", start=1.5, unit="rad")
    for name, q, start in (("u1", q1, 0.5), ("u2", q2, 0), ("u3", q3, 0)):
        mb.speed(name, rate_of=q, start=start)
    mb.frame("crank", rotate=[("z", q1)])
    mb.frame("coupler", parent="crank", translate=[l1, 0, 0], rotate=[("z", q2)])
    mb.frame("rocker", translate=[d, 0, 0], rotate=[("z", q3)])
    for name, mass, length in zip(("crank", "coupler", "rocker"), masses, (l1, l2, l3)):
        mb.body(name, mass=mass, cg=[length / 2, 0, 0],
                inertia=[0.001, mass * length ** 2 / 12, mass * length ** 2 / 12])
    mb.constraint("loop_x", position="l1*cos(q1) + l2*cos(q1 + q2) - d - l3*cos(q3)")
    mb.constraint("loop_y", position="l1*sin(q1) + l2*sin(q1 + q2) - l3*sin(q3)")
    mb.dependent("q2", "q3", "u2", "u3")
    return m


def test_dsl_four_bar_is_the_yaml_one():
    from_dsl = run(four_bar(), through="structure").system
    from_yaml = run(EXAMPLES / "linkages" / "four_bar.yaml", through="structure").system
    assert [s.name for s in from_dsl.states] == [s.name for s in from_yaml.states] == ["q1", "u1"]
    assert len(from_dsl.torn_blocks) == len(from_yaml.torn_blocks) == 1
