"""The 3-RPR's DKP sextic on one joint-space section (private part of
:mod:`orthoglide_cas.analysis.cuspidal`).

The symbolic sextic (cached per mechanism), :class:`_Section` (the sextic at a fixed joint
in ``t`` and the squared free joints, its t-derivatives, ``D(t)`` and ball evaluators), the
exact real roots of an eliminant, the univariate eliminants of the triple-root system and
the exact test at ``t = ∞``, the Krawczyk test of ``S = S_t = S_tt = 0`` and the exact test
``D(t₀) = 0``: the machinery of :func:`~orthoglide_cas.analysis.cuspidal.cusp_points`."""

from __future__ import annotations

import weakref
from concurrent.futures import ThreadPoolExecutor

import flint
import numpy as np
import sympy as sp
from flint import arb, arb_mat

from orthoglide_cas.algebra.balls import eval_terms, sympy_terms
from orthoglide_cas.algebra.elimination import eliminate
from orthoglide_cas.algebra.krawczyk import krawczyk, preconditioner
from orthoglide_cas.analysis.cuspidal._common import _check_mech
from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.mechanism import Mechanism

_SEXTICS: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def _symbolic_sextic(mech: Mechanism):
    """The symbolic DKP sextic of a 3-RPR-like mechanism (cached per mechanism)."""
    from orthoglide_cas.mechanisms.rpr3 import dkp_univariate

    _check_mech(mech)
    if len(mech.joints) != 3 or len(mech.pose) != 4 or (2, 3) not in mech.angle_pairs:
        raise InputError(
            f"{mech.name}: the cusp finder needs a 3-joint mechanism with pose (x, y, c, s), "
            f"c^2 + s^2 = 1 and the 3-RPR's DKP sextic (mechanisms.make_3rpr); got "
            f"{len(mech.joints)} joints and pose ({', '.join(p.name for p in mech.pose)})")
    if mech not in _SEXTICS:
        uni = dkp_univariate(mech)  # InputError when F_1 - F_i is not linear in (x, y)
        if uni.degree != 6:
            raise InputError(f"{mech.name}: the DKP univariate has degree {uni.degree}, "
                             "not the 3-RPR's sextic")
        _SEXTICS[mech] = uni
    return _SEXTICS[mech]


class _Section:
    """The sextic at one fixed joint, its derivatives in t and ball evaluators."""

    def __init__(self, mech: Mechanism, index: int, value: sp.Rational, uni) -> None:
        self.mech, self.index, self.value = mech, index, value
        self.free = tuple(j for j in range(3) if j != index)
        self.t = uni.t
        self.h, self.alg = uni.algebraic if uni.algebraic else (None, None)
        rho = [mech.joints[j] for j in self.free]
        S = sp.expand(uni.poly.xreplace({mech.joints[index]: value}))
        poly = sp.Poly(S, self.t, *rho)
        # F_i has ρ_i only squared: the sextic is even in each free joint; use u = ρ²
        self.squared = all(m[1] % 2 == 0 and m[2] % 2 == 0 for m in poly.monoms())
        self.u = sp.symbols(f"{rho[0].name}_sq {rho[1].name}_sq" if self.squared
                            else f"{rho[0].name} {rho[1].name}", real=True)
        half = 2 if self.squared else 1
        S = sp.Poly.from_dict({(a, b // half, c // half): co for (a, b, c), co in poly.terms()},
                              self.t, *self.u).as_expr()
        self.S = S
        self.derivs = [S]
        for _ in range(3):
            self.derivs.append(sp.expand(sp.diff(self.derivs[-1], self.t)))
        self.gens = (self.t, *self.u) + ((self.h,) if self.h is not None else ())
        self.unknowns = (self.t, *self.u)
        self.system = self.derivs[:3] + ([self.alg.minpoly(self.h)] if self.h is not None
                                         else [])
        # D(t): the determinant of F_1 - F_2, F_1 - F_3 in (x, y), times (1 + t²)^deg
        x, y, c, s = mech.pose
        lin = [mech.over_q(mech.constraints[0] - mech.constraints[i]) for i in (1, 2)]
        rows = [[sp.Poly(e, x, y).coeff_monomial(v) for v in (x, y)] for e in lin]
        D = sp.expand(rows[0][0] * rows[1][1] - rows[0][1] * rows[1][0])
        deg = sp.Poly(D, c, s).total_degree() if D.has(c, s) else 0
        w = 1 + self.t**2
        Dt = sp.expand(sp.cancel(D.xreplace({c: (1 - self.t**2) / w, s: 2 * self.t / w})
                                 * w**deg))
        self.D = Dt
        self.lin = lin

    def terms(self, exprs, gens=None):
        gens = self.gens if gens is None else gens
        return [sympy_terms(e, gens) for e in exprs]

    def hball(self) -> list:
        return [self.alg.ball()] if self.h is not None else []


def _real_roots(expr, var) -> list:
    """The real roots of the square-free part of an integer polynomial, as balls, sorted."""
    poly = sp.Poly(expr, var)
    p = flint.fmpz_poly([int(c) for c in reversed(poly.clear_denoms()[1].all_coeffs())])
    p = p // p.gcd(p.derivative())
    return sorted((r.real for r, _m in p.complex_roots() if r.imag.is_zero()),
                  key=lambda b: float(b.mid())), p


def _univariate_balls(terms, gens_values, nt: int):
    """Coefficients (balls) in ``t`` of a term list over ``(t, rest...)``: rest evaluated."""
    out = [arb(0)] * (nt + 1)
    for exps, c in terms:
        v = c
        for e, b in zip(exps[1:], gens_values, strict=True):
            for _ in range(e):
                v = v * b
        out[exps[0]] = out[exps[0]] + v
    return out


def _horner(coeffs, tb):
    v = arb(0)
    for c in reversed(coeffs):
        v = v * tb + c
    return v


def _eliminants(sec: _Section, engine: str, cache):
    """The univariate eliminant of the triple-root system in each of t, u_j, u_k (exact), and
    :func:`_at_infinity`, run in parallel."""
    def one(var):
        others = [v for v in sec.gens if v != var]
        return eliminate(sec.system, eliminate=others, keep=[var], engine=engine, cache=cache)

    with ThreadPoolExecutor(max_workers=4) as pool:  # msolve runs as processes: parallel
        infinity = pool.submit(_at_infinity, sec, engine, cache)
        results = list(pool.map(one, sec.unknowns))
        return results, infinity.result()


def _at_infinity(sec: _Section, engine: str, cache) -> str:
    """Whether ``S`` can have a triple root at ``t = ∞`` (φ = π): its three leading
    coefficients in ``t`` (polynomials in the free joints and h) have no common zero."""
    poly = sp.Poly(sec.S, sec.t)
    n = poly.degree()
    lead = [sp.expand(poly.coeff_monomial(sec.t**k)) for k in (n, n - 1, n - 2)]
    lead = [e for e in lead if e != 0]
    if not lead:
        return "S has degree < 3 in t on the whole section: phi = pi not examined"
    if any(e.is_number for e in lead):
        return "none"
    extra = list(sec.system[3:])
    rest = [v for v in sec.gens if v != sec.t]
    res = eliminate(lead + extra, eliminate=rest[1:], keep=rest[:1], engine=engine,
                    cache=cache)
    if res.int_polys and all(set(p) == {(0,)} for p in res.int_polys):
        return "none"
    return "not excluded: the leading coefficients of S have common zeros (phi = pi)"


def _krawczyk_cusp(sec: _Section, tb, ub, hb, fterms, jterms):
    """A Krawczyk box of (S, S_t, S_tt) = 0 holding the candidate ``(tb, ub)``, or None."""
    y = np.array([float(tb.mid()), float(ub[0].mid()), float(ub[1].mid())])

    def F(Y):
        return [eval_terms(te, [*Y, *hb]) for te in fterms]

    def J(Y):
        return arb_mat([[eval_terms(te, [*Y, *hb]) for te in row] for row in jterms])

    J0 = J([arb(float(v)) for v in y])
    C = preconditioner([[float(J0[i, j].mid()) for j in range(3)] for i in range(3)])
    if C is None:
        return None
    need = np.array([float(b.rad()) + abs(float(b.mid()) - v)
                     for b, v in zip((tb, *ub), y, strict=True)])
    scale = np.maximum(1.0, np.abs(y))
    for rel in (1e-13, 1e-12, 1e-11, 1e-10, 1e-9, 1e-8, 1e-7, 1e-6):
        r = np.maximum(rel * scale, 4 * need)
        test = krawczyk(F, J, y, r, C, exclude=False)
        if test.status == "proved" and all(
                Yb.contains(b) for Yb, b in zip(test.box, (tb, *ub), strict=True)):
            return test
    return None


def _d_is_zero(sec: _Section, tb, t_poly) -> bool:
    """Whether ``D(t₀) = 0`` exactly at the real root ``t₀`` (ball ``tb``) of ``t_poly``.

    ``gcd(t_poly, N(D))`` (``N`` the norm over ℚ when D involves h) has ``t₀`` as a root iff
    ``N(D)(t₀) = 0``; then ``D(t₀, h) = 0`` when every conjugate ``D(t₀, h')`` excludes 0."""
    var = sec.t
    D = sec.D
    if sec.h is not None and D.has(sec.h):
        norm = sp.expand(sp.resultant(D, sec.alg.minpoly(sec.h), sec.h))
    else:
        norm = D
    if norm == 0:
        return True
    nd = sp.Poly(norm, var)
    q = flint.fmpz_poly([int(c) for c in reversed(nd.clear_denoms()[1].all_coeffs())])
    g = t_poly.gcd(q)
    if g.degree() < 1:
        return False
    if not any(r.imag.is_zero() and r.real.overlaps(tb) for r, _m in g.complex_roots()):
        return False
    if sec.h is None or not D.has(sec.h):
        return True
    conj = [r for r, _m in flint.fmpz_poly(list(sec.alg.coeffs)).complex_roots()
            if not (r.imag.is_zero() and r.real.overlaps(sec.alg.ball()))]
    dt = sympy_terms(D, (var, sec.h))
    return all(not eval_terms(dt, [flint.acb(tb), hc]).contains(0) for hc in conj)
