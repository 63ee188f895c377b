"""Exact real solving: every real solution of a square zero-dimensional polynomial system.

:func:`real_solutions` takes polynomials with rational coefficients, adds a separating linear
form ``t``, computes the reduced lex Gröbner basis of the whole ideal
(:func:`orthoglide_cas.algebra.elimination.eliminate`), reads its *shape* ``u_i − g_i(t),
h(t)`` (making the ideal radical first when it is not), isolates the real roots of ``h``
exactly with python-flint and evaluates the ``g_i`` in ball arithmetic to float accuracy.
A positive-dimensional solution set is decided exactly and refused.

Examples
--------
>>> x, y = sp.symbols("x y")
>>> [s.tolist() for s in real_solutions([x * y - 6, x - y - 1], [x, y])]
[[-2.0, -3.0], [3.0, 2.0]]
"""

from __future__ import annotations

import flint
import numpy as np
import sympy as sp

from orthoglide_cas.algebra.balls import working_precision
from orthoglide_cas.algebra.elimination import eliminate
from orthoglide_cas.base.exceptions import InputError, SingularityError

__all__ = ["real_solutions", "free_variable"]

_SEP = sp.Symbol("_t_separating")


def _trials(n: int):
    """Candidate separating forms.  Powers of 3 first: every ``Σ ±3^i`` differs, so the
    mirror-symmetric branches of a mechanism (``ρ_i = X_i ± r_i``) never collide in ``t``."""
    yield tuple(3**i for i in range(n))
    yield tuple((-1) ** i * (2 * i + 1) for i in range(n))
    for k in range(2, 8):
        yield tuple((i + 1) ** k % (7 + 4 * k) + 1 for i in range(n))


def _univariate(poly: dict, index: int) -> list[int] | None:
    """Ascending coefficients if ``poly`` involves only variable ``index``, else None."""
    coeffs: dict[int, int] = {}
    for m, c in poly.items():
        if any(e for j, e in enumerate(m) if j != index):
            return None
        coeffs[m[index]] = c
    return [coeffs.get(d, 0) for d in range(max(coeffs) + 1)]


def _shape(basis: list[dict], n: int):
    """``(h, [(rest_i, c_i)])`` when ``basis`` is ``[c_i u_i + rest_i(t)]_i + [h(t)]``."""
    if len(basis) != n + 1:
        return None
    h = _univariate(basis[-1], n)
    if h is None:
        return None
    gs = []
    for i, p in enumerate(basis[:-1]):
        lead = tuple(1 if j == i else 0 for j in range(n + 1))
        if lead not in p:
            return None
        rest = {m: c for m, c in p.items() if m != lead}
        coeffs = _univariate(rest, n) if rest else [0]
        if coeffs is None:
            return None
        gs.append((coeffs, p[lead]))
    return h, gs


def _squarefree(coeffs: list[int]) -> bool:
    p = flint.fmpz_poly(coeffs)
    return p.gcd(p.derivative()).degree() == 0


def _radical(system, unknowns, engine):
    """Seidenberg: the ideal plus the square-free part of each univariate eliminant."""
    extra = []
    for i, u in enumerate(unknowns):
        others = [v for j, v in enumerate(unknowns) if j != i]
        res = eliminate(system, eliminate=others, keep=[u], engine=engine) if others else None
        gens = res.int_polys if res is not None else None
        if res is None:  # one unknown: the gcd of the (univariate) polynomials
            polys = [sp.Poly(e, u, domain=sp.QQ) for e in system if sp.expand(e) != 0]
            poly = polys[0]
            for q in polys[1:]:
                poly = poly.gcd(q)
            coeffs = [int(c) for c in reversed(poly.clear_denoms()[1].all_coeffs())]
        else:
            if len(gens) != 1:
                raise SingularityError("the solution set is not finite (no univariate "
                                       f"eliminant in {u})")
            coeffs = _univariate(gens[0], 0)
        p = flint.fmpz_poly(coeffs)
        free = p // p.gcd(p.derivative())
        extra.append(sum(int(c) * u**d for d, c in enumerate(free.coeffs())))
    return [*system, *extra]


def real_solutions(polys, unknowns, engine: str = "flint") -> list[np.ndarray]:
    """All real solutions of a square zero-dimensional system with rational coefficients.

    Parameters
    ----------
    polys : sequence of sympy expressions
        Polynomials in ``unknowns`` only, with rational coefficients.
    unknowns : sequence of sympy.Symbol
    engine : str
        The :func:`orthoglide_cas.algebra.elimination.eliminate` engine (default python-flint).

    Returns
    -------
    list of numpy.ndarray
        One float vector per distinct real solution (correctly rounded up to a few ulp),
        ordered by the separating form ``t``.

    Raises
    ------
    SingularityError
        If the system has infinitely many complex solutions.

    Examples
    --------
    >>> x, y = sp.symbols("x y")
    >>> [s.tolist() for s in real_solutions([x**2 + y**2 - 25, x - y - 1], [x, y])]
    [[-3.0, -4.0], [4.0, 3.0]]
    >>> real_solutions([x**2 + 1, y], [x, y])
    []
    >>> real_solutions([(x - 1)**2, y - x], [x, y])     # a double root, found once
    [array([1., 1.])]
    """
    unknowns = list(unknowns)
    n = len(unknowns)
    # a zero polynomial (a constraint that vanishes identically at these givens) says nothing:
    # the engines are not given it (python-flint aborts the process on a zero divisor)
    system = [e for e in (sp.expand(p) for p in polys) if e != 0]
    if not system:
        raise SingularityError(_INFINITE.format(what="every equation vanishes identically"))
    radical = False
    for c in _trials(n):
        lin = _SEP - sum(ci * u for ci, u in zip(c, unknowns, strict=True))
        res = eliminate([*system, lin], eliminate=[], keep=[*unknowns, _SEP], engine=engine)
        if tuple(res.variables) != (*unknowns, _SEP):
            raise InputError("polys involve symbols other than the unknowns: "
                             f"{[str(v) for v in res.variables]}")
        basis = list(res.int_polys)
        if len(basis) == 1 and set(basis[0]) == {(0,) * (n + 1)}:
            return []
        free = free_variable(basis, n + 1)
        if free is not None:
            name = str(unknowns[free]) if free < n else "the separating form t"
            raise SingularityError(_INFINITE.format(
                what=f"no leading term of its lex Groebner basis is a pure power of {name}"))
        shape = _shape(basis, n)
        if shape is not None and _squarefree(shape[0]):
            return _points(*shape)
        if not radical:
            system, radical = _radical(system, unknowns, engine), True
    raise SingularityError("no separating linear form found among the trials")


_INFINITE = ("the solution set is not finite: infinitely many solutions, a positive-"
             "dimensional set (decided exactly: {what})")


def free_variable(basis: list[dict], nvars: int) -> int | None:
    """The index of a variable that no leading monomial of the lex Gröbner basis ``basis`` is
    a pure power of, or None: the ideal is zero-dimensional iff every variable has one
    (the finiteness criterion).

    Parameters
    ----------
    basis : list of dict
        A lex Gröbner basis as integer dicts ``{exponents: coefficient}`` (exponent tuples in
        the variable order, the first variable the largest).
    nvars : int
        The number of variables.

    Returns
    -------
    int or None
        The first variable index with no pure-power leading monomial; None when every
        variable has one (the ideal is zero-dimensional).

    Examples
    --------
    >>> free_variable([{(1, 0): 1, (0, 1): -1}, {(0, 2): 1, (0, 0): -1}], 2) is None
    True
    >>> free_variable([{(1, 0): 1, (0, 1): -1}], 2)
    1
    """
    pure = set()
    for p in basis:
        lead = max(p)  # lex: exponent tuples compare as the variable order u_1 > ... > t
        used = [i for i, e in enumerate(lead) if e]
        if len(used) == 1:
            pure.add(used[0])
    return next((i for i in range(nvars) if i not in pure), None)


def _points(h: list[int], gs) -> list[np.ndarray]:
    """The real roots of ``h`` pushed through ``u_i = −rest_i(t)/c_i``, to float accuracy."""
    hp = flint.fmpz_poly(h)
    rests = [(flint.fmpz_poly(r), int(c)) for r, c in gs]
    # evaluating g_i cancels about as many bits as its coefficients have: start there
    start = 64 + max((max(abs(int(v)) for v in r.coeffs()).bit_length() if r.degree() >= 0
                      else 0) for r, _c in rests)
    bits = max(64, 1 << (start - 1).bit_length())
    for _ in range(6):
        with working_precision(bits):
            roots = [r.real for r, _m in hp.complex_roots() if r.imag.is_zero()]
            out, ok = [], True
            for t in roots:
                vals = [-(r(t)) / c for r, c in rests]
                mids = np.array([float(v.mid()) for v in vals])
                size = max(float(np.max(np.abs(mids))) if mids.size else 0.0, 1e-300)
                if not np.all(np.isfinite(mids)) or any(
                        float(v.rad()) > 1e-15 * size for v in vals):
                    ok = False
                    break
                out.append(mids)
            if ok:
                return out
        bits *= 2
    raise SingularityError("root refinement did not reach float accuracy")  # pragma: no cover


# ----------------------------------------------------------------------------------------
# Newton and Krawczyk
