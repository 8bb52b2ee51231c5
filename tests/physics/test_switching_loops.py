"""Switches at events in models that solve torn loops and linear systems in C (derive's
program; compiler/phases/derive/switching.py): a torn loop with a kink in its residual
and a `when` event, and a multibody ball on a unilateral spring-damper contact, against
scipy on the same equations with the switching surfaces as event functions; and 50
saturating states on the CasADi path against their closed form."""
from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from dynco.compiler.api import read_csv
from dynco.compiler.pipeline import run as pipeline_run
from dynco.compiler.targets.simulation import generate
from tests.unit.features.events.test_switching_programs import LOOP, _chain

DYNCO = Path(sys.executable).parent / "dynco"
A, C = 1.0, 0.5


def _run(write_model, text: str, tmp_path: Path) -> tuple[object, str]:
    out = tmp_path / "build"
    subprocess.run([str(DYNCO), "build", str(write_model(text)), "-o", str(out)], check=True,
                   capture_output=True)
    (exe,) = [p for p in out.iterdir() if p.is_file() and p.stat().st_mode & 0o111
              and p.suffix == ""]
    run = subprocess.run([str(exe), "--stats", "--rtol", "1e-10", "--atol", "1e-12",
                          "--output-interval", "0.05", "--output", str(tmp_path / "o.csv")],
                         capture_output=True, text=True, check=True)
    return read_csv(tmp_path / "o.csv"), run.stderr


def _segments(rhs, events, y0, t_end, on_event):
    """scipy from event to event: each terminal event calls on_event(index, t, y) -> y."""
    t, y, pieces = 0.0, np.asarray(y0, float), []
    while t < t_end:
        sol = solve_ivp(rhs, (t, t_end), y, method="DOP853", rtol=1e-12, atol=1e-14,
                        events=events, dense_output=True)
        pieces.append((t, sol.t[-1], sol.sol))
        hit = [i for i, times in enumerate(sol.t_events) if len(times)]
        if sol.status != 1 or not hit:
            break
        t, y = sol.t[-1], on_event(hit[0], sol.t[-1], sol.y[:, -1])
    return lambda ts: np.array([next(s(t) for a, b, s in pieces if a <= t <= b + 1e-15)
                                for t in ts])


def test_a_torn_loop_with_a_kink_and_a_when_event_matches_scipy(write_model, tmp_path):
    """y + y^3/3 + c|y| = a - x + k (Newton in C), x' = 1 + max(y, 0)/2, k := 1 when
    x > 1.5: kinks where y crosses 0 (x = 1, then x = 2) and the event at x = 1.5."""
    res, stats = _run(write_model, LOOP, tmp_path)
    assert re.search(r"events at 3 instants", stats), stats  # the kinks located, the event
    state = {"k": 0.0}

    def y_of(x):
        return brentq(lambda y: y + y**3 / 3 + C * abs(y) - (A - x + state["k"]), -5, 5,
                      xtol=1e-15)

    def rhs(t, s):
        return [1 + 0.5 * max(y_of(s[0]), 0)]

    kink = lambda t, s: s[0] - (A + state["k"])  # y = 0 where a - x + k = 0
    when = lambda t, s: s[0] - 1.5 if state["k"] == 0 else 1.0
    kink.terminal = when.terminal = True
    kink.direction, when.direction = 0, 1

    def on_event(index, t, s):
        if index == 1:
            state["k"] = 1.0
        return s + (1e-13 if index == 0 else 0)  # past the kink: the next segment starts on its branch

    exact = _segments(rhs, [kink, when], [0.0], 3.0, on_event)
    keep = np.concatenate([[True], np.diff(res.time) > 0])  # the event's second row
    np.testing.assert_allclose(res.x[keep], exact(res.time[keep])[:, 0], rtol=0, atol=1e-8)
    assert res.k[-1] == 1


CONTACT = """
model: ContactBall
doc: A ball dropped on a unilateral Kelvin-Voigt contact (pushes, never pulls).
parameters:
  m: {value: 2, unit: kg}
  g: {value: 9.81, unit: m/s^2}
  k: {value: 2e4, unit: N/m}
  d: {value: 40, unit: N*s/m}
variables:
  Fc: {expr: "if_else(z < 0, max(-k*z - d*w, 0), 0)", unit: N}
multibody:
  gravity: [0, 0, -g]
  coordinates:
    z: {start: 0.1, unit: m}
  speeds:
    w: {rate_of: z, start: 0, unit: m/s}
  frames:
    ball: {translate: [0, 0, z]}
  bodies:
    ball: {mass: m, inertia: [1, 1, 1]}
  forces:
    - {body: ball, force: [0, 0, Fc]}
experiment: {stop_time: 1.2}
"""


def test_a_multibody_contact_switches_at_its_surfaces_and_matches_scipy(write_model,
                                                                        tmp_path):
    """m z'' = -m g + Fc, Fc = max(-k z - d w, 0) inside the contact (z < 0): touch-down
    at z = 0 and lift-off where the spring-damper would pull, both located."""
    m, g, k, d = 2.0, 9.81, 2e4, 40.0
    res, stats = _run(write_model, CONTACT, tmp_path)
    instants = int(re.search(r"events at (\d+) instants", stats).group(1))
    phase = {"contact": False}

    def rhs(t, s):
        z, w = s
        return [w, -g + ((-k * z - d * w) / m if phase["contact"] else 0.0)]

    def inside(t, s):
        """> 0 in contact (z < 0 and a pushing force): rising enters it, falling leaves."""
        return min(-s[0], -k * s[0] - d * s[1])

    enter = lambda t, s: inside(t, s) if not phase["contact"] else -1.0
    leave = lambda t, s: inside(t, s) if phase["contact"] else 1.0
    enter.terminal = leave.terminal = True
    enter.direction, leave.direction = 1, -1

    def switched(index, t, s):
        phase["contact"] = index == 0
        return s

    exact = _segments(rhs, [enter, leave], [0.1, 0.0], 1.2, switched)
    keep = np.concatenate([[True], np.diff(res.time) > 0])
    reference = exact(res.time[keep])
    np.testing.assert_allclose(res.z[keep], reference[:, 0], rtol=0, atol=1e-7)
    np.testing.assert_allclose(res.w[keep], reference[:, 1], rtol=0, atol=1e-5)
    assert res.z.min() < -1e-3 and res.z[keep].max() > 0.05  # in contact, and bounced off
    assert instants >= 4  # touch-downs and lift-offs, located


def test_fifty_saturating_states_on_the_casadi_path_switch_at_their_instants(write_model,
                                                                           tmp_path):
    """x_i' = a_i - 2 max(x_i - 1, 0), a_i = 0.5 + i/50: x_i = a_i t up to t_i = 1/a_i,
    then 1 + a_i/2 (1 - exp(-2 (t - t_i)))."""
    n = 50
    text = _chain(n)
    assert pipeline_run(write_model(text), target=generate).derived.rhs.in_order  # CasADi's
    res, stats = _run(write_model, text, tmp_path)
    assert re.search(rf"events at {n} instants", stats), stats
    t = res.time
    for i in range(n):
        a = 0.5 + i / n
        ti = 1 / a
        exact = np.where(t < ti, a * t, 1 + a / 2 * (1 - np.exp(-2 * (t - ti))))
        np.testing.assert_allclose(res[f"x{i}"], exact, rtol=0, atol=1e-8)
