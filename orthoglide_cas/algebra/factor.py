"""Factorisation of a multivariate integer polynomial, whatever the size of its coefficients.

python-flint 0.9's ``fmpz_mpoly.factor`` computes the factors exactly but then sorts them with
a key that converts coefficients to machine integers: two factors of the same shape with a
coefficient beyond 2³¹ (``(x - 10¹⁰)(x + 10¹⁰)``, from a leg length ``l = 1e10``) raise
``OverflowError: value too large to convert to int``.  :func:`factor_mpoly` returns flint's
answer when it has one and otherwise the same factorisation from sympy (exact, over ℤ),
converted back to ``fmpz_mpoly`` in the same context: the result never depends on the size of
the numbers.

Examples
--------
>>> import flint
>>> ctx = flint.fmpz_mpoly_ctx.get(("x", "y"), "lex")
>>> x, y = ctx.gens()
>>> c, fs = factor_mpoly((x**2 - 10**20) * (y**2 - 10**20))
>>> c, sorted(str(f) for f, _m in fs)
(1, ['x + 10000000000', 'x - 10000000000', 'y + 10000000000', 'y - 10000000000'])
"""

from __future__ import annotations

import flint
import sympy as sp

__all__ = ["factor_mpoly"]


def factor_mpoly(poly: flint.fmpz_mpoly) -> tuple[int, list[tuple[flint.fmpz_mpoly, int]]]:
    """``poly.factor()``: the content and the irreducible factors with their multiplicities.

    Parameters
    ----------
    poly : flint.fmpz_mpoly
        A polynomial with integer coefficients.

    Returns
    -------
    tuple
        ``(content, [(factor, multiplicity), ...])`` as ``fmpz_mpoly.factor`` gives it: the
        product of ``content`` and the factors to their multiplicities is ``poly``.

    Examples
    --------
    >>> import flint
    >>> ctx = flint.fmpz_mpoly_ctx.get(("x",), "lex")
    >>> (x,) = ctx.gens()
    >>> factor_mpoly(2 * x**2 - 2)
    (2, [(x - 1, 1), (x + 1, 1)])
    """
    try:
        return poly.factor()
    except OverflowError:  # python-flint's sort key, not the factorisation: see the module
        pass
    ctx = poly.context()
    gens = sp.symbols(f"g0:{ctx.nvars()}")
    terms = {tuple(int(e) for e in k): int(v) for k, v in poly.to_dict().items()}
    content, factors = sp.Poly.from_dict(terms, *gens, domain=sp.ZZ).factor_list()
    out = []
    for f, m in factors:
        if f.LC() < 0:  # flint's convention: a positive leading coefficient, sign in content
            f, content = -f, content * (-1) ** int(m)
        out.append((ctx.from_dict({k: int(v) for k, v in f.as_dict().items()}), int(m)))
    return int(content), out
