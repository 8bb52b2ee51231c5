model: CascadePolynomial
doc: Cascade control (K_D = 5000, lambda = 200, K_P = 1e-9) of the hydraulic actuator on the polynomial move.
components:
  plant: {model: ../../models/hydraulic/actuator.yaml}
  ref:   {model: ../../models/hydraulic/polynomial_reference.yaml}
  ctrl:  {model: ../../models/hydraulic/cascade_controller.yaml, parameters: {KD: 5000, lam: 200, KP: 1e-9}}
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
  y:  {expr: plant.y, unit: m}
  yd: {expr: ref.yd, unit: m}
  e:  {expr: plant.y - ref.yd, unit: m}
experiment: {stop_time: 4, rtol: 1e-8, atol: 1e-10, output_interval: 1e-3}
