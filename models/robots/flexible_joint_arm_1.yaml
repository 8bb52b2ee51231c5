model: FlexibleJointArm1
doc: >
  One rigid link on a flexible joint (Dawson, Qu and Bridges 1993, eqs 1-3, n = 1):
  I q'' + mgl sin(q) + b q' = K (qm - q) for the link, J qm'' + Bm qm' + K (qm - q) = u for
  the actuator. The paper gives no numbers; these are the digest's check values (S1.6)
  with a little link friction: a 1 kg m^2 link, 5 N m of gravity torque, a joint ten times
  stiffer than gravity.
parameters:
  I:   {value: 1,   unit: kg*m^2,     doc: link inertia about the joint}
  mgl: {value: 5,   unit: N*m,        doc: "gravity torque amplitude m g l"}
  b:   {value: 0.2, unit: N*m*s/rad,  doc: viscous link friction}
  K:   {value: 100, unit: N*m/rad,    doc: joint stiffness}
  J:   {value: 0.5, unit: kg*m^2,     doc: actuator (rotor) inertia}
  Bm:  {value: 1,   unit: N*m*s/rad,  doc: actuator damping}
inputs:
  u: {unit: N*m, doc: actuator torque u_F}
states:
  q:  {start: 0, unit: rad,   doc: link angle}
  w:  {start: 0, unit: rad/s, doc: link rate}
  qm: {start: 0, unit: rad,   doc: actuator angle}
  wm: {start: 0, unit: rad/s, doc: actuator rate}
outputs:
  angle: {expr: q, unit: rad}
equations:
  - der(q) = w
  - I*der(w) + mgl*sin(q) + b*w = K*(qm - q)
  - der(qm) = wm
  - J*der(wm) + Bm*wm + K*(qm - q) = u
