model: ObstacleDrive
doc: straight drive at 72 km/h over a 4 cm obstacle at x = 20 m on a rough road
components:
  car:
    model: ../../models/vehicle/full_vehicle.yaml
    parameters: {x_bump: 20, a_rough: 1, delta_max: 0}
outputs:
  x: {expr: car.x, unit: m}
  z: {expr: car.z, unit: m}
  pitch: {expr: car.pitch, unit: rad}
  travel_front_left: {expr: car.s_fl, unit: m}
  travel_rear_left: {expr: car.s_rl, unit: m}
  Fz_front_left: {expr: car.Fz_fl, unit: N}
  Fz_rear_left: {expr: car.Fz_rl, unit: N}
experiment: {stop_time: 3, rtol: 1e-6, atol: 1e-8, output_interval: 1e-3, max_step: 5e-4}
