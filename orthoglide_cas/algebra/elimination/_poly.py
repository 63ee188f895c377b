"""Engine-neutral polynomial representation: integer dicts ``{exponents: coefficient}``.

Every engine receives and returns polynomials in this form, so that results from sympy,
python-flint and Singular can be compared term by term without trusting any printer.

:func:`parse_polynomial` is the engines' front-end to the package's one polynomial tokenizer,
:func:`orthoglide_cas.base.parse.tokens`; the other front-end,
:func:`orthoglide_cas.base.parse.parse`,
reads a person's text (parentheses, decimals, ``/``) into sympy exactly as written.  This one
reads only the flat sums of monomials that msolve and Singular print, hundreds of terms with
coefficients of thousands of digits, and builds the normalised integer dict directly (no sympy
object, no degree bound beyond the exponent's digits), which is what comparing engines needs.
"""

from __future__ import annotations

import math
from fractions import Fraction

from orthoglide_cas.base.numbers import from_decimal, to_decimal
from orthoglide_cas.base.parse import tokens

IntPoly = dict[tuple[int, ...], int]

__all__ = ["IntPoly", "normalize", "normalize_basis", "parse_polynomial", "format_polynomial",
           "is_reduced_basis"]


def normalize(poly: dict) -> IntPoly:
    """Primitive integer polynomial with a positive lex-leading coefficient.

    Parameters
    ----------
    poly : dict
        ``{exponents: coefficient}``, the coefficients integers or rationals.

    Returns
    -------
    dict
        The polynomial scaled to integer coefficients with gcd 1 and a positive coefficient
        on the lex-largest monomial, its terms in decreasing lex order (``{}`` for zero).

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


def _integer(text: str) -> int:
    if "." in text:
        raise ValueError(f"a coefficient must be an integer or p/q, got {text!r}")
    return from_decimal(text.lstrip("0") or "0")


def parse_polynomial(text: str, names) -> IntPoly:
    """Parse an expanded polynomial such as msolve and Singular print it, without ``eval``.

    Accepts sums of terms ``c*v1^e1*v2^e2`` (``^`` or ``**``, integer or ``p/q`` coefficients,
    factors joined by ``*``, signs before a term); anything else raises ``ValueError``.
    Coefficients are cleared to integers by :func:`normalize`.

    Parameters
    ----------
    text : str
        The polynomial.
    names : sequence of str
        The variable names, in the order of the exponent tuples.

    Returns
    -------
    dict
        ``{exponents: coefficient}``, normalised (:func:`normalize`).

    Raises
    ------
    ValueError
        Text that is not an expanded polynomial in ``names``.

    Examples
    --------
    >>> parse_polynomial("x^2*y-3/2*y+1", ("x", "y"))
    {(2, 1): 2, (0, 1): -3, (0, 0): 2}
    >>> parse_polynomial("x*(y+1)", ("x", "y"))
    Traceback (most recent call last):
    ...
    ValueError: cannot parse polynomial 'x*(y+1)': unexpected '(' at position 2 (an expanded
    polynomial has no parentheses)
    """
    try:
        return _parse_terms(text, {n: i for i, n in enumerate(names)})
    except ValueError as exc:
        shown = text if len(text) <= 60 else text[:40] + "..." + text[-10:]
        raise ValueError(f"cannot parse polynomial {shown!r}: {exc}") from None


def _parse_terms(text: str, index: dict[str, int]) -> IntPoly:
    toks = tokens(text)
    if not toks:
        raise ValueError("empty polynomial")
    nvars, end, i = len(index), len(toks), 0
    terms: dict[tuple[int, ...], Fraction] = {}

    def unexpected(k: int) -> ValueError:
        kind, tok, pos = toks[k]
        hint = (" (an expanded polynomial has no parentheses)" if tok in "()" else
                " (write * between factors)" if kind != "op" else "")
        return ValueError(f"unexpected {tok!r} at position {pos}{hint}")

    while True:  # one term per pass: signs, then factors joined by *
        num, den, expo = 1, 1, [0] * nvars
        while i < end and toks[i][0] == "op" and toks[i][1] in "+-":
            num = -num if toks[i][1] == "-" else num
            i += 1
        while True:
            if i >= end:
                raise ValueError("polynomial ends with an operator")
            kind, tok, _ = toks[i]
            i += 1
            if kind == "num":
                num *= _integer(tok)
                if i + 1 < end and toks[i][1] == "/" and toks[i + 1][0] == "num":
                    d = _integer(toks[i + 1][1])
                    if d == 0:
                        raise ValueError("zero denominator")
                    den, i = den * d, i + 2
                if i < end and toks[i][1] == "^":
                    raise ValueError("exponent without a variable")
            elif kind == "name":
                if tok not in index:
                    raise ValueError(f"unknown variable {tok!r}")
                e = 1
                if i < end and toks[i][1] == "^":
                    if i + 1 >= end or toks[i + 1][0] != "num" or "." in toks[i + 1][1]:
                        raise ValueError("exponent must be a non-negative integer")
                    if len(toks[i + 1][1]) > MAX_EXPONENT_DIGITS:
                        raise ValueError(f"exponent too large: {toks[i + 1][1][:20]}...")
                    e, i = int(toks[i + 1][1]), i + 2
                expo[index[tok]] += e
            else:
                raise unexpected(i - 1)
            if i < end and toks[i][1] == "*" and toks[i][0] == "op":
                i += 1
                continue
            break
        key = tuple(expo)
        terms[key] = terms.get(key, 0) + Fraction(num, den)
        if i == end:
            return normalize(terms)
        if toks[i][0] != "op" or toks[i][1] not in "+-":
            raise unexpected(i)


def format_polynomial(poly: IntPoly, names) -> str:
    """An expanded polynomial as text that Singular and sympy both read.

    Parameters
    ----------
    poly : dict
        ``{exponents: coefficient}`` with integer coefficients.
    names : sequence of str
        The variable names, in the order of the exponent tuples.

    Returns
    -------
    str
        Terms ``c*v1^e1*v2^e2`` in decreasing lex order (``"0"`` for zero).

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
