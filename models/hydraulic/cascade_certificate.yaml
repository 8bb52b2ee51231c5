model: CascadeCertificate
doc: >
  The cascade controller of the hydraulic positioning paper (eqs 16-32) on the linearised
  actuator, with its Lyapunov certificate. The controller's nominal parameters are the
  plant's (the paper's stability analysis assumes exact parameters, u^ = u*), so both
  components take them from this model. The reference is 0.1 sin(0.5 pi t) m; the
  certificate holds for any reference with three derivatives, since no term of the
  reference survives in dV/dt.
parameters:
  M:    {value: 128.7,    unit: kg,        doc: moving mass}
  B:    {value: 162.73,   unit: N*s/m,     doc: viscous friction}
  A:    {value: 1.075e-3, unit: m^2,       doc: piston area}
  V:    {value: 0.874e-3, unit: m^3,       doc: total oil volume}
  beta: {value: 1.4e8,    unit: Pa,        doc: effective bulk modulus}
  Kc:   {value: 2.5e-12,  unit: m^5/(N*s), doc: valve pressure coefficient}
  KQ:   {value: 0.76,     unit: m^2/s,     doc: valve flow gain}
  KD:   {value: 5000,     unit: N*s/m,     doc: mechanical-loop gain K_D}
  lam:  {value: 200,      unit: 1/s,       doc: sliding-surface bandwidth lambda}
  KP:   {value: 1e-9,     unit: m/Pa,      doc: pressure-loop gain K_P}
components:
  plant:
    model: actuator.yaml
    parameters: {M: M, B: B, A: A, V: V, beta: beta, Kc: Kc, KQ: KQ}
  ref: {model: sine_reference.yaml}
  ctrl:
    model: cascade_controller.yaml
    parameters: {KD: KD, lam: lam, KP: KP, Mn: M, Bn: B, An: A, Vn: V, betan: beta, Kcn: Kc, KQn: KQ}
connect:
  - plant.y -> ctrl.y
  - plant.v -> ctrl.v
  - plant.pD -> ctrl.pD
  - ref.yd -> ctrl.yd
  - ref.yd_d -> ctrl.yd_d
  - ref.yd_dd -> ctrl.yd_dd
  - ref.yd_ddd -> ctrl.yd_ddd
  - ctrl.u -> plant.u
outputs:
  e: {expr: plant.y - ref.yd, unit: m}
lyapunov:
  doc: >
    rho = [y~, y~', p~_D] (eq 26); V = V1 + V2 with V1 = 1/2 (M s^2 + P y~^2) (eq 16),
    s = y~' + lambda y~ (eq 14), and V2 = 1/2 L p~_D^2 (eq 19). The weight P = 2 lambda
    (B + K_D) cancels the cross terms, so that dV/dt = -rho^T N2 rho.
  coordinates:
    y_err:   plant.y - ref.yd
    y_err_d: plant.v - ref.yd_d
    p_err:   plant.pD - ctrl.pDd
  constants:
    P: 2*lam*(B + KD)
    L: V/(4*beta*KQ)
  V: 1/2*(M*(y_err_d + lam*y_err)^2 + P*y_err^2 + L*p_err^2)
experiment: {stop_time: 10, rtol: 1e-8, atol: 1e-10, output_interval: 1e-3}
