"""Elimination ideals over ℚ behind one interface, with interchangeable engines.

:func:`eliminate` returns the **reduced lex Gröbner basis of the elimination ideal**
``(polys) ∩ ℚ[keep]``: primitive integer polynomials with positive leading coefficients,
sorted by leading monomial.  The basis is unique, so engines are compared by equality.

Engines (:data:`ENGINES`):

``flint``
    python-flint, exact integer arithmetic.  A norm/cofactor route for triangular quadratic
    systems (ξ(X), det(B) → X) and homogenised Buchberger for the rest; see
    :mod:`orthoglide_cas.elimination._flint` for why both are exact.
``sympy``
    ``sympy.groebner(order="lex", method="f5b")``.
``singular``
    the ``Singular`` binary's ``eliminate`` (only when it is on ``PATH``).

Examples
--------
>>> import sympy as sp
>>> a, b = sp.symbols("a b")
>>> eliminate([a**2 - b, a - 3], eliminate=[a]).generators
(b - 9,)
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import cached_property

import sympy as sp

from . import _flint, _singular, _sympy
from ._poly import IntPoly, format_polynomial, normalize, normalize_basis

__all__ = ["eliminate", "Elimination", "ENGINES", "available_engines", "engine_versions",
           "to_int_polys", "membership", "verify_generator"]

EngineFn = Callable[..., tuple]

#: Engine name → function ``(polys, names, n_elim, method) -> (basis, method[, seconds])``.
ENGINES: dict[str, EngineFn] = {"flint": _flint.run, "sympy": _sympy.run,
                                "singular": _singular.run}


def available_engines() -> list[str]:
    """Engines usable on this machine (Singular only when its binary is on PATH).

    Examples
    --------
    >>> available_engines()[:2]
    ['flint', 'sympy']
    """
    return [e for e in ENGINES if e != "singular" or _singular.executable() is not None]


def engine_versions(engine: str) -> dict[str, str]:
    """Library versions that determine an engine's output (part of the cache key).

    Examples
    --------
    >>> sorted(engine_versions("flint"))
    ['orthoglide-cas', 'python-flint', 'sympy']
    """
    import flint

    from .. import __version__

    out = {"orthoglide-cas": __version__, "sympy": sp.__version__}
    if engine == "flint":
        out["python-flint"] = flint.__version__
    if engine == "singular":
        out["Singular"] = str(_singular.version())
    return out


def _flint_factor(poly: IntPoly, names) -> tuple[int, list[tuple[IntPoly, int]]]:
    """``(content, [(factor, multiplicity)])`` over ℚ by python-flint, factors as integer dicts
    sorted by total degree."""
    import flint

    ctx = flint.fmpz_mpoly_ctx.get(tuple(names), "lex")
    const, facs = ctx.from_dict(poly).factor()
    items = []
    for f, m in facs:
        items.append(({tuple(int(e) for e in k): int(c) for k, c in f.to_dict().items()},
                      int(m)))
    items.sort(key=lambda fm: (max(sum(k) for k in fm[0]), len(fm[0]), sorted(fm[0])))
    return int(const), items


def _sympy_text(poly: IntPoly, names) -> str:
    return format_polynomial(poly, names).replace("^", "**")


@dataclass(frozen=True)
class Elimination:
    """The result of :func:`eliminate`.

    Attributes
    ----------
    int_polys : tuple of dict
        The reduced lex Gröbner basis of the elimination ideal as integer dicts
        ``{exponents: coefficient}`` over :attr:`variables` (primitive, positive leading term).
    variables : tuple of sympy.Symbol
        The kept variables, in the lex order used (parameters last).
    eliminated : tuple of sympy.Symbol
    engine, method : str
    seconds : float
        Compute time (Singular: its own timer, start-up excluded).
    cached : bool
        True when the basis came from the disk cache.
    """

    int_polys: tuple
    variables: tuple
    eliminated: tuple
    engine: str
    method: str
    seconds: float
    cached: bool = False

    @cached_property
    def generators(self) -> tuple:
        """The basis as sympy expressions.

        Examples
        --------
        >>> a, b = sp.symbols("a b")
        >>> eliminate([a - b**2, a - 4], [a]).generators
        (b**2 - 4,)
        """
        return tuple(p.as_expr() for p in self.polys())

    def polys(self) -> list[sp.Poly]:
        """The generators as ``sympy.Poly`` over ℤ in :attr:`variables`.

        Examples
        --------
        >>> a, b = sp.symbols("a b")
        >>> eliminate([a - b**2, a - 4], [a]).polys()[0].all_coeffs()
        [1, 0, -4]
        """
        return [sp.Poly.from_dict(p, *self.variables, domain=sp.ZZ) for p in self.int_polys]

    @cached_property
    def _factor_dicts(self):
        names = tuple(str(v) for v in self.variables)
        return [_flint_factor(p, names) for p in self.int_polys]

    def factors(self) -> list[tuple[int, list[tuple[sp.Expr, int]]]]:
        """Irreducible factorisation over ℚ of each generator: ``(content, [(factor, mult)])``.

        Factors are sorted by total degree.

        Examples
        --------
        >>> a, b = sp.symbols("a b")
        >>> eliminate([a - b**2, a**3], [a]).factors()
        [(1, [(b, 6)])]
        """
        return [(c, [(sp.Poly.from_dict(f, *self.variables, domain=sp.ZZ).as_expr(), m)
                     for f, m in facs]) for c, facs in self._factor_dicts]

    @cached_property
    def _summary(self) -> dict:
        names = tuple(str(v) for v in self.variables)
        gens = []
        for poly, (const, facs) in zip(self.int_polys, self._factor_dicts, strict=True):
            gens.append({
                "polynomial": _sympy_text(poly, names),
                "degree": max((sum(m) for m in poly), default=0),
                "terms": len(poly),
                "content": const,
                "factors": [{"factor": _sympy_text(f, names), "multiplicity": m,
                             "degree": max(sum(k) for k in f), "terms": len(f)}
                            for f, m in facs],
            })
        return {
            "variables": list(names),
            "eliminated": [str(v) for v in self.eliminated],
            "engine": self.engine,
            "method": self.method,
            "seconds": self.seconds,
            "cached": self.cached,
            "generators": gens,
        }

    def as_dict(self) -> dict:
        """JSON-able summary: each generator as a sympy-parsable string with degree, terms,
        factors and multiplicities, plus engine, method and time.

        Examples
        --------
        >>> a, b = sp.symbols("a b")
        >>> d = eliminate([a - b**2, a - 4], [a]).as_dict()
        >>> d["generators"][0]["polynomial"], d["generators"][0]["factors"][0]["multiplicity"]
        ('b**2-4', 1)
        >>> sp.sympify(d["generators"][0]["polynomial"])
        b**2 - 4
        """
        import copy

        return copy.deepcopy(self._summary)


def to_int_polys(polys, gens) -> list[IntPoly]:
    """Sympy polynomials with rational coefficients as integer dicts over ``gens``.

    Raises ``ValueError`` for non-polynomial input or non-rational coefficients.

    Examples
    --------
    >>> a, b = sp.symbols("a b")
    >>> to_int_polys([a / 2 - b], [a, b])
    [{(1, 0): 1, (0, 1): -2}]
    """
    out = []
    for p in polys:
        try:
            poly = sp.Poly(sp.expand(sp.sympify(p)), *gens, domain=sp.QQ)
        except (sp.PolynomialError, sp.CoercionFailed, sp.GeneratorsNeeded) as exc:
            raise ValueError(f"not a polynomial over Q in {list(gens)}: {p}") from exc
        out.append(dict(poly.terms()))
    return [normalize(q) for q in out]


def _variables(polys, eliminate, keep):
    eliminate = tuple(eliminate)
    free: set = set()
    for p in polys:
        free |= sp.sympify(p).free_symbols
    keep = tuple(keep) if keep is not None else ()
    rest = sorted(free - set(eliminate) - set(keep), key=lambda s: s.name)
    names = [s.name for s in (*eliminate, *keep, *rest)]
    if len(set(names)) != len(names):
        raise ValueError(f"variable names must be distinct, got {names}")
    return eliminate, keep + tuple(rest)


def eliminate(polys: Sequence, eliminate: Sequence, keep: Sequence | None = None,
              engine: str = "flint", *, method: str | None = None, cache=None) -> Elimination:
    """Generators of the elimination ideal ``(polys) ∩ ℚ[keep]``, exact over ℚ.

    Parameters
    ----------
    polys : sequence of sympy expressions
        Polynomials with rational coefficients.
    eliminate : sequence of sympy.Symbol
        The variables to eliminate.
    keep : sequence of sympy.Symbol, optional
        Kept variables in the lex order wanted; symbols that appear in ``polys`` but in neither
        list (parameters such as ``l``) are kept too, after these, sorted by name.
    engine : {"flint", "sympy", "singular"}
    method : str, optional
        Engine-specific: flint ``"auto" | "norm" | "groebner"``, sympy ``"f5b" | "buchberger"``.
    cache : None, bool or :class:`orthoglide_cas.cache.Cache`
        ``True`` for the default disk cache; ``None``/``False`` computes every time.

    Returns
    -------
    Elimination
        ``generators`` is the reduced lex Gröbner basis of the elimination ideal.

    Examples
    --------
    >>> x, y, t = sp.symbols("x y t")
    >>> eliminate([x - t**2, y - t**3], eliminate=[t], keep=[x, y]).generators
    (x**3 - y**2,)
    >>> eliminate([x - t**2, y - t**3], [t], [x, y], engine="sympy").generators
    (x**3 - y**2,)
    """
    if engine not in ENGINES:
        raise ValueError(f"unknown engine {engine!r}; choose from {sorted(ENGINES)}")
    if engine == "singular" and _singular.executable() is None:
        raise RuntimeError("engine 'singular' needs the Singular binary on PATH "
                           "(Debian package 'singular')")
    elim, kept = _variables(polys, eliminate, keep)
    gens = (*elim, *kept)
    names = tuple(s.name for s in gens)
    ints = to_int_polys(polys, gens)
    store = None
    if cache:
        from ..cache import Cache, elimination_key

        store = cache if isinstance(cache, Cache) else Cache()
        key = elimination_key(ints, names, len(elim), engine, method, engine_versions(engine))
        hit = store.get_elimination(key, len(kept))
        if hit is not None:
            basis, meth, seconds = hit
            return _result(basis, kept, elim, engine, meth, seconds, cached=True)
    start = time.perf_counter()
    out = ENGINES[engine](ints, names, len(elim), method)
    seconds = time.perf_counter() - start
    basis, meth = out[0], out[1]
    if len(out) > 2:
        seconds = out[2]
    basis = normalize_basis(basis)
    if store is not None:
        store.put_elimination(key, basis, meth, seconds)
    return _result(basis, kept, elim, engine, meth, seconds)


def _result(basis, kept, elim, engine, meth, seconds, cached=False) -> Elimination:
    return Elimination(tuple(basis), tuple(kept), tuple(elim), engine, meth, float(seconds),
                       cached)


def membership(poly, polys, gens) -> bool:
    """Whether ``poly`` lies in the ideal generated by ``polys`` (exact, sympy grevlex GB).

    Examples
    --------
    >>> a, b = sp.symbols("a b")
    >>> membership(b - 9, [a**2 - b, a - 3], [a, b]), membership(b - 3, [a**2 - b, a - 3], [a, b])
    (True, False)
    """
    basis = sp.groebner(list(polys), *gens, order="grevlex", domain=sp.QQ)
    return bool(basis.contains(poly))


def verify_generator(generator, polys, eliminated, variables) -> dict:
    """Check, independently of the engines' Gröbner runs, that ``generator`` generates
    ``(polys) ∩ ℚ[variables]`` among principal ideals.

    Membership: the generator lies in ``(polys)``.  Minimality: for every irreducible factor
    ``p``, ``generator / p`` does **not** lie in it, so no proper divisor does.  A strict
    multiple of the true generator fails the second check.  Membership is decided by the norm
    criterion (:func:`~orthoglide_cas.elimination._flint.norm_membership`) for triangular
    quadratic systems such as ξ(X), else by a grevlex Gröbner basis computed by sympy.

    Parameters
    ----------
    generator : sympy.Expr
    polys : sequence of sympy.Expr
    eliminated, variables : sequences of sympy.Symbol

    Returns
    -------
    dict
        ``{"member": bool, "minimal": bool, "divisors_in_ideal": [factor strings],
        "criterion": "norm" | "grevlex"}``.

    Examples
    --------
    >>> a, b = sp.symbols("a b")
    >>> verify_generator(b - 9, [a**2 - b, a - 3], [a], [b])["minimal"]
    True
    >>> verify_generator((b - 9) * b, [a**2 - b, a - 3], [a], [b])["minimal"]
    False
    """
    elim, kept = tuple(eliminated), tuple(variables)
    gens = (*elim, *kept)
    g = sp.expand(generator)
    (gint,) = to_int_polys([g], kept)
    factors = [sp.Poly.from_dict(f, *kept, domain=sp.ZZ).as_expr()
               for f, _m in _flint_factor(gint, [s.name for s in kept])[1]]
    candidates = [g] + [sp.expand(sp.cancel(g / f)) for f in factors]
    ints = to_int_polys(candidates, kept)
    system = to_int_polys(polys, gens)
    answers = _flint.norm_membership(system, tuple(s.name for s in gens), len(elim),
                                     ints)
    criterion = "norm"
    if answers is None:
        criterion = "grevlex"
        basis = sp.groebner(list(polys), *gens, order="grevlex", domain=sp.QQ)
        answers = [bool(basis.contains(c)) for c in candidates]
    bad = [sp.sstr(f) for f, ok in zip(factors, answers[1:], strict=True) if ok]
    return {"member": answers[0], "minimal": not bad, "divisors_in_ideal": bad,
            "criterion": criterion}
