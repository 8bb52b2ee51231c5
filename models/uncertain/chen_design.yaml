model: ChenLyapunovDesign
doc: >
  Chen's Lyapunov-equation design for uncertain systems (RBCM 19(2), section 3, eqs 25-30)
  on a mass m driven by a force with a bounded disturbance v: x' = A x + B (u + v) with
  A = [0 1; 0 0], B = [0; 1/m]. A gain K = [k1 k2] makes At = A - B K Hurwitz; P solves
  At^T P + P At = -I (eq 27), here in closed form for At = [0 1; -a -b] with a = k1/m,
  b = k2/m; the control is u = -K x - gamma B^T P x (eq 28) and V = x^T P x (eq 29). With
  v = 0, dV/dt = -x^T (I + 2 gamma P B B^T P) x (eq 30). The paper has no numbers: m = 1,
  K = [4 2] (poles -1 +- 1.73j) and gamma = 0.5 are this model's choice. Unit-free, like
  the design (Q = I weighs position and velocity alike).
parameters:
  m:     {value: 1, doc: mass}
  k1:    {value: 4, doc: position gain}
  k2:    {value: 2, doc: velocity gain}
  gamma: {value: 0.5, doc: robustifying gain (eq 28)}
  a:     {value: k1/m}
  b:     {value: k2/m}
  p11:   {value: (a^2 + a + b^2)/(2*a*b), doc: P solves At^T P + P At = -I}
  p12:   {value: 1/(2*a)}
  p22:   {value: (1 + a)/(2*a*b)}
inputs:
  v: {value: 0, doc: "disturbance, |v| <= vhat (assumption 4)"}
states:
  x1: {start: 1, doc: position}
  x2: {start: 0, doc: velocity}
variables:
  u: {expr: -(k1*x1 + k2*x2) - gamma*(p12*x1 + p22*x2)/m, doc: eq 28}
outputs:
  position: x1
equations:
  - der(x1) = x2
  - m*der(x2) = u + v
lyapunov:
  doc: V = x^T P x (eq 29); P's entries are parameters of the model.
  coordinates:
    e1: x1
    e2: x2
  V: p11*e1^2 + 2*p12*e1*e2 + p22*e2^2
experiment: {stop_time: 10}
