"""The branch of one mechanism followed along a path: the path on balls, its exact events, and
the Krawczyk tube.

Private part of :mod:`._mechanism` (see its module doc): :class:`_PathMap` (``X(s)`` on balls,
``s`` the time-law fraction), the real roots of the singularity projections on the path
(:func:`_events`), and :class:`_Tube`, an IKP branch continued with certified Krawczyk boxes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction

import flint
import numpy as np
from flint import arb, fmpq, fmpz_poly

from orthoglide_cas.algebra.branch_boxes import (
    BranchSystem,
    arc_box,
    contract,
    inside,
    mids,
    newton,
    point_box,
)
from orthoglide_cas.path.feasibility._conic import (
    ConicPath,
    Root,
    arb_fraction,
    exact_data,
    pullback,
    real_roots,
)

#: Widest tube arc (fraction of the path) and the narrowest before the tube gives up.
_MAX_STEP = Fraction(1, 32)
_MIN_STEP = Fraction(1, 2**34)
#: Krawczyk tests one tube may spend towards one target.
_EXTEND_BUDGET = 1000

# --------------------------------------------------------------------------------------
# The path: exact roots in u, balls in s (the time-law fraction)
# --------------------------------------------------------------------------------------


class _PathMap:
    """X(s) on balls, s in [0, 1] the time-law fraction (θ = 2π s on a circle)."""

    def __init__(self, traj, path: ConicPath, exact=None) -> None:
        self.path = path
        self.circle = path.kind == "circle"
        data = exact_data(traj, exact)
        if self.circle:
            self.center, self.radius = data["center"], data["radius"]
            self.axes = traj.axes
        else:
            self.start, self.end = data["start"], data["end"]

    def ball(self, s: arb) -> list[arb]:
        if self.circle:
            i, j = self.axes
            sin, cos = (2 * s).sin_cos_pi()
            out = [arb(_q(c)) for c in self.center]
            r = arb(_q(self.radius))
            out[i] = out[i] + r * sin
            out[j] = out[j] + r * cos
            return out
        return [arb(_q(a)) + s * (arb(_q(b)) - arb(_q(a)))
                for a, b in zip(self.start, self.end, strict=True)]

    def box(self, lo: Fraction, hi: Fraction) -> list[arb]:
        return self.ball(_interval(lo, hi))

    def s_ball(self, root: Root) -> arb:
        """The time-law fractions of the root's u-interval (a ball)."""
        if root.a is None:
            return arb(fmpq(1, 2)) if self.circle else arb(1)
        mid, rad = (root.a + root.b) / 2, (root.b - root.a) / 2
        u = arb(_q(mid), float(rad) * (1 + 2.0**-40)) if rad else arb(_q(mid))
        if self.circle:
            s = u.atan() / arb.pi()
            return s + 1 if root.b <= 0 and root.a < 0 else s
        return u * u / (1 + u * u)

    def u_at(self, s: float) -> Fraction:
        """A rational u whose point is near the time-law fraction s."""
        if self.circle:
            return Fraction(math.tan(math.pi * s))
        s = min(max(s, 0.0), 1.0 - 1e-15)
        return Fraction(math.sqrt(s / (1.0 - s)))


def _q(v: Fraction) -> fmpq:
    return fmpq(v.numerator, v.denominator)


def _interval(lo: Fraction, hi: Fraction) -> arb:
    return arb(_q(lo)).union(arb(_q(hi)))


def _exact_ball(values) -> list[arb]:
    return [arb(_q(v)) for v in values]


@dataclass(frozen=True)
class _Event:
    kind: str  # "serial" or "pose"
    root: Root
    s: arb

    @property
    def lower(self) -> Fraction:
        return arb_fraction(self.s)[0]

    @property
    def upper(self) -> Fraction:
        return arb_fraction(self.s)[1]


def _pulled_back(path: ConicPath, poly: tuple[list, int]) -> tuple[fmpz_poly, int]:
    """``W^d G(N / W)`` and its homogeneous degree ``2d``."""
    terms, d = poly
    hom = [((*e, d - sum(e)), c) for e, c in terms]
    return pullback(hom, (*path.numerators, path.constant(Fraction(1)))), 2 * d


def _events(kind: str, groups, path: ConicPath, pm: _PathMap) -> list[_Event] | None:
    """The real roots of each group on the path (None: a group vanishes on all of it)."""
    out: list[_Event] = []
    for group in groups:
        pulled = [_pulled_back(path, p) for p in group]
        if all(p.is_zero() for p, _ in pulled):
            return None
        nonzero = [(p, d) for p, d in pulled if not p.is_zero()]
        if len(nonzero) == 1:
            roots = real_roots(*nonzero[0])
        else:
            g = nonzero[0][0]
            for p, _ in nonzero[1:]:
                g = g.gcd(p)
            roots = real_roots(g, g.degree())
            if all(p.degree() < d for p, d in nonzero):
                roots.append(Root(None, None, 1, None))
        for root in roots:
            root = root.refine(60)
            if path.kind == "segment" and root.b is not None and root.b < 0:
                continue  # u and -u are the same point of a segment
            event = _Event(kind, root, pm.s_ball(root))
            out.append(event)
            if path.kind == "circle" and root.a == 0 and root.b == 0:
                out.append(_Event(kind, root, arb(1)))  # the start is also the end
    out.sort(key=lambda e: float(e.s.mid()))
    return out


# --------------------------------------------------------------------------------------
# Krawczyk: a point box, an arc box, contraction onto a root
# --------------------------------------------------------------------------------------


def _overlap(a: list[arb], b: list[arb]) -> bool:
    return all(x.overlaps(y) for x, y in zip(a, b, strict=True))


def _arc_box(bs: BranchSystem, pm: _PathMap, lo: Fraction, hi: Fraction, ya):
    """``(Y, y_hi)``: a box holding exactly one solution for every X of the arc, or None."""
    mid = (lo + hi) / 2
    return arc_box(bs, pm.box(lo, hi), pm.box(mid, mid), pm.box(hi, hi), ya)


def _contract(bs: BranchSystem, Y: list[arb], X: list[arb], prec: int) -> list[arb] | None:
    """Krawczyk iteration ``Y ← K(Y) ∩ Y`` with the pose in the balls ``X``, at ``prec``
    bits: every solution in ``Y`` for an X in the balls stays inside; None when there is
    none."""
    old = flint.ctx.prec
    flint.ctx.prec = prec
    try:
        return contract(bs, Y, X, rounds=60, ratio=0.5)
    finally:
        flint.ctx.prec = old


class _Tube:
    """One IKP branch continued along the path with Krawczyk boxes (see the module doc)."""

    def __init__(self, bs: BranchSystem, pm: _PathMap, s: Fraction, y, Z: list[arb],
                 budget: list[int]) -> None:
        self.bs, self.pm = bs, pm
        self.arcs: list[tuple[Fraction, Fraction, list[arb]]] = [(s, s, Z)]
        self.s, self.y, self.Z = s, np.array(y, dtype=float), Z
        self.step = _MAX_STEP / 4
        self.budget = budget  # shared by the tubes of one decision

    @classmethod
    def through(cls, bs, pm, s_ball: arb, y, S: list[arb], budget: list[int]) -> _Tube | None:
        """The tube of the solution in the box ``S`` at the point of fraction ``s_ball``."""
        lo_s, hi_s = arb_fraction(s_ball)
        h = _MAX_STEP / 8
        while h >= _MIN_STEP:
            lo, hi = lo_s - h / 2, hi_s + h / 2
            ya = newton(bs, y, mids(pm.box(lo, lo)))
            arc = None if ya is None else _arc_box(bs, pm, lo, hi, ya)
            if arc is not None and inside(S, arc[0]):
                Y, yb = arc
                Zb = point_box(bs, pm.box(hi, hi), yb)
                if Zb is not None and inside(Zb, Y):
                    tube = cls(bs, pm, lo, ya, Y, budget)
                    tube.arcs = [(lo, hi, Y)]
                    tube.s, tube.y, tube.Z = hi, yb, Zb
                    return tube
            h /= 4
        return None

    def extend(self, target: Fraction, tests: int = _EXTEND_BUDGET) -> bool:
        """Certify arcs until the tube reaches ``target`` (at most ``tests`` Krawczyk tests);
        False where it cannot."""
        while self.s < target:
            if tests <= 0 or self.budget[0] <= 0 or self.step < _MIN_STEP:
                return False
            tests -= 1
            self.budget[0] -= 1
            hi = min(self.s + self.step, target)
            arc = _arc_box(self.bs, self.pm, self.s, hi, self.y)
            ok = arc is not None and inside(self.Z, arc[0])
            Zb = None
            if ok:
                Zb = point_box(self.bs, self.pm.box(hi, hi), arc[1])
                ok = Zb is not None and inside(Zb, arc[0])
            if not ok:
                self.step /= 2
                continue
            self.arcs.append((self.s, hi, arc[0]))
            self.s, self.y, self.Z = hi, arc[1], Zb
            self.step = min(self.step * 2, _MAX_STEP)
        return True

    def enclose(self, s_ball: arb, X: list[arb], prec: int) -> list[list[arb]] | None:
        """Boxes holding the branch at the pose balls ``X`` (on the arcs that may hold the
        fractions ``s_ball``); None when no arc does."""
        out = []
        for lo, hi, Y in self.arcs:
            if s_ball.overlaps(_interval(lo, hi)):
                Z = _contract(self.bs, Y, X, prec)
                if Z is not None:
                    out.append(Z)
        return out or None
