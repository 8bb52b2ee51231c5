"""Residual blocks, solved and differentiated numerically at a point.

A block of residuals r(z, y) = 0 determines its unknowns y from what is known before it
(z: states, inputs, parameters, time and the unknowns of earlier blocks). Where r_y is
regular, dy/dz = -r_y^{-1} r_z (implicit differentiation). A LinearSystem A(z) y - b(z) = 0
is one such block, an explicit assignment y - e(z) = 0 another (r_y = 1), a torn
nonlinear block a third. The chain of a loop's blocks is itself one residual block, block
lower triangular in all its unknowns, so the derivatives of every unknown come from one
sparse solve of the same formula. Only the partial derivatives are symbolic (entry by
entry, cheap); no matrix is inverted symbolically.
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Callable

import numpy as np
import scipy.sparse
import scipy.sparse.linalg
import sympy

from dynco.compiler.analysis.conditions import expression_text
from dynco.compiler.ir.linear_system import CHOLESKY, LinearSystem
from dynco.compiler.ir.system import TornBlock, derivative_symbol
from dynco.dsl.source import DyncoError, SourceLoc

Rewrite = Callable[[sympy.Expr], sympy.Expr]
_RELATIVE_STEP = 1e-6
_NEWTON_STEPS = 50
_HALVINGS = 40
_CONTINUATION_PIECES = (8, 64)
_SWITCH_TOLERANCE = 1e-12
_NEWTON_TOLERANCE = 1e-13
"""Largest residual, relative to the largest term of r_y y, that counts as solved."""


@dataclass
class ResidualBlock:
    """r(z, y) = 0 for the unknowns y, one residual per unknown."""

    unknowns: list[sympy.Symbol]
    residuals: list[sympy.Expr]
    linear: bool
    """r is affine in y: one Newton step from any guess solves the block."""
    label: str
    loc: SourceLoc
    guess: list[sympy.Expr] = field(default_factory=list)
    """The first guess of each unknown (a torn loop's start values), else zero."""


Assignments = list[tuple[sympy.Symbol, sympy.Expr]]
Step = Assignments | ResidualBlock
"""What a chain evaluates in order: explicit assignments, or a block of residuals."""


def linear_system_block(system: LinearSystem, rewrite: Rewrite) -> ResidualBlock:
    """A(z) y - b(z) for the derivatives the system determines (Cholesky: A from its
    lower triangle); `rewrite` maps the entries into the chain's symbols."""
    unknowns = [derivative_symbol(s) for s in system.states]
    matrix = {key: rewrite(entry) for key, entry in system.matrix.items()}
    if system.method == CHOLESKY:
        matrix.update({(col, row): entry for (row, col), entry in list(matrix.items())})
    rows: list[list[sympy.Expr]] = [[] for _ in unknowns]
    for (row, col), entry in sorted(matrix.items()):
        rows[row].append(entry * unknowns[col])
    residuals = [sympy.Add(*terms) - rewrite(b) for terms, b in zip(rows, system.rhs)]
    return ResidualBlock(unknowns, residuals, True, system.label, system.loc)


def torn_block(block: TornBlock, rewrite: Rewrite) -> list[Step]:
    """A torn loop as the run time solves it: Newton's method on its tearing variables
    (the residuals with the inner assignments substituted, from the loop's start guesses),
    then the inner assignments."""
    inner: dict[sympy.Symbol, sympy.Expr] = {}
    for sym, expr in block.inner:
        inner[sym] = rewrite(expr).xreplace(inner)
    residuals = [rewrite(r).xreplace(inner) for r in block.residuals]
    solve = ResidualBlock(list(block.tearing), residuals, False,
                          f"the nonlinear loop {', '.join(block.labels)}", block.loc,
                          [rewrite(g) for g in block.start])
    return [solve, [(sym, rewrite(expr)) for sym, expr in block.inner]]


def implicit_derivative(r_y, r_z: np.ndarray) -> np.ndarray:
    """dy/dz = -r_y^{-1} r_z; r_y dense or sparse, r_z one column per z."""
    if scipy.sparse.issparse(r_y):
        solved = scipy.sparse.linalg.spsolve(scipy.sparse.csc_matrix(r_y),
                                             scipy.sparse.csc_matrix(r_z))
        solved = solved.toarray() if scipy.sparse.issparse(solved) else solved
        return -np.asarray(solved).reshape(r_z.shape)
    return -np.linalg.solve(r_y, r_z)


class _Function:
    """A lambdified function of some entries of the chain's value vector."""

    def __init__(self, exprs: list[sympy.Expr], names: dict[sympy.Symbol, sympy.Symbol],
                 index: dict[sympy.Symbol, int], statements: Assignments = ()):
        assigned = {sym for sym, _ in statements}
        read = set().union(*(e.free_symbols for e in exprs),
                           *(e.free_symbols for _, e in statements)) - assigned
        arguments = sorted(read & index.keys(), key=index.__getitem__)
        self.reads = np.array([index[s] for s in arguments], dtype=int)
        renamed = [(names[s], e.xreplace(names)) for s, e in statements]
        self._call = sympy.lambdify([names[s] for s in arguments],
                                    [e.xreplace(names) for e in exprs], "numpy",
                                    cse=lambda results: (renamed, results))

    def __call__(self, w: np.ndarray) -> list[float]:
        return self._call(*w[self.reads])


class Chain:
    """Steps in evaluation order over a value vector: the `known` values first (set by the
    caller), then the unknowns of every step in order."""

    def __init__(self, steps: list[Step], known: list[sympy.Symbol]):
        steps = _one_operation_each(steps)
        self.steps = steps
        unknowns = [u for step in steps for u in _unknowns(step)]
        self.symbols = [*known, *unknowns]
        self.index = {sym: i for i, sym in enumerate(self.symbols)}
        self.n_known = len(known)
        names = {sym: sympy.Symbol(f"w{i}") for i, sym in enumerate(self.symbols)}
        self._evaluators = [self._evaluator(step, names) for step in steps]
        self._names = names
        self._switches: Callable[[np.ndarray], list[float]] | None = None
        self._conditions: list[sympy.core.relational.Relational] = []
        self._solved_at: np.ndarray | None = None
        """The last known values where every block was solved."""
        self._residuals = [r for step in steps for r in _residuals(step)]
        rows, cols, partials = self._partials()
        self._rows, self._cols = np.array(rows, dtype=int), np.array(cols, dtype=int)
        self._partial_values = self.function(partials)

    def function(self, exprs: list[sympy.Expr]) -> Callable[[np.ndarray], list[float]]:
        """`exprs` (of the chain's symbols) at a value vector."""
        return _Function(exprs, self._names, self.index)

    # -- values --------------------------------------------------------------------------
    def values(self, known: np.ndarray, strict: bool = True) -> np.ndarray:
        """The whole value vector from the known values. A block that cannot be solved
        there from its guesses is solved again by continuation from the last known values
        where it was; failing that it raises its error, or (strict=False) leaves NaN, for a
        caller that searches."""
        w, failure = self._evaluated(known)
        if failure is not None and self._solved_at is not None:
            w, failure = self._continued(self._solved_at, known)
        if failure is None:
            self._solved_at = known.copy()
        elif strict:
            raise failure
        return w

    def _evaluated(self, known: np.ndarray) -> tuple[np.ndarray, DyncoError | None]:
        w = np.zeros(len(self.symbols))
        w[:self.n_known] = known
        first = None
        with np.errstate(all="ignore"):  # a kink's infinite slope is handled by the caller
            for evaluate in self._evaluators:
                failure = evaluate(w)
                first = first or failure
        return w, first

    def _continued(self, start: np.ndarray, end: np.ndarray
                   ) -> tuple[np.ndarray, DyncoError | None]:
        """The values at `end` reached in ever smaller steps from `start`, each block's
        Newton iteration starting from its solution at the step before: a nonlinear loop's
        guess may lie outside its domain far from the point it was written for (the
        pressure between two orifices above the supply)."""
        for pieces in _CONTINUATION_PIECES:
            for fraction in np.linspace(0.0, 1.0, pieces + 1)[1:]:
                w, failure = self._evaluated(start + fraction * (end - start))
                if failure is not None:
                    break
            if failure is None:
                return w, None
        return w, failure

    def _evaluator(self, step: Step, names) -> Callable[[np.ndarray], None]:
        if isinstance(step, ResidualBlock):
            return _BlockSolver(step, names, self.index)
        targets = np.array([self.index[s] for s, _ in step], dtype=int)
        run = _Function([s for s, _ in step], names, self.index, statements=step)

        def assign(w: np.ndarray) -> None:
            w[targets] = run(w)
        return assign

    # -- derivatives ---------------------------------------------------------------------
    def _partials(self) -> tuple[list[int], list[int], list[sympy.Expr]]:
        """Every nonzero entry of dR/dw: R holds one residual per unknown, y - e(z) for an
        assignment, the block's residuals for a residual block."""
        rows, cols, partials = [], [], []
        for row, residual in enumerate(self._residuals):
            for sym in sorted(residual.free_symbols & self.index.keys(),
                              key=self.index.__getitem__):
                rows.append(row)
                cols.append(self.index[sym])
                partials.append(_partial(residual, sym))
        return rows, cols, partials

    def derivatives(self, w: np.ndarray, of: list[sympy.Symbol], wrt: list[sympy.Symbol],
                    mean_at_switches: bool = False) -> np.ndarray:
        """d(of)/d(wrt) at the value vector `w`: of are unknowns or known values, wrt known
        values; one sparse solve dy/dz = -R_y^{-1} R_z over the whole chain. Where a partial
        derivative is not finite (sqrt or a quotient at a removable zero: a kink), central
        differences of the chain instead, the mean of the two slopes, as the simulation's
        difference Jacobian takes it; with `mean_at_switches` also on the switching
        surface of an if_else (where sympy's derivative is the one branch's)."""
        n = len(self.symbols)
        columns = [self.index[z] for z in wrt]
        rows = [self.index[s] for s in of]
        with np.errstate(all="ignore"):
            entries = np.array(self._partial_values(w), dtype=float)
        if not np.all(np.isfinite(entries)) or (mean_at_switches and self._on_switch(w)):
            return self._differences(w, rows, columns)
        matrix = scipy.sparse.csr_matrix((entries, (self._rows, self._cols)),
                                         shape=(n - self.n_known, n))
        if n == self.n_known or not columns:
            dy = np.zeros((n - self.n_known, len(columns)))
        else:
            dy = implicit_derivative(matrix[:, self.n_known:], matrix[:, columns].toarray())
        total = np.vstack([np.eye(self.n_known)[:, columns], dy])
        return total[rows, :] + 0.0  # no negative zeros in the report

    def _on_switch(self, w: np.ndarray) -> bool:
        return bool(self.switches_at(w))

    def switches_at(self, w: np.ndarray) -> list[str]:
        """The conditions of the switches (if_else, min, max, ...) whose two sides are equal
        at `w`: the point lies on their switching surfaces."""
        if self._switches is None:
            self._conditions = sorted({c for r in self._residuals
                                       for c in r.atoms(sympy.core.relational.Relational)},
                                      key=str)
            self._switches = self.function([side for c in self._conditions
                                            for side in (c.lhs, c.rhs)])
        sides = np.array(self._switches(w), dtype=float).reshape(-1, 2)
        on = np.abs(sides[:, 0] - sides[:, 1]) <= \
            _SWITCH_TOLERANCE * np.abs(sides).max(axis=1, initial=0.0)
        return [expression_text(c) for c, hit in zip(self._conditions, on) if hit]

    def _differences(self, w: np.ndarray, rows: list[int], columns: list[int]) -> np.ndarray:
        known = w[:self.n_known]
        total = np.zeros((len(rows), len(columns)))
        for j, column in enumerate(columns):
            step = _RELATIVE_STEP * max(abs(known[column]), 1.0)
            plus, minus = known.copy(), known.copy()
            plus[column] += step
            minus[column] -= step
            total[:, j] = (self.values(plus, strict=False)[rows] -
                           self.values(minus, strict=False)[rows]) / (2 * step)
        return total


class _BlockSolver:
    """Newton's method on one residual block (one step when it is linear)."""

    def __init__(self, block: ResidualBlock, names, index: dict[sympy.Symbol, int]):
        self.block = block
        self.targets = np.array([index[u] for u in block.unknowns], dtype=int)
        slope = [_partial(r, u) for r in block.residuals for u in block.unknowns]
        self.residuals = _Function(block.residuals, names, index)
        self.slope = _Function(slope, names, index)
        self.guess = _Function(block.guess, names, index) if block.guess else None
        self.n = len(block.unknowns)
        self.last: np.ndarray | None = None

    def __call__(self, w: np.ndarray) -> DyncoError | None:
        """Solve the block into w from the last solution, as the run time does, else from
        the block's first guess, else from zero; on failure NaN there, and the error."""
        first = np.array(self.guess(w), dtype=float) if self.guess else 0.0
        failures = []
        for guess in ([self.last] if self.last is not None else []) + [first, 0.0]:
            w[self.targets] = guess
            failures.append(self._newton(w))
            if failures[-1] is None:
                self.last = w[self.targets].copy()
                return None
        return failures[-2]  # the one from the block's own guess

    def _newton(self, w: np.ndarray) -> DyncoError | None:
        r = self._residuals(w)
        if not np.all(np.isfinite(r)):
            at = ", ".join(f"{u.name} = {v:.6g}" for u, v in zip(self.block.unknowns,
                                                                   w[self.targets]))
            return self._failed(w, f"has no value at the guess {at} (a root or logarithm "
                                "of a negative number, or a division by zero there)")
        for _ in range(1 if self.block.linear else _NEWTON_STEPS):
            r_y = np.array(self.slope(w), dtype=float).reshape(self.n, self.n)
            try:
                step = np.linalg.solve(r_y, -r)
            except np.linalg.LinAlgError:
                return self._failed(w, "is singular at this point")
            if self.block.linear:
                w[self.targets] += step
                return None
            step, r = self._damped(w, step, r)
            if _small(step, w[self.targets]):
                return None
        return self._failed(w, f"was not solved in {_NEWTON_STEPS} Newton steps")

    def _residuals(self, w: np.ndarray) -> np.ndarray:
        return np.array(self.residuals(w), dtype=float)

    def _damped(self, w: np.ndarray, step: np.ndarray, r: np.ndarray
                ) -> tuple[np.ndarray, np.ndarray]:
        """The longest of step, step/2, ... that keeps the residuals finite and lowers their
        norm; w holds the iterate it leads to."""
        before, start = np.linalg.norm(r), w[self.targets].copy()
        for _ in range(_HALVINGS):
            w[self.targets] = start + step
            after = self._residuals(w)
            if np.all(np.isfinite(after)) and np.linalg.norm(after) < before:
                break
            step = step / 2
        return step, after

    def _failed(self, w: np.ndarray, what: str) -> DyncoError:
        w[self.targets] = np.nan
        return DyncoError(f"{self.block.label}: the system for "
                          f"{', '.join(u.name for u in self.block.unknowns)} {what}",
                          self.block.loc, "check the parameters and the operating point")


def _one_operation_each(steps: list[Step]) -> list[Step]:
    """The steps with every compound subexpression an assignment of its own (once, where
    it is first needed): a partial derivative of one operation is cheap, one of a
    multibody model's big expressions is not. A block's terms that hold its own unknowns
    stay inside it."""
    names = sympy.numbered_symbols("dy_s", real=True)
    known: dict[sympy.Basic, sympy.Symbol] = {}
    split: list[Step] = []
    for step in steps:
        operations: Assignments = []
        if isinstance(step, ResidualBlock):
            keep = set(step.unknowns)
            residuals = [_operations(r, keep, known, operations, names) for r in step.residuals]
            split += [operations] if operations else []
            split.append(dataclasses.replace(step, residuals=residuals))
            continue
        for sym, expr in step:
            operations.append((sym, _operations(expr, set(), known, operations, names)))
        split.append(operations)
    return split


def _operations(expr: sympy.Basic, keep: set[sympy.Symbol], known: dict, out: Assignments,
                names, top: bool = True) -> sympy.Basic:
    """`expr` as one operation on symbols, its compound arguments appended to `out` (each
    once; `known` maps those already assigned)."""
    if expr.is_Atom:
        return expr
    if expr in known:
        return known[expr]
    rebuilt = expr.func(*[_operations(a, keep, known, out, names, False) for a in expr.args])
    if top or not isinstance(expr, sympy.Expr) or rebuilt.free_symbols & keep:
        return rebuilt
    known[expr] = name = next(names)
    out.append((name, rebuilt))
    return name


def _partial(expr: sympy.Expr, sym: sympy.Symbol) -> sympy.Expr:
    """d expr / d sym, a sum or product differentiated only in the terms that hold sym
    (sympy's diff differentiates every term: quadratic in a long sum's length)."""
    if isinstance(expr, sympy.Add):
        return sympy.Add(*[_partial(term, sym) for term in expr.args
                           if sym in term.free_symbols])
    if isinstance(expr, sympy.Mul):  # the product rule, on the factors that hold sym
        factors = expr.args
        return sympy.Add(*[sympy.Mul(*factors[:k], _partial(factor, sym), *factors[k + 1:])
                           for k, factor in enumerate(factors) if sym in factor.free_symbols])
    if expr == sym:
        return sympy.Integer(1)
    if isinstance(expr, sympy.Pow) and sym not in expr.exp.free_symbols:
        return expr.exp * expr.base ** (expr.exp - 1) * _partial(expr.base, sym)
    return sympy.diff(expr, sym)


def _small(step: np.ndarray, y: np.ndarray) -> bool:
    return bool(np.all(np.abs(step) <= _NEWTON_TOLERANCE * np.maximum(np.abs(y), 1.0)))


def _residuals(step: Step) -> list[sympy.Expr]:
    """One residual per unknown: y - e for an assignment."""
    return step.residuals if isinstance(step, ResidualBlock) else [y - e for y, e in step]


def _unknowns(step: Step) -> list[sympy.Symbol]:
    return step.unknowns if isinstance(step, ResidualBlock) else [s for s, _ in step]
