model: SoizeLeFurFiveDof
doc: >
  The 5-DOF weakly nonlinear system of Soize & Le Fur (J. Braz. Soc. Mech. Sci. 19(2)
  1997, section 2.2 of the digest): [M] X'' + [C] X' + [K] X + r(X) = F with
  [M] = S^-T Mt S^-1, [C] = S^-T Ct S^-1, [K] = S^-T Kt S^-1 built from the printed
  modal data: generalised masses Mt = I, Kt = Omega^2 with Omega = 2 pi diag(18.0, 20.0,
  20.4, 22.0, 23.0) Hz, Ct = diag(4.5, 5.0, 5.13, 5.5, 5.8) (units not printed: kg/s
  taken), and the printed transformation matrix S (columns: the mode shapes; the sign
  of S42 is not visible in the OCR, + taken as in the digest). Cubic stiffness
  r_j = eps [K]_jj X_j^3 with eps = 1875 as printed. Multiplying by S^T gives the modal
  form Q'' + Ct Q' + Kt Q + S^T r(X) = S^T F with X = S Q, so the model solves X = S Q
  and X' = S Q' for the modal coordinates (dynco's linear solve) and needs no inverse of
  S; only r needs [K]_jj = sum_k Kt_k (S^-1)_kj^2, given below as computed from the
  printed data (tests/physics/test_modal_soize.py recomputes them). The forces F1..F5 are
  inputs, held at 0 by default; examples/modal/soize_random.yaml drives them with the
  paper's narrow-band random excitation (14-28 Hz; intensity and shape chosen there).
parameters:
  f1: {value: 18.0, unit: Hz, doc: natural frequency of mode 1}
  f2: {value: 20.0, unit: Hz, doc: natural frequency of mode 2}
  f3: {value: 20.4, unit: Hz, doc: natural frequency of mode 3}
  f4: {value: 22.0, unit: Hz, doc: natural frequency of mode 4}
  f5: {value: 23.0, unit: Hz, doc: natural frequency of mode 5}
  c1: {value: 4.5, unit: kg/s, doc: modal damping of mode 1}
  c2: {value: 5.0, unit: kg/s, doc: modal damping of mode 2}
  c3: {value: 5.13, unit: kg/s, doc: modal damping of mode 3}
  c4: {value: 5.5, unit: kg/s, doc: modal damping of mode 4}
  c5: {value: 5.8, unit: kg/s, doc: modal damping of mode 5}
  mg: {value: 1, unit: kg, doc: generalised mass of every mode}
  eps: {value: 1875, unit: 1/m^2, doc: cubic stiffness factor}
  K11: {value: 150289.83093928, unit: N/m, doc: "[K]_11, the diagonal of S^-T Kt S^-1"}
  K22: {value: 28864.67606898, unit: N/m, doc: "[K]_22, the diagonal of S^-T Kt S^-1"}
  K33: {value: 68723.84572434, unit: N/m, doc: "[K]_33, the diagonal of S^-T Kt S^-1"}
  K44: {value: 20319.87436131, unit: N/m, doc: "[K]_44, the diagonal of S^-T Kt S^-1"}
  K55: {value: 24747.63821155, unit: N/m, doc: "[K]_55, the diagonal of S^-T Kt S^-1"}
  x1_start: {value: 0, unit: m}
  x2_start: {value: 0, unit: m}
  x3_start: {value: 0, unit: m}
  x4_start: {value: 0, unit: m}
  x5_start: {value: 0, unit: m}
inputs:
  F1: {value: 0, unit: N, doc: force on DOF 1}
  F2: {value: 0, unit: N, doc: force on DOF 2}
  F3: {value: 0, unit: N, doc: force on DOF 3}
  F4: {value: 0, unit: N, doc: force on DOF 4}
  F5: {value: 0, unit: N, doc: force on DOF 5}
states:
  x1: {start: x1_start, unit: m, nominal: 1e-3}
  x2: {start: x2_start, unit: m, nominal: 1e-3}
  x3: {start: x3_start, unit: m, nominal: 1e-3}
  x4: {start: x4_start, unit: m, nominal: 1e-3}
  x5: {start: x5_start, unit: m, nominal: 1e-3}
  v1: {unit: m/s, nominal: 0.1}
  v2: {unit: m/s, nominal: 0.1}
  v3: {unit: m/s, nominal: 0.1}
  v4: {unit: m/s, nominal: 0.1}
  v5: {unit: m/s, nominal: 0.1}
variables:
  q1: {unit: m, doc: modal coordinate 1}
  q2: {unit: m, doc: modal coordinate 2}
  q3: {unit: m, doc: modal coordinate 3}
  q4: {unit: m, doc: modal coordinate 4}
  q5: {unit: m, doc: modal coordinate 5}
  p1: {unit: m/s}
  p2: {unit: m/s}
  p3: {unit: m/s}
  p4: {unit: m/s}
  p5: {unit: m/s}
  r1: {expr: eps*K11*x1^3, unit: N}
  r2: {expr: eps*K22*x2^3, unit: N}
  r3: {expr: eps*K33*x3^3, unit: N}
  r4: {expr: eps*K44*x4^3, unit: N}
  r5: {expr: eps*K55*x5^3, unit: N}
  a1: {expr: -(2*pi*f1)^2*q1 - c1/mg*p1 + (0.208513*(F1 - r1) + 0.208513*(F2 - r2) + 0.625543*(F3 - r3) + 0.625543*(F4 - r4) + 0.361158*(F5 - r5))/mg, unit: m/s^2}
  a2: {expr: -(2*pi*f2)^2*q2 - c2/mg*p2 + (0.333334*(F1 - r1) + (-0.333334)*(F2 - r2) + 0.577350*(F3 - r3) + 0.577350*(F4 - r4) + (-0.333334)*(F5 - r5))/mg, unit: m/s^2}
  a3: {expr: -(2*pi*f3)^2*q3 - c3/mg*p3 + (0.301512*(F1 - r1) + 0.301512*(F2 - r2) + 0.522233*(F3 - r3) + (-0.522233)*(F4 - r4) + (-0.522233)*(F5 - r5))/mg, unit: m/s^2}
  a4: {expr: -(2*pi*f4)^2*q4 - c4/mg*p4 + (0.447214*(F1 - r1) + (-0.447214)*(F2 - r2) + 0.447214*(F3 - r3) + (-0.447214)*(F4 - r4) + 0.447214*(F5 - r5))/mg, unit: m/s^2}
  a5: {expr: -(2*pi*f5)^2*q5 - c5/mg*p5 + (0.447214*(F1 - r1) + 0.447214*(F2 - r2) + 0.774597*(F5 - r5))/mg, unit: m/s^2}
outputs:
  Q1: {expr: q1, unit: m}
  Q2: {expr: q2, unit: m}
  Q3: {expr: q3, unit: m}
  Q4: {expr: q4, unit: m}
  Q5: {expr: q5, unit: m}
equations:
  - x1 = 0.208513*q1 + 0.333334*q2 + 0.301512*q3 + 0.447214*q4 + 0.447214*q5
  - x2 = 0.208513*q1 + (-0.333334)*q2 + 0.301512*q3 + (-0.447214)*q4 + 0.447214*q5
  - x3 = 0.625543*q1 + 0.577350*q2 + 0.522233*q3 + 0.447214*q4
  - x4 = 0.625543*q1 + 0.577350*q2 + (-0.522233)*q3 + (-0.447214)*q4
  - x5 = 0.361158*q1 + (-0.333334)*q2 + (-0.522233)*q3 + 0.447214*q4 + 0.774597*q5
  - v1 = 0.208513*p1 + 0.333334*p2 + 0.301512*p3 + 0.447214*p4 + 0.447214*p5
  - v2 = 0.208513*p1 + (-0.333334)*p2 + 0.301512*p3 + (-0.447214)*p4 + 0.447214*p5
  - v3 = 0.625543*p1 + 0.577350*p2 + 0.522233*p3 + 0.447214*p4
  - v4 = 0.625543*p1 + 0.577350*p2 + (-0.522233)*p3 + (-0.447214)*p4
  - v5 = 0.361158*p1 + (-0.333334)*p2 + (-0.522233)*p3 + 0.447214*p4 + 0.774597*p5
  - der(x1) = v1
  - der(x2) = v2
  - der(x3) = v3
  - der(x4) = v4
  - der(x5) = v5
  - der(v1) = 0.208513*a1 + 0.333334*a2 + 0.301512*a3 + 0.447214*a4 + 0.447214*a5
  - der(v2) = 0.208513*a1 + (-0.333334)*a2 + 0.301512*a3 + (-0.447214)*a4 + 0.447214*a5
  - der(v3) = 0.625543*a1 + 0.577350*a2 + 0.522233*a3 + 0.447214*a4
  - der(v4) = 0.625543*a1 + 0.577350*a2 + (-0.522233)*a3 + (-0.447214)*a4
  - der(v5) = 0.361158*a1 + (-0.333334)*a2 + (-0.522233)*a3 + 0.447214*a4 + 0.774597*a5
experiment: {stop_time: 2, rtol: 1e-10, atol: 1e-12, output_interval: 1e-4}
