"""The one linearisation: df/dx, df/du, dh/dx, dh/du.

The analyses' closed loop: symbolic where every block is explicit; where some block is
solved numerically (a linear system M z' = Q, a torn block) by implicit differentiation
of the blocks at the point (compiler.analysis.implicit), symbolic only in the partial
derivatives. Derived models: their analytic Jacobian; models that solve linear systems at
run time (multibody) have none in closed form (compiler.phases.derive.program), so their
program's steps are differentiated implicitly at the point, like the closed loop's
blocks; a kink (a damper's rate switching at zero speed) is linearised with the mean of
its two slopes.
"""
from __future__ import annotations

from typing import Callable, Iterator

import numpy as np
import sympy

from dynco.compiler.analysis.evaluate import evaluate
from dynco.compiler.analysis.implicit import Chain, Step, linear_system_block, torn_block
from dynco.compiler.analysis.system import ClosedLoop, output_symbol
from dynco.compiler.ir.code import DerivedModel, NewtonStep, SolveStep
from dynco.compiler.ir.layout import KINDS, WORK
from dynco.compiler.ir.system import derivative_symbol
from dynco.dsl.expr import TIME, symbol



def state_matrix(loop: ClosedLoop) -> sympy.Matrix:
    """df/dx of the closed loop in states, inputs, time and free parameters."""
    return sympy.Matrix(loop.rhs).jacobian(loop.states)


def jacobians(loop: ClosedLoop) -> dict[str, sympy.Matrix]:
    """A, B, C, D as functions of states, inputs, time and free parameters."""
    f = sympy.Matrix(loop.rhs)
    h = sympy.Matrix([expr for _, expr in loop.outputs])
    x, u = loop.states, loop.inputs
    return {"A": state_matrix(loop), "B": _jacobian(f, u), "C": _jacobian(h, x),
            "D": _jacobian(h, u)}


def numeric_jacobians(loop: ClosedLoop, point: dict[sympy.Symbol, float]
                      ) -> dict[str, np.ndarray]:
    """A, B, C, D at `point` (states, inputs, parameters, time), by implicit
    differentiation of the loop's blocks; on a kink or a switching surface the mean of the
    two slopes, as the simulation's difference Jacobian."""
    chain = loop.chain
    w = chain.values(known_values(loop, point))
    derivatives = [derivative_symbol(s.name) for s in loop.ode.states]
    outputs = [output_symbol(name) for name in loop.output_names]
    total = chain.derivatives(w, derivatives + outputs, loop.states + loop.inputs,
                              mean_at_switches=True)
    n, m = len(derivatives), len(loop.states)
    return {"A": total[:n, :m], "B": total[:n, m:], "C": total[n:, :m], "D": total[n:, m:]}


def averaged_switches(loop: ClosedLoop, point: dict[sympy.Symbol, float]) -> list[str]:
    """The switches on whose surface `point` lies, whose two slopes numeric_jacobians
    averaged (their conditions, as text); none where the loop is explicit (its symbolic
    derivative takes the branch whose condition holds)."""
    if not loop.implicit:
        return []
    chain = loop.chain
    return chain.switches_at(chain.values(known_values(loop, point)))


def known_values(loop: ClosedLoop, point: dict[sympy.Symbol, float]) -> np.ndarray:
    """The known values of the loop's chain (states, inputs, parameters, time) at `point`."""
    chain = loop.chain
    return np.array([point[s] for s in chain.symbols[:chain.n_known]], dtype=float)


def state_matrix_function(loop: ClosedLoop) -> Callable[[dict[sympy.Symbol, float]], np.ndarray]:
    """df/dx at a point (states, inputs, parameters, time), compiled once for many points."""
    if loop.implicit:
        return lambda point: numeric_jacobians(loop, point)["A"]
    general = state_matrix(loop)
    args = [*loop.states, *loop.inputs, *loop.values.keys(), TIME]
    dummies = sympy.symbols(f"a0:{len(args)}")
    evaluate = sympy.lambdify([dummies], general.xreplace(dict(zip(args, dummies))).tolist(),
                              "numpy")
    return lambda point: np.array(evaluate([point.get(a, 0.0) for a in args]),
                                  dtype=float).reshape(general.shape)


def _jacobian(f: sympy.Matrix, wrt: list[sympy.Symbol]) -> sympy.Matrix:
    return f.jacobian(wrt) if wrt and f.rows else sympy.zeros(f.rows, len(wrt))


def model_jacobian(model: DerivedModel, values: dict[sympy.Symbol, sympy.Expr]) -> np.ndarray:
    """df/dx of a derived model at `values` (time, parameters, inputs, discrete states,
    states): its analytic Jacobian, or for a program (linear systems, torn loops) the
    program's steps differentiated implicitly at the point."""
    if model.program is not None:
        return program_jacobian(model, values)
    n = len(model.states)
    matrix = np.zeros((n, n))
    for slot, value in evaluate(model.jacobian, values).items():
        matrix[slot % n, slot // n] = value
    return matrix


def program_jacobian(model: DerivedModel, values: dict[sympy.Symbol, sympy.Expr]
                     ) -> np.ndarray:
    """df/dx of a program model by implicit differentiation of its steps (as residual
    blocks of compiler.analysis.implicit) at `values`; at a kink or on the switching
    surface of an if_else the mean of its slopes, as the simulation's difference Jacobian."""
    known = [symbol(name) for kind in KINDS for name in model.layout.names[kind]] + [TIME]
    chain = Chain(_program_steps(model), known)
    w = chain.values(np.array([float(values[s]) for s in known]))
    states = [symbol(s.name) for s in model.states]
    return chain.derivatives(w, _rates(len(states)), states, mean_at_switches=True)


def _program_steps(model: DerivedModel) -> list[Step]:
    """The program's steps over symbols (a value slot as the symbol it holds), then the
    right-hand side as assignments of the rates."""
    work = {slot.index: sym for sym, slot in model.layout.slots.items() if slot.kind == WORK}
    unique = sympy.numbered_symbols("program temporary ", real=True)

    steps: list[Step] = []
    for step in model.program.steps:
        if isinstance(step, SolveStep):
            steps.append(linear_system_block(step.system, _same))
        elif isinstance(step, NewtonStep):
            steps += torn_block(step.block, _same)
        else:
            steps.append(_assignments(step.statements, work, unique))
    rates = _rates(len(model.states))
    steps.append(_assignments([*model.rhs.temporaries, *model.rhs.results],
                              dict(enumerate(rates)), unique))
    return steps


def _assignments(statements: list[tuple[sympy.Symbol | int, sympy.Expr]],
                 slots: dict[int, sympy.Symbol], unique: Iterator[sympy.Symbol]
                 ) -> list[tuple[sympy.Symbol, sympy.Expr]]:
    """Slots as the symbols they hold; the statements' shared temporaries (named afresh in
    every step) under `unique` names, those that are conditions inlined where read."""
    local: dict[sympy.Symbol, sympy.Basic] = {}
    numbers = []
    for target, value in statements:
        value = value.xreplace(local)
        if isinstance(target, int):
            numbers.append((slots[target], value))
        elif isinstance(value, sympy.Expr):
            local[target] = next(unique)
            numbers.append((local[target], value))
        else:
            local[target] = value
    return numbers


def _rates(n: int) -> list[sympy.Symbol]:
    """The chain's names of x'[i]: a program already holds der(x) for solved states."""
    return [sympy.Symbol(f"rate {i}", real=True) for i in range(n)]


def _same(expr: sympy.Expr) -> sympy.Expr:
    return expr
