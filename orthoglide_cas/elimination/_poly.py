"""Engine-neutral polynomial representation: integer dicts ``{exponents: coefficient}``.

Every engine receives and returns polynomials in this form, so that results from sympy,
python-flint and Singular can be compared term by term without trusting any printer.
"""

from __future__ import annotations

import math
import re
from fractions import Fraction

IntPoly = dict[tuple[int, ...], int]

__all__ = ["IntPoly", "normalize", "normalize_basis", "parse_polynomial", "format_polynomial"]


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


_TOKEN = re.compile(r"\s*(?:(\d+)(?:/(\d+))?|([A-Za-z_][A-Za-z_0-9]*)|(\^|\*\*)|([+\-*]))")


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
            m2 = re.compile(r"\s*(\d+)").match(text, pos)
            if not m2:
                raise ValueError("exponent must be a non-negative integer")
            pos = m2.end()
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
            coeff *= Fraction(int(num), int(den) if den else 1)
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
            body = str(abs(c))
        elif abs(c) == 1:
            body = "*".join(factors)
        else:
            body = "*".join([str(abs(c)), *factors])
        parts.append(("-" if c < 0 else "+") + body)
    text = "".join(parts) or "0"
    return text[1:] if text.startswith("+") else text
