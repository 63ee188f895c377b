"""Exact sympy expressions of the kinematics, derived from the constraints F(ρ, X).

These are the expressions that :mod:`orthoglide_cas.kinematics` evaluates, that the tests
check against the numeric code, and that :mod:`orthoglide_cas.codegen` prints.  Nothing here is
copied from the paper: the direct kinematics come from a lex Gröbner basis of F, the Jacobians
from differentiation, the joint rates from the time derivatives of F.

Conventions
-----------
* Working mode: a sign vector ``s`` with ``rho_i = X_i + s_i sqrt(l^2 - X_j^2 - X_k^2)``;
  the paper's mode is ``(+1, +1, +1)``.
* Assembly mode: the sign of ``det(A)``.  The home pose ``X = 0, rho = (l, l, l)`` has
  ``det(A) = -8 l^3 < 0``, so the default assembly mode is ``-1``.
"""

from __future__ import annotations

from functools import lru_cache

import sympy as sp

from orthoglide_cas.base.numbers import exact_rational
from orthoglide_cas.mechanisms.orthoglide._model import (
    RHO_SYMBOLS,
    X_SYMBOLS,
    constraints,
    exact_length,
)

__all__ = [
    "XD_SYMBOLS",
    "XDD_SYMBOLS",
    "RHOD_SYMBOLS",
    "RHODD_SYMBOLS",
    "K_SYMBOLS",
    "ikp_expressions",
    "dkp_basis",
    "dkp_expressions",
    "dkp_radicand",
    "det_a_on_branch",
    "jacobian_a",
    "jacobian_b",
    "dx_drho",
    "joint_velocity_expressions",
    "joint_acceleration_expressions",
    "joint_error_expressions",
    "projection_expressions",
]

#: Cartesian velocities and accelerations (mm/s, mm/s²).
XD_SYMBOLS = sp.symbols("xd yd zd", real=True)
XDD_SYMBOLS = sp.symbols("xdd ydd zdd", real=True)
#: Joint velocities and accelerations (mm/s, mm/s²).
RHOD_SYMBOLS = sp.symbols("rhod1 rhod2 rhod3", real=True)
RHODD_SYMBOLS = sp.symbols("rhodd1 rhodd2 rhodd3", real=True)
#: Error-model constants k1, k2, k3 of Eq. 12.
K_SYMBOLS = sp.symbols("k1 k2 k3", real=True)


def _length(l) -> sp.Expr:
    return exact_length(l)


def ikp_expressions(mode: tuple[int, int, int] = (1, 1, 1), l=None) -> tuple[sp.Expr, ...]:
    """Inverse kinematics ρ = γ(X) of one working mode, solved from F.

    Parameters
    ----------
    mode : tuple of three ±1
        Working mode signs; ``(1, 1, 1)`` is the paper's.
    l : number or None
        Leg length, ``None`` for the symbol ``l``.

    Returns
    -------
    tuple of sympy.Expr
        ρ1, ρ2, ρ3 as functions of x, y, z (a square root each).

    Examples
    --------
    >>> ikp_expressions((1, -1, 1), l=310)[1]
    y - sqrt(-x**2 - z**2 + 96100)
    """
    length = _length(l)
    out = []
    for i in range(3):
        others = [X_SYMBOLS[j] for j in range(3) if j != i]
        out.append(X_SYMBOLS[i] + mode[i] * sp.sqrt(length**2 - others[0] ** 2 - others[1] ** 2))
    return tuple(out)


@lru_cache(maxsize=8)
def dkp_basis(l=None) -> tuple[sp.Expr, ...]:
    """Reduced lex Gröbner basis of F in ``x > y > z`` over ℚ(ρ1, ρ2, ρ3, l).

    Two elements are linear in x and y; the last is a quadratic in z: two assembly modes.

    Parameters
    ----------
    l : number or None
        Leg length, ``None`` for the symbol ``l``.

    Returns
    -------
    tuple of sympy.Expr
        The basis: two elements linear in x and y, the last quadratic in z.

    Examples
    --------
    >>> basis = dkp_basis()
    >>> [sp.Poly(sp.numer(sp.together(g)), *X_SYMBOLS).total_degree() for g in basis]
    [1, 1, 2]
    """
    length = _length(l)
    gens = list(RHO_SYMBOLS) + ([length] if length.free_symbols else [])
    domain = sp.QQ.frac_field(*gens)
    basis = sp.groebner(constraints(length), *X_SYMBOLS, order="lex", domain=domain)
    return tuple(basis.exprs)


@lru_cache(maxsize=8)
def dkp_radicand(l=None) -> sp.Expr:
    """The polynomial E(ρ) under the square root of the direct kinematics.

    It is ``-ε(ρ)``: on the variety ``det(A)^2 = 16 E``, so E vanishes exactly on the parallel
    singularities and is negative where the DKP has no real solution.

    Parameters
    ----------
    l : number or None
        Leg length, ``None`` for the symbol ``l``.

    Returns
    -------
    sympy.Expr
        E(ρ), a polynomial in ρ1, ρ2, ρ3 (and ``l``).

    Examples
    --------
    >>> r1, r2, r3 = RHO_SYMBOLS
    >>> dkp_radicand(310).subs({r1: 310, r2: 310, r3: 310}) == 4 * 310**6  # det(A) = -8 l^3
    True
    """
    return _dkp_parts(l)[1]


@lru_cache(maxsize=8)
def _dkp_parts(l=None):
    """(z roots as (p, q, d) with z = (p + sigma*q*sqrt(E))/d, E, x(z), y(z), sign map)."""
    x, y, z = X_SYMBOLS
    gx, gy, gz = dkp_basis(l)
    quadratic = sp.Poly(sp.numer(sp.together(gz)), z)
    a, b, c = quadratic.all_coeffs()
    disc = sp.expand(b * b - 4 * a * c)
    constant, factors = sp.factor_list(disc)
    radicand = sp.Integer(1) if constant > 0 else sp.Integer(-1)
    root_part = sp.sqrt(abs(constant))
    for base, mult in factors:
        root_part *= base ** (mult // 2)
        if mult % 2:
            radicand *= base
    radicand = sp.expand(radicand)
    x_of_z = sp.solve(gx, x)[0]
    y_of_z = sp.solve(gy, y)[0]
    # Which sign of the root gives det(A) < 0?  Substitute a positive symbol for sqrt(E).
    s = sp.Symbol("S", positive=True)
    z_root = (-b + root_part * s) / (2 * a)
    subs = {z: z_root}
    point = {x: x_of_z.subs(subs), y: y_of_z.subs(subs), z: z_root}
    det_a = sp.factor(sp.simplify(jacobian_a(l).det().subs(point)))
    ratio = sp.simplify(det_a / s)
    if ratio.free_symbols or ratio == 0:
        raise RuntimeError(f"unexpected det(A) on the DKP branch: {det_a}")
    plus_sign = 1 if ratio > 0 else -1
    return (-b, root_part, 2 * a), radicand, x_of_z, y_of_z, plus_sign, ratio


def dkp_expressions(assembly: int = -1, l=None) -> tuple[sp.Expr, sp.Expr, sp.Expr]:
    """Direct kinematics X = β(ρ) of one assembly mode, derived from :func:`dkp_basis`.

    Parameters
    ----------
    assembly : {-1, +1}
        Sign of ``det(A)`` on the branch; ``-1`` (the default) is the branch of the home pose
        and of the paper's Eq. 2 (whose y and z lines are misprinted, see the errata).
    l : number or None
        Leg length, ``None`` for the symbol ``l``.

    Returns
    -------
    tuple of sympy.Expr
        x, y, z as functions of ρ1, ρ2, ρ3 (through the square root of :func:`dkp_radicand`).

    Examples
    --------
    >>> r = {s: 310 for s in RHO_SYMBOLS}
    >>> [sp.nsimplify(e.subs(r)) for e in dkp_expressions(-1, 310)]
    [0, 0, 0]
    >>> [sp.nsimplify(e.subs(r)) for e in dkp_expressions(+1, 310)]
    [620/3, 620/3, 620/3]
    """
    if assembly not in (-1, 1):
        raise ValueError(f"assembly mode must be -1 or +1, got {assembly!r}")
    (p, q, d), radicand, x_of_z, y_of_z, plus_sign, _ = _dkp_parts(l)
    sigma = assembly * plus_sign
    z_expr = (p + sigma * q * sp.sqrt(radicand)) / d
    z = X_SYMBOLS[2]
    return (x_of_z.subs(z, z_expr), y_of_z.subs(z, z_expr), z_expr)


def det_a_on_branch(l=None) -> sp.Expr:
    """``det(A) / sqrt(E)`` on the ``assembly = +1`` branch: a positive constant.

    Parameters
    ----------
    l : number or None
        Leg length, ``None`` for the symbol ``l``.

    Returns
    -------
    sympy.Expr
        The constant ``det(A) / sqrt(E)`` (4).

    Examples
    --------
    >>> det_a_on_branch(310)
    4
    """
    return abs(_dkp_parts(l)[5])


@lru_cache(maxsize=8)
def jacobian_a(l=None) -> sp.Matrix:
    """A = ∂F/∂X (direct-kinematics Jacobian).

    Parameters
    ----------
    l : int, rational or None, optional
        Leg length; ``None`` keeps the symbol ``l`` (A does not depend on it).

    Returns
    -------
    sympy.Matrix
        A, 3 × 3, polynomial in X and ρ.

    Examples
    --------
    >>> jacobian_a()[0, 0]
    -2*rho1 + 2*x
    """
    return sp.Matrix(constraints(_length(l))).jacobian(X_SYMBOLS)


@lru_cache(maxsize=8)
def jacobian_b(l=None) -> sp.Matrix:
    """B = ∂F/∂ρ (inverse-kinematics Jacobian), diagonal.

    Parameters
    ----------
    l : int, rational or None, optional
        Leg length; ``None`` keeps the symbol ``l`` (B does not depend on it).

    Returns
    -------
    sympy.Matrix
        B, 3 × 3 and diagonal, polynomial in X and ρ.

    Examples
    --------
    >>> jacobian_b().is_diagonal()
    True
    """
    return sp.Matrix(constraints(_length(l))).jacobian(RHO_SYMBOLS)


@lru_cache(maxsize=8)
def dx_drho(l=None) -> sp.Matrix:
    """dX/dρ = -A⁻¹B as rational functions of (X, ρ).

    Parameters
    ----------
    l : int, rational or None, optional
        Leg length; ``None`` keeps the symbol ``l`` (dX/dρ does not depend on it).

    Returns
    -------
    sympy.Matrix
        dX/dρ, 3 × 3, rational functions of X and ρ.

    Examples
    --------
    >>> J = dx_drho()
    >>> sp.simplify(J[0, 0].subs({X_SYMBOLS[0]: 0, X_SYMBOLS[1]: 0, X_SYMBOLS[2]: 0}))
    1
    """
    a, b = jacobian_a(l), jacobian_b(l)
    det = a.det()
    adj = a.adjugate()
    return (-(adj * b) / det).applyfunc(sp.cancel)


def joint_velocity_expressions(l=None) -> tuple[sp.Expr, ...]:
    """ρ̇ = -B⁻¹AẊ in terms of X, ρ and Ẋ.

    Parameters
    ----------
    l : number or None
        The expressions do not depend on the leg length (kept for a uniform signature).

    Returns
    -------
    tuple of sympy.Expr
        ρ̇1, ρ̇2, ρ̇3 as rational functions of X, ρ and Ẋ (symbols ``xd``, ``yd``, ``zd``).

    Examples
    --------
    >>> joint_velocity_expressions()[0]
    (-rho1*xd + x*xd + y*yd + z*zd)/(-rho1 + x)
    """
    a, b = jacobian_a(l), jacobian_b(l)
    rhod = -(b.inv() * a * sp.Matrix(XD_SYMBOLS))
    return tuple(sp.factor(e) for e in rhod)


def joint_acceleration_expressions(l=None) -> tuple[sp.Expr, ...]:
    """ρ̈ from the second time derivative of F, in terms of X, ρ, Ẋ, ρ̇ and Ẍ.

    ``d²F_i/dt² = 0`` is linear in ρ̈_i; solving it is exact (no finite differences).

    Parameters
    ----------
    l : number or None
        The expressions do not depend on the leg length (kept for a uniform signature).

    Returns
    -------
    tuple of sympy.Expr
        ρ̈1, ρ̈2, ρ̈3 as rational functions of X, ρ, Ẋ, ρ̇ (``rhod1``…) and Ẍ (``xdd``…).

    Examples
    --------
    >>> e = joint_acceleration_expressions()[2]
    >>> sorted(str(s) for s in e.free_symbols)[:4]
    ['rho3', 'rhod3', 'x', 'xd']
    """
    t = sp.Symbol("t")
    xs = [sp.Function(f"X{i}")(t) for i in range(3)]
    rs = [sp.Function(f"R{i}")(t) for i in range(3)]
    subs_f = {**dict(zip(X_SYMBOLS, xs, strict=True)), **dict(zip(RHO_SYMBOLS, rs, strict=True))}
    out = []
    for i, f in enumerate(constraints(_length(l))):
        second = sp.diff(f.subs(subs_f), t, 2)
        back = {}
        for j in range(3):
            back[sp.diff(xs[j], t, 2)] = XDD_SYMBOLS[j]
            back[sp.diff(rs[j], t, 2)] = RHODD_SYMBOLS[j]
        second = second.subs(back)
        back = {}
        for j in range(3):
            back[sp.diff(xs[j], t)] = XD_SYMBOLS[j]
            back[sp.diff(rs[j], t)] = RHOD_SYMBOLS[j]
        second = second.subs(back).subs({v: k for k, v in subs_f.items()})
        out.append(sp.solve(second, RHODD_SYMBOLS[i])[0])
    return tuple(out)


def joint_error_expressions(k=None) -> tuple[sp.Expr, ...]:
    """The joint-error model of Eq. 12, ``Δρ_i = k1 + k2 ρ̇_i + k3 ρ̈_i``.

    Parameters
    ----------
    k : tuple of three numbers or None
        ``None`` keeps the symbols k1, k2, k3.

    Returns
    -------
    tuple of sympy.Expr
        Δρ1, Δρ2, Δρ3 in the joint rates ``rhod_i`` and accelerations ``rhodd_i``.

    Examples
    --------
    >>> joint_error_expressions()[0]
    k1 + k2*rhod1 + k3*rhodd1
    """
    if k is not None and (isinstance(k, str) or len(tuple(k)) != 3):
        raise ValueError(f"k must be three numbers k1, k2, k3, got {k!r:.60}")
    k1, k2, k3 = K_SYMBOLS if k is None else tuple(
        v if isinstance(v, sp.Symbol) else exact_rational(v, f"k{i + 1}")
        for i, v in enumerate(k))
    return tuple(k1 + k2 * RHOD_SYMBOLS[i] + k3 * RHODD_SYMBOLS[i] for i in range(3))


def projection_expressions(l=None, k=None) -> tuple[sp.Expr, ...]:
    """Eq. 15: ``ΔX_i = sqrt(sum_j (∂X_i/∂ρ_j)² e_j²)`` with ``e = Δρ`` of Eq. 12.

    Parameters
    ----------
    l : number or None
        Leg length, ``None`` for the symbol ``l``.
    k : tuple of three numbers or None
        The constants of Eq. 12; ``None`` keeps the symbols k1, k2, k3.

    Returns
    -------
    tuple of sympy.Expr
        ΔX_x, ΔX_y, ΔX_z as functions of X, ρ, ρ̇ and ρ̈.

    Examples
    --------
    >>> dx = projection_expressions(310, (0, 0, 0))
    >>> dx[0]
    0
    """
    jac = dx_drho(l)
    errs = joint_error_expressions(k)
    return tuple(
        sp.sqrt(sum(jac[i, j] ** 2 * errs[j] ** 2 for j in range(3))) for i in range(3)
    )
