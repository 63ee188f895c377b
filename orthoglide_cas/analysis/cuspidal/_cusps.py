"""The cusps of a joint-space section of a 3-RPR (private part of
:mod:`orthoglide_cas.analysis.cuspidal`): :class:`Cusp`, :class:`CuspPoints` and
:func:`cusp_points` (exact elimination, then certified numbers; the sextic's machinery is
in :mod:`._section`), and the pose and horn direction of each certified cusp."""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import flint
import numpy as np
import sympy as sp
from flint import arb, arb_mat

from orthoglide_cas.algebra.balls import eval_terms, lower, sympy_terms, upper
from orthoglide_cas.analysis.cuspidal._common import _joint_index, _precision
from orthoglide_cas.analysis.cuspidal._section import (
    _d_is_zero,
    _eliminants,
    _horner,
    _krawczyk_cusp,
    _real_roots,
    _Section,
    _symbolic_sextic,
    _univariate_balls,
)
from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.base.numbers import exact_rational
from orthoglide_cas.mechanism import Mechanism

#: Working precision (bits) of the exact-to-ball steps of :func:`cusp_points`.
CUSP_PRECISION = 128


@dataclass(frozen=True, eq=False)
class Cusp:
    """One cusp of a joint-space section: a triple solution of the DKP, certified.

    Attributes
    ----------
    joints : numpy.ndarray, shape (3,)
        The joint vector (the fixed joint's float, the free ones the box midpoints), mm.
    fixed : tuple
        ``(index, exact value)`` of the fixed joint.
    plane : tuple of int
        The indices of the two free joints (the section plane).
    box : dict
        ``name -> (lower, upper)`` for ``t`` and the two free joints: the Krawczyk box of
        ``S = S_t = S_tt = 0`` (exactly one solution in it), floats rounded outward.
    t : flint.arb
        ``tan(φ/2)`` of the triple root (the box's ``t`` ball).
    phi : float
        ``2 atan(t)``, rad.
    pose : numpy.ndarray, shape (4,)
        The cusp's pose ``(x, y, c, s)`` (midpoints; ``(x, y)`` by the linear equations
        ``F_1 − F_2 = F_1 − F_3 = 0`` in ball arithmetic).
    pose_box : numpy.ndarray, shape (4, 2)
        An enclosure of that pose (lower, upper per coordinate).
    derivatives : tuple of flint.arb
        ``S, S_t, S_tt, S_ttt`` on the box: the first three contain 0, the last excludes it.
    inside : numpy.ndarray, shape (2,)
        A unit vector in the section plane (free joints, mm) pointing into the cusp's horn,
        where three DKP solutions near the triple root are real.
    """

    joints: np.ndarray
    fixed: tuple
    plane: tuple
    box: dict
    t: arb
    phi: float
    pose: np.ndarray
    pose_box: np.ndarray
    derivatives: tuple
    inside: np.ndarray

    @property
    def status(self) -> str:
        """``proved``: a Krawczyk box holds exactly this one triple root (always, by
        construction: :func:`cusp_points` lists only proved cusps)."""
        return "proved"

    def as_dict(self) -> dict:
        """JSON-able numbers.

        Examples
        --------
        >>> sorted(Cusp.__dataclass_fields__)[:3]
        ['box', 'derivatives', 'fixed']
        """
        return {"joints": self.joints.tolist(), "fixed": [self.fixed[0], str(self.fixed[1])],
                "plane": list(self.plane), "t": float(self.t.mid()), "phi": self.phi,
                "pose": self.pose.tolist(), "box": {k: list(v) for k, v in self.box.items()},
                "inside": self.inside.tolist(), "status": self.status}


@dataclass(frozen=True, eq=False)
class CuspPoints:
    """The result of :func:`cusp_points`: the cusps, what was rejected and why, the cost.

    Iterates (and indexes) over :attr:`cusps`, ordered by the first free joint.

    Attributes
    ----------
    cusps : list of Cusp
    rejected : list of dict
        Real triple roots of the sextic (positive squared joints) that are **not** cusps:
        where ``D(t) = 0`` exactly (the linear equations for ``(x, y)`` are singular: two
        poses share that φ, and the sextic's root is double for that reason).
    undecided : list of dict
        Candidates neither excluded nor certified (none for the literature robot).
    eliminants : dict
        Variable -> ``(degree, [(factor degree, multiplicity), ...])`` of its eliminant.
    at_infinity : str
        Whether a cusp at ``φ = π`` (``t = ∞``) is excluded: ``"none"`` when the three
        leading coefficients of ``S`` have no common zero (exact), else a warning.
    candidates : int
        Products of real roots examined.
    seconds : dict
        ``{"sextic", "elimination", "certification", "total"}`` wall times (s).
    method : str
        The elimination engine/method.
    """

    joint: str
    value: sp.Rational
    cusps: list
    rejected: list
    undecided: list
    eliminants: dict
    at_infinity: str
    candidates: int
    seconds: dict
    method: str

    def __iter__(self):
        return iter(self.cusps)

    def __len__(self) -> int:
        return len(self.cusps)

    def __getitem__(self, i) -> Cusp:
        return self.cusps[i]

    def as_dict(self) -> dict:
        """JSON-able summary."""
        return {"section": {self.joint: str(self.value)},
                "cusps": [c.as_dict() for c in self.cusps], "rejected": self.rejected,
                "undecided": self.undecided, "at_infinity": self.at_infinity,
                "eliminants": {k: [v[0], [list(f) for f in v[1]]]
                               for k, v in self.eliminants.items()},
                "candidates": self.candidates, "method": self.method,
                "seconds": {k: round(v, 3) for k, v in self.seconds.items()}}


_CUSP_CACHE: dict = {}


def cusp_points(mech: Mechanism, joint="rho1", value="14.98", *, engine: str = "auto",
                cache=None) -> CuspPoints:
    """The cusps of the joint-space section ``joint = value`` of a 3-RPR, exact and certified.

    A cusp is a real point ``(t, ρ_j, ρ_k)`` of ``S = S_t = S_tt = 0``, ``S`` the DKP sextic
    (:func:`~orthoglide_cas.mechanisms.rpr3.dkp_univariate`) in ``t = tan(φ/2)`` over
    ``ℚ(h)``, ``ρ_j, ρ_k`` the two free joints, where the linear equations that give
    ``(x, y)`` are regular (``D(t) ≠ 0``), so that the triple root is a triple DKP solution.

    The method: exact elimination, then certified numbers (no seeds; no Newton search).
    :func:`~orthoglide_cas.kinematics.solvers.real_solutions` on the same system did not finish in
    15 minutes (its full lex basis of this non-radical ideal, converted by python-flint);
    univariate eliminants take msolve seconds.

    1. ``S`` is even in ``ρ_j, ρ_k``: the unknowns are ``u = ρ²``; the algebraic platform
       coordinate ``h`` is one more unknown with its minimal polynomial (so the system is
       over ℚ and its solutions come for ``h`` and its conjugate ``−h``).
    2. The **univariate eliminant** of that system in each of ``t, u_j, u_k``
       (:func:`~orthoglide_cas.algebra.elimination.eliminate`, ``engine``; msolve under ``auto``:
       multi-modular, correct with high probability, see docs/eliminations.md).  Every
       solution's coordinates are among their real roots, isolated exactly
       (``fmpz_poly.complex_roots``, 128 bits).
    3. Every product of real-root balls (positive ``u`` only: real legs) is either
       **excluded** (``S``, ``S_t`` or ``S_tt`` excludes 0 on it, at ``h``'s ball: this drops
       the conjugate's solutions too), or **certified** by a Krawczyk test on
       ``(S, S_t, S_tt)`` whose box contains it (exactly one solution there), or left
       undecided.  So the list is complete (as far as the eliminants are: msolve's are
       probabilistic) and each entry proved.
    4. A certified triple root where ``D(t) = 0`` exactly (the gcd of the t-eliminant with
       D's norm, the conjugate excluded in balls) is *rejected*: two poses share that φ and
       the sextic's root is double for that reason, not a cusp (:attr:`CuspPoints.rejected`).
    5. ``t = ∞`` (φ = π) is examined exactly: the three leading coefficients of ``S`` have no
       common zero (:attr:`CuspPoints.at_infinity` is ``"none"``).

    Then per cusp: the pose (``c, s`` from ``t``; ``(x, y)`` solving ``F_1 − F_2 = F_1 − F_3
    = 0`` in ball arithmetic), ``S, …, S_ttt`` on the box (``S_ttt`` excludes 0: an ordinary
    cusp), and the direction of its horn (:attr:`Cusp.inside`: along the tangent
    ``∇_u S · δ = 0``, on the side where ``(∇_u S_t · δ) S_ttt < 0``, where the local cubic
    ``S_ttt τ³/6 + (∇_u S_t · δ) τ`` has three real roots).

    Measured for the literature robot at ``ρ1 = 14.98``: about 3 s for the symbolic sextic
    (once per mechanism), 3 s for the three eliminations (msolve, in parallel), under a
    second for the ~5000 candidate products and the Krawczyk tests.  Results are kept per
    process (same mechanism, section and engine: returned at once).

    Parameters
    ----------
    mech : Mechanism
        A 3-RPR (:func:`~orthoglide_cas.mechanisms.make_3rpr`).
    joint : str or int
        The fixed joint (name or index), default ``"rho1"``.
    value : exact number
        Its value (mm; a float is its shortest decimal), default ``"14.98"`` = 1498/100.
    engine : str
        The elimination engine (default ``auto``).
    cache : None, bool or Cache
        Passed to :func:`~orthoglide_cas.algebra.elimination.eliminate`.

    Returns
    -------
    CuspPoints
        Iterable over the cusps, ordered by the first free joint.

    Raises
    ------
    InputError
        Not a 3-joint mechanism with the 3-RPR's sextic, a bad joint or value, a section
        where the system is not zero-dimensional.

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import RPR3
    >>> cusps = cusp_points(RPR3, "rho1", "14.98")
    >>> len(cusps), len(cusps.rejected), cusps.at_infinity, cusps.undecided
    (6, 4, 'none', [])
    >>> c = cusps[1]
    >>> c.joints.round(4).tolist(), round(c.phi, 4), c.box["rho2"][1] - c.box["rho2"][0] < 1e-9
    ([14.98, 13.8515, 6.2601], -0.0454, True)
    """
    start = time.perf_counter()
    uni = _symbolic_sextic(mech)
    t_sextic = time.perf_counter() - start
    index = _joint_index(mech, joint)
    v = exact_rational(value, "value", positive=True)
    key = (mech.structure_key, tuple((k, str(p)) for k, p in mech.params.items()), index, v,
           engine)
    if key in _CUSP_CACHE:
        return _CUSP_CACHE[key]
    sec = _Section(mech, index, v, uni)
    t0 = time.perf_counter()
    results, at_inf = _eliminants(sec, engine, cache)
    t1 = time.perf_counter()
    eliminants, roots, sqfree = {}, [], []
    for var, res in zip(sec.unknowns, results, strict=True):
        if len(res.int_polys) != 1 or set(res.int_polys[0]) == {(0,)}:
            raise InputError(f"{mech.name}: the triple-root system at {mech.joints[index]} = "
                             f"{v} has no univariate eliminant in {var} (not "
                             "zero-dimensional, or no solution)")
        g = res.generators[0]
        _c, facs = sp.factor_list(g)
        eliminants[var.name] = (int(sp.Poly(g, var).degree()),
                                [(int(sp.Poly(f, var).degree()), int(m)) for f, m in facs
                                 if f.has(var)])
        with _precision(CUSP_PRECISION):
            balls, p = _real_roots(g, var)
        roots.append(balls)
        sqfree.append(p)
    method = results[0].method
    names = [mech.joints[j].name for j in sec.free]
    cusps, rejected, undecided = [], [], []
    with _precision(CUSP_PRECISION):
        hb = sec.hball()
        positive = [[b for b in r if b > 0] for r in roots[1:]]
        nt = int(sp.Poly(sec.S, sec.t).degree())
        d_terms = sec.terms(sec.derivs)
        fterms = d_terms[:3]
        jterms = [[sympy_terms(sp.diff(e, w), sec.gens) for w in sec.unknowns]
                  for e in sec.derivs[:3]]
        D_terms = sympy_terms(sec.D, (sec.t,) + ((sec.h,) if sec.h is not None else ()))
        count = 0
        for u1 in positive[0]:
            for u2 in positive[1]:
                coeffs = [_univariate_balls(te, [u1, u2, *hb], nt) for te in fterms]
                for tb in roots[0]:
                    count += 1
                    if any(not _horner(c, tb).contains(0) for c in coeffs):
                        continue
                    where = {"t": float(tb.mid()), names[0]: _sqrt_mid(u1, sec.squared),
                             names[1]: _sqrt_mid(u2, sec.squared)}
                    if eval_terms(D_terms, [tb, *hb]).contains(0):
                        if _d_is_zero(sec, tb, sqfree[0]):
                            rejected.append({**where, "why": _D_ZERO})
                        else:
                            undecided.append({**where, "why": "D(t) not decided"})
                        continue
                    test = _krawczyk_cusp(sec, tb, (u1, u2), hb, fterms, jterms)
                    if test is None:
                        undecided.append({**where, "why": "Krawczyk test not proved"})
                        continue
                    cusps.append(_make_cusp(sec, test, hb, d_terms))
    cusps = _dedupe(cusps)
    cusps.sort(key=lambda c: float(c.joints[sec.free[0]]))
    end = time.perf_counter()
    seconds = {"sextic": t_sextic, "section": t0 - start - t_sextic,
               "elimination": t1 - t0, "certification": end - t1, "total": end - start}
    out = CuspPoints(mech.joints[index].name, v, cusps, rejected, undecided, eliminants,
                     at_inf, count, seconds, method)
    _CUSP_CACHE[key] = out
    return out


_D_ZERO = ("D(t) = 0 exactly: the linear equations in (x, y) are singular (two poses share "
           "this phi); a double root of the sextic for that reason, not a cusp")


def _sqrt_mid(b, squared: bool) -> float:
    m = float(b.mid())
    return math.sqrt(m) if squared else m


def _dedupe(cusps: list) -> list:
    """Candidates inside one Krawczyk box are one solution (at most one per box)."""
    out = []
    for c in cusps:
        if not any(all(o.box[k][0] <= c.box[k][0] and c.box[k][1] <= o.box[k][1]
                       or c.box[k][0] <= o.box[k][0] and o.box[k][1] <= c.box[k][1]
                       for k in c.box) for o in out):
            out.append(c)
    return out


def _make_cusp(sec: _Section, test, hb, d_terms) -> Cusp:
    """The :class:`Cusp` of a proved Krawczyk box of the triple-root system."""
    mech = sec.mech
    Y = test.box
    tb, u = Y[0], Y[1:]
    rho = [u_i.sqrt() if sec.squared else u_i for u_i in u]
    derivs = tuple(eval_terms(te, [*Y, *hb]) for te in d_terms)
    w = 1 + tb * tb
    cb, sb = (1 - tb * tb) / w, 2 * tb / w
    joints_b = [None] * 3
    joints_b[sec.index] = arb(flint.fmpq(int(sec.value.p), int(sec.value.q)))
    for j, r in zip(sec.free, rho, strict=True):
        joints_b[j] = r
    x, y, c, s = mech.pose
    gens = (x, y, c, s, *mech.joints) + ((sec.h,) if sec.h is not None else ())
    vals0 = [arb(0), arb(0), cb, sb, *joints_b, *hb]
    M, rhs = [], []
    for e in sec.lin:
        p = sp.Poly(e, x, y)
        row = [eval_terms(sympy_terms(p.coeff_monomial(v), gens), vals0) for v in (x, y)]
        M.append(row)
        rhs.append(-eval_terms(sympy_terms(p.coeff_monomial(1), gens), vals0))
    xy = arb_mat(M).solve(arb_mat([[rhs[0]], [rhs[1]]]))
    pose_b = [xy[0, 0], xy[1, 0], cb, sb]
    pose_box = np.array([[lower(b), upper(b)] for b in pose_b])
    # the horn: along the tangent ∇_u S · δ = 0, where (∇_u S_t · δ) S_ttt < 0
    mid = [arb(float(b.mid())) for b in Y]
    grad = [[float(eval_terms(sympy_terms(sp.diff(sec.derivs[k], w_), sec.gens),
                              [*mid, *hb]).mid()) for w_ in sec.u] for k in (0, 1)]
    s3 = float(derivs[3].mid())
    d = np.array([-grad[0][1], grad[0][0]])
    if float(np.dot(grad[1], d)) * s3 > 0:
        d = -d
    if sec.squared:  # δρ = δu / (2ρ)
        d = d / (2 * np.array([float(r.mid()) for r in rho]))
    d = d / float(np.linalg.norm(d))
    names = ["t"] + [mech.joints[j].name for j in sec.free]
    box = {n: (lower(b), upper(b)) for n, b in zip(names, [tb, *rho], strict=True)}
    joints = np.array([float(b.mid()) for b in joints_b])
    tm = float(tb.mid())
    return Cusp(joints, (sec.index, sec.value), sec.free, box, tb, 2 * math.atan(tm),
                np.array([float(b.mid()) for b in pose_b]), pose_box, derivs, d)
