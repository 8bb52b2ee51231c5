model: BeamRoughLoop
doc: >
  The rough beam model (eq. 4) under a compensator sampled at 3 kHz, started with the
  rigid mode 1 mm off. Design: R(z) u = S(z) (0 - z1) of order 4, the coefficients
  solving D R + N S = prod (z - exp(s_i Ts)) for the ZOH-discretised plant N/D, with
  s_i = -250 (the coil), -60 +- 60j, -100 (the rigid mode), -15 +- 80j (the flexible
  mode damped, its frequency kept), -300, -400, -500 (the compensator's own).
  The CVODE simulation and the embedded loop (rk4, ten sub-steps per sample) run the
  same sampled controller.
components:
  plant: {model: ../../models/maglev/beam_rough.yaml, start: {r: 1e-3}}
  ctrl:
    model: ../../models/maglev/discrete_compensator.yaml
    parameters: {a1: -3.5430785572235783, a2: 4.7101137574701406, a3: -2.7833911715605542, a4: 0.61659655701509331, b0: -11676.881318266887, b1: 47300.338888040576, b2: -71535.229601259751, b3: 47894.863384224554, b4: -11982.826893926263}
connect:
  - plant.z1 -> ctrl.y
  - ctrl.out -> plant.Ve
outputs:
  z1: {expr: plant.z1, unit: m}
  Ve: {expr: ctrl.out, unit: V}
embedded: {method: rk4, dt: 1/30000}
experiment: {stop_time: 2, output_interval: 1e-3, rtol: 1e-10, atol: 1e-13}
