model: DQBOneLink
doc: >
  The Dawson-Qu-Bridges flexible-joint controller (known-parameter form) on one link,
  tracking qd = sin(t), with the paper's Lyapunov function (eq 46) as certificate. Gains
  ka = kb = kc = 5 and alpha = 2 satisfy eq 45 (ka > 1/2 k2/k1 = 1/2, kb > 1, kc > 1/2).
parameters:
  I:     {value: 1,   unit: kg*m^2}
  mgl:   {value: 5,   unit: N*m}
  b:     {value: 0.2, unit: N*m*s/rad}
  K:     {value: 100, unit: N*m/rad}
  J:     {value: 0.5, unit: kg*m^2}
  Bm:    {value: 1,   unit: N*m*s/rad}
  alpha: {value: 2,   unit: 1/s}
  ka:    5
  kb:    5
  kc:    5
components:
  arm:  {model: flexible_joint_arm_1.yaml, parameters: {I: I, mgl: mgl, b: b, K: K, J: J, Bm: Bm}}
  ref:  {model: sine_reference.yaml}
  ctrl:
    model: dqb_controller_1.yaml
    parameters: {alpha: alpha, ka: ka, kb: kb, kc: kc, I: I, mgl: mgl, b: b, K: K, J: J, Bm: Bm}
connect:
  - arm.q -> ctrl.q
  - arm.w -> ctrl.w
  - arm.qm -> ctrl.qm
  - arm.wm -> ctrl.wm
  - ref.qd -> ctrl.qd
  - ref.qd_d -> ctrl.qd_d
  - ref.qd_dd -> ctrl.qd_dd
  - ref.qd_ddd -> ctrl.qd_ddd
  - ref.qd_dddd -> ctrl.qd_dddd
  - ctrl.u -> arm.u
outputs:
  q:  {expr: arm.q, unit: rad}
  qd: {expr: ref.qd, unit: rad}
  e:  {expr: ref.qd - arm.q, unit: rad}
lyapunov:
  doc: >
    V of eq 46 with L1 = L2 = 0: V = 1/2 Mbar r^2 + 1/2 eta1^2 + 1/2 J eta2^2. The paper's
    V mixes units (eta2 carries the unnormalised J); dynco does not unit-check certificates.
    e1 is a coordinate so that the coordinates determine the states; it does not appear in
    V, and e1 -> 0 follows from r -> 0 through e1' = -alpha e1 + r (eqs 58-60).
  coordinates:
    e1:    ref.qd - arm.q
    r:     ctrl.r
    eta1:  ctrl.eta1
    eta2:  ctrl.eta2
  constants:
    Mbar: I/K
  V: 1/2*Mbar*r^2 + 1/2*eta1^2 + 1/2*J*eta2^2
experiment: {stop_time: 10, rtol: 1e-9, atol: 1e-11, output_interval: 1e-3}
