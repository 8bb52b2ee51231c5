model: SineReference
doc: Sinusoidal reference yd = a sin(w t), with a = 0.1 m and w = 0.5 pi rad/s (period 4 s).
parameters:
  a: {value: 0.1,      unit: m,     doc: amplitude}
  w: {value: 0.5*pi,   unit: rad/s, doc: angular frequency}
outputs:
  yd:     {expr: a*sin(w*time),      unit: m}
  yd_d:   {expr: a*w*cos(w*time),    unit: m/s}
  yd_dd:  {expr: -a*w^2*sin(w*time), unit: m/s^2}
  yd_ddd: {expr: -a*w^3*cos(w*time), unit: m/s^3}
