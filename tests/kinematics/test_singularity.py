"""det(A), det(B), ε(ρ), ξ(X), the DKP basis and Υ: the mathematics, checked exactly."""

from __future__ import annotations

import random
from fractions import Fraction
from functools import cache

import flint
import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from orthoglide_cas.algebra.elimination import membership
from orthoglide_cas.kinematics import WORKING_MODES, ikp, mode_string
from orthoglide_cas.kinematics import singularity as sg
from orthoglide_cas.mechanisms.orthoglide import RHO_SYMBOLS, X_SYMBOLS, L, constraints
from orthoglide_cas.mechanisms.orthoglide.symbolic import dkp_basis, dkp_radicand
from orthoglide_cas.path.projections import C, S, dkp, projection, upsilon_solutions
from orthoglide_cas.path.trajectory import paper_trajectories

x, y, z = X_SYMBOLS
r1, r2, r3 = RHO_SYMBOLS


def _value(expr, point):
    return sp.expand(expr).subs(point)


def test_det_a_is_the_papers():
    assert sg.det_a() == sp.expand(8 * (-r1 * r2 * r3 + r1 * r2 * z + r1 * r3 * y + r2 * r3 * x))


@pytest.mark.parametrize("l", [310, None])
def test_det_a_squared_is_16_E_on_the_variety(l):
    lhs = sp.expand(sg.det_a() ** 2 - 16 * dkp_radicand(l))
    gens = (*X_SYMBOLS, *RHO_SYMBOLS) + ((L,) if l is None else ())
    assert membership(lhs, constraints(l), gens)
    assert not membership(lhs + 1, constraints(l), gens)


@pytest.mark.parametrize("l", [310, None])
def test_epsilon_is_Q_minus_4l2M_and_minus_the_dkp_radicand(l):
    eps = sg.epsilon(l).generators[0]
    assert sp.expand(eps - sg.epsilon_formula(l)) == 0
    assert sp.expand(eps + dkp_radicand(l)) == 0


def test_eq5_is_misprinted_and_would_hold_only_for_l_equal_2():
    eps310 = sg.epsilon(310).generators[0]
    diff = sp.Poly(sp.expand(eps310 - sg.PAPER_EQ5), *RHO_SYMBOLS)
    # Only the three quadratic monomials differ, each by 16 - 4 l² = -384384.
    assert dict(diff.terms()) == {(2, 2, 0): -384384, (2, 0, 2): -384384, (0, 2, 2): -384384}
    assert sp.expand(sg.epsilon(2).generators[0] - sg.PAPER_EQ5) == 0
    info = sg.eq5_misprint(None)
    assert info["derived_coefficient"] == "-4*l**2" and info["printed_coefficient"] == "-16"
    assert info["sextic_part_agrees"]


def test_xi_has_the_papers_degree_and_two_irreducible_factors():
    res = sg.xi(310)
    poly = res.polys()[0]
    assert poly.total_degree() == 18
    const, factors = res.factors()[0]
    degrees = sorted((sp.Poly(f, *X_SYMBOLS).total_degree(), m) for f, m in factors)
    assert degrees == [(2, 2), (14, 1)]
    sphere = [f for f, m in factors if m == 2][0]
    assert sp.expand(sphere - (x**2 + y**2 + z**2 - 310**2)) == 0
    # Every term has even degree in each variable: ξ is symmetric under X_i -> -X_i,
    # and under permutations of the axes (the mechanism's symmetries).
    assert all(e % 2 == 0 for mon in poly.monoms() for e in mon)
    g = res.generators[0]
    for a_, b_ in ((x, y), (x, z)):
        assert sp.expand(g - g.subs({a_: b_, b_: a_}, simultaneous=True)) == 0


def test_symbolic_xi_specialises_to_the_l310_one():
    sym = sg.xi(None)
    assert sym.variables[-1] == L
    spec = sp.Poly(sym.generators[0].subs(L, 310), *X_SYMBOLS)
    num = sp.Poly(sg.xi(310).generators[0], *X_SYMBOLS)
    assert sp.Poly(spec.primitive()[1] - num.primitive()[1] * sp.sign(spec.LC())).is_zero


def test_the_sphere_factor_is_two_coincident_legs():
    # On ||X|| = l take rho_1 = rho_2 = 0: legs 1 and 2 are both X, so det(A) = 0.
    for q in (Fraction(1, 2), Fraction(2, 7), Fraction(-5, 3)):
        cx, cy = 310 * (1 - q * q) / (1 + q * q), 310 * 2 * q / (1 + q * q)
        X = (sp.Rational(cx.numerator, cx.denominator) * sp.Rational(3, 5),
             sp.Rational(cx.numerator, cx.denominator) * sp.Rational(4, 5),
             sp.Rational(cy.numerator, cy.denominator))
        rho = (0, 0, 2 * X[2])
        point = dict(zip((*X_SYMBOLS, *RHO_SYMBOLS), (*X, *rho), strict=True))
        assert all(_value(f, point) == 0 for f in constraints(310))
        assert _value(sg.det_a(), point) == 0
        assert _value(sg.xi(310).generators[0], point) == 0


def test_eliminants_vanish_at_rational_singular_points_l310():
    points = sg.rational_singular_points(310, limit=6)
    assert len(points) >= 2
    xi = sg.xi(310).generators[0]
    eps = sg.epsilon(310).generators[0]
    for X, rho in points:
        point = {s: sp.Rational(v.numerator, v.denominator)
                 for s, v in zip((*X_SYMBOLS, *RHO_SYMBOLS), (*X, *rho), strict=True)}
        assert all(_value(f, point) == 0 for f in constraints(310))
        assert _value(sg.det_a(), point) == 0
        assert _value(xi, point) == 0 and _value(eps, point) == 0
        # The sphere factor is not what vanishes here: the degree-14 surface is.
        assert _value(x**2 + y**2 + z**2 - 310**2, point) != 0


nonzero = st.integers(-9, 9).filter(bool)


@cache
def _symbolic_terms():
    """ξ and ε for symbolic l as ``(variables, [(exponents, coefficient)])``, computed once."""
    return [((*res.variables[:-1],), sp.Poly(res.generators[0], *res.variables).terms())
            for res in (sg.xi(None), sg.epsilon(None))]


def _at(terms, variables, point, lsq, shift=0):
    """Exact value of a polynomial in (variables..., l) with l entering through l² only."""
    total = Fraction(shift)
    for mon, coeff in terms:
        assert mon[-1] % 2 == 0  # l enters through l² only
        term = Fraction(int(coeff)) * lsq ** (mon[-1] // 2)
        for var, e in zip(variables, mon[:-1], strict=True):
            term *= point[var] ** e
        total += term
    return total


@settings(max_examples=15, deadline=None)
@given(st.tuples(nonzero, nonzero, nonzero))
def test_symbolic_eliminants_vanish_at_coplanar_points(n):
    X, rho, l2 = sg.coplanar_point(n)
    point = dict(zip((*X_SYMBOLS, *RHO_SYMBOLS), (*X, *rho), strict=True))
    (xi_vars, xi), (eps_vars, eps) = _symbolic_terms()
    assert _at(xi, xi_vars, point, l2) == 0
    assert _at(eps, eps_vars, point, l2) == 0
    assert _at(xi, xi_vars, point, l2, shift=1) != 0


def _horner(poly: sp.Poly, balls):
    total = flint.arb(0)
    for mon, coeff in poly.terms():
        term = flint.arb(int(coeff))
        for ball, e in zip(balls, mon, strict=True):
            for _ in range(e):
                term *= ball
        total += term
    return total


def _certified_singular_pose(rng, mode, l=310):
    """(x, y, z-ball) on det(A(X, IKP_mode(X))) = 0, the root certified by a sign change."""
    s = mode

    def f(xv, yv, zv):
        X = (xv, yv, zv)
        rho = []
        for i in range(3):
            j, k = [m for m in range(3) if m != i]
            rho.append(X[i] + s[i] * (l * l - X[j] * X[j] - X[k] * X[k]).sqrt())
        return 8 * (-rho[0] * rho[1] * rho[2] + rho[0] * rho[1] * zv + rho[0] * rho[2] * yv
                    + rho[1] * rho[2] * xv)

    for _ in range(200):
        xv, yv = (Fraction(rng.randint(-15000, 15000), 100) for _ in range(2))
        zs = np.linspace(-200, 200, 401)
        X = np.array([np.full_like(zs, float(xv)), np.full_like(zs, float(yv)), zs])
        ok = (l * l - X[0]**2 - X[1]**2 > 0) & (l * l - X[0]**2 - zs**2 > 0) & \
             (l * l - X[1]**2 - zs**2 > 0)
        rho = np.stack([X[i] + s[i] * np.sqrt(np.where(ok, l * l - X[(i + 1) % 3]**2
                                                      - X[(i + 2) % 3]**2, 1)) for i in range(3)])
        vals = np.where(ok, -rho[0] * rho[1] * rho[2] + rho[0] * rho[1] * zs
                        + rho[0] * rho[2] * X[1] + rho[1] * rho[2] * X[0], np.nan)
        idx = np.where(np.sign(vals[:-1]) * np.sign(vals[1:]) < 0)[0]
        if len(idx):
            break
    else:  # pragma: no cover
        raise RuntimeError("no singular pose found")
    ax, ay = flint.arb(xv.numerator) / xv.denominator, flint.arb(yv.numerator) / yv.denominator
    lo, hi = Fraction(zs[idx[0]]), Fraction(zs[idx[0] + 1])
    sign_lo = f(ax, ay, flint.arb(lo.numerator) / lo.denominator)
    assert sign_lo < 0 or sign_lo > 0  # certified non-zero
    for _ in range(230):
        mid = (lo + hi) / 2
        fm = f(ax, ay, flint.arb(mid.numerator) / mid.denominator)
        assert fm < 0 or fm > 0
        if (fm > 0) == (sign_lo > 0):
            lo = mid
        else:
            hi = mid
    centre = (lo + hi) / 2
    zball = flint.arb(flint.fmpq(centre.numerator, centre.denominator),
                      flint.arb(flint.fmpq((hi - lo).numerator, (hi - lo).denominator)))
    return ax, ay, zball, f


def test_eliminants_vanish_at_certified_real_singular_poses():
    rng = random.Random(20261213)
    old = flint.ctx.prec
    flint.ctx.prec = 600
    try:
        xi = sp.Poly(sg.xi(310).generators[0], *X_SYMBOLS)
        eps = sp.Poly(sg.epsilon(310).generators[0], *RHO_SYMBOLS)
        wrong = sp.Poly(sg.xi(310).generators[0] + 1, *X_SYMBOLS)
        for mode in ((1, 1, 1), (1, -1, 1), (-1, -1, 1)):
            ax, ay, zb, _ = _certified_singular_pose(rng, mode)
            value = _horner(xi, (ax, ay, zb))
            assert value.contains(0) and value.rad() < 1e-20
            assert not _horner(wrong, (ax, ay, zb)).contains(0)
            X = (ax, ay, zb)
            rho = []
            for i in range(3):
                j, k = [m for m in range(3) if m != i]
                rho.append(X[i] + mode[i] * (310 * 310 - X[j] * X[j] - X[k] * X[k]).sqrt())
            assert _horner(eps, rho).contains(0)
            assert not _horner(sp.Poly(eps.as_expr() + 1, *RHO_SYMBOLS), rho).contains(0)
    finally:
        flint.ctx.prec = old


@pytest.mark.parametrize("l", [310, None])
def test_dkp_basis_contains_the_cores_and_its_discriminant_is_epsilon(l):
    p = dkp(l)
    basis = p.parts["dkp_basis"].generators
    gens = (*X_SYMBOLS, *RHO_SYMBOLS) + (() if l is not None else (L,))
    for g in dkp_basis(l):
        numer = sp.numer(sp.together(g))
        assert sp.reduced(sp.expand(numer), list(basis), *gens, order="lex")[1] == 0
    ratio = sp.sympify(p.facts["discriminant_over_epsilon"])
    mono = sp.Poly(ratio)  # sympify: plain symbols rho1, rho2, rho3
    assert len(mono.terms()) == 1 and all(e % 2 == 0 for e in mono.monoms()[0])
    assert mono.LC() < 0  # disc < 0 exactly where ε > 0 (no real assembly)


def test_serial_projections():
    rad = [310**2 - y**2 - z**2, 310**2 - x**2 - z**2, 310**2 - x**2 - y**2]
    ws = sg.serial_workspace(310).generators[0]
    assert sp.expand(ws + sp.expand(rad[0] * rad[1] * rad[2])) == 0
    joint = sg.serial_joint(None)
    # rho_1 = x (leg 1 perpendicular to its slider): x = 3, y = z = 5, l² = 50, and
    # (y - rho2)² = l² - x² - z² = 16, (z - rho3)² = 16.
    for rho2, rho3 in ((1, 1), (9, 1), (1, 9), (9, 9)):
        point = {r1: 3, r2: rho2, r3: rho3}
        for g in joint.generators:
            gp = sp.Poly(g, L)
            assert sum(_value(c, point) * 50 ** (m[0] // 2) for m, c in gp.terms()) == 0


@pytest.mark.parametrize("name", sorted(paper_trajectories()))
def test_upsilon_solutions_are_the_eight_working_modes(name):
    circle = paper_trajectories()[name]
    p = projection("trajectory", circle=circle, l=310, samples=2001)
    assert p.facts["max_abs_difference_mm"] < 1e-9
    sols = upsilon_solutions(p.parts["upsilon"])
    assert len(sols) == 8
    t = np.linspace(0, 1, 51)
    th = 2 * np.pi * circle.law.s(t)
    for mode in WORKING_MODES:
        key = mode_string(mode)
        fn = sp.lambdify((C, S), sols[key], "numpy")
        rho = np.array([np.broadcast_to(v, t.shape) for v in fn(np.cos(th), np.sin(th))])
        assert np.max(np.abs(rho - ikp(circle.position(t), key))) < 1e-9


@pytest.mark.parametrize("name", ["T1", "T4"])
def test_joint_space_curve_vanishes_exactly_on_the_trajectory(name):
    circle = paper_trajectories()[name]
    p = projection("trajectory", circle=circle, l=310, samples=0)
    sols = upsilon_solutions(p.parts["upsilon"])
    for q in (sp.Rational(1, 3), sp.Rational(-2, 5)):
        cv, sv = (1 - q**2) / (1 + q**2), 2 * q / (1 + q**2)
        rho = [sp.expand(e.subs({C: cv, S: sv})) for e in sols["+++"]]
        for g in p.parts["curve"].generators:
            assert sp.expand(g.subs(dict(zip(RHO_SYMBOLS, rho, strict=True)))) == 0
        for g in p.parts["upsilon"].generators:
            assert sp.expand(g.subs({**dict(zip(RHO_SYMBOLS, rho, strict=True)),
                                     C: cv, S: sv})) == 0
