"""Trajectories: the time law, Eq. 9, planes, workspace and singularity detection."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from orthoglide_cas.base.exceptions import InputError, SingularityError, WorkspaceError
from orthoglide_cas.mechanisms.orthoglide import T
from orthoglide_cas.path.trajectory import (
    PAPER_CENTERS,
    Circle,
    QuinticTimeLaw,
    Segment,
    check_limits,
    joint_motion,
    paper_trajectory,
)


@settings(max_examples=50, deadline=None)
@given(st.floats(0.1, 10.0))
def test_time_law_boundary_conditions_and_derivatives(duration):
    law = QuinticTimeLaw(duration)
    assert law.s(0.0) == 0 and abs(law.s(duration) - 1) < 1e-12
    for f in (law.ds, law.dds):
        assert abs(f(0.0)) < 1e-12 and abs(f(duration)) < 1e-9
    t = np.linspace(0.01, 0.99, 7) * duration
    h = 1e-6 * duration
    np.testing.assert_allclose(law.ds(t), (law.s(t + h) - law.s(t - h)) / (2 * h), rtol=1e-6,
                               atol=1e-9)
    np.testing.assert_allclose(law.dds(t), (law.ds(t + h) - law.ds(t - h)) / (2 * h), rtol=1e-5,
                               atol=1e-6 / duration**2)


def test_eq9_velocity_formula():
    """Eq. 9: the paper's velocity, 2400 pi t^2 (t^2 - 2t + 1) cos(2 t^3 (6t^2 - 15t + 10) pi)."""
    circle = paper_trajectory("T2")
    t = np.linspace(0, 1, 101)
    arg = 2 * t**3 * (6 * t**2 - 15 * t + 10) * np.pi
    expected = np.stack([2400 * t**2 * np.pi * (t**2 - 2 * t + 1) * np.cos(arg),
                         -2400 * t**2 * np.pi * (t**2 - 2 * t + 1) * np.sin(arg), 0 * t])
    np.testing.assert_allclose(circle.velocity(t), expected, atol=1e-9)
    x, y, z = circle.symbolic()
    arg_s = 2 * T**3 * (6 * T**2 - 15 * T + 10) * sp.pi
    vy = -2400 * T**2 * sp.pi * (T**2 - 2 * T + 1) * sp.sin(arg_s)
    assert sp.simplify(sp.diff(y, T) - vy) == 0
    assert sp.diff(z, T) == 0


@pytest.mark.parametrize("plane", ["xy", "yz", "zx"])
def test_circle_geometry_and_analytic_derivatives(plane):
    c = Circle((10, -20, 30), radius=25, plane=plane, duration=2.0)
    t = np.linspace(0, 2, 201)
    X = c.position(t)
    r = np.linalg.norm(X - np.array(c.center)[:, None], axis=0)
    np.testing.assert_allclose(r, 25, rtol=1e-13)
    normal = {"xy": 2, "yz": 0, "zx": 1}[plane]
    np.testing.assert_allclose(X[normal], c.center[normal])
    np.testing.assert_allclose(X[:, 0], X[:, -1], atol=1e-12)  # closed, once round
    h = 1e-6
    tt = t[1:-1]
    np.testing.assert_allclose(c.velocity(tt), (c.position(tt + h) - c.position(tt - h)) / (2 * h),
                               atol=1e-5)
    np.testing.assert_allclose(c.acceleration(tt),
                               (c.velocity(tt + h) - c.velocity(tt - h)) / (2 * h), atol=1e-3)


def test_all_paper_circles_share_velocity_and_acceleration_profiles():
    t = np.linspace(0, 1, 51)
    ref = paper_trajectory("T1")
    for name in PAPER_CENTERS:
        c = paper_trajectory(name)
        np.testing.assert_array_equal(c.velocity(t), ref.velocity(t))
        np.testing.assert_array_equal(c.acceleration(t), ref.acceleration(t))


def test_segment_moves_from_start_to_end():
    seg = Segment((0, 0, 0), (20, -10, 5), duration=0.5)
    np.testing.assert_allclose(seg.position([0.0, 0.5]).T, [[0, 0, 0], [20, -10, 5]])
    m = joint_motion(seg, samples=51)
    assert m.rho.shape == (3, 51)


def test_joint_motion_is_consistent_with_ikp_and_finite_differences():
    m = joint_motion(paper_trajectory("T4"), samples=4001)
    dt = m.t[1] - m.t[0]
    fd = np.gradient(m.rho, dt, axis=1)
    np.testing.assert_allclose(fd[:, 5:-5], m.rhod[:, 5:-5], atol=1e-2)
    fd2 = np.gradient(m.rhod, dt, axis=1)
    np.testing.assert_allclose(fd2[:, 5:-5], m.rhodd[:, 5:-5], atol=1.0)


def test_paper_circles_respect_actuator_limits():
    for name in PAPER_CENTERS:
        lim = check_limits(joint_motion(paper_trajectory(name)))
        assert lim.ok
        assert 400 < max(lim.peak_velocity) < 1200


def test_a_fast_circle_violates_the_limits_and_says_which_joint():
    lim = check_limits(joint_motion(Circle((0, 0, 0), radius=40, duration=0.2)))
    assert not lim.ok
    d = lim.as_dict()
    assert d["acceleration_ok"][0] is False and d["acceleration_ok"][2] is True


def test_leaving_the_workspace_names_t_and_point():
    with pytest.raises(WorkspaceError, match=r"at t = .* s, X = \["):
        joint_motion(Circle((280, 0, 100)), samples=101)


def test_crossing_a_parallel_singularity_is_detected():
    with pytest.raises(SingularityError, match="parallel singularity .* between t ="):
        joint_motion(Circle((100, 100, 100), radius=100), samples=1001)


def test_bad_parameters():
    with pytest.raises(InputError, match="duration must be positive"):
        Circle((0, 0, 0), duration=-1)
    with pytest.raises(InputError, match="plane"):
        Circle((0, 0, 0), plane="xw")
    with pytest.raises(InputError, match="needs coordinate 2"):
        Circle((0, 0), plane="yz")
    with pytest.raises(InputError, match="at least two"):
        Circle((0,))
    with pytest.raises(InputError, match="2 coordinates, but orthoglide's pose has 3"):
        joint_motion(Circle((0, 0)))
    with pytest.raises(InputError, match="samples"):
        joint_motion(paper_trajectory("T1"), samples=1)


def test_points_refuse_0d_arrays_and_huge_ints_with_a_named_error():
    # issue 20: np.float64(0.) has __iter__ but is no sequence (TypeError before); a 5001-digit
    # integer could not be shown in the message (ValueError of the integer-string limit)
    with pytest.raises(InputError, match="centre must be a sequence"):
        Circle(np.array(0.0))
    with pytest.raises(InputError, match="start must be a sequence"):
        Segment(np.float64(1.0), (0.0, 0.0, 0.0))
    with pytest.raises(InputError, match="end must be 3 numbers"):
        Segment((0.0, 0.0, 0.0), np.ones(7))
    with pytest.raises(InputError, match="an integer of 5001 digits"):
        Circle((0.0, 0.0, 0.0), plane=10**5000)
