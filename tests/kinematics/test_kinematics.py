"""Kinematics: IKP/DKP identities over all modes, Jacobians and rates against finite differences."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from orthoglide_cas import kinematics as kin
from orthoglide_cas.base.exceptions import InputError, SingularityError, WorkspaceError
from orthoglide_cas.mechanisms.orthoglide import RHO_SYMBOLS, X_SYMBOLS, constraints
from orthoglide_cas.mechanisms.orthoglide import symbolic as ex

L = 310.0
coord = st.floats(-200.0, 200.0, allow_nan=False)
points = st.tuples(coord, coord, coord).map(np.array)


def _regular(X, rho, margin=1e-3):
    """Away from both singularities, relative to the leg lengths."""
    legs = kin.leg_vectors(X, rho)
    rel = kin.det3(legs) / np.prod(np.linalg.norm(legs, axis=1), axis=0)
    return abs(rel) > margin and np.all(np.abs(X - rho) > margin * L)


def _inside(X, margin=1.0):
    return np.all(kin.radicands(X, L) > margin)


@settings(max_examples=150, deadline=None)
@given(points, st.sampled_from(kin.WORKING_MODES))
def test_dkp_of_ikp_is_identity_in_every_mode(X, mode):
    if not _inside(X):
        return
    rho = kin.ikp(X, mode)
    if not _regular(X, rho):
        return
    assembly = int(np.sign(kin.det_a(X, rho)))
    np.testing.assert_allclose(kin.dkp(rho, assembly), X, atol=1e-8 * L)
    # and the other assembly mode is a different pose with the same joints
    other = kin.dkp(rho, -assembly)
    F = np.array([float(f.subs({**dict(zip(X_SYMBOLS, other, strict=True)),
                               **dict(zip(RHO_SYMBOLS, rho, strict=True))}))
                  for f in constraints(310)])
    assert np.all(np.abs(F) < 1e-6 * L * L)


@settings(max_examples=150, deadline=None)
@given(st.tuples(*[st.floats(150.0, 450.0)] * 3).map(np.array), st.sampled_from((-1, 1)))
def test_ikp_of_dkp_is_identity(rho, assembly):
    try:
        X = kin.dkp(rho, assembly)
    except WorkspaceError:
        return
    if not _regular(X, rho):
        return
    mode = tuple(int(s) for s in np.sign(rho - X))
    np.testing.assert_allclose(kin.ikp(X, mode), rho, atol=1e-8 * L)


def test_ikp_all_gives_eight_distinct_solutions_of_F():
    X = np.array([12.5, -40.0, 71.0])
    sols = kin.ikp_all(X)
    assert len({tuple(np.round(r, 9)) for r in sols.values()}) == 8
    for rho in sols.values():
        legs = kin.leg_vectors(X, rho)
        np.testing.assert_allclose(np.sum(legs**2, axis=1), L * L, rtol=1e-13)


def test_vectorised_ikp_dkp_match_pointwise():
    rng = np.random.default_rng(1)
    X = rng.uniform(-120, 120, size=(3, 50))
    rho = kin.ikp(X)
    for i in range(0, 50, 7):
        np.testing.assert_array_equal(kin.ikp(X[:, i]), rho[:, i])
    np.testing.assert_allclose(kin.dkp(rho), X, atol=1e-9)


def _F(X, rho):
    legs = kin.leg_vectors(np.asarray(X, float), np.asarray(rho, float))
    return np.sum(legs**2, axis=1) - L * L


def test_jacobians_against_finite_differences():
    X, h = np.array([20.0, -35.0, 50.0]), 1e-2  # central differences are exact on quadratics
    rho = kin.ikp(X)
    A, B = kin.jacobian_a(X, rho), kin.jacobian_b(X, rho)
    for j in range(3):
        e = np.eye(3)[j] * h
        np.testing.assert_allclose((_F(X + e, rho) - _F(X - e, rho)) / (2 * h), A[:, j], rtol=1e-8)
        np.testing.assert_allclose((_F(X, rho + e) - _F(X, rho - e)) / (2 * h), B[:, j],
                                   rtol=1e-8, atol=1e-8)
    np.testing.assert_allclose(kin.det_a(X, rho), np.linalg.det(A), rtol=1e-12)
    np.testing.assert_allclose(kin.det_b(X, rho), np.linalg.det(B), rtol=1e-12)


@settings(max_examples=60, deadline=None)
@given(points, st.sampled_from(kin.WORKING_MODES))
def test_dx_drho_against_finite_differences_of_dkp(X, mode):
    if not _inside(X, 100.0):
        return
    rho = kin.ikp(X, mode)
    if not _regular(X, rho, 0.05):
        return
    assembly = int(np.sign(kin.det_a(X, rho)))
    J = kin.dx_drho(X, rho)
    np.testing.assert_allclose(J, -np.linalg.solve(kin.jacobian_a(X, rho), kin.jacobian_b(X, rho)),
                               rtol=1e-9, atol=1e-12)
    h = 1e-4
    for j in range(3):
        e = np.eye(3)[j] * h
        fd = (kin.dkp(rho + e, assembly) - kin.dkp(rho - e, assembly)) / (2 * h)
        np.testing.assert_allclose(J[:, j], fd, rtol=1e-5, atol=1e-5 * np.abs(J).max())


def test_dx_drho_is_vectorised_and_matches_symbolic():
    X = np.array([[10.0, -60.0], [-5.0, 30.0], [40.0, 90.0]])
    rho = kin.ikp(X)
    J = kin.dx_drho(X, rho)
    Js = ex.dx_drho(310)
    for n in range(2):
        subs = {**dict(zip(X_SYMBOLS, X[:, n], strict=True)),
                **dict(zip(RHO_SYMBOLS, rho[:, n], strict=True))}
        np.testing.assert_allclose(np.array(Js.subs(subs), dtype=float), J[:, :, n], rtol=1e-12)


def test_rates_against_finite_differences_along_a_path():
    from orthoglide_cas.path.trajectory import Circle

    circle = Circle((30, -20, 60), radius=50, plane="yz", duration=0.8)
    t = np.linspace(0.05, 0.75, 9)
    h = 1e-6
    X, Xd, Xdd = circle.position(t), circle.velocity(t), circle.acceleration(t)
    rho = kin.ikp(X)
    rhod = kin.joint_velocities(X, rho, Xd)
    fd = (kin.ikp(circle.position(t + h)) - kin.ikp(circle.position(t - h))) / (2 * h)
    np.testing.assert_allclose(rhod, fd, rtol=1e-6, atol=1e-5)
    rhodd = kin.joint_accelerations(X, rho, Xd, rhod, Xdd)

    def vel(tt):
        Xt = circle.position(tt)
        return kin.joint_velocities(Xt, kin.ikp(Xt), circle.velocity(tt))

    h = 1e-5
    fd2 = (vel(t + h) - vel(t - h)) / (2 * h)
    np.testing.assert_allclose(rhodd, fd2, rtol=1e-5, atol=1e-3)


def test_numeric_rates_match_symbolic_expressions():
    X = np.array([15.0, 25.0, -35.0])
    Xd, Xdd = np.array([100.0, -50.0, 20.0]), np.array([-3000.0, 1000.0, 500.0])
    rho = kin.ikp(X)
    rhod = kin.joint_velocities(X, rho, Xd)
    rhodd = kin.joint_accelerations(X, rho, Xd, rhod, Xdd)
    subs = {**dict(zip(X_SYMBOLS, X, strict=True)), **dict(zip(RHO_SYMBOLS, rho, strict=True)),
            **dict(zip(ex.XD_SYMBOLS, Xd, strict=True)),
            **dict(zip(ex.XDD_SYMBOLS, Xdd, strict=True)),
            **dict(zip(ex.RHOD_SYMBOLS, rhod, strict=True))}
    sym_v = [float(e.subs(subs)) for e in ex.joint_velocity_expressions(310)]
    sym_a = [float(e.subs(subs)) for e in ex.joint_acceleration_expressions(310)]
    np.testing.assert_allclose(rhod, sym_v, rtol=1e-12)
    np.testing.assert_allclose(rhodd, sym_a, rtol=1e-12)


def test_symbolic_ikp_and_dkp_match_numeric():
    X = np.array([-33.0, 47.0, 12.0])
    for mode in kin.WORKING_MODES:
        sym = [float(e.subs(dict(zip(X_SYMBOLS, X, strict=True))))
               for e in ex.ikp_expressions(mode, 310)]
        np.testing.assert_allclose(kin.ikp(X, mode), sym, rtol=1e-14)
    rho = kin.ikp(X)
    for a in (-1, 1):
        sym = [float(e.subs(dict(zip(RHO_SYMBOLS, rho, strict=True))))
               for e in ex.dkp_expressions(a, 310)]
        np.testing.assert_allclose(kin.dkp(rho, a), sym, rtol=1e-12, atol=1e-9)


def test_det_a_squared_is_16_radicand_exactly_on_both_branches():
    rho = {RHO_SYMBOLS[0]: sp.Rational(301), RHO_SYMBOLS[1]: sp.Rational(622, 2),
           RHO_SYMBOLS[2]: sp.Rational(1003, 3)}
    E = ex.dkp_radicand(310).subs(rho)
    A = ex.jacobian_a(310)
    for a in (-1, 1):
        X = [e.subs(rho) for e in ex.dkp_expressions(a, 310)]
        det = A.det().subs(rho).subs(dict(zip(X_SYMBOLS, X, strict=True)))
        assert sp.simplify(sp.expand(det**2 - 16 * E)) == 0
        assert sp.sign(sp.N(det, 30)) == a  # the branch label is the sign of det(A)
        F = [sp.simplify(sp.expand(f.subs(rho).subs(dict(zip(X_SYMBOLS, X, strict=True)))))
             for f in constraints(310)]
        assert F == [0, 0, 0]


def test_bad_inputs_raise_clear_errors():
    with pytest.raises(WorkspaceError, match="x\\^2 \\+ z\\^2 > l\\^2"):
        kin.ikp([300.0, 0.0, 100.0])
    with pytest.raises(InputError, match="three signs"):
        kin.ikp([0.0, 0.0, 0.0], mode="+*+")
    with pytest.raises(InputError, match="3 rows"):
        kin.ikp([0.0, 0.0])
    with pytest.raises(InputError, match="numbers"):
        kin.ikp(["a", 0, 0])
    with pytest.raises(InputError, match="non-finite"):
        kin.ikp([np.nan, 0, 0])
    with pytest.raises(WorkspaceError, match="no real direct kinematics"):
        kin.dkp([1000.0, 1000.0, 1000.0])
    with pytest.raises(InputError, match="assembly"):
        kin.dkp([310.0, 310.0, 310.0], assembly=0)
    X = np.array([0.0, 0.0, 0.0])
    singular_rho = np.array([310.0, 310.0, 310.0])
    with pytest.raises(SingularityError):
        kin.joint_velocities(X, X, [1.0, 0.0, 0.0])  # rho_i = X_i: det(B) = 0
    assert np.all(kin.dx_drho(X, singular_rho) == np.eye(3))


# --- the DKP at every scale (issue 11: `dkp 1e-100 1e-100 1e-100` printed NaN) -------------

def _constraint_residuals_exact(X, rho, l=310):
    """F_i(rho, X) / l² in exact rational arithmetic at the float values."""
    from fractions import Fraction

    Xf = [Fraction(float(v)) for v in X]
    out = []
    for i in range(3):
        legs = [Xf[j] - (Fraction(float(rho[i])) if i == j else 0) for j in range(3)]
        out.append(float((sum(v * v for v in legs) - l * l) / (l * l)))
    return out


def _det_v_sign_exact(X, rho):
    """The sign of det(A) = 8 det(X - rho_i e_i) by exact cofactor expansion at the floats."""
    from fractions import Fraction

    Xf = [Fraction(float(v)) for v in X]
    m = [[Xf[j] - (Fraction(float(rho[i])) if i == j else 0) for j in range(3)]
         for i in range(3)]
    det = (m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
           - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
           + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]))
    return (det > 0) - (det < 0)


@pytest.mark.parametrize("scale", [1e-300, 1e-100, 1e-20, 1e-5, 1.0])
@pytest.mark.parametrize("assembly", [-1, 1])
def test_dkp_of_tiny_joints_is_finite_and_solves_F(scale, assembly):
    rho = np.array([1.0, 2.0, 3.0]) * scale
    X = kin.dkp(rho, assembly)
    assert np.all(np.isfinite(X))
    assert max(abs(r) for r in _constraint_residuals_exact(X, rho)) < 1e-14
    assert _det_v_sign_exact(X, rho) == assembly


def test_dkp_of_tiny_joints_matches_the_1e_20_solution():
    # F is continuous in rho: the solutions at 1e-100 and 1e-20 agree to rounding
    a = kin.dkp_all(np.full(3, 1e-100))
    b = kin.dkp_all(np.full(3, 1e-20))
    for s in (-1, 1):
        np.testing.assert_allclose(a[s], b[s], rtol=1e-15)


@pytest.mark.parametrize("value", [1e154, 1e200, 1e308, -1e308])
def test_dkp_of_huge_joints_has_no_real_solution(value):
    with pytest.raises(WorkspaceError, match="no real direct kinematics"):
        kin.dkp(np.full(3, value))


def test_dkp_with_one_zero_joint_solves_F_and_two_zeros_are_refused():
    rho = np.array([0.0, 310.0, 310.0])
    for s, X in kin.dkp_all(rho).items():
        assert max(abs(r) for r in _constraint_residuals_exact(X, rho)) < 1e-14
        assert _det_v_sign_exact(X, rho) == s == np.sign(kin.det_a(X, rho))
    with pytest.raises(InputError, match="two zero joints"):
        kin.dkp(np.array([0.0, 0.0, 310.0]))


@settings(max_examples=200, deadline=None)
@given(st.tuples(*[st.floats(-450.0, 450.0).filter(lambda v: abs(v) > 1.0)] * 3).map(np.array),
       st.sampled_from((-1, 1)))
def test_dkp_matches_the_derived_groebner_expressions_in_every_orthant(rho, assembly):
    # the scaled closed form against the expressions derived from the lex Groebner basis
    exprs = ex.dkp_expressions(assembly, 310)
    radicand = float(ex.dkp_radicand(310).subs(dict(zip(RHO_SYMBOLS, rho.tolist(), strict=True))))
    if radicand < 0:
        with pytest.raises(WorkspaceError):
            kin.dkp(rho, assembly)
        return
    X = kin.dkp(rho, assembly)
    if not _regular(X, rho, margin=1e-4):
        return  # the derived formula loses digits near det(A) = 0: nothing to compare
    values = dict(zip(RHO_SYMBOLS, rho.tolist(), strict=True))
    ref = np.array([float(e.subs(values)) for e in exprs])
    np.testing.assert_allclose(X, ref, rtol=1e-7, atol=1e-7)


# ------------------------------------------------------------------ issue 20: bad values, no NaN

def _exact_det3(m) -> float:
    """det of a 3x3 matrix of floats in exact rationals (independent of kin.det3)."""
    from fractions import Fraction

    a = [[Fraction(float(v)) for v in row] for row in m]
    return float(a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1])
                 - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
                 + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]))


@pytest.mark.parametrize("call", [
    lambda X: kin.det_a(X, [0.0, 0.0, 1.0]),
    lambda X: kin.det_b(X, [0.0, 0.0, 1.0]),
    lambda X: kin.jacobian_a(X, [0.0, 0.0, 1.0]),
    lambda X: kin.joint_velocities(X, [0.0, 0.0, 1.0], [1.0, 2.0, 3.0]),
    lambda X: kin.joint_accelerations(X, [0.0, 0.0, 1.0], [1.0, 2.0, 3.0], [1.0, 2.0, 3.0],
                                      [1.0, 2.0, 3.0]),
])
def test_rates_at_1e308_are_refused_naming_x_not_nan(call):
    # the old code returned NaN (inf - inf in the products of three coordinates)
    with pytest.raises(InputError, match="X must have coordinates of magnitude at most"):
        call([1e308, -1e308, 1e308])


def test_det_a_large_but_representable_is_exact_to_rounding():
    rng = np.random.default_rng(20)
    for _ in range(20):
        X, rho = rng.uniform(-1, 1, 3) * 10.0**99, rng.uniform(-1, 1, 3) * 10.0**99
        legs = [[X[j] - (rho[i] if i == j else 0.0) for j in range(3)] for i in range(3)]
        exact = 8 * _exact_det3(legs)
        got = float(kin.det_a(X, rho))
        assert np.isfinite(got)
        assert got == pytest.approx(exact, rel=1e-9, abs=1e-9 * 8 * 1e297)


@pytest.mark.parametrize("s", [1e-110, 1e-200, 1e-300, 1e150, 1e300])
def test_dx_drho_is_scale_free(s):
    # dX/drho is homogeneous of degree 0: at the scaled home pose it is the identity; the old
    # code lost it to subnormal det(A) (1e-110: entries off by ~1e-2) or overflowed to NaN
    got = kin.dx_drho(np.zeros(3), np.full(3, 310.0 * s))
    assert np.allclose(got, np.eye(3), atol=1e-12)
    X = np.array([10.0, -20.0, 30.0])
    rho = kin.ikp(X)
    assert np.allclose(kin.dx_drho(X * s, rho * s), kin.dx_drho(X, rho), rtol=1e-12, atol=1e-15)


def test_joint_velocity_overflow_is_a_singularity_error():
    # X_i - rho_i = 5e-324: rho_dot_i = (v_i . Xd) / 5e-324 is beyond a float
    X = np.array([5e-324, 1.0, 1.0])
    rho = np.array([0.0, -1.0, -1.0])
    with pytest.raises(SingularityError, match="joint velocity is not representable"):
        kin.joint_velocities(X, rho, [1.0, 1.0, 1.0])


def test_bad_values_are_named():
    with pytest.raises(InputError, match="check must be True or False"):
        kin.dx_drho([0.0, 0.0, 0.0], [310.0] * 3, check=np.ones(3))
    with pytest.raises(InputError, match="assembly mode must be -1 or"):
        kin.dkp([310.0] * 3, assembly=np.ones(7))
    with pytest.raises(InputError, match="X must be real numbers, got complex"):
        kin.ikp([1 + 2j, 0.0, 0.0])
    with pytest.raises(InputError, match="X and rho must have the same samples"):
        kin.det_b(np.zeros((3, 2)), np.ones((3, 5)))
    with pytest.raises(InputError, match="working mode"):
        kin.parse_mode((10**5000, 1, 1))
    assert kin.det_b(np.zeros((3, 2, 2)), [1.0, 1.0, 1.0]).shape == (2, 2)
    with pytest.raises(InputError, match="leg length l"):
        kin.radicands([0.0, 0.0, 0.0], 1e308)
    assert np.all(kin.radicands([1e200, 0.0, 0.0], 310.0)[1:] == -np.finfo(float).max)
