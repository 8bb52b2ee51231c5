model: FullVehicle
doc: >
  Full vehicle in the spirit of Rill (1997): a rigid body with body-fixed speeds
  (Jourdain, K(y) y' = z), four wheel carriers moving along the body z axis
  (suspension travel), four spinning wheels, front steering, progressive springs,
  asymmetric dampers, tyres with a first-order lag of the longitudinal and lateral
  forces and friction saturation, and a road with one obstacle and a random profile.
  Parameter values are chosen for a mid-size car (about 1500 kg, wheelbase 2.7 m)
  within the typical ranges of Rill, Road Vehicle Dynamics (CRC Press 2011) and
  Gillespie, Fundamentals of Vehicle Dynamics (SAE 1992); docs/multibody.md lists
  them with their reasoning.
parameters:
  m_b:    {value: 1350, unit: kg, doc: sprung mass (1500 kg car minus 4 unsprung corners)}
  I_xx:   {value: 450,  unit: kg*m^2, doc: body roll inertia}
  I_yy:   {value: 2100, unit: kg*m^2, doc: body pitch inertia}
  I_zz:   {value: 2300, unit: kg*m^2, doc: body yaw inertia}
  l_f:    {value: 1.15, unit: m, doc: cg to front axle (about 57 % front load)}
  l_r:    {value: 1.55, unit: m, doc: cg to rear axle (wheelbase 2.7 m)}
  w_f:    {value: 1.55, unit: m, doc: front track}
  w_r:    {value: 1.55, unit: m, doc: rear track}
  h_s:    {value: 0.25, unit: m, doc: wheel centre below the body cg at design position}
  m_c:    {value: 22, unit: kg, doc: "wheel carrier: knuckle, brake, half the links (non-rotating)"}
  m_w:    {value: 20, unit: kg, doc: rotating wheel and tyre}
  I_spin: {value: 0.9, unit: kg*m^2, doc: wheel spin inertia (205/55 R16 on alloy rim)}
  I_tilt: {value: 0.5, unit: kg*m^2, doc: wheel inertia about a diameter}
  R0:     {value: 0.31, unit: m, doc: unloaded tyre radius}
  k_f:    {value: 2.6e4, unit: N/m, doc: front spring rate at the wheel (ride ~1.2 Hz)}
  k_r:    {value: 2.4e4, unit: N/m, doc: rear spring rate at the wheel}
  s_prog: {value: 0.08, unit: m, doc: travel at which the spring is twice as stiff}
  d_comp: {value: 1.5e3, unit: N*s/m, doc: damper rate in compression}
  d_reb:  {value: 3.0e3, unit: N*s/m, doc: damper rate in rebound}
  k_t:    {value: 2.2e5, unit: N/m, doc: radial tyre stiffness}
  mu:     {value: 1.0, unit: 1, doc: friction coefficient (dry asphalt)}
  C_x:    {value: 12, unit: 1, doc: longitudinal slip stiffness per unit load (dF/ds / Fz)}
  C_y:    {value: 10, unit: 1, doc: cornering stiffness per unit load and radian}
  sigma:  {value: 0.4, unit: m, doc: tyre relaxation length (first-order force lag)}
  v_eps:  {value: 0.5, unit: m/s, doc: regularisation of the slips at standstill}
  g:      {value: 9.81, unit: m/s^2}
  v_set:  {value: 20, unit: m/s, doc: cruise speed held by the rear-wheel drive (72 km/h)}
  K_v:    {value: 800, unit: N*m*s/m, doc: gain of the speed controller on each rear wheel}
  delta_max: {value: 0.025, unit: rad, doc: front steering amplitude at the wheels (1.4 deg)}
  t_steer: {value: 1.0, unit: s, doc: start of the lane change}
  T_steer: {value: 2.5, unit: s, doc: duration of the lane change (one sine period)}
  x_bump: {value: 1000, unit: m, doc: obstacle position (default far away; the obstacle example sets it)}
  h_bump: {value: 0.04, unit: m, doc: obstacle height}
  l_bump: {value: 0.5, unit: m, doc: obstacle length}
  a_rough: {value: 0.0, unit: m, doc: amplitude scale of the random profile (0 = smooth road)}
  L_road: {value: 1, unit: m, doc: "length unit of the profile's wavenumbers (rad per L_road)"}
  F_sf:   {value: m_b*g*l_r/(2*(l_f + l_r)), unit: N, doc: static front spring load}
  F_sr:   {value: m_b*g*l_f/(2*(l_f + l_r)), unit: N, doc: static rear spring load}
  z0:     {value: R0 - (m_b*g/4 + m_c*g + m_w*g)/k_t + h_s, unit: m, doc: approximate static height of the body cg}
states:
  Fx_fl: {unit: N, doc: lagged longitudinal tyre force}
  Fy_fl: {unit: N, doc: lagged lateral tyre force}
  Fx_fr: {unit: N, doc: lagged longitudinal tyre force}
  Fy_fr: {unit: N, doc: lagged lateral tyre force}
  Fx_rl: {unit: N, doc: lagged longitudinal tyre force}
  Fy_rl: {unit: N, doc: lagged lateral tyre force}
  Fx_rr: {unit: N, doc: lagged longitudinal tyre force}
  Fy_rr: {unit: N, doc: lagged lateral tyre force}
variables:
  steer: {expr: "if_else(time > t_steer and time < t_steer + T_steer, delta_max*sin(2*pi*(time - t_steer)/T_steer), 0)", unit: rad}
  zr_fl: {expr: "if_else(xc_fl > x_bump and xc_fl < x_bump + l_bump, h_bump/2*(1 - cos(2*pi*(xc_fl - x_bump)/l_bump)), 0) + a_rough*(0.010*sin(0.31*xc_fl/L_road + 0.4) + 0.006*sin(0.77*xc_fl/L_road + 2.1) + 0.004*sin(1.9*xc_fl/L_road + 4.0) + 0.002*sin(4.3*xc_fl/L_road + 1.3) + 0.001*sin(9.7*xc_fl/L_road + 5.2) + 0.0005*sin(21*xc_fl/L_road + 3.3) + 0.0004*sin(0.53*yc_fl/L_road + 1.1))", unit: m}
  Fz_fl: {expr: "max(k_t*(R0 - (zc_fl - zr_fl)), 0)", unit: N, doc: tyre load}
  sx_fl: {expr: "(R0*om_fl - vl_fl)/(abs(vl_fl) + v_eps)", unit: 1, doc: longitudinal slip}
  sy_fl: {expr: "-vt_fl/(abs(vl_fl) + v_eps)", unit: 1, doc: lateral slip (slip angle)}
  sn_fl: {expr: "sqrt((C_x*sx_fl)^2 + (C_y*sy_fl)^2) + 1e-9", unit: 1}
  sat_fl: {expr: "mu*tanh(sn_fl/mu)/sn_fl", unit: 1, doc: friction saturation}
  F_fl: {expr: "F_sf + k_f*s_fl*(1 + (s_fl/s_prog)^2) + if_else(ds_fl > 0, d_comp*ds_fl, d_reb*ds_fl)", unit: N, doc: suspension force}
  zr_fr: {expr: "if_else(xc_fr > x_bump and xc_fr < x_bump + l_bump, h_bump/2*(1 - cos(2*pi*(xc_fr - x_bump)/l_bump)), 0) + a_rough*(0.010*sin(0.31*xc_fr/L_road + 0.4) + 0.006*sin(0.77*xc_fr/L_road + 2.1) + 0.004*sin(1.9*xc_fr/L_road + 4.0) + 0.002*sin(4.3*xc_fr/L_road + 1.3) + 0.001*sin(9.7*xc_fr/L_road + 5.2) + 0.0005*sin(21*xc_fr/L_road + 3.3) + 0.0004*sin(0.53*yc_fr/L_road + 1.1))", unit: m}
  Fz_fr: {expr: "max(k_t*(R0 - (zc_fr - zr_fr)), 0)", unit: N, doc: tyre load}
  sx_fr: {expr: "(R0*om_fr - vl_fr)/(abs(vl_fr) + v_eps)", unit: 1, doc: longitudinal slip}
  sy_fr: {expr: "-vt_fr/(abs(vl_fr) + v_eps)", unit: 1, doc: lateral slip (slip angle)}
  sn_fr: {expr: "sqrt((C_x*sx_fr)^2 + (C_y*sy_fr)^2) + 1e-9", unit: 1}
  sat_fr: {expr: "mu*tanh(sn_fr/mu)/sn_fr", unit: 1, doc: friction saturation}
  F_fr: {expr: "F_sf + k_f*s_fr*(1 + (s_fr/s_prog)^2) + if_else(ds_fr > 0, d_comp*ds_fr, d_reb*ds_fr)", unit: N, doc: suspension force}
  zr_rl: {expr: "if_else(xc_rl > x_bump and xc_rl < x_bump + l_bump, h_bump/2*(1 - cos(2*pi*(xc_rl - x_bump)/l_bump)), 0) + a_rough*(0.010*sin(0.31*xc_rl/L_road + 0.4) + 0.006*sin(0.77*xc_rl/L_road + 2.1) + 0.004*sin(1.9*xc_rl/L_road + 4.0) + 0.002*sin(4.3*xc_rl/L_road + 1.3) + 0.001*sin(9.7*xc_rl/L_road + 5.2) + 0.0005*sin(21*xc_rl/L_road + 3.3) + 0.0004*sin(0.53*yc_rl/L_road + 1.1))", unit: m}
  Fz_rl: {expr: "max(k_t*(R0 - (zc_rl - zr_rl)), 0)", unit: N, doc: tyre load}
  sx_rl: {expr: "(R0*om_rl - vl_rl)/(abs(vl_rl) + v_eps)", unit: 1, doc: longitudinal slip}
  sy_rl: {expr: "-vt_rl/(abs(vl_rl) + v_eps)", unit: 1, doc: lateral slip (slip angle)}
  sn_rl: {expr: "sqrt((C_x*sx_rl)^2 + (C_y*sy_rl)^2) + 1e-9", unit: 1}
  sat_rl: {expr: "mu*tanh(sn_rl/mu)/sn_rl", unit: 1, doc: friction saturation}
  F_rl: {expr: "F_sr + k_r*s_rl*(1 + (s_rl/s_prog)^2) + if_else(ds_rl > 0, d_comp*ds_rl, d_reb*ds_rl)", unit: N, doc: suspension force}
  zr_rr: {expr: "if_else(xc_rr > x_bump and xc_rr < x_bump + l_bump, h_bump/2*(1 - cos(2*pi*(xc_rr - x_bump)/l_bump)), 0) + a_rough*(0.010*sin(0.31*xc_rr/L_road + 0.4) + 0.006*sin(0.77*xc_rr/L_road + 2.1) + 0.004*sin(1.9*xc_rr/L_road + 4.0) + 0.002*sin(4.3*xc_rr/L_road + 1.3) + 0.001*sin(9.7*xc_rr/L_road + 5.2) + 0.0005*sin(21*xc_rr/L_road + 3.3) + 0.0004*sin(0.53*yc_rr/L_road + 1.1))", unit: m}
  Fz_rr: {expr: "max(k_t*(R0 - (zc_rr - zr_rr)), 0)", unit: N, doc: tyre load}
  sx_rr: {expr: "(R0*om_rr - vl_rr)/(abs(vl_rr) + v_eps)", unit: 1, doc: longitudinal slip}
  sy_rr: {expr: "-vt_rr/(abs(vl_rr) + v_eps)", unit: 1, doc: lateral slip (slip angle)}
  sn_rr: {expr: "sqrt((C_x*sx_rr)^2 + (C_y*sy_rr)^2) + 1e-9", unit: 1}
  sat_rr: {expr: "mu*tanh(sn_rr/mu)/sn_rr", unit: 1, doc: friction saturation}
  F_rr: {expr: "F_sr + k_r*s_rr*(1 + (s_rr/s_prog)^2) + if_else(ds_rr > 0, d_comp*ds_rr, d_reb*ds_rr)", unit: N, doc: suspension force}
equations:
  - sigma*der(Fx_fl) = (abs(vl_fl) + v_eps)*(sat_fl*C_x*sx_fl*Fz_fl - Fx_fl)
  - sigma*der(Fy_fl) = (abs(vl_fl) + v_eps)*(sat_fl*C_y*sy_fl*Fz_fl - Fy_fl)
  - sigma*der(Fx_fr) = (abs(vl_fr) + v_eps)*(sat_fr*C_x*sx_fr*Fz_fr - Fx_fr)
  - sigma*der(Fy_fr) = (abs(vl_fr) + v_eps)*(sat_fr*C_y*sy_fr*Fz_fr - Fy_fr)
  - sigma*der(Fx_rl) = (abs(vl_rl) + v_eps)*(sat_rl*C_x*sx_rl*Fz_rl - Fx_rl)
  - sigma*der(Fy_rl) = (abs(vl_rl) + v_eps)*(sat_rl*C_y*sy_rl*Fz_rl - Fy_rl)
  - sigma*der(Fx_rr) = (abs(vl_rr) + v_eps)*(sat_rr*C_x*sx_rr*Fz_rr - Fx_rr)
  - sigma*der(Fy_rr) = (abs(vl_rr) + v_eps)*(sat_rr*C_y*sy_rr*Fz_rr - Fy_rr)
multibody:
  gravity: [0, 0, -g]
  coordinates:
    x: {unit: m}
    y: {unit: m}
    z: {start: z0, unit: m}
    roll: {unit: rad}
    pitch: {unit: rad}
    yaw: {unit: rad}
    s_fl: {unit: m, doc: "suspension travel, up positive"}
    phi_fl: {unit: rad}
    s_fr: {unit: m, doc: "suspension travel, up positive"}
    phi_fr: {unit: rad}
    s_rl: {unit: m, doc: "suspension travel, up positive"}
    phi_rl: {unit: rad}
    s_rr: {unit: m, doc: "suspension travel, up positive"}
    phi_rr: {unit: rad}
  speeds:
    vx: {frame: body, velocity: x, start: v_set, unit: m/s}
    vy: {frame: body, velocity: y, unit: m/s}
    vz: {frame: body, velocity: z, unit: m/s}
    wx: {frame: body, angular_velocity: x, unit: rad/s}
    wy: {frame: body, angular_velocity: y, unit: rad/s}
    wz: {frame: body, angular_velocity: z, unit: rad/s}
    ds_fl: {rate_of: s_fl, unit: m/s}
    om_fl: {rate_of: phi_fl, start: v_set/R0, unit: rad/s}
    ds_fr: {rate_of: s_fr, unit: m/s}
    om_fr: {rate_of: phi_fr, start: v_set/R0, unit: rad/s}
    ds_rl: {rate_of: s_rl, unit: m/s}
    om_rl: {rate_of: phi_rl, start: v_set/R0, unit: rad/s}
    ds_rr: {rate_of: s_rr, unit: m/s}
    om_rr: {rate_of: phi_rr, start: v_set/R0, unit: rad/s}
  frames:
    body: {translate: [x, y, z], rotate: [z: yaw, y: pitch, x: roll]}
    carrier_fl: {parent: body, translate: [l_f, w_f/2, -h_s + s_fl], rotate: [z: "if_else(time > t_steer and time < t_steer + T_steer, delta_max*sin(2*pi*(time - t_steer)/T_steer), 0)"]}
    wheel_fl: {parent: carrier_fl, rotate: [y: phi_fl]}
    carrier_fr: {parent: body, translate: [l_f, -w_f/2, -h_s + s_fr], rotate: [z: "if_else(time > t_steer and time < t_steer + T_steer, delta_max*sin(2*pi*(time - t_steer)/T_steer), 0)"]}
    wheel_fr: {parent: carrier_fr, rotate: [y: phi_fr]}
    carrier_rl: {parent: body, translate: [-l_r, w_r/2, -h_s + s_rl]}
    wheel_rl: {parent: carrier_rl, rotate: [y: phi_rl]}
    carrier_rr: {parent: body, translate: [-l_r, -w_r/2, -h_s + s_rr]}
    wheel_rr: {parent: carrier_rr, rotate: [y: phi_rr]}
  bodies:
    body: {mass: m_b, inertia: [I_xx, I_yy, I_zz]}
    carrier_fl: {mass: m_c, inertia: [0.3, 0.3, 0.3]}
    wheel_fl: {mass: m_w, inertia: [I_tilt, I_spin, I_tilt]}
    carrier_fr: {mass: m_c, inertia: [0.3, 0.3, 0.3]}
    wheel_fr: {mass: m_w, inertia: [I_tilt, I_spin, I_tilt]}
    carrier_rl: {mass: m_c, inertia: [0.3, 0.3, 0.3]}
    wheel_rl: {mass: m_w, inertia: [I_tilt, I_spin, I_tilt]}
    carrier_rr: {mass: m_c, inertia: [0.3, 0.3, 0.3]}
    wheel_rr: {mass: m_w, inertia: [I_tilt, I_spin, I_tilt]}
  forces:
    - {body: body, reaction: carrier_fl, force: [0, 0, F_fl], in: body}
    - {body: wheel_fl, force: [Fx_fl, Fy_fl, 0], torque: [R0*Fy_fl, -R0*Fx_fl, 0], in: carrier_fl}
    - {body: wheel_fl, force: [0, 0, Fz_fl]}
    - {body: body, reaction: carrier_fr, force: [0, 0, F_fr], in: body}
    - {body: wheel_fr, force: [Fx_fr, Fy_fr, 0], torque: [R0*Fy_fr, -R0*Fx_fr, 0], in: carrier_fr}
    - {body: wheel_fr, force: [0, 0, Fz_fr]}
    - {body: body, reaction: carrier_rl, force: [0, 0, F_rl], in: body}
    - {body: wheel_rl, force: [Fx_rl, Fy_rl, 0], torque: [R0*Fy_rl, -R0*Fx_rl, 0], in: carrier_rl}
    - {body: wheel_rl, force: [0, 0, Fz_rl]}
    - {body: wheel_rl, reaction: carrier_rl, torque: [0, "K_v*(v_set - vx)", 0], in: carrier_rl}
    - {body: body, reaction: carrier_rr, force: [0, 0, F_rr], in: body}
    - {body: wheel_rr, force: [Fx_rr, Fy_rr, 0], torque: [R0*Fy_rr, -R0*Fx_rr, 0], in: carrier_rr}
    - {body: wheel_rr, force: [0, 0, Fz_rr]}
    - {body: wheel_rr, reaction: carrier_rr, torque: [0, "K_v*(v_set - vx)", 0], in: carrier_rr}
  measures:
    zc_fl: {frame: carrier_fl, position: z, unit: m}
    xc_fl: {frame: carrier_fl, position: x, unit: m}
    yc_fl: {frame: carrier_fl, position: y, unit: m}
    vzc_fl: {frame: carrier_fl, velocity: z, unit: m/s}
    vl_fl: {frame: carrier_fl, velocity: x, in: carrier_fl, unit: m/s}
    vt_fl: {frame: carrier_fl, velocity: y, in: carrier_fl, unit: m/s}
    zc_fr: {frame: carrier_fr, position: z, unit: m}
    xc_fr: {frame: carrier_fr, position: x, unit: m}
    yc_fr: {frame: carrier_fr, position: y, unit: m}
    vzc_fr: {frame: carrier_fr, velocity: z, unit: m/s}
    vl_fr: {frame: carrier_fr, velocity: x, in: carrier_fr, unit: m/s}
    vt_fr: {frame: carrier_fr, velocity: y, in: carrier_fr, unit: m/s}
    zc_rl: {frame: carrier_rl, position: z, unit: m}
    xc_rl: {frame: carrier_rl, position: x, unit: m}
    yc_rl: {frame: carrier_rl, position: y, unit: m}
    vzc_rl: {frame: carrier_rl, velocity: z, unit: m/s}
    vl_rl: {frame: carrier_rl, velocity: x, in: carrier_rl, unit: m/s}
    vt_rl: {frame: carrier_rl, velocity: y, in: carrier_rl, unit: m/s}
    zc_rr: {frame: carrier_rr, position: z, unit: m}
    xc_rr: {frame: carrier_rr, position: x, unit: m}
    yc_rr: {frame: carrier_rr, position: y, unit: m}
    vzc_rr: {frame: carrier_rr, velocity: z, unit: m/s}
    vl_rr: {frame: carrier_rr, velocity: x, in: carrier_rr, unit: m/s}
    vt_rr: {frame: carrier_rr, velocity: y, in: carrier_rr, unit: m/s}
outputs:
  yaw_rate: {expr: wz, unit: rad/s}
  speed: {expr: vx, unit: m/s}
experiment: {stop_time: 6, rtol: 1e-6, atol: 1e-8, output_interval: 1e-2, max_step: 2e-3}
