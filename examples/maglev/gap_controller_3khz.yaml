model: GapControllerBoard
doc: >
  The code for the controller board: the gap controller alone, its input the gap sensor,
  its output the coil voltage, one step per 3 kHz timer interrupt, in single precision.
components:
  ctrl: {model: ../../models/maglev/gap_controller.yaml}
inputs:
  gap: {value: 5e-3, unit: m}
connect:
  - gap -> ctrl.gap
outputs:
  Ve: {expr: ctrl.Ve, unit: V}
embedded: {method: implicit-euler, dt: 1/3000, real: float, newton_iterations: 1}
experiment: {stop_time: 0.1}
