model: LaneChangeRealTime
doc: >
  The lane change of lane_change.yaml as a real-time model: 1 ms fixed steps, the tyre
  force lags solved implicitly (Rill's partial implicit Euler), the rest explicit. The
  tyre relaxation length is short (5 mm: nearly instantaneous tyre forces), so the lags
  decay at v/sigma = 4100 1/s, beyond explicit Euler's -2/h = -2000 1/s.
components:
  car:
    model: ../../models/vehicle/full_vehicle.yaml
    parameters: {sigma: 0.005}
outputs:
  x: {expr: car.x, unit: m}
  y: {expr: car.y, unit: m}
  yaw_rate: {expr: car.wz, unit: rad/s}
  roll: {expr: car.roll, unit: rad}
experiment: {stop_time: 6, rtol: 1e-6, atol: 1e-8, output_interval: 1e-3, max_step: 2e-3}
embedded:
  method: linearly-implicit-euler
  dt: 1e-3
  implicit: [car.Fx_fl, car.Fy_fl, car.Fx_fr, car.Fy_fr, car.Fx_rl, car.Fy_rl, car.Fx_rr, car.Fy_rr]
