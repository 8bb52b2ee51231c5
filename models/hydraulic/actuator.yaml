model: HydraulicActuator
doc: >
  Davidson (1990) benchmark: a symmetric cylinder driven by a critical-centre servovalve,
  linearised about mid-stroke (eqs. 3-4 of the cascade-control paper).
parameters:
  M:    {value: 128.7,    unit: kg,         doc: moving mass}
  B:    {value: 162.73,   unit: N*s/m,      doc: viscous friction}
  A:    {value: 1.075e-3, unit: m^2,        doc: piston area}
  V:    {value: 0.874e-3, unit: m^3,        doc: total oil volume of both chambers}
  beta: {value: 1.4e8,    unit: Pa,         doc: effective bulk modulus (see reference README)}
  Kc:   {value: 2.5e-12,  unit: m^5/(N*s),  doc: valve pressure coefficient}
  KQ:   {value: 0.76,     unit: m^2/s,      doc: valve flow gain}
inputs:
  u:  {unit: m, doc: spool position}
  FL: {value: 0, unit: N, doc: external load force}
states:
  y:  {start: 0, unit: m,   doc: piston position}
  v:  {start: 0, unit: m/s, doc: piston velocity}
  pD: {start: 0, unit: Pa,  nominal: 1e6, doc: load pressure p1 - p2}
outputs:
  pos: y
equations:
  - der(y) = v
  - M*der(v) = -B*v + A*pD - FL
  - V/(4*beta)*der(pD) = -A*v - Kc*pD + KQ*u
