model: MaglevBeamRough
doc: >
  The rough linear model of the levitated flexible beam (Sales et al. 1997, eqs 3-4),
  from the amplifier voltage to the displacement at the magnet, in deviations from the
  operating point:
  Z1/Ve = 1690 (s^2 + 76^2) / [(s + 250)(s^2 - 70^2)(s^2 + 80^2)].
  Realised as the power circuit and coil, I/Ve = kb/(s + 250), driving a rigid mode r
  (s^2 - 70^2, unstable) and a flexible mode q (s^2 + 80^2, undamped) in parallel:
  Z1 = kz (c_r/(s^2 - w_r^2) + c_f/(s^2 + w_f^2)) I, whose weights c_r + c_f = 1 and
  c_r w_f^2 - c_f w_r^2 = w_z^2 give the zeros +-76j. The split 1690 = kb kz is not in
  the paper; kb = 25 A/(V s) is the beam magnet's pole/R. With the printed +1690 a
  positive current drives z1 positive, so z1 is the displacement towards the magnet
  (the gap closing).
parameters:
  pole: {value: 250, unit: 1/s, doc: power circuit and coil}
  w_r:  {value: 70, unit: 1/s, doc: rigid mode (poles +-70)}
  w_f:  {value: 80, unit: 1/s, doc: flexible mode (poles +-80j)}
  w_z:  {value: 76, unit: 1/s, doc: zeros +-76j}
  K:    {value: 1690, unit: m/(V*s^3), doc: the printed constant}
  kb:   {value: 25, unit: A/(V*s)}
  kz:   {value: K/kb, unit: m/(A*s^2)}
  c_r:  {value: (w_r^2 + w_z^2)/(w_r^2 + w_f^2)}
  c_f:  {value: (w_f^2 - w_z^2)/(w_r^2 + w_f^2)}
inputs:
  Ve: {value: 0, unit: V}
states:
  i:  {unit: A}
  r:  {unit: m}
  vr: {unit: m/s}
  q:  {unit: m}
  vq: {unit: m/s}
outputs:
  z1: {expr: c_r*r + c_f*q, unit: m}
equations:
  - der(i) = kb*Ve - pole*i
  - der(r) = vr
  - der(vr) = w_r^2*r + kz*i
  - der(q) = vq
  - der(vq) = -w_f^2*q + kz*i
