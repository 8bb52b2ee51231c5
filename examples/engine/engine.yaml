model: EngineTestbed
doc: >
  Fleury et al. (J. Braz. Soc. Mech. Sci. 19(2), 1997, digest part 1, paper 2): a natural-
  gas SI engine on a water-brake (Foettinger) dynamometer. Intake manifold filled through
  the throttle (isentropic orifice flow, subsonic or choked: the branch switches at an
  event), speed-density flow into the cylinders, an ideal gas mixer whose fuel reaches the
  cylinders after a transport delay and a lag (the fuel film), indicated torque from a
  2-D efficiency map of air-fuel ratio and ignition angle (itself a 2-D map of speed and
  manifold pressure), one rigid shaft, the dynamometer's water ring, outlet valve,
  housing and load cell, and the library's anti-windup PID on the outlet valve, tracking
  speed (mode 0) or load-cell torque (mode 1). The paper prints few numbers: every value
  marked "invented" is documented in examples/engine/README.md.
parameters:
  # ambient and gas (R, k: air)
  P0: {value: 101325, unit: Pa, doc: stagnation pressure upstream of the throttle}
  T0: {value: 300, unit: K, doc: stagnation temperature (and the isothermal manifold's)}
  R_air: {value: 287, unit: J/(kg*K), doc: gas constant of air}
  k: {value: 1.4, doc: ratio of specific heats}
  Pr_crit: {value: "(2/(k + 1))^(k/(k - 1))", doc: critical pressure ratio (0.528)}
  # throttle and manifold (invented)
  D_th: {value: 0.030, unit: m, doc: throttle diameter}
  Cd_th: {value: 0.8, doc: throttle discharge coefficient}
  A_leak: {value: 2e-6, unit: m^2, doc: leakage area of the closed throttle}
  V_m: {value: 0.012, unit: m^3, doc: manifold volume}
  tau_th: {value: 0.05, unit: s, doc: throttle actuator time constant}
  # cylinders (invented: a 12 L six-cylinder bus engine)
  N_cyl: {value: 6, doc: cylinders}
  V_cyl: {value: 2e-3, unit: m^3, doc: displacement per cylinder}
  eta_v: {value: 0.85, doc: volumetric efficiency}
  # fuel (the paper's numbers)
  AFR_s: {value: 17.2, doc: stoichiometric air-fuel ratio of natural gas (invented)}
  H: {value: 4e7, unit: J/kg, doc: "lower heating value (paper: 4e7 J/kg)"}
  tau_f: {value: 0.01, unit: s, doc: "fuel transport delay (paper, after Dobner 1983)"}
  tau_sm: {value: 0.01, unit: s, doc: fuel smoothing lag (paper)}
  T_lam: {value: 0.055, unit: s, doc: "lambda-sensor delay: one 4-stroke cycle, 4 pi/w, at 2200 rpm (invented; the paper's varies with 1/w)"}
  # shaft (invented)
  J_t: {value: 3.0, unit: kg*m^2, doc: engine plus dynamometer rotor inertia}
  b0: {value: 20, unit: N*m, doc: friction torque at rest}
  b1: {value: 0.15, unit: N*m*s, doc: friction torque per rad/s}
  # water-brake dynamometer (Moscati et al. 1996; sizes invented)
  R_d: {value: 0.2, unit: m, doc: outer radius of the water ring}
  f_d: {value: 0.05, unit: m, doc: chamber width}
  Q_e: {value: 5e-3, unit: m^3/s, doc: inlet water flow}
  Cd_s: {value: 0.67, doc: outlet discharge coefficient (paper)}
  D_s: {value: 0.017, unit: m, doc: "outlet hole diameter (paper's geometry, 4 holes)"}
  k_c: {value: 0.3, unit: N*s^2, doc: "torque law T_c = k_c Dh w^2 (placeholder: the paper's law is unreadable)"}
  J_h: {value: 0.5, unit: kg*m^2, doc: housing and arm inertia}
  C_h: {value: 60, unit: N*m*s, doc: housing damping}
  K_h: {value: 2e4, unit: N*m, doc: load-cell stiffness per rad}
  # controller and set points
  mode: {value: 1, doc: "0: speed tracking (case 2), 1: torque tracking (case 1)"}
  w_e: {value: 100, unit: rad/s, doc: speed error scale of the PID}
  T_e: {value: 400, unit: N*m, doc: torque error scale of the PID}
  T_ref0: {value: 325, unit: N*m, doc: torque set point before the ramp (case 1)}
  dT_ref: {value: 100, unit: N*m, doc: torque ramp height (case 1)}
  t_r0: {value: 10, unit: s, doc: ramp start}
  t_r1: {value: 20, unit: s, doc: ramp end}
  n_ref0: {value: 2100, unit: rpm, doc: speed set point before the ramp (case 2)}
  n_ref1: {value: 2400, unit: rpm, doc: speed set point after the ramp (case 2)}
  a0: {value: 68, unit: deg, doc: throttle angle}
  da: {value: 12, unit: deg, doc: throttle step}
  t_a: {value: 28, unit: s, doc: time of the throttle step}
tables:
  ignition: {x: [800, 1600, 2400, 3200], y: [30, 60, 90, 105],
             z: [[30, 24, 18, 16], [36, 30, 24, 21], [42, 35, 28, 25], [46, 39, 32, 28]],
             x_unit: rpm, y_unit: kPa, unit: deg,
             doc: "ignition advance before top dead centre (invented)"}
  efficiency: {csv: eta_map.csv, y_unit: deg, interpolation: cubic,
               doc: "indicated efficiency (invented: 0.38 - 0.8 (lambda - 1.1)^2 - 1.2e-4 (ign - 32)^2)"}
components:
  pid: {model: library/blocks/pid, parameters: {kp: 1.2, ti: 1.5, td: 0.05, Nd: 10, Ni: 0.9,
                                               y_max: 1, y_min: 0}, start: {I: 0.34}}
states:
  a: {start: a0, unit: rad, doc: throttle angle}
  P: {start: 45000, unit: Pa, doc: manifold pressure}
  m_f: {start: 0.0055, unit: kg/s, doc: fuel flow into the cylinders}
  w: {start: 230, unit: rad/s, doc: shaft speed}
  Dh: {start: 0.02, unit: m, doc: water-layer thickness}
  th: {start: 0.01625, unit: rad, doc: housing angle}
  th_dot: {start: 0, unit: rad/s, doc: housing angular speed}
variables:
  a_cmd: {expr: "a0 + da*if_else(time >= t_a, 1, 0)", unit: rad, doc: throttle command}
  A_th: {expr: "pi*D_th^2/16*(3 - 2*cos(a) - cos(2*a)) + A_leak", unit: m^2, doc: "throttle area, eq. 1"}
  Pr: {expr: "min(P/P0, 1)", doc: pressure ratio across the throttle}
  psi: {expr: "if_else(Pr > Pr_crit, Pr^(1/k)*sqrt(2*k/(k - 1)*(1 - Pr^((k - 1)/k))), sqrt(k)*(2/(k + 1))^((k + 1)/(2*(k - 1))))",
        doc: "flow function: subsonic (eq. 2) or choked (eq. 3); the branch switches at an event"}
  m_at: {expr: "Cd_th*A_th*P0/sqrt(R_air*T0)*psi", unit: kg/s, doc: air through the throttle}
  m_ap: {expr: "N_cyl*w*P*V_cyl*eta_v/(4*pi*R_air*T0)", unit: kg/s, doc: "air into the cylinders, eq. 4"}
  m_fi: {expr: m_ap/AFR_s, unit: kg/s, doc: injected fuel (ideal mixer)}
  lam: {expr: "m_ap/(AFR_s*m_f)", doc: air-fuel ratio over stoichiometric at the cylinders}
  lam_s: {expr: "delay(lam, T_lam)", doc: the lambda sensor's reading}
  ign: {expr: "lookup(ignition, w, P)", unit: rad, doc: ignition angle}
  eta_ind: {expr: "lookup(efficiency, lam, ign)", doc: indicated efficiency}
  T_ind: {expr: m_f*H*eta_ind/w, unit: N*m, doc: "indicated torque, eq. 7"}
  T_fr: {expr: b0 + b1*w, unit: N*m, doc: friction}
  T_c: {expr: k_c*Dh*w^2, unit: N*m, doc: dynamometer torque on the shaft}
  T_meas: {expr: K_h*th, unit: N*m, doc: load-cell torque}
  Q_s: {expr: "Cd_s*pi*D_s^2*pid.y*w*sqrt(2*(R_d - Dh/2)*max(Dh, 0))", unit: m^3/s,
        doc: "outlet flow, eq. 15 with p1 = rho w^2 R_m Dh (eq. 10); outlet area pid.y times 4 holes"}
  ramp: {expr: "min(max((time - t_r0)/(t_r1 - t_r0), 0), 1)", doc: 0 to 1 over the ramp}
  T_ref: {expr: T_ref0 + dT_ref*ramp, unit: N*m, doc: torque set point}
  w_ref: {expr: n_ref0 + (n_ref1 - n_ref0)*ramp, unit: rad/s, doc: speed set point}
  e: {expr: "if_else(mode > 0.5, (T_meas - T_ref)/T_e, (w_ref - w)/w_e)", doc: the PID's control error}
connect:
  - e -> pid.u
equations:
  - der(a) = (a_cmd - a)/tau_th
  - der(P) = R_air*T0/V_m*(m_at - m_ap)
  - der(m_f) = (delay(m_fi, tau_f) - m_f)/tau_sm
  - J_t*der(w) = T_ind - T_fr - T_c
  - der(Dh) = (Q_e - Q_s)/(2*pi*(R_d - Dh)*f_d)
  - der(th) = th_dot
  - J_h*der(th_dot) = T_c - C_h*th_dot - K_h*th
outputs:
  speed: {expr: w, unit: rpm}
  manifold_pressure: {expr: P, unit: kPa}
  engine_torque: {expr: T_ind - T_fr, unit: N*m}
  load_torque: {expr: T_meas, unit: N*m}
  water_level: {expr: Dh, unit: mm}
  valve: pid.y
  lambda: lam
  lambda_sensor: lam_s
experiment: {stop_time: 40, output_interval: 0.02, rtol: 1e-7, atol: 1e-9}
