model: FourBar
doc: A closed four-bar linkage under gravity.
parameters:
  g: {value: 9.81, unit: m/s^2}
  l1: {value: 0.4, unit: m}
  l2: {value: 1.0, unit: m}
  l3: {value: 0.8, unit: m}
  d: {value: 1.0, unit: m}
  m1: {value: 1.0, unit: kg}
  m2: {value: 2.0, unit: kg}
  m3: {value: 1.5, unit: kg}
multibody:
  gravity: [0, -g, 0]
  coordinates:
    q1: {start: 1.0, unit: rad}
    q2: {start: -0.5, unit: rad}
    q3: {start: 1.5, unit: rad}
  speeds:
    u1: {rate_of: q1, start: 0.5}
    u2: {rate_of: q2}
    u3: {rate_of: q3}
  frames:
    crank: {rotate: [z: q1]}
    coupler: {parent: crank, translate: [l1, 0, 0], rotate: [z: q2]}
    rocker: {translate: [d, 0, 0], rotate: [z: q3]}
  bodies:
    crank: {mass: m1, cg: [l1/2, 0, 0], inertia: [0.001, m1*l1^2/12, m1*l1^2/12]}
    coupler: {mass: m2, cg: [l2/2, 0, 0], inertia: [0.001, m2*l2^2/12, m2*l2^2/12]}
    rocker: {mass: m3, cg: [l3/2, 0, 0], inertia: [0.001, m3*l3^2/12, m3*l3^2/12]}
  constraints:
    loop_x: {position: "l1*cos(q1) + l2*cos(q1 + q2) - d - l3*cos(q3)"}
    loop_y: {position: "l1*sin(q1) + l2*sin(q1 + q2) - l3*sin(q3)"}
  dependent: [q2, q3, u2, u3]
experiment: {stop_time: 2.0, output_interval: 0.01}
