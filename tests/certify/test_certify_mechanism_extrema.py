"""Certified extrema and means of Eq. 15 for any mechanism (certify/_mechanism_extrema): the
brackets against dense sampling, the orthogonal Delta against the Orthoglide's own
certificates, refusals on infeasible paths, budgets and the wiring."""

from __future__ import annotations

import math

import numpy as np
import pytest

from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.certify import (
    GENERIC_WIDTH,
    certify_extrema,
    certify_mechanism_extrema,
    certify_trajectory,
)
from orthoglide_cas.errors import trajectory_errors
from orthoglide_cas.mechanism import Mechanism
from orthoglide_cas.mechanisms import LINEAR_DELTA, load, make_linear_delta
from orthoglide_cas.path.trajectory import Circle, Segment, joint_motion, paper_trajectory

BIGLIDE = load("examples/biglide.toml")
ORTHOGONAL_DELTA = make_linear_delta()
XY = (0, 1)
#: Relative slack for the dense samples (20001 of them): the sampled max is below the true
#: max, and the trapezoidal mean off the true one, by O(h²) ≈ 1e-9 relative here.
SLACK = 1e-7

CASES = [
    (Circle((0, 0, 0), 40), LINEAR_DELTA, None),
    (Circle((10, -20, 30), 25, "yz"), LINEAR_DELTA, None),
    (Segment((0, 0, 0), (30, -20, 10)), LINEAR_DELTA, None),
    (Circle((0, 0), 50, XY), BIGLIDE, None),
    (Segment((0, 0), (30, 40)), BIGLIDE, "++"),
    (paper_trajectory("T3"), ORTHOGONAL_DELTA, "+++"),
]


def _inside(lo, hi, value) -> bool:
    return lo * (1 - SLACK) <= value <= hi * (1 + SLACK)


@pytest.mark.parametrize(("traj", "mech", "mode"), CASES,
                         ids=lambda v: getattr(v, "label", getattr(v, "name", str(v))))
def test_brackets_contain_the_dense_samples(traj, mech, mode):
    mx, mean = certify_mechanism_extrema(traj, GENERIC_WIDTH, mode, mech)
    assert (mx.claim, mx.status, mean.claim, mean.status) == (
        "max_abs_error", "proved", "mean_abs_error", "proved")
    motion = joint_motion(traj, samples=20001, mode=mode, robot=mech, route="generic")
    sampled = trajectory_errors(motion, robot=mech)
    n = len(mech.pose)
    for claim, values in ((mx, sampled.max_mm), (mean, sampled.mean_mm)):
        lo, hi = claim.data["lower_mm"], claim.data["upper_mm"]
        assert len(lo) == len(hi) == len(values) == n
        for i in range(n):
            assert 0 < lo[i] <= hi[i] <= lo[i] * (1 + GENERIC_WIDTH)
            assert _inside(lo[i], hi[i], values[i]), (claim.claim, i, lo[i], values[i], hi[i])
        assert all(w <= GENERIC_WIDTH for w in claim.data["achieved_width"])
    for t, i in zip(mx.data["t_argmax_s"], range(n), strict=True):
        assert 0.0 <= t <= traj.duration
        k = int(round(t / traj.duration * 20000))
        assert sampled.series["dX"][i, k] == pytest.approx(mx.data["lower_mm"][i], rel=1e-4)


def test_the_orthogonal_delta_overlaps_the_orthoglide_certificates():
    traj = paper_trajectory("T3")
    generic = certify_mechanism_extrema(traj, 1e-3, "+++", ORTHOGONAL_DELTA)
    own = certify_extrema(traj, 1e-3)  # the Orthoglide's Taylor models
    for g, o in zip(generic, own, strict=True):
        assert g.claim == o.claim and g.proved and o.proved
        for lo, hi, olo, ohi in zip(g.data["lower_mm"], g.data["upper_mm"],
                                    o.data["lower_mm"], o.data["upper_mm"], strict=True):
            assert max(lo, olo) <= min(hi, ohi)


def test_a_tight_width_is_reached_and_nests():
    traj = Circle((0, 0, 0), 40)
    loose = certify_mechanism_extrema(traj, 1e-2, mech=LINEAR_DELTA)
    tight = certify_mechanism_extrema(traj, 1e-6, mech=LINEAR_DELTA)
    for a, b in zip(loose, tight, strict=True):
        assert b.proved and "relative width <= 1e-06" in b.statement
        for lo, hi, tlo, thi in zip(a.data["lower_mm"], a.data["upper_mm"],
                                    b.data["lower_mm"], b.data["upper_mm"], strict=True):
            assert max(lo, tlo) <= min(hi, thi)
            assert thi - tlo <= 1e-6 * tlo


@pytest.mark.parametrize(("traj", "mech"), [
    (Circle((200, 200), 50, XY), BIGLIDE),      # meets det(A) = 0
    (Circle((250, 0), 80, XY), BIGLIDE),        # leaves the workspace
    (Circle((0, 0, 0), 200), LINEAR_DELTA),     # leaves the workspace
])
def test_infeasible_paths_are_undecided(traj, mech):
    for claims in (certify_mechanism_extrema(traj, mech=mech),
                   certify_extrema(traj, robot=mech)):
        assert [(c.claim, c.status) for c in claims] == [("max_abs_error", "undecided"),
                                                         ("mean_abs_error", "undecided")]
        assert "only if the path stays in the workspace" in claims[0].detail
        assert all(math.isnan(v) for v in claims[0].data["upper_mm"])


def test_budget_states_the_achieved_width():
    traj = Circle((0, 0, 0), 40)
    mx, mean = certify_mechanism_extrema(traj, 1e-6, mech=LINEAR_DELTA, max_nodes=100)
    assert mean.status == "undecided" and "budget" in mean.detail
    widths = mx.data["achieved_width"]
    if mx.proved:  # a useful bracket: the statement names the width reached
        assert max(widths) > 1e-6 and "budget" in mx.detail
        assert f"relative width <= {max(widths):.3g}" in mx.statement
    else:
        assert any(w is None or w >= 1 for w in widths)
    sampled = trajectory_errors(joint_motion(traj, samples=20001, robot=LINEAR_DELTA))
    for lo, hi, v in zip(mx.data["lower_mm"], mx.data["upper_mm"], sampled.max_mm,
                         strict=True):
        assert _inside(lo, hi, v)


def test_zero_model_and_scale():
    traj = Circle((0, 0), 50, XY)
    zero = certify_mechanism_extrema(traj, mech=BIGLIDE, model=(0, 0, 0))
    assert all(c.proved and c.data["upper_mm"] == [0.0, 0.0] for c in zero)
    base = certify_mechanism_extrema(traj, 1e-3, mech=BIGLIDE)
    unit = certify_mechanism_extrema(traj, 1e-3, mech=BIGLIDE, scale=1)
    for lo, hi, ulo, uhi in zip(base[0].data["lower_mm"], base[0].data["upper_mm"],
                                unit[0].data["lower_mm"], unit[0].data["upper_mm"],
                                strict=True):
        assert max(lo, 1e3 * ulo) <= min(hi, 1e3 * uhi) * (1 + 1e-12)


def test_refusals():
    crank = Mechanism(name="slider-crank", joints=["rho"], pose=["c", "s"],
                      constraints=["(rho - r*c)^2 + (r*s)^2 - L^2"],
                      relations=["c^2 + s^2 - 1"], params={"r": 5, "L": 5},
                      home={"c": "3/5", "s": "4/5", "rho": 6})
    # a path off the relation c² + s² = 1 is not a motion of the crank: not decided, so
    # its extrema are not attempted
    off = certify_mechanism_extrema(Circle((0, 0), 0.5, XY), mech=crank)
    assert [c.status for c in off] == ["undecided", "undecided"]
    with pytest.raises(InputError, match="width"):
        certify_mechanism_extrema(Circle((0, 0), 50, XY), 2.0, mech=BIGLIDE)
    with pytest.raises(InputError, match="2 signs"):
        certify_mechanism_extrema(Circle((0, 0), 50, XY), mode="+++", mech=BIGLIDE)
    with pytest.raises(InputError, match="Mechanism"):
        certify_mechanism_extrema(Circle((0, 0), 50, XY), mech="biglide")


def test_certify_trajectory_lists_the_extrema():
    cert = certify_trajectory(Circle((0, 0, 0), 40), width=1e-3, robot=LINEAR_DELTA,
                              samples=3)
    assert cert.all_proved
    names = [c.claim for c in cert.claims]
    assert names[3:5] == ["max_abs_error", "mean_abs_error"]
    assert "not_certified" not in cert.inputs and cert.inputs["subintervals"] > 0
    direct = certify_mechanism_extrema(Circle((0, 0, 0), 40), 1e-3, mech=LINEAR_DELTA)
    assert np.allclose(cert.claims[3].data["upper_mm"], direct[0].data["upper_mm"])
