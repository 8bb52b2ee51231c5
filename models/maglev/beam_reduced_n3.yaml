model: MaglevBeamN3
doc: >
  The recommended 3rd-order reduced model of the levitated beam (Sales et al. 1997,
  eq. 7), from the amplifier voltage to the gap-sensor voltage (the DC gain -2.36
  against the rough model's -1.2e-3 m/V suggests a sensor of about 1.9 V/mm; the paper
  gives no units), in deviations:
  G_N3(s) = k (s - z1)(s + z2) / [(s + p1)(s + p2)(s - p_u)], k = -7.19,
  unstable pole p_u = 53.22 1/s (Table 5: 8.47039 Hz), non-minimum-phase zero
  z1 = 408.56 1/s. Realised as the cascade of the printed factors, each a first-order
  section: 1/(s + p1), then (s - z1)/(s + p2), then (s + z2)/(s - p_u), then k.
parameters:
  k:   {value: -7.19, unit: 1/s}
  z1:  {value: 408.56, unit: 1/s}
  z2:  {value: 412.90, unit: 1/s}
  p1:  {value: 107.77, unit: 1/s}
  p2:  {value: 89.47, unit: 1/s}
  p_u: {value: 53.22, unit: 1/s}
inputs:
  Ve: {value: 0, unit: V}
states:
  x1: {unit: V*s}
  x2: {unit: V*s^2}
  x3: {unit: V*s^2}
variables:
  y1: {expr: x1, unit: V*s}
  y2: {expr: y1 - (p2 + z1)*x2, unit: V*s}
  y3: {expr: y2 + (p_u + z2)*x3, unit: V*s}
outputs:
  sensor: {expr: k*y3, unit: V}
equations:
  - der(x1) = Ve - p1*x1
  - der(x2) = y1 - p2*x2
  - der(x3) = y2 + p_u*x3
