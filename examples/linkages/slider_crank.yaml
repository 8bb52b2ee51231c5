model: SliderCrank
doc: >
  A slider-crank under gravity (y up): the crank turns about the origin, the connecting
  rod hinges on the crank tip and on a slider that moves along the x axis; a torque drives
  the crank. Closed loop: the rod's far end is the slider's position.
parameters:
  g: {value: 9.81, unit: m/s^2}
  r: {value: 0.1, unit: m, doc: crank radius}
  l: {value: 0.35, unit: m, doc: connecting rod length}
  m1: {value: 0.5, unit: kg}
  m2: {value: 0.8, unit: kg}
  m3: {value: 1.2, unit: kg, doc: slider (piston) mass}
  T: {value: 0.8, unit: N*m, doc: driving torque on the crank}
  c: {value: 2.0, unit: N*s/m, doc: viscous friction of the slider}
multibody:
  gravity: [0, -g, 0]
  coordinates:
    q1: {start: 0.3, unit: rad, doc: crank angle}
    q2: {start: -0.38, unit: rad, doc: rod angle relative to the crank (guess)}
    s: {start: 0.43, unit: m, doc: slider position (guess)}
  speeds:
    u1: {rate_of: q1, start: 2.0}
    u2: {rate_of: q2}
    us: {rate_of: s}
  frames:
    crank: {rotate: [z: q1]}
    rod: {parent: crank, translate: [r, 0, 0], rotate: [z: q2]}
    slider: {translate: [s, 0, 0]}
  bodies:
    crank: {mass: m1, cg: [r/2, 0, 0], inertia: [1e-4, m1*r^2/12, m1*r^2/12]}
    rod: {mass: m2, cg: [l/2, 0, 0], inertia: [1e-4, m2*l^2/12, m2*l^2/12]}
    slider: {mass: m3, inertia: [1e-3, 1e-3, 1e-3]}
  forces:
    - {body: crank, torque: [0, 0, T]}
    - {body: slider, force: [-c*us, 0, 0]}
  constraints:
    closure_x: {position: "r*cos(q1) + l*cos(q1 + q2) - s"}
    closure_y: {position: "r*sin(q1) + l*sin(q1 + q2)"}
  dependent: [q2, s, u2, us]
experiment: {stop_time: 2.0, output_interval: 0.01}
