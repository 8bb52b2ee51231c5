"""Mass matrix and generalized forces of a tree by composite bodies (Featherstone's CRBA).

Where every speed enters the motion at one frame (its joint) and is carried rigidly to
the frames beyond, the bodies beyond a frame J act on J's speeds as one composite body:
mass m, first moment h and inertia Jc about J's origin, accumulated from the tips
inwards. With the partial velocities (v, w) of J's origin, in J's components,

    M_pq = v_q . f_p + w_q . t_p,   f_p = m v_p + w_p x h,   t_p = h x v_p + Jc w_p

for p entering at J and q at J or a frame before it, and Q_p = v_p . f + w_p . t for the
wrench (f, t) of every load beyond J moved to J's origin. Each entry costs O(1): the mass
matrix of an n-link chain O(n^2) and the forces O(n), where summing body by body costs
O(n^3) and O(n^2). Every composite quantity is a named variable, defined from the
children's, so the derivation grows like the code.
"""
from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Protocol

import sympy

from dynco.features.multibody import ir as mb
from dynco.features.multibody.vectors import (
    ZERO, ZERO_VEC, Mat, Vec, add, cross, dot, mat_mat, mat_vec, scale, transpose)


class Motion(Protocol):
    rotation: Mat
    omega_partials: Mapping[int, Vec]
    velocity_partials: Mapping[int, Vec]
    introduced: frozenset[int]


class Builder(Protocol):
    system: mb.MultibodyIR
    speeds: list[str]

    def motion(self, name: str) -> Motion: ...

    def define(self, name: str, expr: sympy.Expr) -> sympy.Expr: ...

    def define_vec(self, name: str, v: Vec) -> Vec: ...


@dataclass
class _Composite:
    """Mass, first moment and inertia about the frame's origin, in the frame's components."""

    mass: sympy.Expr
    moment: Vec
    inertia: Mat


Wrench = tuple[Vec, Vec]
"""Force and moment about the frame's origin, in the frame's components."""


class CompositeTree:
    def __init__(self, builder: Builder, frames: list[str], entry: dict[int, str]) -> None:
        self.builder = builder
        self.frames = frames
        self.entry = entry
        self.children: dict[str, list[str]] = {name: [] for name in frames}
        for name in frames:
            parent = builder.system.frames[name].parent
            if parent in self.children:
                self.children[parent].append(name)
        self.loads: dict[str, list[Wrench]] = {name: [] for name in frames}

    @classmethod
    def of(cls, builder: Builder) -> CompositeTree | None:
        """The tree of the bodies' frames, or None where a speed enters at several frames."""
        frames = _frames_root_first(builder.system)
        entry: dict[int, str] = {}
        for name in frames:
            parent = builder.system.frames[name].parent
            if parent != mb.WORLD and not _speeds(builder.motion(parent)) <= _speeds(
                    builder.motion(name)):
                return None  # a frame that does not move with its parent's speeds
            for p in builder.motion(name).introduced:
                if p in entry:
                    return None
                entry[p] = name
        if len(entry) != len(builder.speeds):
            return None
        return cls(builder, frames, entry)

    def add_load(self, frame: str, point: Vec, force: Vec, torque: Vec) -> None:
        """Force and torque (frame components) at `point` of `frame`."""
        self.loads[frame].append((force, add(torque, cross(point, force))))

    # -- the mass matrix -----------------------------------------------------------
    def mass_matrix(self) -> dict[tuple[int, int], sympy.Expr]:
        """M_pq for q <= p, from the composite bodies of the frames where speeds enter."""
        composites = self._composites()
        mass: dict[tuple[int, int], sympy.Expr] = {}
        for p, frame in sorted(self.entry.items()):
            body = composites.get(frame)
            if body is None:
                continue
            motion = self.builder.motion(frame)
            v_p, w_p = _partial(motion, p)
            f_p = self.builder.define_vec(f"{frame}.Fp{p}", add(
                scale(body.mass, v_p), cross(w_p, body.moment)))
            t_p = self.builder.define_vec(f"{frame}.Tp{p}", add(
                cross(body.moment, v_p), mat_vec(body.inertia, w_p)))
            for q in motion.omega_partials.keys() | motion.velocity_partials.keys():
                if self.entry[q] == frame and q > p:
                    continue
                v_q, w_q = _partial(motion, q)
                mass[max(p, q), min(p, q)] = dot(v_q, f_p) + dot(w_q, t_p)
        return mass

    def _composites(self) -> dict[str, _Composite]:
        composites: dict[str, _Composite] = {}
        for name in reversed(self.frames):
            parts = [self._moved(composites[c], c) for c in self.children[name] if c in composites]
            parts += [body_about_origin(b) for b in self.builder.system.bodies.values()
                      if b.frame == name]
            if parts:
                composites[name] = self._defined(name, _sum_composites(parts))
        return composites

    def _moved(self, child: _Composite, name: str) -> _Composite:
        """A child's composite body about its parent's origin, in the parent's components."""
        rotation = self.builder.motion(name).rotation
        offset = self.builder.system.frames[name].translation
        moment = mat_vec(rotation, child.moment)
        inertia = mat_mat(mat_mat(rotation, child.inertia), transpose(rotation))
        shift = add(scale(child.mass, offset), scale(2, moment))
        # about the parent's origin: J + m(|d|^2 1 - d d^T) + 2 (d.h) 1 - d h^T - h d^T
        spin = dot(offset, shift)
        shifted = tuple(tuple(
            inertia[i][j] + (spin if i == j else ZERO) - child.mass * offset[i] * offset[j]
            - offset[i] * moment[j] - moment[i] * offset[j] for j in range(3)) for i in range(3))
        return _Composite(child.mass, add(moment, scale(child.mass, offset)), shifted)  # type: ignore

    def _defined(self, name: str, body: _Composite) -> _Composite:
        define = self.builder.define
        upper = {(i, j): define(f"{name}.Jc_{i}{j}", body.inertia[i][j])
                 for i in range(3) for j in range(i, 3)}
        inertia = tuple(tuple(upper[min(i, j), max(i, j)] for j in range(3)) for i in range(3))
        return _Composite(define(f"{name}.Mc", body.mass),
                          self.builder.define_vec(f"{name}.Hc", body.moment), inertia)  # type: ignore

    # -- the generalized forces ------------------------------------------------------
    def generalized_forces(self) -> list[sympy.Expr]:
        """Q_p from the wrench of every load beyond the frame where p enters."""
        wrenches: dict[str, Wrench] = {}
        for name in reversed(self.frames):
            parts = [self._moved_wrench(wrenches[c], c) for c in self.children[name]
                     if c in wrenches]
            parts += self.loads[name]
            if parts:
                force = add(*(f for f, _ in parts))
                moment = add(*(t for _, t in parts))
                wrenches[name] = (self.builder.define_vec(f"{name}.Fc", force),
                                  self.builder.define_vec(f"{name}.Tc", moment))
        forces = [ZERO] * len(self.builder.speeds)
        for p, frame in self.entry.items():
            if frame in wrenches:
                v_p, w_p = _partial(self.builder.motion(frame), p)
                force, moment = wrenches[frame]
                forces[p] = dot(v_p, force) + dot(w_p, moment)
        return forces

    def _moved_wrench(self, wrench: Wrench, name: str) -> Wrench:
        rotation = self.builder.motion(name).rotation
        offset = self.builder.system.frames[name].translation
        force = mat_vec(rotation, wrench[0])
        return force, add(mat_vec(rotation, wrench[1]), cross(offset, force))


def _speeds(motion: Motion) -> set[int]:
    return motion.omega_partials.keys() | motion.velocity_partials.keys()


def _partial(motion: Motion, p: int) -> tuple[Vec, Vec]:
    return motion.velocity_partials.get(p, ZERO_VEC), motion.omega_partials.get(p, ZERO_VEC)


def body_about_origin(body: mb.Body) -> _Composite:
    c = body.cg
    squared = dot(c, c)
    inertia = tuple(tuple(body.inertia[i][j] + body.mass * ((squared if i == j else ZERO)
                                                         - c[i] * c[j]) for j in range(3))
                    for i in range(3))
    return _Composite(body.mass, scale(body.mass, c), inertia)  # type: ignore


def _sum_composites(parts: list[_Composite]) -> _Composite:
    inertia = tuple(tuple(sympy.Add(*(p.inertia[i][j] for p in parts)) for j in range(3))
                    for i in range(3))
    return _Composite(sympy.Add(*(p.mass for p in parts)), add(*(p.moment for p in parts)),
                      inertia)  # type: ignore


def _frames_root_first(system: mb.MultibodyIR) -> list[str]:
    """The bodies' frames and their ancestors, every parent before its children."""
    depth: dict[str, int] = {}
    for body in system.bodies.values():
        name = body.frame
        chain = []
        while name != mb.WORLD and name not in depth:
            chain.append(name)
            name = system.frames[name].parent
        base = depth.get(name, 0)
        for k, frame in enumerate(reversed(chain), start=1):
            depth[frame] = base + k
    return sorted(depth, key=depth.__getitem__)
