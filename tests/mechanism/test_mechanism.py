"""The Mechanism layer: exact derived objects, numeric evaluators, validation, the parser."""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from orthoglide_cas import kinematics as kin
from orthoglide_cas.base.exceptions import InputError, SingularityError
from orthoglide_cas.kinematics import solvers
from orthoglide_cas.mechanism import Mechanism, as_coords, parse_polynomial
from orthoglide_cas.mechanisms import LINEAR_DELTA, ORTHOGLIDE, make_linear_delta
from orthoglide_cas.mechanisms import orthoglide as model

coord = st.floats(-150, 150, allow_nan=False)
pose = st.tuples(coord, coord, coord).map(np.array)
mode = st.sampled_from([kin.mode_string(m) for m in kin.WORKING_MODES])
SETTINGS = settings(deadline=None, max_examples=25)

CRANK = dict(name="slider-crank", joints=["rho"], pose=["c", "s"],
             constraints=["(rho - r*c)^2 + (r*s)^2 - L^2"], relations=["c^2 + s^2 - 1"],
             params={"r": 5, "L": 5}, home={"c": "3/5", "s": "4/5", "rho": 6})
TILTED = make_linear_delta([(4, 0, 3), (0, 4, 3), (-12, -16, 15)], l=250)


def test_orthoglide_equations_are_the_models():
    assert ORTHOGLIDE.constraints == tuple(model.constraints())
    assert ORTHOGLIDE.F == tuple(sp.expand(f) for f in model.constraints(310))
    assert ORTHOGLIDE.home_pose == (0, 0, 0) and ORTHOGLIDE.home_joints == (310, 310, 310)
    x, y, z = model.X_SYMBOLS
    r1, r2, r3 = model.RHO_SYMBOLS
    assert ORTHOGLIDE.det_B == sp.expand(-8 * (x - r1) * (y - r2) * (z - r3))
    V = sp.Matrix([[x - r1, y, z], [x, y - r2, z], [x, y, z - r3]])
    assert ORTHOGLIDE.det_A == sp.expand(8 * V.det())
    assert ORTHOGLIDE.det_A_symbolic == ORTHOGLIDE.det_A  # l does not appear in A


def test_symbolic_in_params_and_with_params():
    small = ORTHOGLIDE.with_params(l=Fraction(621, 2))
    assert small.params["l"] == sp.Rational(621, 2)
    assert small.home_joints == (sp.Rational(621, 2),) * 3
    assert small.structure_key == ORTHOGLIDE.structure_key
    assert small.F[0] == sp.expand(model.constraints(sp.Rational(621, 2))[0])
    for value in (310, "310", Fraction(310), sp.Integer(310), "3100/10"):
        assert ORTHOGLIDE.with_params(l=value).params["l"] == 310
    # a numeric home does not follow a parameter change: refused, naming the constraint
    big = Mechanism(**{**CRANK, "params": {"r": 5, "L": 5}})
    with pytest.raises(InputError, match=r"home is not on constraints\[0\]"):
        big.with_params(L=6)
    assert big.with_params(L=13, home={"c": 0, "s": 1, "rho": 12}).home_joints == (12,)


@SETTINGS
@given(pose, mode)
def test_numeric_jacobians_and_rates_match_the_closed_forms(X, m):
    rho = kin.ikp(X, m)
    assert np.allclose(ORTHOGLIDE.constraint_values(X, rho), 0, atol=1e-8)
    assert np.allclose(ORTHOGLIDE.jacobian_a(X, rho), kin.jacobian_a(X, rho))
    assert np.allclose(ORTHOGLIDE.jacobian_b(X, rho), kin.jacobian_b(X, rho))
    assert np.isclose(ORTHOGLIDE.det_a(X, rho), kin.det_a(X, rho), rtol=1e-9, atol=1e-3)
    assert np.isclose(ORTHOGLIDE.det_b(X, rho), kin.det_b(X, rho), rtol=1e-9, atol=1e-3)
    Xd, Xdd = np.array([100.0, -50.0, 30.0]), np.array([1e3, 2e3, -5e2])
    try:
        ref = kin.dx_drho(X, rho)
    except SingularityError:
        ref = None
    if ref is not None and abs(kin.det_a(X, rho)) > 1e3:
        assert np.allclose(ORTHOGLIDE.dx_drho(X, rho), ref, rtol=1e-7, atol=1e-7)
    if np.min(np.abs(X - rho)) > 1.0:
        rd = kin.joint_velocities(X, rho, Xd)
        assert np.allclose(ORTHOGLIDE.joint_velocities(X, rho, Xd), rd, rtol=1e-9)
        rdd = kin.joint_accelerations(X, rho, Xd, rd, Xdd)
        assert np.allclose(ORTHOGLIDE.joint_accelerations(X, rho, Xd, rd, Xdd), rdd,
                           rtol=1e-8, atol=1e-6)


def test_vectorised_shapes_coordinate_first():
    X = np.array([[0.0, 10.0, -20.0, 5.0], [0.0, 20.0, 30.0, -5.0], [0.0, -30.0, 10.0, 0.0]])
    rho = kin.ikp(X)
    assert ORTHOGLIDE.jacobian_a(X, rho).shape == (3, 3, 4)
    assert ORTHOGLIDE.det_a(X, rho).shape == (4,)
    assert np.allclose(ORTHOGLIDE.dx_drho(X, rho), kin.dx_drho(X, rho))
    Xd = np.ones((3, 4))
    assert np.allclose(ORTHOGLIDE.joint_velocities(X, rho, Xd), kin.joint_velocities(X, rho, Xd))


def test_expressions_agree_with_the_evaluators():
    X, rho = np.array([10.0, -20.0, 30.0]), kin.ikp([10.0, -20.0, 30.0])
    Xd, Xdd = np.array([1.0, 2.0, -3.0]), np.array([4.0, -1.0, 0.5])
    rs = ORTHOGLIDE.rate_symbols
    point = dict(zip((*ORTHOGLIDE.pose, *ORTHOGLIDE.joints), (*X, *rho), strict=True))
    rd = ORTHOGLIDE.joint_velocities(X, rho, Xd)
    sub = {**point, **dict(zip(rs["pose_dot"], Xd, strict=True))}
    assert np.allclose([float(e.subs(sub)) for e in ORTHOGLIDE.joint_velocity_expr], rd)
    sub.update(dict(zip(rs["joints_dot"], rd, strict=True)))
    sub.update(dict(zip(rs["pose_ddot"], Xdd, strict=True)))
    rdd = ORTHOGLIDE.joint_accelerations(X, rho, Xd, rd, Xdd)
    assert np.allclose([float(e.subs(sub)) for e in ORTHOGLIDE.joint_acceleration_expr], rdd)
    D = np.array(ORTHOGLIDE.dx_drho_expr.subs(point), dtype=float)
    assert np.allclose(D, ORTHOGLIDE.dx_drho(X, rho))


def _fd_jacobians(mech, X, rho, h=1e-5):
    A = np.empty((len(mech.joints), len(mech.pose)))
    B = np.empty((len(mech.joints), len(mech.joints)))
    for j in range(len(mech.pose)):
        e = np.zeros(len(mech.pose))
        e[j] = h
        F = mech.constraint_values
        A[:, j] = (F(X + e, rho) - F(X - e, rho)) / (2 * h)
    for j in range(len(mech.joints)):
        e = np.zeros(len(mech.joints))
        e[j] = h
        F = mech.constraint_values
        B[:, j] = (F(X, rho + e) - F(X, rho - e)) / (2 * h)
    return A, B


@pytest.mark.parametrize("mech", [TILTED, LINEAR_DELTA, Mechanism(**CRANK)],
                         ids=["tilted", "kossel", "crank"])
def test_jacobians_against_finite_differences(mech):
    X0 = np.array([float(v) for v in mech.home_pose])
    if mech.relations:
        X = np.array([0.5, np.sqrt(0.75)])
    else:
        X = X0 + np.array([7.0, -4.0, 3.0])
    rho = solvers.ikp(mech, X)
    A, B = _fd_jacobians(mech, X, rho)
    assert np.allclose(mech.jacobian_a(X, rho), A, rtol=1e-6, atol=1e-5)
    assert np.allclose(mech.jacobian_b(X, rho), B, rtol=1e-6, atol=1e-5)
    # dX/dρ against finite differences of the direct kinematics on the same branch
    label = solvers.home_label(mech, "dkp")
    h = 1e-4
    D = np.empty((len(mech.pose), len(mech.joints)))
    for j in range(len(mech.joints)):
        e = np.zeros(len(mech.joints))
        e[j] = h
        D[:, j] = (solvers.dkp(mech, rho + e, label) - solvers.dkp(mech, rho - e, label)) / (2 * h)
    assert np.allclose(solvers.dkp(mech, rho, label), X, atol=1e-9)
    assert np.allclose(mech.dx_drho(X, rho), D, rtol=1e-5, atol=1e-6)


def test_rates_against_finite_differences_on_a_tilted_delta():
    def X(t):
        return np.array([20 * np.sin(t), 15 * np.cos(2 * t), 10 * t * t])
    def Xd(t):
        return np.array([20 * np.cos(t), -30 * np.sin(2 * t), 20 * t])
    def Xdd(t):
        return np.array([-20 * np.sin(t), -60 * np.cos(2 * t), 20.0])
    t, h = 0.3, 1e-4
    rho = [solvers.ikp(TILTED, X(s)) for s in (t - h, t, t + h)]
    rd_fd = (rho[2] - rho[0]) / (2 * h)
    rdd_fd = (rho[2] - 2 * rho[1] + rho[0]) / (h * h)
    rd = TILTED.joint_velocities(X(t), rho[1], Xd(t))
    assert np.allclose(rd, rd_fd, rtol=1e-6)
    rdd = TILTED.joint_accelerations(X(t), rho[1], Xd(t), rd, Xdd(t))
    assert np.allclose(rdd, rdd_fd, rtol=1e-3, atol=1e-3)


def test_relations_make_a_square_pose_jacobian():
    crank = Mechanism(**CRANK)
    assert crank.A.shape == (1, 2) and crank.A_square.shape == (2, 2)
    assert crank.det_A == sp.expand(crank.A_square.det())
    assert crank.dx_drho([0.6, 0.8], [6.0]).shape == (2, 1)


def test_singular_configurations_raise_in_the_rate_maps():
    with pytest.raises(SingularityError, match="serial"):
        ORTHOGLIDE.joint_velocities([0.0, 310.0, 0.0], [0.0, 620.0, 0.0], [1, 1, 1])
    biglide = Mechanism(name="b", joints=["r1", "r2"], pose=["x", "y"],
                        constraints=["(x - r1)^2 + y^2 - 4", "x^2 + (y - r2)^2 - 4"],
                        home={"x": 0, "y": 0, "r1": 2, "r2": 2})
    with pytest.raises(SingularityError, match="parallel"):
        biglide.dx_drho([0.0, 2.0], [0.0, 4.0])


# -- validation ----------------------------------------------------------------------------

BASE = dict(name="b", joints=["r1", "r2"], pose=["x", "y"],
            constraints=["(x - r1)^2 + y^2 - l^2", "x^2 + (y - r2)^2 - l^2"],
            params={"l": 2}, home={"x": 0, "y": 0, "r1": "l", "r2": "l"})
x_, y_, r1_ = sp.symbols("x y r1")


@pytest.mark.parametrize("change, match", [
    (dict(constraints=["(x - r1)^2 + y^2 - l^2"]), r"constraints: 1 constraints for 2 joints"),
    (dict(constraints=["x - r1 - q", "y - r2"]), r"constraints\[0\]: unknown symbol 'q'"),
    (dict(constraints=[x_ - r1_, sp.sin(y_)]), r"constraints\[1\] is not a polynomial"),
    (dict(constraints=[x_ - r1_, 1 / y_]), r"constraints\[1\] is not a polynomial"),
    (dict(constraints=[x_ - r1_, sp.sqrt(y_)]), r"constraints\[1\] is not a polynomial"),
    (dict(constraints=[x_ - r1_, 0.5 * y_]), r"constraints\[1\] has a float"),
    (dict(constraints=[x_ - r1_, "y/x"]), r"constraints\[1\]: division only by a number"),
    (dict(constraints=["x - r1", "2y - r2"]), r"constraints\[1\]: unexpected"),
    (dict(constraints=["x - r1", "y^2^2 - r2"]), r"constraints\[1\]: chained powers"),
    (dict(constraints=["x - r1", "y^100 - r2"]), r"constraints\[1\]: total degree"),
    (dict(constraints=["x - r1", "__import__('os').getpid()"]), r"constraints\[1\]"),
    (dict(relations=["x^2 - 1"]), r"pose: 2 pose variables, but 2 joints \+ 1 relations"),
    (dict(pose=["x", "y", "z"], relations=["z - r1"]), r"relations\[0\]: unknown symbol 'r1'"),
    (dict(home={"x": 0, "y": 0, "r1": 2}), r"home\.r2 is missing"),
    (dict(home={"x": 0, "y": 0, "r1": 2, "r2": 2, "w": 1}), r"home\.w: not a joint"),
    (dict(home={"x": 0, "y": 0, "r1": 2, "r2": 3}), r"home is not on constraints\[1\]"),
    (dict(home={"x": 0, "y": 0, "r1": "2", "r2": "oops"}), r"home\.r2: unknown symbol"),
    (dict(home={"x": 0, "y": 2, "r1": 0, "r2": 4}), r"parallel singularity"),
    (dict(home={"x": "6/5", "y": 2, "r1": "6/5", "r2": "2/5"}), r"serial singularity"),
    (dict(params={"l": "__import__('os')"}), r"params\.l must be an integer, a decimal"),
    (dict(params={"l": 2, "x": 1}), r"params: \['x'\] already named"),
    (dict(joints=["r1", "r1"]), r"joints lists a name twice"),
    (dict(joints=["r1", "os.system"]), r"joints\[1\] is not a valid name"),
    (dict(joints=["r1", "lambda"]), r"joints\[1\] is not a valid name"),
    (dict(joints=["r1", "_r2"]), r"joints\[1\] is not a valid name"),
    (dict(limits={"r1": [0, 1]}), r"home\.r1 = 2 is outside limits\.r1"),
    (dict(limits={"r1": [3, 1]}), r"limits\.r1 must have low < high"),
    (dict(limits={"q": [0, 1]}), r"limits\.q: not a joint"),
    (dict(name=""), r"name must be a non-empty string"),
])
def test_malformed_mechanisms_name_the_key(change, match):
    with pytest.raises(InputError, match=match):
        Mechanism(**{**BASE, **change})


def test_limits_and_home_expressions():
    mech = Mechanism(**{**BASE, "limits": {"r1": ["0", "5/2"]}})
    assert mech.limits["r1"] == (0, sp.Rational(5, 2))
    assert mech.home_joints == (2, 2)


def test_parser_is_strict_and_exact():
    x, y = sp.symbols("x y")
    assert parse_polynomial("(x - 1/2)^2 + 0.25*y", {"x": x, "y": y}) == \
        (x - sp.Rational(1, 2))**2 + y / 4
    assert parse_polynomial("-(x**2) + +y", {"x": x, "y": y}) == -x**2 + y
    for bad in ("x +", "(x", "x)", "x ^ y", "x^1.5", "", "x $ y", "((" * 40 + "x" + "))" * 40,
                "\u0661\u0662*x", "1" * 401):
        with pytest.raises(InputError):
            parse_polynomial(bad, {"x": x, "y": y})


def test_as_coords_refuses_bad_arrays():
    with pytest.raises(InputError, match="rows"):
        as_coords(np.zeros((2, 2)), 3, "X")
    with pytest.raises(InputError, match="non-finite"):
        as_coords([np.nan, 0.0], 2, "X")
    with pytest.raises(InputError, match="string"):
        as_coords("1 2", 2, "X")


# -- algebraic parameters (issue 14) ---------------------------------------------------------

def test_real_algebraic_parameter():
    from orthoglide_cas.mechanism import RealAlgebraic, exactly_zero

    r = RealAlgebraic((-2, 0, 0, 1), 1, 2)          # the cube root of 2
    assert r.coeffs == (-2, 0, 0, 1) and abs(float(r) - 2 ** (1 / 3)) < 1e-15
    assert (r.ball() ** 3).contains(2)
    assert RealAlgebraic((2, -3, 1), "3/2", 3).coeffs == (-2, 1)   # (u - 1)(u - 2): the factor
    with pytest.raises(InputError, match="not exactly one"):
        RealAlgebraic((-2, 0, 1), -2, 2)
    with pytest.raises(InputError, match="integers"):
        RealAlgebraic((0.5, 1), 0, 1)
    assert exactly_zero(sp.sqrt(3 + 2 * sp.sqrt(2)) - 1 - sp.sqrt(2))
    assert not exactly_zero(sp.sqrt(2) + sp.sqrt(3) - sp.Rational(314626, 100000))


def test_mechanism_with_an_algebraic_parameter():
    from orthoglide_cas.mechanism import RealAlgebraic

    h = RealAlgebraic.sqrt(2, 1, 2)
    mech = Mechanism(name="slider", joints=["rho"], pose=["x"], constraints=["rho^2 - x^2 - h^2"],
                     params={"h": h}, home={"x": 1, "rho": sp.sqrt(3)})
    assert mech.F[0] == mech.joints[0] ** 2 - mech.pose[0] ** 2 - 2
    assert mech.algebraic_params == {mech.symbols["h"]: h}
    other = Mechanism(name="slider", joints=["rho"], pose=["x"],
                      constraints=["rho^2 - x^2 - h^2"], params={"h": 3},
                      home={"x": 4, "rho": 5})
    assert mech.structure_key != other.structure_key
    assert np.allclose(mech.constraint_values([1.0], [3.0 ** 0.5]), [0.0])
    with pytest.raises(InputError, match="home is not on constraints"):
        Mechanism(name="slider", joints=["rho"], pose=["x"], constraints=["rho^2 - x^2 - h^2"],
                  params={"h": h}, home={"x": 1, "rho": sp.sqrt(3) + sp.Rational(1, 10**30)})


# ----------------------------------------------------------------------------------------
# issue 20: a scaled circle is an angle; actuator limits are the mechanism's own
# ----------------------------------------------------------------------------------------

@pytest.mark.parametrize("relation, point, pairs", [
    ("2*c^2 + 2*s^2 - 2", ("3/5", "4/5"), ((0, 1),)),
    ("-c^2/3 - s^2/3 + 1/3", ("3/5", "4/5"), ((0, 1),)),
    ("c^2 + 2*s^2 - 1", ("1/3", "2/3"), ()), ("c^2 + s^2 - 2", ("7/5", "1/5"), ())])
def test_a_scaled_unit_circle_is_an_angle_pair(relation, point, pairs):
    c, s = (sp.Rational(v) for v in point)
    mech = Mechanism(name="crank", joints=["rho"], pose=["c", "s"], constraints=["rho - c - s"],
                     relations=[relation], home={"c": c, "s": s, "rho": c + s})
    assert mech.angle_pairs == pairs


def test_actuator_limits_are_kept_apart_from_the_ranges():
    mech = Mechanism(name="slider", joints=["r"], pose=["x"], constraints=["x - r"],
                     home={"x": 0, "r": 0},
                     limits={"r": [-5, 5], "r_dot": ["-1/2", 2], "r_ddot": [-3, 3]})
    assert dict(mech.limits) == {"r": (-5, 5)}
    assert mech.actuator_limits == {"r": {"velocity": (sp.Rational(-1, 2), 2),
                                          "acceleration": (-3, 3)}}
    assert mech.with_params().actuator_limits == mech.actuator_limits
    for bad, match in (({"x_dot": [0, 1]}, "not a joint or pose variable"),
                       ({"r_dot": [1, 0]}, "low < high")):
        with pytest.raises(InputError, match=match):
            Mechanism(name="slider", joints=["r"], pose=["x"], constraints=["x - r"],
                      home={"x": 0, "r": 0}, limits=bad)
