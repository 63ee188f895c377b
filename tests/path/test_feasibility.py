"""Exact feasibility of paths: singularities between samples are never reported as regular.

Every exact verdict is checked against an independent engine: the Taylor-model path
certificates and the ball evaluations of :mod:`orthoglide_cas.certify`, sympy's exact root
counting of the radicands, or very dense sampling.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from orthoglide_cas.base.exceptions import SingularityError, WorkspaceError
from orthoglide_cas.certify import certify_path, circle_workspace_exact, enclose_at
from orthoglide_cas.cli import main
from orthoglide_cas.maps.accuracy_map import SINGULAR, STATUS, evaluate_centers
from orthoglide_cas.mechanisms.orthoglide import Orthoglide
from orthoglide_cas.path.feasibility import decide_circle, decide_path
from orthoglide_cas.path.trajectory import Circle, Segment, joint_motion, paper_trajectories

CENTER = (100.0, 100.0, 160.0)  # the issue's circle: crosses det(A) = 0 twice within 1e-4 s
OFFSETS = (1e-6, 1e-9, 1e-12)


@pytest.fixture(scope="module")
def tangent_radius() -> tuple[float, float]:
    """The two floats that bracket the radius at which the circle touches det(A) = 0."""
    lo, hi = 14.3, 14.33
    assert decide_circle(CENTER, lo).ok and not decide_circle(CENTER, hi).ok
    while np.nextafter(lo, hi) < hi:
        mid = 0.5 * (lo + hi)
        if mid in (lo, hi):
            break
        lo, hi = (mid, hi) if decide_circle(CENTER, mid).ok else (lo, mid)
    return lo, hi


def _certified_sign_change(circle: Circle, t: float) -> bool:
    """Ball arithmetic finds det(A) of the sign opposite to its sign at t = 0 near ``t``."""
    start = enclose_at(circle, 0.0)["detA"]
    steps = np.geomspace(1e-13, 1e-5, 81)
    for dt in np.concatenate([steps, -steps]):
        lo, hi = enclose_at(circle, t + dt)["detA"]
        if (hi < 0 < start[0]) or (lo > 0 > start[1]):
            return True
    return False


def test_paper_trajectories_are_proved_regular():
    for traj in paper_trajectories().values():
        verdict = decide_path(traj)
        assert verdict.ok and verdict.method in ("certified", "exact")


def test_box_proofs_agree_with_exact_root_counting():
    rng = np.random.default_rng(7)
    circles = [Circle(tuple(rng.uniform(-150, 150, 3)), float(rng.uniform(0.5, 8.0)) * 1e-7)
               for _ in range(20)] + list(paper_trajectories().values())
    proved = [c for c in circles if decide_path(c).method == "certified"]
    assert len(proved) >= 5
    # a joint range the joints never reach (|rho_i| < 150 + 310 here) adds its bounds to the
    # exact decision, which then counts the roots instead of trying the box proof
    unbounded = Orthoglide(joint_range=(-1000, 1000))
    for c in proved:
        verdict = decide_path(c, None, unbounded)
        assert verdict.method == "exact" and verdict.ok


@pytest.mark.parametrize("radius", [5e-324, 1e-300, 1e-12])
def test_tiny_circles_are_decided(radius):
    # coefficients of thousands of bits in u: the box proof settles these
    verdict = decide_path(Circle((12.3456789, -65.4321, 98.7654321), radius))
    assert verdict.ok and verdict.method == "certified"
    near = decide_path(Circle((100.0, 100.0, 160.0), radius))  # near T5's singular sheet
    assert near.ok


@pytest.mark.parametrize("offset", OFFSETS)
def test_circles_just_inside_the_tangent_radius_are_regular_by_two_engines(tangent_radius,
                                                                           offset):
    circle = Circle(CENTER, tangent_radius[0] - offset)
    assert decide_path(circle).ok
    claims = {c.claim: c.status for c in certify_path(circle)}
    assert claims["det_A_nonzero"] == "proved"


@pytest.mark.parametrize("offset", OFFSETS)
def test_circles_just_past_the_tangent_radius_are_singular_by_two_engines(tangent_radius,
                                                                          offset):
    circle = Circle(CENTER, tangent_radius[1] + offset)
    verdict = decide_path(circle)
    assert verdict.status == "singular"
    # independent: certified det(A) of the other sign near the reported time
    assert _certified_sign_change(circle, verdict.t)
    # and every sampled command refuses it
    with pytest.raises(SingularityError, match="between the samples"):
        joint_motion(circle, samples=2001)


@pytest.mark.parametrize("offset", OFFSETS)
def test_errors_cli_refuses_a_circle_crossing_between_samples(capsys, tangent_radius, offset):
    radius = repr(tangent_radius[1] + offset)
    status = main(["errors", "--center", *map(repr, CENTER), "--radius", radius])
    assert status == 2
    err = capsys.readouterr().err
    assert "parallel singularity" in err and len(err.strip().splitlines()) == 1


def test_the_issue_radius_is_refused(capsys):
    assert main(["errors", "--center", "100", "100", "160", "--radius",
                 "14.321523982855124"]) == 2
    assert "parallel singularity" in capsys.readouterr().err


@pytest.mark.parametrize("engine", ["numpy", "c"])
def test_maps_report_crossing_centres_as_singular(tangent_radius, engine):
    if engine == "c":
        import shutil

        if shutil.which("cc") is None:
            pytest.skip("no C compiler")
    radius = tangent_radius[1] + 1e-9
    centers = np.array([CENTER, (0.0, 0.0, 0.0)]).T
    res = evaluate_centers(centers, radius=radius, engine=engine)
    assert [STATUS[s] for s in res.status] == ["singular", "ok"]
    assert res.status[0] == SINGULAR and np.isnan(res.max_mm[:, 0]).all()
    inside = evaluate_centers(np.array([CENTER]).T, radius=tangent_radius[0] - 1e-9,
                              engine=engine)
    assert STATUS[inside.status[0]] == "ok"


def test_a_segment_crossing_between_its_two_samples_is_refused():
    # the segment joins two regular points through the crossing of the circle above
    circle = Circle(CENTER, 20.0)
    t = decide_path(circle).t
    through = circle.position(np.array([t])).ravel()
    start = (2 * through - np.array([90.0, 95.0, 160.0])).tolist()
    seg = Segment(start, (90.0, 95.0, 160.0))
    verdict = decide_path(seg)
    assert verdict.status == "singular"
    claims = {c.claim: c.status for c in certify_path(seg)}
    assert claims["det_A_nonzero"] == "disproved"
    with pytest.raises(SingularityError):
        joint_motion(seg, samples=2)


def test_a_joint_limit_passed_between_samples_is_refused():
    circle = Circle((30, -20, 10), 40)
    dense = joint_motion(circle, samples=200001)
    top = float(dense.rho.max())
    assert float(dense.rho[:, ::50000].max()) < top - 1e-3  # 5 samples miss the peak
    robot = Orthoglide(joint_range=(-1000.0, top - 1e-6))
    with pytest.raises(WorkspaceError, match="upper joint limit"):
        joint_motion(circle, samples=5, robot=robot)
    assert decide_path(circle, robot=Orthoglide(joint_range=(-1000.0, top + 1e-6))).ok
    low = float(dense.rho.min())
    robot = Orthoglide(joint_range=(low + 1e-6, 1000.0))
    assert decide_path(circle, robot=robot).status == "joint_range"
    assert decide_path(circle, robot=Orthoglide(joint_range=(low - 1e-6, 1000.0))).ok


radii = st.floats(1.0, 120.0)
coords = st.floats(-150.0, 150.0)


eighths = st.integers(-1200, 1200).map(lambda k: k / 8)  # sympy's route is slow on 2^-52


@settings(max_examples=40, deadline=None)
@given(st.tuples(eighths, eighths, eighths), st.integers(8, 960).map(lambda k: k / 8),
       st.sampled_from(["xy", "yz", "zx"]))
def test_exact_workspace_agrees_with_sympy_root_counting(center, radius, plane):
    circle = Circle(center, radius, plane)
    verdict = decide_path(circle)
    inside = circle_workspace_exact(circle)["inside"]
    assert inside == (verdict.status not in ("workspace", "serial"))


def _seeded_circles(count: int = 16):
    rng = np.random.default_rng(20261216)
    for k in range(count):
        center = tuple(float(v) for v in rng.uniform(-130.0, 130.0, 3))
        yield Circle(center, float(rng.uniform(20.0, 120.0))), ("+++", "+-+", "--+")[k % 3]
    yield Circle((280, 0, 100)), "+++"                  # leaves the workspace
    yield Circle((100, 100, 100), radius=100), "+++"    # crosses det(A) = 0
    yield Circle((150, -150, 0), radius=120, plane="yz"), "-++"
    yield Segment((0, 0, 0), (150, 150, 150)), "+++"     # through the det(A) = 0 at s = l/sqrt(6)


@pytest.mark.parametrize("circle, mode", list(_seeded_circles()))
def test_exact_decision_never_contradicts_the_path_certificate(circle, mode):
    verdict = decide_path(circle, mode)
    claims = {c.claim: c.status for c in certify_path(circle, mode)}
    if verdict.ok:
        assert "disproved" not in claims.values()
    if all(s == "proved" for s in claims.values()):
        assert verdict.ok
    if claims["det_A_nonzero"] == "disproved" and claims["workspace"] == "proved":
        assert verdict.status == "singular"


@pytest.mark.parametrize("center", [(5e-324, 0.0, 0.0),
                                    (-2.43405e-176, -3.1534e-284, -3.1534e-284)])
def test_tiny_centre_coordinates_are_decided_in_ball_arithmetic(center):
    # found by the fuzz: 1000-bit denominators made root isolation take 8-25 s
    circle = Circle(center, 299.38240934648553, "zx")
    verdict = decide_path(circle, "-++")
    assert verdict.ok and verdict.method == "certified"
    assert decide_path(Circle((0, 0, 0), 299.38240934648553, "zx"), "-++").ok


def _big_bit_pairs(count: int = 24):
    rng = np.random.default_rng(5)
    for k in range(count):
        y, z = (float(v) for v in rng.integers(-200, 200, 2))
        r = float(rng.integers(100, 300))
        plane, mode = ("yz" if k % 2 else "xy"), ("+++", "-++", "+-+", "--+")[k % 4]
        yield (0.0, y, z), (1e-300, y, z), r, plane, mode


@pytest.mark.parametrize("small, big, radius, plane, mode", list(_big_bit_pairs()))
def test_ball_arithmetic_route_agrees_with_exact_root_counting(small, big, radius, plane, mode):
    # x = 1e-300 instead of 0: the same circle to 1e-300 mm, but 1000-bit data, so decided by
    # the subdivision in ball arithmetic; x = 0 is decided by exact root counting
    exact = decide_path(Circle(small, radius, plane), mode)
    other = decide_path(Circle(big, radius, plane), mode)
    assert exact.status == other.status
