model: FlexibleJointArm2
doc: >
  Two rigid links on flexible joints in a vertical plane (Dawson, Qu and Bridges 1993,
  eqs 1-3, n = 2): M(q) q'' + C(q, q') q' + G(q) + b q' = K (qm - q) for the links and
  J qm'' + Bm qm' + K (qm - q) = u for the actuators, K, J, Bm, b diagonal. Angles are
  measured from the downward vertical (q = 0 hangs at rest); q2 is relative to link 1.
  The links are uniform rods (centre of mass at mid-length, inertia m l^2/12 about it), so
  M = [[a1 + 2 a3 cos(q2), a2 + a3 cos(q2)], [a2 + a3 cos(q2), a2]] with
  a1 = m1 l1^2/3 + m2 (l1^2 + l2^2/3), a2 = m2 l2^2/3, a3 = m2 l1 l2/2; C is the Christoffel
  form, for which M' - 2 C is skew symmetric (eq 10). The numbers are a small laboratory
  arm: a 1 kg, 0.5 m upper arm and a 0.6 kg, 0.4 m forearm (a1 = 0.2653, a2 = 0.032,
  a3 = 0.06 kg m^2); harmonic-drive-like joints whose stiffness keeps the gravity
  deflection near 0.05 rad (K1 = 100, K2 = 50 N m/rad, the shoulder stiffer); rotor inertias
  reflected through the gear (J1 = 0.1, J2 = 0.05 kg m^2).
parameters:
  m1:  {value: 1,    unit: kg,        doc: mass of link 1}
  l1:  {value: 0.5,  unit: m,         doc: length of link 1}
  m2:  {value: 0.6,  unit: kg,        doc: mass of link 2}
  l2:  {value: 0.4,  unit: m,         doc: length of link 2}
  g:   {value: 9.81, unit: m/s^2}
  b1:  {value: 0.05, unit: N*m*s/rad, doc: viscous friction of joint 1 (link side)}
  b2:  {value: 0.05, unit: N*m*s/rad, doc: viscous friction of joint 2 (link side)}
  K1:  {value: 100,  unit: N*m/rad,   doc: stiffness of joint 1}
  K2:  {value: 50,   unit: N*m/rad,   doc: stiffness of joint 2}
  J1:  {value: 0.1,  unit: kg*m^2,    doc: actuator 1 inertia (reflected)}
  J2:  {value: 0.05, unit: kg*m^2,    doc: actuator 2 inertia (reflected)}
  Bm1: {value: 0.5,  unit: N*m*s/rad, doc: actuator 1 damping}
  Bm2: {value: 0.25, unit: N*m*s/rad, doc: actuator 2 damping}
  a1:  {value: "m1*l1^2/3 + m2*(l1^2 + l2^2/3)", unit: kg*m^2}
  a2:  {value: "m2*l2^2/3", unit: kg*m^2}
  a3:  {value: "m2*l1*l2/2", unit: kg*m^2}
  g1:  {value: "(m1/2 + m2)*l1*g", unit: N*m, doc: gravity torque amplitude of link 1's angle}
  g2:  {value: "m2*l2*g/2", unit: N*m, doc: gravity torque amplitude of the forearm's angle}
inputs:
  u1: {unit: N*m, doc: actuator 1 torque}
  u2: {unit: N*m, doc: actuator 2 torque}
states:
  q1:  {start: 0, unit: rad,   doc: shoulder angle}
  w1:  {start: 0, unit: rad/s}
  q2:  {start: 0, unit: rad,   doc: elbow angle (relative)}
  w2:  {start: 0, unit: rad/s}
  qm1: {start: 0, unit: rad,   doc: actuator 1 angle}
  wm1: {start: 0, unit: rad/s}
  qm2: {start: 0, unit: rad,   doc: actuator 2 angle}
  wm2: {start: 0, unit: rad/s}
variables:
  M11: {expr: a1 + 2*a3*cos(q2), unit: kg*m^2}
  M12: {expr: a2 + a3*cos(q2), unit: kg*m^2}
  S:   {expr: a3*sin(q2), unit: kg*m^2, doc: "C = [[-S w2, -S (w1 + w2)], [S w1, 0]]"}
outputs:
  angle1: {expr: q1, unit: rad}
  angle2: {expr: q2, unit: rad}
equations:
  - der(q1) = w1
  - der(q2) = w2
  - M11*der(w1) + M12*der(w2) - S*(2*w1*w2 + w2^2) + g1*sin(q1) + g2*sin(q1 + q2) + b1*w1 = K1*(qm1 - q1)
  - M12*der(w1) + a2*der(w2) + S*w1^2 + g2*sin(q1 + q2) + b2*w2 = K2*(qm2 - q2)
  - der(qm1) = wm1
  - der(qm2) = wm2
  - J1*der(wm1) + Bm1*wm1 + K1*(qm1 - q1) = u1
  - J2*der(wm2) + Bm2*wm2 + K2*(qm2 - q2) = u2
