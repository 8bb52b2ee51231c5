"""Events, samples and switches in DAEs on IDA (runtime_c/dy_ida_main.c with dy_events.c):
a Cartesian pendulum hitting a stop (examples/dae/pendulum_stop.yaml) against its angle
form (scipy, the equations written here), a thermostat with hysteresis and an algebraic
heater power against the closed form and the same model on CVODE, a sampled controller on
a DAE plant, and a saturated force in a DAE with the same event count as on CVODE."""
from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

from dynco.compiler import simulate
from dynco.compiler.api import read_csv

DYNCO = Path(sys.executable).parent / "dynco"
G, L, THETA0, WALL, E = 9.81, 1.0, 0.5, -0.3, 0.8

PENDULUM_STOP = Path(__file__).parents[2] / "examples" / "dae" / "pendulum_stop.yaml"


def _angle_pendulum_with_stop(stop_time: float):
    """theta'' = -g/L sin(theta); where L sin(theta) falls to the wall, omega -> -e omega.
    Returns the dense solutions piece by piece and the impact times."""
    pieces, impacts, t0, z0 = [], [], 0.0, [THETA0, 0.0]

    def at_wall(t, z):
        return L * np.sin(z[0]) - WALL
    at_wall.terminal, at_wall.direction = True, -1
    while t0 < stop_time:
        done = solve_ivp(lambda t, z: [z[1], -G / L * np.sin(z[0])], (t0, stop_time), z0,
                         method="DOP853", rtol=1e-12, atol=1e-12, events=at_wall,
                         dense_output=True, first_step=1e-6 if impacts else None)
        pieces.append(done)
        if not done.t_events[0].size:
            break
        t0 = done.t_events[0][0]
        impacts.append(t0)
        theta, omega = done.y_events[0][0]
        z0 = [theta, -E * omega]
    return pieces, np.array(impacts)


def _event_rows(time: np.ndarray) -> np.ndarray:
    """Indices i of the row pairs an event writes: time[i] == time[i + 1]."""
    return np.flatnonzero(time[1:] == time[:-1])


def test_a_cartesian_pendulum_bounces_off_a_stop_like_its_angle_form():
    """Index 3 with a reinit: impacts at the angle form's times, positions along it, and
    after each impact the algebraic unknowns consistent again (vy on the velocity
    constraint, the tension from the new speed): IDACalcIC after the event."""
    res = simulate(PENDULUM_STOP)
    pieces, impacts = _angle_pendulum_with_stop(res.time[-1])
    events = _event_rows(res.time)
    assert len(events) == len(impacts) >= 3
    np.testing.assert_allclose(res.time[events], impacts, atol=1e-7)
    np.testing.assert_allclose(res.x[events], WALL, atol=1e-8)
    np.testing.assert_allclose(res.vx[events + 1], -E * res.vx[events], rtol=1e-9)
    piece = np.searchsorted(impacts, res.time, side="right")
    piece[events + 1] = np.arange(1, len(events) + 1)  # the row after an impact
    theta = np.array([pieces[k].sol(t)[0] for k, t in zip(piece, res.time)])
    np.testing.assert_allclose(res.x, L * np.sin(theta), atol=2e-6)
    np.testing.assert_allclose(res.y, -L * np.cos(theta), atol=2e-6)
    radial = res.x * res.vx + res.y * res.vy
    assert np.abs(radial).max() < 1e-7 and np.abs(radial[events + 1]).max() < 1e-10
    speed2 = res.vx**2 + res.vy**2
    np.testing.assert_allclose(res.tension, (speed2 / L - G * res.y / L) / L, rtol=1e-6)


THERMOSTAT = """
model: DaeThermostat
parameters:
  C: {{value: 1.0}}
  k: {{value: 0.5}}
  Ta: {{value: 10}}
  Pmax: {{value: 10}}
  T_on: {{value: 18}}
  T_off: {{value: 22}}
states:
  T: {{start: 20}}
variables:
  P: {{doc: heater power (an algebraic unknown)}}
  loss: {{doc: heat loss (an algebraic unknown)}}
discrete_variables:
  heat: {{start: 1}}
equations:
  - C*der(T) = P - loss
  - P = heat*Pmax
  - loss = k*(T - Ta)
events:
  - when: T < T_on
    set: {{heat: 1 - pre(heat)}}
  - when: loss > k*(T_off - Ta)
    set: {{heat: 1 - pre(heat)}}
experiment: {{{solver}stop_time: 20, output_interval: 0.1, rtol: 1e-10, atol: 1e-10}}
"""


def _thermostat_switches(count: int) -> np.ndarray:
    """T -> Ta + heat Pmax/k exponentially (rate k/C): 20 up to 22, then 22 -> 18 -> 22..."""
    tau, hot, cold = 2.0, 30.0, 10.0
    times, t = [], tau * np.log((20 - hot) / (22 - hot))
    times.append(t)
    while len(times) < count:
        t += tau * np.log((22 - cold) / (18 - cold))
        times.append(t)
        t += tau * np.log((18 - hot) / (22 - hot))
        times.append(t)
    return np.array(times[:count])


def test_a_dae_thermostat_switches_at_the_closed_form_times_like_on_cvode(write_model):
    """Hysteresis by pre(heat), one condition on the algebraic heat loss: the switching
    times of the closed form, the heater power consistent after each event, and every row
    (event rows too) as the same model's on CVODE."""
    ida = simulate(write_model(THERMOSTAT.format(solver="solver: ida, "), "ida.yaml"))
    cvode = simulate(write_model(THERMOSTAT.format(solver=""), "cvode.yaml"))
    events = _event_rows(ida.time)
    assert len(events) == 25
    np.testing.assert_allclose(ida.time[events], _thermostat_switches(25), atol=1e-7)
    np.testing.assert_array_equal(ida.heat[events + 1], 1 - ida.heat[events])
    np.testing.assert_allclose(ida.P, 10 * ida.heat, atol=1e-9)
    np.testing.assert_allclose(ida.loss, 0.5 * (ida.T - 10), atol=1e-9)
    assert len(ida.time) == len(cvode.time)
    np.testing.assert_allclose(ida.time, cvode.time, atol=1e-8)
    np.testing.assert_allclose(ida.T, cvode.T, atol=1e-7)
    np.testing.assert_array_equal(ida.heat, cvode.heat)


SAMPLED = """
model: SampledDaePlant
parameters:
  m: {{value: 2.0}}
  c: {{value: 0.8}}
  r: {{value: 1.0}}
  kp: {{value: 6.0}}
  ki: {{value: 2.0}}
  Ts: {{value: 0.05}}
states:
  x: {{start: 0}}
  v: {{start: 0}}
variables:
  F: {{doc: the force on the mass (an algebraic unknown)}}
discrete:
  ctl:
    period: 0.05
    states:
      u: {{start: 0}}
      I: {{start: 0}}
    update:
      I: I + Ts*(r - x)
      u: kp*(r - x) + ki*(I + Ts*(r - x))
equations:
  - der(x) = v
  - m*der(v) = F
  - F + c*v = u
experiment: {{{solver}stop_time: 4, output_interval: 0.025, rtol: 1e-10, atol: 1e-12}}
"""


def _sampled_reference(times: np.ndarray) -> np.ndarray:
    """The same loop by hand: u held over each period, the plant by scipy in between."""
    m, c, r, kp, ki, ts = 2.0, 0.8, 1.0, 6.0, 2.0, 0.05
    z, u, integral, xs = np.zeros(2), 0.0, 0.0, []
    for k in range(int(round(times[-1] / ts))):
        t0 = k * ts
        inside = times[(times >= t0 - 1e-12) & (times < t0 + ts - 1e-12)]
        done = solve_ivp(lambda t, s: [s[1], (u - c * s[1]) / m], (t0, t0 + ts), z,
                         t_eval=inside, rtol=1e-12, atol=1e-14, method="DOP853")
        xs.extend(done.y[0])
        z = done.y[:, -1] if done.t.size and done.t[-1] == t0 + ts else solve_ivp(
            lambda t, s: [s[1], (u - c * s[1]) / m], (t0, t0 + ts), z, rtol=1e-12,
            atol=1e-14, method="DOP853").y[:, -1]
        error = r - z[0]
        integral, u = integral + ts * error, kp * error + ki * (integral + ts * error)
    return np.array(xs + [z[0]])


def test_a_sampled_controller_on_a_dae_plant_matches_the_hand_loop_and_cvode(write_model):
    """A PI controller sampled every 50 ms on a mass whose force is an algebraic unknown:
    the rows as a hand-written zero-order-hold loop gives them, F consistent with the held
    u after every sample, and the same rows as on CVODE."""
    ida = simulate(write_model(SAMPLED.format(solver="solver: ida, "), "ida.yaml"))
    cvode = simulate(write_model(SAMPLED.format(solver=""), "cvode.yaml"))
    np.testing.assert_allclose(ida.x, _sampled_reference(ida.time), atol=1e-8)
    np.testing.assert_allclose(ida.F, ida.u - 0.8 * ida.v, atol=1e-9)
    np.testing.assert_allclose(ida.x, cvode.x, atol=1e-8)
    np.testing.assert_allclose(ida.u, cvode.u, atol=1e-7)


SATURATED = """
model: SaturatedDae
parameters:
  m: {{value: 1.0}}
  c: {{value: 0.5}}
  kp: {{value: 20.0}}
  kd: {{value: 4.0}}
  r: {{value: 1.0}}
  Fmax: {{value: 3.0}}
states:
  x: {{start: 0}}
  v: {{start: 0}}
variables:
  F: {{doc: the saturated actuator force (an algebraic unknown)}}
equations:
  - der(x) = v
  - m*der(v) = F - c*v
  - F = min(max(kp*(r - x) - kd*v, -Fmax), Fmax)
experiment: {{{solver}stop_time: 6, output_interval: 0.05, rtol: 1e-10, atol: 1e-12}}
"""


def _saturated_reference(times: np.ndarray) -> np.ndarray:
    def f(t, z):
        force = np.clip(20.0 * (1.0 - z[0]) - 4.0 * z[1], -3.0, 3.0)
        return [z[1], force - 0.5 * z[1]]
    return solve_ivp(f, (0, times[-1]), [0, 0], t_eval=times, method="DOP853", rtol=1e-12,
                     atol=1e-13, max_step=1e-3).y[0]


def _run_stats(write_model, text: str, name: str, tmp_path: Path):
    out = tmp_path / f"build-{name}"
    subprocess.run([str(DYNCO), "build", str(write_model(text, f"{name}.yaml")), "-o",
                    str(out)], check=True, capture_output=True)
    (exe,) = [p for p in out.iterdir() if p.is_file() and p.stat().st_mode & 0o111
              and p.suffix == ""]
    run = subprocess.run([str(exe), "--stats", "--output", str(tmp_path / f"{name}.csv")],
                         capture_output=True, text=True, check=True)
    instants = re.search(r"events at (\d+) instants", run.stderr)
    return read_csv(tmp_path / f"{name}.csv"), int(instants.group(1)), run.stderr


def test_a_saturation_in_a_dae_switches_at_located_events_as_on_cvode(write_model, tmp_path):
    """min/max in an algebraic equation, frozen on branch flags: the saturated step
    response of scipy (which steps across the kinks with small steps), no rows added by
    the switches, and as many switching instants as on CVODE."""
    ida, ida_events, err = _run_stats(write_model, SATURATED.format(solver="solver: ida, "),
                                      "ida", tmp_path)
    cvode, cvode_events, _ = _run_stats(write_model, SATURATED.format(solver=""), "cvode",
                                        tmp_path)
    assert "IDA" in err or "residual" in err
    assert len(ida.time) == 121  # the switches write no rows
    assert ida_events == cvode_events >= 2
    np.testing.assert_allclose(ida.x, _saturated_reference(ida.time), atol=1e-7)
    np.testing.assert_allclose(ida.F, np.clip(20 * (1 - ida.x) - 4 * ida.v, -3, 3), atol=1e-8)
    np.testing.assert_allclose(ida.x, cvode.x, atol=1e-8)


def test_a_chattering_event_on_ida_stops_as_on_cvode(write_model, tmp_path):
    """Two events whose actions make each other's condition start to hold: the ODE
    executable's message at the first switching time, exit 3."""
    text = THERMOSTAT.format(solver="solver: ida, ")
    text = text.replace("set: {heat: 1 - pre(heat)}", "set: {T: 23}", 1)
    text = text.replace("set: {heat: 1 - pre(heat)}", "set: {T: 17}", 1)
    done = subprocess.run([str(DYNCO), "simulate", str(write_model(text)), "--output",
                           str(tmp_path / "o.csv")], capture_output=True, text=True)
    assert done.returncode == 3, done.stderr
    first = _thermostat_switches(1)[0]
    found = re.search(r"event when: .* chatters at t = ([0-9.]+): it fires again after 100 "
                      r"rounds", done.stderr)
    assert found and abs(float(found.group(1)) - first) < 1e-6, done.stderr
