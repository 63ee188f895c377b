"""Engine-neutral polynomial representation: integer dicts ``{exponents: coefficient}``.

Every engine receives and returns polynomials in this form, so that results from sympy,
python-flint and Singular can be compared term by term without trusting any printer.
"""

from __future__ import annotations

import math
import re
from fractions import Fraction

IntPoly = dict[tuple[int, ...], int]

__all__ = ["IntPoly", "normalize", "normalize_basis", "parse_polynomial", "format_polynomial",
           "to_decimal", "from_decimal", "is_reduced_basis"]

#: An ASCII decimal integer in canonical form (no sign on zero, no leading zeros, no ``_``).
DECIMAL = re.compile(r"-?(?:0|[1-9][0-9]*)")


def to_decimal(n: int) -> str:
    """Decimal text of an integer of any size (``str(int)`` stops at 4300 digits).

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

    if not isinstance(text, str) or not DECIMAL.fullmatch(text) or text == "-0":
        raise ValueError(f"not a canonical ASCII decimal integer: {text!r}"[:200])
    return int(flint.fmpz(text))


def normalize(poly: dict) -> IntPoly:
    """Primitive integer polynomial with a positive lex-leading coefficient.

    Examples
    --------
    >>> normalize({(1, 0): Fraction(-1, 2), (0, 0): 3})
    {(1, 0): 1, (0, 0): -6}
    """
    if all(type(c) is int for c in poly.values()):
        ints = {tuple(m): c for m, c in poly.items() if c}
    else:
        items = {tuple(int(e) for e in m): Fraction(c) for m, c in poly.items() if c != 0}
        den = math.lcm(*(c.denominator for c in items.values()), 1)
        ints = {m: int(c * den) for m, c in items.items()}
    if not ints:
        return {}
    g = math.gcd(*ints.values())
    lead = max(ints)
    sign = -1 if ints[lead] < 0 else 1
    return {m: sign * c // g for m, c in sorted(ints.items(), reverse=True)}


def normalize_basis(polys) -> list[IntPoly]:
    """Normalised, deduplicated polynomials sorted by leading monomial (lex, descending).

    Examples
    --------
    >>> normalize_basis([{(0, 1): 2}, {(1, 0): -3, (0, 0): 3}])
    [{(1, 0): 1, (0, 0): -1}, {(0, 1): 1}]
    """
    out: dict[tuple, IntPoly] = {}
    for p in polys:
        q = normalize(p)
        if q:
            out[tuple(sorted(q.items()))] = q
    return sorted(out.values(), key=lambda q: sorted(q, reverse=True), reverse=True)


def is_reduced_basis(polys) -> str | None:
    """Why ``polys`` is not a normalised reduced lex Gröbner basis *in form*, or None.

    Checks what can be seen without the ideal: every polynomial is non-zero, primitive and has a
    positive lex-leading coefficient; leading monomials strictly decrease; no term of one
    element is divisible by the leading monomial of another (so no duplicate, no ``1`` beside
    other elements).  Every engine's output has this form, so a cached basis must too.

    Examples
    --------
    >>> is_reduced_basis([{(2,): 1, (0,): -9}]) is None
    True
    >>> is_reduced_basis([{(2,): -1, (0,): 9}])
    'generator 0 has a negative leading coefficient'
    >>> is_reduced_basis([{(1, 0): 1, (0, 1): 1}, {(0, 1): 1}])
    'generator 0 is not reduced by the leading monomial of generator 1'
    """
    leads = []
    for i, p in enumerate(polys):
        if not p or any(c == 0 for c in p.values()):
            return f"generator {i} is zero or has a zero coefficient"
        if math.gcd(*p.values()) != 1:
            return f"generator {i} is not primitive"
        lead = max(p)
        if p[lead] < 0:
            return f"generator {i} has a negative leading coefficient"
        if leads and not lead < leads[-1]:
            return f"generator {i} is out of order (leading monomials must decrease)"
        leads.append(lead)
    for i, lead in enumerate(leads):
        for j, p in enumerate(polys):
            if j != i and any(all(a >= b for a, b in zip(m, lead, strict=True)) for m in p):
                return f"generator {j} is not reduced by the leading monomial of generator {i}"
    return None


#: An exponent with more digits than this is refused (10¹² would exhaust memory downstream).
MAX_EXPONENT_DIGITS = 6
_EXPONENT = re.compile(r"\s*([0-9]+)")
_TOKEN = re.compile(r"\s*(?:([0-9]+)(?:/([0-9]+))?|([A-Za-z_][A-Za-z_0-9]*)|(\^|\*\*)|([+\-*]))")


def parse_polynomial(text: str, names) -> IntPoly:
    """Parse an expanded polynomial such as Singular prints it, without ``eval``.

    Accepts sums of terms ``c*v1^e1*v2^e2`` (``^`` or ``**``, rational ``c``); anything else
    raises ``ValueError``.  Coefficients are cleared to integers by :func:`normalize`.

    Examples
    --------
    >>> parse_polynomial("x^2*y-3/2*y+1", ("x", "y"))
    {(2, 1): 2, (0, 1): -3, (0, 0): 2}
    """
    index = {n: i for i, n in enumerate(names)}
    pos, text = 0, text.strip()
    terms: dict[tuple[int, ...], Fraction] = {}
    sign, coeff, expo, expect_term = 1, Fraction(1), [0] * len(index), True
    pending_var = None

    def flush():
        key = tuple(expo)
        terms[key] = terms.get(key, Fraction(0)) + sign * coeff

    while pos < len(text):
        m = _TOKEN.match(text, pos)
        if not m or m.end() == pos:
            raise ValueError(f"cannot parse polynomial near {text[pos:pos + 20]!r}")
        pos = m.end()
        num, den, name, power, op = m.groups()
        if power:
            if pending_var is None:
                raise ValueError("exponent without a variable")
            m2 = _EXPONENT.match(text, pos)
            if not m2:
                raise ValueError("exponent must be a non-negative integer")
            pos = m2.end()
            if len(m2.group(1)) > MAX_EXPONENT_DIGITS:
                raise ValueError(f"exponent too large: {m2.group(1)[:20]}...")
            expo[pending_var] += int(m2.group(1)) - 1
            pending_var = None
        elif op in ("+", "-"):
            if not expect_term:
                flush()
                sign, coeff, expo = 1, Fraction(1), [0] * len(index)
            sign *= -1 if op == "-" else 1
            expect_term, pending_var = True, None
        elif op == "*":
            pending_var = None
        elif num is not None:
            denominator = from_decimal(den.lstrip("0") or "0") if den else 1
            if denominator == 0:
                raise ValueError("zero denominator")
            coeff *= Fraction(from_decimal(num.lstrip("0") or "0"), denominator)
            expect_term, pending_var = False, None
        else:
            if name not in index:
                raise ValueError(f"unknown variable {name!r}")
            expo[index[name]] += 1
            pending_var, expect_term = index[name], False
    if expect_term:
        raise ValueError("polynomial ends with an operator")
    flush()
    return normalize(terms)


def format_polynomial(poly: IntPoly, names) -> str:
    """An expanded polynomial as text that Singular and sympy both read.

    Examples
    --------
    >>> format_polynomial({(2, 1): 2, (0, 1): -3, (0, 0): 2}, ("x", "y"))
    '2*x^2*y-3*y+2'
    """
    parts = []
    for mon, c in sorted(poly.items(), reverse=True):
        factors = [n if e == 1 else f"{n}^{e}" for n, e in zip(names, mon, strict=True) if e]
        if not factors:
            body = to_decimal(abs(c))
        elif abs(c) == 1:
            body = "*".join(factors)
        else:
            body = "*".join([to_decimal(abs(c)), *factors])
        parts.append(("-" if c < 0 else "+") + body)
    text = "".join(parts) or "0"
    return text[1:] if text.startswith("+") else text
