model: MaglevMagnet
doc: >
  One E-core electromagnet holding a steel mass below it (the rigid mode of the levitated
  beam of Sales et al. 1997, Table 2): attraction k1 (i/z)^2 with k1 = mu0 a c N^2 / 2,
  gravity pulling the gap open, and the power circuit plus coil as a first-order lag with
  its pole at 250 1/s, I/Ve = (pole/R)/(s + pole). The mass is the load that the design
  point (i0, z0) holds, k1 (i0/z0)^2 / g = 3.82 kg for the beam's i0 = 0.7 A; override i0
  with 1.71 A for one corner magnet of the vehicle. Open loop the gap is unstable with
  the pole sqrt(2 g / z0) = 62.6 1/s.
parameters:
  mu0:  {value: 4*pi*1e-7, unit: H/m}
  a:    {value: 0.03, unit: m}
  c:    {value: 0.06, unit: m}
  N:    {value: 1300, doc: turns}
  k1:   {value: mu0*a*c*N^2/2, unit: N*m^2/A^2}
  z0:   {value: 5e-3, unit: m, doc: nominal gap}
  i0:   {value: 0.7, unit: A, doc: current at the nominal gap}
  g:    {value: 9.81, unit: m/s^2}
  m:    {value: k1*(i0/z0)^2/g, unit: kg, doc: levitated mass}
  R:    {value: 10, unit: ohm, doc: "coil and amplifier: static gain i = Ve/R"}
  pole: {value: 250, unit: 1/s, doc: power circuit and coil}
inputs:
  Ve: {unit: V}
states:
  z: {start: z0, unit: m, doc: "gap: positive downwards, away from the magnet"}
  v: {start: 0, unit: m/s}
  i: {start: i0, unit: A}
outputs:
  gap: {expr: z, unit: m}
  current: {expr: i, unit: A}
equations:
  - der(z) = v
  - m*der(v) = m*g - k1*(i/z)^2
  - der(i) = pole*(Ve/R - i)
