"""Small ball-arithmetic helpers on python-flint ``arb`` (used by :mod:`certify`).

python-flint 0.9 pitfalls handled here: ``arb ** n`` is nan when the ball contains 0 (we
multiply instead), ``fmpz_mpoly.__call__`` takes integers only (we evaluate term lists on
balls ourselves), and ``float(arb)`` rounds to nearest (we round bounds outward).
"""

from __future__ import annotations

import contextlib
import math
from fractions import Fraction

import flint
import numpy as np
from flint import arb, fmpq

__all__ = ["to_arb", "lower", "upper", "bounds", "hull", "eval_terms", "sympy_terms", "coef",
           "series_cap", "algebraic_ball", "working_precision"]


def to_arb(value) -> arb:
    """An ``arb`` ball containing ``value`` exactly (a point when it is a float or integer).

    Parameters
    ----------
    value : arb, int, float, Fraction, flint.fmpq, flint.fmpz or sympy number
        The number (numpy integers and floats and ``bool`` count as ``int`` / ``float``). An
        ``arb`` is returned as is; a sympy ``Rational`` / ``Integer`` becomes an exact point;
        any other constant sympy expression goes to :func:`algebraic_ball`.

    Returns
    -------
    arb
        A ball containing ``value`` exactly, at the context precision.

    Raises
    ------
    ValueError
        If ``value`` is a non-finite float (``nan``, ``inf``).
    TypeError
        If ``value`` is none of the above (or is a sympy constant :func:`algebraic_ball`
        refuses).

    Examples
    --------
    >>> to_arb(0.1).mid() == arb(0.1)
    True
    >>> to_arb(Fraction(1, 3)).contains(arb(1) / 3)
    True
    """
    if isinstance(value, arb):
        return value
    if isinstance(value, bool):
        return arb(int(value))
    if isinstance(value, int | np.integer):
        return arb(int(value))
    if isinstance(value, float | np.floating):
        if not math.isfinite(float(value)):
            raise ValueError(f"not a finite number: {value!r}")
        return arb(float(value))
    if isinstance(value, Fraction):
        return arb(fmpq(value.numerator, value.denominator))
    if isinstance(value, flint.fmpq | flint.fmpz):
        return arb(value)
    # sympy Rational / Integer
    p, q = getattr(value, "p", None), getattr(value, "q", None)
    if p is not None and q is not None:
        return arb(fmpq(int(p), int(q)))
    if getattr(value, "is_number", False) and not getattr(value, "free_symbols", True):
        return algebraic_ball(value)
    raise TypeError(f"cannot make a ball from {value!r}")


def algebraic_ball(expr) -> arb:
    """An ``arb`` ball containing an exact sympy constant built from rationals by ``+ *``,
    rational powers (``sqrt``) and ``CRootOf``, at the context precision.

    Parameters
    ----------
    expr : sympy.Expr
        A constant sympy expression: a ``Rational``, a sum or product of such expressions, a
        rational power of one (a fractional power only of a base whose ball is ``>= 0``), or a
        real ``CRootOf`` of a polynomial with rational coefficients.

    Returns
    -------
    arb
        A ball containing the exact value of ``expr``.

    Raises
    ------
    TypeError
        If ``expr`` (or a sub-expression) is of any other kind (a float, ``pi``, a symbol), or
        the base of a fractional power is not provably ``>= 0``.

    Examples
    --------
    >>> import sympy as sp
    >>> b = algebraic_ball(sp.sqrt(2) * 3 + sp.Rational(1, 3))
    >>> b.contains(3 * arb(2).sqrt() + arb(1) / 3) or b.overlaps(3 * arb(2).sqrt() + arb(1) / 3)
    True
    >>> algebraic_ball(sp.CRootOf(sp.Symbol("u")**3 - sp.Symbol("u") - 1, 0)).overlaps(
    ...     arb("1.324717957244746"))
    True
    """
    import sympy as sp

    if isinstance(expr, sp.Rational):
        return arb(fmpq(int(expr.p), int(expr.q)))
    if isinstance(expr, sp.Add):
        out = arb(0)
        for a in expr.args:
            out = out + algebraic_ball(a)
        return out
    if isinstance(expr, sp.Mul):
        out = arb(1)
        for a in expr.args:
            out = out * algebraic_ball(a)
        return out
    if isinstance(expr, sp.Pow) and expr.exp.is_Rational:
        base = algebraic_ball(expr.base)
        p, q = int(expr.exp.p), int(expr.exp.q)
        if q != 1:
            if not base >= 0:
                raise TypeError(f"cannot make a ball from {expr!r} (an even root of a "
                                "possibly negative number)")
            base = base.sqrt() if q == 2 else base.root(q)
        power = arb(1)
        for _ in range(abs(p)):
            power = power * base
        return power if p >= 0 else 1 / power
    if isinstance(expr, sp.CRootOf) and expr.is_real:
        poly = sp.Poly(expr.expr, expr.poly.gen)
        coeffs = [int(c) for c in reversed(poly.clear_denoms()[1].all_coeffs())]
        reals = sorted((r.real for r, _m in flint.fmpz_poly(coeffs).complex_roots()
                        if r.imag.is_zero()), key=lambda b: float(b.mid()))
        return reals[int(expr.index)]
    raise TypeError(f"cannot make a ball from {expr!r}")


def lower(ball: arb) -> float:
    """A float ≤ every point of the ball (rounded outward).

    Parameters
    ----------
    ball : arb
        The ball.

    Returns
    -------
    float
        The ball's lower end, rounded to float and then moved one ulp down (kept as is when
        it is not finite).

    Examples
    --------
    >>> lower(arb(1, 0.5)) <= 0.5
    True
    """
    value = float(ball.lower())
    return float(np.nextafter(value, -np.inf)) if math.isfinite(value) else value


def upper(ball: arb) -> float:
    """A float ≥ every point of the ball (rounded outward).

    Parameters
    ----------
    ball : arb
        The ball.

    Returns
    -------
    float
        The ball's upper end, rounded to float and then moved one ulp up (kept as is when it
        is not finite).

    Examples
    --------
    >>> upper(arb(1, 0.5)) >= 1.5
    True
    """
    value = float(ball.upper())
    return float(np.nextafter(value, np.inf)) if math.isfinite(value) else value


def bounds(ball: arb) -> tuple[float, float]:
    """``(lower(ball), upper(ball))``.

    Parameters
    ----------
    ball : arb
        The ball.

    Returns
    -------
    tuple of (float, float)
        Outward-rounded lower and upper ends, as :func:`lower` and :func:`upper` give them.

    Examples
    --------
    >>> lo, hi = bounds(arb(2, 1e-3))
    >>> lo < 1.999 < 2.001 < hi
    True
    """
    return lower(ball), upper(ball)


def hull(a: float, b: float) -> arb:
    """The ball containing the closed interval ``[a, b]`` (floats).

    Parameters
    ----------
    a, b : float
        The interval's ends (``a <= b`` is not required: the result is the union of the two
        points' balls).

    Returns
    -------
    arb
        A ball containing both ``a`` and ``b`` and so every point between them.

    Examples
    --------
    >>> hull(0.0, 1.0).contains(arb(0.5)) and hull(0.0, 1.0).contains(arb(1))
    True
    """
    return arb(a).union(arb(b))


def sympy_terms(poly_expr, gens) -> list[tuple[tuple[int, ...], arb]]:
    """A sympy polynomial as ``[(exponents, coefficient ball), ...]`` in the order ``gens``.

    Parameters
    ----------
    poly_expr : sympy.Expr
        A polynomial in ``gens`` whose coefficients :func:`to_arb` accepts (rationals, or exact
        algebraic constants).
    gens : sequence of sympy.Symbol
        The variables, in the order of the exponent tuples.

    Returns
    -------
    list of (tuple of int, arb)
        One ``(exponents, coefficient ball)`` per term of ``sympy.Poly(poly_expr, *gens)``,
        exponents in the order of ``gens``, terms in sympy's order (``Poly.terms()``).

    Examples
    --------
    >>> import sympy as sp
    >>> x, y = sp.symbols("x y")
    >>> sympy_terms(3 * x**2 * y - sp.Rational(1, 2), (x, y))[0][0]
    (2, 1)
    """
    import sympy as sp

    poly = sp.Poly(poly_expr, *gens)
    return [(tuple(int(e) for e in monom), to_arb(coeff)) for monom, coeff in poly.terms()]


def eval_terms(terms, values):
    """Evaluate a term list on balls (or ``arb_series``), powers by multiplication.

    Parameters
    ----------
    terms : sequence of (tuple of int, arb)
        A term list such as :func:`sympy_terms` returns.
    values : sequence of arb or flint.arb_series
        One value per variable, in the order of the exponents.

    Returns
    -------
    arb or flint.arb_series
        The polynomial's value (an enclosure); ``arb(0)`` for an empty term list.

    Examples
    --------
    >>> import sympy as sp
    >>> x, y = sp.symbols("x y")
    >>> eval_terms(sympy_terms(x**2 - y, (x, y)), [arb(0, 1), arb(1)]).contains(arb(-1))
    True
    """
    nvars = len(values)
    top = [0] * nvars
    for exps, _ in terms:
        for i, e in enumerate(exps):
            top[i] = max(top[i], e)
    powers = []
    for i in range(nvars):
        table = [None] * (top[i] + 1)
        if top[i] >= 1:
            table[1] = values[i]
        for e in range(2, top[i] + 1):
            table[e] = table[e - 1] * values[i]
        powers.append(table)
    total = None
    for exps, coeff in terms:
        term = coeff
        for i, e in enumerate(exps):
            if e:
                term = term * powers[i][e]
        total = term if total is None else total + term
    return arb(0) if total is None else total


def coef(series, k: int) -> arb:
    """Coefficient ``k`` of an ``arb_series`` (zero past the stored coefficients).

    Parameters
    ----------
    series : flint.arb_series
        The power series.
    k : int
        The index of the coefficient (``k >= 0``).

    Returns
    -------
    arb
        The coefficient of ``x**k``; ``arb(0)`` when ``k`` is below the precision but past the
        stored coefficients.

    Raises
    ------
    ValueError
        If ``k >= series.prec`` (beyond the series' known precision).

    Examples
    --------
    >>> coef(flint.arb_series([1, 2], prec=4), 3)
    0
    """
    if k >= series.prec:
        raise ValueError(f"coefficient {k} is beyond the series precision {series.prec}")
    values = series.coeffs()
    return values[k] if k < len(values) else arb(0)


@contextlib.contextmanager
def working_precision(bits: int):
    """Context manager: ``flint.ctx.prec`` set to ``bits``, restored on exit.

    Parameters
    ----------
    bits : int
        The working precision, in bits, while the ``with`` block runs.

    Yields
    ------
    None
        Nothing; the previous ``flint.ctx.prec`` is restored on exit, also on an exception.

    Examples
    --------
    >>> with working_precision(200):
    ...     flint.ctx.prec
    200
    """
    saved = flint.ctx.prec
    flint.ctx.prec = bits
    try:
        yield
    finally:
        flint.ctx.prec = saved


class series_cap:
    """Context manager setting ``flint.ctx.cap`` (the power-series length) temporarily.

    Examples
    --------
    >>> with series_cap(3):
    ...     (flint.arb_series([1, 1]) ** 4).prec
    3
    """

    def __init__(self, cap: int) -> None:
        self.cap = cap

    def __enter__(self):
        self.saved = flint.ctx.cap
        flint.ctx.cap = self.cap
        return self

    def __exit__(self, *exc) -> None:
        flint.ctx.cap = self.saved
