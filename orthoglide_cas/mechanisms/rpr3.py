"""The planar 3-RPR: three prismatic legs from base points ``A_i`` to a rigid triangle ``B_i``.

Pose ``X = (x, y, c, s)``: ``(x, y) = B_1`` and ``(c, s) = (cos φ, sin φ)`` the rotation of the
platform frame, with the relation ``c² + s² − 1`` (φ = atan2(s, c) is shown at the interface
only).  The platform point ``i`` has the coordinates ``d_i = (b_ix, b_iy)`` relative to ``B_1`` in
its own frame, so ``B_i = (x + c b_ix − s b_iy, y + s b_ix + c b_iy)``, and

.. math::

    F_i = \\rho_i^2 - \\lVert B_i - A_i \\rVert^2 ,

whose ``∂F_i/∂ρ_i = 2ρ_i`` makes the working mode ``+++`` the physical one (``ρ_i > 0``).

Exactness.  Given by its side lengths ``B1B2, B2B3, B3B1`` (the literature's 17.04, 16.54,
20.84 mm), the platform is put in the frame ``(B_1, B_1B_2)``: ``b_2 = (B1B2, 0)``,
``b_3 = (p, h)`` with ``p = (B1B2² + B3B1² − B2B3²)/(2 B1B2)`` rational and ``h = √(B3B1² − p²)``,
irrational here.  ``h`` stays exact: it is a :class:`~orthoglide_cas.mechanism.RealAlgebraic`
parameter (the root of ``u² − q`` in an integer interval).  The symbolic constraints keep the
symbol ``b3y``; the substituted ones carry the exact radical; the DKP's univariate below is
computed over ``ℚ(h)`` (``h² = q`` reduces it) and its norm over ℚ is at hand.  Why not a side
relation (``h`` as a fifth pose variable with ``h² − q``)?  It would double every solution
(``h = ±√q`` is the mirror platform), change the pose of every other stage, and put a
constant among the unknowns; an algebraic *parameter* changes nothing downstream.  A platform
given by rational points (``platform=...``) needs none of this.

The home joints at a rational home pose are ``√(rational in h)``: exact nested radicals, and
:class:`~orthoglide_cas.mechanism.Mechanism` checks the home exactly (a ball excluding 0, else
the minimal polynomial): stronger than a Krawczyk box, and the same check as for rational
mechanisms.

The DKP.  ``F_1 − F_2`` and ``F_1 − F_3`` are linear in ``(x, y)``: Cramer gives
``x = N_x/D, y = N_y/D`` (polynomials in ``c, s``), and ``F_1`` becomes
``G = N_x² + N_y² − ρ_1² D²``, of degree 6 in ``(c, s)``.  With ``t = tan(φ/2)``
(``c = (1 − t²)/(1 + t²)``, ``s = 2t/(1 + t²)``), ``(1 + t²)⁶ G`` is divisible by ``(1 + t²)³``
and leaves the classical sextic :func:`dkp_univariate` (its leading coefficient is ``G(−1, 0)``:
it vanishes exactly when φ = π is a solution).  Its real roots are counted exactly (isolated
through the norm over ℚ, each attributed to ``h`` or its conjugate in ball arithmetic); each
gives a pose, polished by Newton and Krawczyk-certified by :mod:`orthoglide_cas.kinematics.solvers`
(carried as the 3-RPR's closed forms, its fast route, since the generic route eliminates over
ℚ only).

Examples
--------
>>> from orthoglide_cas.mechanisms.rpr3 import RPR3
>>> RPR3.params["b3y"].coeffs
(-208982941167, 0, 806560000)
>>> from orthoglide_cas.kinematics import solvers
>>> sols = solvers.dkp_solutions(RPR3, [14.98, 15.38, 12.0])
>>> len(sols), all(s.proved for s in sols)
(6, True)
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction

import flint
import numpy as np
import sympy as sp

from orthoglide_cas.base.exceptions import InputError, WorkspaceError
from orthoglide_cas.base.numbers import exact_rational, show
from orthoglide_cas.mechanism import ClosedForms, Mechanism, RealAlgebraic

__all__ = ["make_3rpr", "RPR3", "LITERATURE_BASE", "LITERATURE_SIDES", "LITERATURE_JOINTS",
           "dkp_univariate",
           "Univariate", "phi", "field_real_roots", "field_norm"]

#: Innocenti & Parenti-Castelli's base points (mm).
LITERATURE_BASE = ((0, 0), ("15.91", 0), (0, 10))
#: Their platform sides B1B2, B2B3, B3B1 (mm).
LITERATURE_SIDES = ("17.04", "16.54", "20.84")
#: Their joints with six real assembly modes (mm).
LITERATURE_JOINTS = ("14.98", "15.38", "12")

_POSE = sp.symbols("x y c s", real=True)
_RHO = sp.symbols("rho1 rho2 rho3", real=True)
_T = sp.Symbol("t", real=True)
_BASE_NAMES = ("a1x", "a1y", "a2x", "a2y", "a3x", "a3y")
_PLATFORM_NAMES = ("b2x", "b2y", "b3x", "b3y")


def _points(value, key: str) -> list[tuple[sp.Rational, sp.Rational]]:
    if isinstance(value, str | bytes) or not isinstance(value, Sequence) or len(value) != 3:
        raise InputError(f"{key} must be three points (x, y), got {show(value)}")
    out = []
    for i, pt in enumerate(value):
        if isinstance(pt, str | bytes) or not isinstance(pt, Sequence) or len(pt) != 2:
            raise InputError(f"{key}[{i}] must be a point (x, y), got {show(pt)}")
        out.append(tuple(exact_rational(v, f"{key}[{i}]") for v in pt))
    return out


def _triangle(points, key: str) -> None:
    (x1, y1), (x2, y2), (x3, y3) = points
    if (x2 - x1) * (y3 - y1) - (x3 - x1) * (y2 - y1) == 0:
        raise InputError(f"{key}: the three points are collinear (a degenerate triangle)")


def _from_sides(sides) -> tuple:
    """``(b2x, b2y, b3x, b3y)`` from the sides B1B2, B2B3, B3B1, ``b3y`` algebraic if need be."""
    if isinstance(sides, str | bytes) or not isinstance(sides, Sequence) or len(sides) != 3:
        raise InputError(f"sides must be three lengths B1B2, B2B3, B3B1, got {show(sides)}")
    l12, l23, l31 = (exact_rational(v, f"sides[{i}]", positive=True)
                     for i, v in enumerate(sides))
    for a, b, c in ((l12, l23, l31), (l23, l31, l12), (l31, l12, l23)):
        if not a < b + c:
            raise InputError(f"sides {l12}, {l23}, {l31} violate the triangle inequality "
                             "(each side must be shorter than the other two together)")
    p = (l12**2 + l31**2 - l23**2) / (2 * l12)
    q = l31**2 - p**2
    root = sp.sqrt(q)
    if root.is_Rational:
        return l12, sp.Integer(0), p, root
    k = math.isqrt(int(sp.floor(q)))  # k² ≤ q < (k + 1)², q not a square: √q in (k, k + 1)
    return l12, sp.Integer(0), p, RealAlgebraic.sqrt(q, k, k + 1)


def _constraints(P: dict) -> list[sp.Expr]:
    x, y, c, s = _POSE
    d = [(0, 0), (P["b2x"], P["b2y"]), (P["b3x"], P["b3y"])]
    out = []
    for i in range(3):
        u, v = d[i]
        bx, by = x + c * u - s * v, y + s * u + c * v
        ax, ay = P[_BASE_NAMES[2 * i]], P[_BASE_NAMES[2 * i + 1]]
        out.append(_RHO[i] ** 2 - (bx - ax) ** 2 - (by - ay) ** 2)
    return out


def _unit(t) -> tuple[sp.Rational, sp.Rational]:
    t = sp.Rational(t)
    return (1 - t**2) / (1 + t**2), 2 * t / (1 + t**2)


def make_3rpr(base=LITERATURE_BASE, platform=None, sides=None, *, home_pose=None,
              name: str = "3rpr") -> Mechanism:
    """A planar 3-RPR with base points ``base`` and a platform by its points or its sides.

    Parameters
    ----------
    base : three points (x, y)
        ``A_1, A_2, A_3`` (exact rationals, mm; default the literature's).
    platform : three points (x, y), optional
        ``B_1, B_2, B_3`` in the platform's own frame (exact rationals); the pose is then
        ``B_1``'s position and the rotation of that frame.
    sides : three lengths, optional
        ``B1B2, B2B3, B3B1`` (exact, positive, a strict triangle); the platform frame is
        ``(B_1, B_1B_2)``, so φ is the angle of ``B_1B_2``.  Default (neither given): the
        literature's sides.
    home_pose : (x, y, c, s), optional
        A rational home pose on the unit circle (default ``(14.92, −1.34)``, ``t = tan(φ/2)
        = 11/20``: near an assembly mode at ρ = (14.98, 15.38, 12)); the home joints are its
        exact ``+++`` IKP.
    name : str
        The mechanism's name.

    Returns
    -------
    Mechanism
        Joints ``rho1..3``, pose ``(x, y, c, s)`` with the angle pair ``(c, s)``.

    Raises
    ------
    InputError
        One line: a degenerate or non-triangle platform, a bad point, a home off the circle.

    Examples
    --------
    >>> right = make_3rpr(platform=[(0, 0), (3, 0), (0, 4)], home_pose=(5, 5, 1, 0))
    >>> right.params["b3y"], right.home_joints
    (4, (5*sqrt(2), sqrt(875681)/100, sqrt(26)))
    >>> make_3rpr(sides=(1, 2, 4))
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.exceptions.InputError: sides 1, 2, 4 violate the triangle inequality (each
    side must be shorter than the other two together)
    """
    A = _points(base, "base")
    _triangle(A, "base")
    if platform is not None and sides is not None:
        raise InputError("give the platform by its points or by its sides, not both")
    if platform is not None:
        Bp = _points(platform, "platform")
        _triangle(Bp, "platform")
        b = (Bp[1][0] - Bp[0][0], Bp[1][1] - Bp[0][1], Bp[2][0] - Bp[0][0], Bp[2][1] - Bp[0][1])
    else:
        b = _from_sides(LITERATURE_SIDES if sides is None else sides)
    params = dict(zip(_BASE_NAMES, [v for pt in A for v in pt], strict=True))
    params.update(zip(_PLATFORM_NAMES, b, strict=True))
    syms = {n: sp.Symbol(n, real=True) for n in params}
    cons = _constraints(syms)
    if home_pose is None:
        home_pose = ("1492/100", "-134/100", *_unit("11/20"))
    if isinstance(home_pose, str | bytes) or not isinstance(home_pose, Sequence) \
            or len(home_pose) != 4:
        raise InputError(f"home_pose must be (x, y, c, s), got {show(home_pose)}")
    hp = [exact_rational(v, "home_pose") for v in home_pose]
    if hp[2] ** 2 + hp[3] ** 2 != 1:
        raise InputError(f"home_pose: c^2 + s^2 must be 1, got {hp[2] ** 2 + hp[3] ** 2}")
    values = {syms[n]: v.value if isinstance(v, RealAlgebraic) else v for n, v in params.items()}
    point = {**values, **dict(zip(_POSE, hp, strict=True))}
    home = {s.name: v for s, v in zip(_POSE, hp, strict=True)}
    for i, f in enumerate(cons):
        sq = sp.expand(_RHO[i] ** 2 - f.xreplace(point))
        home[_RHO[i].name] = sp.sqrt(sq)
    return Mechanism(name=name, joints=_RHO, pose=_POSE, constraints=cons, params=params,
                     home=home, relations=[_POSE[2] ** 2 + _POSE[3] ** 2 - 1],
                     closed_forms=ClosedForms(ikp=_closed_ikp, dkp=_closed_dkp))


def phi(X) -> np.ndarray:
    """φ = atan2(s, c) in (−π, π] from poses ``(x, y, c, s)`` (coordinates first).

    Parameters
    ----------
    X : array_like, shape (4, ...)
        Poses ``(x, y, c, s)``.

    Returns
    -------
    numpy.ndarray, shape (...)
        φ, rad.

    Examples
    --------
    >>> float(phi([0.0, 0.0, -1.0, -0.0]))
    3.141592653589793
    """
    X = np.asarray(X, dtype=float)
    out = np.arctan2(X[3], X[2])
    return np.where(out <= -np.pi, out + 2 * np.pi, out)


# ----------------------------------------------------------------------------------------
# the univariate of the DKP
# ----------------------------------------------------------------------------------------

@dataclass(frozen=True)
class Univariate:
    """The DKP's univariate in ``t = tan(φ/2)``, over ``ℚ(h)`` (or ℚ).

    Attributes
    ----------
    poly : sympy.Expr
        Polynomial in ``t`` (and the joints when symbolic), coefficients in ``ℚ[h]`` reduced
        modulo the minimal polynomial of the algebraic parameter ``h`` (if any).
    t : sympy.Symbol
    algebraic : tuple
        ``(symbol, RealAlgebraic)`` of the parameter kept as a symbol, or ``None``.
    norm : sympy.Expr
        ``Res_h(poly, minpoly(h))`` over ℚ (``poly`` itself when there is no ``h``).
    mechanism : Mechanism
        The mechanism it came from.
    """

    poly: sp.Expr
    t: sp.Symbol
    algebraic: tuple | None
    norm: sp.Expr
    mechanism: Mechanism | None = None

    @property
    def field(self) -> str:
        """``"Q"`` or ``"Q(h)"`` with ``h`` the root named by its minimal polynomial."""
        if self.algebraic is None:
            return "Q"
        s, alg = self.algebraic
        return alg.field(s)

    @property
    def degree(self) -> int:
        return int(sp.Poly(self.poly, self.t).degree())

    @property
    def terms(self) -> int:
        gens = sorted(self.poly.free_symbols, key=lambda v: v.name)
        return len(sp.Poly(self.poly, *gens).terms())

    def factors(self) -> list[tuple[sp.Expr, int]]:
        """Irreducible factors over the field (``ℚ(h)`` through sympy's algebraic extension).

        Examples
        --------
        >>> from orthoglide_cas.mechanisms.rpr3 import RPR3
        >>> u = dkp_univariate(RPR3, [14.98, 15.38, 12])
        >>> [sp.Poly(f, u.t).degree() for f, m in u.factors()]
        [6]
        """
        if self.algebraic is None:
            _c, facs = sp.factor_list(self.poly, self.t)
            return [(f, m) for f, m in facs if f.has(self.t)]
        s, alg = self.algebraic
        value = alg.value
        expr = sp.expand(self.poly.xreplace({s: value}))
        if value.is_Rational or not isinstance(value, sp.Pow | sp.Mul | sp.Add):
            _c, facs = sp.factor_list(expr, self.t)
        else:
            _c, facs = sp.factor_list(expr, self.t, extension=value)
        return [(f, m) for f, m in facs if f.has(self.t)]

    def norm_factors(self) -> list[tuple[sp.Expr, int]]:
        """Irreducible factors of the norm over ℚ."""
        _c, facs = sp.factor_list(self.norm, self.t)
        return [(f, m) for f, m in facs if f.has(self.t)]

    def real_roots(self) -> list[flint.arb]:
        """The real roots of ``poly`` (joints numeric), each an ``arb`` ball, counted exactly.

        The norm's square-free part is isolated by ``fmpz_poly.complex_roots`` (a real root
        has an exactly zero imaginary part); a root belongs to ``poly`` when every conjugate
        ``poly(t, h')`` (``h' ≠ h``) excludes 0 on it, and not when ``poly(t, h)`` does; the
        precision is doubled until each is decided (:func:`field_real_roots`).

        Examples
        --------
        >>> from orthoglide_cas.mechanisms.rpr3 import RPR3
        >>> len(dkp_univariate(RPR3, [14.98, 15.38, 12]).real_roots())
        6
        """
        if set(self.poly.free_symbols) - {self.t} - (
                {self.algebraic[0]} if self.algebraic else set()):
            raise InputError("real_roots needs numeric joints")
        norm = sp.Poly(self.norm, self.t)
        coeffs = [int(c) for c in reversed(norm.clear_denoms()[1].all_coeffs())]
        if self.algebraic is None:
            terms = {(int(i), 0): c for (i,), c in sp.Poly(self.poly, self.t).terms()}
            return field_real_roots(terms, None, flint.fmpz_poly(coeffs))
        s, alg = self.algebraic
        terms = {(int(i), int(j)): c for (i, j), c in sp.Poly(self.poly, self.t, s).terms()}
        return field_real_roots(terms, alg, flint.fmpz_poly(coeffs))


def _fmpq(value) -> flint.fmpq:
    """An exact rational (int, Fraction, sympy Rational, fmpq) as an ``fmpq``."""
    if isinstance(value, flint.fmpq):
        return value
    if isinstance(value, int | flint.fmpz):
        return flint.fmpq(value)
    if isinstance(value, Fraction):
        return flint.fmpq(value.numerator, value.denominator)
    p, q = getattr(value, "p", None), getattr(value, "q", None)
    if p is None or q is None:
        raise InputError(f"not an exact rational coefficient: {show(value)}")
    return flint.fmpq(int(p), int(q))


def field_norm(terms, algebraic: RealAlgebraic | None) -> flint.fmpz_poly:
    """``Res_h(P, minpoly(h))`` of ``P(u) = Σ c_ij u^i h^j``: a polynomial over ℤ in ``u``.

    Its roots are the roots of ``P`` and of its conjugates (``h`` replaced by the other roots of
    the minimal polynomial); without ``h`` it is ``P`` with its denominators cleared.

    Parameters
    ----------
    terms : mapping of (int, int) to rational
        ``(i, j) → c_ij``, the coefficients of ``u^i h^j``.
    algebraic : RealAlgebraic or None
        ``h`` (its minimal polynomial); None when no term has a power of ``h``.

    Returns
    -------
    flint.fmpz_poly
        The norm in ``u``, integer coefficients.

    Examples
    --------
    >>> h = RealAlgebraic.sqrt(2, 1, 2)
    >>> field_norm({(1, 0): 1, (0, 1): -1}, h)   # u - h: the norm u^2 - 2
    x^2 + (-2)
    """
    items = {(int(i), int(j)): _fmpq(c) for (i, j), c in dict(terms).items()}
    items = {k: c for k, c in items.items() if c != 0}
    if not items:
        raise InputError("the zero polynomial has no finite set of roots")
    den = 1
    for c in items.values():
        den = den * int(c.q) // math.gcd(den, int(c.q))
    ints = {k: int(c.p) * (den // int(c.q)) for k, c in items.items()}
    if algebraic is None or all(j == 0 for _i, j in ints):
        if any(j for _i, j in ints):
            raise InputError("a coefficient has a power of h but no algebraic number is given")
        deg = max(i for i, _j in ints)
        coeffs = [0] * (deg + 1)
        for (i, _j), c in ints.items():
            coeffs[i] += c
        return flint.fmpz_poly(coeffs)
    ctx = flint.fmpz_mpoly_ctx.get(("u", "h"), "lex")
    P = ctx.from_dict(ints)
    m = ctx.from_dict({(0, k): int(c) for k, c in enumerate(algebraic.coeffs) if c})
    N = P.resultant(m, "h")
    deg = max((e[0] for e in N.monoms()), default=0)
    coeffs = [0] * (deg + 1)
    for (i, _j), c in N.to_dict().items():
        coeffs[i] += int(c)
    return flint.fmpz_poly(coeffs)


def field_real_roots(terms, algebraic: RealAlgebraic | None = None,
                     norm: flint.fmpz_poly | None = None, *, bits: int = 128) -> list[flint.arb]:
    """The distinct real roots of ``P(u) = Σ c_ij u^i h^j`` over ℚ or ℚ(h), exactly isolated.

    The norm over ℚ (:func:`field_norm`, or ``norm`` when given: any non-zero multiple of
    it in ℤ[u]) is made square-free and isolated by ``fmpz_poly.complex_roots`` (a real root
    has an exactly zero imaginary part).  Over ℚ(h) each real root is attributed: it is a
    root of ``P`` when ``P(u, h')`` excludes 0 on it for every conjugate ``h' ≠ h``, and it
    is not when ``P(u, h)`` excludes 0; the precision is doubled (from ``bits``, 8 times)
    until every root is decided.  The count does not depend on ``bits`` (the isolation is
    exact at any precision); the balls' width does.

    Parameters
    ----------
    terms : mapping ``(i, j) -> rational``
        The coefficient of ``u^i h^j`` (exact: int, Fraction, sympy Rational or fmpq).
    algebraic : RealAlgebraic, optional
        ``h``; None over ℚ (then every ``j`` is 0).
    norm : fmpz_poly, optional
        The norm, when already at hand.
    bits : int
        The starting precision (128; 32 is enough, and ~5 times faster, to count roots).

    Returns
    -------
    list of flint.arb
        The real roots, sorted, each once; balls of radius below ``2^-100`` or so.

    Raises
    ------
    InputError
        The zero polynomial.
    WorkspaceError
        A root shared with a conjugate (``P`` and ``P(u, h')`` vanish together): not decided.

    Examples
    --------
    >>> h = RealAlgebraic.sqrt(2, 1, 2)
    >>> [float(r.mid()) for r in field_real_roots({(2, 0): 1, (0, 1): -1}, h)]  # u^2 = h
    [-1.189207115002721, 1.189207115002721]
    >>> len(field_real_roots({(2, 0): 1, (0, 1): 1}, h))   # u^2 = -h: none
    0
    """
    if norm is None:
        norm = field_norm(terms, algebraic)
    if norm.is_zero():
        raise InputError("the zero polynomial has no finite set of roots")
    if norm.degree() < 1:
        return []
    p = norm // norm.gcd(norm.derivative())
    items = [((int(i), int(j)), _fmpq(c)) for (i, j), c in dict(terms).items()]
    saved = flint.ctx.prec
    bits = max(16, int(bits))
    try:
        for _ in range(8):
            flint.ctx.prec = bits
            decided = _attribute(p, items, algebraic)
            if decided is not None:
                return decided
            bits *= 2
    finally:
        flint.ctx.prec = saved
    raise WorkspaceError("real roots could not be attributed to h (a root shared with a "
                         "conjugate)")  # pragma: no cover


def _attribute(p, items, algebraic) -> list | None:
    """The real roots of ``p`` that are roots of the polynomial ``items``; None: undecided."""
    reals = sorted((r.real for r, _m in p.complex_roots() if r.imag.is_zero()),
                   key=lambda b: float(b.mid()))
    if algebraic is None:
        return reals
    here = algebraic.ball()
    conj = [r for r, _m in flint.fmpz_poly(list(algebraic.coeffs)).complex_roots()]
    others = [r for r in conj if not (r.imag.is_zero() and r.real.overlaps(here))]
    if len(others) != len(conj) - 1:
        return None
    deg_u = max(i for (i, _j), _c in items)

    def value(tb, hb):
        coeffs = [flint.acb(0)] * (deg_u + 1)
        for (i, j), c in items:
            power = flint.acb(1)
            for _ in range(j):
                power = power * hb
            coeffs[i] = coeffs[i] + flint.acb(c) * power
        total = flint.acb(0)
        for c in reversed(coeffs):  # Horner: no ball ** n (nan around 0)
            total = total * tb + c
        return total

    out = []
    for tb in reals:
        t = flint.acb(tb)
        if not value(t, flint.acb(here)).contains(0):
            continue
        if all(not value(t, h).contains(0) for h in others):
            out.append(tb)
        else:
            return None
    return out


def _sextic(mech: Mechanism, rho=None):
    """``(poly, algebraic)``: the sextic of :func:`dkp_univariate`, before attribution."""
    x, y, c, s = mech.pose
    alg = mech.algebraic_params
    if len(alg) > 1:
        raise InputError(f"{mech.name}: the univariate handles one algebraic parameter, got "
                         f"{len(alg)}")
    rational = {k: v for k, v in mech.param_values.items() if k not in alg}
    sub = dict(rational)
    if rho is not None:
        sub.update(zip(mech.joints, rho, strict=True))
    F = [sp.expand(f.xreplace(sub)) for f in mech.constraints]
    lin = [sp.expand(F[0] - F[i]) for i in (1, 2)]
    rows = []
    for e in lin:
        pe = sp.Poly(e, x, y)
        if pe.total_degree() > 1:
            raise InputError(f"{mech.name}: F1 - Fi is not linear in (x, y); the 3-RPR "
                             "univariate does not apply")
        rows.append((pe.coeff_monomial(x), pe.coeff_monomial(y), -pe.coeff_monomial(1)))
    (a11, a12, b1), (a21, a22, b2) = rows
    D = sp.expand(a11 * a22 - a12 * a21)
    Nx = sp.expand(b1 * a22 - a12 * b2)
    Ny = sp.expand(a11 * b2 - b1 * a21)
    # D² F_1(N_x/D, N_y/D): F_1 is quadratic in (x, y)
    f1 = sp.Poly(F[0], x, y)
    G = sp.Poly(-sp.expand(sum(co * Nx**i * Ny**j * D ** (2 - i - j)
                               for (i, j), co in f1.terms())), c, s)
    deg = 6
    t = _T
    w, cw, sw = 1 + t**2, 1 - t**2, 2 * t
    num = sp.expand(sum(co * cw**i * sw**j * w**(deg - i - j) for (i, j), co in G.terms()))
    quo, rem = sp.div(num, w**3, t)
    if sp.expand(rem) != 0:  # pragma: no cover - an identity of rotations
        raise InputError("internal: the numerator is not divisible by (1 + t^2)^3")
    poly = sp.expand(quo)
    algebraic = None
    if alg:
        (h, ra), = alg.items()
        poly = sp.expand(sp.rem(poly, ra.minpoly(h), h)) if poly.has(h) else poly
        algebraic = (h, ra)
    gens = sorted(poly.free_symbols, key=lambda v: v.name)
    if gens:  # primitive, integer coefficients, positive leading one
        prim = sp.Poly(poly, *gens).clear_denoms()[1].primitive()[1]
        poly = prim.as_expr() * (1 if prim.LC() > 0 else -1)
    return poly, algebraic


def dkp_univariate(mech: Mechanism, rho=None) -> Univariate:
    """The DKP of a 3-RPR as one polynomial in ``t = tan(φ/2)``: the classical sextic.

    Parameters
    ----------
    mech : Mechanism
        A 3-RPR (:func:`make_3rpr`), or any mechanism with its equation structure.
    rho : three numbers, optional
        The joints, exact (floats as their shortest decimal); symbolic when omitted.

    Returns
    -------
    Univariate
        Over ``ℚ(h)`` when the platform has an algebraic coordinate ``h``; its real roots
        (:meth:`Univariate.real_roots`) are the real assembly modes with φ ≠ π.

    Examples
    --------
    >>> from orthoglide_cas.mechanisms.rpr3 import RPR3
    >>> u = dkp_univariate(RPR3, [14.98, 15.38, 12])
    >>> u.degree, u.terms, u.field.split(",")[0]
    (6, 14, 'Q(b3y)')
    """
    if rho is not None:
        if isinstance(rho, str | bytes) or not isinstance(rho, Sequence | np.ndarray) \
                or len(rho) != 3:
            raise InputError(f"rho must be three joint values, got {show(rho)}")
        rho = [exact_rational(v, f"rho[{i}]") for i, v in enumerate(rho)]
    poly, algebraic = _sextic(mech, rho)
    if algebraic is None:
        norm = poly
    else:
        h, ra = algebraic
        norm = sp.expand(sp.resultant(poly, ra.minpoly(h), h)) if poly.has(h) else poly
    return Univariate(poly, _T, algebraic, norm, mech)


# ----------------------------------------------------------------------------------------
# fast routes for the solvers
# ----------------------------------------------------------------------------------------

def _closed_ikp(mech: Mechanism, X) -> dict[str, np.ndarray]:
    """Every IKP branch: ``ρ_i = ±|B_i − A_i|`` (labels: signs of ``∂F_i/∂ρ_i = 2ρ_i``)."""
    X = np.asarray(X, dtype=float)
    zero = np.zeros((3,) + X.shape[1:])
    d2 = -mech.constraint_values(X, zero)
    r = np.sqrt(np.where(d2 >= 0, d2, np.nan))
    out = {}
    for k in range(8):
        signs = [1 - 2 * ((k >> (2 - i)) & 1) for i in range(3)]
        label = "".join("+" if v > 0 else "-" for v in signs)
        out[label] = np.stack([signs[i] * r[i] for i in range(3)])
    return out


def _pose_from_t(mech: Mechanism, rho: np.ndarray, c: float, s: float) -> np.ndarray:
    """``(x, y)`` by the linear equations ``F_1 − F_i``, then Newton on the whole system."""
    X0 = np.array([0.0, 0.0, c, s])
    zero = mech.constraint_values(X0, rho)
    A = mech.jacobian_a(X0, rho)
    lin = np.array([A[0, :2] - A[1, :2], A[0, :2] - A[2, :2]])
    rhs = -np.array([zero[0] - zero[1], zero[0] - zero[2]])
    try:
        xy = np.linalg.solve(lin, rhs)
    except np.linalg.LinAlgError:
        xy = np.zeros(2)
    X = np.array([xy[0], xy[1], c, s])
    for _ in range(8):
        res = np.concatenate([mech.constraint_values(X, rho), [X[2] ** 2 + X[3] ** 2 - 1]])
        J = mech.jacobian_a_square(X, rho)
        try:
            step = np.linalg.solve(J, res)
        except np.linalg.LinAlgError:
            break
        X = X - step
        if np.max(np.abs(step)) <= 1e-16 * max(1.0, float(np.max(np.abs(X)))):
            break
    return X


def _closed_dkp(mech: Mechanism, rho) -> dict[str, np.ndarray]:
    """Every real assembly mode at one joint vector, keyed ``"1"``, ``"2"``...: the real roots
    of the sextic (joints as the exact binary numbers the floats are), then the pose."""
    rho = np.asarray(rho, dtype=float)
    if rho.ndim != 1:
        raise InputError(f"{mech.name}: the DKP takes one joint vector at a time (got shape "
                         f"{rho.shape}); use solvers.dkp_solutions per point or solvers.track")
    exact = [sp.Rational(*Fraction(float(v)).as_integer_ratio()) for v in rho]
    poly, algebraic = _sextic(mech, exact)
    norm = poly if algebraic is None or not poly.has(algebraic[0]) else sp.expand(
        sp.resultant(poly, algebraic[1].minpoly(algebraic[0]), algebraic[0]))
    uni = Univariate(poly, _T, algebraic, norm)
    out = {}
    for k, tb in enumerate(uni.real_roots()):
        t = float(tb.mid())
        out[str(k + 1)] = _pose_from_t(mech, rho, (1 - t * t) / (1 + t * t), 2 * t / (1 + t * t))
    lead = sp.Poly(poly, _T).coeff_monomial(_T**6) if poly.has(_T) else poly
    if algebraic is not None:
        lead = sp.expand(lead.xreplace({algebraic[0]: algebraic[1].value}))
    if sp.Poly(poly, _T).degree() < 6 or lead == 0:
        X = _pose_from_t(mech, rho, -1.0, 0.0)  # φ = π, the root at t = ∞
        if np.max(np.abs(mech.constraint_values(X, rho))) < 1e-6 * max(1.0, float(
                np.max(np.abs(rho))) ** 2):
            out[str(len(out) + 1)] = X
    return out


#: The literature's 3-RPR (Innocenti & Parenti-Castelli; Chablat & Wenger): six real assembly
#: modes at ρ = (14.98, 15.38, 12).  Built on first use (its exact Jacobians over ℚ(h) take
#: about 0.15 s), so that importing the package does not pay for it.
RPR3: Mechanism


def __getattr__(name: str):
    if name == "RPR3":
        globals()["RPR3"] = mech = make_3rpr()
        return mech
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
