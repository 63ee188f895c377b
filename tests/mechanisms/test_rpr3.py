"""The planar 3-RPR (issue 14, step 1): the robot, its exact platform, its certified DKP."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
import sympy as sp
from flint import arb

from orthoglide_cas.algebra.balls import eval_terms, hull, sympy_terms
from orthoglide_cas.algebra.elimination import eliminate
from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.cli import main
from orthoglide_cas.kinematics import solvers
from orthoglide_cas.mechanism import RealAlgebraic
from orthoglide_cas.mechanisms import BUILTINS, RPR3, make_3rpr
from orthoglide_cas.mechanisms.rpr3 import dkp_univariate, phi

SIX = (14.98, 15.38, 12.0)
#: joint vectors and their number of real assembly modes
COUNTS = [(SIX, 6), ((15.0, 15.0, 15.0), 6), ((16.0, 20.0, 12.0), 4), ((14.98, 16.0, 12.0), 4),
          ((5.0, 25.0, 20.0), 2), ((30.0, 10.0, 20.0), 2), ((2.0, 20.0, 10.0), 0)]


def test_builtin_and_exact_platform():
    assert BUILTINS["3rpr"] is RPR3
    h = RPR3.params["b3y"]
    assert isinstance(h, RealAlgebraic) and h.lo == 16 and h.hi == 17
    p, b2 = RPR3.params["b3x"], RPR3.params["b2x"]
    # the sides come back exactly
    assert b2 == sp.Rational("17.04")
    assert p**2 + h.value**2 == sp.Rational("20.84") ** 2
    assert sp.expand((p - b2) ** 2 + h.value**2) == sp.Rational("16.54") ** 2
    assert [s.name for s in RPR3.pose] == ["x", "y", "c", "s"]
    assert RPR3.angle_pairs == ((2, 3),)
    assert solvers.home_label(RPR3, "ikp") == "+++"


def _box_encloses_zero(mech, sol, rho):
    gens = (*mech.pose, *mech.joints)
    balls = [hull(float(lo), float(hi)) for lo, hi in zip(sol.lower, sol.upper, strict=True)]
    balls += [arb(float(v)) for v in rho]
    for e in (*mech.F, *mech.R):
        assert eval_terms(sympy_terms(e, gens), balls).contains(0)


def test_six_modes_certified_and_exact_in_their_boxes():
    sols = solvers.dkp_solutions(RPR3, SIX)
    assert len(sols) == 6
    for s in sols:
        assert s.proved
        assert np.all(s.lower <= s.value) and np.all(s.value <= s.upper)
        _box_encloses_zero(RPR3, s, SIX)
    # six distinct poses, three of each sign of det A
    assert sorted(s.label for s in sols) == ["+", "+", "+", "-", "-", "-"]
    assert len({tuple(np.round(s.value, 6)) for s in sols}) == 6


@pytest.mark.parametrize(("rho", "count"), COUNTS)
def test_count_equals_univariate_real_roots(rho, count):
    sols = solvers.dkp_solutions(RPR3, rho)
    uni = dkp_univariate(RPR3, rho)
    assert len(sols) == count == len(uni.real_roots())
    assert all(s.proved for s in sols)
    # each root is tan(phi/2) of one solution
    ts = sorted(float(r.mid()) for r in uni.real_roots())
    assert np.allclose(ts, sorted(math.tan(float(phi(s.value)) / 2) for s in sols),
                       rtol=1e-9, atol=1e-9)


def test_univariate_agrees_with_the_generic_elimination():
    uni = dkp_univariate(RPR3, SIX)
    h, alg = uni.algebraic
    x, y, c, s = RPR3.pose
    t = uni.t
    rational = {k: v for k, v in RPR3.param_values.items() if k != h}
    values = dict(zip(RPR3.joints, [sp.Rational(str(v)) for v in SIX], strict=True))
    polys = [e.xreplace({**rational, **values}) for e in RPR3.constraints]
    polys += [*RPR3.relations, (1 + c) * t - s, alg.minpoly(h)]
    el = eliminate(polys, eliminate=[x, y, c, s], keep=[t, h], engine="flint")
    gen = next(g for g in el.generators if g.has(t))
    a = sp.Poly(sp.expand(gen.xreplace({h: alg.value})), t, extension=alg.value).monic()
    b = sp.Poly(sp.expand(uni.poly.xreplace({h: alg.value})), t, extension=alg.value).monic()
    assert a == b
    assert uni.degree == 6 and [sp.Poly(f, t).degree() for f, _m in uni.factors()] == [6]
    assert sp.Poly(uni.norm, t).degree() == 12


def test_symbolic_univariate_specialises():
    sym = dkp_univariate(RPR3)
    assert sym.degree == 6
    assert {v.name for v in sym.poly.free_symbols} == {"t", "b3y", "rho1", "rho2", "rho3"}
    num = dkp_univariate(RPR3, SIX)
    spec = sym.poly.xreplace(dict(zip(RPR3.joints, [sp.Rational(str(v)) for v in SIX],
                                      strict=True)))
    h = num.algebraic[0]
    ratio = sp.cancel(sp.expand(spec) / num.poly)
    assert ratio.is_number or ratio.free_symbols <= {h}


def test_ikp_of_dkp_is_rho_and_phi_in_range():
    for s in solvers.dkp_solutions(RPR3, SIX):
        a = float(phi(s.value))
        assert -math.pi < a <= math.pi
        ik = [k for k in solvers.ikp_solutions(RPR3, s.value) if k.label == "+++"]
        assert len(ik) == 1 and ik[0].proved
        assert np.allclose(ik[0].value, SIX, rtol=0, atol=1e-9)


def test_rational_platform_by_points():
    mech = make_3rpr(platform=[(0, 0), (3, 0), (0, 4)], home_pose=(5, 5, 1, 0))
    assert not mech.algebraic_params
    uni = dkp_univariate(mech, (7.0, 8.0, 9.0))
    assert uni.field == "Q"
    sols = solvers.dkp_solutions(mech, [7.0, 8.0, 9.0])
    assert len(sols) == len(uni.real_roots()) and all(s.proved for s in sols)


@pytest.mark.parametrize(("kwargs", "words"), [
    ({"sides": (1, 2, 4)}, "triangle inequality"),
    ({"sides": (1, 1, 2)}, "triangle inequality"),
    ({"sides": (0, 2, 2)}, "sides[0]"),
    ({"sides": (-3, 2, 2)}, "sides[0]"),
    ({"platform": [(0, 0), (1, 1), (2, 2)]}, "collinear"),
    ({"platform": [(0, 0), (1, 1)]}, "three points"),
    ({"sides": (3, 4, 5), "platform": [(0, 0), (3, 0), (0, 4)]}, "not both"),
])
def test_malformed_platform_one_line(kwargs, words):
    with pytest.raises(InputError) as info:
        make_3rpr(**kwargs)
    assert words in str(info.value) and "\n" not in str(info.value)


def test_cli_dkp_json_shape(capsys):
    assert main(["dkp", "--robot", "3rpr", *map(str, SIX), "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["rho"] == list(SIX) and len(doc["solutions"]) == 6
    assert [s["mode"] for s in doc["solutions"]] == [1, 2, 3, 4, 5, 6]
    assert not any(s["default"] for s in doc["solutions"])  # det A's sign is not a mode
    assert [s["phi"] for s in doc["solutions"]] == sorted(s["phi"] for s in doc["solutions"])
    for s in doc["solutions"]:
        assert set(s) == {"mode", "assembly", "X", "phi", "default", "certified"}
        assert len(s["X"]) == 4 and len(s["phi"]) == 1 and s["certified"] == "proved"
        assert -math.pi < s["phi"][0] <= math.pi
        assert math.isclose(s["phi"][0], math.atan2(s["X"][3], s["X"][2]))


def test_cli_dkp_text_and_bad_count(capsys):
    assert main(["dkp", "--robot", "3rpr", *map(str, SIX)]) == 0
    out = capsys.readouterr().out
    assert "6 real solution(s)" in out and out.count("proved") == 6 and "phi(c,s)" in out
    assert main(["dkp", "--robot", "3rpr", "1", "2"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "takes 3 joint values" in err


def test_cli_eliminate_dkp(capsys):
    assert main(["eliminate", "dkp", "--robot", "3rpr", "--joints", *map(str, SIX),
                 "--json"]) == 0
    facts = json.loads(capsys.readouterr().out)["facts"]
    assert facts["degree"] == 6 and facts["real roots"] == 6
    assert facts["factors over the field"] == ["degree 6"]
    assert main(["eliminate", "dkp", "--robot", "3rpr", "--joints", "1", "2"]) == 2
    assert "takes 3 values" in capsys.readouterr().err


def test_cli_param_rehomes_exactly(capsys):
    assert main(["dkp", "--robot", "3rpr", "--param", "a2x=16", *map(str, SIX), "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert len(doc["solutions"]) == 6 and all(s["certified"] == "proved" for s in doc["solutions"])
    moved = RPR3.with_params(rehome=True, a2x=16)
    assert moved.home_pose == RPR3.home_pose and moved.home_joints[1] != RPR3.home_joints[1]


# ----------------------------------------------------------------------------------------
# the pipeline at the interface (x, y, phi): decision, errors, certificates
# ----------------------------------------------------------------------------------------

def _circle(center, radius):
    from orthoglide_cas.mechanism.angles import to_pose
    from orthoglide_cas.path.trajectory import Circle

    return Circle(tuple(to_pose(RPR3, center)), radius, (0, 1))


@pytest.fixture(scope="module")
def regular_certificate():
    from orthoglide_cas.certify import certify_trajectory

    return certify_trajectory(_circle((14.92, -1.34, 0.5), 1.0), width=1e-4, samples=5,
                              robot=RPR3)


def test_a_regular_circle_is_proved_with_brackets_around_the_sampled_errors(
        regular_certificate):
    from orthoglide_cas.errors import trajectory_errors
    from orthoglide_cas.path.trajectory import joint_motion

    cert = regular_certificate
    assert cert.all_proved, [c.line() for c in cert.claims if not c.proved]
    motion = joint_motion(_circle((14.92, -1.34, 0.5), 1.0), samples=2001, robot=RPR3)
    assert motion.feasibility in ("certified", "exact")
    res = trajectory_errors(motion)
    assert res.axes == ("x", "y", "phi")
    mx = next(c for c in cert.claims if c.claim == "max_abs_error").data
    mean = next(c for c in cert.claims if c.claim == "mean_abs_error").data
    for k in range(3):  # samples lie below the certified max; the sampled max is near it
        assert res.max_mm[k] <= mx["upper_mm"][k] * (1 + 1e-12)
        assert res.max_mm[k] >= mx["lower_mm"][k] * (1 - 1e-5)
        assert mean["lower_mm"][k] * (1 - 1e-5) <= res.mean_mm[k] <= mean["upper_mm"][k] \
            * (1 + 1e-5)


def test_a_circle_through_the_singular_curve_is_refused_and_not_proved(capsys):
    from orthoglide_cas.path.feasibility import decide_path

    circle = _circle((14.92, -1.34, 0.5), 12.0)
    res = decide_path(circle, None, RPR3)
    assert (res.status, res.method) == ("singular", "exact")
    # the working mode's det A changes sign across the zero the decision names
    X = circle.position(np.array([res.t - 1e-3, res.t + 1e-3]))
    rho = np.sqrt(-RPR3.constraint_values(X, np.zeros((3, 2))))  # F = rho² − |B − A|²
    dets = RPR3.det_a(X, rho)
    assert dets[0] * dets[1] < 0
    args = ["--robot", "3rpr", "--center", "14.92", "-1.34", "0.5", "--radius", "12"]
    assert main(["errors", *args]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "parallel singularity" in err
    assert main(["certify", *args, "--samples", "3", "--width", "1e-2"]) == 1
    out = capsys.readouterr().out
    assert "[disproved] det_A_nonzero" in out and "t = 0.5227" in out


def test_the_map_at_fixed_phi_equals_the_errors_of_each_circle(tmp_path):
    from orthoglide_cas.errors import trajectory_errors
    from orthoglide_cas.maps.accuracy_map import OK, compute_map, plane_grid
    from orthoglide_cas.path.trajectory import joint_motion

    grid = plane_grid("phi=0.5", (12, 16, -3, 1), 2, pose=RPR3)
    assert grid.pose == ("x", "y", "phi") and grid.shape == (3, 3)
    amap = compute_map(grid, radius=1.0, samples=201, robot=RPR3)
    assert np.all(amap.status == OK) and amap.params["feasibility"] == {"certified": 9}
    k = 4  # the centre (14, -1, 0.5)
    assert grid.centers[:, k].tolist() == [14.0, -1.0, 0.5]
    ref = trajectory_errors(joint_motion(_circle((14.0, -1.0, 0.5), 1.0), samples=201,
                                         robot=RPR3))
    np.testing.assert_allclose(amap.max_mm[:, k], ref.max_mm, rtol=1e-9)
    np.testing.assert_allclose(amap.mean_mm[:, k], ref.mean_mm, rtol=1e-9)


def test_the_trajectory_projection_over_q_h_vanishes_along_the_motion():
    """eliminate trajectory --robot 3rpr: Υ and the joint-space curve of a circle at fixed
    phi, over Q(h) (h kept, its minimal polynomial among the generators), vanish along the
    numeric motion with h its float, relative to the size of their terms."""
    from orthoglide_cas.path.projections import C_PATH, S_PATH, mechanism_trajectory
    from orthoglide_cas.path.trajectory import joint_motion

    circle = _circle((14.92, -1.34, 0.5), 1.0)
    parts = mechanism_trajectory(RPR3, circle)
    (h, alg), = RPR3.algebraic_params.items()
    assert alg.minpoly(h) in parts["curve"].generators
    m = joint_motion(circle, samples=41, robot=RPR3)
    cos_t, sin_t = m.X[1] - circle.center[1], m.X[0] - circle.center[0]
    hv = float(alg)
    for g in parts["upsilon"].generators + parts["curve"].generators:
        if not g.has(*RPR3.joints, C_PATH, S_PATH):
            continue
        args = [*RPR3.joints, C_PATH, S_PATH, h]
        f = sp.lambdify(args, g)
        sizes = sp.lambdify(args, sum(abs(t) for t in sp.Add.make_args(sp.expand(g))))
        values = np.asarray(f(*m.rho, cos_t, sin_t, hv), dtype=float)
        scale = np.asarray(sizes(*np.abs(m.rho), np.abs(cos_t), np.abs(sin_t), hv), dtype=float)
        assert np.max(np.abs(values) / scale) < 1e-12


# ----------------------------------------------------------------------------------------
# issue 20: the DKP at the corners (huge and tiny joints)
# ----------------------------------------------------------------------------------------

@pytest.mark.parametrize("rho", [[1e20, 1e20, 1e20], [1e-300, 1e-300, 1e-300],
                                 [-1e-320, 0.0, 0.0], [1e308, 0.0, 0.0]])
def test_dkp_joints_outside_the_documented_range_are_refused(rho):
    with pytest.raises(InputError, match="outside the range the solvers accept"):
        solvers.dkp_solutions(RPR3, rho)


def test_dkp_at_the_edges_of_the_range_is_right():
    # 1e-30 added to a joint is the same float: the six literature modes; at 1e9 in every
    # joint four modes, each on the constraints (relative to rho^2) and all distinct
    assert len(solvers.dkp_solutions(RPR3, [14.98 + 1e-30, 15.38, 12.0])) == 6
    rho = np.array([solvers.MAX_MAGNITUDE] * 3)
    sols = solvers.dkp_solutions(RPR3, rho)
    assert len(sols) == 4
    assert len({tuple(s.value) for s in sols}) == 4
    for s in sols:
        assert np.max(np.abs(RPR3.constraint_values(s.value, rho))) <= 1e-6 * rho[0] ** 2
        assert np.hypot(*s.value[:2]) > 0.9 * rho[0]  # far from the base, not (0, 0)
    assert solvers.dkp_solutions(RPR3, [1e-30, 1e-30, 1e-30]) == []
