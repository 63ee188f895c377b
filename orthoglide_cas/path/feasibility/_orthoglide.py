"""The Orthoglide's exact feasibility of a path: workspace, joint range, det(A) ≠ 0 and
det(B) ≠ 0 for all t.

Samples cannot tell whether a path stays regular between two of them: a circle can cross
det(A) = 0 twice within 1e-4 s.  This module *decides* the question, exactly, for the paths
whose points are rational functions of one parameter — the package's circles and segments.

Both are conics (or lines) with rational data, so each is the image of the projective line
under a map ``u ↦ X(u) = N(u) / W(u)`` with integer polynomials ``N`` of degree ≤ 2 and
``W = D (1 + u²) > 0``:

* a circle, by the half-angle substitution ``u = tan(θ/2)`` (``u = ∞`` is ``θ = π``);
* a segment ``a + σ (b - a)``, by ``σ = u² / (1 + u²)`` (``u = ∞`` is the end ``b``).

A homogeneous polynomial ``H(x, y, z, l)`` of degree ``d`` pulled back along the path is an
integer polynomial ``P(u) = H(N, l W)`` whose sign is that of ``H(X(u))``.  Its real roots are
counted and isolated exactly by python-flint (``fmpz_poly.complex_roots``: real roots come
with an exactly zero imaginary part), the point at infinity having multiplicity
``2d - deg P``.  On the whole closed path:

* **workspace** — the radicands ``R_i = l² - X_j² - X_k²`` must be > 0.  ``R_i`` is negative
  somewhere iff ``P`` is negative at one point or has a real zero of odd multiplicity; a zero
  with ``R_i ≥ 0`` elsewhere touches the workspace boundary, where ``X_i - ρ_i = ±√R_i = 0``:
  a serial singularity (det(B) = 0).  So ``R_i > 0`` everywhere is exactly det(B) ≠ 0.
* **det(A)** — on the path, every ``X`` with det(A(X, ρ)) = 0 for a real ``ρ`` of *some*
  working mode is a zero of ξ(X), the generator of the projection of ``(F, det A)`` onto the
  workspace (:func:`orthoglide_cas.kinematics.singularity.xi`).  If the square-free ξ pulled back
  along
  the path has no real zero, det(A) ≠ 0 along the path in every working mode: proved.  At each
  real zero (isolated in a rational interval, refined by exact bisection) the working mode's
  own det(A) is evaluated in ball arithmetic: a ball that excludes 0 shows the zero belongs
  to another working mode; a ball that still contains 0 at 2⁻²⁰⁰ is reported as a singular
  configuration of this mode (it is one, up to that width: never a false "regular").
* **joint range** (when the robot has one) — ``ρ_i = lo`` forces ``R_i = (lo - X_i)²``; the
  zeros of that polynomial are checked one by one for the sign condition ``s_i (lo - X_i) ≥ 0``
  that makes them genuine, and the side of the range is read at one exact point.

Root isolation costs grow with the size of the coefficients, that is with the bits of the
data's common denominator (a coordinate of 5e-324 mm brings 1074 of them).  For such data two
ball-arithmetic stages run first (``method == "certified"``): one box holding the whole path
(every radicand > 0 and ξ ≠ 0 on it prove the path regular), then an adaptive subdivision of the
path in which each arc is proved regular by this working mode's own det(A) excluding 0, a
radicand certified < 0 at a point decides ``workspace``, and det(A) certified of both signs
across arcs inside the workspace decides ``singular``.  What they leave open (a tangency) goes
to the exact root counting (``method == "exact"``), which decides everything on data of up to
64 bits directly.

The numeric stages (:func:`orthoglide_cas.path.trajectory.joint_motion`, the accuracy maps and
placement) call :func:`orthoglide_cas.path.feasibility.decide_path` after their sampled checks: a
path the samples accept is still refused if the exact decision finds a singularity between
two samples.

Examples
--------
>>> from orthoglide_cas.path.trajectory import Circle, paper_trajectory
>>> decide_orthoglide_path(paper_trajectory("T5")).status
'ok'
>>> decide_orthoglide_path(Circle((10, 20, 30), radius=1e-9)).method     # one box holds it
'certified'
>>> res = decide_orthoglide_path(Circle((100, 100, 160), radius=14.321523982855124))
>>> res.status, res.method
('singular', 'exact')
"""

from __future__ import annotations

from fractions import Fraction
from functools import lru_cache

import flint
from flint import arb, fmpq, fmpz_poly

from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.base.numbers import binary_fraction
from orthoglide_cas.mechanisms.orthoglide import PROTOTYPE, Orthoglide
from orthoglide_cas.path._curves import Circle
from orthoglide_cas.path.feasibility._conic import ConicPath as _ConicPath
from orthoglide_cas.path.feasibility._conic import Root as _Root
from orthoglide_cas.path.feasibility._conic import coeff as _coeff
from orthoglide_cas.path.feasibility._conic import conic_path as _conic_path
from orthoglide_cas.path.feasibility._conic import inverse_quintic as _inverse_quintic
from orthoglide_cas.path.feasibility._conic import point_balls as _point_balls
from orthoglide_cas.path.feasibility._conic import pullback as _pullback
from orthoglide_cas.path.feasibility._conic import real_roots as _real_roots
from orthoglide_cas.path.feasibility._conic import sign_at as _sign
from orthoglide_cas.path.feasibility._verdict import Feasibility

__all__ = ["decide_orthoglide_path"]

#: Widths (as powers of two of the parameter u) to which a zero of ξ is refined before the
#: working mode's det(A) is evaluated on it, and the ball precisions used there.
_REFINE_STEPS = ((60, 128), (200, 320))
#: Bits of the path's common denominator above which arc boxes are tried before root
#: isolation (whose cost grows with the coefficients' size); at most 64 bits (integer and
#: most decimal data), root isolation is fast and runs alone.
_FAST_BITS = 256


# --------------------------------------------------------------------------------------
# Exact real roots on the projective line (the path and root helpers are in ._conic)
# --------------------------------------------------------------------------------------


@lru_cache(maxsize=8)
def _xi_factors() -> tuple[tuple[tuple[tuple[int, ...], int], ...], ...]:
    """The distinct irreducible factors of ξ(x, y, z, l), l symbolic (homogeneous; the sphere
    x² + y² + z² - l² and a degree-14 surface), as term lists."""
    from orthoglide_cas.kinematics.singularity import xi

    res = xi(None, engine="flint")
    names = tuple(str(v) for v in res.variables)
    if names != ("x", "y", "z", "l") or len(res.int_polys) != 1:
        raise RuntimeError(f"unexpected form of ξ: variables {names}")
    ctx = flint.fmpz_mpoly_ctx.get(names, "lex")
    _, factors = ctx.from_dict(res.int_polys[0]).factor()
    return tuple(tuple((tuple(int(e) for e in k), int(c)) for k, c in f.to_dict().items())
                 for f, _ in factors)


@lru_cache(maxsize=1)
def _xi_squarefree() -> tuple[tuple[tuple[int, ...], int], ...]:
    """The square-free part of ξ (the product of its factors), as one term list."""
    ctx = flint.fmpz_mpoly_ctx.get(("x", "y", "z", "l"), "lex")
    sq = ctx.from_dict({(0, 0, 0, 0): 1})
    for terms in _xi_factors():
        sq = sq * ctx.from_dict(dict(terms))
    return tuple((tuple(int(e) for e in k), int(c)) for k, c in sq.to_dict().items())


# --------------------------------------------------------------------------------------
# Ball evaluation of the working mode's det(A) and radicands at a parameter value
# --------------------------------------------------------------------------------------


def _det_a_ball(X: list[arb], l: Fraction, signs, prec: int):
    """det of the leg matrix ``[[a1, y, z], [x, a2, z], [x, y, a3]]``, ``a_i = -s_i √R_i``
    (``None`` if a radicand's ball reaches below 0)."""
    old = flint.ctx.prec
    flint.ctx.prec = prec
    try:
        x, y, z = X
        l2 = arb(fmpq(l.numerator, l.denominator)) ** 2
        rads = [l2 - y * y - z * z, l2 - x * x - z * z, l2 - x * x - y * y]
        if any(not (r > 0) for r in rads):
            return None
        a1, a2, a3 = (-s * r.sqrt() for s, r in zip(signs, rads, strict=True))
        return a1 * a2 * a3 - a1 * y * z - a2 * x * z - a3 * x * y + 2 * x * y * z
    finally:
        flint.ctx.prec = old


def _mode_vanishes(path: _ConicPath, root: _Root, l: Fraction, signs) -> bool:
    """Whether this working mode's det(A) cannot be separated from 0 at the zero ``root``."""
    for bits, prec in _REFINE_STEPS:
        refined = root.refine(bits)
        det = _det_a_ball(_point_balls(path, refined, prec), l, signs, prec)
        if det is not None and not det.contains(0):
            return False
    return True


# --------------------------------------------------------------------------------------
# The decision
# --------------------------------------------------------------------------------------


def _where(path: _ConicPath, root: _Root) -> tuple[float, str]:
    t = path.time_of(root.point)
    return t, f"t = {t:.6g} s"


def _radicand_polys(path: _ConicPath, l: Fraction) -> list[fmpz_poly]:
    n = path.numerators
    lw = path.constant(l)
    return [lw * lw - n[1] * n[1] - n[2] * n[2], lw * lw - n[0] * n[0] - n[2] * n[2],
            lw * lw - n[0] * n[0] - n[1] * n[1]]


_PAIRS = ("y^2 + z^2", "x^2 + z^2", "x^2 + y^2")


def _workspace(path: _ConicPath, l: Fraction) -> Feasibility | None:
    for m, p in enumerate(_radicand_polys(path, l)):
        if p.is_zero():
            return Feasibility("serial", "exact", f"{_PAIRS[m]} = l^2 along the whole path "
                               "(on the workspace boundary: det(B) = 0)", 0.0)
        roots = _real_roots(p, 4)
        odd = [r for r in roots if r.multiplicity % 2]
        if _sign(p, Fraction(0)) < 0 or odd:
            where = odd[0] if odd else _Root(Fraction(0), Fraction(0), 1, None)
            t, text = _where(path, where)
            return Feasibility("workspace", "exact", f"leaves the workspace ({_PAIRS[m]} > l^2) "
                               f"near {text} (exact root counting)", t)
        if roots:
            t, text = _where(path, roots[0])
            return Feasibility("serial", "exact", f"touches the workspace boundary "
                               f"({_PAIRS[m]} = l^2, so det(B) = 0) at {text} (exact root "
                               "counting)", t)
    return None


def _joint_range(path: _ConicPath, l: Fraction, signs, bounds) -> Feasibility | None:
    n = path.numerators
    lw = path.constant(l)
    for m in range(3):
        a, b = [k for k in range(3) if k != m]
        for bound, side in ((bounds[0], -1), (bounds[1], 1)):
            cw = path.constant(bound)
            diff = cw - n[m]  # numerator of bound - X_m
            p = lw * lw - n[a] * n[a] - n[b] * n[b] - diff * diff
            roots = [] if p.is_zero() else _real_roots(p, 4)
            genuine = None if not p.is_zero() else _Root(Fraction(0), Fraction(0), 1, None)
            for root in roots:
                if _genuine_bound(path, root, diff, signs[m]):
                    genuine = root
                    break
            if genuine is None:
                # rho_m - bound has one sign on the whole path: read it at u = 0
                value = _rho_minus(path, m, l, signs[m], bound)
                if value is not None and value * side < 0:
                    continue
                genuine = _Root(Fraction(0), Fraction(0), 1, None)
            t, text = _where(path, genuine)
            which = "lower" if side < 0 else "upper"
            return Feasibility("joint_range", "exact", f"rho{m + 1} reaches or passes the "
                               f"{which} joint limit {float(bound):g} mm near {text} (exact)", t)
    return None


def _genuine_bound(path, root: _Root, diff: fmpz_poly, sign: int) -> bool:
    for bits, prec in _REFINE_STEPS:
        refined = root.refine(bits)
        old = flint.ctx.prec
        flint.ctx.prec = prec
        try:
            if refined.a is None:
                value = arb(_coeff(diff, 2))
            else:
                mid = refined.point
                rad = float((refined.b - refined.a) / 2)
                value = diff(arb(fmpq(mid.numerator, mid.denominator), rad * (1 + 2.0**-40)))
        finally:
            flint.ctx.prec = old
        if (value * sign) < 0:
            return False
        if (value * sign) >= 0 and not value.contains(0):
            return True
    return True


def _rho_minus(path, m: int, l: Fraction, sign: int, bound: Fraction) -> float | None:
    X = [Fraction(_coeff(n, 0), path.scale) for n in path.numerators]
    rad = l * l - sum(X[k] ** 2 for k in range(3) if k != m)
    old = flint.ctx.prec
    flint.ctx.prec = 128
    try:
        value = (arb(fmpq(X[m].numerator, X[m].denominator))
                 + sign * arb(fmpq(rad.numerator, rad.denominator)).sqrt()
                 - arb(fmpq(bound.numerator, bound.denominator)))
    finally:
        flint.ctx.prec = old
    if value.contains(0):
        return None
    return 1.0 if value > 0 else -1.0


def _det_a(path: _ConicPath, l: Fraction, signs) -> Feasibility | None:
    lw = path.constant(l)
    # factor by factor: fewer terms to pull back, smaller polynomials to isolate roots of
    # (distinct irreducible factors have no common zero on the path unless it lies on both)
    roots = []
    for terms in _xi_factors():
        q = _pullback(terms, (*path.numerators, lw))
        if q.is_zero():
            return Feasibility("singular", "exact", "the path lies on the singular surface "
                               "xi(X) = 0, where det(A) vanishes in some working mode (not "
                               "decided further)", 0.0)
        roots += _real_roots(q, 2 * sum(next(iter(terms))[0]))
    for root in roots:
        if _mode_vanishes(path, root, l, signs):
            t, text = _where(path, root)
            return Feasibility("singular", "exact", f"meets a parallel singularity (det(A) = 0) "
                               f"near {text} (exact: a real zero of xi(X(t)) where this "
                               "working mode's det(A) encloses 0)", t)
    return None


def _path_box(traj) -> list[arb]:
    """Balls holding every point of the path: the circle's square, the segment's hull."""
    if isinstance(traj, Circle):
        i, j = traj.axes
        out = [arb(float(c)) for c in traj.center]
        for n in (i, j):
            out[n] = out[n] + arb(0, float(traj.radius))
        return out
    return [arb(float(a)).union(arb(float(b))) for a, b in zip(traj.start, traj.end, strict=True)]


def _arc_box(traj, lo: Fraction, hi: Fraction) -> list[arb]:
    """Balls holding the points of the path for the time-law fraction s in [lo, hi]."""
    mid, rad = (lo + hi) / 2, (hi - lo) / 2
    frac = arb(fmpq(mid.numerator, mid.denominator), fmpq(rad.numerator, rad.denominator))
    if isinstance(traj, Circle):
        i, j = traj.axes
        theta = 2 * arb.pi() * frac
        box = [arb(float(c)) for c in traj.center]
        box[i] = box[i] + float(traj.radius) * theta.sin()
        box[j] = box[j] + float(traj.radius) * theta.cos()
        return box
    return [arb(float(a)) + frac * (arb(float(b)) - arb(float(a)))
            for a, b in zip(traj.start, traj.end, strict=True)]


def _interval_decision(traj, l: Fraction, signs, budget: int = 4096) -> Feasibility | None:
    """Adaptive subdivision in ball arithmetic, for data whose exact polynomials would have
    coefficients of many bits.  Each arc is proved regular when every radicand is > 0 and
    this working mode's own det(A) excludes 0 on its box; a radicand certified < 0 at a point
    decides ``workspace``; a run of arcs with every radicand > 0 between two proved arcs of
    opposite det(A) signs decides ``singular`` (det(A) is continuous there) when every arc is
    inside the workspace (the order of the checks of :func:`decide_path`).  Returns None
    when arcs remain undecided within ``budget`` boxes (tangencies): exact root counting
    then decides."""
    closed = _closed_path(traj)
    arcs: list[tuple[Fraction, Fraction, str, int]] = []
    stack = [(Fraction(k, 16), Fraction(k + 1, 16)) for k in range(15, -1, -1)]
    used = 0
    while stack:
        lo, hi = stack.pop()
        used += 1
        box = _arc_box(traj, lo, hi)
        det = _det_a_ball(box, l, signs, 106)
        if det is not None and not det.contains(0):
            arcs.append((lo, hi, "proved", 1 if det > 0 else -1))
            continue
        point = _arc_box(traj, (lo + hi) / 2, (lo + hi) / 2)
        if _radicand_balls(point, l) and min(_radicand_balls(point, l)) < 0:
            t = float(traj.duration) * _inverse_quintic(float((lo + hi) / 2))
            return Feasibility("workspace", "certified", "leaves the workspace (a radicand "
                               f"l^2 - X_j^2 - X_k^2 < 0) near t = {t:.6g} s (ball arithmetic)",
                               t)
        if used + len(stack) + 2 > budget:
            arcs.append((lo, hi, "open" if det is not None else "unknown", 0))
            continue
        mid = (lo + hi) / 2
        stack += [(mid, hi), (lo, mid)]
    if all(a[2] == "proved" for a in arcs):
        return Feasibility("ok", "certified", "inside the workspace with det(A) != 0 and "
                           "det(B) != 0 for all t (ball arithmetic on boxes holding the path)")
    if any(a[2] == "unknown" for a in arcs):
        return None  # the workspace check comes first, and it is not settled here
    arcs.sort()
    n = len(arcs)
    for k in range(n):
        if arcs[k][2] != "proved":
            continue
        # the next proved arc after a run of arcs with radicands > 0
        m = k + 1
        while (m < n or closed) and m - k < n and arcs[m % n][2] == "open":
            m += 1
        end = arcs[m % n] if (m < n or closed) else None
        if m > k + 1 and end is not None and end[2] == "proved" and end[3] != arcs[k][3]:
            s_mid = float(arcs[(k + 1) % n][0])
            t = float(traj.duration) * _inverse_quintic(s_mid)
            return Feasibility("singular", "certified", "meets a parallel singularity "
                               f"(det(A) = 0) near t = {t:.6g} s (ball arithmetic: det(A) of "
                               "both signs with the workspace in between)", t)
    return None


def _closed_path(traj) -> bool:
    return isinstance(traj, Circle)


def _radicand_balls(X: list[arb], l: Fraction) -> list[arb]:
    x, y, z = X
    l2 = arb(fmpq(l.numerator, l.denominator)) ** 2
    return [l2 - y * y - z * z, l2 - x * x - z * z, l2 - x * x - y * y]


def _box_proof(traj, l: Fraction) -> bool:
    """A quick sufficient proof, before any root isolation: on a box holding the whole path,
    every radicand is > 0 and the square-free ξ excludes 0 (ball arithmetic).  Decides small
    paths at once (a circle of radius 1e-300 has coefficients of thousands of bits in u,
    where root isolation takes minutes) and never proves a false claim."""
    return _box_regular(_path_box(traj), l)


def _box_regular(box: list[arb], l: Fraction) -> bool:
    old = flint.ctx.prec
    flint.ctx.prec = 106
    try:
        sq = [abs(v) * abs(v) for v in box]  # |v|² is a non-negative ball
        lb = arb(fmpq(l.numerator, l.denominator))
        l2 = lb * lb
        if not all((l2 - sq[a] - sq[b]) > 0 for a, b in ((1, 2), (0, 2), (0, 1))):
            return False
        powers = [[arb(1)] for _ in range(4)]
        values = [*box, lb]
        total = arb(0)
        for exps, coef in _xi_squarefree():
            term = arb(coef)
            for n, e in enumerate(exps):
                while len(powers[n]) <= e:
                    k = len(powers[n])
                    half = powers[n][k // 2]
                    powers[n].append(abs(half) * abs(half) if k % 2 == 0
                                     else powers[n][k - 1] * values[n])
                term = term * powers[n][e]
            total += term
        return bool(total.is_finite() and not total.contains(0))
    finally:
        flint.ctx.prec = old


def decide_orthoglide_path(traj, mode="+++", robot: Orthoglide = PROTOTYPE) -> Feasibility | None:
    """Decide exactly whether a circle or segment stays feasible for all t in [0, T].

    Parameters
    ----------
    traj : Circle or Segment
        Other path objects return ``None`` (no exact decision available).
    mode : working mode (sign string or tuple)
    robot : Orthoglide

    Returns
    -------
    Feasibility or None
        The first failing check in the order workspace, serial (det(B) = 0), joint range,
        parallel singularity (det(A) = 0); ``status == "ok"`` when all hold on the whole path.

    Examples
    --------
    >>> from orthoglide_cas.path.trajectory import Circle, Segment
    >>> decide_orthoglide_path(Circle((280, 0, 100))).status
    'workspace'
    >>> decide_orthoglide_path(Circle((100, 100, 100), radius=100)).detail[:35]
    'meets a parallel singularity (det(A'
    >>> decide_orthoglide_path(Segment((0, 0, 0), (30, 0, 0))).ok
    True
    """
    from orthoglide_cas.kinematics import parse_mode

    signs = parse_mode(mode)
    if not isinstance(robot, Orthoglide):
        raise InputError(f"robot must be an Orthoglide, got {robot!r}")
    l = binary_fraction(robot.l)
    extra = [l]
    bounds = None
    if robot.joint_range is not None:
        bounds = tuple(binary_fraction(v) for v in robot.joint_range)
        extra += list(bounds)
    path = _conic_path(traj, tuple(extra))
    if path is None:
        return None
    # ball arithmetic first: one box, or (when root isolation would be slow on coefficients
    # of many bits) boxes around arcs; then exact root counting decides what remains
    bits = path.scale.bit_length()
    if bounds is None and bits > 64 and _box_proof(traj, l):
        return Feasibility("ok", "certified", "inside the workspace with det(A) != 0 and "
                           "det(B) != 0 for all t (ball arithmetic on a box holding the path)")
    if bounds is None and bits > _FAST_BITS:
        verdict = _interval_decision(traj, l, signs)
        if verdict is not None:
            return verdict
    if path.bits - bits > 64:
        return None  # coordinates beyond ~1e19 mm: root isolation on them takes minutes
    for verdict in (_workspace(path, l),
                    _joint_range(path, l, signs, bounds) if bounds else None,
                    _det_a(path, l, signs)):
        if verdict is not None:
            return verdict
    return Feasibility("ok", "exact", "inside the workspace with det(A) != 0 and det(B) != 0 "
                       "for all t (exact root counting)")
