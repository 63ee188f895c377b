"""Certified evaluation: every proof checked against independent computations.

Never a false proof: circles crossing the parallel singular surface, leaving the workspace,
balls containing singular configurations; property tests that every enclosure contains the
float result of the numeric code.
"""

from __future__ import annotations

import functools
import json
import math

import mpmath
import numpy as np
import pytest
import sympy as sp
from flint import arb, fmpz_mpoly_ctx
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from orthoglide_cas import certify as C
from orthoglide_cas import kinematics as kin
from orthoglide_cas.algebra.balls import eval_terms, hull, sympy_terms, to_arb
from orthoglide_cas.base.paper import TABLE2, table2_tolerance, table2_value
from orthoglide_cas.cli import main
from orthoglide_cas.errors import PAPER_MODEL, project_rss
from orthoglide_cas.mechanisms.orthoglide import RHO_SYMBOLS, L
from orthoglide_cas.path.trajectory import Circle, Segment, joint_motion, paper_trajectory

SETTINGS = settings(max_examples=25, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow])
CROSSING = Circle((100, 100, 100), radius=100)  # meets det(A) = 0 near t = 0.3764 s
LEAVING = Circle((280, 0, 100))  # leaves the workspace near t = 0.1955 s


def coords(bound=150.0):
    return st.tuples(*[st.floats(-bound, bound, allow_nan=False)] * 3)


# ------------------------------------------------------------------------------ helpers


def test_eval_terms_matches_exact_integer_evaluation():
    ctx = fmpz_mpoly_ctx.get(("a", "b", "c"), "lex")
    a, b, c = ctx.gens()
    poly = 3 * a**4 * b - 7 * a * b**2 * c**3 + 11 * c**5 - 2
    terms = [(tuple(int(e) for e in exps), arb(coeff)) for exps, coeff in poly.to_dict().items()]
    for point in [(1, 2, 3), (-4, 0, 5), (7, -3, -2)]:
        exact = poly(*point)
        assert eval_terms(terms, [arb(v) for v in point]).contains(arb(int(exact)))
        assert not eval_terms(terms, [arb(v) for v in point]).contains(arb(int(exact) + 1))
    # on a ball containing 0, where arb ** n is nan in python-flint 0.9: finite, and holds the
    # values 9 at a = 0 and 5 at a = 1
    ball = eval_terms(terms, [arb(0, 1), arb(1), arb(1)])
    assert ball.is_finite() and ball.contains(9) and ball.contains(5)


# ------------------------------------------------------------------- point certificates


def _mp_ikp(X, mode, l=310):
    mpmath.mp.dps = 50
    x = [mpmath.mpf(v) for v in X]
    return [x[i] + mode[i] * mpmath.sqrt(l**2 - x[(i + 1) % 3] ** 2 - x[(i + 2) % 3] ** 2)
            for i in range(3)]


@given(coords(), st.sampled_from(kin.WORKING_MODES))
@SETTINGS
def test_ikp_boxes_hold_the_true_solution_and_the_float(X, mode):
    cert = C.certify_ikp(list(X), mode=mode)
    assert cert.status.tolist() == ["proved"]
    assert cert.contains(kin.ikp(np.array(X), mode))[0]
    true = _mp_ikp(X, mode)
    for i in range(3):
        assert mpmath.mpf(cert.lower[i, 0]) <= true[i] <= mpmath.mpf(cert.upper[i, 0])
    assert cert.max_radius < 1e-6


def test_ikp_rejects_wrong_candidates_and_wrong_modes():
    X = np.array([10.0, -20.0, 30.0])
    rho = kin.ikp(X)
    assert C.certify_ikp(X, rho + np.array([0, 1e-3, 0])).status.tolist() == ["disproved"]
    # the '-++' solution is not the '+++' one
    other = kin.ikp(X, "-++")
    assert C.certify_ikp(X, other, mode="+++").status.tolist() != ["proved"]
    assert C.certify_ikp(X, other, mode="-++").status.tolist() == ["proved"]


def test_ikp_never_proves_on_a_ball_touching_the_workspace_boundary():
    # y^2 + z^2 = l^2 inside the ball: rho_1 - x = 0 there (serial singularity)
    X = [arb(0), arb(310, 1e-9), arb(0)]
    cert = C.certify_ikp([X], rho=np.array([[310.0], [310.0], [310.0]]))
    assert cert.status.tolist() != ["proved"]


def _mp_dkp(rho, X0, l=310):
    mpmath.mp.dps = 50
    r = [mpmath.mpf(v) for v in rho]

    def F(x, y, z):
        P = [x, y, z]
        return [sum((P[j] - (r[i] if i == j else 0)) ** 2 for j in range(3)) - l**2
                for i in range(3)]

    return mpmath.findroot(F, [mpmath.mpf(v) for v in X0])


@given(coords(120.0))
@SETTINGS
def test_dkp_boxes_hold_the_high_precision_solution(X):
    X = np.array(X)
    rho = kin.ikp(X)
    if abs(kin.det_a(X, rho)) < 1e3:
        return  # too close to a singularity for the float DKP formula; covered below
    X_float = kin.dkp(rho)
    cert = C.certify_dkp(rho, X_float)
    assert cert.status.tolist() == ["proved"]
    assert cert.contains(X_float)[0]
    true = _mp_dkp(rho, X_float)
    for i in range(3):
        assert mpmath.mpf(cert.lower[i, 0]) <= true[i] <= mpmath.mpf(cert.upper[i, 0])


def test_dkp_second_assembly_mode_and_array_input():
    rho = kin.ikp(np.array([[0.0, 20.0, -50.0], [0.0, 10.0, 40.0], [0.0, -30.0, 60.0]]))
    for assembly in (-1, 1):
        cert = C.certify_dkp(rho, assembly=assembly)
        assert cert.all_proved
        # the certified box of one mode never holds the other mode's solution
        other = kin.dkp(rho, -assembly)
        assert not np.any(cert.contains(other))


def test_dkp_never_proves_on_a_ball_containing_a_singular_configuration():
    sing = C.locate_parallel_singularity(CROSSING)
    assert sing is not None
    rho_balls = [hull(lo, hi) for lo, hi in sing["rho"]]
    X_mid = np.array([0.5 * (lo + hi) for lo, hi in sing["X"]])
    for assembly in (-1, 1):
        cert = C.certify_dkp([rho_balls], X_mid, assembly=assembly)
        assert cert.status.tolist() != ["proved"]


def test_dkp_near_singularity_boxes_are_separate_and_correct():
    # a float rho a hair away from the singular configuration, on the side where both
    # assembly modes are real (+1e-4 on rho3 is the side with none): two solutions 0.2 mm apart
    sing = C.locate_parallel_singularity(CROSSING)
    rho = np.array([0.5 * (lo + hi) for lo, hi in sing["rho"]])
    rho[2] -= 1e-4
    proved = {}
    for assembly in (-1, 1):
        X = kin.dkp(rho, assembly)
        cert = C.certify_dkp(rho, X, assembly=assembly)
        assert cert.all_proved
        proved[assembly] = cert
        true = _mp_dkp(rho, X)
        assert all(cert.lower[i, 0] <= float(true[i]) <= cert.upper[i, 0] for i in range(3))
    assert not np.any(proved[-1].contains(kin.dkp(rho, 1)))
    assert not np.any(proved[1].contains(kin.dkp(rho, -1)))


# --------------------------------------------------------- whole-trajectory certificates


@pytest.mark.parametrize("name", ["T1", "T2", "T3", "T4", "T5"])
def test_paper_circles_are_certified_regular_for_all_t(name):
    claims = C.certify_path(paper_trajectory(name))
    assert [c.status for c in claims] == ["proved"] * 3
    assert claims[1].data["sign"] == kin.DEFAULT_ASSEMBLY
    # the certified lower bound of |det(A)| is below every sampled value
    m = joint_motion(paper_trajectory(name), samples=2001)
    assert claims[1].data["abs_lower"] <= np.min(np.abs(kin.det_a(m.X, m.rho)))
    assert claims[0].data["min_radicand_lower_mm2"] <= np.min(kin.radicands(m.X, 310.0))


def _numeric_crossing(traj, f, lo=0.0, hi=None):
    t = np.linspace(lo, traj.duration if hi is None else hi, 200001)
    values = f(traj.position(t))
    idx = np.flatnonzero(np.sign(values[1:]) != np.sign(values[:-1]))
    return t[idx], t[idx + 1]


def test_circle_crossing_the_parallel_singularity_is_disproved_where_it_crosses():
    claims = C.certify_path(CROSSING)
    status = {c.claim: c.status for c in claims}
    assert status == {"workspace": "proved", "det_A_nonzero": "disproved",
                      "det_B_nonzero": "proved"}
    t1, t2 = claims[1].data["t_range"]
    a, b = _numeric_crossing(CROSSING, lambda X: kin.det_a(X, kin.ikp(X)))
    assert any(a[k] - 1e-9 <= t2 and t1 <= b[k] + 1e-9 for k in range(len(a)))


def test_circle_leaving_the_workspace_is_disproved_and_nothing_else_is_proved():
    cert = C.certify_trajectory(LEAVING, width=1e-3, samples=5)
    status = {c.claim: c.status for c in cert.claims}
    assert status["workspace"] == "disproved"
    assert status["det_B_nonzero"] == "disproved"
    assert "proved" not in status.values()
    t_bad = cert.claim("workspace").data["t_range"][0]
    assert np.min(kin.radicands(LEAVING.position([t_bad]), 310.0)) < 0
    t1, t2 = cert.claim("workspace").data["boundary_t_range"]
    a, b = _numeric_crossing(LEAVING, lambda X: kin.radicands(X, 310.0)[1])
    assert np.any((a <= t2 + 1e-9) & (b >= t1 - 1e-9))
    assert cert.exit_status == 1


def test_circle_tangent_to_the_workspace_boundary_is_never_proved():
    # x = 270 + 40 sin(theta) reaches x = l = 310 at theta = pi/2: R2 = l^2 - x^2 has a double
    # zero there and is positive elsewhere
    traj = Circle((270, 0, 0), 40)
    exact = C.circle_workspace_exact(traj)
    assert exact["R2"] == {"real_roots": 2, "positive": False} and not exact["inside"]
    claims = {c.claim: c for c in C.certify_path(traj)}
    # subdivision alone cannot decide a tangency; the exact engine disproves "> 0 for all t"
    assert claims["workspace"].status == "disproved"
    assert "exact root counting" in claims["workspace"].detail
    lo, hi = claims["workspace"].data["t_ranges"][0]
    t = np.linspace(0, 1, 1000001)
    t_star = t[np.argmin(np.abs(traj.law.s(t) - 0.25))]  # theta = pi/2
    assert lo - 2e-6 <= t_star <= hi + 2e-6
    assert claims["det_B_nonzero"].status == "disproved"  # R2 = 0 there, so X_2 = rho_2
    assert claims["det_A_nonzero"].status != "proved"


def test_exact_root_counting_agrees_on_the_paper_circles_and_a_degenerate_one():
    for name in ("T1", "T2", "T3", "T4", "T5"):
        assert C.circle_workspace_exact(paper_trajectory(name))["inside"]
    assert not C.circle_workspace_exact(LEAVING)["inside"]
    # R3 = l^2 - r^2 = 0 identically on this circle
    assert C.circle_workspace_exact(Circle((0, 0, 0), 310))["R3"]["real_roots"] == -1


def test_exact_root_counting_decides_far_away_circles_at_once():
    # |x| >= 1e300 - 40 > l all along: R2 and R3 are negative for every theta, by one exact
    # comparison (root isolation on 600-digit coefficients took minutes)
    exact = C.circle_workspace_exact(Circle((1e300, 0, 0)))
    assert not exact["inside"] and exact["R1"]["positive"]
    assert exact["R2"] == exact["R3"] == {"real_roots": 0, "positive": False}
    # near the threshold: x in [350, 430], and z = 311 out of the plane; dense samples agree
    for traj, key in ((Circle((390, 0, 0)), "R2"), (Circle((0, 0, 311), 1), "R1")):
        assert C.circle_workspace_exact(traj)[key] == {"real_roots": 0, "positive": False}
        rad = kin.radicands(traj.position(np.linspace(0, 1, 2001)), 310.0)[int(key[1]) - 1]
        assert np.all(rad < 0)


def test_no_false_disproof_across_a_stretch_outside_the_workspace():
    # det(A) has opposite signs before and after the path's excursion out of the workspace,
    # with no zero inside it: the intermediate value theorem does not apply across the gap
    traj = Circle((-7.3, -9.9, 278.8), 155.5, "xy")
    t = np.linspace(0, 1, 20001)
    X = traj.position(t)
    inside = np.all(kin.radicands(X, 310.0) > 0, axis=0)
    signs = np.sign(kin.det_a(X[:, inside], kin.ikp(X[:, inside])))
    assert set(signs) == {-1.0, 1.0} and not inside.all()
    claims = {c.claim: c for c in C.certify_path(traj)}
    assert claims["workspace"].status == "disproved"
    assert claims["det_A_nonzero"].status == "undecided"


@given(st.tuples(st.floats(-150, 150), st.floats(-150, 150), st.floats(-150, 150)),
       st.floats(20, 160), st.sampled_from(["xy", "yz", "zx"]))
@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
def test_path_claims_agree_with_dense_numeric_sampling(center, radius, plane):
    traj = Circle(center, radius, plane)
    claims = {c.claim: c for c in C.certify_path(traj)}
    t = np.linspace(0, 1, 20001)
    X = traj.position(t)
    rad = kin.radicands(X, 310.0)
    inside = np.all(rad > 0)
    exact = C.circle_workspace_exact(traj)["inside"]  # independent engine: root counting
    # the subdivision alone never contradicts root counting: the workspace claim runs both
    # and says so when they disagree (a proof against a real zero, or the reverse)
    assert claims["workspace"].data["exact_root_counting"]["inside"] == exact
    assert "engines disagree" not in claims["workspace"].detail
    if claims["workspace"].proved:
        assert inside and exact
    if claims["workspace"].status == "disproved":
        assert not exact
        tb = claims["workspace"].data["t_range"][0]
        assert np.min(kin.radicands(traj.position([tb]), 310.0)) < 0
    if claims["det_A_nonzero"].proved:
        assert inside
        det = kin.det_a(X, kin.ikp(X))
        assert np.all(np.sign(det) == claims["det_A_nonzero"].data["sign"])
    if claims["det_A_nonzero"].status == "disproved":
        t1, t2 = claims["det_A_nonzero"].data["t_range"]
        Xs = traj.position(np.linspace(t1, t2, 1001))
        assert np.all(kin.radicands(Xs, 310.0) > 0)  # the IVT bracket is inside the workspace
        d = kin.det_a(Xs, kin.ikp(Xs))
        assert d[0] * d[-1] <= 0 or min(abs(d)) < 1e-3
    if claims["det_B_nonzero"].proved:
        assert inside


def test_segment_through_the_home_pose_is_certified():
    claims = C.certify_path(Segment((-50, 0, 0), (50, 20, -10)))
    assert all(c.proved for c in claims)


# ------------------------------------------------------------------- certified extrema


def _refined_numeric(traj, axis, model=PAPER_MODEL, scale=1e3):
    def dx(t):
        X, Xd, Xdd = traj.position(t), traj.velocity(t), traj.acceleration(t)
        rho = kin.ikp(X)
        rhod = kin.joint_velocities(X, rho, Xd)
        rhodd = kin.joint_accelerations(X, rho, Xd, rhod, Xdd)
        return scale * project_rss(kin.dx_drho(X, rho), model(rhod, rhodd))[axis]

    t = np.linspace(0, traj.duration, 20001)
    v = dx(t)
    k = int(np.argmax(v))
    fine = np.linspace(t[max(k - 1, 0)], t[min(k + 1, t.size - 1)], 20001)
    peak = float(np.max(dx(fine)))
    # time average by the trapezoid rule on a fine grid (error ~1e-10 relative here)
    tt = np.linspace(0, traj.duration, 400001)
    vv = dx(tt)
    mean = float((vv.sum() - 0.5 * (vv[0] + vv[-1])) / (tt.size - 1))
    return peak, mean


def test_certified_maxima_and_means_of_T3_at_width_1e6_contain_refined_numerics():
    mx, mean = C.certify_extrema(paper_trajectory("T3"), width=1e-6)
    assert mx.proved and mean.proved
    for i in range(3):
        lo, hi = mx.data["lower_mm"][i], mx.data["upper_mm"][i]
        assert (hi - lo) <= 1e-6 * lo
        peak, avg = _refined_numeric(paper_trajectory("T3"), i)
        assert lo * (1 - 1e-12) <= peak <= hi * (1 + 1e-12)
        mlo, mhi = mean.data["lower_mm"][i], mean.data["upper_mm"][i]
        assert (mhi - mlo) <= 1e-6 * mlo
        assert mlo - 1e-9 <= avg <= mhi + 1e-9


@pytest.mark.parametrize("name", ["T1", "T2", "T4", "T5"])
def test_table2_maxima_come_with_a_proof(name):
    mx, mean = C.certify_extrema(paper_trajectory(name), width=1e-4)
    assert mx.proved and mean.proved
    for i, axis in enumerate("xyz"):
        pmax, pmean = TABLE2[name][axis]
        for claim, printed in ((mx, pmax), (mean, pmean)):
            lo, hi = claim.data["lower_mm"][i], claim.data["upper_mm"][i]
            value, tol = table2_value(printed), table2_tolerance(printed)
            assert lo <= value + tol and hi >= value - tol, (name, axis, claim.claim)
        # the 2001-sample maximum of the numeric code never exceeds the certified bound
        assert max(joint_motion_max(name, i), 0) <= mx.data["upper_mm"][i]


def joint_motion_max(name, i):
    from orthoglide_cas.errors import trajectory_errors

    return trajectory_errors(joint_motion(paper_trajectory(name))).max_mm[i]


def test_other_error_model_and_scale():
    # k = (1, 0, 0), scale 1: |dX_i| is the row norm of dX/drho
    traj = Circle((30, -20, 10), 25, "yz")
    mx, _ = C.certify_extrema(traj, width=1e-5, model=(1, 0, 0), scale=1)
    t = np.linspace(0, 1, 20001)
    X = traj.position(t)
    norms = np.sqrt((kin.dx_drho(X, kin.ikp(X)) ** 2).sum(axis=1))
    for i in range(3):
        assert np.max(norms[i]) <= mx.data["upper_mm"][i]
        assert np.max(norms[i]) >= mx.data["lower_mm"][i] * (1 - 1e-6)


def test_extrema_are_undecided_on_a_singular_circle():
    mx, mean = C.certify_extrema(CROSSING, width=1e-3)
    assert mx.status == mean.status == "undecided"


def test_width_is_validated():
    from orthoglide_cas.base.exceptions import InputError

    with pytest.raises(InputError):
        C.certify_extrema(paper_trajectory("T1"), width=0)


# ---------------------------------------------------- enclosures vs the numeric code


@given(st.floats(0, 1), coords(120.0), st.floats(5, 60), st.sampled_from(["xy", "yz", "zx"]))
@SETTINGS
def test_every_enclosure_contains_the_numeric_float(t, center, radius, plane):
    traj = Circle(center, radius, plane)
    X = traj.position([t])
    if np.min(kin.radicands(X, 310.0)) < 1.0:
        return
    enc = C.enclose_at(traj, t)
    rho = kin.ikp(X)
    if abs(kin.det_a(X, rho)[0]) < 1e3:
        return
    Xd, Xdd = traj.velocity([t]), traj.acceleration([t])
    rhod = kin.joint_velocities(X, rho, Xd)
    rhodd = kin.joint_accelerations(X, rho, Xd, rhod, Xdd)
    dX = 1e3 * project_rss(kin.dx_drho(X, rho), PAPER_MODEL(rhod, rhodd))

    def inside(bounds, value):
        lo, hi = bounds
        tol = 1e-9 * (1 + abs(value))
        return lo - tol <= value <= hi + tol

    for i in range(3):
        assert inside(enc["X"][i], X[i, 0])
        assert inside(enc["rho"][i], rho[i, 0])
        assert inside(enc["rhod"][i], rhod[i, 0])
        assert inside(enc["rhodd"][i], rhodd[i, 0])
        assert inside(enc["dX"][i], dX[i, 0])
    assert inside(enc["detA"], kin.det_a(X, rho)[0])
    assert inside(enc["detB"], kin.det_b(X, rho)[0])


def test_bad_point_input_is_an_input_error():
    from orthoglide_cas.base.exceptions import InputError

    with pytest.raises(InputError, match="finite"):
        C.enclose_at(paper_trajectory("T1"), float("nan"))
    with pytest.raises(InputError, match="number"):
        C.enclose_at(paper_trajectory("T1"), "soon")
    with pytest.raises(InputError, match="3 rows"):
        C.certify_ikp([0.0, 0.0, 0.0], rho=[[1.0, 2.0]])
    with pytest.raises(InputError, match="non-finite"):
        C.certify_dkp([310.0, 310.0, 310.0], X=[np.nan, 0.0, 0.0])


def test_enclosures_are_tight():
    enc = C.enclose_at(paper_trajectory("T5"), 0.3)
    for lo, hi in enc["dX"]:
        assert hi - lo < 1e-12 * max(1.0, hi)


# ----------------------------------------------------------- projection certificates


def test_projection_certificates_along_T2_and_a_perturbed_upsilon():
    claims = {c.claim: c for c in C.projection_certificates(paper_trajectory("T2"), 21)}
    assert all(c.proved for c in claims.values()), claims
    # Upsilon is not vacuous: a box shifted by 1e-6 mm excludes 0
    traj = paper_trajectory("T2")
    c, s = sp.symbols("c s", real=True)
    polys = C.upsilon_polynomials(traj)
    t = 0.3
    X = traj.position([t])
    rho = kin.ikp(X)[:, 0] + 1e-6
    sn, cs = (2 * arb(float(traj.law.s(t)))).sin_cos_pi()  # the circle's angle 2 pi s(t/T)
    values = [eval_terms(sympy_terms(g, (*RHO_SYMBOLS, c, s)), [arb(v) for v in rho] + [cs, sn])
              for g in polys if g.free_symbols & set(RHO_SYMBOLS)]
    assert not all(v.contains(0) for v in values)


def test_upsilon_is_the_substitution_of_the_circle_into_F():
    traj = paper_trajectory("T4")
    c, s = sp.symbols("c s", real=True)
    x, y, z = 80 + 40 * s, 80 + 40 * c, 80
    from orthoglide_cas.mechanisms.orthoglide import constraints

    substituted = [sp.expand(f.subs({sp.Symbol("x", real=True): x, sp.Symbol("y", real=True): y,
                                     sp.Symbol("z", real=True): z}))
                   for f in constraints(310)] + [c**2 + s**2 - 1]
    gens = (*RHO_SYMBOLS, c, s)
    ours = sp.groebner(C.upsilon_polynomials(traj), *gens, order="lex")
    theirs = sp.groebner(substituted, *gens, order="lex")
    assert ours.exprs == theirs.exprs


def test_epsilon_is_Q_minus_4l2M_not_the_printed_minus_16():
    r1, r2, r3 = RHO_SYMBOLS
    M = r1**2 * r2**2 + r1**2 * r3**2 + r2**2 * r3**2
    Q = (r1**4 * r2**2 + r1**4 * r3**2 + r1**2 * r2**4 + 2 * r1**2 * r2**2 * r3**2
         + r1**2 * r3**4 + r2**4 * r3**2 + r2**2 * r3**4)
    assert sp.expand(C.epsilon_polynomial(None) - (Q - 4 * L**2 * M)) == 0
    assert sp.expand(C.epsilon_polynomial(310) - (Q - 16 * M)) != 0


@functools.lru_cache(maxsize=1)
def _xi_terms():
    xi = C.xi_polynomial()
    return sympy_terms(xi, sorted(xi.free_symbols, key=lambda v: "xyzl".index(v.name)))


def _xi_ball(X):
    return eval_terms(_xi_terms(), [to_arb(float(v)) for v in X] + [arb(310)])


def test_xi_is_the_product_of_det_A_over_the_eight_working_modes():
    # independent derivation: the resultant chain Res_rho1(Res_rho2(Res_rho3(det A, F3), F2), F1)
    # in python-flint is the product of det(A) over the 8 IKP branches; it factors as the
    # degree-14 surface times the sphere to the 5th power, the shared xi as P14 * sphere^2
    from orthoglide_cas.mechanisms.orthoglide import flint_constraints

    polys, ctx = flint_constraints(310)
    x, y, z, r1, r2, r3 = ctx.gens()
    det = -r1 * r2 * r3 + r1 * r2 * z + r1 * r3 * y + r2 * r3 * x
    res = det.resultant(polys[2], "rho3").resultant(polys[1], "rho2").resultant(polys[0], "rho1")
    _, factors = res.factor()
    assert sorted((int(f.total_degree()), m) for f, m in factors) == [(2, 5), (14, 1)]
    rng = np.random.default_rng(4)
    ratios = []
    for _ in range(5):
        X = rng.uniform(-100, 100, 3)
        prod = np.prod([kin.det_a(X, kin.ikp(X, m)) / 8 for m in kin.WORKING_MODES])
        sphere = float(X @ X) - 310.0**2
        ratios.append(prod / (float(_xi_ball(X).mid()) * sphere**3))
    assert np.allclose(ratios, ratios[0], rtol=1e-8)
    assert sp.Poly(C.xi_polynomial()).total_degree() == 18
    # it vanishes on the sphere |X| = l, and not at the home pose
    assert _xi_ball([310.0, 0.0, 0.0]).contains(0)
    assert not _xi_ball([0.0, 0.0, 0.0]).contains(0)


def test_epsilon_and_xi_enclose_zero_at_the_certified_singular_configuration():
    sing = C.locate_parallel_singularity(CROSSING)
    assert sing["epsilon_encloses_zero"] and sing["xi_encloses_zero"]
    # the paper's printed Eq. 5 (-16 M instead of -4 l^2 M) does not vanish there
    r1, r2, r3 = RHO_SYMBOLS
    M = r1**2 * r2**2 + r1**2 * r3**2 + r2**2 * r3**2
    printed = sp.expand(C.epsilon_polynomial(None) + 4 * L**2 * M - 16 * M)
    rho = [hull(lo, hi) for lo, hi in sing["rho"]]
    assert not eval_terms(sympy_terms(printed, RHO_SYMBOLS), rho).contains(0)
    t1, t2 = sing["t_range"]
    assert t2 - t1 < 1e-9
    # and exclude it a little way off, where det(A) is certified nonzero
    off = C.enclose_at(CROSSING, t1 - 1e-3)
    assert off["detA"][0] > 0 or off["detA"][1] < 0


# ------------------------------------------------------------------------------- CLI


def test_cli_json_reports_every_claim(capsys):
    status = main(["certify", "--trajectory", "T3", "--width", "1e-3", "--samples", "5",
                   "--json"])
    out = json.loads(capsys.readouterr().out)
    assert status == 0 and out["all_proved"]
    claims = {c["claim"]: c for c in out["claims"]}
    assert {c["status"] for c in out["claims"]} == {"proved"}
    assert len(claims["max_abs_error"]["lower_mm"]) == 3
    assert all(lo <= hi for lo, hi in zip(claims["max_abs_error"]["lower_mm"],
                                          claims["max_abs_error"]["upper_mm"], strict=True))


def test_cli_disproved_claim_exits_1_and_names_the_t_range(capsys):
    status = main(["certify", "--center", "100", "100", "100", "--radius", "100",
                   "--width", "1e-3", "--samples", "5"])
    out = capsys.readouterr().out
    assert status == 1
    assert "[disproved] det_A_nonzero" in out and "t in [0.3763" in out


def test_cli_bad_input_exits_2(capsys):
    assert main(["certify", "--trajectory", "T1", "--radius", "30"]) == 2
    assert "error" in capsys.readouterr().err
    assert main(["certify", "--center", "0", "0", "0", "--radius", "-3"]) == 2
    for argv in (["certify", "--trajectory", "T1", "--width", "0"],
                 ["certify", "--center", "1", "2"],
                 ["certify"]):
        with pytest.raises(SystemExit) as exc:
            main(argv)
        assert exc.value.code == 2


# --------------------------------------------------------------------- reproduce stage


def test_reproduce_stage_writes_certificates(tmp_path, monkeypatch):
    from orthoglide_cas.report import STAGES
    from orthoglide_cas.report import certify_stage as stage

    table2 = next(s for s in STAGES if s.__name__.lstrip("_") == "stage_table2")

    monkeypatch.setattr(stage, "REPRODUCE_WIDTH", 1e-3)
    monkeypatch.setattr(stage, "REPRODUCE_SAMPLES", 5)
    context = {"summary": [], "samples": 201}
    table2(tmp_path, context)
    files = stage.stage_certificates(tmp_path, context)
    assert files == ["certificates.json", "table2_certified.csv", "table2_certified.md"]
    data = json.loads((tmp_path / "certificates.json").read_text())
    assert data["all_proved"] and data["width"] == 1e-3
    rows = data["table2_certified"]
    assert len(rows) == 15 and all(r["paper_max_consistent"] for r in rows)
    # the numeric sampled maxima never exceed the certified upper bounds
    assert all(r["max_mm"] <= r["max_upper_mm"] for r in rows)
    header = (tmp_path / "table2_certified.csv").read_text().splitlines()[0]
    assert header.split(",") == list(stage.CERTIFIED_COLUMNS)
    assert context["certificates"]["proved"] == context["certificates"]["claims"]
    assert math.isfinite(rows[0]["mean_lower_mm"])
