model: RollingDisc
doc: >
  A thin uniform disc rolling without slip on the ground, with the ground's slope put into
  gravity (x down the slope): coordinates of the contact point (x, y), yaw, lean and
  spin; the contact point's velocity components are the dependent speeds.
parameters:
  g: {value: 9.81, unit: m/s^2}
  slope: {value: 0.2, unit: rad}
  R: {value: 0.3, unit: m}
  m: {value: 2.0, unit: kg}
multibody:
  gravity: [g*sin(slope), 0, -g*cos(slope)]
  coordinates:
    x: {unit: m}
    y: {unit: m}
    psi: {unit: rad}
    phi: {unit: rad}
    spin: {unit: rad}
  speeds:
    ux: {rate_of: x}
    uy: {rate_of: y}
    upsi: {rate_of: psi}
    uphi: {rate_of: phi}
    uspin: {rate_of: spin}
  frames:
    heading: {translate: [x, y, 0], rotate: [z: psi]}
    lean: {parent: heading, rotate: [x: phi]}
    disc: {parent: lean, translate: [0, 0, R], rotate: [y: spin]}
  bodies:
    disc: {mass: m, inertia: [m*R^2/4, m*R^2/2, m*R^2/4]}
  constraints:
    contact: {rolling: disc, radius: R}
  dependent: [ux, uy]
experiment: {stop_time: 2, output_interval: 0.01}
