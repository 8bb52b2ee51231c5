model: FreeBodyQuaternion
doc: >
  A free rigid body in torque-free motion, tumbling: full inertia tensor about its centre
  of mass (principal moments 0.137, 0.339, 0.434 kg m^2, principal axes skew to the
  body frame), the centre of mass off the frame's origin, orientation a unit quaternion
  (Euler parameters e0..e3, no singular attitude), speeds the body-fixed velocity of the
  origin and the body-fixed angular velocity (Rill's floating base). Energy and the
  angular momentum in the inertial frame stay constant; the body turns through every
  attitude, so three angles of any sequence would meet their singularity.
parameters:
  m: {value: 2.5, unit: kg}
  Ixx: {value: 0.30, unit: kg*m^2}
  Iyy: {value: 0.25, unit: kg*m^2}
  Izz: {value: 0.36, unit: kg*m^2}
  Ixy: {value: 0.06, unit: kg*m^2}
  Ixz: {value: -0.08, unit: kg*m^2}
  Iyz: {value: 0.10, unit: kg*m^2}
multibody:
  coordinates:
    x: {start: 0, unit: m}
    y: {start: 0, unit: m}
    z: {start: 0, unit: m}
    e0: {start: 0.5}
    e1: {start: 0.5}
    e2: {start: 0.5}
    e3: {start: 0.5}
  speeds:
    vx: {frame: body, velocity: x, start: 0.3, unit: m/s}
    vy: {frame: body, velocity: y, start: -0.2, unit: m/s}
    vz: {frame: body, velocity: z, start: 0.1, unit: m/s}
    wx: {frame: body, angular_velocity: x, start: 2.0, unit: rad/s}
    wy: {frame: body, angular_velocity: y, start: -3.0, unit: rad/s}
    wz: {frame: body, angular_velocity: z, start: 5.0, unit: rad/s}
  frames:
    body: {translate: [x, y, z], rotate: [quaternion: [e0, e1, e2, e3]]}
  bodies:
    body:
      mass: m
      cg: [0.05, -0.02, 0.03]
      inertia: [[Ixx, Ixy, Ixz], [Ixy, Iyy, Iyz], [Ixz, Iyz, Izz]]
outputs:
  quaternion_length: {expr: sqrt(e0^2 + e1^2 + e2^2 + e3^2)}
experiment: {stop_time: 20, rtol: 1e-12, atol: 1e-14, output_interval: 1e-2}
