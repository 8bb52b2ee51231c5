model: DampedPendulum
doc: >
  A damped pendulum with its energy as Lyapunov function: V = g/l (1 - cos(theta)) +
  omega^2/2 is not a quadratic form, so dynco analyze checks V > 0 and dV/dt < 0 on
  sampled points of the region (sampled, not proven). dV/dt = -c omega^2.
parameters:
  g: {value: 9.81, unit: m/s^2}
  l: {value: 1,    unit: m}
  c: {value: 0.5,  unit: 1/s, doc: damping}
states:
  theta: {start: 0.5, unit: rad}
  omega: {start: 0,   unit: rad/s}
outputs:
  angle: {expr: theta, unit: rad}
equations:
  - der(theta) = omega
  - der(omega) = -g/l*sin(theta) - c*omega
lyapunov:
  coordinates: {th: theta, om: omega}
  V: g/l*(1 - cos(th)) + 1/2*om^2
  region: {theta: [-3, 3], omega: [-4, 4]}
  samples: 2000
experiment: {stop_time: 20}
