model: PController
doc: Proportional position controller u = P (yd - y).
parameters:
  P: {value: 4e-3, unit: 1, doc: "proportional gain: spool metres per metre of error"}
inputs:
  y:  {unit: m, doc: measured position}
  yd: {unit: m, doc: desired position}
outputs:
  u: {expr: P*(yd - y), unit: m}
