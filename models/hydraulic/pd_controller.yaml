model: PDController
doc: Proportional-derivative position controller u = P (yd - y) + D (yd' - y').
parameters:
  P: {value: 9e-3, unit: 1, doc: proportional gain}
  D: {value: 5e-3, unit: s, doc: derivative gain}
inputs:
  y:     {unit: m,   doc: measured position}
  v:     {unit: m/s, doc: measured velocity}
  yd:    {unit: m,   doc: desired position}
  yd_d:  {unit: m/s, doc: desired velocity}
outputs:
  u: {expr: P*(yd - y) + D*(yd_d - v), unit: m}
