"""Identifier rules: what a model may call things, and how names reach C."""
from __future__ import annotations

import re

from dynco.dsl.limits import MAX_NAME_CHARS
from dynco.dsl.source import DyncoError, SourceLoc

IDENTIFIER = re.compile(r"[A-Za-z][A-Za-z0-9_]*\Z")

C_KEYWORDS = frozenset("""
auto break case char const continue default do double else enum extern float for goto if
inline int long register restrict return short signed sizeof static struct switch typedef
union unsigned void volatile while _Bool _Complex _Imaginary bool true false NULL main
""".split())

C_LIBRARY_MACROS = frozenset("""
BUFSIZ CHAR_BIT CHAR_MAX CHAR_MIN CLOCKS_PER_SEC DBL_DIG DBL_EPSILON DBL_MANT_DIG DBL_MAX
DBL_MAX_10_EXP DBL_MAX_EXP DBL_MIN DBL_MIN_10_EXP DBL_MIN_EXP DECIMAL_DIG E2BIG EACCES
EADDRINUSE EADDRNOTAVAIL EADV EAFNOSUPPORT EAGAIN EALREADY EBADE EBADF EBADFD EBADMSG EBADR
EBADRQC EBADSLT EBFONT EBUSY ECANCELED ECHILD ECHRNG ECOMM ECONNABORTED ECONNREFUSED
ECONNRESET EDEADLK EDEADLOCK EDESTADDRREQ EDOM EDOTDOT EDQUOT EEXIST EFAULT EFBIG EHOSTDOWN
EHOSTUNREACH EHWPOISON EIDRM EILSEQ EINPROGRESS EINTR EINVAL EIO EISCONN EISDIR EISNAM
EKEYEXPIRED EKEYREJECTED EKEYREVOKED EL2HLT EL2NSYNC EL3HLT EL3RST ELIBACC ELIBBAD ELIBEXEC
ELIBMAX ELIBSCN ELNRNG ELOOP EMEDIUMTYPE EMFILE EMLINK EMSGSIZE EMULTIHOP ENAMETOOLONG
ENAVAIL ENETDOWN ENETRESET ENETUNREACH ENFILE ENOANO ENOBUFS ENOCSI ENODATA ENODEV ENOENT
ENOEXEC ENOKEY ENOLCK ENOLINK ENOMEDIUM ENOMEM ENOMSG ENONET ENOPKG ENOPROTOOPT ENOSPC ENOSR
ENOSTR ENOSYS ENOTBLK ENOTCONN ENOTDIR ENOTEMPTY ENOTNAM ENOTRECOVERABLE ENOTSOCK ENOTSUP
ENOTTY ENOTUNIQ ENXIO EOF EOPNOTSUPP EOVERFLOW EOWNERDEAD EPERM EPFNOSUPPORT EPIPE EPROTO
EPROTONOSUPPORT EPROTOTYPE ERANGE EREMCHG EREMOTE EREMOTEIO ERESTART ERFKILL EROFS ESHUTDOWN
ESOCKTNOSUPPORT ESPIPE ESRCH ESRMNT ESTALE ESTRPIPE ETIME ETIMEDOUT ETOOMANYREFS ETXTBSY
EUCLEAN EUNATCH EUSERS EWOULDBLOCK EXDEV EXFULL EXIT_FAILURE EXIT_SUCCESS FILENAME_MAX
FLT_DIG FLT_EPSILON FLT_EVAL_METHOD FLT_MANT_DIG FLT_MAX FLT_MAX_10_EXP FLT_MAX_EXP FLT_MIN
FLT_MIN_10_EXP FLT_MIN_EXP FLT_RADIX FLT_ROUNDS FOPEN_MAX FP_ILOGB0 FP_ILOGBNAN FP_INFINITE
FP_NAN FP_NORMAL FP_SUBNORMAL FP_ZERO HUGE_VAL HUGE_VALF HUGE_VALL INFINITY INT16_C
INT16_MAX INT16_MIN INT32_C INT32_MAX INT32_MIN INT64_C INT64_MAX INT64_MIN INT8_C INT8_MAX
INT8_MIN INTMAX_C INTMAX_MAX INTMAX_MIN INTPTR_MAX INTPTR_MIN INT_FAST16_MAX INT_FAST16_MIN
INT_FAST32_MAX INT_FAST32_MIN INT_FAST64_MAX INT_FAST64_MIN INT_FAST8_MAX INT_FAST8_MIN
INT_LEAST16_MAX INT_LEAST16_MIN INT_LEAST32_MAX INT_LEAST32_MIN INT_LEAST64_MAX
INT_LEAST64_MIN INT_LEAST8_MAX INT_LEAST8_MIN INT_MAX INT_MIN LDBL_DIG LDBL_EPSILON
LDBL_MANT_DIG LDBL_MAX LDBL_MAX_10_EXP LDBL_MAX_EXP LDBL_MIN LDBL_MIN_10_EXP LDBL_MIN_EXP
LLONG_MAX LLONG_MIN LONG_MAX LONG_MIN L_tmpnam MATH_ERREXCEPT MATH_ERRNO MB_CUR_MAX
MB_LEN_MAX NAN NULL PTRDIFF_MAX PTRDIFF_MIN RAND_MAX SCHAR_MAX SCHAR_MIN SEEK_CUR SEEK_END
SEEK_SET SHRT_MAX SHRT_MIN SIG_ATOMIC_MAX SIG_ATOMIC_MIN SIZE_MAX TMP_MAX UCHAR_MAX UINT16_C
UINT16_MAX UINT32_C UINT32_MAX UINT64_C UINT64_MAX UINT8_C UINT8_MAX UINTMAX_C UINTMAX_MAX
UINTPTR_MAX UINT_FAST16_MAX UINT_FAST32_MAX UINT_FAST64_MAX UINT_FAST8_MAX UINT_LEAST16_MAX
UINT_LEAST32_MAX UINT_LEAST64_MAX UINT_LEAST8_MAX UINT_MAX ULLONG_MAX ULONG_MAX USHRT_MAX
WCHAR_MAX WCHAR_MIN WINT_MAX WINT_MIN errno fpclassify isfinite isgreater isgreaterequal
isinf isless islessequal islessgreater isnan isnormal isunordered math_errhandling offsetof
signbit stderr stdin stdout va_arg va_copy va_end va_start
""".split())
"""Macros of the C standard headers generated code includes (glibc, -std=c99): a struct
field or variable of that name would be replaced by the preprocessor."""

C_STANDARD_HEADERS = frozenset("""
assert complex ctype errno fenv float inttypes iso646 limits locale math setjmp signal
stdarg stdbool stddef stdint stdio stdlib string tgmath time wchar wctype
""".split())
"""A model whose file stem is one of these would shadow the system header of that name."""

BUILTIN_NAMES = frozenset("""
time pi der sin cos tan asin acos atan atan2 sinh cosh tanh exp log log10 sqrt abs sign
min max floor ceil if_else and or not
""".split())

GENERATED_PREFIXES = ("dy_", "dynco", "DY_", "DYNCO")


def check_identifier(name: str, loc: SourceLoc, what: str) -> None:
    """Raise a located error unless `name` may name a model element."""
    check_length(name, loc, what)
    if not isinstance(name, str) or not IDENTIFIER.match(name):
        raise DyncoError(
            f"{what} name {name!r} is not a valid identifier", loc,
            "use letters, digits and single underscores, starting with a letter")
    if "__" in name:
        raise DyncoError(
            f"{what} name {name!r} contains a double underscore", loc,
            "double underscores are reserved: dynco joins component names with them in C")
    if name in C_KEYWORDS:
        raise DyncoError(f"{what} name {name!r} is a C keyword", loc,
                         f"rename it, e.g. {name}_")
    if name in C_LIBRARY_MACROS:
        raise DyncoError(f"{what} name {name!r} is a macro of the C standard library", loc,
                         f"rename it, e.g. {name}_")
    if name in BUILTIN_NAMES:
        raise DyncoError(f"{what} name {name!r} is a built-in of the expression language",
                         loc, f"rename it, e.g. {name}_")
    if name.startswith(GENERATED_PREFIXES):
        raise DyncoError(f"{what} name {name!r} clashes with dynco's generated identifiers",
                         loc, "names may not start with dy_ or dynco")


def check_new_name(name: str, loc: SourceLoc, what: str,
                   declared: dict[str, SourceLoc]) -> None:
    """A valid identifier that no other declaration of the model already uses."""
    check_identifier(name, loc, what)
    if name in declared:
        raise DyncoError(f"duplicate name {name!r}: the {what} clashes with a declaration "
                         f"at line {declared[name].line}", loc,
                         "every name of a model must be unique")


def check_model_name(name: str, loc: SourceLoc) -> None:
    """Raise a located error unless `name` may name a model (its C file stem is free)."""
    check_length(name, loc, "model")
    if not isinstance(name, str) or not IDENTIFIER.match(name):
        raise DyncoError(f"model name {name!r} is not a valid identifier", loc,
                         "use letters, digits and underscores, starting with a letter")
    stem = c_stem(name)
    if stem == "dy" or stem.startswith(("dy_", "dynco")):
        raise DyncoError(f"model name {name!r} clashes with dynco's generated identifiers "
                         f"(its C files are named {stem}...)", loc,
                         "model names may not start with Dy or Dynco followed by a capital, "
                         "an underscore or nothing")
    if stem in C_STANDARD_HEADERS:
        raise DyncoError(f"model name {name!r} would generate {stem}.h, which shadows the C "
                         "standard header of that name", loc, f"rename it, e.g. {name}Model")


def check_length(name: object, loc: SourceLoc, what: str) -> None:
    """Names become C identifiers and file names, whose length is bounded."""
    if isinstance(name, str) and len(name) > MAX_NAME_CHARS:
        raise DyncoError(f"this {what} name has {len(name)} characters; a name may have at "
                         f"most {MAX_NAME_CHARS}", loc, "choose a shorter name")


def c_stem(model_name: str) -> str:
    """The lower-case file stem of a model: HydraulicActuator -> hydraulic_actuator."""
    return re.sub(r"(?<=[a-z0-9])(?=[A-Z])|(?<=[A-Z])(?=[A-Z][a-z])", "_", model_name).lower()


def c_identifier(flat_name: str) -> str:
    """The C identifier of a flattened dotted name: `plant.y` -> `plant__y` (injective)."""
    return flat_name.replace(".", "__")


def claim_name(seen: dict[str, SourceLoc], name: str, loc: SourceLoc, kind: str) -> None:
    """Check `name` as an identifier new to `seen` (a model's names), then add it."""
    check_identifier(name, loc, kind)
    if name in seen:
        raise DyncoError(f"duplicate name {name!r}: the {kind} clashes with a declaration "
                         f"at line {seen[name].line}", loc, "every name of a model must be unique")
    seen[name] = loc
