"""Exact real algebraic numbers: :class:`RealAlgebraic` parameters and the exact zero test."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property

import flint
import sympy as sp

from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.base.numbers import exact_rational
from orthoglide_cas.mechanism._text import _show


@dataclass(frozen=True)
class RealAlgebraic:
    """An exact real algebraic number: the one root of an integer polynomial in ``[lo, hi]``.

    A parameter of a :class:`Mechanism` may be one (a platform coordinate ``h = √q``): the
    ``*_symbolic`` expressions keep its symbol, the substituted ones (:attr:`Mechanism.F`,
    ``A``, ``det_A``...) carry its exact sympy value (a radical when sympy has one, else a
    ``CRootOf``), eliminations add its minimal polynomial, float evaluators use its float
    and ball evaluators its ``arb`` enclosure (:meth:`ball`).

    Parameters
    ----------
    coeffs : sequence of int
        Integer coefficients, *ascending* (``[-2, 0, 1]`` is ``u² − 2``); the irreducible
        factor holding the root is kept, so :attr:`coeffs` is the minimal polynomial.
    lo, hi : rational
        An isolating interval: exactly one real root of the polynomial in ``[lo, hi]``.

    Raises
    ------
    InputError
        Non-integer coefficients, a constant polynomial, ``lo > hi``, or not exactly one
        root in the interval.

    Examples
    --------
    >>> r = RealAlgebraic.sqrt(2, 1, 2)
    >>> r.coeffs, r.value, r.ball().overlaps(flint.arb(2).sqrt())
    ((-2, 0, 1), sqrt(2), True)
    >>> RealAlgebraic((-2, 0, 1), 2, 3)
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.exceptions.InputError: algebraic number: u**2 - 2 has 0 real roots in [2,
    3],
    not exactly one
    """

    coeffs: tuple
    lo: object
    hi: object

    def __post_init__(self) -> None:
        raw = self.coeffs
        if isinstance(raw, str | bytes) or not isinstance(raw, Sequence) or not raw:
            raise InputError(f"algebraic number: coefficients must be a list of integers, got "
                             f"{_show(raw)}")
        if any(isinstance(c, bool) or not isinstance(c, int | sp.Integer) for c in raw):
            raise InputError(f"algebraic number: coefficients must be integers, got {_show(raw)}")
        lo = exact_rational(self.lo, "algebraic number interval")
        hi = exact_rational(self.hi, "algebraic number interval")
        if lo > hi:
            raise InputError(f"algebraic number: empty interval [{lo}, {hi}]")
        poly = flint.fmpz_poly([int(c) for c in raw])
        if poly.degree() < 1:
            raise InputError(f"algebraic number: {_show(raw)} is a constant polynomial")
        u = sp.Symbol("u")
        whole = sp.Poly(list(reversed([int(c) for c in poly.coeffs()])), u)
        count = whole.count_roots(lo, hi)
        if count != 1:
            raise InputError(f"algebraic number: {whole.as_expr()} has {count} real roots in "
                             f"[{lo}, {hi}], not exactly one")
        factor = next(f for f, _m in poly.factor()[1]
                      if sp.Poly(list(reversed([int(c) for c in f.coeffs()])), u)
                      .count_roots(lo, hi) == 1)
        coeffs = [int(c) for c in factor.coeffs()]
        if coeffs[-1] < 0:
            coeffs = [-c for c in coeffs]
        object.__setattr__(self, "coeffs", tuple(coeffs))
        object.__setattr__(self, "lo", lo)
        object.__setattr__(self, "hi", hi)

    @classmethod
    def sqrt(cls, q, lo=None, hi=None) -> RealAlgebraic:
        """√q for a positive rational ``q``, isolated in ``[lo, hi]`` (default ``[0, q + 1]``).

        Examples
        --------
        >>> RealAlgebraic.sqrt("9/4").value
        3/2
        """
        value = exact_rational(q, "algebraic number: q", positive=True)
        coeffs = (-int(value.p), 0, int(value.q))
        return cls(coeffs, 0 if lo is None else lo, value + 1 if hi is None else hi)

    def minpoly(self, var: sp.Symbol) -> sp.Expr:
        """The minimal polynomial in ``var`` (integer coefficients, positive leading one).

        Examples
        --------
        >>> RealAlgebraic.sqrt(2, 1, 2).minpoly(sp.Symbol("h"))
        h**2 - 2
        """
        return sum(int(c) * var**k for k, c in enumerate(self.coeffs))

    @cached_property
    def value(self) -> sp.Expr:
        """The exact sympy value: a rational, a radical, or a ``CRootOf``.

        Examples
        --------
        >>> RealAlgebraic((-3, 0, 1), 1, 2).value
        sqrt(3)
        """
        u = sp.Symbol("u")
        poly = sp.Poly(self.minpoly(u), u)
        index = poly.count_roots(None, self.lo) - (1 if poly.eval(self.lo) == 0 else 0)
        return sp.rootof(poly, int(index), radicals=True)

    def ball(self, prec: int | None = None) -> flint.arb:
        """An ``arb`` ball containing the number, at ``prec`` bits (default: the context's).

        python-flint's ``fmpz_poly.complex_roots`` isolates every root in disjoint balls;
        the one real ball meeting ``[lo, hi]`` holds the number (the precision is doubled
        while a neighbour's ball meets the interval too).

        Examples
        --------
        >>> ball = RealAlgebraic.sqrt(2, 1, 2).ball(200)
        >>> (ball * ball).contains(2), float(ball.rad()) < 1e-55
        (True, True)
        """
        saved = flint.ctx.prec
        bits = prec or saved
        try:
            if len(self.coeffs) == 2:
                flint.ctx.prec = bits
                return flint.arb(flint.fmpq(-self.coeffs[0], self.coeffs[1]))
            for _ in range(8):
                flint.ctx.prec = bits
                box = flint.arb(flint.fmpq(int(self.lo.p), int(self.lo.q))).union(
                    flint.arb(flint.fmpq(int(self.hi.p), int(self.hi.q))))
                hits = [r.real for r, _m in flint.fmpz_poly(list(self.coeffs)).complex_roots()
                        if r.imag.is_zero() and r.real.overlaps(box)]
                if len(hits) == 1:
                    return hits[0]
                bits *= 2
            raise InputError(f"algebraic number: cannot isolate {self}")  # pragma: no cover
        finally:
            flint.ctx.prec = saved

    def field(self, var: sp.Symbol) -> str:
        """The field ``ℚ(var)`` it generates, named by its minimal polynomial and interval.

        Examples
        --------
        >>> RealAlgebraic.sqrt(2, 1, 2).field(sp.Symbol("h"))
        'Q(h), h**2 - 2 = 0, h in [1, 2]'
        """
        name = var.name
        return f"Q({name}), {sp.sstr(self.minpoly(var))} = 0, {name} in [{self.lo}, {self.hi}]"

    def __float__(self) -> float:
        return float(sp.N(self.value, 30))

    def __str__(self) -> str:
        u = sp.Symbol("u")
        return f"root of {sp.sstr(self.minpoly(u))} in [{self.lo}, {self.hi}]"


def exactly_zero(value) -> bool:
    """Whether an exact number (rational or real algebraic sympy expression) is 0, decided
    exactly: by its minimal polynomial when it is not a rational.

    Parameters
    ----------
    value : sympy.Expr or number
        A rational or a real algebraic number.

    Returns
    -------
    bool
        True iff ``value`` is exactly 0.

    Examples
    --------
    >>> exactly_zero(sp.sqrt(2) * sp.sqrt(8) - 4), exactly_zero(sp.sqrt(2) - sp.Rational(7, 5))
    (True, False)
    """
    value = sp.expand(value)
    if value == 0:
        return True
    if value.is_Rational:
        return False
    from orthoglide_cas.algebra.balls import algebraic_ball

    try:
        saved = flint.ctx.prec
        flint.ctx.prec = 128
        try:
            if not algebraic_ball(value).contains(0):
                return False  # a ball that excludes 0: certainly not zero
        finally:
            flint.ctx.prec = saved
    except TypeError:
        pass
    u = sp.Dummy("u")
    return sp.minimal_polynomial(value, u) == u


def _algebraic_number(v: sp.Expr) -> bool:
    """A real constant built from rationals by ``+ *`` and rational powers, or a ``CRootOf``."""
    if v.free_symbols or not v.is_number or v.atoms(sp.Float):
        return False
    for node in sp.preorder_traversal(v):
        if isinstance(node, sp.CRootOf):
            continue
        if isinstance(node, sp.Pow) and not node.exp.is_Rational:
            return False
        if not isinstance(node, sp.Rational | sp.Add | sp.Mul | sp.Pow):
            if any(isinstance(a, sp.CRootOf) for a in sp.preorder_traversal(v)):
                continue  # the polynomial and index inside a CRootOf
            return False
    return v.is_real is not False


def _exact_number(v) -> sp.Expr:
    v = sp.expand(v)
    return sp.Rational(v) if v.is_Rational else v

