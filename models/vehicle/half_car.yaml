model: HalfCar
doc: >
  Half car in the pitch plane: body heave and pitch, front and rear wheel carriers
  moving along the body z axis, tyres that lift off, driving over a road obstacle at
  constant speed (the rear axle meets it (l_f + l_r)/v later). Values: half of the
  mid-size car of full_vehicle.yaml (see docs/multibody.md).
parameters:
  m_b:    {value: 675,  unit: kg, doc: half the sprung mass}
  I_yy:   {value: 1050, unit: kg*m^2, doc: half the body pitch inertia}
  l_f:    {value: 1.15, unit: m}
  l_r:    {value: 1.55, unit: m}
  h_s:    {value: 0.25, unit: m, doc: wheel centre below the body cg}
  m_u:    {value: 42,   unit: kg, doc: unsprung mass per corner}
  k_f:    {value: 2.6e4, unit: N/m}
  k_r:    {value: 2.4e4, unit: N/m}
  s_prog: {value: 0.08, unit: m}
  d_comp: {value: 1.5e3, unit: N*s/m}
  d_reb:  {value: 3.0e3, unit: N*s/m}
  k_t:    {value: 2.2e5, unit: N/m}
  g:      {value: 9.81, unit: m/s^2}
  v:      {value: 15, unit: m/s}
  x_bump: {value: 5, unit: m}
  h_bump: {value: 0.05, unit: m}
  l_bump: {value: 0.6, unit: m}
  F_sf:   {value: m_b*g*l_r/(l_f + l_r), unit: N, doc: static front spring load}
  F_sr:   {value: m_b*g*l_f/(l_f + l_r), unit: N, doc: static rear spring load}
variables:
  x_f: {expr: v*time, unit: m}
  x_r: {expr: v*time - l_f - l_r, unit: m}
  zr_f: {expr: "if_else(x_f > x_bump and x_f < x_bump + l_bump, h_bump/2*(1 - cos(2*pi*(x_f - x_bump)/l_bump)), 0)", unit: m}
  zr_r: {expr: "if_else(x_r > x_bump and x_r < x_bump + l_bump, h_bump/2*(1 - cos(2*pi*(x_r - x_bump)/l_bump)), 0)", unit: m}
  F_f: {expr: "F_sf + k_f*s_f*(1 + (s_f/s_prog)^2) + if_else(ds_f > 0, d_comp*ds_f, d_reb*ds_f)", unit: N}
  F_r: {expr: "F_sr + k_r*s_r*(1 + (s_r/s_prog)^2) + if_else(ds_r > 0, d_comp*ds_r, d_reb*ds_r)", unit: N}
  Ft_f: {expr: "max(F_sf + m_u*g + k_t*(zr_f - zc_f), 0)", unit: N}
  Ft_r: {expr: "max(F_sr + m_u*g + k_t*(zr_r - zc_r), 0)", unit: N}
multibody:
  gravity: [0, 0, -g]
  coordinates:
    z:     {unit: m, doc: body heave from the static position}
    pitch: {unit: rad}
    s_f:   {unit: m, doc: front suspension compression}
    s_r:   {unit: m}
  speeds:
    w:     {rate_of: z, unit: m/s}
    q:     {rate_of: pitch, unit: rad/s}
    ds_f:  {rate_of: s_f, unit: m/s}
    ds_r:  {rate_of: s_r, unit: m/s}
  frames:
    body:      {translate: [0, 0, z], rotate: [y: pitch]}
    carrier_f: {parent: body, translate: [l_f, 0, -h_s + s_f]}
    carrier_r: {parent: body, translate: [-l_r, 0, -h_s + s_r]}
  bodies:
    body:      {mass: m_b, inertia: [1, I_yy, 1]}
    carrier_f: {mass: m_u, inertia: [0.5, 0.5, 0.5]}
    carrier_r: {mass: m_u, inertia: [0.5, 0.5, 0.5]}
  forces:
    - {body: body, reaction: carrier_f, force: [0, 0, F_f], in: body}
    - {body: body, reaction: carrier_r, force: [0, 0, F_r], in: body}
    - {body: carrier_f, force: [0, 0, Ft_f]}
    - {body: carrier_r, force: [0, 0, Ft_r]}
  measures:
    zc_f: {frame: carrier_f, position: z, point: [0, 0, h_s], unit: m, doc: wheel centre height above its design position}
    zc_r: {frame: carrier_r, position: z, point: [0, 0, h_s], unit: m}
outputs:
  heave: {expr: z, unit: m}
  pitch_angle: {expr: pitch, unit: rad}
experiment: {stop_time: 2.0, rtol: 1e-8, atol: 1e-9, output_interval: 1e-3, max_step: 1e-3}
