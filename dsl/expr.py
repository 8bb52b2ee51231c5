"""dynco's expression language: a whitelisted subset of Python syntax, rebuilt as sympy.

User text never reaches eval, sympify or parse_expr. It is tokenized and checked against a
lexical whitelist, `^` becomes `**`, `ast` parses it, and the tree is rebuilt node by node
from explicit tables; anything not in a table is a located DyncoError.
"""
from __future__ import annotations

import ast
import bisect
import io
import keyword
import math
import operator
import re
import tokenize
import warnings
from dataclasses import dataclass
from itertools import groupby
from typing import Callable, NoReturn

import sympy
from sympy.logic.boolalg import Boolean

from dynco.dsl.limits import MAX_NUMBER_CHARS
from dynco.dsl.source import DyncoError, SourceLoc

MAX_LENGTH = 20_000
# Deeper expressions make sympy's own recursive algorithms hit Python's recursion limit.
MAX_DEPTH = 100
# sympy computes exact rationals eagerly; bigger ones cost time and memory and overflow doubles.
_MAX_EXACT_BITS = 4096
# sympy's Min/Max compare every pair of arguments symbolically: 80 arguments take seconds.
_MAX_ARGUMENTS = 32


def symbol(name: str) -> sympy.Symbol:
    """The symbol of a model variable; every part of dynco makes its symbols here."""
    return sympy.Symbol(name, real=True)


TIME = symbol("time")
der = sympy.Function("der", real=True)
pre = sympy.Function("pre", real=True)
lookup = sympy.Function("lookup", real=True)
"""lookup(table, x) or lookup(table, x, y): a table of the model's `tables:` section at a
point; features/tables/flatten.py replaces it by the interpolation (dsl/tables.py)."""
"""pre(x): the value of x just before an event (features/events: only in `set:`)."""
delay = sympy.Function("delay", real=True)
"""delay(e, T) or delay(e, T, T_max): e at time - T, T a positive constant (parameters and
numbers); features/delays/flatten.py replaces it by the read of a history buffer."""


class noevent(sympy.Function):
    """noevent(e) is e, evaluated directly: the switching functions inside it (min, max,
    abs, sign, if_else) create no events in the simulation target."""

    is_real = True
    nargs = 1

    def fdiff(self, argindex=1):
        return sympy.Integer(1)

    def _eval_evalf(self, prec):
        return self.args[0]._eval_evalf(prec)

    def _print_argument(self, printer) -> str:
        return printer._print(self.args[0])

    _ccode = _pythoncode = _numpycode = _lambdacode = _mpmathcode = _print_argument


def without_noevent(expr: sympy.Basic) -> sympy.Basic:
    """`expr` with every noevent(e) replaced by e."""
    if not expr.has(noevent):
        return expr
    return expr.replace(lambda e: isinstance(e, noevent), lambda e: e.args[0])


@dataclass(frozen=True)
class _Function:
    build: Callable[..., sympy.Expr]
    arity: int
    variadic: bool = False


_FUNCTIONS: dict[str, _Function] = {
    "sin": _Function(sympy.sin, 1),
    "cos": _Function(sympy.cos, 1),
    "tan": _Function(sympy.tan, 1),
    "asin": _Function(sympy.asin, 1),
    "acos": _Function(sympy.acos, 1),
    "atan": _Function(sympy.atan, 1),
    "atan2": _Function(sympy.atan2, 2),
    "sinh": _Function(sympy.sinh, 1),
    "cosh": _Function(sympy.cosh, 1),
    "tanh": _Function(sympy.tanh, 1),
    "exp": _Function(sympy.exp, 1),
    "log": _Function(sympy.log, 1),
    "log10": _Function(lambda x: sympy.log(x, 10), 1),
    "sqrt": _Function(sympy.sqrt, 1),
    "abs": _Function(sympy.Abs, 1),
    "sign": _Function(sympy.sign, 1),
    "min": _Function(sympy.Min, 2, variadic=True),
    "max": _Function(sympy.Max, 2, variadic=True),
    "floor": _Function(sympy.floor, 1),
    "ceil": _Function(sympy.ceiling, 1),
}
_CALLABLE = frozenset(_FUNCTIONS) | {"if_else", "der", "pre", "noevent", "lookup", "delay"}
RESERVED_NAMES = _CALLABLE | {"pi", "time"}

_HINT = (
    "expressions may use only numbers, variable names (such as plant.y), + - * / ^, "
    "parentheses, comparisons < <= > >= == !=, and/or/not, pi, time, der(x), "
    "if_else(condition, a, b), noevent(e), lookup(table, x[, y]), delay(e, T[, T_max]) and the functions " + ", ".join(sorted(_FUNCTIONS))
)
_CONDITION_HINT = "use if_else(condition, a, b) to choose between two values"

_NAME_PART = re.compile(r"[A-Za-z][A-Za-z0-9_]*")
_DECIMAL = re.compile(r"(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?")
# Quotes and backslashes are refused before tokenizing: strings and line continuations are
# where Python tokenizers of different versions disagree on errors and their positions.
_FORBIDDEN_CHAR = re.compile(r"[^\x20-\x7e\t\n]|['\"\\]")
_ALLOWED_OPS = frozenset("+ - * / ** ^ ( ) , . < <= > >= == != =".split())
_OP_ERRORS: dict[str, tuple[str, str]] = {
    "//": ("floor division '//' is not allowed", "write floor(a / b)"),
    "%": ("'%' is not allowed", "write a - b*floor(a / b) for a remainder"),
    "@": ("matrix multiplication '@' is not allowed", _HINT),
    ":=": ("assignment expressions ':=' are not allowed", _HINT),
    ";": ("';' is not allowed", "a field holds exactly one expression"),
    "[": ("square brackets are not allowed", "use parentheses for grouping"),
    "{": ("braces are not allowed", "use parentheses for grouping"),
}
_BIT_OPS = frozenset("| & ~ << >>".split())
_KEYWORD_ERRORS: dict[str, tuple[str, str]] = {
    "if": ("conditional expressions 'a if c else b' are not allowed", _CONDITION_HINT),
    "else": ("conditional expressions 'a if c else b' are not allowed", _CONDITION_HINT),
    "True": ("True and False are not allowed", "write a comparison such as x > 0"),
    "False": ("True and False are not allowed", "write a comparison such as x > 0"),
    "is": ("'is' is not allowed", "compare values with == or !="),
}


def is_valid_name(name: str) -> bool:
    """Whether `name` may name a variable: ASCII identifier parts joined by dots, none reserved."""
    return all(
        _NAME_PART.fullmatch(part) and not keyword.iskeyword(part) and part not in RESERVED_NAMES
        for part in name.split(".")
    )


def names_in(expr: sympy.Basic) -> set[str]:
    """The variable names `expr` uses, `time` excluded."""
    return {s.name for s in expr.free_symbols if s.name != "time"}


def derivatives_in(expr: sympy.Basic) -> set[str]:
    """The names x for which der(x) occurs in `expr`."""
    return {call.args[0].name for call in expr.atoms(der)}


def parse_expression(text: str, loc: SourceLoc, numeric: bool = False,
                     builder: Callable[..., "_Builder"] | None = None) -> sympy.Basic:
    """Parse a number-valued expression (sympy.Expr) or, unless `numeric`, a condition (a
    sympy Boolean); `builder` makes the tree's builder (dsl/shapes.py: matrix values)."""
    source = _Source.of(text, loc)
    tokens = _lex(source)
    for tok in tokens:
        if tok.string == "=":
            _fail(source.at(tok.start[1]), "'=' is not allowed in an expression",
                  "'==' compares two values; equations are written lhs = rhs under equations:")
    return _parse_tokens(source, tokens, numeric, builder)


def parse_equation(text: str, loc: SourceLoc, builder: Callable[..., "_Builder"] | None = None
                   ) -> tuple[sympy.Expr, sympy.Expr]:
    """Parse `lhs = rhs` into its two number-valued sides (`builder`: parse_expression's)."""
    source = _Source.of(text, loc)
    tokens = _lex(source)
    equals = [i for i, tok in enumerate(tokens) if tok.string == "="]
    hint = "an equation is lhs = rhs with a single '='; '==' is a comparison"
    if not equals:
        _fail(loc, "an equation needs '='", hint)
    if len(equals) > 1:
        _fail(source.at(tokens[equals[1]].start[1]), "an equation has exactly one '='", hint)
    split = equals[0]
    where = source.at(tokens[split].start[1])
    if split == 0:
        _fail(where, "the equation has no left-hand side", hint)
    if split == len(tokens) - 1:
        _fail(where, "the equation has no right-hand side", hint)
    return (_parse_tokens(source, tokens[:split], True, builder),
            _parse_tokens(source, tokens[split + 1:], True, builder))


def evaluate_constant(value: object, loc: SourceLoc) -> float:
    """The value of a numeric model-file field: a number or a constant expression string."""
    hint = "numeric fields take a number or an expression of numbers, pi and the built-in functions"
    if isinstance(value, bool) or not isinstance(value, (int, float, str)):
        kind = "nothing" if value is None else type(value).__name__
        _fail(loc, f"expected a number, got {kind}", hint)
    if isinstance(value, str):
        expr = parse_expression(value, loc)
        if not isinstance(expr, sympy.Expr):
            _fail(loc, "expected a number, got a condition", hint)
        names = sorted(s.name for s in expr.free_symbols)
        if names:
            _fail(loc, f"a constant cannot use {', '.join(names)}", hint)
        value = expr
    try:
        number = float(value)
    except (ArithmeticError, TypeError, ValueError):
        _fail(loc, "the value is out of range for a double", hint)
    if not math.isfinite(number):
        _fail(loc, "the value is not a finite number", hint)
    return number


def _fail(loc: SourceLoc, message: str, hint: str | None = _HINT) -> NoReturn:
    raise DyncoError(message, loc, hint)


@dataclass(frozen=True)
class _Source:
    """The expression text with line breaks turned into spaces, so every position is one index."""

    flat: str
    line_starts: tuple[int, ...]
    loc: SourceLoc

    @classmethod
    def of(cls, text: object, loc: SourceLoc) -> _Source:
        if not isinstance(text, str):
            _fail(loc, f"expected an expression string, got {type(text).__name__}")
        if len(text) > MAX_LENGTH:
            _fail(loc, f"the expression is {len(text)} characters long; the limit is {MAX_LENGTH}",
                  "split it with intermediate variables")
        text = text.replace("\r\n", "\n").replace("\r", "\n")
        starts = (0, *(i + 1 for i, ch in enumerate(text) if ch == "\n"))
        source = cls(text.replace("\n", " "), starts, loc)
        bad = _FORBIDDEN_CHAR.search(text)
        if bad:
            _fail(source.at(bad.start()), *_character_error(bad.group()))
        if not text.strip():
            _fail(loc, "the expression is empty")
        return source

    def at(self, index: int) -> SourceLoc:
        """The file location of character `index` (lines after the first are assumed to be
        indented like the first, as in a YAML block scalar)."""
        if self.loc.line <= 0:
            return self.loc
        line = bisect.bisect_right(self.line_starts, index) - 1
        return SourceLoc(self.loc.file, self.loc.line + line,
                         self.loc.col + index - self.line_starts[line])


def _character_error(char: str) -> tuple[str, str]:
    if char in "'\"":
        return "strings are not allowed", "write numbers and names without quotes"
    if char == "\\":
        return "'\\' is not allowed", "an expression may continue on the next line as it is"
    return (f"character U+{ord(char):04X} is not allowed",
            "expressions are plain ASCII; look for pasted Unicode symbols or spaces")


def _lex(source: _Source) -> list[tokenize.TokenInfo]:
    """The NAME, NUMBER and OP tokens of the text, each checked against the lexical whitelist."""
    tokens: list[tokenize.TokenInfo] = []
    opened: list[tokenize.TokenInfo] = []
    try:
        for tok in tokenize.generate_tokens(io.StringIO(source.flat).readline):
            if tok.type in (tokenize.NEWLINE, tokenize.NL, tokenize.INDENT, tokenize.DEDENT,
                            tokenize.ENDMARKER) or tok.string.isspace():
                continue
            _check_token(source, tok, tokens[-1] if tokens else None, len(opened))
            if tok.string == "(":
                opened.append(tok)
            elif tok.string == ")":
                opened.pop()
            tokens.append(tok)
    except (tokenize.TokenError, SyntaxError) as exc:
        if opened:
            _fail(source.at(opened[-1].start[1]), "this '(' is never closed")
        # Tokenizers disagree on error columns (0- or 1-based): point at what follows the
        # last good token instead.
        after = tokens[-1].end[1] if tokens else 0
        after += len(source.flat[after:]) - len(source.flat[after:].lstrip())
        _fail(source.at(after), f"syntax error: {exc.args[0]}")
    if opened:
        _fail(source.at(opened[-1].start[1]), "this '(' is never closed")
    return tokens


def _check_token(source: _Source, tok: tokenize.TokenInfo,
                 previous: tokenize.TokenInfo | None, depth: int) -> None:
    where = source.at(tok.start[1])
    text = tok.string
    if previous is not None and previous.type == tokenize.NUMBER and previous.end == tok.start \
            and tok.type in (tokenize.NAME, tokenize.NUMBER):
        _fail(source.at(previous.start[1]), f"invalid number '{previous.string}{text}'",
              "write a product with '*', e.g. 2*x")
    if tok.type == tokenize.NAME:
        _check_name_token(where, text)
    elif tok.type == tokenize.NUMBER:
        _check_number_token(where, text)
    elif tok.type == tokenize.OP:
        _check_operator_token(where, text, depth)
    elif tok.type == tokenize.COMMENT:
        _fail(where, "comments ('#') are not allowed inside an expression",
              "in YAML, put the comment outside the quoted expression")
    else:
        _fail(where, f"'{text[:1]}' is not allowed")


def _check_name_token(where: SourceLoc, text: str) -> None:
    if text in ("and", "or", "not"):
        return
    if keyword.iskeyword(text):
        message, hint = _KEYWORD_ERRORS.get(
            text, (f"the Python keyword '{text}' is not part of the expression language", _HINT))
        _fail(where, message, hint)
    if text.startswith("_"):
        _fail(where, f"names may not start with '_' ('{text}')")


def _check_number_token(where: SourceLoc, text: str) -> None:
    if len(text) > MAX_NUMBER_CHARS:
        _fail(where, f"this number has {len(text)} characters; a number may have at most "
              f"{MAX_NUMBER_CHARS}", "a double holds about 17 significant digits")
    if _DECIMAL.fullmatch(text):
        return
    if text[-1] in "jJ":
        _fail(where, "complex numbers are not allowed", "the expression language is real-valued")
    _fail(where, f"invalid number '{text}'",
          "write decimal numbers such as 12, 0.5 or 1e-6 (no prefixes or '_' separators)")


def _check_operator_token(where: SourceLoc, text: str, depth: int) -> None:
    if text == "(" and depth >= MAX_DEPTH:
        _fail(where, f"parentheses are nested more than {MAX_DEPTH} deep",
              "split the expression with intermediate variables")
    if text == ")" and depth == 0:
        _fail(where, "this ')' has no matching '('")
    if text == "=" and depth > 0:
        _fail(where, "'=' is not allowed inside parentheses",
              "functions take positional arguments only; '==' compares two values")
    if text in _ALLOWED_OPS:
        return
    if text in _BIT_OPS:
        _fail(where, f"the bit operator '{text}' is not allowed", "conditions use and, or, not")
    message, hint = _OP_ERRORS.get(text, (f"'{text}' is not allowed", _HINT))
    _fail(where, message, hint)


def _parse_tokens(source: _Source, tokens: list[tokenize.TokenInfo], numeric: bool,
                  make_builder: Callable[..., "_Builder"] | None = None) -> sympy.Basic:
    code, origin = _python_code(source, tokens)
    try:
        with warnings.catch_warnings():  # under -W error a parser warning must not escape
            warnings.simplefilter("ignore")
            tree = ast.parse(code, mode="eval")
    except SyntaxError as exc:
        column = min(max((exc.offset or 1) - 1, 0), len(code))
        _fail(source.at(origin[column]), f"syntax error: {exc.msg}")
    except (MemoryError, RecursionError, ValueError):
        _fail(source.at(origin[0]), "the expression is too long or too deeply nested to parse",
              "split it with intermediate variables")
    builder = (make_builder or _Builder)(source, code, origin)
    result = builder.number(tree.body, 0) if numeric else builder.value(tree.body, 0)
    # Each node checks only what sympy's evaluation put at its top; this catches the rest,
    # such as the zoo inside 2/0^x = 2*zoo**x.
    if result.has(*_INVALID_VALUES):
        _fail(source.at(origin[0]), *_INVALID)
    return result


def _python_code(source: _Source, tokens: list[tokenize.TokenInfo]) -> tuple[str, list[int]]:
    """Python source for the tokens, `^` written `**`, and for each of its characters the
    index in the original text it came from."""
    pieces: list[str] = []
    origin: list[int] = []
    position = tokens[0].start[1]
    for tok in tokens:
        begin, end = tok.start[1], tok.end[1]
        pieces.append(source.flat[position:begin])
        origin.extend(range(position, begin))
        if tok.string == "^":
            # Python's '^' is xor with the wrong precedence: -x^2 must mean -(x**2).
            pieces.append("**")
            origin.extend((begin, begin))
        else:
            pieces.append(tok.string)
            origin.extend(range(begin, end))
        position = end
    origin.append(position)
    return "".join(pieces), origin


_INVALID_VALUES = frozenset({sympy.zoo, sympy.nan, sympy.oo, -sympy.oo, sympy.I})
_INVALID = (
    "this is infinite, undefined, complex or out of range for a double",
    "look for a division by zero, log(0), sqrt or a fractional power of a negative number, "
    "or a result beyond 1.8e308",
)
_COMPARISONS: dict[type, Callable[[sympy.Expr, sympy.Expr], Boolean]] = {
    ast.Lt: sympy.Lt, ast.LtE: sympy.Le, ast.Gt: sympy.Gt, ast.GtE: sympy.Ge,
    ast.Eq: sympy.Eq, ast.NotEq: sympy.Ne,
}
_NODE_ERRORS: dict[type, tuple[str, str]] = {
    ast.Tuple: ("tuples are not allowed", "commas only separate function arguments"),
}


def _is_condition(value: sympy.Basic) -> bool:
    # sympy Symbols are Booleans too, so "not a number" is part of being a condition.
    return isinstance(value, Boolean) and not isinstance(value, sympy.Expr)


def _fits(number: sympy.Expr) -> bool:
    """Whether a sympy number is a finite double and, if exact, cheap to compute with."""
    if number.is_Rational and max(number.p.bit_length(), number.q.bit_length()) > _MAX_EXACT_BITS:
        return False
    try:
        return math.isfinite(float(number))
    except (ArithmeticError, TypeError, ValueError):
        return False


def _finite_real(expr: sympy.Expr) -> bool:
    """Whether what sympy just evaluated is finite, real and in double range.

    Non-real values appear as the result or one of its arguments; numbers sympy combined
    appear as term coefficients. Checking every node keeps every constant sub-expression in
    double range, which is what keeps sympy's numeric evaluation of the next node cheap.
    """
    if expr in _INVALID_VALUES or any(arg in _INVALID_VALUES for arg in expr.args):
        return False
    terms = expr.args if expr.is_Add else (expr,)
    if not all(_fits(term.as_coeff_Mul()[0]) for term in terms):
        return False
    if expr.is_number and not expr.is_Number:
        value = expr.evalf()
        return value.is_Float and _fits(value)
    return True


class _Builder:
    """Rebuilds a lexically checked Python AST as sympy, one whitelisted node type at a time."""

    def __init__(self, source: _Source, code: str, origin: list[int]):
        self.source = source
        self.code = code
        self.origin = origin

    def fail(self, node: ast.expr | ast.keyword, message: str,
             hint: str | None = _HINT) -> NoReturn:
        column = min(node.col_offset, len(self.origin) - 1)
        _fail(self.source.at(self.origin[column]), message, hint)

    def text(self, node: ast.expr) -> str:
        return self.code[node.col_offset:node.end_col_offset]

    def value(self, node: ast.expr, depth: int) -> sympy.Basic:
        if depth > MAX_DEPTH:
            self.fail(node, f"the expression is nested more than {MAX_DEPTH} deep",
                      "split it with intermediate variables")
        handler = _HANDLERS.get(type(node))
        if handler is None:
            message, hint = _NODE_ERRORS.get(
                type(node), ("this construct is not part of the expression language", _HINT))
            self.fail(node, message, hint)
        return handler(self, node, depth)

    def number(self, node: ast.expr, depth: int) -> sympy.Expr:
        result = self.value(node, depth)
        if not isinstance(result, sympy.Expr):
            self.fail(node, "a condition cannot be used as a number", _CONDITION_HINT)
        return result

    def condition(self, node: ast.expr, depth: int) -> Boolean:
        result = self.value(node, depth)
        if not _is_condition(result):
            self.fail(node, "expected a condition (a comparison, and, or, not), got a number",
                      "compare the value, e.g. x > 0")
        return result

    def build(self, node: ast.expr, function: Callable[..., sympy.Expr],
              *args: object) -> sympy.Expr:
        """Apply a sympy constructor and check what sympy's automatic evaluation made of it."""
        try:
            result = function(*args)
            ok = _finite_real(result)
        except Exception as exc:  # sympy is third-party code fed user input: report any failure
            self.fail(node, f"sympy cannot evaluate this: {type(exc).__name__}: {exc}")
        if not ok:
            self.fail(node, *_INVALID)
        return result

    def logic(self, node: ast.expr, function: Callable[..., Boolean], *args: object) -> Boolean:
        try:
            return function(*args)
        except Exception as exc:  # as in build()
            self.fail(node, f"sympy cannot evaluate this: {type(exc).__name__}: {exc}")

    def constant(self, node: ast.Constant, depth: int) -> sympy.Expr:
        value = node.value
        if type(value) is int:
            return self.build(node, sympy.Integer, value)
        if type(value) is not float:
            self.fail(node, "only decimal numbers are allowed as literals")
        if not math.isfinite(value):
            self.fail(node, f"the number {self.text(node)} is out of range for a double")
        literal = self.text(node)
        digits = len(re.sub(r"[eE].*", "", literal).replace(".", "").lstrip("0"))
        return self.build(node, sympy.Float, literal, max(15, digits))

    def name(self, node: ast.Name, depth: int) -> sympy.Expr:
        return self.reference(node, node.id)

    def attribute(self, node: ast.Attribute, depth: int) -> sympy.Expr:
        return self.reference(node, self.dotted(node))

    def reference(self, node: ast.expr, name: str) -> sympy.Expr:
        if name == "pi":
            return sympy.pi
        if name == "time":
            return TIME
        if name in _CALLABLE:
            self.fail(node, f"'{name}' is a function; call it as {name}(...)")
        return symbol(name)

    def dotted(self, node: ast.expr) -> str:
        """The variable name a Name or chain of Attributes spells, checked part by part."""
        parts = []
        inner = node
        while isinstance(inner, ast.Attribute):
            parts.append(inner.attr)
            inner = inner.value
        if not isinstance(inner, ast.Name):
            self.fail(node, "'.' may only join the parts of a dotted variable name such as plant.y",
                      "attributes of numbers, calls or parenthesised expressions do not exist")
        parts.append(inner.id)
        name = ".".join(reversed(parts))
        if self.text(node) != name:
            self.fail(node, "write dotted names without spaces or parentheses, e.g. plant.y")
        if len(parts) > 1:
            for part in parts:
                if part in RESERVED_NAMES:
                    self.fail(node, f"'{part}' is a built-in name and cannot be part of '{name}'")
        return name

    def unary(self, node: ast.UnaryOp, depth: int) -> sympy.Basic:
        if isinstance(node.op, ast.Not):
            return self.logic(node, sympy.Not, self.condition(node.operand, depth + 1))
        operand = self.number(node.operand, depth + 1)
        if isinstance(node.op, ast.USub):
            return self.build(node, operator.neg, operand)
        if isinstance(node.op, ast.UAdd):
            return operand
        self.fail(node, "this unary operator is not allowed")

    def binop(self, node: ast.BinOp, depth: int) -> sympy.Expr:
        links = []
        inner: ast.expr = node
        while isinstance(inner, ast.BinOp):  # walk the left spine: long sums do not nest deeper
            links.append(inner)
            inner = inner.left
        links.reverse()
        value = self.number(inner, depth + 1)
        runs = groupby(links, key=lambda link: isinstance(link.op, (ast.Add, ast.Sub)))
        for is_sum, group in runs:
            if is_sum:
                value = self.sum(value, list(group), depth)
                continue
            for link in group:
                value = self.binary(link, value, self.number(link.right, depth + 1))
        return value

    def sum(self, first: sympy.Expr, links: list[ast.BinOp], depth: int) -> sympy.Expr:
        # One Add for the whole run: sympy re-flattens a sum on every binary +, which is
        # quadratic in the number of terms, and Add's canonical form does not depend on grouping.
        terms = [first]
        for link in links:
            term = self.number(link.right, depth + 1)
            if isinstance(link.op, ast.Sub):
                term = self.build(link.right, operator.neg, term)
            terms.append(term)
        return self.build(links[-1], sympy.Add, *terms)

    def binary(self, link: ast.BinOp, left: sympy.Expr, right: sympy.Expr) -> sympy.Expr:
        """Multiply, divide or raise to a power; errors point at the right operand."""
        if isinstance(link.op, ast.Mult):
            return self.build(link.right, operator.mul, left, right)
        if isinstance(link.op, ast.Div):
            if right.is_Number and right.is_zero:
                self.fail(link.right, "division by zero", None)
            return self.build(link.right, operator.truediv, left, right)
        if isinstance(link.op, ast.Pow):
            return self.power(link, left, right)
        self.fail(link, "this operator is not allowed")

    def power(self, node: ast.BinOp, base: sympy.Expr, exponent: sympy.Expr) -> sympy.Expr:
        if base.is_Rational and exponent.is_Rational and abs(base) != 1 and base != 0:
            bits = max(base.p.bit_length(), base.q.bit_length())
            if abs(exponent) * bits > _MAX_EXACT_BITS:
                self.fail(node, "this power is out of range for a double", None)
        return self.build(node, sympy.Pow, base, exponent)

    def compare(self, node: ast.Compare, depth: int) -> Boolean:
        operands = [self.number(node.left, depth + 1)]
        operands += [self.number(item, depth + 1) for item in node.comparators]
        relations = []
        for op, left, right in zip(node.ops, operands, operands[1:]):
            relation = _COMPARISONS.get(type(op))
            if relation is None:
                self.fail(node, "this comparison is not allowed")
            relations.append(self.logic(node, relation, left, right))
        if len(relations) == 1:
            return relations[0]
        return self.logic(node, sympy.And, *relations)

    def boolop(self, node: ast.BoolOp, depth: int) -> Boolean:
        values = [self.condition(item, depth + 1) for item in node.values]
        return self.logic(node, sympy.And if isinstance(node.op, ast.And) else sympy.Or, *values)

    def call(self, node: ast.Call, depth: int) -> sympy.Expr:
        if not isinstance(node.func, ast.Name):
            self.fail(node.func, "only the built-in functions can be called")
        for item in node.keywords:
            self.fail(item, "keyword arguments are not allowed")
        for arg in node.args:
            if isinstance(arg, ast.Starred):
                self.fail(arg, "starred arguments are not allowed")
        name = node.func.id
        if name == "der":
            return self.derivative(node)
        if name == "pre":
            return pre(symbol(self.variable_argument(node, "pre")))
        if name == "if_else":
            return self.choice(node, depth)
        if name == "lookup":
            return self.table_lookup(node, depth)
        if name == "delay":
            self.check_arity(node, "delay", 2, 3)
            return self.build(node, delay, *(self.number(arg, depth + 1) for arg in node.args))
        if name == "noevent":
            self.check_arity(node, "noevent", 1, 1)
            return self.build(node, noevent, self.number(node.args[0], depth + 1))
        function = _FUNCTIONS.get(name)
        if function is None:
            self.fail(node.func, f"unknown function '{name}'")
        self.check_arity(node, name, function.arity,
                         _MAX_ARGUMENTS if function.variadic else function.arity)
        args = [self.number(arg, depth + 1) for arg in node.args]
        return self.build(node, function.build, *args)

    def table_lookup(self, node: ast.Call, depth: int) -> sympy.Expr:
        """lookup(table, x[, y]): the table by name, then one or two coordinates."""
        self.check_arity(node, "lookup", 2, 3)
        table = node.args[0]
        if not isinstance(table, ast.Name) or table.id in RESERVED_NAMES:
            self.fail(table, "lookup() takes a table's name first",
                      "declare the table under `tables:` and write lookup(name, x)")
        coordinates = [self.number(arg, depth + 1) for arg in node.args[1:]]
        return self.build(node, lookup, symbol(table.id), *coordinates)

    def check_arity(self, node: ast.Call, name: str, least: int, most: int) -> None:
        count = len(node.args)
        if least <= count <= most:
            return
        if least == most:
            expected = f"{least} argument{'s' if least != 1 else ''}"
        else:
            expected = f"{least} to {most} arguments"
        hint = "use intermediate variables for longer lists" if count > most else _HINT
        self.fail(node, f"{name}() takes {expected}, got {count}", hint)

    def choice(self, node: ast.Call, depth: int) -> sympy.Expr:
        """if_else(condition, a, b): a where the condition holds, b elsewhere."""
        self.check_arity(node, "if_else", 3, 3)
        condition = self.condition(node.args[0], depth + 1)
        a, b = (self.number(arg, depth + 1) for arg in node.args[1:])
        return self.build(node, lambda: sympy.Piecewise((a, condition), (b, True)))

    def derivative(self, node: ast.Call) -> sympy.Expr:
        arg = node.args[0] if len(node.args) == 1 else None
        if isinstance(arg, ast.Call) and isinstance(arg.func, ast.Name) and arg.func.id == "der":
            self.fail(arg, "der() cannot be nested",
                      "introduce a variable for the first derivative: der(x) = v, der(v) = ...")
        return der(symbol(self.variable_argument(node, "der")))

    def variable_argument(self, node: ast.Call, function: str) -> str:
        """The one variable name that der() or pre() applies to."""
        self.check_arity(node, function, 1, 1)
        arg = node.args[0]
        if not isinstance(arg, (ast.Name, ast.Attribute)):
            hint = ("differentiate variables one by one, e.g. der(x) + der(y)"
                    if function == "der" else "write pre(x) for each variable x, e.g. -e*pre(v)")
            self.fail(arg, f"{function}() takes a variable name", hint)
        name = self.dotted(arg)
        if name in RESERVED_NAMES:
            self.fail(arg, f"'{name}' is a built-in name, not a variable")
        return name


_HANDLERS: dict[type, Callable[[_Builder, ast.expr, int], sympy.Basic]] = {
    ast.Constant: _Builder.constant,
    ast.Name: _Builder.name,
    ast.Attribute: _Builder.attribute,
    ast.UnaryOp: _Builder.unary,
    ast.BinOp: _Builder.binop,
    ast.Compare: _Builder.compare,
    ast.BoolOp: _Builder.boolop,
    ast.Call: _Builder.call,
}
