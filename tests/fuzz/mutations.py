"""Mutation strategies over the shipped model files: each takes a random source and the
bytes of a model file and returns mutated bytes."""
from __future__ import annotations

import random
import re
from pathlib import Path
from typing import Callable

REPO = Path(__file__).resolve().parents[2]
SEED_DIRS = ("models", "examples")

Mutation = Callable[[random.Random, bytes], bytes]

_VALUE = re.compile(rb"(?<=: )[^\s{}\[\],#][^\n{}\[\],#]*")
_KEY = re.compile(rb"^(\s*)([A-Za-z_][A-Za-z0-9_]*)(?=:)", re.MULTILINE)
_NUMBER = re.compile(rb"(?<![A-Za-z_.])\d+(\.\d+)?([eE][+-]?\d+)?")
_UNIT_VALUE = re.compile(rb"(?<=unit: )[^\s,}\n]+")
_LIST_ITEM = re.compile(rb"(?<=[\[,] )[^\s\[\]{},][^\[\]{},\n]*")
_EQUATION = re.compile(rb"(?<=\n  - )[^\n]*=[^\n]*")

TAGS = (b"!!python/object/apply:os.system [echo]", b"!!python/name:os.system", b"!!int",
        b"!!bool", b"!!timestamp", b"!!float", b"!!str", b"!!null", b"!!binary", b"!!set",
        b"!!omap", b"!!map", b"!!seq", b"!custom", b"!<tag:yaml.org,2002:int>",
        b"!!timestamp 2001-12-14", b"!!int 0x7fffffff", b"!!bool yes")

UNIT_ATOMS = ("m", "s", "kg", "N", "Pa", "rad", "mm", "bar", "K", "degC", "V", "A", "Hz",
              "deg", "1", "%", "meter", "foo", "e", "0", "2", "-1", "9", "1e308", "pi",
              "µm", "Ω", "_", "dimensionless", "m_e", "inf", "nan")
UNIT_GLUE = ("*", "/", "^", "**", "(", ")", " ", "", "^-", "^(1/2)", "^9^9", "·", ".", "-",
             "+", ",", "[", "]")


def seed_files() -> list[Path]:
    """Every model file shipped in the repository."""
    return sorted(p for d in SEED_DIRS for p in (REPO / d).rglob("*.yaml"))


def random_unit(rng: random.Random) -> str:
    pieces = [rng.choice(UNIT_ATOMS)]
    for _ in range(rng.randrange(8)):
        pieces += [rng.choice(UNIT_GLUE), rng.choice(UNIT_ATOMS)]
    return "".join(pieces)


def random_expression(rng: random.Random, names: list[str], depth: int = 0) -> str:
    if depth > 4 or rng.random() < 0.3:
        return rng.choice(names + ["1", "0", "2.5", "1e308", "pi", "time", "0.0", "1e-400",
                                   "9" * rng.randrange(1, 400)])
    pick = rng.randrange(5)
    if pick == 0:
        op = rng.choice(["+", "-", "*", "/", "^", "**", "<", "==", " and ", " or ", "%", ","])
        return (random_expression(rng, names, depth + 1) + op
                + random_expression(rng, names, depth + 1))
    if pick == 1:
        func = rng.choice(["sin", "sqrt", "log", "exp", "abs", "min", "max", "if_else", "der",
                           "atan2", "sign", "floor", "foo", "__import__"])
        args = [random_expression(rng, names, depth + 1) for _ in range(rng.randrange(4))]
        return f"{func}({', '.join(args)})"
    if pick == 2:
        return "(" + random_expression(rng, names, depth + 1) + ")"
    if pick == 3:
        return rng.choice(["-", "not ", "+"]) + random_expression(rng, names, depth + 1)
    return random_expression(rng, names, depth + 1) + "^" + random_expression(rng, names, 5)


def _lines(data: bytes) -> list[bytes]:
    return data.split(b"\n")


def _replace_match(rng: random.Random, data: bytes, pattern: re.Pattern[bytes],
                   make: Callable[[bytes], bytes]) -> bytes:
    matches = list(pattern.finditer(data))
    if not matches:
        return data
    m = rng.choice(matches)
    return data[:m.start()] + make(m.group()) + data[m.end():]


def byte_flip(rng: random.Random, data: bytes) -> bytes:
    buf = bytearray(data)
    for _ in range(rng.randrange(1, 6)):
        if buf:
            buf[rng.randrange(len(buf))] ^= 1 << rng.randrange(8)
    return bytes(buf)


def delete_line(rng: random.Random, data: bytes) -> bytes:
    lines = _lines(data)
    del lines[rng.randrange(len(lines))]
    return b"\n".join(lines)


def duplicate_line(rng: random.Random, data: bytes) -> bytes:
    lines = _lines(data)
    i = rng.randrange(len(lines))
    lines.insert(rng.randrange(len(lines)), lines[i])
    return b"\n".join(lines)


def reindent_line(rng: random.Random, data: bytes) -> bytes:
    lines = _lines(data)
    i = rng.randrange(len(lines))
    lines[i] = b" " * rng.randrange(6) + lines[i].lstrip()
    return b"\n".join(lines)


def swap_values(rng: random.Random, data: bytes) -> bytes:
    matches = list(_VALUE.finditer(data))
    if len(matches) < 2:
        return data
    a, b = sorted(rng.sample(matches, 2), key=lambda m: m.start())
    return (data[:a.start()] + b.group() + data[a.end():b.start()] + a.group()
            + data[b.end():])


def insert_tag(rng: random.Random, data: bytes) -> bytes:
    return _replace_match(rng, data, _VALUE, lambda v: rng.choice(TAGS) + b" " + v)


def deep_nesting(rng: random.Random, data: bytes) -> bytes:
    depth = rng.choice([50, 500, 2000, 20000])
    if rng.random() < 0.5:
        nested = b"[" * depth + b"1" + b"]" * depth
    else:
        nested = b"{a: " * depth + b"1" + b"}" * depth
    return _replace_match(rng, data, _VALUE, lambda v: nested)


def huge_number(rng: random.Random, data: bytes) -> bytes:
    digits = rng.choice([20, 400, 4301, 50000])
    choices = [b"9" * digits, b"1e" + b"9" * rng.randrange(1, 12), b"0x" + b"f" * digits,
               b"-" + b"9" * digits + b".5", b"1" + b"0" * digits + b"e-" + str(digits).encode(),
               b".nan", b"-.inf", b"1_000_000", b"0o777", b"1" * digits + b"/3"]
    return _replace_match(rng, data, _NUMBER, lambda v: rng.choice(choices))


def long_name(rng: random.Random, data: bytes) -> bytes:
    length = rng.choice([65, 300, 5000, 100000])
    name = b"N" + b"a" * length
    return _replace_match(rng, data, _KEY, lambda key: key[:len(key) - len(key.lstrip())] + name)


def long_model_name(rng: random.Random, data: bytes) -> bytes:
    length = rng.choice([65, 300, 5000])
    return re.sub(rb"^model: .*$", b"model: M" + b"x" * length, data, count=1,
                  flags=re.MULTILINE)


def random_unit_string(rng: random.Random, data: bytes) -> bytes:
    unit = random_unit(rng).encode()
    quoted = b'"' + unit.replace(b"\\", b"").replace(b'"', b"") + b'"'
    return _replace_match(rng, data, _UNIT_VALUE, lambda v: quoted)


def _names(data: bytes) -> list[str]:
    return sorted({m.group(2).decode() for m in _KEY.finditer(data)} - {"model"}) or ["x"]


def random_equation(rng: random.Random, data: bytes) -> bytes:
    names = _names(data)
    lhs = random_expression(rng, names)
    rhs = random_expression(rng, names)
    text = f'"{lhs} = {rhs}"'.encode()
    return _replace_match(rng, data, _EQUATION, lambda v: text)


def random_value(rng: random.Random, data: bytes) -> bytes:
    """Any value or list item becomes a random expression: every field that reads one."""
    text = f'"{random_expression(rng, _names(data))}"'.encode()
    return _replace_match(rng, data, rng.choice([_VALUE, _LIST_ITEM]), lambda v: text)


def control_chars(rng: random.Random, data: bytes) -> bytes:
    chars = [b"\x00", b"\x01", b"\x07", b"\x1b", b"\x7f", b"\xc2\x85", b"\xe2\x80\xa8",
             b"\xef\xbb\xbf", b"\t", b"\r", b"\x0b", b"\x0c", b"\xef\xbf\xbe"]
    pos = rng.randrange(len(data) + 1)
    return data[:pos] + rng.choice(chars) + data[pos:]


def invalid_utf8(rng: random.Random, data: bytes) -> bytes:
    bad = [b"\xff", b"\xc3", b"\xe2\x82", b"\xed\xa0\x80", b"\xf8\x88\x80\x80\x80", b"\x80",
           b"\xc0\xaf"]
    pos = rng.randrange(len(data) + 1)
    return data[:pos] + rng.choice(bad) + data[pos:]


def truncate(rng: random.Random, data: bytes) -> bytes:
    return data[:rng.randrange(len(data) + 1)]


def alias_bomb(rng: random.Random, data: bytes) -> bytes:
    """Billion-laughs style: a few lines of anchors that expand to a huge tree."""
    width = rng.choice([3, 10, 60])
    levels = rng.choice([2, 3, 5])
    lines = [f"x0: &a0 [{', '.join(['1'] * width)}]"]
    for k in range(1, levels):
        lines.append(f"x{k}: &a{k} [{', '.join([f'*a{k - 1}'] * width)}]")
    bomb = ("blocks:\n  G:\n    ss: {A: *a%d, B: *a%d, C: *a%d, D: 0}\n    input: 0\n"
            "    output: ybomb\n" % (levels - 1, levels - 2 if levels > 2 else 0, 0))
    anchors = "".join(f"{line}\n" for line in lines)
    return data + b"\nfuzz_anchors:\n" + _indent(anchors) + bomb.encode()


def _indent(text: str) -> bytes:
    return "".join(f"  {line}\n" for line in text.splitlines()).encode()


def splice(rng: random.Random, data: bytes) -> bytes:
    other = _lines(rng.choice(seed_files()).read_bytes())
    lines = _lines(data)
    lines.insert(rng.randrange(len(lines) + 1), rng.choice(other))
    return b"\n".join(lines)


def value_kind(rng: random.Random, data: bytes) -> bytes:
    kinds = [b"[]", b"{}", b"null", b"~", b"true", b"[1, 2]", b"{a: 1}", b"''", b"2001-12-14",
             b"|\n    x", b"&anchor 1", b"*undefined", b"? complex key", b'"\\ud800"',
             b'"a\\0b"', b'"\\x85\\u2028x"', b'"\\e[31m"', b'"\\U0010ffff"', b"'it''s'"]
    return _replace_match(rng, data, _VALUE, lambda v: rng.choice(kinds))


MUTATIONS: dict[str, Mutation] = {f.__name__: f for f in (
    byte_flip, delete_line, duplicate_line, reindent_line, swap_values, insert_tag,
    deep_nesting, huge_number, long_name, long_model_name, random_unit_string,
    random_equation, random_value, control_chars, invalid_utf8, truncate, alias_bomb, splice, value_kind)}


def mutate(rng: random.Random, data: bytes) -> tuple[bytes, list[str]]:
    """Apply one to three random strategies; return the bytes and the strategies' names."""
    names = [rng.choice(list(MUTATIONS)) for _ in range(rng.choice((1, 1, 2, 3)))]
    for name in names:
        data = MUTATIONS[name](rng, data)
    return data, names
