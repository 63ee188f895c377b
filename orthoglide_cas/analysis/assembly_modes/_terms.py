"""Polynomials over ℚ(h) as term dicts ``{exponents: rational}`` (``h``'s exponent last):
exact coefficients, the primitive integer form, the reduction modulo the minimal polynomial of
``h``, and their text (private part of :mod:`orthoglide_cas.analysis.assembly_modes`, under
:class:`~._field.FieldPolynomial`)."""

from __future__ import annotations

import math
from collections.abc import Sequence
from fractions import Fraction

from orthoglide_cas.mechanism import RealAlgebraic

_Monomial = tuple[int, ...]


def _lcm(values) -> int:
    out = 1
    for v in values:
        out = out * v // math.gcd(out, v)
    return out


def _fraction(c) -> Fraction:
    """An exact rational (int, Fraction, python-flint fmpz/fmpq, sympy) as a Fraction."""
    if isinstance(c, int | Fraction):
        return Fraction(c)
    p, q = getattr(c, "p", None), getattr(c, "q", None)
    if p is not None and q is not None:  # fmpq, sympy Rational
        return Fraction(int(p), int(q))
    return Fraction(int(c))  # fmpz


def _primitive(terms: dict) -> dict[_Monomial, int]:
    """Integer, primitive, positive leading coefficient (lex on the monomials)."""
    terms = {tuple(int(e) for e in m): _fraction(c) for m, c in terms.items() if c != 0}
    if not terms:
        return {}
    den = _lcm(c.denominator for c in terms.values())
    ints = {m: int(c * den) for m, c in terms.items()}
    g = 0
    for c in ints.values():
        g = math.gcd(g, c)
    lead = ints[max(ints)]
    g = g if lead > 0 else -g
    return {m: c // g for m, c in ints.items()}


def _reduce(terms: dict, alg: RealAlgebraic | None) -> dict:
    """The powers ``h^j`` (last exponent) with ``j ≥ deg minpoly`` rewritten: ``P mod minpoly``."""
    if alg is None:
        return {tuple(int(e) for e in m): _fraction(c) for m, c in terms.items()}
    coeffs = [Fraction(int(c)) for c in alg.coeffs]
    d = len(coeffs) - 1
    tail = [-c / coeffs[-1] for c in coeffs[:-1]]  # h^d = Σ tail[k] h^k
    out: dict = {}
    todo = [(tuple(int(e) for e in m), _fraction(c)) for m, c in terms.items()]
    while todo:
        m, c = todo.pop()
        j = m[-1]
        if j < d:
            out[m] = out.get(m, 0) + c
            continue
        for k, t in enumerate(tail):
            if t:
                todo.append(((*m[:-1], j - d + k), c * t))
    return {m: c for m, c in out.items() if c != 0}


def _text(terms: dict, names: Sequence[str]) -> str:
    """A sympy-parsable string of ``{exponents: rational}`` (terms in decreasing lex order;
    written directly: sympy's printer takes seconds on the norm's 2925 terms)."""
    if not terms:
        return "0"
    out = []
    for m in sorted(terms, reverse=True):
        c = Fraction(terms[m])
        mon = "*".join(f"{n}**{e}" if e > 1 else n for n, e in zip(names, m, strict=True) if e)
        mag = abs(c)
        if not mon:
            body = str(mag)
        elif mag == 1:
            body = mon
        else:
            body = f"{mag}*{mon}"
        out.append(("-" if c < 0 else "+", body))
    first = ("-" if out[0][0] == "-" else "") + out[0][1]
    return first + "".join(f" {sign} {body}" for sign, body in out[1:])


def _summary(terms: dict, names) -> dict:
    return {"degree": max(sum(m) for m in terms), "terms": len(terms),
            "polynomial": _text(terms, names)}
