"""The sympy engine: ``sympy.groebner`` in lex order (eliminated variables first)."""

from __future__ import annotations

import sympy as sp

from orthoglide_cas.algebra.elimination._poly import IntPoly, normalize_basis

#: sympy's default Buchberger does not finish ξ(X) in ten minutes; f5b does (seconds).
DEFAULT_METHOD = "f5b"


def run(polys: list[IntPoly], names: tuple[str, ...], n_elim: int,
        method: str | None = None) -> tuple[list[IntPoly], str]:
    """Reduced lex Gröbner basis of the elimination ideal, computed by sympy.

    Examples
    --------
    >>> run([{(1, 0): 1, (0, 1): -1}, {(1, 0): 1, (0, 0): -2}], ("a", "b"), 1)
    ([{(1,): 1, (0,): -2}], 'sympy groebner lex f5b')
    """
    method = method or DEFAULT_METHOD
    gens = tuple(sp.Symbol(f"v{i}") for i in range(len(names)))  # any name is safe
    exprs = [sp.Poly.from_dict(p, *gens, domain=sp.ZZ).as_expr() for p in polys]
    basis = sp.groebner(exprs, *gens, order="lex", method=method, domain=sp.QQ)
    keep = gens[n_elim:]
    out = []
    for g in basis.exprs:
        if g.free_symbols & set(gens[:n_elim]):
            continue
        poly = sp.Poly(g, *keep, domain=sp.QQ)
        out.append(dict(poly.terms()))
    return normalize_basis(out), f"sympy groebner lex {method}"
