"""Events in the embedded loop of models with torn nonlinear loops: conditions checked
after each step, actions applied there, the loop solved again after a `set`. Against the
simulation executable (CVODE, events located), to the fixed-step loop's first-order
event error, which shrinks with dt."""
from __future__ import annotations

import subprocess

import numpy as np
import pytest

from dynco.compiler import simulate
from dynco.compiler.api import read_csv
from dynco.compiler.targets.embedded.build import build_embedded
from tests.integration.test_embedded import FORBIDDEN, _compile

# hysteresis on the loop's own unknown z, and the heater switched by it enters the loop
THERMOSTAT = """
model: LoopThermostat
parameters:
  Q: {value: 2.0}
  zhi: {value: 0.7}
  zlo: {value: 0.5}
states:
  x: {start: 0}
variables:
  z: {start: 0, doc: "z + z^3 = x + heat/10: a nonlinear loop torn on z"}
discrete_variables:
  heat: {start: 1}
events:
  - when: z > zhi
    set: {heat: 0}
  - when: z < zlo
    set: {heat: 1}
equations:
  - z + z^3 = x + 0.1*heat
  - der(x) = heat*Q - x
outputs:
  zo: {expr: z}
  heating: {expr: heat}
experiment: {stop_time: 5, output_interval: 1e-3, rtol: 1e-10, atol: 1e-12}
"""

# a mass on a nonlinear spring-damper (force f implicit in h and v) bouncing off a floor
BOUNCE = """
model: SpringBounce
parameters:
  m: {value: 1.0}
  g: {value: 9.81}
  k: {value: 40.0}
  F0: {value: 5.0}
  b: {value: 0.5}
  e: {value: 0.8}
  hf: {value: -0.3}
states:
  h: {start: 0.5}
  v: {start: 0}
variables:
  f: {start: 0}
events:
  - when: h < hf
    set: {v: -e*pre(v)}
equations:
  - f + f^3/F0^2 = -k*h - b*v
  - der(h) = v
  - m*der(v) = f - m*g
outputs:
  force: {expr: f}
experiment: {stop_time: 4, output_interval: 1e-3, rtol: 1e-10, atol: 1e-12}
"""


def _embedded_run(path, folder, dt: float):
    build = build_embedded(path, folder, measure=False, method="rk4", dt=dt)
    rows = folder / "rows.csv"
    subprocess.run([str(next(build.out_dir.glob("*_host"))), "--output", str(rows)],
                   check=True)
    return build, read_csv(rows)


@pytest.mark.parametrize("text, continuous, switched, residual", [
    (THERMOSTAT, "x", "heating", lambda r: r.zo + r.zo**3 - r.x - 0.1 * r.heating),
    (BOUNCE, "h", "v", lambda r: r.force + r.force**3 / 25 + 40 * r.h + 0.5 * r.v)],
    ids=["thermostat", "bounce"])
def test_embedded_events_with_a_torn_loop_follow_the_simulation(
        write_model, tmp_path, text, continuous, switched, residual):
    path = write_model(text)
    reference = simulate(path)
    switches = np.count_nonzero(np.abs(np.diff(getattr(reference, switched))) > 0.5)
    errors = []
    for dt in (1e-3, 2.5e-4):
        build, rows = _embedded_run(path, tmp_path / f"dt{dt:g}", dt)
        assert not [s for s in _compile("cc", [], build.out_dir) if FORBIDDEN.match(s)]
        # the loop solved again after every action: its residual holds at every step
        assert np.max(np.abs(residual(rows))) < 1e-9
        assert np.count_nonzero(np.abs(np.diff(getattr(rows, switched))) > 0.5) == switches
        expected = np.interp(rows.time, reference.time, getattr(reference, continuous))
        errors.append(np.max(np.abs(getattr(rows, continuous) - expected)))
    assert switches >= 6
    # each event seen up to one step late (where in the step it falls varies with dt):
    # an error of first order in dt, which the quartered step at least halves
    assert errors[0] < 30 * 1e-3 and errors[1] < 0.6 * errors[0], errors
