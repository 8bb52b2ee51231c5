model: FlexibleWingStructure
doc: >
  The structure of the very flexible HALE wing of the flutter paper (J. Braz. Soc. Mech.
  Sci. 19(2) 1997, paper 4 of the digest) as a modal model, without its aerodynamics (an
  unsteady vortex-lattice code, not a formula): a uniform cantilever of semi-span
  L = 10 m (aspect ratio 20, chord 1 m) with the printed m = 10 kg/m, J0 = 15 kg m,
  EI = 3.686e5 N m^2, GJ = 2.493e5 N m^2. Galerkin expansion on the cantilever's free-
  vibration modes (as the paper's eq. 6): five bending modes phi_n (roots beta_n L of
  cos cosh = -1, normalised so that the integral of phi_n^2 over the span is L, hence
  phi_n(L) = 2 (-1)^(n+1)) and three torsion modes sin((2n - 1) pi y / (2 L)). The
  bending and torsion equations are uncoupled (the paper: no structural bend-twist
  coupling). A force F and a torque T at the tip drive them; the outputs are the tip
  deflection and twist. Modal damping ratio zeta = 0.005 is chosen (the paper gives none).
  The paper prints w_b1..w_b3 = 6.75, 42.30, 118.45 rad/s, "w_b4" = 383.75 (the digest:
  the 5th mode; the 4th is 232.1) and w_t1..w_t3 = 20.26, 60.79, 101.25 rad/s.
parameters:
  L: {value: 10, unit: m, doc: semi-span}
  m: {value: 10, unit: kg/m, doc: mass per span}
  J0: {value: 15, unit: kg*m, doc: "mass polar moment per span (printed 'Kg/m')"}
  EI: {value: 3.686e5, unit: N*m^2}
  GJ: {value: 2.493e5, unit: N*m^2}
  zeta: {value: 0.005, doc: modal damping ratio (chosen)}
  wb1: {value: 1.8751040687^2*sqrt(EI/(m*L^4)), unit: rad/s}
  wb2: {value: 4.6940911330^2*sqrt(EI/(m*L^4)), unit: rad/s}
  wb3: {value: 7.8547574382^2*sqrt(EI/(m*L^4)), unit: rad/s}
  wb4: {value: 10.9955407349^2*sqrt(EI/(m*L^4)), unit: rad/s}
  wb5: {value: 14.1371683910^2*sqrt(EI/(m*L^4)), unit: rad/s}
  wt1: {value: pi/(2*L)*sqrt(GJ/J0), unit: rad/s}
  wt2: {value: 3*pi/(2*L)*sqrt(GJ/J0), unit: rad/s}
  wt3: {value: 5*pi/(2*L)*sqrt(GJ/J0), unit: rad/s}
inputs:
  F: {value: 0, unit: N, doc: force at the tip}
  T: {value: 0, unit: N*m, doc: torque at the tip}
states:
  b1: {unit: m}
  b2: {unit: m}
  b3: {unit: m}
  b4: {unit: m}
  b5: {unit: m}
  db1: {unit: m/s}
  db2: {unit: m/s}
  db3: {unit: m/s}
  db4: {unit: m/s}
  db5: {unit: m/s}
  c1: {unit: rad}
  c2: {unit: rad}
  c3: {unit: rad}
  dc1: {unit: rad/s}
  dc2: {unit: rad/s}
  dc3: {unit: rad/s}
outputs:
  v_tip: {expr: 2*(b1 - b2 + b3 - b4 + b5), unit: m}
  theta_tip: {expr: c1 - c2 + c3, unit: rad}
equations:
  - der(b1) = db1
  - der(b2) = db2
  - der(b3) = db3
  - der(b4) = db4
  - der(b5) = db5
  - der(c1) = dc1
  - der(c2) = dc2
  - der(c3) = dc3
  - m*L*der(db1) = 2*F - m*L*(2*zeta*wb1*db1 + wb1^2*b1)
  - m*L*der(db2) = -2*F - m*L*(2*zeta*wb2*db2 + wb2^2*b2)
  - m*L*der(db3) = 2*F - m*L*(2*zeta*wb3*db3 + wb3^2*b3)
  - m*L*der(db4) = -2*F - m*L*(2*zeta*wb4*db4 + wb4^2*b4)
  - m*L*der(db5) = 2*F - m*L*(2*zeta*wb5*db5 + wb5^2*b5)
  - J0*L/2*der(dc1) = T - J0*L/2*(2*zeta*wt1*dc1 + wt1^2*c1)
  - J0*L/2*der(dc2) = -T - J0*L/2*(2*zeta*wt2*dc2 + wt2^2*c2)
  - J0*L/2*der(dc3) = T - J0*L/2*(2*zeta*wt3*dc3 + wt3^2*c3)
experiment: {stop_time: 10}
