"""Switches (compiler/phases/derive/switching.py, runtime_c/dy_events.c) where a model
starts on a switching surface, and switches on IDA whose indicators read algebraic
unknowns: the branch a Modelica tool takes at the start, the algebraic unknowns
consistent where a sample or the sliding look-ahead reads them (closed forms)."""
from __future__ import annotations

import re
import subprocess
import sys

import numpy as np
import pytest

from dynco.compiler import simulate

DYNCO = sys.executable.rsplit("/", 1)[0] + "/dynco"

RELAY = """
model: Relay
states:
  x: {{start: {x0}}}
{variables}
equations:
  - der(x) = if_else({condition}, {away}, {back})
{equation}
experiment: {{{solver}stop_time: 1, output_interval: 0.1, rtol: 1e-10, atol: 1e-12}}
"""
ON_IDA = dict(variables="variables:\n  y: {doc: twice x (an algebraic unknown on IDA)}",
              equation="  - y = 2*x", solver="solver: ida, ")
ON_CVODE = dict(variables="", equation="", solver="")


@pytest.mark.parametrize("solver", [ON_CVODE, ON_IDA], ids=["cvode", "ida"])
@pytest.mark.parametrize("relation, x0, holds", [
    (">= 0", "0", True),       # on the surface: x >= 0 holds there, as in Modelica
    ("> 0", "0", False),       # x > 0 does not
    ("> 0", "5e-13", True),    # inside the hysteresis band (atol 1e-12), above: it holds
    ("<= 0", "0", True),
    ("< 0", "0", False),
    ("< 0", "-5e-13", True),   # inside the band, below
])
def test_a_relay_started_on_its_surface_takes_the_branch_of_its_relation_there(
        write_model, solver, relation, x0, holds):
    """x' = +-1 by a relation of x (or, on IDA, of the algebraic y = 2 x) whose branches
    both move x away from the surface, x starting on it or within atol: the relation
    evaluated at the initial point picks the branch, so x = x0 + rate t with the rate of
    the branch it picks (before: the second branch whenever the indicator was <= atol)."""
    variable = "y" if solver is ON_IDA else "x"
    away = 1 if ">" in relation else -1  # the first branch's rate, away from the surface
    text = RELAY.format(x0=x0, condition=f"{variable} {relation}", away=away, back=-away,
                       **solver)
    res = simulate(write_model(text))
    expected = float(x0) + (away if holds else -away) * res.time
    np.testing.assert_allclose(res.x, expected, rtol=0, atol=1e-9)
    if solver is ON_IDA:
        np.testing.assert_allclose(res.y, 2 * expected, rtol=0, atol=1e-9)


HELD = """
model: HeldDae
states:
  x: {start: 0}
variables:
  y: {doc: the drive (an algebraic unknown on IDA)}
discrete:
  clock:
    period: 0.5
    states:
      s: {start: 1}
    update:
      s: -1
equations:
  - der(x) = max(y, 0)
  - y = s - x
experiment: {solver: ida, stop_time: 1.5, output_interval: 0.05, rtol: 1e-10, atol: 1e-12}
"""


def test_a_sample_that_moves_an_algebraic_unknown_across_a_switch_switches_it(write_model):
    """x' = max(y, 0), y = s - x with s sampled: 1 on [0, 0.5), then -1. The sample moves
    the algebraic y below the kink; the switch must read y's new value (-1 - x), not the one
    before the sample, so x holds 1 - e^-0.5 after it (before: x' = y on the wrong branch,
    no crossing for root finding to see)."""
    res = simulate(write_model(HELD))
    x = 1 - np.exp(-np.minimum(res.time, 0.5))
    np.testing.assert_allclose(res.x, x, rtol=0, atol=1e-8)
    after = res.time > 0.5
    np.testing.assert_allclose(res.y[after], -1 - x[after], rtol=0, atol=1e-8)


def test_a_sliding_mode_on_an_algebraic_unknown_stops_at_the_time_it_starts(write_model,
                                                                             tmp_path):
    """x' = -c sign(y), y = 2 x on IDA: y reaches 0 at t = x0/c, where either branch drives
    it straight back; the look-ahead must move y with x (held, it saw no return and IDA
    crept on by one switch every 2 atol / c): exit 3 naming the switch and the time, as
    on CVODE (tests/physics/test_switching.py)."""
    model = write_model("""
model: SlidingDae
parameters:
  c: {value: 2}
states:
  x: {start: 1.3}
variables:
  y: {doc: twice x (an algebraic unknown on IDA)}
equations:
  - der(x) = -c*sign(y)
  - y = 2*x
experiment: {solver: ida, stop_time: 2, output_interval: 0.25, rtol: 1e-10, atol: 1e-12}
""")
    run = subprocess.run([DYNCO, "simulate", str(model), "--output", str(tmp_path / "o.csv")],
                         capture_output=True, text=True, timeout=60)
    assert run.returncode == 3, run.stderr
    found = re.search(r"switch sign\(y\) in .* chatters at t = (\S+):",
                      run.stderr)
    assert found, run.stderr
    assert float(found.group(1)) == pytest.approx(1.3 / 2, abs=1e-8)
