model: RotorElectromagnetPair
doc: >
  One horizontal axis of the magnetically supported rotor (Sales et al., system B, Fig. 10):
  two opposed electromagnets with bias current I pull on the rotor of mass Mr across the
  nominal gap x0. F+ = Km (I + dI)^2 / (x0 - dx)^2 and F- = Km (I - dI)^2 / (x0 + dx)^2.
  Gap x0 = 1.5 mm (the printed "0,015 mm" is inconsistent with the printed A21 = 2.8e3; see
  the reference README). Linearised about dx = 0, dI = 0:
  A21 = 4 Km I^2 / (Mr x0^3), B2 = 4 Km I / (Mr x0^2).
parameters:
  Km: {value: 1.78e-4, unit: N*m^2/A^2, doc: "magnet constant Kr of the X and Y axes"}
  Mr: {value: 75,      unit: kg,        doc: rotor mass}
  x0: {value: 1.5,     unit: mm,        doc: nominal air gap}
  I:  {value: 1,       unit: A,         doc: bias current}
inputs:
  dI: {value: 0, unit: A, doc: "control current: added to one magnet, taken from the other"}
states:
  dx: {start: 0, unit: m,   doc: rotor displacement towards the + magnet}
  dv: {start: 0, unit: m/s, doc: its velocity}
variables:
  F_plus:  {expr: Km*(I + dI)^2/(x0 - dx)^2, unit: N}
  F_minus: {expr: Km*(I - dI)^2/(x0 + dx)^2, unit: N}
outputs:
  displacement: {expr: dx, unit: m}
equations:
  - der(dx) = dv
  - Mr*der(dv) = F_plus - F_minus
experiment: {stop_time: 0.05}
