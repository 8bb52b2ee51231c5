model: PPolynomial
doc: Proportional control (P = 4e-3, the stability limit) of the hydraulic actuator on the 7th-order polynomial move to 0.1 m.
components:
  plant: {model: ../../models/hydraulic/actuator.yaml}
  ref:   {model: ../../models/hydraulic/polynomial_reference.yaml}
  ctrl:  {model: ../../models/hydraulic/p_controller.yaml, parameters: {P: 4e-3}}
connect:
  - plant.y -> ctrl.y
  - ref.yd -> ctrl.yd
  - ctrl.u -> plant.u
outputs:
  y:  {expr: plant.y, unit: m}
  yd: {expr: ref.yd, unit: m}
  e:  {expr: plant.y - ref.yd, unit: m}
experiment: {stop_time: 4, rtol: 1e-8, atol: 1e-10, output_interval: 1e-3}
