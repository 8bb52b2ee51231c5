"""Models built from models/library/ parts, simulated by dynco and compared with closed
forms or with scipy integrating the same physics written out here."""
from __future__ import annotations

import json

import numpy as np
from scipy.integrate import solve_ivp

from dynco.compiler import simulate
from dynco.compiler.cli import main
from tests.conftest import EXAMPLES

TIGHT = "rtol: 1e-10, atol: 1e-12"


def _reference(rhs, y0, times):
    """scipy's solution of y' = rhs(t, y) at `times`, to a tight tolerance."""
    done = solve_ivp(rhs, (times[0], times[-1]), y0, t_eval=times, method="LSODA",
                     rtol=1e-11, atol=1e-13)
    assert done.success
    return done.y


def test_rc_circuit_charges_as_the_closed_form(write_model):
    res = simulate(write_model(f"""
    model: RC
    parameters:
      R: {{value: 1000, unit: ohm}}
      C: {{value: 1e-3, unit: F}}
    components:
      src: {{model: library/electrical/voltage_source, parameters: {{V: 10}}}}
      r: {{model: library/electrical/resistor, parameters: {{R: R}}}}
      c: {{model: library/electrical/capacitor, parameters: {{C: C}}}}
      gnd: {{model: library/electrical/ground}}
    connect:
      - src.p -- r.p
      - r.n -- c.p
      - c.n -- src.n
      - c.n -- gnd.p
    experiment: {{stop_time: 5, output_interval: 0.05, {TIGHT}}}
    """))
    vc = 10 * (1 - np.exp(-res.time / 1.0))
    np.testing.assert_allclose(res["c.v"], vc, rtol=1e-7, atol=1e-9)
    # eliminated aliases still come out: the resistor's current and the source's
    np.testing.assert_allclose(res["r.i"], (10 - vc) / 1000, rtol=1e-6, atol=1e-11)
    np.testing.assert_allclose(res["src.i"], -res["r.i"], rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(res["c.i"], res["r.i"], rtol=1e-12, atol=1e-15)


def test_rlc_series_circuit_matches_scipy(write_model):
    R, L, C, V = 2.0, 0.5, 0.1, 3.0
    res = simulate(write_model(f"""
    model: RLC
    components:
      src: {{model: library/electrical/voltage_source, parameters: {{V: {V}}}}}
      r: {{model: library/electrical/resistor, parameters: {{R: {R}}}}}
      l: {{model: library/electrical/inductor, parameters: {{L: {L}}}}}
      c: {{model: library/electrical/capacitor, parameters: {{C: {C}}}}}
      gnd: {{model: library/electrical/ground}}
    connect:
      - src.p -- r.p
      - r.n -- l.p
      - l.n -- c.p
      - c.n -- src.n
      - gnd.p -- src.n
    experiment: {{stop_time: 4, output_interval: 0.01, {TIGHT}}}
    """))

    def rhs(t, y):  # y = (i, vc): L i' = V - R i - vc, C vc' = i
        i, vc = y
        return [(V - R * i - vc) / L, i / C]

    i, vc = _reference(rhs, [0.0, 0.0], res.time)
    np.testing.assert_allclose(res["l.i"], i, rtol=1e-6, atol=1e-8)
    np.testing.assert_allclose(res["c.v"], vc, rtol=1e-6, atol=1e-8)
    np.testing.assert_allclose(res["l.v"], V - R * i - vc, rtol=1e-5, atol=1e-7)


def test_current_source_and_signal_voltage_with_a_step(write_model):
    """A current source charges a capacitor linearly; a step drives a signal voltage."""
    res = simulate(write_model(f"""
    model: Sources
    components:
      isrc: {{model: library/electrical/current_source, parameters: {{I: 0.2}}}}
      c1: {{model: library/electrical/capacitor, parameters: {{C: 0.5}}}}
      step: {{model: library/blocks/step, parameters: {{height: 4, start_time: 1}}}}
      vsrc: {{model: library/electrical/signal_voltage}}
      r: {{model: library/electrical/resistor, parameters: {{R: 2}}}}
      c2: {{model: library/electrical/capacitor, parameters: {{C: 0.25}}}}
      gnd: {{model: library/electrical/ground}}
    connect:
      - gnd.p -- isrc.p
      - isrc.n -- c1.p
      - c1.n -- gnd.p
      - step.y -> vsrc.v
      - vsrc.p -- r.p
      - r.n -- c2.p
      - c2.n -- vsrc.n
      - vsrc.n -- gnd.p
    experiment: {{stop_time: 3, output_interval: 0.01, max_step: 0.01, {TIGHT}}}
    """))
    np.testing.assert_allclose(res["c1.v"], 0.2 * res.time / 0.5, rtol=1e-8, atol=1e-10)
    late = np.clip(res.time - 1, 0, None)
    np.testing.assert_allclose(res["c2.v"], 4 * (1 - np.exp(-late / 0.5)), atol=2e-4)


TWO_MASS = EXAMPLES / "physical" / "two_mass_oscillator.yaml"


def _two_mass_matrices():
    m1, m2, k1, k2 = 1.0, 2.0, 100.0, 50.0  # as in the example file
    return np.diag([m1, m2]), np.array([[k1 + k2, -k2], [-k2, k2]])


def test_two_mass_oscillator_eigenfrequencies_by_dynco_analyze(capsys):
    m1, m2, k1, k2 = 1.0, 2.0, 100.0, 50.0
    a, b = (k1 + k2) / m1 + k2 / m2, k1 * k2 / (m1 * m2)
    expected = np.sqrt([(a - np.sqrt(a * a - 4 * b)) / 2, (a + np.sqrt(a * a - 4 * b)) / 2])
    assert main(["analyze", "--json", str(TWO_MASS)]) == 0
    poles = json.loads(capsys.readouterr().out)["linearisation"]["poles"]
    assert max(abs(re) for re, _ in poles) < 1e-9
    found = sorted({round(abs(im), 9) for _, im in poles})
    np.testing.assert_allclose(found, expected, rtol=1e-9)


def test_two_mass_oscillator_response_matches_scipy(tmp_path):
    mass, stiffness = _two_mass_matrices()
    res = simulate(TWO_MASS, rtol=1e-10, atol=1e-12)

    def rhs(t, y):  # M x'' = -K x
        x, v = y[:2], y[2:]
        return np.concatenate([v, np.linalg.solve(mass, -stiffness @ x)])

    x1, x2, _, _ = _reference(rhs, [0.1, 0.0, 0.0, 0.0], res.time)
    np.testing.assert_allclose(res.x1, x1, atol=1e-7)
    np.testing.assert_allclose(res.x2, x2, atol=1e-7)


def test_two_heat_capacitors_equalise_as_the_closed_form(write_model):
    C1, C2, G = 10.0, 30.0, 2.0
    res = simulate(write_model(f"""
    model: TwoBodies
    components:
      a: {{model: library/thermal/heat_capacitor, parameters: {{C: {C1}}}, start: {{T: 400}}}}
      b: {{model: library/thermal/heat_capacitor, parameters: {{C: {C2}}}, start: {{T: 300}}}}
      g: {{model: library/thermal/thermal_conductor, parameters: {{G: {G}}}}}
    connect:
      - a.port -- g.port_a
      - g.port_b -- b.port
    experiment: {{stop_time: 30, output_interval: 0.1, {TIGHT}}}
    """))
    mean = (C1 * 400 + C2 * 300) / (C1 + C2)
    gap = 100 * np.exp(-G * (1 / C1 + 1 / C2) * res.time)
    np.testing.assert_allclose(res["a.T"], mean + gap * C2 / (C1 + C2), rtol=1e-9)
    np.testing.assert_allclose(res["b.T"], mean - gap * C1 / (C1 + C2), rtol=1e-9)
    np.testing.assert_allclose(res["g.Q_flow"], G * gap, atol=1e-5)


def test_heater_against_a_fixed_temperature(write_model):
    """A heat flow source into a capacity held by a conductor to a bath: T -> T0 + Q/G."""
    C, G, Q, T0 = 5.0, 0.5, 10.0, 290.0
    res = simulate(write_model(f"""
    model: Heater
    parameters:
      Q: {{value: {Q}, unit: W}}
    components:
      heat: {{model: library/thermal/heat_flow_source}}
      body: {{model: library/thermal/heat_capacitor, parameters: {{C: {C}}}, start: {{T: {T0}}}}}
      wall: {{model: library/thermal/thermal_conductor, parameters: {{G: {G}}}}}
      bath: {{model: library/thermal/fixed_temperature, parameters: {{T: {T0}}}}}
    connect:
      - Q -> heat.Q_flow
      - heat.port -- body.port
      - body.port -- wall.port_a
      - wall.port_b -- bath.port
    experiment: {{stop_time: 40, output_interval: 0.5, {TIGHT}}}
    """))
    expected = T0 + Q / G * (1 - np.exp(-G / C * res.time))
    np.testing.assert_allclose(res["body.T"], expected, rtol=1e-9)


def test_inertia_spring_damper_rings_down_as_the_closed_form(write_model):
    J, c, d = 0.5, 8.0, 0.4
    res = simulate(write_model(f"""
    model: Torsion
    components:
      base: {{model: library/rotational/fixed}}
      k: {{model: library/rotational/spring, parameters: {{c: {c}}}}}
      b: {{model: library/rotational/damper, parameters: {{d: {d}}}}}
      disc: {{model: library/rotational/inertia, parameters: {{J: {J}}}, start: {{phi: 1}}}}
      w: {{model: library/rotational/speed_sensor}}
    connect:
      - base.flange -- k.flange_a
      - base.flange -- b.flange_a
      - k.flange_b -- disc.flange_a
      - b.flange_b -- disc.flange_a
      - disc.flange_b -- w.flange
    outputs:
      speed: w.w
    experiment: {{stop_time: 5, output_interval: 0.01, {TIGHT}}}
    """))
    sigma, omega = d / (2 * J), np.sqrt(c / J - (d / (2 * J)) ** 2)
    phi = np.exp(-sigma * res.time) * (np.cos(omega * res.time)
                                       + sigma / omega * np.sin(omega * res.time))
    np.testing.assert_allclose(res["disc.phi"], phi, atol=1e-8)
    speed = -np.exp(-sigma * res.time) * (sigma ** 2 + omega ** 2) / omega * \
        np.sin(omega * res.time)
    np.testing.assert_allclose(res.speed, speed, atol=1e-7)
    np.testing.assert_allclose(res["k.tau"], c * phi, atol=1e-7)  # tau = c*phi_rel


def _torque_through_a_gear(write_model, n: float, tau: float, J_load: float,
                           J_drive: float | None = None):
    """Torque tau -> [inertia `i1` of J_drive] -> gear `g` (ratio n) -> inertia `load`."""
    parts = ["drive: {model: library/rotational/torque}"]
    path = ["T -> drive.tau"]
    if J_drive is None:
        path.append("drive.flange -- g.flange_a")
    else:
        parts.append(f"i1: {{model: library/rotational/inertia, parameters: {{J: {J_drive}}}}}")
        path += ["drive.flange -- i1.flange_a", "i1.flange_b -- g.flange_a"]
    parts += [f"g: {{model: library/rotational/ideal_gear, parameters: {{ratio: {n}}}}}",
              f"load: {{model: library/rotational/inertia, parameters: {{J: {J_load}}}}}"]
    path.append("g.flange_b -- load.flange_a")
    components = "".join(f"\n  {part}" for part in parts)
    connect = "".join(f"\n  - {line}" for line in path)
    return simulate(write_model(
        f"model: Geared\nparameters:\n  T: {{value: {tau}, unit: N*m}}\n"
        f"components:{components}\nconnect:{connect}\n"
        f"experiment: {{stop_time: 2, output_interval: 0.1, {TIGHT}}}\n"))


def test_torque_on_a_geared_inertia_reflects_the_ratio(write_model):
    """Torque -> gear (ratio n) -> inertia J: J w' = n*tau, w = der(phi) of the load."""
    n, J, tau = 4.0, 2.0, 3.0
    res = _torque_through_a_gear(write_model, n, tau, J)
    np.testing.assert_allclose(res["load.w"], n * tau / J * res.time, rtol=1e-9, atol=1e-12)


def test_rigidly_coupled_inertias_through_a_gear_by_index_reduction(write_model):
    """Torque on J1, gear (ratio n), J2: one degree of freedom after index reduction,
    (J1 + J2/n^2) w1' = tau and w2 = w1/n (flange_a.phi = n*flange_b.phi)."""
    n, J1, J2, tau = 3.0, 1.0, 2.0, 1.5
    res = _torque_through_a_gear(write_model, n, tau, J2, J_drive=J1)
    w1 = tau / (J1 + J2 / n ** 2) * res.time
    np.testing.assert_allclose(res["i1.w"], w1, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(res["load.w"], w1 / n, rtol=1e-9, atol=1e-12)


def test_force_on_a_damped_mass_with_a_position_sensor(write_model):
    m, d, c, F = 2.0, 4.0, 0.0, 6.0
    res = simulate(write_model(f"""
    model: Pushed
    parameters:
      F: {{value: {F}, unit: N}}
    components:
      push: {{model: library/translational/force}}
      body: {{model: library/translational/mass, parameters: {{m: {m}}}}}
      drag: {{model: library/translational/damper, parameters: {{d: {d}}}}}
      wall: {{model: library/translational/fixed}}
      sensor: {{model: library/translational/position_sensor}}
    connect:
      - F -> push.f
      - push.flange -- body.flange_b
      - wall.flange -- drag.flange_a
      - drag.flange_b -- body.flange_a
      - sensor.flange -- body.flange_b
    outputs:
      x: sensor.s
    experiment: {{stop_time: 3, output_interval: 0.01, {TIGHT}}}
    """))
    tc = m / d
    np.testing.assert_allclose(res["body.v"], F / d * (1 - np.exp(-res.time / tc)), atol=1e-9)
    x = F / d * (res.time - tc * (1 - np.exp(-res.time / tc)))
    np.testing.assert_allclose(res.x, x, atol=1e-9)
    np.testing.assert_allclose(res["drag.f"], d * res["body.v"], atol=1e-8)  # f = d*der(s_rel)


def test_spring_damper_suspends_a_mass(write_model):
    m, c, d, L0 = 1.5, 60.0, 3.0, 0.2
    res = simulate(write_model(f"""
    model: Suspended
    components:
      wall: {{model: library/translational/fixed, parameters: {{s0: -1}}}}
      sd: {{model: library/translational/spring_damper,
           parameters: {{c: {c}, d: {d}, s_rel0: {L0}}}}}
      body: {{model: library/translational/mass, parameters: {{m: {m}}}, start: {{s: 0}}}}
    connect:
      - wall.flange -- sd.flange_a
      - sd.flange_b -- body.flange_a
    experiment: {{stop_time: 3, output_interval: 0.01, {TIGHT}}}
    """))

    def rhs(t, y):  # m x'' = -c (x + 1 - L0) - d x'
        return [y[1], (-c * (y[0] + 1 - L0) - d * y[1]) / m]

    s, v = _reference(rhs, [0.0, 0.0], res.time)
    np.testing.assert_allclose(res["body.s"], s, atol=1e-8)
    np.testing.assert_allclose(res["sd.s_rel"], s + 1, atol=1e-8)


def test_oil_column_in_a_cylinder_springs_a_mass(write_model):
    """Volume -- cylinder -- mass: the oil's stiffness A^2 beta / V gives a cosine."""
    V, beta, A, m, p0 = 1e-3, 1.4e8, 1e-3, 100.0, 1e6
    res = simulate(write_model(f"""
    model: OilSpring
    components:
      oil: {{model: library/hydraulic/volume, parameters: {{V: {V}, beta: {beta}}},
            start: {{p: {p0}}}}}
      ram: {{model: library/hydraulic/cylinder, parameters: {{A: {A}}}}}
      load: {{model: library/translational/mass, parameters: {{m: {m}}}}}
    connect:
      - oil.port -- ram.port
      - ram.flange -- load.flange_a
    experiment: {{stop_time: 0.05, output_interval: 1e-4, {TIGHT}}}
    """))
    w = np.sqrt(A * A * beta / (V * m))
    x = A * p0 / (m * w * w) * (1 - np.cos(w * res.time))
    np.testing.assert_allclose(res["load.s"], x, rtol=1e-6, atol=1e-12)
    np.testing.assert_allclose(res["oil.p"], p0 * np.cos(w * res.time), atol=p0 * 1e-6)


def test_orifice_between_two_volumes_matches_scipy(write_model):
    V1, V2, beta, Cd, A, rho, lam = 1e-3, 2e-3, 1e9, 0.6, 1e-6, 850.0, 1e3
    res = simulate(write_model(f"""
    model: TwoTanks
    components:
      a: {{model: library/hydraulic/volume, parameters: {{V: {V1}, beta: {beta}}},
          start: {{p: 5e6}}}}
      b: {{model: library/hydraulic/volume, parameters: {{V: {V2}, beta: {beta}}},
          start: {{p: 1e6}}}}
      o: {{model: library/hydraulic/orifice,
          parameters: {{Cd: {Cd}, A: {A}, rho: {rho}, dp_lam: {lam}}}}}
    connect:
      - a.port -- o.port_a
      - o.port_b -- b.port
    experiment: {{stop_time: 0.2, output_interval: 1e-3, {TIGHT}}}
    """))

    def rhs(t, y):
        dp = y[0] - y[1]
        q = Cd * A * np.sqrt(2 / rho) * dp / (dp * dp + lam * lam) ** 0.25
        return [-q * beta / V1, q * beta / V2]

    pa, pb = _reference(rhs, [5e6, 1e6], res.time)
    np.testing.assert_allclose(res["a.p"], pa, rtol=1e-6)
    np.testing.assert_allclose(res["b.p"], pb, rtol=1e-6)


def test_servo_valve_drives_two_chambers_as_the_flow_law(write_model, tmp_path):
    """Supply and tank held by a pressure source written here; spool open at u > 0."""
    (tmp_path / "pressure.yaml").write_text(
        "model: Pressure\nparameters:\n  p0: {value: 0, unit: Pa}\n"
        "ports:\n  port: hydraulic\nequations:\n  - port.p = p0\n")
    KQ, ps, lam, V, beta, u = 0.76, 7e6, 1e3, 1e-4, 1.4e8, 1e-7
    res = simulate(write_model(f"""
    model: ValveRig
    parameters:
      u: {{value: {u}, unit: m}}
    components:
      supply: {{model: pressure.yaml, parameters: {{p0: {ps}}}}}
      tank: {{model: pressure.yaml}}
      valve: {{model: library/hydraulic/servo_valve,
              parameters: {{KQ: {KQ}, ps: {ps}, dp_lam: {lam}}}}}
      a: {{model: library/hydraulic/volume, parameters: {{V: {V}, beta: {beta}}},
          start: {{p: 3.5e6}}}}
      b: {{model: library/hydraulic/volume, parameters: {{V: {V}, beta: {beta}}},
          start: {{p: 3.5e6}}}}
    connect:
      - u -> valve.u
      - supply.port -- valve.P
      - tank.port -- valve.T
      - valve.A -- a.port
      - valve.B -- b.port
    experiment: {{stop_time: 0.01, output_interval: 1e-4, {TIGHT}}}
    """))

    def edge(dp):
        return KQ * np.sqrt(2 / ps) * u * dp / (dp * dp + lam * lam) ** 0.25

    def rhs(t, y):
        pa, pb = y
        return [edge(ps - pa) * beta / V, -edge(pb) * beta / V]

    pa, pb = _reference(rhs, [3.5e6, 3.5e6], res.time)
    np.testing.assert_allclose(res["a.p"], pa, rtol=1e-6)
    np.testing.assert_allclose(res["b.p"], pb, rtol=1e-6, atol=1.0)
    # at the null the flow gain is KQ: the first step's inflow
    np.testing.assert_allclose(res["valve.q_PA"][0], KQ * u, rtol=1e-6)


def test_signal_blocks(write_model):
    """ramp, sine, limiter and first_order against their formulas (the lag by scipy)."""
    res = simulate(write_model(f"""
    model: Signals
    components:
      ramp: {{model: library/blocks/ramp, parameters: {{height: 2, duration: 0.5, offset: 1,
             start_time: 0.25}}}}
      wave: {{model: library/blocks/sine, parameters: {{amplitude: 3, f: 2, phase: 0.5}}}}
      clip: {{model: library/blocks/limiter, parameters: {{y_max: 1.5, y_min: -2}}}}
      lag: {{model: library/blocks/first_order, parameters: {{k: 2, T: 0.3}}}}
    connect:
      - wave.y -> clip.u
      - wave.y -> lag.u
    outputs:
      r: ramp.y
      s: wave.y
      c: clip.y
      y: lag.y
    experiment: {{stop_time: 1, output_interval: 0.005, max_step: 0.005, {TIGHT}}}
    """))
    t = res.time
    np.testing.assert_allclose(res.r, 1 + 2 * np.clip((t - 0.25) / 0.5, 0, 1), atol=1e-12)
    wave = 3 * np.sin(2 * np.pi * 2 * t + 0.5)
    np.testing.assert_allclose(res.s, wave, atol=1e-9)
    np.testing.assert_allclose(res.c, np.clip(wave, -2, 1.5), atol=1e-9)
    (lag,) = _reference(lambda s, y: [(2 * 3 * np.sin(4 * np.pi * s + 0.5) - y[0]) / 0.3],
                        [0.0], t)
    np.testing.assert_allclose(res.y, lag, atol=1e-6)


def test_pid_with_limits_and_anti_windup_matches_scipy(write_model):
    """A PID on a first-order plant with a saturating output, against the same laws here."""
    kp, ti, td, Nd, Ni, ymax, ymin, T = 5.0, 0.4, 0.05, 10.0, 0.9, 1.0, -1.0, 0.5
    res = simulate(write_model(f"""
    model: Loop
    parameters:
      r: 1.5
    variables:
      e: {{expr: r - plant.y}}
    components:
      pid: {{model: library/blocks/pid, parameters: {{kp: {kp}, ti: {ti}, td: {td}, Nd: {Nd},
            Ni: {Ni}, y_max: {ymax}, y_min: {ymin}}}}}
      plant: {{model: library/blocks/first_order, parameters: {{k: 2, T: {T}}}}}
    connect:
      - e -> pid.u
      - pid.y -> plant.u
    outputs:
      u: pid.y
      y: plant.y
    experiment: {{stop_time: 3, output_interval: 0.01, max_step: 0.002, {TIGHT}}}
    """))

    def rhs(t, s):
        integral, xd, y = s
        e = 1.5 - y
        v = kp * (e + integral + Nd * (e - xd))
        u = min(max(v, ymin), ymax)
        return [e / ti + (u - v) / (kp * Ni * ti), Nd / td * (e - xd), (2 * u - y) / T]

    done = solve_ivp(rhs, (0, 3), [0.0, 0.0, 0.0], t_eval=res.time, method="LSODA",
                     rtol=1e-10, atol=1e-12, max_step=0.002)
    np.testing.assert_allclose(res.y, done.y[2], atol=2e-4)
    assert res.u.max() <= ymax + 1e-12 and res.u.min() >= ymin - 1e-12
    assert np.isclose(res.y[-1], 1.5, atol=1e-2)  # the integral reaches the set point


def test_thermostat_from_library_parts_switches_on_a_port_temperature(write_model):
    """Events on an eliminated alias (the conductor's port temperature is the body's):
    the heater holds the body between 295 K and 300 K, heating at (P - G (T - Tb))/C."""
    res = simulate(write_model("""
    model: Thermostat
    parameters:
      P: {value: 100, unit: W}
    discrete_variables:
      heat: {start: 1}
    variables:
      q: {expr: P*heat, unit: W}
    components:
      src: {model: library/thermal/heat_flow_source}
      body: {model: library/thermal/heat_capacitor, parameters: {C: 100}, start: {T: 290}}
      wall: {model: library/thermal/thermal_conductor, parameters: {G: 2}}
      bath: {model: library/thermal/fixed_temperature, parameters: {T: 280}}
    connect:
      - q -> src.Q_flow
      - src.port -- body.port
      - body.port -- wall.port_a
      - wall.port_b -- bath.port
    events:
      - when: wall.port_a.T > 300
        set: {heat: 0}
      - when: wall.port_a.T < 295
        set: {heat: 1}
    experiment: {stop_time: 200, output_interval: 1, rtol: 1e-9, atol: 1e-9}
    """))
    # first rise, heater on: T = 330 - 40 exp(-t/50) reaches 300 at t = 50 ln(4/3)
    first = 50 * np.log(40 / 30)
    rising = res.time < first - 1e-6
    np.testing.assert_allclose(res["body.T"][rising], 330 - 40 * np.exp(-res.time[rising] / 50),
                               rtol=1e-8)
    later = res.time > first + 1
    assert res["body.T"][later].max() <= 300 + 1e-6 and res["body.T"][later].min() >= 295 - 1e-6
    assert set(np.unique(res.heat[later])) == {0.0, 1.0}
