model: BeamN3Loop
doc: >
  The reduced beam model G_N3 (eq. 7, sensor volts) under a compensator sampled at 3 kHz,
  started with the unstable section's state off (sensor about -1 V). Design: order 2,
  D R + N S = prod (z - exp(s_i Ts)) on the ZOH plant with s_i = -60 +- 40j, -100, -300,
  -400 (the non-minimum-phase zero at +408.56 1/s stays a closed-loop zero).
components:
  plant: {model: ../../models/maglev/beam_reduced_n3.yaml, start: {x3: 3e-4}}
  ctrl:
    model: ../../models/maglev/discrete_compensator.yaml
    parameters: {a1: -1.7287117594431558, a2: 0.74717034333027277, b0: 10.927299093171865, b1: -21.101272162579821, b2: 10.186810903368015}
connect:
  - plant.sensor -> ctrl.y
  - ctrl.out -> plant.Ve
outputs:
  sensor: {expr: plant.sensor, unit: V}
  Ve: {expr: ctrl.out, unit: V}
embedded: {method: rk4, dt: 1/30000}
experiment: {stop_time: 2, output_interval: 1e-3, rtol: 1e-10, atol: 1e-12}
