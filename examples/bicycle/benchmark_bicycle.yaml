model: BenchmarkBicycle
doc: >
  The Whipple bicycle with the benchmark parameters of Meijaard, Papadopoulos, Ruina and
  Schwab (2007), Proc. R. Soc. A 463, Table 1: rear wheel R, rear frame and rider B,
  front frame (fork and handlebar) H, front wheel F; knife-edge discs rolling without
  slip on flat ground. Here x is forward, y left, z up (the paper: y right, z down, so
  its z coordinates and products of inertia Ixz change sign). Coordinates: rear contact
  (x, y), yaw psi, lean phi, pitch theta (set by the front wheel touching the ground),
  steer delta, wheel rotations thR, thF. Independent speeds: lean rate and steer rate;
  the rear wheel turns at v / rR (`cruise`: a motor holding the speed, as the paper's
  linearisation holds it), so that `dynco analyze` finds the four eigenvalues of the
  paper's linearised equations and `--stability-limit v` the weave and capsize speeds.
parameters:
  g: {value: 9.81, unit: m/s^2}
  v: {value: 5.0, unit: m/s, doc: forward speed (the rear wheel's start rate)}
  w: {value: 1.02, unit: m, doc: wheelbase}
  c: {value: 0.08, unit: m, doc: trail}
  lam: {value: pi/10, unit: rad, doc: steer axis tilt from the vertical}
  rR: {value: 0.3, unit: m}
  mR: {value: 2, unit: kg}
  IRxx: {value: 0.0603, unit: kg*m^2}
  IRyy: {value: 0.12, unit: kg*m^2}
  xB: {value: 0.3, unit: m}
  zB: {value: 0.9, unit: m, doc: height of the rear frame's centre of mass (the paper's -zB)}
  mB: {value: 85, unit: kg}
  IBxx: {value: 9.2, unit: kg*m^2}
  IByy: {value: 11, unit: kg*m^2}
  IBzz: {value: 2.8, unit: kg*m^2}
  IBxz: {value: -2.4, unit: kg*m^2, doc: the paper's IBxz with z up}
  xH: {value: 0.9, unit: m}
  zH: {value: 0.7, unit: m}
  mH: {value: 4, unit: kg}
  IHxx: {value: 0.05892, unit: kg*m^2}
  IHyy: {value: 0.06, unit: kg*m^2}
  IHzz: {value: 0.00708, unit: kg*m^2}
  IHxz: {value: 0.00756, unit: kg*m^2}
  rF: {value: 0.35, unit: m}
  mF: {value: 3, unit: kg}
  IFxx: {value: 0.1405, unit: kg*m^2}
  IFyy: {value: 0.28, unit: kg*m^2}
multibody:
  gravity: [0, 0, -g]
  coordinates:
    x: {unit: m}
    y: {unit: m}
    psi: {unit: rad, doc: yaw}
    phi: {unit: rad, doc: lean (roll)}
    theta: {unit: rad, doc: pitch of the rear frame (dependent; 0 upright)}
    delta: {unit: rad, doc: steer angle}
    thR: {unit: rad, doc: rear wheel rotation relative to the rear frame}
    thF: {unit: rad, doc: front wheel rotation relative to the front frame}
  speeds:
    ux: {rate_of: x, unit: m/s}
    uy: {rate_of: y, unit: m/s}
    upsi: {rate_of: psi, unit: rad/s}
    uphi: {rate_of: phi, unit: rad/s}
    utheta: {rate_of: theta, unit: rad/s}
    udelta: {rate_of: delta, unit: rad/s}
    uthR: {rate_of: thR, unit: rad/s}
    uthF: {rate_of: thF, unit: rad/s}
  frames:
    yaw: {translate: [x, y, 0], rotate: [z: psi]}
    lean: {parent: yaw, rotate: [x: phi]}
    rear: {parent: lean, translate: [0, 0, rR], rotate: [y: theta]}
    rear_wheel: {parent: rear, rotate: [y: thR]}
    steer_axis: {parent: rear, translate: [w + c, 0, -rR], rotate: [y: -lam, z: delta]}
    front: {parent: steer_axis, rotate: [y: lam]}
    front_wheel: {parent: front, translate: [-c, 0, rF], rotate: [y: thF]}
  bodies:
    rear_wheel: {mass: mR, inertia: [IRxx, IRyy, IRxx]}
    rear_frame: {frame: rear, mass: mB, cg: [xB, 0, zB - rR],
                 inertia: [[IBxx, 0, IBxz], [0, IByy, 0], [IBxz, 0, IBzz]]}
    front_frame: {frame: front, mass: mH, cg: [xH - w - c, 0, zH],
                  inertia: [[IHxx, 0, IHxz], [0, IHyy, 0], [IHxz, 0, IHzz]]}
    front_wheel: {mass: mF, inertia: [IFxx, IFyy, IFxx]}
  constraints:
    rear_contact: {rolling: rear_wheel, radius: rR}
    front_contact: {rolling: front_wheel, radius: rF, height: true}
    cruise: {velocity: "rR*uthR - v"}
  dependent: [theta, ux, uy, upsi, utheta, uthF, uthR]
experiment: {stop_time: 5, output_interval: 0.01}
