model: HeavyTopQuaternion
doc: >
  The heavy symmetric top of heavy_top.yaml (Rochinha & Sampaio 1997, section 4.4 (a):
  M g = 20, l = 1, I11 = I22 = 5, I33 = 1 about the fixed point, spin 50 rad/s, axis
  tilted by 0.3 rad, released without precession) on a spherical joint whose orientation
  is a unit quaternion (Euler parameters e0..e3) instead of z-x-z Euler angles: no
  singularity when the axis passes the vertical, where the Euler angles' precession and
  spin are undefined. Speeds: the body-fixed angular velocity (Euler's equations). The
  start is the Euler-angle start turned into a quaternion: a turn by the tilt about x.
parameters:
  Mg:    {value: 20, unit: N, doc: weight}
  g:     {value: 9.81, unit: m/s^2}
  M:     {value: Mg/g, unit: kg}
  l:     {value: 1, unit: m, doc: fixed point to centre of mass}
  I11:   {value: 5, unit: kg*m^2, doc: transverse inertia about the fixed point}
  I33:   {value: 1, unit: kg*m^2, doc: axial inertia}
  I11_cg: {value: I11 - M*l^2, unit: kg*m^2, doc: transverse inertia about the centre of mass}
  tilt:  {value: 0.3, unit: rad, doc: initial tilt of the axis (assumed as in Simo & Wong)}
  spin:  {value: 50, unit: rad/s, doc: initial spin}
multibody:
  gravity: [0, 0, -g]
  coordinates:
    e0: {start: cos(tilt/2), doc: scalar part of the quaternion}
    e1: {start: sin(tilt/2)}
    e2: {start: 0}
    e3: {start: 0}
  speeds:
    wx: {frame: top, angular_velocity: x, start: 0, unit: rad/s}
    wy: {frame: top, angular_velocity: y, start: 0, unit: rad/s}
    wz: {frame: top, angular_velocity: z, start: spin, unit: rad/s}
  frames:
    top: {rotate: [quaternion: [e0, e1, e2, e3]]}   # a spherical joint at the world origin
  bodies:
    top: {mass: M, cg: [0, 0, l], inertia: [I11_cg, I11_cg, I33]}
variables:
  norm2: {expr: e0^2 + e1^2 + e2^2 + e3^2, doc: squared length of the quaternion (kept at 1)}
  axis_z: {expr: 1 - 2*(e1^2 + e2^2)/norm2, doc: vertical component of the symmetry axis}
outputs:
  tilt_angle: {expr: acos(axis_z), unit: rad}
  spin_rate: {expr: wz, unit: rad/s}
  energy: {expr: 1/2*(I11*(wx^2 + wy^2) + I33*wz^2) + Mg*l*axis_z, unit: J}
  quaternion_length: {expr: sqrt(norm2)}
experiment: {stop_time: 10, rtol: 1e-10, atol: 1e-12, output_interval: 1e-3}
