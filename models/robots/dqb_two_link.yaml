model: DQBTwoLink
doc: >
  The Dawson-Qu-Bridges flexible-joint controller (known-parameter form) on the two-link
  arm, tracking qd1 = 0.5 sin(t), qd2 = 0.8 sin(1.5 t), with the paper's Lyapunov function
  (eq 46) as certificate. k2 = K1 = 100 N m/rad is the larger stiffness (eq 4), so
  Kbar = diag(1, K2/K1) and L1 = k1/k2 = 1/2. Gains ka = kb = kc = 5 and alpha = 2 satisfy
  eq 45 (ka > 1/2 k2/k1 = 1, kb > 1, kc > 1/2).
parameters:
  m1:  {value: 1,    unit: kg}
  l1:  {value: 0.5,  unit: m}
  m2:  {value: 0.6,  unit: kg}
  l2:  {value: 0.4,  unit: m}
  g:   {value: 9.81, unit: m/s^2}
  b1:  {value: 0.05, unit: N*m*s/rad}
  b2:  {value: 0.05, unit: N*m*s/rad}
  K1:  {value: 100,  unit: N*m/rad}
  K2:  {value: 50,   unit: N*m/rad}
  J1:  {value: 0.1,  unit: kg*m^2}
  J2:  {value: 0.05, unit: kg*m^2}
  Bm1: {value: 0.5,  unit: N*m*s/rad}
  Bm2: {value: 0.25, unit: N*m*s/rad}
  alpha: {value: 2,  unit: 1/s}
  ka:    5
  kb:    5
  kc:    5
components:
  arm:
    model: flexible_joint_arm_2.yaml
    parameters: {m1: m1, l1: l1, m2: m2, l2: l2, g: g, b1: b1, b2: b2, K1: K1, K2: K2,
                 J1: J1, J2: J2, Bm1: Bm1, Bm2: Bm2}
  ref1: {model: sine_reference.yaml, parameters: {a: 0.5, omega: 1}}
  ref2: {model: sine_reference.yaml, parameters: {a: 0.8, omega: 1.5}}
  ctrl:
    model: dqb_controller_2.yaml
    parameters: {m1: m1, l1: l1, m2: m2, l2: l2, g: g, b1: b1, b2: b2, K1: K1, K2: K2,
                 J1: J1, J2: J2, Bm1: Bm1, Bm2: Bm2,
                 alpha: alpha, ka: ka, kb: kb, kc: kc}
connect:
  - arm.q1 -> ctrl.q1
  - arm.w1 -> ctrl.w1
  - arm.q2 -> ctrl.q2
  - arm.w2 -> ctrl.w2
  - arm.qm1 -> ctrl.qm1
  - arm.wm1 -> ctrl.wm1
  - arm.qm2 -> ctrl.qm2
  - arm.wm2 -> ctrl.wm2
  - ref1.qd -> ctrl.qd_1
  - ref1.qd_d -> ctrl.qd_d_1
  - ref1.qd_dd -> ctrl.qd_dd_1
  - ref1.qd_ddd -> ctrl.qd_ddd_1
  - ref1.qd_dddd -> ctrl.qd_dddd_1
  - ref2.qd -> ctrl.qd_2
  - ref2.qd_d -> ctrl.qd_d_2
  - ref2.qd_dd -> ctrl.qd_dd_2
  - ref2.qd_ddd -> ctrl.qd_ddd_2
  - ref2.qd_dddd -> ctrl.qd_dddd_2
  - ctrl.u1 -> arm.u1
  - ctrl.u2 -> arm.u2
outputs:
  e1: {expr: ref1.qd - arm.q1, unit: rad}
  e2: {expr: ref2.qd - arm.q2, unit: rad}
lyapunov:
  doc: >
    V of eq 46 with L1 = L2 = 0: V = 1/2 r^T Mbar(q) r + 1/2 eta1^T eta1 + 1/2 eta2^T J eta2,
    Mbar = M(q)/k2. W depends on q2 through M(q), so its minors are evaluated on the sampled
    region, one full turn of the elbow (V does not depend on q1). The e coordinates make the
    coordinates determine the states; e -> 0 follows from r -> 0 (eqs 58-60).
  coordinates:
    e_1:    ref1.qd - arm.q1
    e_2:    ref2.qd - arm.q2
    r_1:    ctrl.r_1
    r_2:    ctrl.r_2
    eta1_1: ctrl.eta1_1
    eta1_2: ctrl.eta1_2
    eta2_1: ctrl.eta2_1
    eta2_2: ctrl.eta2_2
  constants:
    k2: K1
  V: >-
    1/2*(arm.M11*r_1^2 + 2*arm.M12*r_1*r_2 + ctrl.a2*r_2^2)/k2 + 1/2*(eta1_1^2 + eta1_2^2)
    + 1/2*(J1*eta2_1^2 + J2*eta2_2^2)
  region: {arm.q2: [-3.14159, 3.14159]}
  samples: 1024
experiment: {stop_time: 10, rtol: 1e-9, atol: 1e-11, output_interval: 1e-3}
