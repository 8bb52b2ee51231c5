model: JointSineReference
doc: Joint-angle reference qd = a sin(omega t) and its first four derivatives.
parameters:
  a:     {value: 1, unit: rad,   doc: amplitude}
  omega: {value: 1, unit: rad/s, doc: angular frequency}
outputs:
  qd:      {expr: a*sin(omega*time),         unit: rad}
  qd_d:    {expr: a*omega*cos(omega*time),   unit: rad/s}
  qd_dd:   {expr: -a*omega^2*sin(omega*time), unit: rad/s^2}
  qd_ddd:  {expr: -a*omega^3*cos(omega*time), unit: rad/s^3}
  qd_dddd: {expr: a*omega^4*sin(omega*time),  unit: rad/s^4}
