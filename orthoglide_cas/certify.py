"""Certified evaluation with ball arithmetic: proofs about what the numeric stages computed.

Everything here is computed with python-flint's ``arb`` balls (rigorous error bounds on every
operation) and ``arb_series`` (truncated Taylor series with ball coefficients), so a
``proved`` status is a proof, up to the correctness of the libraries, about the *exact*
mathematical objects: the float inputs are taken as exact binary numbers, ``l``, the circle
data and the paper's constants ``k1, k2, k3`` as exact rationals.

Four kinds of certificate:

* **Point certificates** (:func:`certify_ikp`, :func:`certify_dkp`): a Krawczyk box around
  each numeric IKP or DKP solution, proven to contain exactly one solution of ``F(ρ, X) = 0``
  of the requested working / assembly mode, with the float solution inside it.
* **Projection certificates** (:func:`projection_certificates`): along a circle, the
  Gröbner-derived joint-space equations Υ(ρ, c, s) enclose 0 on the certified IKP boxes (the
  paper's two projection methods agree), ε(ρ) and ξ(X) exclude 0 there (regular), and
  (:func:`locate_parallel_singularity`) they enclose 0 on a certified singular configuration.
* **Whole-trajectory certificates** (:func:`certify_path`): for *all* t in [0, T], the path
  stays in the workspace of the working mode, det(A) ≠ 0 and det(B) ≠ 0.  Proofs by
  subdivision of [0, T] with degree-6 Taylor forms in t (``arb_series`` evaluated at the
  midpoint, Lagrange remainder from the series evaluated on the whole subinterval);
  disproofs by a certified point value or by a certified sign change (intermediate values).
* **Certified extrema** (:func:`certify_extrema`): lower and upper bounds on
  ``max_t |ΔX_i(t)|`` (Eq. 15, the paper's ×10³ convention) to a relative width, by branch and
  bound over t, and an enclosure of each time average (rigorous quadrature of the Taylor
  forms).

:func:`certify_trajectory` runs them all and returns a :class:`TrajectoryCertificate`.

Examples
--------
>>> from orthoglide_cas.trajectory import paper_trajectory
>>> cert = certify_path(paper_trajectory("T3"))
>>> [c.status for c in cert]
['proved', 'proved', 'proved']
"""

from __future__ import annotations

import heapq
import math
import time
from dataclasses import dataclass, field
from fractions import Fraction
from functools import lru_cache

import numpy as np
from flint import arb, arb_series

from . import kinematics as kin
from ._arb import (
    bounds,
    coef,
    eval_terms,
    hull,
    lower,
    series_cap,
    sympy_terms,
    to_arb,
    upper,
)
from .errors import PAPER_SCALE, ErrorModel
from .exceptions import InputError, OrthoglideError
from .limits import MAX_CERTIFY_SAMPLES, check_samples
from .model import ORTHOGLIDE, RHO_SYMBOLS, Orthoglide, check_robot
from .numbers import bounded_int, exact_fraction, finite_float
from .paper import K as PAPER_K
from .trajectory import _PLANES, Circle, Segment, paper_trajectory

__all__ = [
    "DEFAULT_WIDTH",
    "Claim",
    "TrajectoryCertificate",
    "PointCertificates",
    "certify_ikp",
    "certify_dkp",
    "enclose_at",
    "certify_path",
    "circle_workspace_exact",
    "certify_extrema",
    "projection_certificates",
    "locate_parallel_singularity",
    "certify_trajectory",
    "upsilon_polynomials",
    "epsilon_polynomial",
    "xi_polynomial",
]

#: Default relative width of the certified extrema and means.
DEFAULT_WIDTH = 1e-6
#: Series length in t: rho to order 8, so rho'' and Eq. 15 to order 6 (degree-6 Taylor forms).
_SERIES_LENGTH = 9
_DEGREE = 6
#: Uniform subintervals of [0, T] to start every subdivision from.
_ROOTS = 32
#: Depth to which a piece on which a quantity is undefined (or not resolved) is split.
_UNDEFINED_DEPTH = 14
_AXES = "xyz"
STATUSES = ("proved", "disproved", "undecided")


# --------------------------------------------------------------------------------------
# Claims and results
# --------------------------------------------------------------------------------------


@dataclass
class Claim:
    """One statement and its status (``proved``, ``disproved`` or ``undecided``).

    ``detail`` says why, naming the interval or t-range responsible; ``data`` holds
    JSON-able numbers (bounds, t-ranges).

    Examples
    --------
    >>> c = Claim("workspace", "the path stays inside the workspace", "proved", "margin 1")
    >>> c.as_dict()["status"]
    'proved'
    """

    claim: str
    statement: str
    status: str
    detail: str = ""
    data: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        if self.status not in STATUSES:
            raise ValueError(f"status must be one of {STATUSES}, got {self.status!r}")

    @property
    def proved(self) -> bool:
        return self.status == "proved"

    def as_dict(self) -> dict:
        return {"claim": self.claim, "status": self.status, "statement": self.statement,
                "detail": self.detail, **self.data}

    def line(self) -> str:
        """One line of text for the CLI.

        Examples
        --------
        >>> Claim("x", "a statement", "undecided", "why").line()
        '[undecided] x: a statement -- why'
        """
        return f"[{self.status}] {self.claim}: {self.statement}" + (
            f" -- {self.detail}" if self.detail else "")


@dataclass
class TrajectoryCertificate:
    """All claims about one trajectory.

    Examples
    --------
    >>> cert = TrajectoryCertificate("demo", 1e-6, [Claim("a", "s", "proved")], 0.1)
    >>> cert.all_proved, cert.exit_status
    (True, 0)
    """

    label: str
    width: float
    claims: list[Claim]
    elapsed_s: float = 0.0
    inputs: dict = field(default_factory=dict)

    @property
    def all_proved(self) -> bool:
        return all(c.proved for c in self.claims)

    @property
    def exit_status(self) -> int:
        return 0 if self.all_proved else 1

    def claim(self, name: str) -> Claim:
        for c in self.claims:
            if c.claim == name:
                return c
        raise KeyError(name)

    def as_dict(self) -> dict:
        return {"trajectory": self.label, "width": self.width, "inputs": self.inputs,
                "all_proved": self.all_proved, "elapsed_s": round(self.elapsed_s, 4),
                "claims": [c.as_dict() for c in self.claims]}


# --------------------------------------------------------------------------------------
# The trajectory as ball / series functions of t
# --------------------------------------------------------------------------------------

def _model_k(model) -> tuple:
    """k1, k2, k3 of an ErrorModel or of three numbers: floats are kept as their exact binary
    values (as the numeric stages use them), other numbers exactly (ints, Fractions, sympy
    Rationals, strings parsed as decimals or p/q, never evaluated)."""
    if model is None:
        return PAPER_K
    if isinstance(model, ErrorModel):
        return model.k
    if isinstance(model, str | bytes) or not hasattr(model, "__iter__"):
        raise InputError(f"the error model must be an ErrorModel or three constants k1, k2, k3, "
                         f"got {model!r:.60}")
    values = tuple(model)
    if len(values) != 3:
        raise InputError(f"the error model needs three constants k1, k2, k3, got {model!r:.60}")
    return tuple(_exact_number(v, f"k{i + 1}") for i, v in enumerate(values))


#: Largest magnitude of an error constant or a scale (their products stay finite floats).
_MAX_CONSTANT = 1e100


def _exact_number(value, name: str, positive: bool = False):
    """A float as itself (its binary value is exact), anything else as an exact Fraction."""
    if isinstance(value, float | np.floating):
        number = finite_float(value, name, positive=positive)
        if abs(number) > _MAX_CONSTANT:
            raise InputError(f"{name} must be at most {_MAX_CONSTANT:g} in magnitude, got "
                             f"{value!r}")
        return number
    return exact_fraction(value, name, positive=positive, minimum=-_MAX_CONSTANT,
                          maximum=_MAX_CONSTANT)


class _Path:
    """X(t), ρ(t), det A, det B and Eq. 15 along a trajectory, on balls and series in t."""

    def __init__(self, traj, mode="+++", robot: Orthoglide = ORTHOGLIDE, model=None,
                 scale: float = PAPER_SCALE) -> None:
        if not isinstance(traj, Circle | Segment):
            raise InputError(f"cannot certify a {type(traj).__name__}: only Circle and Segment")
        self.traj = traj
        self.robot = check_robot(robot)
        self.label = getattr(traj, "label", "trajectory")
        self.mode = kin.parse_mode(mode)
        self.duration = float(traj.duration)
        self.inv_duration = 1 / to_arb(self.duration)
        length = to_arb(robot.l)
        self.l2 = length * length
        self.k = [to_arb(v) for v in _model_k(model)]
        self.scale = to_arb(_exact_number(scale, "scale", positive=True))
        if isinstance(traj, Circle):
            self.kind = "circle"
            self.plane = _PLANES[traj.plane]
            self.center = [to_arb(c) for c in traj.center]
            self.radius = to_arb(traj.radius)
        elif isinstance(traj, Segment):
            self.kind = "segment"
            self.start = [to_arb(c) for c in traj.start]
            self.delta = [to_arb(e) - to_arb(s) for s, e in zip(traj.start, traj.end,
                                                                strict=True)]
        else:
            raise InputError(f"cannot certify a {type(traj).__name__}: only Circle and Segment")

    def law(self, t):
        """s(t/T) of :class:`~orthoglide_cas.trajectory.QuinticTimeLaw`, on balls or series."""
        tau = t * self.inv_duration
        return tau * tau * tau * (10 + tau * (-15 + 6 * tau))

    def position(self, t):
        """X(t) for an ``arb`` or ``arb_series`` t."""
        s = self.law(t)
        if self.kind == "segment":
            return [self.start[i] + self.delta[i] * s for i in range(3)]
        sn, cs = (2 * s).sin_cos_pi()
        i, j, k = self.plane
        out = [None, None, None]
        out[i] = self.center[i] + self.radius * sn
        out[j] = self.center[j] + self.radius * cs
        out[k] = self.center[k] + 0 * s
        return out

    def angle(self, t) -> tuple:
        """(cos θ, sin θ) of a circle at an ``arb`` t."""
        sn, cs = (2 * self.law(t)).sin_cos_pi()
        return cs, sn

    def chain(self, t0: arb, n: int = _SERIES_LENGTH, rates: bool = True) -> dict:
        """Taylor series in t at ``t0`` (a point or an interval ball) of every quantity.

        Stops at the first quantity that is undefined on the ball (radicand or det(A)
        not bounded away from 0), so later keys are then missing.
        """
        out: dict = {}
        with series_cap(n):
            T = arb_series([t0, 1], prec=n)
            X = self.position(T)
            out["X"] = X
            R = [self.l2 - X[1] * X[1] - X[2] * X[2], self.l2 - X[0] * X[0] - X[2] * X[2],
                 self.l2 - X[0] * X[0] - X[1] * X[1]]
            for i in range(3):
                out[f"R{i + 1}"] = R[i]
            if not all(coef(r, 0) > 0 for r in R):
                return out
            p = [self.mode[i] * R[i].sqrt() for i in range(3)]  # rho_i - X_i
            rho = [X[i] + p[i] for i in range(3)]
            out["rho"] = rho
            v = [[(-p[i] if j == i else X[j]) for j in range(3)] for i in range(3)]
            crosses = [_cross(v[(j + 1) % 3], v[(j + 2) % 3]) for j in range(3)]
            det_v = v[0][0] * crosses[0][0] + v[0][1] * crosses[0][1] + v[0][2] * crosses[0][2]
            out["detA"] = 8 * det_v
            out["detB"] = 8 * p[0] * p[1] * p[2]
            c0 = coef(det_v, 0)
            if not rates or not (c0 > 0 or c0 < 0):
                return out
            sign = 1 if c0 > 0 else -1
            rhod = [r.derivative() for r in rho]
            rhodd = [r.derivative() for r in rhod]
            out["rhod"], out["rhodd"] = rhod, rhodd
            k1, k2, k3 = self.k
            e = [k1 + k2 * rhod[j] + k3 * rhodd[j] for j in range(3)]
            inv = 1 / (sign * det_v)  # positive series
            for i, axis in enumerate(_AXES):
                total = None
                for j in range(3):
                    term = crosses[j][i] * p[j] * e[j]
                    term = term * term
                    total = term if total is None else total + term
                out[f"d{axis}2"] = (self.scale * self.scale) * total * inv * inv
                if coef(total, 0) > 0:
                    out[f"d{axis}"] = self.scale * total.sqrt() * inv
        return out


def _cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def _legs(X, rho):
    """The leg vectors v_i = X - rho_i e_i (balls)."""
    return [[(X[j] - rho[i]) if j == i else X[j] for j in range(3)] for i in range(3)]


def _det_a(v):
    """det(A) = 8 v_1 . (v_2 x v_3) from the legs."""
    cr = _cross(v[1], v[2])
    return 8 * (v[0][0] * cr[0] + v[0][1] * cr[1] + v[0][2] * cr[2])


def _coeffs(series, count: int) -> list:
    """The first ``count`` coefficients of a series (zeros past the stored ones)."""
    if count > series.prec:
        raise ValueError(f"{count} coefficients requested from a series of precision "
                         f"{series.prec}")
    values = series.coeffs()
    return values[:count] + [arb(0)] * (count - len(values))


_SCALAR_KEYS = ("R1", "R2", "R3", "detA", "detB", "dx2", "dy2", "dz2", "dx", "dy", "dz")


class _Node:
    """A subinterval [a, b] of [0, T] with Taylor forms of every quantity on it."""

    __slots__ = ("a", "b", "depth", "forms", "u_lo", "u_hi", "powers", "_children", "mid")

    def __init__(self, path: _Path, a: float, b: float, depth: int) -> None:
        self.a, self.b, self.depth = a, b, depth
        m = 0.5 * (a + b)
        self.mid = m
        at_mid = path.chain(arb(m))
        on_all = path.chain(hull(a, b))
        self.u_lo, self.u_hi = arb(a) - arb(m), arb(b) - arb(m)
        h = arb(max(upper(-self.u_lo), upper(self.u_hi)))
        self.powers = [arb(1)]
        for k in range(1, _DEGREE + 1):
            hk = upper(h ** k)  # h > 0, so ** is safe here
            self.powers.append(arb(0).union(arb(hk)) if k % 2 == 0 else arb(0, hk))
        self.forms: dict = {}
        for key in _SCALAR_KEYS:
            if key in at_mid and key in on_all:
                d = min(_DEGREE, at_mid[key].prec - 1, on_all[key].prec - 1)
                self.forms[key] = (_coeffs(at_mid[key], d), _coeffs(on_all[key], d + 1)[d], d)
        for axis in _AXES:
            self._sqrt_form(axis, at_mid, on_all)
        self._children = None

    def _sqrt_form(self, axis: str, at_mid: dict, on_all: dict) -> None:
        """Taylor form of |dX| = sqrt(dX^2) with a tight remainder.

        The series of dX^2 on the whole subinterval is first re-centred: each coefficient
        ``c_k(I)`` is replaced by the Taylor form of ``f^(k)/k!`` around the midpoint,
        ``sum_j binom(j, k) c_j(m) u^(j-k) + binom(d, k) c_d(I) u^(d-k)`` (intersected with
        the direct enclosure).  The square root of that series then bounds the remainder
        coefficient far better than the square root of the naive interval series.
        """
        key2, key = f"d{axis}2", f"d{axis}"
        form = self.forms.get(key2)
        if form is None or key not in at_mid:
            return
        cs, top, d = form
        direct = _coeffs(on_all[key2], d + 1) if key2 in on_all else None
        coeffs = []
        for k in range(d + 1):
            value = math.comb(d, k) * top * self.powers[d - k]
            for j in range(k, d):
                value = value + math.comb(j, k) * cs[j] * self.powers[j - k]
            if direct is not None:
                value = value.intersection(direct[k])
            coeffs.append(value)
        if not coeffs[0] > 0:
            self.forms.pop(key, None)
            return
        with series_cap(d + 1):
            root = arb_series(coeffs, prec=d + 1).sqrt()
        remainder = coef(root, d)
        old = self.forms.get(key)
        if old is not None and old[2] == d:
            remainder = remainder.intersection(old[1])
        self.forms[key] = (_coeffs(at_mid[key], d), remainder, d)

    def children(self, path: _Path) -> tuple[_Node, _Node]:
        if self._children is None:
            m = self.mid
            self._children = (_Node(path, self.a, m, self.depth + 1),
                              _Node(path, m, self.b, self.depth + 1))
        return self._children

    def outside(self) -> bool:
        """True if some radicand is certified negative on all of [a, b]."""
        for key in ("R1", "R2", "R3"):
            enc = self.enclosure(key)
            if enc is not None and enc < 0:
                return True
        return False

    def value_at_mid(self, key: str):
        form = self.forms.get(key)
        return None if form is None else form[0][0] if form[2] > 0 else None

    def enclosure(self, key: str):
        """A ball containing ``key(t)`` for every t in [a, b], or None if undefined."""
        form = self.forms.get(key)
        if form is None:
            return None
        cs, top, d = form
        total = top * self.powers[d]
        for j in range(d - 1, -1, -1):
            total = total + cs[j] * self.powers[j]
        return total

    def integral(self, key: str):
        """A ball containing the integral of ``key`` over [a, b], or None."""
        form = self.forms.get(key)
        if form is None:
            return None
        cs, top, d = form
        lo, hi = self.u_lo, self.u_hi
        plo, phi = lo, hi
        total = arb(0)
        for j in range(d + 1):
            plo, phi = plo * lo if j else lo, phi * hi if j else hi
            w = (phi - plo) / (j + 1)  # integral of u^j over [lo, hi]
            if j < d:
                total = total + cs[j] * w
            elif d % 2 == 0:  # u^d >= 0: mean value theorem for integrals
                total = total + top * w
            else:
                total = total + top * arb(0, upper(w.abs_upper()) + upper(abs(lo) ** (d + 1)))
        return total


class _Tree:
    """The subdivision of [0, T], shared by every claim about one trajectory."""

    def __init__(self, path: _Path, roots: int = _ROOTS, max_nodes: int = 60000) -> None:
        self.path = path
        grid = [path.duration * i / roots for i in range(roots + 1)]
        grid[-1] = path.duration
        self.roots = [_Node(path, grid[i], grid[i + 1], 0) for i in range(roots)]
        self.max_nodes = max_nodes
        self.count = roots

    def split(self, node: _Node) -> tuple[_Node, _Node]:
        if node._children is None:
            self.count += 2
        return node.children(self.path)

    @property
    def exhausted(self) -> bool:
        return self.count >= self.max_nodes


# --------------------------------------------------------------------------------------
# Sign certificates by subdivision
# --------------------------------------------------------------------------------------


def _fmt_t(a: float, b: float | None = None) -> str:
    if b is None or a == b:
        return f"t = {a:.9g} s"
    digits = 9 if b - a > 1e-8 * max(1.0, abs(a)) else 16
    return f"t in [{a:.{digits}g}, {b:.{digits}g}] s"


def _merge(ranges: list[tuple[float, float]]) -> list[tuple[float, float]]:
    out: list[list[float]] = []
    for a, b in sorted(ranges):
        if out and a <= out[-1][1]:
            out[-1][1] = max(out[-1][1], b)
        else:
            out.append([a, b])
    return [(a, b) for a, b in out]


def _sign_search(tree: _Tree, key: str, min_width: float, max_depth: int = 48):
    """Subdivide until ``key`` is sign-definite on every piece (or give up locally).

    Returns ``(leaves, points)``: leaves ``(a, b, sign, lower, upper)`` with sign +1/-1
    (certified on [a, b]), 0 (undecided, defined) or None (undefined), and certified point
    values ``(t, sign)`` found on the way.
    """
    leaves, points = [], []
    stack = list(reversed(tree.roots))
    while stack:
        node = stack.pop()
        enc = node.enclosure(key)
        if enc is not None and (enc > 0 or enc < 0):
            leaves.append((node.a, node.b, 1 if enc > 0 else -1, lower(enc), upper(enc)))
            continue
        mid = node.value_at_mid(key)
        if mid is not None and (mid > 0 or mid < 0):
            points.append((node.mid, 1 if mid > 0 else -1))
        small = node.b - node.a <= min_width or node.depth >= max_depth
        if enc is None and (node.depth >= 12 or node.outside()):
            small = True
        if small or tree.exhausted:
            leaves.append((node.a, node.b, None if enc is None else 0, math.nan, math.nan))
            continue
        left, right = tree.split(node)
        stack.extend((right, left))
    return leaves, points


def _sign_change(leaves, points):
    """The first t-range [t1, t2] with certified opposite signs at its ends and the function
    defined (continuous) everywhere in between, or None."""
    events = []  # (start, end, sign); sign None marks a barrier (function undefined there)
    barriers = []
    for a, b, sign, _, _ in leaves:
        if sign is None:
            events.append((a, b, None))
            barriers.append((a, b))
        elif sign != 0:
            events.append((a, b, sign))
    # a point value inside an undefined piece says nothing about continuity around it
    events += [(t, t, s) for t, s in points if not any(a <= t <= b for a, b in barriers)]
    events.sort(key=lambda e: (e[0], e[1]))
    last = None
    for a, b, sign in events:
        if sign is None:
            last = None
            continue
        if last is not None and last[2] != sign:
            return last[1], a, last[2], sign
        last = (a, b, sign)
    return None


def _refine_bracket(path: _Path, key: str, t1: float, t2: float, s1: int, steps: int = 60):
    """Shrink [t1, t2] (certified sign s1 at t1, -s1 at t2) by bisection on point values."""
    for _ in range(steps):
        m = 0.5 * (t1 + t2)
        if not t1 < m < t2:
            break
        value = path.chain(arb(m), n=1, rates=False).get(key)
        value = None if value is None else coef(value, 0)
        if value is None or not (value > 0 or value < 0):
            break
        if (value > 0) == (s1 > 0):
            t1 = m
        else:
            t2 = m
    return t1, t2


# --------------------------------------------------------------------------------------
# Whole-trajectory claims
# --------------------------------------------------------------------------------------


def _claim_workspace(tree: _Tree) -> Claim:
    claim = _claim_workspace_subdivision(tree)
    path = tree.path
    if path.kind != "circle":
        return claim
    exact = circle_workspace_exact(path.traj, path.robot)
    claim.data["exact_root_counting"] = exact
    if claim.status == "proved" and not exact["inside"] or (
            claim.status == "disproved" and exact["inside"]):  # pragma: no cover - a bug
        claim.status = "undecided"
        claim.detail = f"the subdivision and root-counting engines disagree: {claim.detail}"
    elif claim.status == "undecided":
        if exact["inside"]:
            claim.status = "proved"
            claim.detail = ("proved by exact root counting (no real zero of any radicand on "
                            f"the circle); subdivision alone was inconclusive: {claim.detail}")
        else:
            bad = [k for k in ("R1", "R2", "R3") if not exact[k]["positive"]]
            claim.status = "disproved"
            claim.detail = (f"{' and '.join(bad)} not positive everywhere on the circle "
                            "(exact root counting: a real zero, e.g. tangent to the workspace "
                            f"boundary); subdivision: {claim.detail}")
    else:
        claim.detail += "; exact root counting agrees"
    return claim


def _claim_workspace_subdivision(tree: _Tree) -> Claim:
    path = tree.path
    statement = (f"the path stays inside the workspace of mode {kin.mode_string(path.mode)}: "
                 "l^2 - X_j^2 - X_k^2 > 0 for all t in [0, T]")
    min_width = path.duration * 2.0**-40
    margins, undecided = [], []
    for i in range(3):
        key = f"R{i + 1}"
        leaves, points = _sign_search(tree, key, min_width)
        negative = [t for t, s in points if s < 0] + [
            0.5 * (a + b) for a, b, s, _, _ in leaves if s == -1]
        if negative:
            t_bad = min(negative)
            pair = ["y^2 + z^2", "x^2 + z^2", "x^2 + y^2"][i]
            data = {"t_range": [t_bad, t_bad], "radicand": key}
            change = _sign_change(leaves, points)
            if change is not None:
                t1, t2 = _refine_bracket(path, key, change[0], change[1], change[2])
                data["boundary_t_range"] = [t1, t2]
            return Claim("workspace", statement, "disproved",
                         f"{pair} > l^2 (certified) at {_fmt_t(t_bad)}", data)
        for a, b, s, lo, _ in leaves:
            if s == 1:
                margins.append(lo)
            else:
                undecided.append((a, b))
    if undecided:
        ranges = _merge(undecided)
        return Claim("workspace", statement, "undecided",
                     f"no sign proof on {_fmt_t(*ranges[0])} (tangent to the boundary?)",
                     {"t_ranges": [list(r) for r in ranges]})
    return Claim("workspace", statement, "proved",
                 f"certified min radicand >= {min(margins):.6g} mm^2 on all of [0, T]",
                 {"min_radicand_lower_mm2": min(margins)})


def _claim_nonzero(tree: _Tree, key: str, name: str, statement: str, what: str,
                   workspace: Claim) -> Claim:
    path = tree.path
    leaves, points = _sign_search(tree, key, path.duration * 2.0**-40)
    signs = {s for _, _, s, _, _ in leaves}
    if signs in ({1}, {-1}):
        sign = signs.pop()
        lows = [lo for *_, lo, _ in leaves]
        highs = [hi for *_, hi in leaves]
        bound = min(lows) if sign > 0 else -max(highs)
        return Claim(name, statement, "proved",
                     f"{what} {'> 0' if sign > 0 else '< 0'} on all of [0, T], "
                     f"|{what}| >= {bound:.6g}", {"sign": sign, "abs_lower": bound})
    change = _sign_change(leaves, points)
    if change is not None:
        t1, t2 = _refine_bracket(path, key, *change[:3])
        return Claim(name, statement, "disproved",
                     f"{what} changes sign (certified values of both signs, continuous in "
                     f"between) on {_fmt_t(t1, t2)}", {"t_range": [t1, t2]})
    exact = workspace.data.get("exact_root_counting")
    if key == "detB" and exact is not None and any(
            exact[k]["real_roots"] != 0 for k in ("R1", "R2", "R3")):
        zero = [k for k in ("R1", "R2", "R3") if exact[k]["real_roots"] != 0]
        where = workspace.data.get("boundary_t_range") or (workspace.data.get("t_ranges")
                                                          or [[0.0, path.duration]])[0]
        return Claim(name, statement, "disproved",
                     f"the radicand {zero[0]} has a real zero on the circle (exact root "
                     f"counting), where a factor X_i - rho_i of det(B) vanishes; near "
                     f"{_fmt_t(*where)}", {"t_range": list(where)})
    if key == "detB" and workspace.status == "disproved" and "boundary_t_range" in workspace.data:
        t1, t2 = workspace.data["boundary_t_range"]
        return Claim(name, statement, "disproved",
                     f"the radicand {workspace.data['radicand']} changes sign on "
                     f"{_fmt_t(t1, t2)}, so a factor X_i - rho_i of det(B) vanishes there",
                     {"t_range": [t1, t2]})
    bad = _merge([(a, b) for a, b, s, _, _ in leaves if s in (0, None)])
    undefined = any(s is None for _, _, s, _, _ in leaves)
    why = "rho(t) undefined (outside the workspace) on" if undefined else "no sign proof on"
    return Claim(name, statement, "undecided", f"{why} {_fmt_t(*bad[0])}",
                 {"t_ranges": [list(r) for r in bad]})


def certify_path(traj, mode="+++", robot: Orthoglide = ORTHOGLIDE, *, _tree=None) -> list[Claim]:
    """Prove, for all t in [0, T], workspace membership, det(A) ≠ 0 and det(B) ≠ 0.

    Parameters
    ----------
    traj : Circle or Segment
    mode : working mode (default ``+++``)
    robot : Orthoglide

    Returns
    -------
    list of Claim
        ``workspace``, ``det_A_nonzero``, ``det_B_nonzero``.

    Examples
    --------
    >>> claims = certify_path(Circle((100, 100, 100), radius=100))
    >>> [(c.claim, c.status) for c in claims]  # crosses the parallel singular surface
    [('workspace', 'proved'), ('det_A_nonzero', 'disproved'), ('det_B_nonzero', 'proved')]
    >>> claims[1].data["t_range"][0] > 0.37
    True
    """
    tree = _tree or _Tree(_Path(traj, mode, robot))
    ws = _claim_workspace(tree)
    det_a = _claim_nonzero(tree, "detA", "det_A_nonzero",
                           "det(A) != 0 for all t in [0, T] (no parallel singularity)",
                           "det(A)", ws)
    if det_a.proved:
        det_a.data["assembly_mode"] = det_a.data["sign"]
        det_a.detail += f"; assembly mode {det_a.data['sign']:+d} throughout"
    det_b = _claim_nonzero(tree, "detB", "det_B_nonzero",
                           "det(B) != 0 for all t in [0, T] (no serial singularity)",
                           "det(B)", ws)
    return [ws, det_a, det_b]


def circle_workspace_exact(circle: Circle, robot: Orthoglide = ORTHOGLIDE) -> dict:
    """Exact root counting: does a circle stay inside the workspace (every radicand > 0)?

    An independent engine for the ``workspace`` claim.  Along a circle (exact rational data)
    each radicand ``R_i = l² - X_j² - X_k²`` is a trigonometric polynomial in θ; with
    ``u = tan(θ/2)``, ``(1 + u²)² R_i`` is an integer polynomial in u whose real roots
    python-flint counts exactly (``fmpz_poly.complex_roots``: real roots have an exactly zero
    imaginary part).  ``R_i > 0`` for all θ iff it has no real root, ``R_i(0) > 0`` and
    ``R_i(π) > 0`` (u = ∞).  The time law maps [0, T] onto θ in [0, 2π], so this is the
    claim for all t.  ``real_roots`` counts multiplicities (-1: R_i vanishes identically).

    Examples
    --------
    >>> circle_workspace_exact(paper_trajectory("T5"))["inside"]
    True
    >>> circle_workspace_exact(Circle((280, 0, 100)))["R2"]
    {'real_roots': 2, 'positive': False}
    """
    import sympy as sp
    from flint import fmpz_poly

    if not isinstance(circle, Circle):
        raise InputError("exact root counting is implemented for circles")
    u = sp.Symbol("u")
    cos_u, sin_u = (1 - u**2) / (1 + u**2), 2 * u / (1 + u**2)
    i, j, k = _PLANES[circle.plane]
    center = [sp.Rational(*Fraction(v).as_integer_ratio()) for v in circle.center]
    r = sp.Rational(*Fraction(circle.radius).as_integer_ratio())
    X, X_pi = [None] * 3, [None] * 3
    X[i], X[j], X[k] = center[i] + r * sin_u, center[j] + r * cos_u, center[k]
    X_pi[i], X_pi[j], X_pi[k] = center[i], center[j] - r, center[k]
    l2 = sp.Rational(robot.l) ** 2
    # |X_n| >= |c_n| - r along the circle (|c_k| for the normal axis k): past l, the radicands
    # with X_n are negative for every theta (and root isolation on the huge coefficients of a
    # far-away circle would take minutes)
    far = [abs(center[n]) - (0 if n == k else r) > sp.Rational(robot.l) for n in range(3)]
    out: dict = {}
    for m in range(3):
        a, b = [n for n in range(3) if n != m]
        if far[a] or far[b]:
            out[f"R{m + 1}"] = {"real_roots": 0, "positive": False}
            continue
        poly = sp.Poly(sp.cancel((l2 - X[a] ** 2 - X[b] ** 2) * (1 + u**2) ** 2), u)
        _, integer = poly.clear_denoms()
        if integer.is_zero:  # R_i vanishes identically along the circle
            out[f"R{m + 1}"] = {"real_roots": -1, "positive": False}
            continue
        coeffs = [int(c) for c in reversed(integer.all_coeffs())]
        real = [mult for root, mult in fmpz_poly(coeffs).complex_roots()
                if root.imag.is_zero()]
        at_zero = poly.eval(0)
        at_pi = l2 - X_pi[a] ** 2 - X_pi[b] ** 2
        out[f"R{m + 1}"] = {"real_roots": int(sum(real)),
                            "positive": bool(not real and at_zero > 0 and at_pi > 0)}
    out["inside"] = all(out[f"R{m + 1}"]["positive"] for m in range(3))
    return out


# --------------------------------------------------------------------------------------
# Certified extrema and means
# --------------------------------------------------------------------------------------


def _max_search(tree: _Tree, key: str, width: float):
    """Branch and bound for max_t key(t) with key > 0; returns (lower, upper, status, t)."""
    best, best_t = -math.inf, None

    def visit(nodes, into):
        nonlocal best, best_t
        for node in nodes:
            v = node.value_at_mid(key)
            if v is not None and lower(v) > best:
                best, best_t = lower(v), node.mid
            into.append(node)

    active: list[_Node] = []
    visit(tree.roots, active)
    factor = (1 + width) ** 2
    while True:
        nxt, refined = [], False
        for node in active:
            if node.enclosure(key) is not None:
                nxt.append(node)
                continue
            if node.depth >= _UNDEFINED_DEPTH or tree.exhausted:
                return best, math.inf, "undefined", (node.a, node.b)
            refined = True
            visit(tree.split(node), nxt)
        active = nxt
        if refined:
            continue
        encs = [upper(node.enclosure(key)) for node in active]
        top = max(encs)
        if top <= best * factor and best > 0:
            return best, top, "ok", best_t
        if tree.exhausted:
            return best, top, "budget", best_t
        nxt = []
        for node, hi in zip(active, encs, strict=True):
            if hi < best:
                continue
            if hi <= best * factor:
                nxt.append(node)
                continue
            visit(tree.split(node), nxt)
        active = nxt


def _integral_search(tree: _Tree, key: str, width: float):
    """Adaptive rigorous quadrature of key over [0, T]; returns (lower, upper, status)."""
    heap = []
    pending = list(tree.roots)
    radius, middle = 0.0, 0.0  # float running sums, only to steer the greedy splitting
    splits = 0
    while True:
        while pending:
            node = pending.pop()
            w = node.integral(key)
            if w is None:
                if node.depth >= _UNDEFINED_DEPTH or tree.exhausted:
                    return -math.inf, math.inf, (node.a, node.b)
                pending.extend(tree.split(node))
                continue
            rad = upper(w.rad())
            radius += rad
            middle += float(w.mid())
            heapq.heappush(heap, (-rad, id(node), node, w))
        if 2 * radius <= 0.9 * width * middle or tree.exhausted:
            total = arb(0)
            for *_, w in heap:
                total = total + w
            lo, hi = bounds(total)
            if lo > 0 and hi - lo <= width * lo:
                return lo, hi, "ok"
            if tree.exhausted:
                return lo, hi, "budget"
        # greedy: split the piece with the widest enclosure; re-sum now and then, since the
        # running float sum loses the small radii after the huge first ones are removed
        splits += 1
        if splits % 32 == 0:
            radius = math.fsum(-entry[0] for entry in heap)
            middle = math.fsum(float(entry[3].mid()) for entry in heap)
        rad, _, node, w = heapq.heappop(heap)
        radius += rad
        middle -= float(w.mid())
        pending.extend(tree.split(node))


def _sqrt_bounds(lo: float, hi: float) -> tuple[float, float]:
    a = lower(arb(max(lo, 0.0)).sqrt()) if lo > 0 else 0.0
    b = upper(arb(hi).sqrt()) if math.isfinite(hi) else math.inf
    return a, b


def certify_extrema(traj, width: float = DEFAULT_WIDTH, mode="+++",
                    robot: Orthoglide = ORTHOGLIDE, model=None, scale: float = PAPER_SCALE,
                    *, path_claims: list[Claim] | None = None, _tree=None) -> list[Claim]:
    """Certified ``max_t |ΔX_i(t)|`` and time averages of ``|ΔX_i|`` (Eq. 15), i = x, y, z.

    Parameters
    ----------
    traj : Circle or Segment
    width : float
        Requested relative width of every enclosure (default 1e-6).
    mode : working mode
    robot : Orthoglide
    model : ErrorModel, three numbers or None
        ``None`` uses the paper's Eq. 13 constants as exact rationals.  Floats are taken at
        their exact binary value (what the numeric stages compute with); ints, Fractions and
        strings (``"4e-5"``, ``"1/25000"``, parsed, never evaluated) exactly.  An all-zero
        model (k1 = k2 = k3 = 0) gives Eq. 15 ≡ 0: max and mean are proved to be exactly 0.
    scale : float
        Factor on Eq. 15's output; the default 10³ is the paper's Table 2 convention.
    path_claims : list of Claim, optional
        The result of :func:`certify_path` if already computed.  The extrema are only
        attempted when the workspace and det(A) claims are proved (else Eq. 15 is undefined
        or unbounded somewhere on [0, T]) and are ``undecided`` otherwise.

    Returns
    -------
    list of Claim
        ``max_abs_error`` and ``mean_abs_error``, each with ``lower_mm`` and ``upper_mm``
        (lists in the order x, y, z); ``proved`` when every enclosure is rigorous and meets
        the width.

    Examples
    --------
    >>> from orthoglide_cas.trajectory import paper_trajectory
    >>> mx, mean = certify_extrema(paper_trajectory("T3"), width=1e-4)
    >>> mx.status, [round(v, 2) for v in mx.data["upper_mm"]]
    ('proved', [1.26, 1.22, 0.16])
    """
    if not (isinstance(width, float | int) and 0 < width < 1):
        raise InputError(f"width must be a number in (0, 1), got {width!r}")
    tree = _tree or _Tree(_Path(traj, mode, robot, model, scale))
    if path_claims is None:
        path_claims = certify_path(traj, mode, robot, _tree=tree)
    blocking = [c for c in path_claims if c.claim in ("workspace", "det_A_nonzero")
                and not c.proved]
    if not blocking and all(v == 0 for v in _model_k(model)):
        return _zero_extrema(width)
    if blocking:
        why = "; ".join(f"{c.claim} is {c.status} ({c.detail})" for c in blocking)
        nan3 = [math.nan] * 3
        return [Claim(name, statement, "undecided",
                      f"Eq. 15 is defined and bounded on [0, T] only if the path stays in the "
                      f"workspace and off det(A) = 0: {why}",
                      {"lower_mm": nan3, "upper_mm": nan3, "width": width})
                for name, statement in (
                    ("max_abs_error", "max over t in [0, T] of |dX_i(t)| (Eq. 15)"),
                    ("mean_abs_error", "the time average over [0, T] of |dX_i(t)|"))]
    claims = []
    los, his, where, status = [], [], [], "proved"
    problems = []
    for axis in _AXES:
        lo2, hi2, how, t_at = _max_search(tree, f"d{axis}2", width)
        lo, hi = _sqrt_bounds(lo2, hi2)
        los.append(lo)
        his.append(hi)
        where.append(t_at if how == "ok" else None)
        if how == "undefined":
            status = "undecided"
            problems.append(f"|d{axis}| undefined (singular or outside the workspace) on "
                            f"{_fmt_t(*t_at)}")
        elif how == "budget":
            status = "undecided"
            rel = f"{(hi - lo) / lo:.2g}" if lo > 0 else "unbounded (lower bound 0)"
            problems.append(f"|d{axis}|: width {rel} > {width:g} (subdivision budget)")
    detail = "; ".join(problems) or ", ".join(
        f"max|d{a}| in [{lo:.9g}, {hi:.9g}] mm" for a, lo, hi in zip(_AXES, los, his,
                                                                      strict=True))
    claims.append(Claim("max_abs_error",
                        f"max over t in [0, T] of |dX_i(t)| (Eq. 15 x {float(scale):g}) lies "
                        f"in [lower_mm, upper_mm] with relative width <= {width:g}",
                        status, detail,
                        {"lower_mm": los, "upper_mm": his, "t_argmax_s": where,
                         "width": width}))
    los, his, status, problems = [], [], "proved", []
    for axis in _AXES:
        lo, hi, how = _integral_search(tree, f"d{axis}", width)
        los.append(lo / traj.duration if math.isfinite(lo) else lo)
        his.append(hi / traj.duration if math.isfinite(hi) else hi)
        if how != "ok":
            status = "undecided"
            problems.append(f"mean |d{axis}|: " + (
                "budget exhausted" if how == "budget"
                else f"undefined or zero on {_fmt_t(*how)}"))
    # 1/T is applied to float bounds: widen by one ulp each way to stay rigorous
    los = [float(np.nextafter(v, -np.inf)) for v in los]
    his = [float(np.nextafter(v, np.inf)) for v in his]
    detail = "; ".join(problems) or ", ".join(
        f"mean|d{a}| in [{lo:.9g}, {hi:.9g}] mm" for a, lo, hi in zip(_AXES, los, his,
                                                                       strict=True))
    claims.append(Claim("mean_abs_error",
                        f"the time average over [0, T] of |dX_i(t)| lies in "
                        f"[lower_mm, upper_mm] with relative width <= {width:g}",
                        status, detail, {"lower_mm": los, "upper_mm": his, "width": width}))
    return claims


def _zero_extrema(width: float) -> list[Claim]:
    """An error model with k1 = k2 = k3 = 0 exactly: Δρ ≡ 0, so Eq. 15 is 0 for all t on a
    regular path, and its max and mean are exactly 0 (proved, width 0)."""
    zero3 = [0.0, 0.0, 0.0]
    why = "k1 = k2 = k3 = 0 exactly: the joint errors and Eq. 15 vanish identically"
    return [Claim("max_abs_error", "max over t in [0, T] of |dX_i(t)| (Eq. 15) lies in "
                  "[lower_mm, upper_mm]", "proved", why,
                  {"lower_mm": zero3, "upper_mm": zero3, "t_argmax_s": [None] * 3,
                   "width": width}),
            Claim("mean_abs_error", "the time average over [0, T] of |dX_i(t)| lies in "
                  "[lower_mm, upper_mm]", "proved", why,
                  {"lower_mm": zero3, "upper_mm": zero3, "width": width})]


# --------------------------------------------------------------------------------------
# Point certificates (Krawczyk)
# --------------------------------------------------------------------------------------


@dataclass
class PointCertificates:
    """Krawczyk certificates for an array of IKP or DKP solutions (coordinate first).

    ``status[n]`` is ``proved`` (exactly one solution of the requested mode in the box
    ``[lower[:, n], upper[:, n]]``, which contains ``solution[:, n]``), ``disproved`` (no
    solution in the box: the float is not a solution) or ``undecided``.

    Examples
    --------
    >>> cert = certify_ikp([0.0, 0.0, 0.0])
    >>> cert.status.tolist(), bool(cert.contains(np.array([310.0, 310.0, 310.0]))[0])
    (['proved'], True)
    """

    problem: str
    status: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    solution: np.ndarray

    @property
    def proved(self) -> np.ndarray:
        return self.status == "proved"

    @property
    def all_proved(self) -> bool:
        return bool(np.all(self.proved))

    @property
    def max_radius(self) -> float:
        ok = self.proved
        return float(np.max(self.upper[:, ok] - self.lower[:, ok]) / 2) if ok.any() else math.nan

    def contains(self, values) -> np.ndarray:
        values = np.asarray(values, dtype=float).reshape(3, -1)
        return np.all((self.lower <= values) & (values <= self.upper), axis=0)


def _as_balls(values, name: str) -> list[list[arb]]:
    """(3, n) floats or a list of ball triples → n triples of arb."""
    if isinstance(values, list | tuple) and values and isinstance(values[0], list | tuple) \
            and values[0] and isinstance(values[0][0], arb):
        return [list(v) for v in values]
    arr = kin._as_coords(values, name).reshape(3, -1)
    return [[arb(float(v)) for v in arr[:, n]] for n in range(arr.shape[1])]


#: Largest accepted box radius, relative to l: a float farther than this from the true
#: solution is reported as not a solution ("disproved").
MAX_BOX_RADIUS = 1e-6


def _radius(step: float, scale: float) -> float:
    return min(max(4.0 * abs(step), 1e-12 * scale), MAX_BOX_RADIUS * scale)


def _krawczyk_ikp(Xb: list[arb], y: np.ndarray, mode, l2: arb, scale: float):
    lo, hi = np.empty(3), np.empty(3)
    status = "proved"
    for i in range(3):
        j, k = [m for m in range(3) if m != i]
        P = l2 - Xb[j] * Xb[j] - Xb[k] * Xb[k]  # (rho - X_i)^2 = P
        if P < 0:
            return "disproved", np.full(3, np.nan), np.full(3, np.nan)
        xi = Xb[i]
        yi = arb(float(y[i]))
        d = yi - xi
        f = d * d - P
        deriv = 2.0 * (float(y[i]) - float(xi.mid()))
        if deriv == 0 or not math.isfinite(deriv):
            return "undecided", np.full(3, np.nan), np.full(3, np.nan)
        c = 1.0 / deriv
        r = _radius(c * float(f.mid()), scale)
        Y = yi + arb(0, r)
        K = yi - c * f + (1 - c * 2 * (Y - xi)) * (Y - yi)
        lo[i], hi[i] = bounds(Y)
        fY = (Y - xi) * (Y - xi) - P
        if fY > 0 or fY < 0:
            status = "disproved"
            continue
        side = Y - xi
        right_mode = side > 0 if mode[i] > 0 else side < 0
        if not (Y.contains_interior(K) and right_mode):
            if status == "proved":
                status = "undecided"
    return status, lo, hi


def certify_ikp(X, rho=None, mode="+++", robot: Orthoglide = ORTHOGLIDE) -> PointCertificates:
    """Krawczyk certificates for the inverse kinematics at each pose.

    Parameters
    ----------
    X : array_like (3,) or (3, n), or a list of ``arb`` triples
        Poses (floats are exact binary numbers; balls mean "for every X in the ball").
    rho : array_like or None
        The numeric solutions to certify; ``None`` computes them with
        :func:`orthoglide_cas.kinematics.ikp`.
    mode : working mode the solution must belong to (sign of ``rho_i - X_i``).

    Examples
    --------
    >>> cert = certify_ikp(np.array([[10.0, 250.0], [-20.0, 0.0], [30.0, 0.0]]))
    >>> cert.status.tolist()
    ['proved', 'proved']
    >>> certify_ikp([0.0, 0.0, 0.0], rho=[310.0, 310.0, 311.0]).status.tolist()
    ['disproved']
    """
    mode = kin.parse_mode(mode)
    return _certify_points("ikp", X, rho, ("X", "poses", "rho"),
                           lambda mids: kin.ikp(mids, mode, robot), _krawczyk_ikp, mode, robot)


def _certify_points(kind, given, guess, names, solve, krawczyk, branch, robot):
    """Krawczyk at every sample: ``given`` balls, ``guess`` floats (solved when None)."""
    given_name, what, guess_name = names
    check_robot(robot)
    balls = _as_balls(given, given_name)
    if guess is None:
        mids = np.array([[float(b.mid()) for b in triple] for triple in balls]).T
        guess = solve(mids)
    guess = kin._as_coords(guess, guess_name).reshape(3, -1)
    if guess.shape[1] != len(balls):
        raise InputError(f"{given_name} has {len(balls)} {what} but {guess_name} has "
                         f"{guess.shape[1]}")
    length = to_arb(robot.l)
    l2, scale = length * length, robot.l_float
    n = len(balls)
    status = np.empty(n, dtype=object)
    lo, hi = np.empty((3, n)), np.empty((3, n))
    for idx in range(n):
        status[idx], lo[:, idx], hi[:, idx] = krawczyk(balls[idx], guess[:, idx], branch, l2,
                                                       scale)
    return PointCertificates(kind, status.astype(str), lo, hi, guess)


def _krawczyk_dkp(rb: list[arb], y: np.ndarray, assembly: int, l2: arb, scale: float):
    Y0 = [arb(float(v)) for v in y]

    def F(P):
        return [v[0] * v[0] + v[1] * v[1] + v[2] * v[2] - l2 for v in _legs(P, rb)]

    a_float = kin.jacobian_a(y, [float(b.mid()) for b in rb])
    try:
        C = np.linalg.inv(a_float)
    except np.linalg.LinAlgError:
        return "undecided", np.full(3, np.nan), np.full(3, np.nan)
    if not np.all(np.isfinite(C)):
        return "undecided", np.full(3, np.nan), np.full(3, np.nan)
    f0 = F(Y0)
    step = C @ np.array([float(v.mid()) for v in f0])
    r = _radius(float(np.max(np.abs(step))), scale)
    Y = [Y0[i] + arb(0, r) for i in range(3)]
    lo = np.array([lower(b) for b in Y])
    hi = np.array([upper(b) for b in Y])
    fY = F(Y)
    if any(v > 0 or v < 0 for v in fY):
        return "disproved", lo, hi
    AY = [[2 * e for e in row] for row in _legs(Y, rb)]
    Cb = [[arb(float(C[i, j])) for j in range(3)] for i in range(3)]
    Z = [Y[i] - Y0[i] for i in range(3)]
    K = []
    for i in range(3):
        value = Y0[i] - (Cb[i][0] * f0[0] + Cb[i][1] * f0[1] + Cb[i][2] * f0[2])
        for j in range(3):
            m = (1 if i == j else 0) - (Cb[i][0] * AY[0][j] + Cb[i][1] * AY[1][j]
                                        + Cb[i][2] * AY[2][j])
            value = value + m * Z[j]
        K.append(value)
    if not all(Y[i].contains_interior(K[i]) for i in range(3)):
        return "undecided", lo, hi
    det = _det_a(_legs(Y, rb))
    if not (det < 0 if assembly < 0 else det > 0):
        return "undecided", lo, hi
    return "proved", lo, hi


def certify_dkp(rho, X=None, assembly: int = kin.DEFAULT_ASSEMBLY,
                robot: Orthoglide = ORTHOGLIDE) -> PointCertificates:
    """Krawczyk certificates for the direct kinematics at each joint vector.

    A ``proved`` box contains exactly one solution X of F(ρ, X) = 0, and det(A) has the sign
    ``assembly`` on the whole box (so it is the solution of that assembly mode).

    Parameters
    ----------
    rho : array_like (3,) or (3, n), or a list of ``arb`` triples
    X : array_like or None
        Numeric solutions; ``None`` computes them with :func:`orthoglide_cas.kinematics.dkp`.
    assembly : {-1, +1}

    Examples
    --------
    >>> certify_dkp([310.0, 310.0, 310.0]).status.tolist()
    ['proved']
    >>> certify_dkp([310.0, 310.0, 310.0], assembly=1).contains([620 / 3] * 3).tolist()
    [True]
    """
    if assembly not in (-1, 1):
        raise InputError(f"assembly mode must be -1 or +1, got {assembly!r}")
    return _certify_points("dkp", rho, X, ("rho", "joint vectors", "X"),
                           lambda mids: kin.dkp(mids, assembly, robot), _krawczyk_dkp, assembly,
                           robot)


# --------------------------------------------------------------------------------------
# Projection polynomials: Υ (per circle), ε(ρ), ξ(X)
# --------------------------------------------------------------------------------------

def _cs_symbols():
    from .projections import C as cos_symbol
    from .projections import S as sin_symbol

    return cos_symbol, sin_symbol


@lru_cache(maxsize=32)
def _upsilon(center: tuple, radius, plane: str, duration, l):
    from .projections import trajectory

    circle = Circle(center, radius, plane, duration)
    return trajectory(circle, l=l, parts=("upsilon",), samples=0).parts["upsilon"]


def upsilon_polynomials(circle: Circle, robot: Orthoglide = ORTHOGLIDE):
    """Υ: generators of the joint-space image of a circle, by Gröbner elimination.

    The system Ψ = [X - τ(c, s), F(ρ, X), c² + s² - 1] (the paper's Eq. 10 with
    ``c = cos θ, s = sin θ``) is reduced by the shared elimination engine
    (:func:`orthoglide_cas.projections.trajectory`), x, y, z eliminated (Eq. 11).

    Examples
    --------
    >>> polys = upsilon_polynomials(paper_trajectory("T3"))
    >>> len(polys), sorted(str(v) for v in polys[-1].free_symbols)
    (4, ['c', 's'])
    """
    if not isinstance(circle, Circle):
        raise InputError("Υ is derived for circles only")
    el = _upsilon(tuple(circle.center), circle.radius, circle.plane, circle.duration, robot.l)
    return el.generators


def _upsilon_terms(circle: Circle, robot: Orthoglide):
    el = _upsilon(tuple(circle.center), circle.radius, circle.plane, circle.duration, robot.l)
    c, s = _cs_symbols()
    order = [el.variables.index(v) for v in (*RHO_SYMBOLS, c, s)]
    return [[(tuple(exps[k] for k in order), to_arb(int(coeff))) for exps, coeff in p.items()]
            for p in el.int_polys]


@lru_cache(maxsize=8)
def epsilon_polynomial(l=310):
    """ε(ρ) = Q - 4 l² M, the joint-space image of the parallel singularities.

    The generator of ``⟨F, det A⟩ ∩ ℚ[ρ]`` from the shared elimination engine
    (:func:`orthoglide_cas.singularity.epsilon`).  It is ``-E(ρ)`` with E the radicand of
    the derived direct kinematics, so ``det(A)² = -16 ε`` on the variety, and ε < 0 at
    regular configurations.  The paper's Eq. 5 prints ``-16 M`` where ``-4 l² M = -384400 M``
    belongs.

    Examples
    --------
    >>> import sympy as sp
    >>> r1, r2, r3 = RHO_SYMBOLS
    >>> sp.Poly(epsilon_polynomial(310), r1, r2, r3).coeff_monomial(r1**2 * r2**2)
    -384400
    """
    import sympy as sp

    from .singularity import epsilon

    (g,) = epsilon(l).generators
    r1, r2, _ = RHO_SYMBOLS
    lead = sp.Poly(g, *RHO_SYMBOLS).coeff_monomial(r1**4 * r2**2)
    return sp.expand(g / lead)


@lru_cache(maxsize=8)
def _epsilon_terms(l):
    return sympy_terms(epsilon_polynomial(l), RHO_SYMBOLS)


@lru_cache(maxsize=1)
def _xi_elimination():
    from .singularity import xi

    return xi(None)


def xi_polynomial():
    """ξ(X, l): the Cartesian image of the parallel singularities of all 8 working modes.

    The generator of ``⟨F, det A⟩ ∩ ℚ[X, l]`` from the shared elimination engine
    (:func:`orthoglide_cas.singularity.xi`): degree 18 (the paper's degree), a degree-14
    surface times the square of the sphere ``x² + y² + z² = l²`` (on which the working mode
    whose ρ vanish has three equal legs).  Variables ``x, y, z, l``.

    Examples
    --------
    >>> import sympy as sp
    >>> sp.Poly(xi_polynomial()).total_degree()
    18
    """
    (g,) = _xi_elimination().generators
    return g


@lru_cache(maxsize=1)
def _xi_terms():
    el = _xi_elimination()
    names = [str(v) for v in el.variables]
    order = [names.index(v) for v in ("x", "y", "z", "l")]
    (poly,) = el.int_polys
    return [(tuple(exps[k] for k in order), to_arb(int(coeff))) for exps, coeff in poly.items()]


def _epsilon_at(rho_balls, l):
    return eval_terms(_epsilon_terms(l), rho_balls)


def _xi_at(X_balls, l):
    return eval_terms(_xi_terms(), list(X_balls) + [to_arb(l)])


# --------------------------------------------------------------------------------------
# Projection certificates along a trajectory
# --------------------------------------------------------------------------------------


def projection_certificates(traj, samples: int = 101, mode="+++",
                            robot: Orthoglide = ORTHOGLIDE) -> list[Claim]:
    """Certificates at uniform samples t_k: IKP and DKP boxes, Υ ∋ 0, ε ∌ 0, ξ ∌ 0.

    At each t_k the pose X(t_k) is a ball (exact circle data, arb sin/cos); the numeric IKP
    solution gets a Krawczyk box valid for every X in that ball; on the box Υ(ρ, cos θ, sin θ)
    must enclose 0 (Gröbner projection = substitution into the IKP), ``-16 ε(ρ) - det(A)²``
    must enclose 0 and ε must exclude it (regular), and ξ(X) must exclude 0 (no working mode
    singular).  The numeric DKP of the float ρ(t_k) gets a Krawczyk box too.

    Examples
    --------
    >>> claims = projection_certificates(paper_trajectory("T1"), samples=11)
    >>> [(c.claim, c.status) for c in claims]  # doctest: +NORMALIZE_WHITESPACE
    [('ikp_point_certificates', 'proved'), ('dkp_point_certificates', 'proved'),
     ('upsilon_encloses_zero', 'proved'), ('epsilon_regular', 'proved'),
     ('xi_regular', 'proved')]
    """
    samples = check_samples(samples, maximum=MAX_CERTIFY_SAMPLES)
    path = _Path(traj, mode, robot)
    t = np.linspace(0.0, path.duration, samples)
    Xb = [path.position(arb(float(tk))) for tk in t]
    try:
        rho = kin.ikp(traj.position(t), path.mode, robot)
    except OrthoglideError as exc:  # outside the workspace: nothing to certify at the samples
        why = f"numeric IKP failed: {exc}"
        names = ("ikp_point_certificates", "dkp_point_certificates", "upsilon_encloses_zero",
                 "epsilon_regular", "xi_regular")
        return [Claim(n, "at the samples", "undecided", why) for n in names]
    ikp_cert = certify_ikp(Xb, rho, path.mode, robot)
    claims = [_sample_claim("ikp_point_certificates",
                            f"a Krawczyk box around each numeric IKP solution at {samples} "
                            "samples holds exactly one solution of the working mode",
                            ikp_cert.status, t,
                            extra={"max_box_radius_mm": ikp_cert.max_radius})]
    try:
        assembly = int(np.sign(kin.det_a(traj.position(t), rho)[0])) or -1
        X_float = kin.dkp(rho, assembly, robot)
        dkp_cert = certify_dkp(rho, X_float, assembly, robot)
        claims.append(_sample_claim(
            "dkp_point_certificates",
            f"a Krawczyk box around each numeric DKP solution (assembly {assembly:+d}) of the "
            f"float rho(t_k) holds exactly one solution", dkp_cert.status, t,
            extra={"max_box_radius_mm": dkp_cert.max_radius}))
    except OrthoglideError as exc:  # no real DKP, or rho1 = 0 / rho2 = 0 in its formula
        claims.append(Claim("dkp_point_certificates", "at the samples", "undecided",
                            f"numeric DKP failed: {exc}"))
    boxes = []
    for n in range(samples):
        if ikp_cert.status[n] == "proved":
            boxes.append([hull(ikp_cert.lower[i, n], ikp_cert.upper[i, n]) for i in range(3)])
        else:
            boxes.append(None)
    # Υ
    if isinstance(traj, Circle):
        terms = _upsilon_terms(traj, robot)
        status = []
        for n in range(samples):
            if boxes[n] is None:
                status.append("undecided")
                continue
            cs, sn = path.angle(arb(float(t[n])))
            values = [eval_terms(tm, boxes[n] + [cs, sn]) for tm in terms]
            status.append("proved" if all(v.contains(0) for v in values) else "disproved")
        claims.append(_sample_claim(
            "upsilon_encloses_zero",
            f"the {len(terms)} Groebner-derived Upsilon_i(rho, cos theta, sin theta) enclose 0 "
            "on the certified IKP boxes (elimination and IKP substitution agree)",
            np.array(status), t))
    # ε and det(A)^2 = -16 ε
    status = []
    for n in range(samples):
        if boxes[n] is None:
            status.append("undecided")
            continue
        eps = _epsilon_at(boxes[n], robot.l)
        det = _det_a(_legs(Xb[n], boxes[n]))
        identity = (det * det + 16 * eps).contains(0)
        if not identity or eps > 0:
            status.append("disproved")
        else:
            status.append("proved" if eps < 0 else "undecided")
    claims.append(_sample_claim(
        "epsilon_regular",
        "eps(rho) < 0 on the certified IKP boxes (regular), with det(A)^2 + 16 eps "
        "enclosing 0", np.array(status), t))
    status = []
    for n in range(samples):
        xi = _xi_at(Xb[n], robot.l)
        status.append("proved" if (xi > 0 or xi < 0) else "undecided")
    claims.append(_sample_claim(
        "xi_regular", "xi(X) != 0 at the samples (no working mode singular there)",
        np.array(status), t))
    return claims


def _sample_claim(name: str, statement: str, status, t, extra=None) -> Claim:
    status = np.asarray(status, dtype=str)
    data = {"samples": int(status.size),
            "proved": int(np.sum(status == "proved")),
            "disproved": int(np.sum(status == "disproved")),
            "undecided": int(np.sum(status == "undecided"))}
    data.update(extra or {})
    if data["disproved"]:
        idx = int(np.flatnonzero(status == "disproved")[0])
        return Claim(name, statement, "disproved",
                     f"{data['disproved']} of {data['samples']} samples disproved, first at "
                     f"{_fmt_t(float(t[idx]))}", {**data, "t_range": [float(t[idx])] * 2})
    if data["undecided"]:
        idx = int(np.flatnonzero(status == "undecided")[0])
        return Claim(name, statement, "undecided",
                     f"{data['undecided']} of {data['samples']} samples undecided, first at "
                     f"{_fmt_t(float(t[idx]))}", {**data, "t_range": [float(t[idx])] * 2})
    return Claim(name, statement, "proved", f"all {data['samples']} samples", data)


def locate_parallel_singularity(traj, mode="+++", robot: Orthoglide = ORTHOGLIDE, *,
                                _tree=None) -> dict | None:
    """A certified singular configuration on a path that crosses det(A) = 0.

    Finds a t-interval on which det(A(t)) certifiably changes sign (so it contains a
    singular configuration), shrinks it, and evaluates ε(ρ) and ξ(X) on the balls of ρ and
    X over that interval: both must enclose 0.  Returns None if no crossing is certified.

    Examples
    --------
    >>> sing = locate_parallel_singularity(Circle((100, 100, 100), radius=100))
    >>> sing["epsilon_encloses_zero"], sing["xi_encloses_zero"]
    (True, True)
    >>> locate_parallel_singularity(paper_trajectory("T3")) is None
    True
    """
    tree = _tree or _Tree(_Path(traj, mode, robot))
    path = tree.path
    leaves, points = _sign_search(tree, "detA", path.duration * 2.0**-40)
    change = _sign_change(leaves, points)
    if change is None:
        return None
    t1, t2 = _refine_bracket(path, "detA", *change[:3])
    ball = hull(t1, t2)
    out = path.chain(ball, n=1, rates=False)
    X = [coef(v, 0) for v in out["X"]]
    rho = [coef(v, 0) for v in out["rho"]]
    eps = _epsilon_at(rho, robot.l)
    xi = _xi_at(X, robot.l)
    return {"t_range": [t1, t2], "X": [list(bounds(v)) for v in X],
            "rho": [list(bounds(v)) for v in rho],
            "epsilon": list(bounds(eps)), "xi": list(bounds(xi)),
            "epsilon_encloses_zero": bool(eps.contains(0)),
            "xi_encloses_zero": bool(xi.contains(0))}


# --------------------------------------------------------------------------------------
# Enclosures at given times (for checking the numeric code)
# --------------------------------------------------------------------------------------


def enclose_at(traj, t: float, mode="+++", robot: Orthoglide = ORTHOGLIDE, model=None,
               scale: float = PAPER_SCALE) -> dict:
    """Certified enclosures of the kinematic quantities at one time ``t`` (exact float).

    Returns a dict of ``(lower, upper)`` float pairs (or lists of them): ``X``, ``rho``,
    ``rhod``, ``rhodd``, ``detA``, ``detB``, ``dX`` (Eq. 15 × ``scale``); keys that are
    undefined at t (outside the workspace, singular) are missing.

    Examples
    --------
    >>> from orthoglide_cas.trajectory import joint_motion
    >>> enc = enclose_at(paper_trajectory("T2"), 0.5)
    >>> m = joint_motion(paper_trajectory("T2"), samples=3)
    >>> lo, hi = enc["rho"][0]
    >>> bool(lo <= m.rho[0, 1] <= hi)
    True
    """
    path = _Path(traj, mode, robot, model, scale)
    try:
        t = float(t)
    except (TypeError, ValueError):
        raise InputError(f"t must be a number, got {t!r}") from None
    if not math.isfinite(t):
        raise InputError(f"t must be finite, got {t!r}")
    out = path.chain(arb(t), n=3)
    res: dict = {}
    for key in ("X", "rho", "rhod", "rhodd"):
        if key in out:
            res[key] = [bounds(coef(v, 0)) for v in out[key]]
    for key in ("detA", "detB", "R1", "R2", "R3"):
        if key in out:
            res[key] = bounds(coef(out[key], 0))
    if all(f"d{a}" in out for a in _AXES):
        res["dX"] = [bounds(coef(out[f"d{a}"], 0)) for a in _AXES]
    return res


# --------------------------------------------------------------------------------------
# Everything about one trajectory
# --------------------------------------------------------------------------------------


def certify_trajectory(traj, width: float = DEFAULT_WIDTH, mode="+++",
                       robot: Orthoglide = ORTHOGLIDE, model=None,
                       scale: float = PAPER_SCALE, samples: int = 101,
                       max_nodes: int = 60000) -> TrajectoryCertificate:
    """All claims about one trajectory: path, extrema, means and projections.

    Parameters
    ----------
    traj : Circle or Segment, or one of ``"T1"`` … ``"T5"``
    width : float
        Relative width of the certified extrema and means (default 1e-6).
    samples : int
        Samples for the point and projection certificates (at most
        :data:`~orthoglide_cas.limits.MAX_CERTIFY_SAMPLES`).
    max_nodes : int
        Subdivision budget (subintervals of [0, T], at most 1e6); past it, claims become
        undecided.
    model : ErrorModel, three numbers or None
        As in :func:`certify_extrema`.  With k1 = k2 = k3 = 0 exactly, Eq. 15 vanishes
        identically: on a regular path the max and mean are proved to be exactly 0.

    Examples
    --------
    >>> cert = certify_trajectory("T3", width=1e-3, samples=5)
    >>> cert.all_proved, len(cert.claims)
    (True, 10)
    """
    if isinstance(traj, str):
        traj = paper_trajectory(traj)
    if not (isinstance(width, float | int) and 0 < width < 1):
        raise InputError(f"width must be a number in (0, 1), got {width!r}")
    samples = check_samples(samples, maximum=MAX_CERTIFY_SAMPLES)
    max_nodes = bounded_int(max_nodes, "max_nodes", 1, 10**6)
    start = time.perf_counter()
    path = _Path(traj, mode, robot, model, scale)
    tree = _Tree(path, max_nodes=max_nodes)
    claims = certify_path(traj, mode, robot, _tree=tree)
    claims += certify_extrema(traj, width, mode, robot, model, scale, path_claims=claims,
                              _tree=tree)
    if isinstance(traj, Circle):
        claims += projection_certificates(traj, samples, mode, robot)
    det_a = claims[1]
    if det_a.status == "disproved":
        sing = locate_parallel_singularity(traj, mode, robot, _tree=tree)
        if sing is not None:
            det_a.data["singular_configuration"] = sing
    inputs = {"mode": kin.mode_string(path.mode), "leg_length_mm": str(robot.l),
              "k": [str(v) for v in _model_k(model)], "scale": scale,
              "subintervals": tree.count}
    if isinstance(traj, Circle):
        inputs.update(center=list(traj.center), radius=traj.radius, plane=traj.plane,
                      duration=traj.duration)
    return TrajectoryCertificate(path.label, float(width), claims,
                                 time.perf_counter() - start, inputs)
