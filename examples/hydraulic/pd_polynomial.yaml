model: PDPolynomial
doc: PD control (P = 9e-3, D = 5e-3 s) of the hydraulic actuator on the polynomial move.
components:
  plant: {model: ../../models/hydraulic/actuator.yaml}
  ref:   {model: ../../models/hydraulic/polynomial_reference.yaml}
  ctrl:  {model: ../../models/hydraulic/pd_controller.yaml, parameters: {P: 9e-3, D: 5e-3}}
connect:
  - plant.y -> ctrl.y
  - plant.v -> ctrl.v
  - ref.yd -> ctrl.yd
  - ref.yd_d -> ctrl.yd_d
  - ctrl.u -> plant.u
outputs:
  y:  {expr: plant.y, unit: m}
  yd: {expr: ref.yd, unit: m}
  e:  {expr: plant.y - ref.yd, unit: m}
experiment: {stop_time: 4, rtol: 1e-8, atol: 1e-10, output_interval: 1e-3}
