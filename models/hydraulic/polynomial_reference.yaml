model: PolynomialReference
doc: >
  7th-order polynomial from 0 to h in T with zero velocity, acceleration and jerk at both
  ends, then held: yd = h (35 tau^4 - 84 tau^5 + 70 tau^6 - 20 tau^7), tau = min(t/T, 1);
  with h = 0.1 m and T = 1 s this is -2t^7 + 7t^6 - 8.4t^5 + 3.5t^4 m.
parameters:
  h: {value: 0.1, unit: m, doc: final position}
  T: {value: 1,   unit: s, doc: duration of the move}
variables:
  tau: {expr: "min(time/T, 1)", unit: 1, doc: "normalised time, held at 1 after the move"}
outputs:
  yd:     {expr: h*(35*tau^4 - 84*tau^5 + 70*tau^6 - 20*tau^7), unit: m}
  yd_d:   {expr: h/T*(140*tau^3 - 420*tau^4 + 420*tau^5 - 140*tau^6), unit: m/s}
  yd_dd:  {expr: h/T^2*(420*tau^2 - 1680*tau^3 + 2100*tau^4 - 840*tau^5), unit: m/s^2}
  yd_ddd: {expr: h/T^3*(840*tau - 5040*tau^2 + 8400*tau^3 - 4200*tau^4), unit: m/s^3}
