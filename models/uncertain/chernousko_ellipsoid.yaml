model: ChernouskoEllipsoid
doc: >
  Chernousko (1997), "Bounds on reachable sets of dynamical systems with uncertain
  matrices", section 8 of digest part 2: the ellipsoid E(a, Q) = {x : (x - a)^T Q^-1
  (x - a) <= 1} that contains every trajectory of the parametrically perturbed oscillator
  x1' = x2, x2' = -x1 + c(t) x1, |c(t)| <= b, started in the circle of radius eps
  (eqs 40-45). The centre a follows a' = C0 a (eq 30); the shape matrix Q, a symmetric
  matrix state, the nonlinear matrix ODE (38) Q' = C0 Q + Q C0^T + q Q + G/q with
  q = (tr(Q^-1 G)/n)^(1/2), n = 2, and, with the one uncertain element b_21 = b,
  G = diag(0, gamma2^2), gamma2 = b (|a1| + Q11^(1/2)) (eqs 20, 25, 26). The paper prints
  no numbers (Fig. 1 plots Q_ij(t) for b = 0.8 on t = 0..1.2); C0's first row is partly
  unreadable in the OCR and read as [0 1] (the readable first line of eq 43 confirms it).
parameters:
  b:   {value: 0.8, doc: bound of the uncertain stiffness perturbation c(t)}
  eps: {value: 1, doc: radius of the initial circle}
  C0:  {shape: [2, 2], value: [[0, 1], [-1, 0]], doc: the known part of the system matrix}
states:
  a: {shape: [2], start: [0, 0], doc: centre of the ellipsoid}
  Q: {shape: [2, 2], symmetric: true, start: "eps^2*identity(2)", doc: shape matrix}
variables:
  gamma2: {expr: "b*(noevent(abs(a_1)) + sqrt(Q_1_1))", doc: half-width of the box of x2's uncertain increment}
  G: {shape: [2, 2], expr: "diag(0, gamma2^2)"}
  q: {expr: "sqrt(trace(inverse(Q)*G)/2)"}
equations:
  - der(a) = C0*a
  - der(Q) = C0*Q + Q*transpose(C0) + q*Q + G/q
experiment: {stop_time: 1.2, output_interval: 0.2, rtol: 1e-10, atol: 1e-12}
