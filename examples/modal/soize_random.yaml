model: SoizeRandomResponse
doc: >
  Soize & Le Fur's 5-DOF weakly nonlinear system under narrow-band random excitation
  (digest part 2, section 2.2): independent forces on the five DOFs, each a stationary
  band-limited signal of flat spectrum on the printed band [14 Hz, 28 Hz]. The paper
  prints neither the intensity [B] nor the shape s of the spectral density: here [B] is
  diagonal with equal entries (independent forces of 10 N rms each, which gives
  responses of 3.7 to 5.6 mm rms, where the cubic stiffness adds 3 eps [K]_jj sigma_j^2,
  8 to 18 %, to the diagonal of the equivalent linear stiffness) and s is flat on the band
  (each force 200 cosines of seeded random frequency and phase, seeds 1 to 5). Run with
  --param sys.eps=0 for the linear system, whose variances are the integrals of the
  frequency response over the band (tests/physics/test_soize_random.py).
parameters:
  F_rms: {value: 10, unit: N, doc: rms of each force (chosen; not printed)}
noise:
  w1: {band: [14, 28], rms: F_rms, seed: 1, unit: N}
  w2: {band: [14, 28], rms: F_rms, seed: 2, unit: N}
  w3: {band: [14, 28], rms: F_rms, seed: 3, unit: N}
  w4: {band: [14, 28], rms: F_rms, seed: 4, unit: N}
  w5: {band: [14, 28], rms: F_rms, seed: 5, unit: N}
components:
  sys: {model: ../../models/modal/soize_five_dof.yaml}
connect:
  - w1 -> sys.F1
  - w2 -> sys.F2
  - w3 -> sys.F3
  - w4 -> sys.F4
  - w5 -> sys.F5
outputs:
  x1: {expr: sys.x1, unit: m}
  x2: {expr: sys.x2, unit: m}
  x3: {expr: sys.x3, unit: m}
  x4: {expr: sys.x4, unit: m}
  x5: {expr: sys.x5, unit: m}
  F1: {expr: w1, unit: N}
experiment: {stop_time: 100, rtol: 1e-7, atol: 1e-10, output_interval: 2e-3}
