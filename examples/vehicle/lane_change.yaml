model: LaneChange
doc: single lane change at 72 km/h on a smooth road (full vehicle, front steering by a sine)
components:
  car: {model: ../../models/vehicle/full_vehicle.yaml}
outputs:
  x: {expr: car.x, unit: m}
  y: {expr: car.y, unit: m}
  yaw_rate: {expr: car.wz, unit: rad/s}
  roll: {expr: car.roll, unit: rad}
  steer: {expr: car.steer, unit: rad}
  Fz_front_left: {expr: car.Fz_fl, unit: N}
  Fz_front_right: {expr: car.Fz_fr, unit: N}
experiment: {stop_time: 6, rtol: 1e-6, atol: 1e-8, output_interval: 1e-2, max_step: 2e-3}
