model: DQBController2
doc: >
  The Dawson-Qu-Bridges tracking controller for a two-link flexible-joint arm
  (flexible_joint_arm_2.yaml) in its known-parameter form, as dqb_controller_1.yaml: the
  estimates sit at their true values (L1 = 0 in eq 47) and the robust terms v1, v2 of
  eq 35 compensate w1, w2 of eqs 29 and 33 exactly (L2 = 0 in eq 48). Written per joint
  (suffix _1, _2) since the expression language has no vectors. With Khat^-1 Y phihat =
  Kbar^-1 Y phi, the normalisation by k2 cancels from the control law (u_L = ka r +
  K^-1 Y phi); it stays in the certificate (Mbar = M/k2, Kbar = K/k2).
  The derivatives u_L' and u_L'' need q''' (jerk), which follows from M q''' = tau' - M' q''
  (tau: the link torques K z - C q' - G - b q'). Every derivative is written out by the
  product rule from the quantities before it (X, X_d, X_dd for each factor X), using
  cos(q2)' = -sin(q2) q2' and sin(q2)' = cos(q2) q2'; tests/test_analysis_two_link.py
  checks each against sympy's derivative along the closed loop.
parameters:
  alpha: {value: 2, unit: 1/s, doc: filtered-error bandwidth (eq 13)}
  ka:    {value: 5, doc: gain of the fictitious control u_L (eq 17)}
  kb:    {value: 5, doc: gain of u1 (eq 34)}
  kc:    {value: 5, doc: gain of u_F (eq 34)}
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
  a1:  {value: "m1*l1^2/3 + m2*(l1^2 + l2^2/3)", unit: kg*m^2}
  a2:  {value: "m2*l2^2/3", unit: kg*m^2}
  a3:  {value: "m2*l1*l2/2", unit: kg*m^2}
  g1:  {value: "(m1/2 + m2)*l1*g", unit: N*m}
  g2:  {value: "m2*l2*g/2", unit: N*m}
inputs:
  q1: {}
  w1: {}
  q2: {}
  w2: {}
  qm1: {}
  wm1: {}
  qm2: {}
  wm2: {}
  qd_1: {}
  qd_d_1: {}
  qd_dd_1: {}
  qd_ddd_1: {}
  qd_dddd_1: {}
  qd_2: {}
  qd_d_2: {}
  qd_dd_2: {}
  qd_ddd_2: {}
  qd_dddd_2: {}
variables:
  # configuration-dependent inertia: M11 = a1 + 2 Cm, M12 = a2 + Cm, M22 = a2
  Cm:      {expr: a3*cos(q2)}
  S:       {expr: a3*sin(q2), doc: "Coriolis amplitude: C = [[-S w2, -S w12], [S w1, 0]]"}
  w12:     {expr: w1 + w2}
  M11:     {expr: a1 + 2*Cm}
  M12:     {expr: a2 + Cm}
  detM:    {expr: M11*a2 - M12^2}
  z_1:     {expr: qm1 - q1, doc: joint deflection (eq 2)}
  z_2:     {expr: qm2 - q2}
  zd_1:    {expr: wm1 - w1}
  zd_2:    {expr: wm2 - w2}
  G_1:     {expr: g1*sin(q1) + g2*sin(q1 + q2)}
  G_2:     {expr: g2*sin(q1 + q2)}
  tau_1:   {expr: K1*z_1 + S*(2*w1*w2 + w2^2) - G_1 - b1*w1, doc: "M q'' = tau (eq 1)"}
  tau_2:   {expr: K2*z_2 - S*w1^2 - G_2 - b2*w2}
  acc_1:   {expr: (a2*tau_1 - M12*tau_2)/detM, doc: "q'' (Remark 4.1)"}
  acc_2:   {expr: (M11*tau_2 - M12*tau_1)/detM}
  acc12:   {expr: acc_1 + acc_2}
  Cm_d:    {expr: -S*w2}
  S_d:     {expr: Cm*w2}
  Cm_dd:   {expr: -(S_d*w2 + S*acc_2)}
  S_dd:    {expr: Cm_d*w2 + Cm*acc_2}
  G_d_1:   {expr: g1*cos(q1)*w1 + g2*cos(q1 + q2)*w12}
  G_d_2:   {expr: g2*cos(q1 + q2)*w12}
  G_dd_1:  {expr: g1*(cos(q1)*acc_1 - sin(q1)*w1^2) + G_dd_2}
  G_dd_2:  {expr: g2*(cos(q1 + q2)*acc12 - sin(q1 + q2)*w12^2)}
  tau_d_1: {expr: K1*zd_1 + S_d*(2*w1*w2 + w2^2) + 2*S*(acc_1*w2 + w12*acc_2) - G_d_1 - b1*acc_1}
  tau_d_2: {expr: K2*zd_2 - S_d*w1^2 - 2*S*w1*acc_1 - G_d_2 - b2*acc_2}
  jr_1:    {expr: tau_d_1 - Cm_d*(2*acc_1 + acc_2), doc: "M q''' = tau' - M' q''"}
  jr_2:    {expr: tau_d_2 - Cm_d*acc_1}
  jerk_1:  {expr: (a2*jr_1 - M12*jr_2)/detM}
  jerk_2:  {expr: (M11*jr_2 - M12*jr_1)/detM}
  jerk12:  {expr: jerk_1 + jerk_2}
  e_1:     {expr: qd_1 - q1, doc: tracking error e1 (eq 12)}
  e_2:     {expr: qd_2 - q2}
  ed_1:    {expr: qd_d_1 - w1}
  ed_2:    {expr: qd_d_2 - w2}
  edd_1:   {expr: qd_dd_1 - acc_1}
  edd_2:   {expr: qd_dd_2 - acc_2}
  eddd_1:  {expr: qd_ddd_1 - jerk_1}
  eddd_2:  {expr: qd_ddd_2 - jerk_2}
  r_1:     {expr: alpha*e_1 + ed_1, doc: filtered tracking error (eq 13)}
  r_2:     {expr: alpha*e_2 + ed_2}
  rd_1:    {expr: alpha*ed_1 + edd_1}
  rd_2:    {expr: alpha*ed_2 + edd_2}
  rdd_1:   {expr: alpha*edd_1 + eddd_1}
  rdd_2:   {expr: alpha*edd_2 + eddd_2}
  # Y phi = M v' + C(q, q') v + G + b q' with v = qd' + alpha e1 (eq 15)
  v_1:     {expr: qd_d_1 + alpha*e_1}
  v_2:     {expr: qd_d_2 + alpha*e_2}
  vd_1:    {expr: qd_dd_1 + alpha*ed_1}
  vd_2:    {expr: qd_dd_2 + alpha*ed_2}
  vdd_1:   {expr: qd_ddd_1 + alpha*edd_1}
  vdd_2:   {expr: qd_ddd_2 + alpha*edd_2}
  vddd_1:  {expr: qd_dddd_1 + alpha*eddd_1}
  vddd_2:  {expr: qd_dddd_2 + alpha*eddd_2}
  P_1:     {expr: w2*v_1 + w12*v_2, doc: "C v = [-S P_1, S P_2]"}
  P_2:     {expr: w1*v_1}
  P_d_1:   {expr: acc_2*v_1 + w2*vd_1 + acc12*v_2 + w12*vd_2}
  P_d_2:   {expr: acc_1*v_1 + w1*vd_1}
  P_dd_1:  {expr: jerk_2*v_1 + 2*acc_2*vd_1 + w2*vdd_1 + jerk12*v_2 + 2*acc12*vd_2 + w12*vdd_2}
  P_dd_2:  {expr: jerk_1*v_1 + 2*acc_1*vd_1 + w1*vdd_1}
  Yphi_1:  {expr: M11*vd_1 + M12*vd_2 - S*P_1 + G_1 + b1*w1}
  Yphi_2:  {expr: M12*vd_1 + a2*vd_2 + S*P_2 + G_2 + b2*w2}
  Yphi_d_1:  {expr: 2*Cm_d*vd_1 + M11*vdd_1 + Cm_d*vd_2 + M12*vdd_2 - S_d*P_1 - S*P_d_1 + G_d_1 + b1*acc_1}
  Yphi_d_2:  {expr: Cm_d*vd_1 + M12*vdd_1 + a2*vdd_2 + S_d*P_2 + S*P_d_2 + G_d_2 + b2*acc_2}
  Yphi_dd_1:
    expr: >-
      2*Cm_dd*vd_1 + 4*Cm_d*vdd_1 + M11*vddd_1 + Cm_dd*vd_2 + 2*Cm_d*vdd_2 + M12*vddd_2
      - S_dd*P_1 - 2*S_d*P_d_1 - S*P_dd_1 + G_dd_1 + b1*jerk_1
  Yphi_dd_2:
    expr: >-
      Cm_dd*vd_1 + 2*Cm_d*vdd_1 + M12*vddd_1 + a2*vddd_2
      + S_dd*P_2 + 2*S_d*P_d_2 + S*P_dd_2 + G_dd_2 + b2*jerk_2
  uL_1:    {expr: ka*r_1 + Yphi_1/K1, doc: "fictitious control (eq 17), Khat^-1 Y phihat = K^-1 Y phi"}
  uL_2:    {expr: ka*r_2 + Yphi_2/K2}
  uLd_1:   {expr: ka*rd_1 + Yphi_d_1/K1, doc: "w1 = u_L' (eq 29)"}
  uLd_2:   {expr: ka*rd_2 + Yphi_d_2/K2}
  uLdd_1:  {expr: ka*rdd_1 + Yphi_dd_1/K1}
  uLdd_2:  {expr: ka*rdd_2 + Yphi_dd_2/K2}
  eta1_1:  {expr: uL_1 - z_1, doc: first perturbation (eq 26)}
  eta1_2:  {expr: uL_2 - z_2}
  eta1d_1: {expr: uLd_1 - zd_1}
  eta1d_2: {expr: uLd_2 - zd_2}
  u1_1:    {expr: kb*eta1_1 + uLd_1, doc: "eq 34 with v1 = w1"}
  u1_2:    {expr: kb*eta1_2 + uLd_2}
  u1d_1:   {expr: kb*eta1d_1 + uLdd_1}
  u1d_2:   {expr: kb*eta1d_2 + uLdd_2}
  eta2_1:  {expr: u1_1 - zd_1, doc: second perturbation (eq 30)}
  eta2_2:  {expr: u1_2 - zd_2}
  w2_1:    {expr: J1*u1d_1 + Bm1*wm1 + K1*z_1 + J1*acc_1, doc: eq 33}
  w2_2:    {expr: J2*u1d_2 + Bm2*wm2 + K2*z_2 + J2*acc_2}
outputs:
  u1: kc*eta2_1 + w2_1   # u_F of eq 34 with v2 = w2
  u2: kc*eta2_2 + w2_2
