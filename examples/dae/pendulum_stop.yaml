model: PendulumStop
doc: >
  cartesian_pendulum.yaml swinging against a stop at x = wall, which returns it with the
  coefficient of restitution e: an index-3 DAE on IDA with a state event. At each impact
  the event sets both velocity components; vx is a state, vy one that index reduction
  made algebraic, and IDACalcIC after the event puts vy and the tension back on the
  constraints (docs/dae.md, "Events, samples and switches on IDA").
parameters:
  m:      {value: 1.0,  unit: kg,    doc: bob mass}
  L:      {value: 1.0,  unit: m,     doc: rod length}
  g:      {value: 9.81, unit: m/s^2}
  theta0: {value: 0.5,  doc: start angle from the downward vertical (rad)}
  wall:   {value: -0.3, unit: m,     doc: the stop's horizontal position}
  e:      {value: 0.8,  doc: coefficient of restitution}
states:
  x:  {start: L*sin(theta0), unit: m}
  y:  {start: -L*cos(theta0), unit: m}
  vx: {start: 0, unit: m/s}
  vy: {start: 0, unit: m/s}
variables:
  tension: {unit: N/m, doc: rod force per unit length (the multiplier)}
equations:
  - der(x) = vx
  - der(y) = vy
  - m*der(vx) = -tension*x
  - m*der(vy) = -tension*y - m*g
  - x^2 + y^2 = L^2
events:
  - when: x < wall
    set: {vx: -e*pre(vx), vy: -e*pre(vy)}
experiment: {stop_time: 6, output_interval: 0.01, rtol: 1e-10, atol: 1e-12}
