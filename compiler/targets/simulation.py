"""codegen: DerivedModel -> C sources for the simulation target (jinja2 templates)."""
from __future__ import annotations

import re
from bisect import bisect_left
from dataclasses import dataclass

import jinja2
import sympy
from sympy.printing.c import C99CodePrinter

from dynco.compiler.ir.code import CodeBlock, DerivedModel
from dynco.compiler.ir.code import Program, SolveStep
from dynco.dsl.expr import TIME, symbol
from dynco.dsl.names import c_stem

RUNTIME_SOURCES = ("dy_cvode_main.c", "dy_csv.c")


@dataclass
class GeneratedCode:
    """The model-specific C files; the generic ones come from runtime_c/."""

    stem: str
    files: dict[str, str]
    """file name -> text"""
    runtime: tuple[str, ...] = RUNTIME_SOURCES


class _Printer(C99CodePrinter):
    """C99 with model symbols mapped to array slots and exact constants."""

    def __init__(self, names: dict[sympy.Symbol, str]):
        super().__init__()
        self._names = names

    def _print_Symbol(self, expr):
        if expr in self._names:
            return self._names[expr]
        if not expr.name.startswith("dy_"):  # only dynco's own temporaries are printed as named
            raise ValueError(f"no storage for {expr.name!r} in the generated C")
        return expr.name

    def _print_Integer(self, expr):
        value = int(expr)
        # beyond a C int the literal would overflow or change type; the double is what we mean
        return str(value) if abs(value) <= 2**31 - 1 else self._number(float(value))

    def _number(self, value: float) -> str:
        return repr(value)

    def _print_Float(self, expr):
        return self._number(float(expr))

    def _print_Pi(self, expr):
        return self._number(float(sympy.pi))

    def _print_Exp1(self, expr):
        return self._number(float(sympy.E))

    def _print_Pow(self, expr):
        base, exp = expr.args
        if exp.is_Integer and 2 <= abs(int(exp)) <= 8:  # gcc keeps pow() for these otherwise
            product = "*".join([self.parenthesize(base, 100)] * abs(int(exp)))
            # parenthesised: Mul prints a denominator z^2 as `/z^2`, which must not become `/z*z`
            return f"({product})" if exp > 0 else f"{self._number(1.0)}/({product})"
        if exp == -1:
            return f"{self._number(1.0)}/{self.parenthesize(base, 100)}"
        return super()._print_Pow(expr)


def generate(model: DerivedModel) -> GeneratedCode:
    """The model file `<stem>_model.c` and its header."""
    stem = c_stem(model.name)
    names = {TIME: "t"}
    names.update({symbol(s.name): f"x[{i}]" for i, s in enumerate(model.states)})
    names.update({symbol(p.name): f"p[{i}]" for i, p in enumerate(model.parameters)})
    if model.program is not None:
        names.update({sym: f"v[{slot}]" for sym, slot in model.program.slots.items()})
    discrete_states = model.discrete.states if model.discrete is not None else []
    names.update({symbol(d.name): f"p[{len(model.parameters) + j}]"
                  for j, d in enumerate(discrete_states)})
    printer = _Printer(names)
    env = _environment()
    context = dict(
        m=model, stem=stem, guard=f"{stem.upper()}_MODEL_H",
        n=len(model.states),
        dependent=[(slot, printer.doprint(e)) for slot, e in model.dependent],
        start=_block(printer, model.start), rhs=_block(printer, model.rhs),
        jac=_block(printer, model.jacobian), columns=_block(printer, model.columns),
        defaults=[_default(p.value) for p in model.parameters],
        nominals=([repr(float(s.nominal)) for s in model.states]
                  if any(s.nominal != 1.0 for s in model.states) else []),
        state_macros=[_macro(s.name) for s in model.states],
        param_macros=[_macro(p.name) for p in model.parameters],
        program=None if model.program is None else _program(printer, model.program),
        jacobian_pattern=(None if model.program is not None
                          else _pattern(len(model.states), model.jacobian)),
        discrete=None if model.discrete is None else dict(
            offset=len(model.parameters), n=len(discrete_states),
            base_period=repr(float(model.discrete.base_period)),
            every=[str(n) for n in model.discrete.every],
            start_block=_block(printer, model.discrete_start),
            update_block=_block(printer, model.discrete_update)),
    )
    files = {f"{stem}_model.c": env.get_template("model.c.j2").render(context),
             f"{stem}_model.h": env.get_template("model.h.j2").render(context)}
    return GeneratedCode(stem, files)


def _environment() -> jinja2.Environment:
    env = jinja2.Environment(loader=jinja2.PackageLoader("dynco.compiler", "templates"),
                             undefined=jinja2.StrictUndefined, trim_blocks=True,
                             lstrip_blocks=True, keep_trailing_newline=True)
    env.filters["c_string"] = _c_string
    return env


def _program(printer: _Printer, program: Program) -> dict:
    """The steps of a straight-line program, printed; solve steps say how to solve."""
    steps = []
    for step in program.steps:
        if isinstance(step, SolveStep):
            steps.append(solve_step(printer, step))
        else:
            statements = [(f"v[{target}]" if isinstance(target, int)
                           else f"const double {printer.doprint(target)}", printer.doprint(expr))
                          for target, expr in step.statements]
            steps.append({"temps": [], "results": statements, "n": 0,
                          **_uses(" ".join(e for _, e in statements))})
    return {"n_values": program.n_values, "steps": steps,
            **{flag: any(s[flag] for s in steps) for flag in ("uses_t", "uses_x", "uses_p")}}


def solve_step(printer: _Printer, step: SolveStep) -> dict:
    """The entries of A and b printed into dy_A and dy_b, and the dy_dense.h solver."""
    n = step.system.size
    printed = _block(printer, step.entries)
    printed["results"] = [(f"dy_A[{slot}]" if slot < n * n else f"dy_b[{slot - n * n}]", expr)
                          for slot, expr in printed["results"]]
    return {**printed, "n": n, "solution": step.solution,
            "solver": "dy_dense_cholesky_solve" if step.cholesky else "dy_dense_lu_solve"}


def _pattern(n: int, jacobian: CodeBlock) -> dict[str, list[int]]:
    """The entries the Jacobian writes (slots row + n * col) as compressed sparse columns."""
    entries = sorted(divmod(slot, n) for slot, _ in jacobian.results)  # (col, row)
    columns = [column for column, _ in entries]
    return {"column_start": [bisect_left(columns, j) for j in range(n + 1)],
            "row": [row for _, row in entries]}


def _block(printer: _Printer, block: CodeBlock) -> dict:
    temps = [(printer.doprint(s), printer.doprint(e)) for s, e in block.temporaries]
    results = [(slot, printer.doprint(e)) for slot, e in block.results]
    text = " ".join(e for _, e in temps + results)
    return {"temps": temps, "results": results, **_uses(text)}


def _uses(text: str) -> dict[str, bool]:
    """Which of the arguments t, x, p printed code reads."""
    return {"uses_t": bool(re.search(r"\bt\b", text)), "uses_x": "x[" in text,
            "uses_p": "p[" in text}


def _default(value: sympy.Expr) -> str:
    return repr(float(value)) if not value.free_symbols else "0.0"


def _macro(name: str) -> str:
    return re.sub(r"[^A-Za-z0-9]", "_", name.replace(".", "__"))


def _c_string(text: str) -> str:
    """A C string literal; dynco names are identifiers and dots, escaped anyway."""
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'
