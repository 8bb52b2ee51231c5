model: SoizeFreeDecay
doc: >
  Free vibration of Soize & Le Fur's 5-DOF system released from x1 = 5 mm, where the
  cubic stiffness eps [K]_11 x1^2 is about 5 % of the linear one (run with
  --param sys.eps=0 for the linear system). The paper's random narrow-band excitation is
  examples/modal/soize_random.yaml.
components:
  sys: {model: ../../models/modal/soize_five_dof.yaml, parameters: {x1_start: 0.005}}
outputs:
  x1: {expr: sys.x1, unit: m}
  x3: {expr: sys.x3, unit: m}
  x5: {expr: sys.x5, unit: m}
experiment: {stop_time: 1, rtol: 1e-10, atol: 1e-12, output_interval: 1e-4}
