model: DenHartogAbsorber
doc: >
  A primary mass-spring system M, K with a damped dynamic absorber (neutralizer) m_a, k_a,
  c_a tuned as Den Hartog's optimum: frequency ratio f = 1/(1 + mu) and damping ratio
  zeta = sqrt(3 mu / (8 (1 + mu)^3)) (c_a = 2 zeta m_a w_p, w_p = sqrt(K/M)). This is the
  single-degree-of-freedom case the viscoelastic-neutralizer paper (J. Braz. Soc. Mech. Sci.
  19(2) 1997, paper 5 of the digest) starts from; the paper's own plate example cannot be
  rebuilt (its modal data are not printed). With the optimum tuning the two fixed points of
  |x1 K / F| have the height sqrt(1 + 2/mu), and the peaks are close to it.
  M, K and mu are chosen (mu = 0.1, the low end of the paper's recommended 0.10-0.25).
parameters:
  M: {value: 1, unit: kg, doc: primary mass}
  K: {value: 1e4, unit: N/m, doc: primary stiffness}
  mu: {value: 0.1, doc: mass ratio m_a / M}
  ma: {value: mu*M, unit: kg, doc: absorber mass}
  wp: {value: sqrt(K/M), unit: rad/s, doc: primary natural frequency}
  ka: {value: ma*(wp/(1 + mu))^2, unit: N/m, doc: "absorber stiffness, tuned to f = 1/(1 + mu)"}
  ca: {value: 2*sqrt(3*mu/(8*(1 + mu)^3))*ma*wp, unit: N*s/m, doc: "absorber damping, Den Hartog's optimum"}
inputs:
  F: {value: 0, unit: N, doc: force on the primary mass}
states:
  x1: {start: 0, unit: m}
  v1: {start: 0, unit: m/s}
  x2: {start: 0, unit: m}
  v2: {start: 0, unit: m/s}
outputs:
  x_primary: {expr: x1, unit: m}
equations:
  - der(x1) = v1
  - der(x2) = v2
  - M*der(v1) = F - K*x1 - ka*(x1 - x2) - ca*(v1 - v2)
  - ma*der(v2) = ka*(x1 - x2) + ca*(v1 - v2)
experiment: {stop_time: 1}
