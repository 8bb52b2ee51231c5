model: Lorenz
doc: >
  The Lorenz flow (sigma = 10, rho = 28, beta = 8/3), the classic test of a Lyapunov
  exponent code: `dynco analyze examples/lyapunov/lorenz.yaml --lyapunov-exponents`
  generates its variational equations and re-orthonormalises the tangent maps by
  Householder QR (von Bremen, Udwadia & Proskurowski 1997). Published exponents
  0.9056, 0, -14.5723 (Sprott, Chaos and Time-Series Analysis, 2003); their sum is the
  trace of the Jacobian, -(sigma + 1 + beta) = -13.6667, at every point.
parameters:
  sigma: {value: 10}
  rho:   {value: 28}
  beta:  {value: 2.6666666666666667}
states:
  x: {start: 1}
  y: {start: 1}
  z: {start: 1}
equations:
  - der(x) = sigma*(y - x)
  - der(y) = x*(rho - z) - y
  - der(z) = x*y - beta*z
experiment: {stop_time: 50}
