model: DiscreteCompensator
doc: >
  A sampled linear compensator of order up to 4, the maglev stabilisers' common form:
  R(z) u = S(z) e with e = ref - y sampled at 3 kHz and u held between samples
  (zero-order hold), R(z) = z^4 + a1 z^3 + a2 z^2 + a3 z + a4 and
  S(z) = b0 z^4 + b1 z^3 + b2 z^2 + b3 z + b4 (a lower order leaves the last
  coefficients 0). b0 acts at the sample itself: no computational delay. The held
  deviation is limited to [umin, umax] before it is stored, so the history holds what
  the plant really received. The output is the bias u0 plus the deviation. Every use
  places the closed loop's poles on the zero-order-hold discretised plant
  (tests/test_maglev_family.py recomputes each design with scipy).
parameters:
  ref:  {value: 0, doc: setpoint of y}
  u0:   {value: 0, doc: bias added to the output}
  umin: {value: -1e12}
  umax: {value: 1e12}
  a1: 0
  a2: 0
  a3: 0
  a4: 0
  b0: 0
  b1: 0
  b2: 0
  b3: 0
  b4: 0
inputs:
  y: {doc: the measurement}
variables:
  e: {expr: ref - y}
discrete:
  clock:
    rate: 3000
    states:
      u: 0
      u1: 0
      u2: 0
      u3: 0
      e1: 0
      e2: 0
      e3: 0
      e4: 0
    update:
      u: "min(max(-a1*u - a2*u1 - a3*u2 - a4*u3 + b0*e + b1*e1 + b2*e2 + b3*e3 + b4*e4, umin), umax)"
      u1: u
      u2: u1
      u3: u2
      e1: e
      e2: e1
      e3: e2
      e4: e3
outputs:
  out: {expr: u0 + u}
