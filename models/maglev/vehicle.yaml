model: MaglevVehicle
doc: >
  The maglev vehicle prototype (Sales et al. 1997, system C, Table 3): a rigid body of
  97.6 kg hanging from four E-magnets, one per corner, each as the beam magnet
  (beam_magnet.yaml: F = k1 (i/z)^2, power circuit and coil I/Ve = (pole/R)/(s + pole))
  with i0 = 1.71 A. Only heave z, pitch th and roll ph (the levitation) are modelled;
  gaps are positive downwards, away from the rail, with small angles:
  gap_k = z + sx_k lx th + sy_k ly ph for the corners 1 front-left (+,+), 2 front-right
  (+,-), 3 rear-right (-,-), 4 rear-left (-,+). At 1.71 A and 5 mm the four magnets
  carry only 93 % of the weight, so the nominal gap is taken slightly smaller, the gap
  at which they carry it: z0 = i0 sqrt(4 k1/(M g)) = 4.83 mm (the reference README
  allows this). Not in the paper, chosen: the magnets at lx = 0.3 m, ly = 0.25 m from
  the centre of mass, and the inertias of a uniform 70 x 60 x 43 cm box. A load Fd
  (default 0) acts downwards at (xd, yd).
parameters:
  mu0:  {value: 4*pi*1e-7, unit: H/m}
  a:    {value: 0.03, unit: m}
  c:    {value: 0.06, unit: m}
  N:    {value: 1300, doc: turns}
  k1:   {value: mu0*a*c*N^2/2, unit: N*m^2/A^2}
  M:    {value: 97.6, unit: kg}
  g:    {value: 9.81, unit: m/s^2}
  i0:   {value: 1.71, unit: A}
  z0:   {value: i0*sqrt(4*k1/(M*g)), unit: m, doc: nominal gap}
  R:    {value: 10, unit: ohm}
  pole: {value: 250, unit: 1/s}
  L:    {value: 0.7, unit: m}
  W:    {value: 0.6, unit: m}
  H:    {value: 0.43, unit: m}
  lx:   {value: 0.3, unit: m}
  ly:   {value: 0.25, unit: m}
  Iyy:  {value: M*(L^2 + H^2)/12, unit: kg*m^2, doc: pitch}
  Ixx:  {value: M*(W^2 + H^2)/12, unit: kg*m^2, doc: roll}
  xd:   {value: 0, unit: m}
  yd:   {value: 0, unit: m}
inputs:
  Ve1: {value: 0, unit: V}
  Ve2: {value: 0, unit: V}
  Ve3: {value: 0, unit: V}
  Ve4: {value: 0, unit: V}
  Fd:  {value: 0, unit: N}
states:
  z:   {start: z0, unit: m}
  vz:  {unit: m/s}
  th:  {unit: rad}
  wth: {unit: rad/s}
  ph:  {unit: rad}
  wph: {unit: rad/s}
  i1:  {start: i0, unit: A}
  i2:  {start: i0, unit: A}
  i3:  {start: i0, unit: A}
  i4:  {start: i0, unit: A}
variables:
  gap1: {expr: z + lx*th + ly*ph, unit: m}
  gap2: {expr: z + lx*th - ly*ph, unit: m}
  gap3: {expr: z - lx*th - ly*ph, unit: m}
  gap4: {expr: z - lx*th + ly*ph, unit: m}
  F1: {expr: k1*(i1/gap1)^2, unit: N}
  F2: {expr: k1*(i2/gap2)^2, unit: N}
  F3: {expr: k1*(i3/gap3)^2, unit: N}
  F4: {expr: k1*(i4/gap4)^2, unit: N}
outputs:
  z1: {expr: gap1, unit: m}
  z2: {expr: gap2, unit: m}
  z3: {expr: gap3, unit: m}
  z4: {expr: gap4, unit: m}
equations:
  - der(z) = vz
  - M*der(vz) = M*g + Fd - (F1 + F2 + F3 + F4)
  - der(th) = wth
  - Iyy*der(wth) = xd*Fd - lx*(F1 + F2 - F3 - F4)
  - der(ph) = wph
  - Ixx*der(wph) = yd*Fd - ly*(F1 - F2 - F3 + F4)
  - der(i1) = pole*(Ve1/R - i1)
  - der(i2) = pole*(Ve2/R - i2)
  - der(i3) = pole*(Ve3/R - i3)
  - der(i4) = pole*(Ve4/R - i4)
