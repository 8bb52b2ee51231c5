model: VehicleLevitation
doc: >
  The four-magnet vehicle (vehicle.yaml) levitating under its modal controller sampled at
  3 kHz (vehicle_controller.yaml), started at the nominal gap, with a 10 kg load put on
  at t = 0 off centre (0.15 m forward, 0.1 m left), which excites heave, pitch and roll.
  Without integral action the gaps settle slightly open.
components:
  vehicle:
    model: ../../models/maglev/vehicle.yaml
    parameters: {xd: 0.15, yd: 0.1}
  ctrl: {model: ../../models/maglev/vehicle_controller.yaml}
inputs:
  load: {value: 98.1, unit: N}
connect:
  - load -> vehicle.Fd
  - vehicle.z1 -> ctrl.z1
  - vehicle.z2 -> ctrl.z2
  - vehicle.z3 -> ctrl.z3
  - vehicle.z4 -> ctrl.z4
  - ctrl.Ve1 -> vehicle.Ve1
  - ctrl.Ve2 -> vehicle.Ve2
  - ctrl.Ve3 -> vehicle.Ve3
  - ctrl.Ve4 -> vehicle.Ve4
outputs:
  z1: {expr: vehicle.z1, unit: m}
  z2: {expr: vehicle.z2, unit: m}
  z3: {expr: vehicle.z3, unit: m}
  z4: {expr: vehicle.z4, unit: m}
  Ve1: {expr: ctrl.Ve1, unit: V}
  Ve3: {expr: ctrl.Ve3, unit: V}
embedded: {method: rk4, dt: 1/30000}
experiment: {stop_time: 2, output_interval: 1e-3, rtol: 1e-10, atol: 1e-13}
