"""Forward dynamics z' of a tree by articulated bodies (Featherstone's ABA), for long chains.

On the composite tree (features/multibody/composite.py: every speed enters at one frame
and is carried rigidly beyond), M z' = Q is solved without forming M. Spatial vectors are
(v, w) at a frame's origin in its components, forces (f, t) likewise; the loads at each
frame (gravity, applied forces and the inertial terms of the accelerations without z')
are the bias. From the tips inwards, each frame's articulated inertia I and bias force p
are its bodies' plus its children's moved to it; each speed s entering there is then
eliminated (U = I s, D = s.U, u = -s.p; I -= U U^T / D, p += U u / D; several speeds at
one joint are eliminated one after another, as a chain of massless joints). Outwards,
a = X a_parent and, per speed, z' = (u - U.a) / D, a += s z'. Every quantity is a named
variable, so the equations and the code grow linearly with the number of frames, where
the mass matrix and its Cholesky factor grow like n^2 and n^3.
"""
from __future__ import annotations

import sympy

from dynco.features.multibody import ir as mb
from dynco.features.multibody.composite import CompositeTree, body_about_origin
from dynco.features.multibody.vectors import ZERO, ZERO_VEC, Mat, Vec, add, transpose

Spatial = tuple[sympy.Expr, ...]
"""Six components: linear then angular (motion), or force then moment (force)."""
Inertia = tuple[Spatial, ...]
"""A symmetric 6 x 6 operator from motions to forces."""


def _dot6(a: Spatial, b: Spatial) -> sympy.Expr:
    return sympy.Add(*(x * y for x, y in zip(a, b) if x != 0 and y != 0))


def _apply(matrix: Inertia, v: Spatial) -> Spatial:
    return tuple(_dot6(row, v) for row in matrix)


def _rigid(mass: sympy.Expr, moment: Vec, inertia: Mat) -> Inertia:
    """[[m 1, -[h x]], [[h x], J]]: f = m v + w x h, t = h x v + J w."""
    h0, h1, h2 = moment
    skew = ((ZERO, -h2, h1), (h2, ZERO, -h0), (-h1, h0, ZERO))
    rows = []
    for i in range(3):
        rows.append(tuple(mass if i == j else ZERO for j in range(3))
                    + tuple(-skew[i][j] for j in range(3)))
    for i in range(3):
        rows.append(skew[i] + tuple(inertia[i]))
    return tuple(rows)


def _to_child(rotation: Mat, offset: Vec) -> Inertia:
    """X: a motion at the parent's origin (parent components) -> the child's."""
    back = transpose(rotation)
    skew = ((ZERO, -offset[2], offset[1]), (offset[2], ZERO, -offset[0]),
            (-offset[1], offset[0], ZERO))
    shift = tuple(tuple(-sympy.Add(*(back[i][k] * skew[k][j] for k in range(3)))
                        for j in range(3)) for i in range(3))
    return (tuple(back[0]) + shift[0], tuple(back[1]) + shift[1], tuple(back[2]) + shift[2],
            (ZERO,) * 3 + tuple(back[0]), (ZERO,) * 3 + tuple(back[1]),
            (ZERO,) * 3 + tuple(back[2]))


class ArticulatedTree:
    def __init__(self, tree: CompositeTree) -> None:
        self.tree = tree
        self.builder = tree.builder
        self.speeds_at: dict[str, list[int]] = {name: [] for name in tree.frames}
        for p, frame in sorted(tree.entry.items()):
            self.speeds_at[frame].append(p)
        self.eliminated: dict[int, tuple[Spatial, sympy.Expr, sympy.Expr]] = {}
        """Per speed: U, 1/D and u, from the inward pass."""

    @classmethod
    def of(cls, tree: CompositeTree) -> ArticulatedTree | None:
        """The recursion, unless a speed has no mass beyond its joint (M singular)."""
        articulated = cls(tree)
        massive = articulated._frames_with_mass()
        if any(frame not in massive for frame in tree.entry.values()):
            return None
        return articulated

    def _frames_with_mass(self) -> set[str]:
        heavy = {b.frame for b in self.builder.system.bodies.values()}
        for name in reversed(self.tree.frames):
            if any(c in heavy for c in self.tree.children[name]):
                heavy.add(name)
        return heavy

    def accelerations(self) -> list[sympy.Expr]:
        """z' for every speed, in the builder's speed order."""
        self._inward()
        accelerations: dict[int, sympy.Expr] = {}
        frame_accel: dict[str, Spatial] = {mb.WORLD: (ZERO,) * 6}
        for name in self.tree.frames:
            parent = self.builder.system.frames[name].parent
            a = _apply(self._transform(name), frame_accel.get(parent, (ZERO,) * 6))
            for p in self.speeds_at[name]:
                gain, inverse, bias = self.eliminated[p]
                z = self.builder.define(f"{name}.zdot{p}", (bias - _dot6(gain, a)) * inverse)
                accelerations[p] = z
                a = tuple(x + s * z for x, s in zip(a, self._subspace(name, p)))
            frame_accel[name] = self._define6(f"{name}.acc", a)
        return [accelerations[p] for p in range(len(self.builder.speeds))]

    def _inward(self) -> None:
        moved: dict[str, tuple[Inertia, Spatial]] = {}
        for name in reversed(self.tree.frames):
            inertia, bias = self._own(name)
            for child in self.tree.children[name]:
                if child in moved:
                    child_inertia, child_bias = moved[child]
                    inertia = tuple(tuple(a + b for a, b in zip(r, s))
                                    for r, s in zip(inertia, child_inertia))
                    bias = tuple(a + b for a, b in zip(bias, child_bias))
            if all(e == 0 for e in bias) and all(e == 0 for r in inertia for e in r):
                continue
            inertia, bias = self._define_inertia(f"{name}.IA", inertia), self._define6(
                f"{name}.pA", bias)
            for p in reversed(self.speeds_at[name]):
                inertia, bias = self._eliminate(name, p, inertia, bias)
            if self.builder.system.frames[name].parent != mb.WORLD:
                moved[name] = self._moved(name, inertia, bias)

    def _own(self, name: str) -> tuple[Inertia, Spatial]:
        """The frame's own bodies (inertia) and loads (bias: their negative)."""
        inertia: Inertia = tuple((ZERO,) * 6 for _ in range(6))
        for body in self.builder.system.bodies.values():
            if body.frame == name:
                rigid = body_about_origin(body)
                inertia = tuple(tuple(a + b for a, b in zip(r, s)) for r, s in zip(
                    inertia, _rigid(rigid.mass, rigid.moment, rigid.inertia)))
        force = add(ZERO_VEC, *(f for f, _ in self.tree.loads[name]))
        moment = add(ZERO_VEC, *(t for _, t in self.tree.loads[name]))
        return inertia, tuple(-e for e in force + moment)

    def _eliminate(self, name: str, p: int, inertia: Inertia, bias: Spatial
                   ) -> tuple[Inertia, Spatial]:
        s = self._subspace(name, p)
        gain = self._define6(f"{name}.U{p}", _apply(inertia, s))
        inverse = self.builder.define(f"{name}.Dinv{p}", 1 / _dot6(s, gain))
        force = self.builder.define(f"{name}.u{p}", -_dot6(s, bias))
        self.eliminated[p] = (gain, inverse, force)
        reduced = tuple(tuple(inertia[i][j] - gain[i] * gain[j] * inverse for j in range(6))
                        for i in range(6))
        return (self._define_inertia(f"{name}.IA{p}", reduced),
                self._define6(f"{name}.pA{p}", tuple(
                    b + g * force * inverse for b, g in zip(bias, gain))))

    def _moved(self, name: str, inertia: Inertia, bias: Spatial) -> tuple[Inertia, Spatial]:
        """X^T I X and X^T p: the articulated body about the parent's origin."""
        x = self._transform(name)
        columns = [_apply(inertia, tuple(row[j] for row in x)) for j in range(6)]
        moved = tuple(tuple(_dot6(tuple(row[i] for row in x), columns[j]) if j >= i else None
                            for j in range(6)) for i in range(6))
        full = tuple(tuple(moved[min(i, j)][max(i, j)] for j in range(6)) for i in range(6))
        transposed_bias = tuple(_dot6(tuple(row[i] for row in x), bias) for i in range(6))
        return full, transposed_bias  # type: ignore

    def _transform(self, name: str) -> Inertia:
        return _to_child(self.builder.motion(name).rotation,
                         self.builder.system.frames[name].translation)

    def _subspace(self, name: str, p: int) -> Spatial:
        motion = self.builder.motion(name)
        return (motion.velocity_partials.get(p, ZERO_VEC)
                + motion.omega_partials.get(p, ZERO_VEC))

    def _define6(self, name: str, v: Spatial) -> Spatial:
        return (self.builder.define_vec(f"{name}v", v[:3])  # type: ignore
                + self.builder.define_vec(f"{name}w", v[3:]))

    def _define_inertia(self, name: str, m: Inertia) -> Inertia:
        upper = {(i, j): self.builder.define(f"{name}_{i}{j}", m[i][j])
                 for i in range(6) for j in range(i, 6)}
        return tuple(tuple(upper[min(i, j), max(i, j)] for j in range(6)) for i in range(6))


ARTICULATED_MIN_SPEEDS = 12
"""From this many speeds on, the recursion's code is shorter than M, Q and Cholesky's
(benchmarks/multibody_scaling.py: planar chains)."""


def explicit_accelerations(tree: CompositeTree | None) -> list[sympy.Expr] | None:
    """z' by the recursion for a long unconstrained tree; None: M z' = Q is solved instead."""
    system = tree.builder.system if tree is not None else None
    if tree is None or system.constraints or len(tree.builder.speeds) < ARTICULATED_MIN_SPEEDS:
        return None
    articulated = ArticulatedTree.of(tree)
    return articulated.accelerations() if articulated is not None else None
