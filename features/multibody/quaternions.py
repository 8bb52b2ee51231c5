"""Euler parameters (a unit quaternion) as a frame's whole rotation: free bodies and
spherical joints without the singularity of three angles (docs/multibody.md).

A frame `rotate: [quaternion: [e0, e1, e2, e3]]` is turned from its parent by the unit
quaternion e / |e| (e0 the scalar part). Its angular velocity relative to the parent,
resolved in the frame, is three speeds w, and the coordinates follow

    e' = 1/2 e (x) (0, w) + |w| (1 - e.e) e

The first term keeps |e| exactly (e . (e (x) (0, w)) = 0); the second pulls |e| back to 1
after the integrator's error has moved it, at the rate the frame turns: the error decays
by e^-2 per radian turned, and the term's eigenvalue (-2 |w|) is no faster than the
rotation itself, so a fixed-step loop that resolves the rotation stays stable. The
rotation matrix is that of e / |e|, orthonormal for any e, so a norm not yet back at 1
never shears the body. (A projection after each step would need a hook in every stepper:
CVODE, ARKODE, IDA, the embedded loop, the FMU; this term is in the equations.)
"""
from __future__ import annotations

import sympy

from dynco.dsl.expr import symbol
from dynco.dsl.source import DyncoError
from dynco.features.multibody import ir as mb
from dynco.features.multibody.vectors import Mat, Vec

Quaternion = tuple[sympy.Expr, sympy.Expr, sympy.Expr, sympy.Expr]
UNIT_TOLERANCE = 1e-6
"""|e| - 1 allowed at the start: the starts are the user's numbers, often rounded."""


def quaternion_frames(system: mb.MultibodyIR) -> dict[str, Quaternion]:
    """The frames turned by a quaternion, with its four coordinates."""
    return {name: step.quaternion for name, frame in system.frames.items()
            for step in frame.rotations if step.quaternion is not None}


def angular_speeds(system: mb.MultibodyIR, frame: str) -> Vec:
    """The frame's relative angular velocity in its own components: its three speeds."""
    by_axis = {s.axis: symbol(s.name) for s in system.speeds.values()
               if s.frame == frame and s.angular}
    return (by_axis[0], by_axis[1], by_axis[2])


def quaternion_rotation(e: Quaternion) -> Mat:
    """The rotation of e / |e|: components in the turned frame -> in the parent."""
    e0, e1, e2, e3 = e
    s = 2 / (e0**2 + e1**2 + e2**2 + e3**2)
    return ((1 - s * (e2**2 + e3**2), s * (e1 * e2 - e0 * e3), s * (e1 * e3 + e0 * e2)),
            (s * (e1 * e2 + e0 * e3), 1 - s * (e1**2 + e3**2), s * (e2 * e3 - e0 * e1)),
            (s * (e1 * e3 - e0 * e2), s * (e2 * e3 + e0 * e1), 1 - s * (e1**2 + e2**2)))


def quaternion_rates(e: Quaternion, w: Vec) -> Quaternion:
    """e' = 1/2 e (x) (0, w) + |w| (1 - e.e) e: the kinematics with the norm kept."""
    e0, e1, e2, e3 = e
    wx, wy, wz = w
    pull = sympy.sqrt(wx**2 + wy**2 + wz**2) * (1 - (e0**2 + e1**2 + e2**2 + e3**2))
    half = sympy.Rational(1, 2)
    return (half * (-e1 * wx - e2 * wy - e3 * wz) + pull * e0,
            half * (e0 * wx - e3 * wy + e2 * wz) + pull * e1,
            half * (e3 * wx + e0 * wy - e1 * wz) + pull * e2,
            half * (-e2 * wx + e1 * wy + e0 * wz) + pull * e3)


def check_quaternions(system: mb.MultibodyIR) -> None:
    """Each quaternion: four distinct coordinates, alone in its frame's rotation, with the
    frame's three angular speeds giving its rates and no speed of its own."""
    owner: dict[str, str] = {}
    for name, frame in system.frames.items():
        steps = [step for step in frame.rotations if step.quaternion is not None]
        if not steps:
            continue
        if len(frame.rotations) > 1:
            raise DyncoError(f"frame {name} has a quaternion and other rotation steps",
                             frame.loc, "a quaternion is the frame's whole rotation: put the "
                             "other steps in a parent frame")
        for e in steps[0].quaternion:
            _check_component(system, name, frame, e, owner)
        axes = {s.axis for s in system.speeds.values() if s.frame == name and s.angular}
        if axes != {0, 1, 2}:
            missing = ", ".join(mb.AXES[a] for a in range(3) if a not in axes)
            raise DyncoError(f"frame {name} turns by a quaternion but has no angular speed "
                             f"about {missing}", frame.loc,
                             "the quaternion's rates come from the frame's angular velocity: "
                             f"declare `{{frame: {name}, angular_velocity: x}}` (and y, z) "
                             "under `speeds:`")


def _check_component(system: mb.MultibodyIR, name: str, frame: mb.Frame, e: sympy.Expr,
                     owner: dict[str, str]) -> None:
    if not isinstance(e, sympy.Symbol) or e.name not in system.coordinates:
        raise DyncoError(f"the quaternion of frame {name} has {e}, which is not a coordinate",
                         frame.loc, "write four coordinates [e0, e1, e2, e3] declared under "
                         "`coordinates:` (start e.g. 1, 0, 0, 0)")
    if e.name in owner:
        raise DyncoError(f"coordinate {e.name} is in the quaternion of frame {owner[e.name]} "
                         f"already", frame.loc, "each frame needs four coordinates of its own")
    owner[e.name] = name
    for speed in system.speeds.values():
        if speed.rate_of == e.name:
            raise DyncoError(
                f"quaternion component {e.name} of frame {name} has a speed of its own "
                f"({speed.name}): its rate would not keep the quaternion's normalisation",
                speed.loc, f"remove speed {speed.name}: the rates of the quaternion follow "
                f"from frame {name}'s angular velocity, which keeps |e| = 1")


def check_unit_starts(system: mb.MultibodyIR, values: dict[sympy.Symbol, float]) -> None:
    """Each quaternion of unit length at the start (the parameters at their defaults)."""
    for name, e in quaternion_frames(system).items():
        starts = [values.get(c) for c in e]
        if any(v is None for v in starts):
            continue
        length = sum(v * v for v in starts) ** 0.5
        if abs(length - 1) > UNIT_TOLERANCE:
            raise DyncoError(
                f"the quaternion [{', '.join(str(c) for c in e)}] of frame {name} starts "
                f"with length {length:.6g}, not 1: a quaternion without its normalisation",
                system.frames[name].loc,
                "start values with e0^2 + e1^2 + e2^2 + e3^2 = 1, e.g. e0 = cos(a/2) and "
                "[e1, e2, e3] = sin(a/2) times the unit axis of a turn by a")
