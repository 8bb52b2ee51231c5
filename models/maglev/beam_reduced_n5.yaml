model: MaglevBeamN5
doc: >
  The 5th-order reduced model of the levitated beam (Sales et al. 1997, eq. 6), from the
  amplifier voltage to the gap-sensor voltage, in deviations: G_N3 (beam_reduced_n3.yaml)
  with its stable poles moved to -97.97 and -81.34 and one resonance added,
  G_N5(s) = k (s - z1)(s + z2)(s^2 + 2 zr s + zr^2 + zi^2)
           / [(s + p1)(s + p2)(s - p_u)(s^2 + 2 pr s + pr^2 + pw^2)].
  The sign of the zero pair's real part is ambiguous in the print, "(s - 0.18 +- 33.83j)";
  taken as in Table 5 (-0.02875 Hz): zeros -0.18 +- 33.83j, in the left half-plane
  (the DC gain and |G(jw)| do not tell them apart). Cascade of the printed factors:
  1/(s + p1), (s - z1)/(s + p2), (s + z2)/(s - p_u), then the biproper resonance
  section 1 + ((b1 - a1) s + b0 - a0)/(s^2 + a1 s + a0), then k.
parameters:
  k:   {value: -7.19, unit: 1/s}
  z1:  {value: 408.56, unit: 1/s}
  z2:  {value: 412.90, unit: 1/s}
  p1:  {value: 97.97, unit: 1/s}
  p2:  {value: 81.34, unit: 1/s}
  p_u: {value: 53.22, unit: 1/s}
  zr:  {value: 0.18, unit: 1/s, doc: zero pair -zr +- zi j}
  zi:  {value: 33.83, unit: 1/s}
  pr:  {value: 3.34, unit: 1/s, doc: pole pair -pr +- pw j}
  pw:  {value: 37.87, unit: 1/s}
  a1:  {value: 2*pr, unit: 1/s}
  a0:  {value: pr^2 + pw^2, unit: 1/s^2}
  b1:  {value: 2*zr, unit: 1/s}
  b0:  {value: zr^2 + zi^2, unit: 1/s^2}
inputs:
  Ve: {value: 0, unit: V}
states:
  x1: {unit: V*s}
  x2: {unit: V*s^2}
  x3: {unit: V*s^2}
  q:  {unit: V*s^3}
  qd: {unit: V*s^2}
variables:
  y1: {expr: x1, unit: V*s}
  y2: {expr: y1 - (p2 + z1)*x2, unit: V*s}
  y3: {expr: y2 + (p_u + z2)*x3, unit: V*s}
  y4: {expr: y3 + (b1 - a1)*qd + (b0 - a0)*q, unit: V*s}
outputs:
  sensor: {expr: k*y4, unit: V}
equations:
  - der(x1) = Ve - p1*x1
  - der(x2) = y1 - p2*x2
  - der(x3) = y2 + p_u*x3
  - der(q) = qd
  - der(qd) = y3 - a1*qd - a0*q
