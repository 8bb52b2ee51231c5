model: GapController
doc: >
  PD on the measured gap with a first-order derivative filter, around the bias voltage
  Ve0 = R i0, limited to the supply. Design (docs/embedded.md): with c = (2 g / i0)(pole/R)
  and w0^2 = 2 g / z0 the loop with an ideal PD has the characteristic polynomial
  s^3 + pole s^2 + (c kd - w0^2) s + (c kp - pole w0^2); kp = 2470.3 V/m and
  kd = 34.142 V s/m place its roots at -150 and -50 +- 50j for the beam magnet.
parameters:
  kp:   {value: 2470.3, unit: V/m}
  kd:   {value: 34.142, unit: V*s/m}
  Tf:   {value: 1e-3, unit: s, doc: derivative filter}
  zref: {value: 5e-3, unit: m}
  Ve0:  {value: 7, unit: V, doc: "bias: R i0"}
  Vmax: {value: 55, unit: V, doc: supply}
inputs:
  gap: {unit: m}
states:
  zf: {start: zref, unit: m, doc: low-passed gap}
variables:
  Vpd: {expr: Ve0 + kp*(gap - zref) + kd*(gap - zf)/Tf, unit: V}
outputs:
  Ve: {expr: "min(max(Vpd, -Vmax), Vmax)", unit: V}
equations:
  - Tf*der(zf) = gap - zf
