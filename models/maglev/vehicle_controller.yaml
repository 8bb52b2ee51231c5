model: VehicleController
doc: >
  The vehicle's levitation controller, sampled at 3 kHz: the four gaps are combined into
  modal gaps (heave: their mean less the reference; pitch and roll: the signed means,
  lx th and ly ph), one compensator per mode, and the modal voltages are distributed
  back to the coils with the same signs around the bias R i0, limited to the 55 V supply.
  Decoupled this way each mode is the beam magnet with an effective mass (M/4,
  Iyy/(4 lx^2), Ixx/(4 ly^2)); each compensator places its loop's poles at
  exp(s Ts) for s = -150, -50 +- 50j, -400, -600 on the ZOH-discretised modal plant
  (design and check: tests/test_maglev_family.py). The fourth combination of the
  currents (warp) moves nothing, is not measured and decays with the coil pole.
parameters:
  zref: {value: 4.8321036e-3, unit: m, doc: "the vehicle's z0"}
  Ve0:  {value: 17.1, unit: V, doc: "bias: R i0"}
  Vmax: {value: 55, unit: V, doc: supply}
inputs:
  z1: {unit: m}
  z2: {unit: m}
  z3: {unit: m}
  z4: {unit: m}
components:
  heave:
    model: discrete_compensator.yaml
    parameters: {a1: -1.6914183956100195, a2: 0.71663299556392634, b0: -63856.764344045725, b1: 119944.41063715309, b2: -56236.026297233402}
  pitch:
    model: discrete_compensator.yaml
    parameters: {a1: -1.6911618139623217, a2: 0.71664550958837381, b0: -45035.167844876174, b1: 84374.645243796593, b2: -39466.622206999346}
  roll:
    model: discrete_compensator.yaml
    parameters: {a1: -1.691257495885879, a2: 0.71664084302367126, b0: -50133.458221049412, b1: 94010.767155520211, b2: -44010.110003808186}
variables:
  zh: {expr: (z1 + z2 + z3 + z4)/4 - zref, unit: m}
  zp: {expr: (z1 + z2 - z3 - z4)/4, unit: m}
  zr: {expr: (z1 - z2 - z3 + z4)/4, unit: m}
  uh: {expr: heave.out, unit: V}
  up: {expr: pitch.out, unit: V}
  ur: {expr: roll.out, unit: V}
connect:
  - zh -> heave.y
  - zp -> pitch.y
  - zr -> roll.y
outputs:
  Ve1: {expr: "min(max(Ve0 + uh + up + ur, -Vmax), Vmax)", unit: V}
  Ve2: {expr: "min(max(Ve0 + uh + up - ur, -Vmax), Vmax)", unit: V}
  Ve3: {expr: "min(max(Ve0 + uh - up - ur, -Vmax), Vmax)", unit: V}
  Ve4: {expr: "min(max(Ve0 + uh - up + ur, -Vmax), Vmax)", unit: V}
