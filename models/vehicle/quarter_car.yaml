model: QuarterCar
doc: >
  Quarter car on a road profile: body (sprung mass) and wheel (unsprung mass) moving
  vertically; progressive spring, asymmetric damper, tyre that lifts off. Coordinates
  are displacements from the static equilibrium. Values: a mid-size car (about 1500 kg),
  chosen within the typical passenger-car ranges given by Rill, Road Vehicle Dynamics
  (CRC Press 2011, ch. "Vertical dynamics") and Gillespie, Fundamentals of Vehicle
  Dynamics (SAE 1992, ch. 5); see docs/multibody.md.
parameters:
  m_body:  {value: 350,    unit: kg,    doc: quarter of the sprung mass of a 1500 kg car}
  m_wheel: {value: 45,     unit: kg,    doc: "wheel, tyre, brake and knuckle (unsprung)"}
  k_s:     {value: 2.2e4,  unit: N/m,   doc: suspension spring rate at the wheel (body mode ~1.2 Hz)}
  s_prog:  {value: 0.08,   unit: m,     doc: travel at which the spring is 2x stiffer (progressive)}
  d_comp:  {value: 1.2e3,  unit: N*s/m, doc: damper rate in compression}
  d_reb:   {value: 2.4e3,  unit: N*s/m, doc: damper rate in rebound (typically 2-3x compression)}
  k_t:     {value: 2.2e5,  unit: N/m,   doc: radial tyre stiffness (205/55 R16 class)}
  d_t:     {value: 50,     unit: N*s/m, doc: tyre damping (small)}
  g:       {value: 9.81,   unit: m/s^2}
  v:       {value: 15,     unit: m/s,   doc: driving speed (54 km/h)}
  x_bump:  {value: 5,      unit: m,     doc: where the obstacle starts}
  h_bump:  {value: 0.05,   unit: m,     doc: obstacle height (cosine bump)}
  l_bump:  {value: 0.6,    unit: m,     doc: obstacle length}
  F_t0:    {value: (m_body + m_wheel)*g, unit: N, doc: static tyre load}
variables:
  x_road:  {expr: v*time, unit: m}
  z_road:
    expr: if_else(x_road > x_bump and x_road < x_bump + l_bump, h_bump/2*(1 - cos(2*pi*(x_road - x_bump)/l_bump)), 0)
    unit: m
  dz_road:
    expr: if_else(x_road > x_bump and x_road < x_bump + l_bump, h_bump*pi*v/l_bump*sin(2*pi*(x_road - x_bump)/l_bump), 0)
    unit: m/s
  travel:  {expr: z_wheel - z_body, unit: m, doc: suspension compression}
  travel_rate: {expr: w_wheel - w_body, unit: m/s}
  F_spring: {expr: k_s*travel*(1 + (travel/s_prog)^2), unit: N}
  F_damper: {expr: "if_else(travel_rate > 0, d_comp*travel_rate, d_reb*travel_rate)", unit: N}
  F_susp:  {expr: m_body*g + F_spring + F_damper, unit: N, doc: pushes body up and wheel down}
  F_tyre:  {expr: "max(F_t0 + k_t*(z_road - z_wheel) + d_t*(dz_road - w_wheel), 0)", unit: N}
multibody:
  gravity: [0, 0, -g]
  coordinates:
    z_body:  {unit: m}
    z_wheel: {unit: m}
  speeds:
    w_body:  {rate_of: z_body, unit: m/s}
    w_wheel: {rate_of: z_wheel, unit: m/s}
  frames:
    body:  {translate: [0, 0, z_body]}
    wheel: {translate: [0, 0, z_wheel]}
  bodies:
    body:  {mass: m_body, inertia: [1, 1, 1]}
    wheel: {mass: m_wheel, inertia: [1, 1, 1]}
  forces:
    - {body: body, reaction: wheel, force: [0, 0, F_susp]}
    - {body: wheel, force: [0, 0, F_tyre]}
outputs:
  body_acceleration: {expr: (F_susp - m_body*g)/m_body, unit: m/s^2}
  tyre_load: {expr: F_tyre, unit: N}
experiment: {stop_time: 2.0, rtol: 1e-8, atol: 1e-9, output_interval: 1e-3, max_step: 1e-3}
