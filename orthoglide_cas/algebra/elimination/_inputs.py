"""Checked conversion of the user's polynomials and symbols for the engines.

Text is refused (``sympify`` would evaluate it); symbols must be sympy ``Symbol``s; engines
only ever see the internal names ``v0, v1, …``.
"""

from __future__ import annotations

import sympy as sp

from orthoglide_cas.algebra.elimination._poly import IntPoly, normalize
from orthoglide_cas.base.exceptions import InputError

__all__ = ["to_int_polys"]


def _flint_factor(poly: IntPoly, names) -> tuple[int, list[tuple[IntPoly, int]]]:
    """``(content, [(factor, multiplicity)])`` over ℚ by python-flint, factors as integer dicts
    sorted by total degree."""
    import flint

    ctx = flint.fmpz_mpoly_ctx.get(_internal(len(names)), "lex")  # flint needs ASCII names
    from orthoglide_cas.algebra.factor import factor_mpoly

    const, facs = factor_mpoly(ctx.from_dict(poly))  # any coefficient size
    items = []
    for f, m in facs:
        items.append(({tuple(int(e) for e in k): int(c) for k, c in f.to_dict().items()},
                      int(m)))
    items.sort(key=lambda fm: (max(sum(k) for k in fm[0]), len(fm[0]), sorted(fm[0])))
    return int(const), items


def _internal(n: int) -> tuple[str, ...]:
    """The names engines see: ``v0, v1, …`` (a user's symbol names never reach an engine)."""
    return tuple(f"v{i}" for i in range(n))


def _sequence(value, name: str) -> list:
    if isinstance(value, (str, bytes)) or not hasattr(value, "__iter__"):
        raise InputError(f"{name} must be a list or tuple, got {type(value).__name__}")
    return list(value)


def _expression(p, name: str) -> sp.Expr:
    """A sympy expression from user input; text is refused (``sympify`` would evaluate it)."""
    if isinstance(p, (str, bytes)):
        raise InputError(f"{name} must be a sympy expression, not text ({str(p)[:40]!r}); "
                         "text is never parsed")
    try:
        e = sp.sympify(p, strict=True)
    except (sp.SympifyError, TypeError, ValueError):
        raise InputError(f"{name} must be a sympy expression or a number, got "
                         f"{type(p).__name__}") from None
    if isinstance(e, sp.Poly):
        e = e.as_expr()
    if not isinstance(e, sp.Expr):
        raise InputError(f"{name} must be a polynomial expression, got {type(e).__name__}")
    return e


def _symbol_list(value, name: str) -> tuple:
    out = tuple(_sequence(value, name))
    for i, s in enumerate(out):
        if not isinstance(s, sp.Symbol):
            raise InputError(f"{name}[{i}] must be a sympy Symbol, got {s!r:.60} "
                             f"({type(s).__name__})")
    if len(set(out)) != len(out):
        raise InputError(f"{name} lists a variable twice: {[str(s) for s in out]}")
    return out


def to_int_polys(polys, gens) -> list[IntPoly]:
    """Sympy polynomials with rational coefficients as integer dicts over ``gens``.

    Raises :class:`~orthoglide_cas.base.exceptions.InputError` (a ``ValueError``) naming the bad
    argument for text, non-polynomial input or non-rational coefficients.

    Parameters
    ----------
    polys : sequence of sympy.Expr
        Polynomials with rational coefficients in ``gens``.
    gens : sequence of sympy.Symbol
        The variables, in exponent order (may be empty: then each poly is a rational constant).

    Returns
    -------
    list of dict
        Per polynomial: exponent tuple → int, the primitive integer multiple with a positive
        leading coefficient.

    Examples
    --------
    >>> a, b = sp.symbols("a b")
    >>> to_int_polys([a / 2 - b], [a, b])
    [{(1, 0): 1, (0, 1): -2}]
    >>> to_int_polys(["a - b"], [a, b])
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.exceptions.InputError: polys[0] must be a sympy expression, not text ...
    """
    gens = _symbol_list(gens, "gens")
    out = []
    for i, p in enumerate(_sequence(polys, "polys")):
        e = _expression(p, f"polys[{i}]")
        if not gens:
            if not e.is_Rational:
                raise InputError(f"polys[{i}] is not a rational constant: {e}")
            out.append({(): sp.Rational(e)})
            continue
        try:
            poly = sp.Poly(sp.expand(e), *gens, domain=sp.QQ)
        except (sp.PolynomialError, sp.CoercionFailed, sp.GeneratorsNeeded) as exc:
            raise InputError(f"polys[{i}] is not a polynomial over Q in {list(gens)}: "
                             f"{str(e)[:80]}") from exc
        out.append(dict(poly.terms()))
    return [normalize(q) for q in out]
