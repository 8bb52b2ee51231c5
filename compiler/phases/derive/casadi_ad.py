"""The right-hand side, its sparse Jacobian and the recorded columns through CasADi: the
derivation path of large models.

The sympy path substitutes every assignment into the derivatives, differentiates each
entry and shares subexpressions over the whole system, which grows faster than linearly.
Here the assignments are built once, in evaluation order, as CasADi SX expressions (no
substitution: an assigned symbol is the node built for it), CasADi's algorithmic
differentiation gives the Jacobian's structural nonzeros, and each function's algorithm,
one operation per instruction, is read back into a CodeBlock: a value used more than once
becomes a shared temporary, one used once stays inline. The printer and every target see
the same IR as from the sympy path.
"""
from __future__ import annotations

from collections import Counter
from typing import Callable

import casadi
import sympy

from dynco.compiler.ir.code import CodeBlock
from dynco.compiler.ir.system import OdeSystem
from dynco.dsl.expr import symbol


class Unsupported(Exception):
    """An expression this path cannot build in CasADi (the sympy path takes the model)."""


def casadi_blocks(ode: OdeSystem, recorded: list[tuple[str, sympy.Expr]],
                  extra: list[sympy.Expr] = ()
                  ) -> tuple[CodeBlock, CodeBlock, CodeBlock, CodeBlock] | None:
    """rhs, the Jacobian's nonzeros (slots row + n * col), the recorded columns and the
    `extra` expressions (slot i: extra[i], e.g. event indicators), or None when an
    expression has no CasADi counterpart."""
    to_sx = _ToSX()
    states = [to_sx.leaf(symbol(s.name)) for s in ode.states]
    try:
        for sym, expr in ode.assignments:
            to_sx.assigned[sym] = to_sx(expr)
        f = casadi.vertcat(*[to_sx(d) for d in ode.derivatives])
        columns = [to_sx(e) for _, e in recorded]
        others = [to_sx(e) for e in extra]
    except Unsupported:
        return None
    jacobian = casadi.jacobian(f, casadi.vertcat(*states))
    rows, cols = jacobian.sparsity().get_triplet()
    n = len(states)
    entries = [(row + n * col, value) for row, col, value
               in zip(rows, cols, jacobian.nonzeros()) if not value.is_zero()]
    return (to_sx.block(list(enumerate(casadi.vertsplit(f)))),
            to_sx.block(entries), to_sx.block(list(enumerate(columns))),
            to_sx.block(list(enumerate(others))))


_UNARY: dict[type, Callable] = {
    sympy.sin: casadi.sin, sympy.cos: casadi.cos, sympy.tan: casadi.tan,
    sympy.asin: casadi.asin, sympy.acos: casadi.acos, sympy.atan: casadi.atan,
    sympy.sinh: casadi.sinh, sympy.cosh: casadi.cosh, sympy.tanh: casadi.tanh,
    sympy.exp: casadi.exp, sympy.log: casadi.log, sympy.Abs: casadi.fabs,
    sympy.sign: casadi.sign, sympy.floor: casadi.floor, sympy.ceiling: casadi.ceil,
}
_RELATIONS: dict[type, Callable] = {
    sympy.StrictLessThan: lambda a, b: a < b, sympy.LessThan: lambda a, b: a <= b,
    sympy.StrictGreaterThan: lambda a, b: a > b, sympy.GreaterThan: lambda a, b: a >= b,
    sympy.Equality: lambda a, b: a == b, sympy.Unequality: lambda a, b: a != b,
}


class _ToSX:
    """sympy -> SX, each distinct subexpression built once; and SX -> CodeBlock."""

    def __init__(self):
        self.assigned: dict[sympy.Symbol, casadi.SX] = {}
        self._leaves: dict[sympy.Symbol, casadi.SX] = {}
        self._built: dict[sympy.Basic, casadi.SX] = {}

    def leaf(self, sym: sympy.Symbol) -> casadi.SX:
        """The SX symbol of a value the generated code reads (t, x, p, u)."""
        if sym not in self._leaves:
            self._leaves[sym] = casadi.SX.sym(sym.name)
        return self._leaves[sym]

    def __call__(self, expr: sympy.Basic) -> casadi.SX:
        built = self._built.get(expr)
        if built is None:
            built = self._built[expr] = self._build(expr)
        return built

    def _build(self, expr: sympy.Basic) -> casadi.SX:
        if expr.is_Symbol:
            return self.assigned[expr] if expr in self.assigned else self.leaf(expr)
        if expr.is_Number or expr.is_NumberSymbol:
            return casadi.SX(float(expr))
        if isinstance(expr, sympy.Piecewise):
            return self._piecewise(expr)
        args = [self(a) for a in expr.args]
        if expr.is_Add:
            return _fold(args, lambda a, b: a + b)
        if expr.is_Mul:
            return _fold(args, lambda a, b: a * b)
        if expr.is_Pow:
            return _power(expr, args)
        if expr.func in _UNARY:
            return _UNARY[expr.func](args[0])
        if expr.func in _RELATIONS:
            return _RELATIONS[expr.func](*args)
        if isinstance(expr, (sympy.Min, sympy.Max)):
            return _fold(args, casadi.fmin if isinstance(expr, sympy.Min) else casadi.fmax)
        if isinstance(expr, sympy.atan2):
            return casadi.atan2(*args)
        if isinstance(expr, (sympy.And, sympy.Or)):
            return _fold(args, casadi.logic_and if isinstance(expr, sympy.And)
                         else casadi.logic_or)
        if isinstance(expr, sympy.Not):
            return casadi.logic_not(args[0])
        if expr in (sympy.true, sympy.false):
            return casadi.SX(float(bool(expr)))
        raise Unsupported(expr.func)

    def _piecewise(self, expr: sympy.Piecewise) -> casadi.SX:
        """The first branch whose condition holds, as nested if_else from the last."""
        value = None
        for branch, condition in reversed(expr.args):
            if condition == sympy.true:
                value = self(branch)
            elif value is None:
                raise Unsupported("a Piecewise without a default")
            else:
                value = casadi.if_else(self(condition), self(branch), value)
        return value

    def block(self, results: list[tuple[int, casadi.SX]]) -> CodeBlock:
        """The function of `results` over the leaves, its algorithm as a CodeBlock."""
        if not results:
            return CodeBlock([], [])
        leaves = list(self._leaves)
        shared = casadi.cse(casadi.vertcat(*[value for _, value in results]))
        function = casadi.Function("f", [casadi.vertcat(*self._leaves.values())], [shared])
        return _Algorithm(function, leaves).code_block([slot for slot, _ in results])


def _fold(args: list[casadi.SX], operation) -> casadi.SX:
    value = args[0]
    for arg in args[1:]:
        value = operation(value, arg)
    return value


def _power(expr: sympy.Pow, args: list[casadi.SX]) -> casadi.SX:
    base, exponent = args
    if expr.exp == sympy.Rational(1, 2):
        return casadi.sqrt(base)
    if expr.exp == -1:
        return 1 / base
    return base ** exponent


_LOGICAL = (sympy.core.relational.Relational, sympy.logic.boolalg.BooleanFunction,
            sympy.logic.boolalg.BooleanAtom)
"""What a comparison or a logical operation reads back as (a Symbol is a Boolean too)."""


def _number(value: sympy.Basic) -> sympy.Expr:
    """A comparison used as a number is 1 or 0."""
    return sympy.Piecewise((1, value), (0, True)) if isinstance(value, _LOGICAL) else value


def _condition(value: sympy.Basic) -> sympy.Basic:
    """A number used as a condition holds where it is not zero."""
    return value if isinstance(value, _LOGICAL) else sympy.Ne(value, 0)


# Add(a, b, evaluate=False) is Add._from_args((a, b)) after sympifying its arguments and
# looking the call up in sympy's cache: half of reading the algorithm back at 5000
# equations, for arguments that are sympy expressions already.
def _add(a, b):
    return sympy.Add._from_args((a, b))


def _mul(a, b):
    return sympy.Mul._from_args((a, b))


def _pow(a, b):
    return sympy.Pow(a, b, evaluate=False)


def _call(function) -> Callable:
    return lambda *args: function(*args, evaluate=False)


_ARITHMETIC: dict[int, Callable] = {
    casadi.OP_ADD: _add, casadi.OP_SUB: lambda a, b: _add(a, _mul(_MINUS_ONE, b)),
    casadi.OP_MUL: _mul, casadi.OP_DIV: lambda a, b: _mul(a, _pow(b, _MINUS_ONE)),
    casadi.OP_NEG: lambda a: _mul(_MINUS_ONE, a), casadi.OP_SQ: lambda a: _pow(a, sympy.Integer(2)),
    casadi.OP_TWICE: lambda a: _mul(sympy.Integer(2), a),
    casadi.OP_INV: lambda a: _pow(a, _MINUS_ONE), casadi.OP_SQRT: lambda a: _pow(a, sympy.S.Half),
    casadi.OP_CONSTPOW: _pow, casadi.OP_POW: _pow,
    **{op: _call(function) for op, function in (
        (casadi.OP_EXP, sympy.exp), (casadi.OP_LOG, sympy.log), (casadi.OP_SIN, sympy.sin),
        (casadi.OP_COS, sympy.cos), (casadi.OP_TAN, sympy.tan), (casadi.OP_ASIN, sympy.asin),
        (casadi.OP_ACOS, sympy.acos), (casadi.OP_ATAN, sympy.atan), (casadi.OP_SINH, sympy.sinh),
        (casadi.OP_COSH, sympy.cosh), (casadi.OP_TANH, sympy.tanh), (casadi.OP_FABS, sympy.Abs),
        (casadi.OP_SIGN, sympy.sign), (casadi.OP_FLOOR, sympy.floor),
        (casadi.OP_CEIL, sympy.ceiling), (casadi.OP_FMIN, sympy.Min), (casadi.OP_FMAX, sympy.Max),
        (casadi.OP_ATAN2, sympy.atan2))},
}
_LOGIC: dict[int, Callable] = {
    casadi.OP_LT: _call(sympy.StrictLessThan), casadi.OP_LE: _call(sympy.LessThan),
    casadi.OP_EQ: _call(sympy.Eq), casadi.OP_NE: _call(sympy.Ne),
    casadi.OP_AND: lambda a, b: sympy.And(_condition(a), _condition(b), evaluate=False),
    casadi.OP_OR: lambda a, b: sympy.Or(_condition(a), _condition(b), evaluate=False),
    casadi.OP_NOT: lambda a: sympy.Not(_condition(a), evaluate=False),
    casadi.OP_IF_ELSE_ZERO: lambda c, a: sympy.Piecewise((a, _condition(c)), (0, True),
                                                         evaluate=False),
}
_MINUS_ONE = sympy.Integer(-1)


class _Algorithm:
    """A CasADi SX function's instructions read back as sympy: one work value each."""

    def __init__(self, function: casadi.Function, leaves: list[sympy.Symbol]):
        self.function = function
        self.leaves = leaves
        self.instructions = [(k, function.instruction_id(k), function.instruction_input(k),
                              function.instruction_output(k))
                             for k in range(function.n_instructions())]
        self.uses = self._count_uses()

    def _count_uses(self) -> Counter:
        """How many instructions read each instruction's result."""
        producer: dict[int, int] = {}
        uses: Counter = Counter()
        for k, op, inputs, outputs in self.instructions:
            if op != casadi.OP_INPUT:
                uses.update(producer[w] for w in (inputs[:1] if op == casadi.OP_OUTPUT
                                                  else inputs))
            if op != casadi.OP_OUTPUT:
                producer[outputs[0]] = k
        return uses

    def code_block(self, slots: list[int]) -> CodeBlock:
        work: dict[int, sympy.Basic] = {}
        temporaries: list[tuple[sympy.Symbol, sympy.Expr]] = []
        results: list[tuple[int, sympy.Expr]] = []
        for k, op, inputs, outputs in self.instructions:
            if op == casadi.OP_OUTPUT:
                results.append((slots[outputs[1]], _number(work[inputs[0]])))
                continue
            value = self._value(k, op, inputs, work)
            if self.uses[k] > 1 and not value.is_Atom and not isinstance(value, _LOGICAL):
                temp = _temporary(len(temporaries))
                temporaries.append((temp, value))
                value = temp
            work[outputs[0]] = value
        return CodeBlock(temporaries, results, in_order=True)

    def _value(self, k: int, op: int, inputs: list[int], work: dict[int, sympy.Basic]
               ) -> sympy.Basic:
        if op == casadi.OP_INPUT:
            return self.leaves[inputs[1]]
        if op == casadi.OP_CONST:
            return _constant(self.function.instruction_constant(k))
        args = [work[w] for w in inputs]
        if op in _LOGIC:
            return _LOGIC[op](*args)
        if op in _ARITHMETIC:
            return _ARITHMETIC[op](*[_number(a) for a in args])
        raise ValueError(f"CasADi operation {op} has no C in dynco")


_TEMPORARIES: list[sympy.Symbol] = []
"""dy_t0, dy_t1, ...: made once for every block (a real Symbol costs 70 us to make)."""


def _temporary(k: int) -> sympy.Symbol:
    while len(_TEMPORARIES) <= k:
        _TEMPORARIES.append(sympy.Symbol(f"dy_t{len(_TEMPORARIES)}", real=True))
    return _TEMPORARIES[k]


def _constant(value: float) -> sympy.Number:
    """Integral constants as integers, so that small powers print as products."""
    return sympy.Integer(int(value)) if value.is_integer() and abs(value) < 2**31 \
        else sympy.Float(value)
