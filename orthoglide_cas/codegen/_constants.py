"""A mechanism's algebraic parameters in generated code: named double constants.

A parameter that is a real algebraic number (:class:`~orthoglide_cas.mechanism.RealAlgebraic`,
the 3-RPR's ``b3y = √q``) is built into ``params="fixed"`` code as one named constant, the
parameter's name in capitals (``B3Y``), whose value is the double **nearest** to the exact
number: an ``arb`` enclosure of the root at :data:`PRECISION` bits (more if need be) whose
two ends round to the same double (:func:`nearest_double`).  The expressions keep the symbol
-- printed as the constant's name -- instead of the radical that the substituted expressions
carry (``7*sqrt(4264957983)/28400`` at every use); they are reduced modulo the parameter's
minimal polynomial (``b3y**2`` becomes the rational ``q``) so that what is exact stays exact
(:func:`reducer`).

Why a double is enough: every value of the generated code is a double, and the constant
carries a relative error of at most 2⁻⁵³ -- as a rational parameter such as ``1591/100``
does, which the code evaluates as ``1591.0/100.0``.  Any degree works (a cubic's real root as
well as a square root); with ``params="args"`` the parameter is an argument like the others.

Examples
--------
>>> from orthoglide_cas.mechanisms import RPR3
>>> (const,) = named_constants(RPR3.algebraic_params)
>>> const.name, const.value
('B3Y', 16.096708466836507)
>>> h = const.symbol
>>> reducer(RPR3.algebraic_params)(h**3 + h)
209789501167*b3y/806560000
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from fractions import Fraction

import sympy as sp

from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.codegen._program import NamedConstant
from orthoglide_cas.mechanism import RealAlgebraic

__all__ = ["PRECISION", "constant_name", "named_constants", "nearest_double", "reducer"]

#: Bits of the first enclosure of an algebraic parameter (doubled until it decides the double).
PRECISION = 256


def _fraction(ball) -> tuple[Fraction, Fraction]:
    """The exact ends ``mid ∓ rad`` of an ``arb`` ball."""
    def exact(value) -> Fraction:
        man, exp = (int(v) for v in value.man_exp())
        return Fraction(man) * Fraction(2) ** exp
    mid, rad = exact(ball.mid()), exact(ball.rad())
    return mid - rad, mid + rad


def nearest_double(alg: RealAlgebraic, prec: int = PRECISION) -> float:
    """The double nearest to the exact number (ties to even), decided in ball arithmetic.

    The two ends of an enclosure of ``prec`` bits are converted exactly (``Fraction``) and
    rounded (Python's ``float`` of a fraction rounds correctly); when they round to the same
    double, so does the number between them.  Otherwise the precision is doubled.

    Raises
    ------
    InputError
        If 8 doublings do not decide it (the number would lie within ``2**-(256 * 128)`` of
        the midpoint of two doubles; a dyadic midpoint is rational, and a rational ball is
        exact).

    Examples
    --------
    >>> nearest_double(RealAlgebraic.sqrt(2, 1, 2)) == 2 ** 0.5
    True
    >>> nearest_double(RealAlgebraic((-1, 10), 0, 1))  # the rational 1/10, exact
    0.1
    """
    bits = prec
    for _ in range(8):
        lo, hi = _fraction(alg.ball(bits))
        if float(lo) == float(hi):
            return float(lo)
        bits *= 2
    raise InputError(f"codegen: the nearest double to the algebraic number {alg} could not be "
                     f"decided at {bits // 2} bits")  # pragma: no cover


def constant_name(symbol: sp.Symbol) -> str:
    """The name of the constant of an algebraic parameter: its name in capitals.

    Examples
    --------
    >>> constant_name(sp.Symbol("b3y"))
    'B3Y'
    """
    return symbol.name.upper()


def _comment(symbol: sp.Symbol, alg: RealAlgebraic) -> str:
    u = sp.Symbol("u")
    text = (f"{symbol.name} = the real root of {sp.sstr(alg.minpoly(u))} in [{alg.lo}, "
            f"{alg.hi}]")
    value = alg.value
    if not isinstance(value, sp.RootOf):
        text += f", exactly {sp.sstr(value)}"
    return text + "; the constant is the double nearest to it."


def named_constants(algebraic: Mapping[sp.Symbol, RealAlgebraic]) -> tuple[NamedConstant, ...]:
    """The :class:`~._program.NamedConstant` of each algebraic parameter (symbol order).

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import RPR3
    >>> print(named_constants(RPR3.algebraic_params)[0].comment)
    b3y = the real root of 806560000*u**2 - 208982941167 in [16, 17], exactly
    7*sqrt(4264957983)/28400; the constant is the double nearest to it.
    """
    return tuple(NamedConstant(s, constant_name(s), nearest_double(a), _comment(s, a))
                 for s, a in algebraic.items())


def _power_table(alg: RealAlgebraic, top: int) -> list[list[sp.Rational]]:
    """``h**k mod minpoly(h)`` as coefficient lists (ascending, length ``deg``), k ≤ top."""
    coeffs = [sp.Rational(c) for c in alg.coeffs]
    deg = len(coeffs) - 1
    lead = coeffs[-1]
    # h**deg = -(c_0 + c_1 h + ... + c_{deg-1} h**(deg-1)) / lead
    tail = [-c / lead for c in coeffs[:-1]]
    table = []
    for k in range(top + 1):
        if k < deg:
            row = [sp.Integer(0)] * deg
            row[k] = sp.Integer(1)
        else:
            prev = table[-1]
            row = [sp.Integer(0)] + prev[:-1]  # h * prev, the h**deg term folded back in
            row = [r + prev[-1] * t for r, t in zip(row, tail, strict=True)]
        table.append(row)
    return table


def reducer(algebraic: Mapping[sp.Symbol, RealAlgebraic]) -> Callable[[sp.Expr], sp.Expr]:
    """``expr ↦`` its expansion with each algebraic symbol's powers reduced modulo its minimal
    polynomial (degree below the minimal polynomial's); plain :func:`sympy.expand` without
    algebraic parameters.

    Examples
    --------
    >>> h = sp.Symbol("h", real=True)
    >>> cube = RealAlgebraic((-2, 0, 0, 1), 1, 2)   # the real cube root of 2
    >>> reducer({h: cube})((h + 1) ** 3)
    3*h**2 + 3*h + 3
    """
    if not algebraic:
        return sp.expand
    items = list(algebraic.items())

    def reduce(expr: sp.Expr) -> sp.Expr:
        expr = sp.expand(expr)
        for sym, alg in items:
            if not expr.has(sym):
                continue
            poly = sp.Poly(expr, sym)
            if poly.degree() < len(alg.coeffs) - 1:
                continue
            table = _power_table(alg, poly.degree())
            out = sp.Integer(0)
            for (k,), coeff in poly.terms():
                out += coeff * sum(c * sym**j for j, c in enumerate(table[k]) if c != 0)
            expr = sp.expand(out)
        return expr
    return reduce
