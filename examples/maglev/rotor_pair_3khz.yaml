model: RotorPairLoop
doc: >
  One horizontal axis of the magnetic-bearing rotor (rotor_electromagnet_pair.yaml: the
  nonlinear inverse-square pair, Table 6, gap 1.5 mm) under a compensator sampled at 3 kHz
  (the paper's rotor controller is analog; this is the digital counterpart), started
  0.3 mm off centre. Design on the linearisation A21 = 4 Km I^2/(Mr x0^3) = 2813 1/s^2,
  B2 = 4 Km I/(Mr x0^2) = 4.22 m/(s^2 A): a discrete lead of order 1,
  D R + N S = prod (z - exp(s_i Ts)) with s_i = -80 +- 80j, -200. The control current
  is limited to +-0.5 A (half the bias, so neither magnet's current changes sign).
components:
  rotor: {model: ../../models/maglev/rotor_electromagnet_pair.yaml, start: {dx: 3e-4}}
  ctrl:
    model: ../../models/maglev/discrete_compensator.yaml
    parameters: {umin: -0.5, umax: 0.5, a1: -0.88442836623420651, b0: 10898.821098678116, b1: -10631.273798591912}
connect:
  - rotor.displacement -> ctrl.y
  - ctrl.out -> rotor.dI
outputs:
  dx: {expr: rotor.dx, unit: m}
  dI: {expr: ctrl.out, unit: A}
embedded: {method: rk4, dt: 1/30000}
experiment: {stop_time: 2, output_interval: 1e-3, rtol: 1e-10, atol: 1e-13}
