"""Circles and segments as rational curves ``u ↦ N(u) / W(u)``, and exact real roots on them.

The helpers shared by the exact feasibility decisions (:mod:`._orthoglide` for the
Orthoglide, :mod:`._mechanism` for any mechanism).  A circle or segment with rational data,
in a pose space of any dimension, is the image of the projective line under

* a circle: the half-angle substitution ``u = tan(θ/2)`` (``u = ∞`` is ``θ = π``);
* a segment ``a + σ (b - a)``: ``σ = u² / (1 + u²)`` (``u = ∞`` is the end ``b``),

with integer numerators ``N_k`` of degree ≤ 2 and ``W = D (1 + u²) > 0``.  A polynomial
``G(X)`` of degree ``d`` pulled back along the path is the integer polynomial
``P(u) = W^d G(N / W)`` (:func:`pullback`), of the sign of ``G(X(u))``; its real roots are
isolated exactly by python-flint (:func:`real_roots`: ``fmpz_poly.complex_roots`` returns real
roots with an exactly zero imaginary part), the point at infinity having multiplicity
``2d - deg P``, and refined by exact bisection (:meth:`Root.refine`).

Examples
--------
>>> from orthoglide_cas.path.trajectory import Circle
>>> path = conic_path(Circle((0, 0), radius=5, plane=(0, 1)), ())
>>> [str(n) for n in path.numerators], path.scale
(['10*x', '(-5)*x^2 + 5'], 1)
>>> [(r.a, r.b) for r in real_roots(path.numerators[0], 2)]   # x = 0 at u = 0 and u = oo
[(Fraction(0, 1), Fraction(0, 1)), (None, None)]
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction

import flint
from flint import arb, fmpq, fmpz_poly

from orthoglide_cas.base.numbers import binary_fraction
from orthoglide_cas.path._curves import Circle, Segment

__all__ = ["ConicPath", "Root", "conic_path", "exact_data", "coeff",
           "inverse_quintic", "sign_at", "real_roots", "pullback", "point_balls", "arb_fraction"]


@dataclass(frozen=True)
class ConicPath:
    """``X(u) = N(u) / (D (1 + u²))``, integers; constants ``c`` enter as ``C (1 + u²)``."""

    numerators: tuple[fmpz_poly, ...]
    scale: int  # D
    kind: str  # "circle" or "segment"
    duration: float

    @property
    def bits(self) -> int:
        """The size of the data: the most bits of the common denominator D or of any integer
        coefficient of the numerators (root isolation slows down with both)."""
        coeffs = (int(c) for n in self.numerators for c in n.coeffs())
        return max([self.scale.bit_length(), *(abs(c).bit_length() for c in coeffs)])

    @property
    def w(self) -> fmpz_poly:
        return fmpz_poly([1, 0, 1])

    def constant(self, value: Fraction) -> fmpz_poly:
        """The numerator of a constant: ``value = C / D`` times ``1 + u²``."""
        scaled = value * self.scale
        if scaled.denominator != 1:
            raise ValueError("constant not on the path's common denominator")
        return int(scaled) * self.w

    def at_infinity(self) -> tuple[Fraction, ...]:
        """The point ``u = ∞`` (leading coefficients of degree 2 over D)."""
        return tuple(Fraction(coeff(n, 2), self.scale) for n in self.numerators)

    def at(self, u: Fraction | None) -> tuple[Fraction, ...]:
        """The exact point ``X(u)`` (``None`` is ``u = ∞``)."""
        if u is None:
            return self.at_infinity()
        q = fmpq(u.numerator, u.denominator)
        w = (1 + u * u) * self.scale
        out = []
        for n in self.numerators:
            v = n(q)
            out.append(Fraction(int(v.p), int(v.q)) / w)
        return tuple(out)

    def time_of(self, u: Fraction | None) -> float:
        """The time (s) at which the path passes ``X(u)`` (``None`` is ``u = ∞``)."""
        if self.kind == "circle":
            theta = math.pi if u is None else 2.0 * math.atan(float(u))
            s = (theta / (2.0 * math.pi)) % 1.0
        else:
            s = 1.0 if u is None else float(u * u / (1 + u * u))
        return self.duration * inverse_quintic(s)


def coeff(p: fmpz_poly, k: int) -> int:
    """The coefficient of ``u^k`` of ``p`` (0 past its degree)."""
    coeffs = p.coeffs()
    return int(coeffs[k]) if k < len(coeffs) else 0


def inverse_quintic(s: float) -> float:
    """τ in [0, 1] with 10τ³ - 15τ⁴ + 6τ⁵ = s (monotone; bisection to double precision).

    Examples
    --------
    >>> inverse_quintic(0.5)
    0.5
    """
    lo, hi = 0.0, 1.0
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if mid**3 * (10 - 15 * mid + 6 * mid * mid) < s:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def exact_data(traj, exact=None) -> dict:
    """The exact data of a Circle (``center``, ``radius``) or Segment (``start``, ``end``).

    Each float is read as the binary fraction it is; then ``exact(point, fixed)`` is applied
    to each point (``fixed``: the coordinates the path keeps constant), if given — how a
    mechanism puts an angle pair that floats hold only near the unit circle exactly on it
    (:func:`orthoglide_cas.mechanism.angles.exact_point`).

    Parameters
    ----------
    traj : Circle or Segment
        The path.
    exact : callable, optional
        ``exact(point, fixed) -> point``, a list of fractions and the set of the coordinate
        indices the path keeps constant; default the binary fractions as they are.

    Returns
    -------
    dict
        ``{"center": [Fraction, ...], "radius": Fraction}`` for a circle,
        ``{"start": [...], "end": [...]}`` for a segment.

    Examples
    --------
    >>> from orthoglide_cas.path.trajectory import Circle, Segment
    >>> exact_data(Circle((0.5, 0, 1), radius=0.1))["radius"]
    Fraction(3602879701896397, 36028797018963968)
    >>> exact_data(Segment((0, 0, 0), (1.5, 0, 0)))["end"]
    [Fraction(3, 2), Fraction(0, 1), Fraction(0, 1)]
    """
    if isinstance(traj, Circle):
        center = [binary_fraction(c) for c in traj.center]
        if exact is not None:
            center = exact(center, set(traj.fixed_axes))
        return {"center": center, "radius": binary_fraction(traj.radius)}
    start = [binary_fraction(v) for v in traj.start]
    end = [binary_fraction(v) for v in traj.end]
    if exact is not None:
        fixed = {k for k, (a, b) in enumerate(zip(start, end, strict=True)) if a == b}
        start, end = exact(start, fixed), exact(end, fixed)
    return {"start": start, "end": end}


def conic_path(traj, extra: tuple[Fraction, ...], exact=None) -> ConicPath | None:
    """The rational parametrisation of a Circle or Segment (None for other paths); ``extra``
    are constants that must share the path's common denominator (``l``, bounds); ``exact``
    as in :func:`exact_data`."""
    if not isinstance(traj, Circle | Segment):
        return None
    data = exact_data(traj, exact)
    if isinstance(traj, Circle):
        (i, j), fixed = traj.axes, traj.fixed_axes
        center, r = data["center"], data["radius"]
        values = [*center, r, *extra]
        scale = math.lcm(*(v.denominator for v in values))
        c = [int(v * scale) for v in center]
        rs = int(r * scale)
        nums: list = [None] * len(center)
        # x_i = c_i + r 2u/(1+u²), x_j = c_j + r (1-u²)/(1+u²), x_k = c_k
        nums[i] = fmpz_poly([c[i], 2 * rs, c[i]])
        nums[j] = fmpz_poly([c[j] + rs, 0, c[j] - rs])
        for k in fixed:
            nums[k] = fmpz_poly([c[k], 0, c[k]])
        return ConicPath(tuple(nums), scale, "circle", float(traj.duration))
    if isinstance(traj, Segment):
        a, b = data["start"], data["end"]
        scale = math.lcm(*(v.denominator for v in (*a, *b, *extra)))
        # a (1 - σ) + b σ with σ = u²/(1+u²): (a + b u²) / (1 + u²)
        nums = tuple(fmpz_poly([int(p * scale), 0, int(q * scale)])
                     for p, q in zip(a, b, strict=True))
        return ConicPath(nums, scale, "segment", float(traj.duration))
    return None


@dataclass(frozen=True)
class Root:
    """A real zero of ``P``: a simple zero of the square-free factor ``q`` in ``[a, b]``
    (``q`` None: the point at infinity), with its multiplicity in ``P``."""

    a: Fraction | None
    b: Fraction | None
    multiplicity: int
    q: fmpz_poly | None

    def refine(self, bits: int) -> Root:
        """Bisect (exact signs of ``q``) until ``b - a <= 2^-bits`` (relative for large u)."""
        if self.q is None:
            return self
        a, b, q = self.a, self.b, self.q
        target = Fraction(1, 2**bits) * max(1, abs(a), abs(b))
        qa = sign_at(q, a)
        if qa == 0:
            return Root(a, a, self.multiplicity, q)
        if sign_at(q, b) == 0:
            return Root(b, b, self.multiplicity, q)
        while b - a > target:
            mid = (a + b) / 2
            qm = sign_at(q, mid)
            if qm == 0:
                return Root(mid, mid, self.multiplicity, q)
            if qm == qa:
                a = mid
            else:
                b = mid
        return Root(a, b, self.multiplicity, q)

    @property
    def point(self) -> Fraction | None:
        return None if self.a is None else (self.a + self.b) / 2


def sign_at(p: fmpz_poly, u: Fraction) -> int:
    """The exact sign of ``p(u)``."""
    value = p(fmpq(u.numerator, u.denominator))
    return (value > 0) - (value < 0)


def arb_fraction(ball) -> tuple[Fraction, Fraction]:
    """The ends of an ``arb`` ball as exact Fractions (its radius' rounding included)."""
    def exact(x) -> Fraction:
        man, exp = x.mid().man_exp()
        man, exp = int(man), int(exp)
        return Fraction(man * 2**exp) if exp >= 0 else Fraction(man, 2**-exp)

    return exact(ball.lower()), exact(ball.upper())


def real_roots(p: fmpz_poly, degree: int) -> list[Root]:
    """The distinct real zeros of ``p`` on the projective line; ``degree`` is the
    homogeneous degree (the multiplicity at infinity is ``degree - deg p``)."""
    roots: list[Root] = []
    if p.degree() > 0:
        _, factors = p.factor_squarefree()
        for q, mult in factors:
            if q.degree() <= 0:
                continue
            for root, _ in q.complex_roots():
                if root.imag.is_zero():
                    a, b = arb_fraction(root.real)
                    roots.append(Root(a, b, int(mult), q))
    if degree - max(p.degree(), 0) > 0:
        roots.append(Root(None, None, degree - max(p.degree(), 0), None))
    return roots


def pullback(terms, values: tuple[fmpz_poly, ...]) -> fmpz_poly:
    """``H(values)`` for a homogeneous ``H`` given as ``((exponents, coefficient), ...)``."""
    powers = [[fmpz_poly(1)] for _ in values]
    total = fmpz_poly(0)
    for exps, coef in terms:
        term = fmpz_poly(coef)
        for n, e in enumerate(exps):
            while len(powers[n]) <= e:
                powers[n].append(powers[n][-1] * values[n])
            if e:
                term = term * powers[n][e]
        total += term
    return total


def point_balls(path: ConicPath, root: Root, prec: int) -> list[arb]:
    """Balls (at ``prec`` bits) holding ``X(u)`` for every ``u`` in the root's interval."""
    old = flint.ctx.prec
    flint.ctx.prec = prec
    try:
        if root.a is None:
            return [arb(fmpq(v.numerator, v.denominator)) for v in path.at_infinity()]
        a, b = root.a, root.b
        mid, rad = (a + b) / 2, (b - a) / 2
        u = arb(fmpq(mid.numerator, mid.denominator), float(rad) * (1 + 2.0**-40))
        if rad and float(rad) == 0.0:  # underflow: widen to a safe float radius
            u = arb(fmpq(mid.numerator, mid.denominator), 2.0**-1000)
        w = (1 + u * u) * path.scale
        return [n(u) / w for n in path.numerators]
    finally:
        flint.ctx.prec = old
