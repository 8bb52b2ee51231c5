model: BeamLevitation
doc: >
  The beam magnet with its gap controller, started 1 mm below the nominal gap, stepped
  as one fixed-step loop at the controller's 3 kHz (hardware-in-the-loop style). The
  coil current and the controller's filter are the fast states, solved linearly
  implicitly; the mechanics are explicit.
components:
  magnet: {model: ../../models/maglev/beam_magnet.yaml, start: {z: 6e-3}}
  ctrl:   {model: ../../models/maglev/gap_controller.yaml}
connect:
  - magnet.z -> ctrl.gap
  - ctrl.Ve -> magnet.Ve
outputs:
  gap:     {expr: magnet.z, unit: m}
  current: {expr: magnet.i, unit: A}
  voltage: {expr: ctrl.Ve, unit: V}
embedded: {method: linearly-implicit-euler, dt: 1/3000, real: float, implicit: [magnet.i, ctrl.zf]}
experiment: {stop_time: 0.5, output_interval: 1e-3}
