"""The names a mechanism's generated code uses, and what it refuses of a mechanism.

:func:`c_identifier` makes a mechanism's name the prefix of its files, C symbols and macros;
:func:`check_names` refuses a mechanism whose variable or parameter names the generated code
uses itself (its temporaries, a keyword or a function of C, Python or Octave, a macro or type
of the C headers, an output's name) or whose systems exceed :data:`MAX_DIMENSION` (private part
of :mod:`orthoglide_cas.codegen`, re-exported by :mod:`._mechanism`).
"""

from __future__ import annotations

import keyword
import re

from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.codegen._constants import constant_name
from orthoglide_cas.codegen._interface import Interface
from orthoglide_cas.mechanism import Mechanism
from orthoglide_cas.mechanisms.orthoglide.symbolic import K_SYMBOLS

__all__ = ["MAX_DIMENSION", "c_identifier", "check_names"]

#: The largest number of joints or pose variables the symbolic (adjugate) solves accept.
MAX_DIMENSION = 4

_C_KEYWORDS = frozenset(
    "auto break case char const continue default do double else enum extern float for goto "
    "if inline int long register restrict return short signed sizeof static struct switch "
    "typedef union unsigned void volatile while _Bool _Complex _Imaginary".split())
#: Names of the generated code (C locals and math functions, Python helpers and builtins
#: used, Octave functions used and keywords) that a mechanism's variable must not take.
_RESERVED = frozenset(
    "n m i j i0 it bad bad_params status converged scale scale0 size pass valid shape sz "
    "active singular failed done numpy float bool range sqrt fabs fmax DBL_MAX NAN "
    "abs max min any zeros true false isfinite bitor uint8 int8 NaN Inf nan inf end function "
    "endfunction endfor endif for while if else elseif break return "
    "deta detb tola tolb hada hadb cos sin atan2 arctan2".split()) | _C_KEYWORDS
#: C: later keywords (C11, C23), and the identifiers and macros of the headers the generated C
#: includes (<math.h> with glibc's ``M_`` constants, <float.h>, <stddef.h>) or a caller's
#: program is likely to (<stdlib.h>, <stdint.h>, <errno.h>): a variable named ``M_PI``,
#: ``NULL``, ``INFINITY``, ``HUGE_VAL`` or ``size_t`` would not compile.
_C_LIBRARY = frozenset(
    "_Alignas _Alignof _Atomic _Generic _Noreturn _Static_assert _Thread_local alignas alignof "
    "bool constexpr false nullptr static_assert thread_local true typeof typeof_unqual "
    "NULL offsetof size_t ptrdiff_t wchar_t max_align_t nullptr_t "
    "HUGE_VAL HUGE_VALF HUGE_VALL INFINITY NAN FP_INFINITE FP_NAN FP_NORMAL FP_SUBNORMAL FP_ZERO "
    "FP_FAST_FMA FP_FAST_FMAF FP_FAST_FMAL FP_ILOGB0 FP_ILOGBNAN MATH_ERRNO MATH_ERREXCEPT "
    "math_errhandling float_t double_t fpclassify isfinite isinf isnan isnormal signbit "
    "isgreater isgreaterequal isless islessequal islessgreater isunordered "
    "acos asin atan atan2 cos sin tan acosh asinh atanh cosh sinh tanh exp exp2 expm1 frexp "
    "ilogb ldexp log log10 log1p log2 logb modf scalbn scalbln cbrt fabs hypot pow sqrt erf erfc "
    "lgamma tgamma ceil floor nearbyint rint lrint llrint round lround llround trunc fmod "
    "remainder remquo copysign nan nextafter nexttoward fdim fmax fmin fma "
    "j0 j1 jn y0 y1 yn gamma drem finite significand exp10 pow10 sincos "
    "DECIMAL_DIG FLT_EVAL_METHOD FLT_RADIX FLT_ROUNDS "
    "EXIT_SUCCESS EXIT_FAILURE RAND_MAX MB_CUR_MAX malloc calloc realloc free abort exit atexit "
    "abs labs llabs div ldiv lldiv atof atoi atol strtod strtol qsort bsearch rand srand "
    "errno EDOM ERANGE EILSEQ SIZE_MAX PTRDIFF_MIN PTRDIFF_MAX WCHAR_MIN WCHAR_MAX "
    "main".split())
#: Patterns of reserved C names: the libraries' float and integer limit macros (``DBL_MAX``,
#: ``INT64_MAX``), the <math.h> variants (``sinf``, ``sqrtl``), ``M_`` constants, ``_t``
#: types (POSIX), and ``__`` anywhere.
_C_PATTERN = re.compile(
    r"(DBL|FLT|LDBL)_[A-Z0-9_]+|M_[A-Za-z0-9_]+|u?int(_least|_fast)?[0-9]+_t|u?int(ptr|max)_t"
    r"|U?INT[A-Z0-9_]*_(MAX|MIN|C)|[A-Za-z0-9_]*_t|[A-Za-z0-9_]*__[A-Za-z0-9_]*"
    r"|(acos|asin|atan2?|cos|sin|tan|acosh|asinh|atanh|cosh|sinh|tanh|exp2?|expm1|frexp|ilogb"
    r"|ldexp|log(10|1p|2|b)?|modf|scalbl?n|cbrt|fabs|hypot|pow|sqrt|erfc?|lgamma|tgamma|ceil"
    r"|floor|nearbyint|l?l?rint|l?l?round|trunc|fmod|remainder|remquo|copysign|nan|nextafter"
    r"|nexttoward|fdim|fmax|fmin|fma)[fl]")
#: Python: the builtins and modules a generated module uses or a caller meets (``np``,
#: ``math``); Octave: keywords and built-in constants and functions the code may call.
_SCRIPT_RESERVED = frozenset(
    "np numpy math None True False print len int str list dict tuple object type isinstance "
    "ValueError TypeError ArithmeticError ZeroDivisionError Exception all sum "
    "pi Inf NaN NA realmax realmin intmax intmin nargin nargout varargin varargout ans "
    "case catch classdef continue do end_try_catch end_unwind_protect endclassdef "
    "endenumeration endevents endmethods endparfor endproperties endswitch endwhile "
    "enumeration events global methods otherwise parfor persistent properties switch try "
    "until unwind_protect unwind_protect_cleanup error size numel isreal ones isscalar "
    "isnumeric columns rows".split())
_RESERVED = _RESERVED | _C_LIBRARY | _SCRIPT_RESERVED
#: The generated temporaries: CSE ``t``, roots ``rad``/``sq``, denominators ``den``/``dg``,
#: reciprocals ``inv``/``rinv``/``pr``, bases ``b``, hoisted ``g``, Newton ``delta``,
#: thresholds ``tol``, Eq. 15's sums ``rss``, and the C output locals/arguments ``o_``/``out_``.
_TEMPORARY = re.compile(r"(t|rad|sq|den|dg|inv|rinv|pr|b|g|delta|tol|rss)[0-9]+|o_.*|out_.*|_.*")


def c_identifier(name: str) -> str:
    """``name`` as a C identifier: other characters become ``_``, lower case, a leading digit
    gets ``m_``.

    Parameters
    ----------
    name : str
        A mechanism's (or any) name.

    Returns
    -------
    str
        A valid C identifier, not a C keyword (``mechanism`` for a name with no usable
        character).

    Examples
    --------
    >>> c_identifier("linear_delta"), c_identifier("3-RPR"), c_identifier("Bi Glide")
    ('linear_delta', 'm_3_rpr', 'bi_glide')
    """
    out = re.sub(r"[^0-9a-z_]+", "_", name.strip().lower()).strip("_") or "mechanism"
    if out[0].isdigit():
        out = "m_" + out
    if out in _C_KEYWORDS:
        out += "_"
    return out


def _output_names(mech: Mechanism) -> set[str]:
    joints = [s.name for s in mech.joints]
    pose = [s.name for s in mech.pose]
    k, m, r = len(joints), len(pose), len(mech.relations)
    names = {f"f{i + 1}" for i in range(k)} | {f"r{i + 1}" for i in range(r)}
    names |= {"det_a", "det_b"} | {f"j{i + 1}{j + 1}" for i in range(m) for j in range(k)}
    names |= {f"{j}_ddot" for j in joints} | {f"d{p}" for p in pose}
    names |= {f"e{i + 1}" for i in range(k)}
    if mech.angle_pairs:  # Eq. 15's dphi
        from orthoglide_cas.mechanism.angles import interface_names

        names |= {f"d{p}" for p in interface_names(mech)}
    return names


def check_names(mech: Mechanism, params: str = "fixed") -> None:
    """Refuse a mechanism whose variable or parameter names the generated code uses itself.

    Raises
    ------
    InputError
        Naming the variable and why.

    Examples
    --------
    >>> from orthoglide_cas.mechanism import Mechanism
    >>> m = Mechanism(name="m", joints=["t0"], pose=["x"], constraints=["x - t0"],
    ...               home={"x": 0, "t0": 0})
    >>> check_names(m)
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.exceptions.InputError: codegen: the variable name 't0' of m is a name of
    the generated code (a temporary, a keyword or a function it uses, or a macro or type of the
    C headers, such as M_PI, NULL or size_t); rename it
    """
    names = [s.name for s in (*mech.joints, *mech.pose)]
    if params == "args":
        names += list(mech.params)
    outputs = _output_names(mech) | {k.name for k in K_SYMBOLS}
    for name in names:
        if (name in _RESERVED or _TEMPORARY.fullmatch(name) or _C_PATTERN.fullmatch(name)
                or keyword.iskeyword(name)):
            raise InputError(f"codegen: the variable name {name!r} of {mech.name} is a name of "
                             "the generated code (a temporary, a keyword or a function it "
                             "uses, or a macro or type of the C headers, such as M_PI, NULL "
                             "or size_t); rename it")
        if name in outputs:
            raise InputError(f"codegen: the variable name {name!r} of {mech.name} is the name "
                             "of an output of the generated code; rename it")
    if mech.angle_pairs:
        Interface(mech)  # refuses an interface angle named like a variable
    if params == "fixed" and mech.algebraic_params:
        taken = {s.name for s in (*mech.joints, *mech.pose)} | set(mech.params)
        if mech.angle_pairs:
            it = Interface(mech)
            taken |= {s.name for s in (*it.symbols, *it.dot, *it.ddot)}
        seen: set[str] = set()
        for sym in mech.algebraic_params:
            const = constant_name(sym)
            if (const in taken - {sym.name} or const in seen or const in _RESERVED
                    or _TEMPORARY.fullmatch(const) or _C_PATTERN.fullmatch(const)):
                raise InputError(f"codegen: the constant {const} of the algebraic parameter "
                                 f"{sym.name} of {mech.name} is also a name of the mechanism "
                                 "or of the generated code; rename the parameter")
            seen.add(const)
    dims = {"joints": len(mech.joints), "pose variables": len(mech.pose)}
    for what, n in dims.items():
        if n > MAX_DIMENSION:
            raise InputError(f"codegen: {mech.name} has {n} {what}; the generated linear "
                             f"solves are symbolic (adjugate) and accept at most "
                             f"{MAX_DIMENSION}")
