model: BeamN5Loop
doc: >
  The reduced beam model G_N5 (eq. 6, sensor volts) under a compensator sampled at 3 kHz,
  started as beam_n3_3khz.yaml. Design: order 4, pole placement on the ZOH plant with
  s_i = -60 +- 40j, -100, -10 +- 38j (the resonance damped), -98, -81, -300, -400.
  The resulting compensator is itself slightly unstable (a pole at |z| = 1.017),
  which the closed loop tolerates; the test checks the closed loop's poles.
components:
  plant: {model: ../../models/maglev/beam_reduced_n5.yaml, start: {x3: 3e-4}}
  ctrl:
    model: ../../models/maglev/discrete_compensator.yaml
    parameters: {a1: -3.4885287364061655, a2: 4.5013060043275805, a3: -2.5386072820191723, a4: 0.52585144330812161, b0: 84.097256924815014, b1: -331.68176487937194, b2: 490.53738141281912, b3: -322.41766170847984, b4: 79.464803489986195}
connect:
  - plant.sensor -> ctrl.y
  - ctrl.out -> plant.Ve
outputs:
  sensor: {expr: plant.sensor, unit: V}
  Ve: {expr: ctrl.out, unit: V}
embedded: {method: rk4, dt: 1/30000}
experiment: {stop_time: 2, output_interval: 1e-3, rtol: 1e-10, atol: 1e-12}
