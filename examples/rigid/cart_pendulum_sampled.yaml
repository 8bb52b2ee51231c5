model: CartPendulumSampled
doc: >
  An inverted pendulum on a cart, balanced and moved to x_ref by a sampled state-feedback
  controller (period 20 ms, zero-order hold). The pendulum is a uniform rod of length
  2 lc on a pivot on the cart, upright at th = 0 (counter-clockwise positive, so a positive
  th leans it towards -x). The gains are the discrete LQR of the model linearised upright
  and held over a period (Q = diag(10, 10, 1, 1), R = 0.1; closed-loop poles of modulus
  0.85 to 0.96 per sample), rounded.
parameters:
  M:  {value: 1.0, unit: kg, doc: cart}
  m:  {value: 0.3, unit: kg, doc: rod}
  lc: {value: 0.4, unit: m, doc: pivot to the rod's centre of mass (half its length)}
  J:  {value: m*(2*lc)^2/12, unit: kg*m^2, doc: the rod about its centre of mass}
  g:  {value: 9.81, unit: m/s^2}
  x_ref: {value: 0.5, unit: m}
  k_x:  {value: -8.55, unit: N/m}
  k_th: {value: 58.25, unit: N/rad}
  k_v:  {value: -9.31, unit: N*s/m}
  k_w:  {value: 13.21, unit: N*s/rad}
multibody:
  gravity: [0, -g, 0]
  coordinates:
    x:  {start: 0, unit: m}
    th: {start: 0.15, unit: rad}
  speeds:
    v: {rate_of: x, unit: m/s}
    w: {rate_of: th, unit: rad/s}
  frames:
    cart: {translate: [x, 0, 0]}
    rod:  {parent: cart, rotate: [z: th]}
  bodies:
    cart: {mass: M, inertia: [0.01, 0.01, 0.01]}
    rod:  {mass: m, cg: [0, lc, 0], inertia: [J, 0.001, J]}
  forces:
    - {body: cart, force: [F, 0, 0]}
discrete:
  controller:
    period: 0.02
    states:
      F: {start: 0, unit: N, doc: the force held over a period}
    update:
      F: -(k_x*(x - x_ref) + k_th*th + k_v*v + k_w*w)
experiment: {stop_time: 6, output_interval: 0.01, rtol: 1e-10, atol: 1e-12}
