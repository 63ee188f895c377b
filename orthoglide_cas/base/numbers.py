"""Strict conversion of user-given numbers: exact rationals, finite floats, bounded integers.

No user string reaches ``eval`` or :func:`sympy.sympify` here: strings are parsed by a
regular expression (an integer, a decimal with an optional exponent, or ``p/q``), in the spirit
of the polynomial tokenizer of :mod:`orthoglide_cas.base.parse`.  :func:`to_decimal` and
:func:`from_decimal` are the exact text of integers of any size, for the cache and the
elimination engines' input and output.

How a float becomes exact
-------------------------
A float ``x`` stands for the **shortest decimal that reads back as x** (``repr(x)``), and that
decimal is kept exactly: ``310.5 → 621/2``, ``0.1 → 1/10``, ``141.4213562373095 →
1414213562373095/10**13`` (never ``100*sqrt(2)``, which is what :func:`sympy.nsimplify` makes
of it).  The binary value of a float is not what a person typed; its shortest decimal is.  Give
a :class:`fractions.Fraction` (or a string ``"p/q"``) for any other rational.

Bad input raises :class:`~orthoglide_cas.base.exceptions.InputError` naming the argument: a bool,
NaN, ±inf, a string that is not a plain number, a number outside the stated range (``10**400``
as a length), anything that is not a real number.

Examples
--------
>>> exact_rational(310.5, "l")
621/2
>>> exact_rational("-3/4", "k")
-3/4
>>> exact_rational("__import__('os').getpid()", "l")
Traceback (most recent call last):
...
orthoglide_cas.base.exceptions.InputError: l must be an integer, a decimal or a fraction p/q,
got "__import__('os').getpid()"
"""

from __future__ import annotations

import decimal
import math
import numbers
import re
from fractions import Fraction

import numpy as np
import sympy as sp

from orthoglide_cas.base.exceptions import InputError

__all__ = ["show", "binary_fraction", "exact_rational", "exact_fraction", "finite_float",
           "bounded_int", "to_decimal", "from_decimal", "is_decimal_text"]

#: A plain number as text: sign, digits with an optional point, an optional exponent; or p/q.
#: ASCII digits only, for every number a user gives (``\d``, ``int()``, ``float()`` and
#: ``Fraction()`` also take Arabic-Indic ``١٢`` or fullwidth ``１２`` digits; the cache and the
#: engines do not).
_DECIMAL = re.compile(r"[+-]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE]([+-]?[0-9]+))?")
_FRACTION = re.compile(r"[+-]?[0-9]+/[0-9]+")
#: Longest accepted number text and largest decimal exponent (``1e999999999`` would make a
#: billion-digit integer).
_MAX_TEXT = 400
_MAX_EXPONENT = 400


def is_decimal_text(text: str) -> bool:
    """Whether ``text`` is a plain decimal number in ASCII: sign, digits, an optional point and
    exponent (the one rule for numbers typed by a user; ``"1_000"``, ``"0x10"``, ``"١٢"``,
    ``"１２"`` are not).

    Parameters
    ----------
    text : str
        The text, surrounding spaces allowed.

    Returns
    -------
    bool

    Examples
    --------
    >>> is_decimal_text("-1.5e3"), is_decimal_text("\u0661\u0662"), is_decimal_text("\uff11")
    (True, False, False)
    """
    return isinstance(text, str) and _DECIMAL.fullmatch(text.strip()) is not None


def _kind(value) -> str:
    return type(value).__name__


def _parse_text(text: str, name: str) -> Fraction:
    stripped = text.strip()
    bad = InputError(f"{name} must be an integer, a decimal or a fraction p/q, got {text!r}")
    if len(stripped) > _MAX_TEXT:
        raise InputError(f"{name}: number text longer than {_MAX_TEXT} characters")
    m = _DECIMAL.fullmatch(stripped)
    if m:
        if m.group(1) is not None and abs(int(m.group(1))) > _MAX_EXPONENT:
            raise InputError(f"{name}: decimal exponent beyond +-{_MAX_EXPONENT} in {text!r}")
        return Fraction(stripped)
    if _FRACTION.fullmatch(stripped):
        num, den = stripped.split("/")
        if int(den) == 0:
            raise InputError(f"{name}: zero denominator in {text!r}")
        return Fraction(int(num), int(den))
    raise bad


def exact_fraction(value, name: str, *, positive: bool = False, minimum=None,
                   maximum=None) -> Fraction:
    """``value`` as an exact :class:`fractions.Fraction`, checked (see the module doc).

    Parameters
    ----------
    value : int, float, Fraction, Decimal, sympy Rational/Float, python-flint fmpz/fmpq, or str
        A float means its shortest round-trip decimal (``Fraction(repr(x))``); a string must be
        an integer, a decimal (exponent allowed) or ``p/q``.  Never evaluated.
    name : str
        The argument's name, for the error message.
    positive : bool
        Require ``value > 0``.
    minimum, maximum : number, optional
        Inclusive bounds.

    Returns
    -------
    Fraction
        The exact value.

    Raises
    ------
    InputError
        A bool, NaN, ±inf, a malformed string, a non-number, or a value out of range.

    Examples
    --------
    >>> exact_fraction(0.1, "k1")
    Fraction(1, 10)
    >>> exact_fraction(True, "l")
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.exceptions.InputError: l must be a number, got a bool (True)
    """
    if isinstance(value, bool | np.bool_):
        raise InputError(f"{name} must be a number, got a bool ({_show(value)})")
    if isinstance(value, str):
        frac = _parse_text(value, name)
    elif isinstance(value, Fraction):
        frac = value
    elif isinstance(value, int | np.integer):
        frac = Fraction(int(value))
    elif isinstance(value, float | np.floating):
        if not math.isfinite(float(value)):
            raise InputError(f"{name} must be finite, got {_show(value)}")
        frac = Fraction(repr(float(value)))
    elif isinstance(value, decimal.Decimal):
        if not value.is_finite():
            raise InputError(f"{name} must be finite, got {_show(value)}")
        frac = Fraction(value)
    elif isinstance(value, sp.Rational):
        frac = Fraction(int(value.p), int(value.q))
    elif isinstance(value, sp.Float):
        if not value.is_finite:
            raise InputError(f"{name} must be finite, got {_show(value)}")
        frac = _parse_text(str(value), name)
    elif isinstance(value, numbers.Rational):
        frac = Fraction(int(value.numerator), int(value.denominator))
    elif _kind(value) == "fmpq":  # python-flint
        frac = Fraction(int(value.p), int(value.q))
    elif _kind(value) == "fmpz":
        frac = Fraction(int(value))
    else:
        raise InputError(f"{name} must be a rational number, got {_show(value)} "
                         f"(a {_kind(value)})")
    if positive and frac <= 0:
        raise InputError(f"{name} must be positive, got {_show(value)}")
    if minimum is not None and frac < Fraction(minimum):
        raise InputError(f"{name} must be at least {minimum:g}, got {_show(value)}")
    if maximum is not None and frac > Fraction(maximum):
        raise InputError(f"{name} must be at most {maximum:g}, got {_show(value)}")
    return frac


def show(value, limit: int = 40) -> str:
    """``repr(value)`` cut to ``limit`` characters, safe for integers of any size.

    Parameters
    ----------
    value : object
        What the user gave.
    limit : int, optional
        The longest text returned (default 40 characters).

    Returns
    -------
    str
        The value's repr, cut in the middle; "an integer of N digits" for an integer too large
        to print (Python refuses ``repr`` of integers over 4300 digits).

    Examples
    --------
    >>> show("abc"), show(-(10**5000))
    ("'abc'", 'an integer of 5001 digits')
    """
    if isinstance(value, int) and not isinstance(value, bool) and value.bit_length() > 3000:
        return f"an integer of {_digits(value)} digits"
    try:
        text = repr(value)
    except (ValueError, OverflowError):  # a container of huge integers
        text = f"a {type(value).__name__}"
    return text if len(text) <= limit else text[:limit - 13] + "..." + text[-10:]


def _digits(value: int) -> int:
    """The number of decimal digits of ``abs(value)``, without converting it to text."""
    value = abs(int(value))
    digits = max(1, math.floor((value.bit_length() - 1) * math.log10(2)) + 1)
    while value >= 10**digits:  # the estimate is at most one short
        digits += 1
    return digits


_show = show


def exact_rational(value, name: str, *, positive: bool = False, minimum=None,
                   maximum=None) -> sp.Rational:
    """``value`` as an exact sympy ``Rational``; the checks of :func:`exact_fraction`.

    Parameters
    ----------
    value, name, positive, minimum, maximum
        As in :func:`exact_fraction`.

    Returns
    -------
    sympy.Rational
        The exact value.

    Examples
    --------
    >>> exact_rational(141.4213562373095, "l")
    282842712474619/2000000000000
    >>> exact_rational(10**400, "l", maximum=1e6)
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.exceptions.InputError: l must be at most 1e+06, got
    1000000000000000000...0000000000
    >>> exact_rational("1e-3", "k")
    1/1000
    """
    frac = exact_fraction(value, name, positive=positive, minimum=minimum, maximum=maximum)
    return sp.Rational(frac.numerator, frac.denominator)


def finite_float(value, name: str, *, positive: bool = False, minimum: float | None = None,
                 maximum: float | None = None) -> float:
    """A finite float from a real number (not a bool, not a string), optionally bounded.

    Parameters
    ----------
    value : real number
        int, float, numpy number, sympy Rational/Float or Decimal (not a bool, not text).
    name : str
        The argument's name, for the error message.
    positive : bool, optional
        Require ``value > 0``.
    minimum, maximum : float, optional
        Inclusive bounds.

    Returns
    -------
    float
        ``float(value)``, finite.

    Examples
    --------
    >>> finite_float(3, "radius")
    3.0
    >>> finite_float(10**400, "k1")
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.exceptions.InputError: k1 must be a finite number, got an integer of 401
    digits
    >>> finite_float("1", "radius")
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.exceptions.InputError: radius must be a number, got '1' (a str)
    """
    if isinstance(value, bool | np.bool_):
        raise InputError(f"{name} must be a number, got a bool ({_show(value)})")
    if isinstance(value, str | bytes) or not isinstance(
            value, numbers.Real | np.floating | np.integer | sp.Rational | sp.Float
            | decimal.Decimal):
        raise InputError(f"{name} must be a number, got {_show(value)} (a {_kind(value)})")
    try:
        number = float(value)
    except OverflowError:
        raise InputError(f"{name} must be a finite number, got an integer of "
                         f"{_digits(int(value))} digits") from None
    except (TypeError, ValueError) as exc:
        raise InputError(f"{name} must be a number, got {_show(value)}") from exc
    if not math.isfinite(number):
        raise InputError(f"{name} must be a finite number, got {_show(value)}")
    if positive and not number > 0:
        raise InputError(f"{name} must be positive, got {_show(value)}")
    if minimum is not None and number < minimum:
        raise InputError(f"{name} must be at least {minimum:g}, got {_show(value)}")
    if maximum is not None and number > maximum:
        raise InputError(f"{name} must be at most {maximum:g}, got {_show(value)}")
    return number


def bounded_int(value, name: str, minimum: int, maximum: int | None = None) -> int:
    """An integer (Python or numpy, not a bool, not a float) in ``[minimum, maximum]``.

    Parameters
    ----------
    value : int
        The value (Python or numpy integer).
    name : str
        The argument's name, for the error message.
    minimum : int
        Inclusive lower bound.
    maximum : int, optional
        Inclusive upper bound (None: none).

    Returns
    -------
    int
        ``value`` as a Python int.

    Examples
    --------
    >>> bounded_int(5, "samples", 2, 10)
    5
    >>> bounded_int(10**11, "samples", 2, 10**6)
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.exceptions.InputError: samples must be at most 1000000, got 100000000000
    """
    if isinstance(value, bool | np.bool_) or not isinstance(value, int | np.integer):
        raise InputError(f"{name} must be an integer, got {_show(value)} (a {_kind(value)})")
    number = int(value)
    if number < minimum:
        raise InputError(f"{name} must be at least {minimum}, got {_show(number)}")
    if maximum is not None and number > maximum:
        raise InputError(f"{name} must be at most {maximum}, got {_show(number)}")
    return number


#: An ASCII decimal integer in canonical form (no sign on zero, no leading zeros, no ``_``).
_CANONICAL_INT = re.compile(r"-?(?:0|[1-9][0-9]*)")


def to_decimal(n: int) -> str:
    """Decimal text of an integer of any size (``str(int)`` stops at 4300 digits).

    Parameters
    ----------
    n : int
        Any integer.

    Returns
    -------
    str
        Its decimal digits, ``-`` first when negative.

    Examples
    --------
    >>> to_decimal(-12), len(to_decimal(7**6000))
    ('-12', 5071)
    """
    import flint

    return str(flint.fmpz(n))


def from_decimal(text: str) -> int:
    """The integer written by :func:`to_decimal`: ASCII digits in canonical form only.

    Raises ``ValueError`` for anything else (non-ASCII digits, ``+``, ``_``, spaces, ``-0``).

    Parameters
    ----------
    text : str
        An optional ``-`` and ASCII digits, no leading zeros.

    Returns
    -------
    int
        The integer.

    Examples
    --------
    >>> from_decimal("-12"), from_decimal(to_decimal(7**6000)) == 7**6000
    (-12, True)
    >>> from_decimal("\u0661\u0662")
    Traceback (most recent call last):
    ...
    ValueError: not a canonical ASCII decimal integer: '١٢'
    """
    import flint

    if not isinstance(text, str) or not _CANONICAL_INT.fullmatch(text) or text == "-0":
        raise ValueError(f"not a canonical ASCII decimal integer: {text!r}"[:200])
    return int(flint.fmpz(text))


def binary_fraction(value) -> Fraction:
    """A number as the exact Fraction the numeric stages use: a float as its binary value
    (``0.1`` is 3602879701896397/36028797018963968), unlike :func:`exact_fraction`, which reads
    a float as the decimal it prints.

    Parameters
    ----------
    value : int, float, Fraction or sympy Rational
        A finite number.

    Returns
    -------
    fractions.Fraction
        Its exact value.

    Examples
    --------
    >>> binary_fraction(0.5), binary_fraction(3)
    (Fraction(1, 2), Fraction(3, 1))
    """
    if isinstance(value, bool):
        raise InputError(f"expected a number, got {value!r}")
    if isinstance(value, Fraction | int):
        return Fraction(value)
    p, q = getattr(value, "p", None), getattr(value, "q", None)
    if p is not None and q is not None:  # sympy Rational
        return Fraction(int(p), int(q))
    number = float(value)
    if not math.isfinite(number):
        raise InputError(f"expected a finite number, got {value!r}")
    return Fraction(number)  # the exact binary value the numeric stages use
