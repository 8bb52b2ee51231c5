"""The one C printer of every target: sympy -> C in a precision, with each model symbol
written as the target stores it (the shared Layout's slot, the target's access)."""
from __future__ import annotations

import re
from collections import Counter
from typing import Callable

import sympy
from sympy.core.function import Application
from sympy.core.mul import _keep_coeff
from sympy.codegen.ast import float32, real
from sympy.printing.c import C99CodePrinter

from dynco.compiler.ir.code import AssignStep, CodeBlock, NewtonStep, Program, SolveStep, Step
from dynco.compiler.ir.layout import Layout, Slot
from dynco.dsl.expr import TIME, noevent, pre

Access = dict[str, tuple[str, Callable[[Slot], str]]]
"""Per layout kind: the C argument that holds it, and how one of its slots is written."""


class CPrinter(C99CodePrinter):
    """C99 in `real` (float: 1.5f, sinf) with exact constants and the target's storage."""

    def __init__(self, layout: Layout, access: Access, real_type: str = "double"):
        super().__init__()
        self.math_macros = {}  # M_SQRT2, M_PI_2 and the like are not C99: print the numbers
        self._slots = layout.slots
        self._access = access
        self.real = real_type
        self._suffix = "f" if real_type == "float" else ""
        self._symbols: dict[sympy.Symbol, str] = {}
        self._functions: dict[tuple, str | None] = {}
        self._read: set[sympy.Symbol] = set()  # the symbols an in-order block printed
        if real_type == "float":
            self.type_aliases = {**self.type_aliases, real: float32}

    def _print_Symbol(self, expr):
        if expr == TIME:
            return "t"
        if expr in self._slots:
            slot = self._slots[expr]
            return self._access[slot.kind][1](slot)
        if not expr.name.startswith("dy_"):  # only dynco's own temporaries are printed as named
            raise ValueError(f"no storage for {expr.name!r} in the generated C")
        return expr.name

    def _print_AppliedUndef(self, expr):
        """pre(x): x just before an event, in the array pre_<x's array>; no other
        undefined function reaches a target."""
        if expr.func != pre:
            raise ValueError(f"no C for {expr.func} in the generated code")
        return "pre_" + self._print_Symbol(expr.args[0])

    def _print_band_noise(self, expr):
        """runtime_c/dy_noise.h's signal, from its five numbers (dsl/noise.py): the band as
        double literals and the sum in double in every precision (the same signal), rounded
        once in a float target."""
        t, seed, low, high, n = expr.args
        band = ", ".join(repr(float(f)) if f.is_number else self._print(f) for f in (low, high))
        call = f"dy_noise({self._print(t)}, {self._print(seed)}, {band}, {self._print(n)})"
        return f"((float){call})" if self.real == "float" else call

    delay_lines = "delay_lines"
    """The C array of the delay lines (runtime_c/dy_delay.h) as the target's functions
    reach it."""

    def _print_delayed(self, expr):
        """Delay line k at t - T (dsl/delays.py), interpolated in double."""
        line, time = (self._print(arg) for arg in expr.args)
        call = f"dy_delay_read({self.delay_lines}, {line}, t - ({time}))"
        return f"((float){call})" if self.real == "float" else call

    def _print_table1(self, expr):
        return self._table_call("dy_table1", expr)

    def _print_table1_slope(self, expr):
        return self._table_call("dy_table1_slope", expr)

    def _print_table2(self, expr):
        return self._table_call("dy_table2_part", expr, 0)

    def _print_table2_dx(self, expr):
        return self._table_call("dy_table2_part", expr, 1)

    def _print_table2_dy(self, expr):
        return self._table_call("dy_table2_part", expr, 2)

    def _print_table2_cubic(self, expr):
        return self._table_call("dy_table2_cubic", expr, 0)

    def _print_table2_cubic_dx(self, expr):
        return self._table_call("dy_table2_cubic", expr, 1)

    def _print_table2_cubic_dy(self, expr):
        return self._table_call("dy_table2_cubic", expr, 2)

    def _table_call(self, function: str, expr, part: int | None = None) -> str:
        """runtime_c/dy_table.h on the table's data (dsl/tables.py): the coordinates, the
        knot counts (one per coordinate), then the data as C99 compound literals in double
        (knots, then the coefficients or the grid's values)."""
        points = [arg for arg in expr.args if not isinstance(arg, sympy.Tuple)]
        data = [arg for arg in expr.args if isinstance(arg, sympy.Tuple)]
        counts = [str(len(knots)) for knots in data[:len(points)]]
        arrays = ["(const double[]){" + ", ".join(repr(float(v)) for v in d) + "}"
                  for d in data]
        args = [self._print(p) for p in points] + counts + arrays
        call = f"{function}({', '.join(args + ([str(part)] if part is not None else []))})"
        return f"((float){call})" if self.real == "float" else call

    def number(self, value: float) -> str:
        return repr(value) + ("f" if self.real == "float" else "")

    def _print_Integer(self, expr):
        value = int(expr)
        # beyond a C int the literal would overflow or change type; the real is what we mean
        return str(value) if abs(value) <= 2**31 - 1 else self.number(float(value))

    def _print_Float(self, expr):
        return self.number(float(expr))

    def _print_Pi(self, expr):
        return self.number(float(sympy.pi))

    def _print_Exp1(self, expr):
        return self.number(float(sympy.E))

    def _print_Pow(self, expr):
        base, exp = expr.args
        if _unrolled(exp):  # gcc keeps pow() for these otherwise
            product = "*".join([self.parenthesize(base, 100)] * abs(int(exp)))
            # parenthesised: Mul prints a denominator z^2 as `/z^2`, which must not become `/z*z`
            return f"({product})" if exp > 0 else f"{self.number(1.0)}/({product})"
        if exp == -1:
            return f"{self.number(1.0)}/{self.parenthesize(base, 100)}"
        return super()._print_Pow(expr)

    def operations(self, exprs: list[sympy.Expr]) -> Counter:
        """What the C printed from `exprs` computes, counted on the expressions as this
        printer writes them: 'add' (binary + and -), 'mul', 'div', 'compare', 'select' (?:)
        and one entry per called function ('sqrtf', 'sin', ...); a unary minus folds into
        its neighbour."""
        counts: Counter = Counter()
        for expr in exprs:
            self._count(expr, counts)
        return +counts  # no kinds counted zero times

    def _count(self, expr: sympy.Basic, counts: Counter) -> None:
        if isinstance(expr, sympy.Rational) and not expr.is_Integer:
            counts["div"] += 1  # printed 1.0/3.0
        if expr.is_Atom:
            return
        if isinstance(expr, sympy.Add):
            counts["add"] += len(expr.args) - 1
        elif isinstance(expr, sympy.Mul):
            return self._count_product(expr, counts)
        elif isinstance(expr, sympy.Pow):
            return self._count_power(expr, counts)
        elif isinstance(expr, sympy.core.relational.Relational):
            counts["compare"] += 1
        elif isinstance(expr, sympy.Piecewise):
            counts["select"] += len(expr.args) - 1  # the last branch is the default
        elif isinstance(expr, sympy.sign):  # ((a > 0) - (a < 0)): a is computed twice
            counts.update({"compare": 2, "add": 1})
            self._count(expr.args[0], counts)
        elif isinstance(expr, noevent):  # printed as its argument
            pass
        elif isinstance(expr, Application):  # sin, fabs, fmin ...
            counts.update(self._calls(self._stand_in(expr)))
        for arg in expr.args:
            self._count(arg, counts)

    def _count_product(self, expr: sympy.Mul, counts: Counter) -> None:
        """As sympy's CodePrinter._print_Mul: the sign folds in, factors with a negative
        rational exponent form the denominator, a/b or a/(b*c)."""
        coefficient, rest = expr.as_coeff_Mul()
        factors = sympy.Mul.make_args(_keep_coeff(-coefficient, rest) if coefficient < 0 else expr)
        numerator, denominator = [], []
        for factor in factors:
            if factor.is_Pow and factor.exp.is_Rational and factor.exp.is_negative:
                denominator.append(sympy.Pow(factor.base, -factor.exp,
                                             evaluate=factor.exp == -1))
            else:
                numerator.append(factor)
        counts["mul"] += max(len(numerator) - 1, 0) + max(len(denominator) - 1, 0)
        counts["div"] += 1 if denominator else 0
        for factor in numerator + denominator:
            self._count(factor, counts)

    def _count_power(self, expr: sympy.Pow, counts: Counter) -> None:
        base, exp = expr.args
        if _unrolled(exp):  # (b*b*b): b is computed each time
            counts["mul"] += abs(int(exp)) - 1
            counts["div"] += 1 if exp < 0 else 0
            for _ in range(abs(int(exp))):
                self._count(base, counts)
            return
        if exp == -1:
            counts["div"] += 1
        else:  # sqrt, cbrt or pow(b, e)
            calls = self._calls(sympy.Pow(sympy.Symbol("dy_0"), exp, evaluate=False))
            counts.update(calls)
            if not {"sqrt", "sqrtf", "cbrt", "cbrtf"} & calls.keys():
                self._count(exp, counts)
        self._count(base, counts)

    def _calls(self, expr: sympy.Basic) -> Counter:
        """The C functions that the printer calls for `expr` itself (fmin nests for more
        arguments; float adds the suffix): its choice, so asked of it, on stand-ins."""
        return Counter(_CALL.findall(self._print(expr)))

    def _stand_in(self, expr: Application) -> sympy.Basic:
        return expr.func(*[sympy.Symbol(f"dy_{i}") for i in range(len(expr.args))],
                         evaluate=False)

    def uses(self, exprs: list[sympy.Expr]) -> dict[str, bool]:
        """uses_<argument>: whether code printed from `exprs` reads t or that argument."""
        return self._uses_of({sym for expr in exprs for sym in expr.free_symbols})

    def _uses_of(self, symbols: set[sympy.Symbol]) -> dict[str, bool]:
        read = {"t" if sym == TIME else self._access[self._slots[sym].kind][0]
                for sym in symbols if sym == TIME or sym in self._slots}
        arguments = ["t", *dict.fromkeys(argument for argument, _ in self._access.values())]
        return {f"uses_{argument}": argument in read for argument in arguments}

    def block(self, block: CodeBlock) -> dict:
        """Temporaries and (slot, value) results printed, and the arguments they read."""
        if not block.in_order:
            return {"temps": [(self._sorted(s), self._sorted(e)) for s, e in block.temporaries],
                    "results": [(slot, self._sorted(e)) for slot, e in block.results],
                    **self.uses([e for _, e in block.temporaries + block.results])}
        sorted_order, self._settings["order"] = self._settings["order"], "none"
        self._read = set()
        try:
            return {"temps": [(self.in_order(s), self.in_order(e)) for s, e in block.temporaries],
                    "results": [(slot, self.in_order(e)) for slot, e in block.results],
                    **self._uses_of(self._read - {s for s, _ in block.temporaries})}
        finally:
            self._settings["order"], self._read = sorted_order, set()

    def _sorted(self, expr: sympy.Basic) -> str:
        """`doprint(expr)`, an atom (a start value, a symbol) written directly."""
        return self._direct(expr) if expr.is_Atom and not expr.is_NumberSymbol \
            else self.doprint(expr)

    def in_order(self, expr: sympy.Basic) -> str:
        """`doprint(expr)` with terms and factors as they stand, written directly for the
        nodes the CasADi path's algorithm is made of (sympy's printer rebuilds and
        re-examines every product, the bulk of a large model's generate phase); any other
        node sends the whole expression to sympy's printer."""
        try:
            return self._direct(expr)
        except _Indirect:
            self._read |= expr.free_symbols
            return self.doprint(expr)

    def _direct(self, expr: sympy.Basic) -> str:
        if expr.is_Symbol:
            self._read.add(expr)
            text = self._symbols.get(expr)
            if text is None:
                text = self._symbols[expr] = self._print_Symbol(expr)
            return text
        if expr.is_Number:
            return self._direct_number(expr)
        if expr.is_Add:
            return self._direct_sum(expr)
        if expr.is_Mul:
            return self._direct_product(expr)
        if expr.is_Pow:
            return self._direct_power(expr.base, expr.exp)
        name = self._function_name(expr)
        return f"{name}({', '.join(self._direct(arg) for arg in expr.args)})"

    def _direct_number(self, expr: sympy.Number) -> str:
        if expr.is_Integer:
            return self._print_Integer(expr)
        if expr.is_Float and expr.is_finite:
            return self._print_Float(expr)
        if expr.is_Rational:
            return self._print_Rational(expr)
        raise _Indirect

    def _direct_sum(self, expr: sympy.Add) -> str:
        """As sympy's StrPrinter._print_Add: a leading minus becomes the operator."""
        words = []
        for term in expr.args:
            text = self._direct(term)
            sign = "+"
            if text.startswith("-") and not term.is_Add:
                sign, text = "-", text[1:]
            words += [sign, f"({text})" if term.is_Add or _precedence(term) < _ADD else text]
        sign = words.pop(0)
        return ("" if sign == "+" else sign) + " ".join(words)

    def _direct_product(self, expr: sympy.Mul) -> str:
        """As sympy's CodePrinter._print_Mul: the sign taken out, factors with a negative
        rational exponent into the denominator."""
        level = _precedence(expr)
        factors, sign = expr.args, ""
        if _is_number(factors[0]) and _negative(factors[0]):
            sign = "-"
            factors = _negated(factors)
        numerator, denominator, bracketed = [], [], []
        for item in factors:
            exp = item.exp if item.is_Pow else None
            if exp is not None and exp.is_Rational and exp.is_negative and item.is_commutative:
                if exp is not _MINUS_ONE:
                    denominator.append(self._direct_power(item.base, -exp))
                    continue
                if isinstance(item.base, sympy.Mul) and len(item.base.args) != 1:
                    bracketed.append(item.base)
                denominator.append(item.base)
            else:
                numerator.append(item)
        numerator = numerator or [sympy.S.One]
        if len(numerator) == 1 and sign == "-":
            upper = [self._parenthesized(numerator[0], _UNARY_MINUS)]
        else:
            upper = [self._parenthesized(item, level) for item in numerator]
        lower = [item if isinstance(item, str) else self._parenthesized(item, level)
                 for item in denominator]
        for base in bracketed:  # sympy's bracket of a product under 1/(...), found by ==
            k = next(k for k, item in enumerate(denominator)
                     if not isinstance(item, str) and item == base)
            lower[k] = f"({lower[k]})"
        if not lower:
            return sign + "*".join(upper)
        if len(lower) == 1:
            return sign + "*".join(upper) + "/" + lower[0]
        return sign + "*".join(upper) + f"/({'*'.join(lower)})"

    def _direct_power(self, base: sympy.Basic, exp: sympy.Basic) -> str:
        """As _print_Pow, then C99CodePrinter's; a power printed in a denominator (its
        precedence is a power's there, never parenthesised)."""
        if _unrolled(exp):
            product = "*".join([self._parenthesized(base, 100)] * abs(int(exp)))
            return f"({product})" if exp.p > 0 else f"{self.number(1.0)}/({product})"
        if exp.is_Integer:
            if exp is _MINUS_ONE:
                return f"{self.number(1.0)}/{self._parenthesized(base, 100)}"
            return f"{self._ns}pow{self._suffix}({self._direct(base)}, {self._direct(exp)})"
        if exp.is_Rational and exp.p == 1 and exp.q in (2, 3):
            name = "sqrt" if exp.q == 2 else "cbrt"
            return f"{self._ns}{name}{self._suffix}({self._direct(base)})"
        if (exp.is_Rational or exp.is_Float) and float(exp) not in (-1.0, 0.5):
            return f"{self._ns}pow{self._suffix}({self._direct(base)}, {self._direct(exp)})"
        raise _Indirect

    def _parenthesized(self, item: sympy.Basic, level: float) -> str:
        """StrPrinter.parenthesize: brackets at or below `level`."""
        text = self._direct(item)
        return f"({text})" if _precedence(item) <= level else text

    def _function_name(self, expr: sympy.Basic) -> str:
        """The C function a call of these arguments prints as, from sympy's printer on
        stand-ins; only C99's math functions (not dynco's own, printed by this class) that
        print as `name(arg, ...)`."""
        name = type(expr).__name__
        if not isinstance(expr, sympy.Function) or name not in self.known_functions or \
                f"_print_{name}" in CPrinter.__dict__ or hasattr(expr, "precedence") or (
                isinstance(expr, sympy.Abs) and expr.args[0].is_integer is not False):
            raise _Indirect
        key = (expr.func, len(expr.args))
        if key not in self._functions:
            try:
                stand_in = self._stand_in(expr)
                printed = self._print(stand_in)
            except Exception:  # noqa: BLE001 - a function that takes no stand-ins
                printed, stand_in = "", expr
            arguments = ", ".join(str(arg) for arg in stand_in.args)
            name = printed[:-len(arguments) - 2] if printed.endswith(f"({arguments})") else ""
            self._functions[key] = name if re.fullmatch(r"[A-Za-z_]\w*", name) else None
        if self._functions[key] is None:
            raise _Indirect
        return self._functions[key]

    def program(self, program: Program) -> dict:
        """The steps of a straight-line program, printed; solve steps say how to solve,
        Newton steps (kind "newton") also give their loop's residual function."""
        printers = {SolveStep: self._solve, NewtonStep: self._newton, AssignStep: self._assign}
        steps = [printers[type(step)](step) for step in program.steps]
        used = self.uses([e for step in program.steps for e in program_expressions(step)])
        if program.newton_steps:  # the loops' functions read t, x and p from evaluate's
            used.update({key: True for key in used})
        return {"n_values": program.n_values, "steps": steps, "n_guesses": program.n_guesses,
                "loops": [step for step in steps if step["kind"] == "newton"], **used}

    def _assign(self, step: AssignStep) -> dict:
        """Shared temporaries interleave with the values, in order of need."""
        results = [(f"v[{target}]" if isinstance(target, int)
                    else f"const {self.real} {self.doprint(target)}", self.doprint(expr))
                   for target, expr in step.statements]
        return {"kind": "assign", "n": 0, "temps": [], "results": results}

    def _newton(self, step: NewtonStep) -> dict:
        """The torn loop's residual function in parts (the iterate into its slots, inner
        values, F, J), its start guesses into z, and its located failure message."""
        m = step.size

        def into(block: CodeBlock, array: str) -> dict:
            printed = self.block(block)
            printed["results"] = [(f"{array}[{slot}]", e) for slot, e in printed["results"]]
            return printed

        expressions = program_expressions(step)
        return {"kind": "newton", "n": 0, "index": step.index, "m": m, "offset": step.offset,
                "tearing": step.tearing, "inner": self._assign(step.inner)["results"],
                "residuals": into(step.residuals, "F"), "jacobian": into(step.jacobian, "J"),
                "dense": len(step.jacobian.results) == m * m,
                "start": into(step.start, "z"), "message": failure_message(step),
                "names": ", ".join(str(z) for z in step.block.tearing),
                **self.uses([e for e in expressions])}

    def _solve(self, step: SolveStep) -> dict:
        """The entries of A and b printed into dy_A and dy_b, and the dy_dense.h solver."""
        n = step.system.size
        printed = self.block(step.entries)
        printed["results"] = [(f"dy_A[{slot}]" if slot < n * n else f"dy_b[{slot - n * n}]",
                               expr) for slot, expr in printed["results"]]
        return {**printed, "kind": "solve", "n": n, "solution": step.solution,
                "solver": "dy_dense_cholesky_solve" if step.cholesky else "dy_dense_lu_solve"}


_CALL = re.compile(r"([A-Za-z_]\w*)\(")


class _Indirect(Exception):
    """A node the direct printer leaves to sympy's."""


_ADD, _MUL, _ATOM = 40, 50, 1000
_MINUS_ONE = sympy.S.NegativeOne
_UNARY_MINUS = 55  # between a product and a power, as sympy puts it
"""sympy's printing precedences (sympy.printing.precedence)."""


def _is_number(expr: sympy.Basic) -> bool:
    return expr.is_Integer or expr.is_Rational or (expr.is_Float and expr.is_finite)


def _negative(number: sympy.Number) -> bool:
    return number.p < 0 if number.is_Rational else float(number) < 0


def _precedence(expr: sympy.Basic) -> float:
    """sympy's precedence() of the nodes the direct printer writes."""
    if expr.is_Add:
        return _ADD
    if expr.is_Mul:
        first = expr.args[0]
        return _ADD if _is_number(first) and _negative(first) else _MUL
    if expr.is_Pow:
        return 60
    if expr.is_Number:
        if _negative(expr):
            return _ADD
        return _ATOM if expr.is_Integer or expr.is_Float else _MUL
    if expr.is_Function:
        return 70
    return _ATOM


def _negated(factors: tuple) -> tuple:
    """The factors of -product as sympy's _keep_coeff(-c, rest) gives them."""
    coefficient, rest = factors[0], factors[1:]
    if coefficient is _MINUS_ONE:
        return rest[0].args if len(rest) == 1 and rest[0].is_Mul else rest
    if len(rest) == 1 and (rest[0].is_Symbol or rest[0].is_Function):
        return (-coefficient, rest[0])
    raise _Indirect


def _unrolled(exp: sympy.Expr) -> bool:
    """Small integer powers are printed as products."""
    return bool(exp.is_Integer and 2 <= abs(int(exp)) <= 8)


def failure_message(step: NewtonStep) -> str:
    """`name.yaml:line:col: error: Newton iteration for ...` (the file's name only), which
    the run time completes with `did not converge at t = ...`."""
    block = step.block
    lines = ", ".join(str(line) for line in sorted({loc.line for loc in block.locs
                                                    if loc.file == block.loc.file}))
    tearing = ", ".join(str(z) for z in block.tearing)
    return (f"{block.loc.in_generated_code()}: error: Newton iteration for {tearing} (the "
            f"nonlinear loop of {', '.join(block.labels)}, equations at lines {lines})")


def program_expressions(step: Step) -> list[sympy.Expr]:
    """Every expression a program step computes."""
    if isinstance(step, SolveStep):
        return [e for _, e in step.entries.temporaries + step.entries.results]
    if isinstance(step, NewtonStep):
        blocks = (step.residuals, step.jacobian, step.start)
        return [e for _, e in step.inner.statements] + [
            e for block in blocks for _, e in block.temporaries + block.results]
    return [e for _, e in step.statements]
