model: ChernouskoContainment
doc: >
  Monte-Carlo check of Chernousko's bound (models/uncertain/chernousko_ellipsoid.yaml):
  one trajectory of the uncertain oscillator x' = (C0 + c(t) E21) x, |c(t)| <= b, from
  eps (cos theta, sin theta) on the initial circle, beside the ellipsoid E(0, Q(t)); the
  output V = x^T Q^-1 x must stay <= 1. c(t) is bang-bang: b sign(sin(omega t + phi))
  with feedback = 0, or the energy-pumping b sign(x1 x2) with feedback = 1 (it maximises
  d|x|^2/dt = 2 c x1 x2). `dynco sweep` draws omega, phi, theta and feedback
  (docs/seed-systems.md).
parameters:
  b:        {value: 0.8, doc: bound of the trajectory's c(t)}
  b_bound:  {value: 0.8, doc: "the b the ellipsoid is computed for (below b: no bound)"}
  eps:      {value: 1}
  omega:    {value: 5, unit: 1/s, doc: switching frequency of c(t)}
  phi:      {value: 0, doc: phase of c(t)}
  theta:    {value: 0, doc: angle of the start on the initial circle}
  feedback: {value: 0, doc: "1 for c = b sign(x1 x2), 0 for the periodic c(t)"}
  C0:  {shape: [2, 2], value: [[0, 1], [-1, 0]]}
  E21: {shape: [2, 2], value: [[0, 0], [1, 0]], doc: where c(t) enters}
components:
  bound: {model: ../../models/uncertain/chernousko_ellipsoid.yaml, parameters: {b: b_bound, eps: eps}}
states:
  x: {shape: [2], start: ["eps*cos(theta)", "eps*sin(theta)"]}
variables:
  c: {expr: "b*(feedback*sign(x_1*x_2) + (1 - feedback)*sign(sin(omega*time + phi)))"}
  Q: {shape: [2, 2], expr: [[bound.Q_1_1, bound.Q_1_2], [bound.Q_1_2, bound.Q_2_2]]}
outputs:
  V: {expr: "transpose(x)*inverse(Q)*x"}   # <= 1 inside the ellipsoid
equations:
  - der(x) = (C0 + c*E21)*x
experiment: {stop_time: 1.2, output_interval: 0.001, rtol: 1e-9, atol: 1e-12}
