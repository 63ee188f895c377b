"""The exact feasibility decision for any mechanism
(:mod:`orthoglide_cas.path.feasibility._mechanism`).

Checked against independent engines: the Orthoglide's own decision on the orthogonal Delta (the
same equations, decided by its closed forms), and dense sampling (20001 samples) of a
closed-form reference branch of the quadratic legs with the relative det(A) of
``mech.jacobian_a_square``.
"""

from __future__ import annotations

import time

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.certify import certify_path
from orthoglide_cas.kinematics.solvers import follow_ikp
from orthoglide_cas.mechanism import Mechanism
from orthoglide_cas.mechanisms import LINEAR_DELTA, load, make_linear_delta
from orthoglide_cas.path.feasibility import (
    SampledVerdict,
    decide_mechanism_path,
    decide_orthoglide_path,
    decide_path,
    mechanism_samples,
    relative_det,
)
from orthoglide_cas.path.trajectory import Circle, Segment, joint_motion, paper_trajectories

BIGLIDE = load("examples/biglide.toml")
ORTHOGONAL_DELTA = make_linear_delta()  # the Orthoglide's equations, decided generically here
XY = (0, 1)
ISSUE = Circle((100.0, 100.0, 160.0), radius=14.321523982855124)  # crosses det A = 0 twice


def _quadratic_reference(mech):
    """Each F_i = a ρ_i² + b ρ_i + c in its own joint: the branch of label s is
    ρ_i = (-b + s_i √(b² - 4ac)) / (2a), since ∂F_i/∂ρ_i = 2aρ_i + b = s_i √disc."""
    coeffs = []
    for f, rho in zip(mech.F, mech.joints, strict=True):
        others = set(mech.joints) - {rho}
        assert not (f.free_symbols & others)
        a, b, c = sp.Poly(f, rho).all_coeffs()
        coeffs.append(sp.lambdify(mech.pose, [a, b, c], modules="numpy"))

    def branch(X, label):
        rho, disc_all = [], []
        for fn, s in zip(coeffs, label, strict=True):
            a, b, c = (np.broadcast_to(np.asarray(v, dtype=float), X.shape[1:]) for v in fn(*X))
            disc = b * b - 4 * a * c
            disc_all.append(disc)
            with np.errstate(invalid="ignore"):
                rho.append((-b + (1 if s == "+" else -1) * np.sqrt(disc)) / (2 * a))
        return np.array(rho), np.array(disc_all)

    return branch


REFERENCE = {"biglide": _quadratic_reference(BIGLIDE),
             "linear_delta": _quadratic_reference(LINEAR_DELTA)}


def _sampled(circle, label, mech, samples=20001) -> str:
    t = np.linspace(0.0, circle.duration, samples)
    X = circle.position(t)
    rho, disc = REFERENCE[mech.name](X, label)
    if np.any(disc < 0):
        return "workspace"
    rel = relative_det(mech.jacobian_a_square(X, rho))
    if np.any(np.abs(rel) < 1e-9) or np.any(np.sign(rel[1:]) != np.sign(rel[:-1])):
        return "singular"
    return "ok"


# ----------------------------------------------------------------------------------------
# the three outcomes, on both mechanisms
# ----------------------------------------------------------------------------------------

CASES = [
    (LINEAR_DELTA, Circle((0, 0, 0), 20), "+++", "ok"),
    (LINEAR_DELTA, Circle((0, 0, 0), 110), "+++", "workspace"),   # leaves at t = 0.115 s
    (LINEAR_DELTA, Circle((0, 0, 0), 50), "++-", "singular"),
    (LINEAR_DELTA, Circle((0, 0, 0), 80, "zx"), "+--", "singular"),
    (BIGLIDE, Circle((0, 0), 50, XY), "++", "ok"),
    (BIGLIDE, Circle((250, 0), 80, XY), "++", "workspace"),
    (BIGLIDE, Circle((200, 200), 50, XY), "++", "singular"),
]


@pytest.mark.parametrize(("mech", "circle", "label", "status"), CASES,
                         ids=[f"{m.name}-{s}-{c.radius:g}" for m, c, _, s in CASES])
def test_decision_and_dense_sampling_agree(mech, circle, label, status):
    verdict = decide_path(circle, label, mech)
    # a regular path is certified by the tube alone, a failing one decided exactly
    assert verdict.status == status, verdict
    assert verdict.method == ("certified" if status == "ok" else "exact"), verdict
    assert _sampled(circle, label, mech) == status
    if status != "ok":
        assert 0 < verdict.t < circle.duration


def test_the_singular_circle_is_refused_by_joint_motion_and_the_regular_one_exact():
    assert joint_motion(Circle((0, 0, 0), 20), samples=201, robot=LINEAR_DELTA).feasibility \
        == "certified"
    with pytest.raises(Exception, match="parallel singularity"):
        joint_motion(Circle((0, 0, 0), 50), samples=2001, mode="++-", robot=LINEAR_DELTA)


def test_a_circle_starting_outside_the_branch_workspace():
    verdict = decide_path(Circle((0, 0, 0), 200), None, LINEAR_DELTA)
    assert verdict.status == "workspace" and verdict.t == 0.0


def test_segments():
    assert decide_path(Segment((0, 0, 0), (0, 0, 30)), None, LINEAR_DELTA).ok
    crossing = decide_path(Segment((0, 0), (250, 250)), None, BIGLIDE)
    assert crossing.status == "singular" and 0.5 < crossing.t < 1.0
    leaving = decide_path(Segment((0, 0), (400, 0)), None, BIGLIDE)
    assert leaving.status == "workspace" and 0.5 < leaving.t < 1.0


@settings(max_examples=20, deadline=None, derandomize=True)
@given(center=st.tuples(*[st.integers(-60, 60)] * 3), radius=st.integers(5, 90),
       plane=st.sampled_from(["xy", "yz", "zx"]),
       label=st.sampled_from(["+++", "++-", "+-+", "-++", "+--"]))
def test_random_delta_circles_agree_with_dense_sampling(center, radius, plane, label):
    circle = Circle(center, radius, plane)
    verdict = decide_path(circle, label, LINEAR_DELTA)
    if verdict is not None:  # None: not decided (a tangency), sampled only
        assert verdict.status == _sampled(circle, label, LINEAR_DELTA), (circle, verdict)


@settings(max_examples=20, deadline=None, derandomize=True)
@given(center=st.tuples(*[st.integers(-250, 250)] * 2), radius=st.integers(5, 200),
       label=st.sampled_from(["++", "+-", "-+", "--"]))
def test_random_biglide_circles_agree_with_dense_sampling(center, radius, label):
    circle = Circle(center, radius, XY)
    verdict = decide_path(circle, label, BIGLIDE)
    if verdict is not None:
        assert verdict.status == _sampled(circle, label, BIGLIDE), (circle, verdict)


# ----------------------------------------------------------------------------------------
# the orthogonal Delta is the Orthoglide: the generic route against its closed forms
# ----------------------------------------------------------------------------------------

ORTHOGLIDE_CIRCLES = [*paper_trajectories().values(), ISSUE,
                      Circle((100, 100, 100), radius=100), Circle((280, 0, 100)),
                      Circle((0, 0, 0), 200, "zx"), Circle((0, 0, 0), 40, "yz")]


@pytest.mark.parametrize("circle", ORTHOGLIDE_CIRCLES, ids=lambda c: c.label)
def test_the_orthogonal_delta_decides_as_the_orthoglide(circle):
    generic = decide_mechanism_path(circle, "+++", ORTHOGONAL_DELTA)
    closed = decide_orthoglide_path(circle)
    assert generic is not None and generic.status == closed.status
    if closed.status == "singular":  # the first crossing in time, as the certificate finds
        t1, t2 = certify_path(circle)[1].data["t_range"]
        assert t1 - 1e-6 < generic.t < t2 + 1e-6


def test_a_crossing_between_two_samples_is_refused_by_the_generic_decision():
    t = np.linspace(0.0, ISSUE.duration, 2001)
    X = ISSUE.position(t)
    branch = follow_ikp(ORTHOGONAL_DELTA, X, "+++")
    assert branch.lost == -1
    verdict = mechanism_samples(ORTHOGONAL_DELTA, X[:, None], branch.rho[:, None],
                                SampledVerdict.all_ok(1))
    assert verdict.status.tolist() == ["ok"]  # the 2001 samples accept it
    res = decide_mechanism_path(ISSUE, "+++", ORTHOGONAL_DELTA)
    assert res.status == "singular" and res.method == "exact"
    assert abs(res.t - 0.2693) < 1e-3


# ----------------------------------------------------------------------------------------
# what is not decided, and bad input
# ----------------------------------------------------------------------------------------


def test_other_paths_relations_and_limits_are_not_decided():
    class Path:
        duration = 1.0

    assert decide_mechanism_path(Path(), None, LINEAR_DELTA) is None
    crank = Mechanism(name="slider-crank", joints=["rho"], pose=["c", "s"],
                      constraints=["(rho - r*c)^2 + (r*s)^2 - L^2"],
                      relations=["c^2 + s^2 - 1"], params={"r": 5, "L": 5},
                      home={"c": "3/5", "s": "4/5", "rho": 6})
    assert decide_mechanism_path(Circle((0, 0), 0.5, XY), None, crank) is None
    limited = Mechanism(name="limited", joints=BIGLIDE.joints, pose=BIGLIDE.pose,
                        constraints=BIGLIDE.constraints, params=dict(BIGLIDE.params),
                        home=dict(BIGLIDE.home), limits={"rho1": (0, 400)})
    assert decide_mechanism_path(Circle((0, 0), 50, XY), None, limited) is None


def test_bad_input_is_refused():
    with pytest.raises(InputError, match="pose has 2"):
        decide_mechanism_path(Circle((0, 0, 0), 5), None, BIGLIDE)
    with pytest.raises(InputError, match="label"):
        decide_mechanism_path(Circle((0, 0), 5, XY), "+++", BIGLIDE)


def test_projections_are_computed_once_per_structure_and_parameters():
    """The exact decision keeps its singularity projections with the mechanism's branch
    system (under ``"feasibility"``), so a mechanism with the same equations and parameters
    finds them there and another parameter value does not."""
    from orthoglide_cas.algebra.branch_boxes import branch_system

    def kept(mech):
        return branch_system(mech).derived("feasibility", lambda: None)

    # leaving the workspace is decided exactly: the decision derives the projections
    assert decide_path(Circle((250, 0), 80, XY), "++", BIGLIDE).method == "exact"
    a = kept(BIGLIDE)
    assert a is not None and a is kept(BIGLIDE)
    assert kept(load("examples/biglide.toml")) is a
    assert kept(BIGLIDE.with_params(l=300, rehome=True)) is not a
    start = time.perf_counter()
    for r in (10, 20, 30):
        assert decide_path(Circle((0, 0), r, XY), None, BIGLIDE).ok
    assert time.perf_counter() - start < 5.0


# --------------------------------------------------------------------------------------
# issue 20: the exact decision decides, the samples only observe
# --------------------------------------------------------------------------------------

def _cli(capsys, *argv):
    from orthoglide_cas.cli import main

    status = main(list(argv))
    out = capsys.readouterr()
    return status, out.out, out.err


def _rpr3_det_a(center, radius, samples=20001):
    """det of the 3-RPR's Jacobian in (x, y, phi), written here in numpy from its geometry."""
    from orthoglide_cas.mechanisms import RPR3

    P = {k: float(v) for k, v in RPR3.params.items()}
    x0, y0, phi = center
    circle = Circle((x0, y0, np.cos(phi), np.sin(phi)), radius=radius, plane=XY)
    t = np.linspace(0.0, circle.duration, samples)
    x, y = np.asarray(circle.position(t), dtype=float)[:2]
    c, s = np.cos(phi), np.sin(phi)
    rows = []
    for i, (bx, by) in enumerate([(0.0, 0.0), (P["b2x"], P["b2y"]), (P["b3x"], P["b3y"])]):
        dx = x + c * bx - s * by - P[f"a{i + 1}x"]
        dy = y + s * bx + c * by - P[f"a{i + 1}y"]
        rows.append([dx, dy, dx * (-s * bx - c * by) + dy * (c * bx - s * by)])
    return t, np.linalg.det(np.moveaxis(np.array(rows), -1, 0))


def test_the_3rpr_circle_is_refused_for_its_singularity_not_its_workspace(capsys):
    """The +++ IKP of the 3-RPR is always real; this circle passes 7.6e-4 mm from A_2 (leg 2
    almost of length 0), where the sampled continuation loses its branch.  It used to say
    "no real inverse kinematics"; the exact decision now decides: det(A) = 0 at t = 0.445 s,
    where numpy sees det A change sign, as certify says."""
    argv = ("--robot", "3rpr", "--center", "-0.53", "0.8", "0", "--radius", "1")
    status, _, err = _cli(capsys, "errors", *argv)
    assert status == 2 and len(err.strip().splitlines()) == 1, err
    assert "parallel singularity" in err and "no real inverse kinematics" not in err
    found = float(err.split("near t = ")[1].split(" s")[0])
    t, det = _rpr3_det_a((-0.53, 0.8, 0.0), 1)
    crossings = t[np.flatnonzero(np.sign(det[1:]) != np.sign(det[:-1]))]
    assert abs(found - crossings[0]) < 1e-3, (found, crossings)
    status, out, _ = _cli(capsys, "certify", *argv, "--json")
    import json

    claims = {c["claim"]: c["status"] for c in json.loads(out)["claims"]}
    assert status == 1 and claims["workspace"] == "proved"
    assert claims["det_A_nonzero"] == "disproved"


def _errors_verdict(circle, mech, label):
    """``ok`` / ``refused`` / ``observed`` (refused at the samples while the exact decision
    proves the path feasible, said in the message) for joint_motion, as errors runs it."""
    from orthoglide_cas.base.exceptions import SingularityError, WorkspaceError

    try:
        m = joint_motion(circle, samples=2001, mode=label, robot=mech)
    except (SingularityError, WorkspaceError) as exc:
        return "observed" if "sampled observation" in str(exc) else "refused"
    return "ok" if m.feasibility in ("exact", "certified") else "sampled"


@settings(max_examples=8, deadline=None, derandomize=True)
@given(center=st.tuples(*[st.integers(-150, 150).map(lambda v: v / 2)] * 2,
                        st.integers(-60, 60)),
       radius=st.integers(10, 200).map(lambda v: v / 2),
       plane=st.sampled_from(["xy", "yz", "zx"]),
       label=st.sampled_from(["+++", "++-", "-++"]))
def test_errors_and_certify_agree_on_random_delta_circles(center, radius, plane, label):
    from orthoglide_cas.certify import certify_mechanism_path

    circle = Circle(center, radius=radius, plane=plane)
    claims = {c.claim: c.status for c in certify_mechanism_path(circle, label, LINEAR_DELTA)}
    verdict = _errors_verdict(circle, LINEAR_DELTA, label)
    proved = all(s == "proved" for s in claims.values())
    undecided = any(s == "undecided" for s in claims.values()) and not any(
        s == "disproved" for s in claims.values())
    if verdict in ("ok", "observed"):
        assert proved, (verdict, claims)
    elif verdict == "refused":
        assert not proved, claims
    else:
        assert undecided, claims


@settings(max_examples=5, deadline=None, derandomize=True)
@given(center=st.tuples(*[st.integers(-40, 40).map(lambda v: v / 4)] * 2,
                        st.integers(-6, 6).map(lambda v: v / 4)),
       radius=st.integers(2, 16).map(lambda v: v / 4))
def test_errors_and_certify_agree_on_random_3rpr_circles(center, radius):
    from orthoglide_cas.certify import certify_mechanism_path
    from orthoglide_cas.mechanisms import RPR3

    x, y, phi = center
    circle = Circle((x, y, float(np.cos(phi)), float(np.sin(phi))), radius=radius, plane=XY)
    claims = {c.claim: c.status for c in certify_mechanism_path(circle, "+++", RPR3)}
    verdict = _errors_verdict(circle, RPR3, "+++")
    proved = all(s == "proved" for s in claims.values())
    if verdict in ("ok", "observed"):
        assert proved, (verdict, claims)
    elif verdict == "refused":
        assert not proved, claims
