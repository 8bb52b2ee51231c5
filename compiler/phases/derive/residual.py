"""The residual form for IDA: F(t, x, x') and its analytic Jacobian dF/dx + cj dF/dx'."""
from __future__ import annotations

import sympy

from dynco.compiler.ir.code import CodeBlock, DerivedModel, ImplicitCode
from dynco.compiler.ir.system import OdeSystem
from dynco.compiler.phases.derive.cse import shared_subexpressions
from dynco.compiler.phases.derive.layout import storage_layout
from dynco.compiler.phases.derive.regular import regular_derivative
from dynco.compiler.phases.derive.sparsity import Nonzero, jacobian_code
from dynco.dsl.expr import symbol

CJ = symbol("dy_cj")
"""IDA's cj, the scalar of the BDF formula in the iteration matrix."""


def residual_model(ode: OdeSystem, recorded: list[tuple[str, sympy.Expr]],
                   units: list[str | None], discrete: list[str],
                   residuals: list[sympy.Expr]) -> DerivedModel:
    """Residuals, Jacobian, guesses and recorded columns in the unknowns; `discrete`: the
    discrete slots' names, `residuals`: the system's, its switches frozen where events
    locate them (derive/switching.py)."""
    dae = ode.implicit
    n = len(dae.unknowns)
    n_free = sum(1 for p in ode.parameters if p.free)
    return DerivedModel(
        name=ode.name, doc=ode.doc, loc=ode.loc, states=ode.states, parameters=ode.parameters,
        n_free=n_free, column_names=[name for name, _ in recorded],
        n_outputs=len(ode.outputs),
        dependent=[(i, p.value) for i, p in enumerate(ode.parameters) if i >= n_free],
        start=shared_subexpressions(list(enumerate(dae.guesses))),
        rhs=CodeBlock([], []), jacobian=CodeBlock([], []),
        columns=shared_subexpressions(
            [(i, e.xreplace(dae.definitions)) for i, (_, e) in enumerate(recorded)]),
        experiment=ode.experiment,
        layout=storage_layout([u.name for u in dae.unknowns], ode.parameters, n_free, discrete,
                              None, [name for name, _ in recorded], dae.derivatives),
        column_units=units,
        implicit=ImplicitCode(len(dae.derivatives),
                              shared_subexpressions(list(enumerate(residuals))),
                              *jacobian_code(n, _jacobian(dae, residuals, n)), dae.declared,
                              dae.reduced))


def _jacobian(dae, residuals: list[sympy.Expr], n: int) -> list[Nonzero]:
    """The nonzero entries of dF/dx + cj dF/dx'."""
    columns = {u: j for j, u in enumerate(dae.unknowns)}
    columns_prime = {d: j for j, d in enumerate(dae.derivatives)}
    entries: dict[int, sympy.Expr] = {}
    for row, residual in enumerate(residuals):
        for sym in residual.free_symbols:
            for column_of, factor in ((columns, 1), (columns_prime, CJ)):
                if sym in column_of:
                    slot = row + n * column_of[sym]
                    partial = regular_derivative(sympy.diff(residual, sym))
                    entries[slot] = entries.get(slot, 0) + factor * partial
    return [(*reversed(divmod(slot, n)), e) for slot, e in entries.items() if e != 0]
