model: DQBController1
doc: >
  The Dawson-Qu-Bridges tracking controller for one flexible joint, in its known-parameter
  form: the parameter estimates sit at their true values (phi~ = 0, K~^-1 = 0, so L1 = 0 in
  eq 47) and the robust terms v1, v2 of eq 35 compensate w1, w2 of eqs 29 and 33 exactly
  instead of bounding them (so L2 = 0 in eq 48). The digest (S1.6) found that naive
  bounding functions make the adaptive form diverge; this form keeps the paper's error
  signals r, eta1, eta2, its V (eq 46) and its Q (eq 53). Normalised by k2 = K (eq 5), so
  Kbar = 1 and the gain conditions (eq 45) read ka > 1/2, kb > 1, kc > 1/2. The
  derivatives of the fictitious controls are written out with the chain rule; dynco
  analyze checks them: a slip leaves terms in dV/dt that are not a quadratic form.
parameters:
  alpha: {value: 2, unit: 1/s, doc: filtered-error bandwidth (eq 13)}
  ka:    {value: 5, doc: gain of the fictitious control u_L (eq 17)}
  kb:    {value: 5, doc: gain of u1 (eq 34)}
  kc:    {value: 5, doc: gain of u_F (eq 34)}
  I:     {value: 1,   unit: kg*m^2}
  mgl:   {value: 5,   unit: N*m}
  b:     {value: 0.2, unit: N*m*s/rad}
  K:     {value: 100, unit: N*m/rad}
  J:     {value: 0.5, unit: kg*m^2}
  Bm:    {value: 1,   unit: N*m*s/rad}
  Mb:    {value: I/K,   doc: normalised inertia Mbar (eq 5)}
  Gb:    {value: mgl/K, doc: normalised gravity amplitude}
  Fb:    {value: b/K,   doc: normalised friction}
inputs:
  q: {}
  w: {}
  qm: {}
  wm: {}
  qd: {}
  qd_d: {}
  qd_dd: {}
  qd_ddd: {}
  qd_dddd: {}
variables:
  z:       {expr: qm - q, doc: joint deflection (eq 2)}
  zd:      {expr: wm - w}
  acc:     {expr: (K*z - mgl*sin(q) - b*w)/I, doc: "link acceleration q'' from eq 1 (Remark 4.1)"}
  jerk:    {expr: (K*zd - mgl*cos(q)*w - b*acc)/I, doc: its derivative}
  e1:      {expr: qd - q, doc: tracking error (eq 12)}
  e1d:     {expr: qd_d - w}
  e1dd:    {expr: qd_dd - acc}
  e1ddd:   {expr: qd_ddd - jerk}
  r:       {expr: alpha*e1 + e1d, doc: filtered tracking error (eq 13)}
  rd:      {expr: alpha*e1d + e1dd}
  rdd:     {expr: alpha*e1dd + e1ddd}
  Yphi:    {expr: Mb*(qd_dd + alpha*e1d) + Gb*sin(q) + Fb*w, doc: the regressor term Y phi (eq 15)}
  Yphi_d:  {expr: Mb*(qd_ddd + alpha*e1dd) + Gb*cos(q)*w + Fb*acc}
  Yphi_dd: {expr: Mb*(qd_dddd + alpha*e1ddd) + Gb*(cos(q)*acc - sin(q)*w^2) + Fb*jerk}
  uL:      {expr: ka*r + Yphi, doc: fictitious control (eq 17) with Khat^-1 = Kbar^-1 = 1}
  uL_d:    {expr: ka*rd + Yphi_d, doc: "w1 = u_L' (eq 29)"}
  uL_dd:   {expr: ka*rdd + Yphi_dd}
  eta1:    {expr: uL - z, doc: first perturbation (eq 26)}
  eta1_d:  {expr: uL_d - zd}
  u1:      {expr: kb*eta1 + uL_d, doc: "eq 34 with v1 = w1"}
  u1_d:    {expr: kb*eta1_d + uL_dd}
  eta2:    {expr: u1 - zd, doc: second perturbation (eq 30)}
  w2:      {expr: J*u1_d + Bm*wm + K*z + J*acc, doc: eq 33}
outputs:
  u: kc*eta2 + w2   # u_F of eq 34 with v2 = w2
