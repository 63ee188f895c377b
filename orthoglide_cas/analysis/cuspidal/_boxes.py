"""Ball arithmetic along a lifted joint-space loop (private part of
:mod:`orthoglide_cas.analysis.cuspidal`).

:class:`_BallSystem` (the mechanism's F, its Jacobians and det A_square on balls, float
evaluators and Newton; cached per mechanism), a Krawczyk box per segment with the joints as
balls (bisected where the test fails), and :func:`_chain`, the chain of such boxes with
det A_square on each: the second, independent certificate of a lifted loop."""

from __future__ import annotations

import weakref
from dataclasses import dataclass, field

import flint
import numpy as np
import sympy as sp
from flint import arb, arb_mat

from orthoglide_cas.algebra.balls import hull, lower, upper
from orthoglide_cas.algebra.branch_boxes import Polys
from orthoglide_cas.algebra.krawczyk import krawczyk, preconditioner
from orthoglide_cas.algebra.newton import newton
from orthoglide_cas.base.exceptions import OrthoglideError
from orthoglide_cas.kinematics import solvers
from orthoglide_cas.mechanism import Mechanism


class _BallSystem:
    """F (constraints and relations), ∂/∂X, ∂/∂ρ and det A_square of a mechanism on balls,
    over ℚ with the algebraic parameters as balls (cached per mechanism); float evaluators
    and Newton for the screening."""

    def __init__(self, mech: Mechanism) -> None:
        self.mech = mech
        self.alg = list(mech.algebraic_params.items())
        gens = (*mech.pose, *mech.joints, *(s for s, _a in self.alg))
        exprs = [mech.over_q(e) for e in (*mech.constraints, *mech.relations)]
        M = sp.Matrix(exprs)
        self.n, self.m = len(mech.pose), len(mech.joints)
        self.f = Polys(exprs, gens)
        self.j = Polys(list(M.jacobian(mech.pose).applyfunc(sp.expand)), gens)
        self.g = Polys(list(M.jacobian(mech.joints).applyfunc(sp.expand)), gens)
        det = mech.over_q(mech.det_A_symbolic)
        self.det = Polys([det], gens)
        self.det_grad = Polys([sp.diff(det, v) for v in (*mech.pose, *mech.joints)], gens)
        num = (*mech.pose, *mech.joints)
        F = sp.Matrix(list(mech.F) + list(mech.R))
        self._f_num = sp.lambdify(num, list(F), modules="numpy", dummify=True)
        self._j_num = sp.lambdify(num, mech.A_square.tolist(), modules="numpy", dummify=True)
        self._g_num = sp.lambdify(num, F.jacobian(mech.joints).tolist(), modules="numpy",
                                  dummify=True)
        self._balls: dict[int, list] = {}

    def residual(self, y, g) -> np.ndarray:
        return np.array(self._f_num(*y, *g), dtype=float)

    def jac(self, y, g) -> np.ndarray:
        return np.array(self._j_num(*y, *g), dtype=float)

    def jac_given(self, y, g) -> np.ndarray:
        return np.array(self._g_num(*y, *g), dtype=float)

    def newton(self, y, g, steps: int = 12):
        """Newton in floats on F = 0 (and the relations) for the pose; None unless it
        converges to a relative step of 1e-12."""
        y = np.array(y, dtype=float)
        scale = max(1.0, float(np.max(np.abs(y))), float(np.max(np.abs(g))))

        def solve(v):
            return np.linalg.solve(self.jac(v, g), self.residual(v, g))

        y, converged = newton(solve, y, steps=steps, tol=1e-12, scale=scale)
        return y if converged else None

    def params(self) -> list:
        """Balls of the algebraic parameters at the current precision (isolated once)."""
        prec = flint.ctx.prec
        if prec not in self._balls:
            self._balls[prec] = [a.ball(prec) for _s, a in self.alg]
        return self._balls[prec]

    def F(self, Y, G) -> list:
        return self.f([*Y, *G, *self.params()])

    def J(self, Y, G) -> arb_mat:
        v = self.j([*Y, *G, *self.params()])
        return arb_mat([v[i * self.n:(i + 1) * self.n] for i in range(self.n)])

    def dF_drho(self, Y, G) -> list:
        v = self.g([*Y, *G, *self.params()])
        return [v[i * self.m:(i + 1) * self.m] for i in range(self.n)]

    def det_a(self, Y, G, splits: int = 4) -> arb:
        """det A_square on the box: direct evaluation, then the mean-value form about the
        centre, then (while the ball still contains 0) bisection of the widest coordinate,
        ``splits`` levels deep; the union of the pieces."""
        p = self.params()
        direct = self.det([*Y, *G, *p])[0]
        if not direct.contains(0):
            return direct
        Z = [*Y, *G]
        mid = [arb(b.mid()) for b in Z]
        value = self.det([*mid, *p])[0]
        for grad, b, m in zip(self.det_grad([*Z, *p]), Z, mid, strict=True):
            value = value + grad * (b - m)
        if not value.contains(0) or splits <= 0:
            return value
        i = max(range(len(Y)), key=lambda k: float(Y[k].rad()))
        lo, hi, m = Y[i].lower(), Y[i].upper(), Y[i].mid()
        halves = [arb(lo).union(arb(m)), arb(m).union(arb(hi))]
        parts = [self.det_a([*Y[:i], h, *Y[i + 1:]], G, splits - 1) for h in halves]
        return parts[0].union(parts[1])


_BALL_SYSTEMS: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def _ball_system(mech: Mechanism) -> _BallSystem:
    if mech not in _BALL_SYSTEMS:
        _BALL_SYSTEMS[mech] = _BallSystem(mech)
    return _BALL_SYSTEMS[mech]


def _segment_box(bs: _BallSystem, ga, gb, ya, yb):
    """A box holding, for every joint vector of the segment's bounding box, exactly one pose
    (a Krawczyk test with the joints as balls, in the mean-value form about the midpoint);
    ``(box balls, joint balls)`` or None."""
    mech = bs.mech
    G = [hull(min(a, b), max(a, b)) for a, b in zip(ga, gb, strict=True)]
    gm = (ga + gb) / 2
    y0 = (ya + yb) / 2
    C = preconditioner(mech.jacobian_a_square(y0, gm))
    if C is None:
        return None
    Y0 = [arb(float(v)) for v in y0]
    Gm = [arb(float(v)) for v in gm]
    fm = bs.F(Y0, Gm)
    dg = bs.dF_drho(Y0, G)
    f0 = [fm[i] + sum((dg[i][j] * (G[j] - Gm[j]) for j in range(len(G))), arb(0))
          for i in range(len(fm))]
    spread = np.abs(C @ bs.jac_given(y0, gm)) @ (np.abs(gb - ga) / 2)
    scale = max(1.0, float(np.max(np.abs(y0))), float(np.max(np.abs(gm))))
    r = 2.0 * np.maximum(spread, np.abs(yb - ya) / 2) + 1e-10 * scale
    test = krawczyk(lambda Y: bs.F(Y, G), lambda Y: bs.J(Y, G), y0, r, C, f0=f0,
                    exclude=False)
    return (test.box, G) if test.status == "proved" else None


def _inside(inner_lo, inner_hi, box) -> bool:
    """The float box ``[inner_lo, inner_hi]`` lies in the balls ``box``."""
    return all(b.contains(hull(float(lo), float(hi)))
               for b, lo, hi in zip(box, inner_lo, inner_hi, strict=True))


def _disjoint(a: solvers.Solution, b: solvers.Solution) -> bool:
    return bool(np.any((a.upper < b.lower) | (b.upper < a.lower)))


def _sign(b: arb) -> int:
    return 1 if b > 0 else -1 if b < 0 else 0


def _enclose(mech: Mechanism, bs: _BallSystem, ga, gb, ya, yb, depth: int):
    """``(boxes, interior point certificates)`` for one segment, bisected up to ``depth``
    times where the test fails (interior poses by Newton, each certified and inside both
    halves' boxes); None when not proved."""
    got = _segment_box(bs, ga, gb, ya, yb)
    if got is not None:
        return [got], []
    if depth <= 0:
        return None
    gm = (ga + gb) / 2
    try:
        ym = solvers.dkp_near(mech, gm, (ya + yb) / 2)
    except OrthoglideError:
        return None
    zm = solvers.certify_solution(mech, "dkp", gm, ym)
    if not zm.proved:
        return None
    left = _enclose(mech, bs, ga, gm, ya, ym, depth - 1)
    right = None if left is None else _enclose(mech, bs, gm, gb, ym, yb, depth - 1)
    if right is None or not (_inside(zm.lower, zm.upper, left[0][-1][0])
                             and _inside(zm.lower, zm.upper, right[0][0][0])):
        return None
    return left[0] + right[0], left[1] + [zm] + right[1]


@dataclass
class _Chain:
    ok: bool
    detail: str
    segment: list = field(default_factory=list)   # the track segment of each box
    lower: list = field(default_factory=list)
    upper: list = field(default_factory=list)
    det: list = field(default_factory=list)       # (lower, upper) of det A on each box
    points: list = field(default_factory=list)    # Solution at every sample


def _chain(mech: Mechanism, path: np.ndarray, poses: np.ndarray, depth: int) -> _Chain:
    """The second certificate of a lifted loop: a box per segment (joints ranging over the
    segment's bounding box, exactly one pose each), a point box at every sample inside both
    neighbouring boxes, and det A_square on every box in ball arithmetic."""
    bs = _ball_system(mech)
    n = path.shape[1] - 1
    out = _Chain(True, "")
    for k in range(n + 1):
        z = solvers.certify_solution(mech, "dkp", path[:, k], poses[:, k])
        out.points.append(z)
        if not z.proved:
            out.ok, out.detail = False, f"no point certificate at sample {k}"
            return out
    for k in range(n):
        got = _enclose(mech, bs, path[:, k], path[:, k + 1], poses[:, k], poses[:, k + 1],
                       depth)
        if got is None:
            out.ok, out.detail = False, f"segment {k} not enclosed (after {depth} bisections)"
            return out
        boxes, _mid = got
        za, zb = out.points[k], out.points[k + 1]
        if not (_inside(za.lower, za.upper, boxes[0][0])
                and _inside(zb.lower, zb.upper, boxes[-1][0])):
            out.ok, out.detail = False, f"segment {k}: a sample's box is not inside it"
            return out
        for Y, G in boxes:
            d = bs.det_a(Y, G)
            out.segment.append(k)
            out.lower.append([lower(b) for b in Y])
            out.upper.append([upper(b) for b in Y])
            out.det.append((lower(d), upper(d)))
    return out
