model: CascadeController
doc: >
  Cascade controller of the hydraulic positioning paper. Mechanical loop (Slotine-Li):
  g_d = M yr'' + B yr' - K_D s with s = y~' + lam y~; hydraulic loop
  u = u^ - K_P (pD - pDd) with the feed-forward u^ of eq. 23 and pDd' of eq. 25, where the
  acceleration is eliminated with the nominal model. The nominal parameters (suffix n)
  default to the benchmark values.
parameters:
  KD:    {value: 5000,     unit: N*s/m,     doc: mechanical-loop gain K_D}
  lam:   {value: 200,      unit: 1/s,       doc: sliding-surface bandwidth lambda}
  KP:    {value: 1e-9,     unit: m/Pa,      doc: pressure-loop gain K_P}
  Mn:    {value: 128.7,    unit: kg}
  Bn:    {value: 162.73,   unit: N*s/m}
  An:    {value: 1.075e-3, unit: m^2}
  Vn:    {value: 0.874e-3, unit: m^3}
  betan: {value: 1.4e8,    unit: Pa}
  Kcn:   {value: 2.5e-12,  unit: m^5/(N*s)}
  KQn:   {value: 0.76,     unit: m^2/s}
  Ln:    {value: Vn/(4*betan*KQn), unit: m*s/Pa, doc: nominal L = v/(4 beta K_Q)}
inputs:
  y:      {unit: m,      doc: position}
  v:      {unit: m/s,    doc: velocity}
  pD:     {unit: Pa,     doc: load pressure}
  yd:     {unit: m,      doc: desired position}
  yd_d:   {unit: m/s,    doc: its first derivative}
  yd_dd:  {unit: m/s^2,  doc: second derivative}
  yd_ddd: {unit: m/s^3,  doc: third derivative}
variables:
  e:      {expr: y - yd,                    unit: m,      doc: "tracking error y~"}
  s:      {expr: v - yd_d + lam*e,          unit: m/s,    doc: sliding variable}
  yr_d:   {expr: yd_d - lam*e,              unit: m/s,    doc: reference velocity}
  yr_dd:  {expr: yd_dd - lam*(v - yd_d),    unit: m/s^2,  doc: reference acceleration}
  pDd:    {expr: (Mn*yr_dd + Bn*yr_d - KD*s)/An, unit: Pa, doc: desired load pressure (eq. 24)}
  pDd_d:
    unit: Pa/s
    doc: its derivative with the acceleration from the nominal model (eq. 25)
    expr: >-
      (KD*(Bn/Mn - lam)*v - An*(KD/Mn + lam)*pD + Mn*yd_ddd
      + (Bn + KD + lam*Mn)*yd_dd + lam*(Bn + KD)*yd_d)/An
  u_hat:  {expr: Ln*pDd_d + (An*v + Kcn*pD)/KQn, unit: m, doc: nominal control (eq. 23)}
outputs:
  u: {expr: u_hat - KP*(pD - pDd), unit: m}
