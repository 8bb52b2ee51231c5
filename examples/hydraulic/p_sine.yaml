model: PSine
doc: Proportional control (P = 4e-3) of the hydraulic actuator tracking 0.1 sin(0.5 pi t) m.
components:
  plant: {model: ../../models/hydraulic/actuator.yaml}
  ref:   {model: ../../models/hydraulic/sine_reference.yaml}
  ctrl:  {model: ../../models/hydraulic/p_controller.yaml, parameters: {P: 4e-3}}
connect:
  - plant.y -> ctrl.y
  - ref.yd -> ctrl.yd
  - ctrl.u -> plant.u
outputs:
  y:  {expr: plant.y, unit: m}
  yd: {expr: ref.yd, unit: m}
  e:  {expr: plant.y - ref.yd, unit: m}
experiment: {stop_time: 10, rtol: 1e-8, atol: 1e-10, output_interval: 1e-3}
