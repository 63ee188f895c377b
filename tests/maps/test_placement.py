"""Best placement: the optimiser against brute force, the box, feasibility, the CLI."""

from __future__ import annotations

import json

import numpy as np
import pytest

from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.cli import main
from orthoglide_cas.maps.accuracy_map import Grid, compute_map, evaluate_centers
from orthoglide_cas.maps.placement import nelder_mead, objective, place


def test_nelder_mead_on_smooth_and_kinked_functions():
    rosen = lambda p: (1 - p[0]) ** 2 + 100 * (p[1] - p[0] ** 2) ** 2  # noqa: E731
    x, f, _, _ = nelder_mead(rosen, [-1.2, 1.0], [0.5, 0.5], [-5, -5], [5, 5], xtol=1e-9,
                             max_iter=5000)
    assert np.allclose(x, [1, 1], atol=1e-5) and f < 1e-10
    minimax = lambda p: max(abs(p[0] - 0.3), abs(p[1] + 0.7), 0.5 * abs(p[0] + p[1]))  # noqa
    x, f, _, _ = nelder_mead(minimax, [2.0, 2.0], [1.0, 1.0], [-5, -5], [5, 5], xtol=1e-10,
                             max_iter=5000)
    assert f == pytest.approx(0.1, abs=1e-6)  # min of the max: t >= 0.1 from |x + y| <= 2t
    # the optimum of an unconstrained quadratic outside the box is the nearest box point
    x, f, _, _ = nelder_mead(lambda p: (p[0] - 3) ** 2 + (p[1] - 0.5) ** 2, [0, 0], [0.4, 0.4],
                             [-1, -1], [1, 1], xtol=1e-9)
    assert np.allclose(x, [1.0, 0.5], atol=1e-6)


def test_nelder_mead_with_infeasible_walls():
    f = lambda p: np.inf if p[0] < 0.2 else (p[0] - 0.1) ** 2 + p[1] ** 2  # noqa: E731
    x, fx, _, _ = nelder_mead(f, [1.0, 1.0], [0.3, 0.3], [-1, -1], [2, 2], xtol=1e-7)
    assert np.isfinite(fx) and x[0] >= 0.2 and x[0] == pytest.approx(0.2, abs=1e-4)


def test_nelder_mead_stops_on_a_box_corner():
    """An optimum on the box boundary: the clipped simplex collapses onto it (scipy accepts an
    outside contraction that is no worse than the reflection) in a handful of evaluations --
    the hand simplex this replaced shrank 14 times there (68 evaluations in one dimension)."""
    x, f, _, ev = nelder_mead(lambda p: -p[0], [100.0], [12.5], [-100], [100])
    assert x.tolist() == [100.0] and f == -100.0 and ev <= 8
    x, f, _, ev = nelder_mead(lambda p: -p[0] - p[1], [0.0, 0.0], [1.0, 1.0], [-1, -1], [1, 1])
    assert x.tolist() == [1.0, 1.0] and ev <= 20
    x, f, it, ev = nelder_mead(lambda p: 2.0, [], [], [], [])  # no free coordinate
    assert x.size == 0 and (f, it, ev) == (2.0, 0, 1)


def test_place_with_every_coordinate_fixed():
    res = place(box=(0, 0, 0, 0, 0, 0), samples=101, coarse=2, check=False)
    assert res.center == [0.0, 0.0, 0.0] and res.feasible
    assert res.worst_max_mm == objective([[0.0], [0.0], [0.0]], samples=101)[0]


def test_place_beats_a_fine_brute_force_grid_in_a_plane():
    box = (-60.0, 60.0, -60.0, 60.0, 20.0, 20.0)
    res = place(box=box, samples=101, coarse=7, starts=2, check_samples=801, check_points=7,
                certify_width=None)
    grid = Grid({"x": np.linspace(-60, 60, 49), "y": np.linspace(-60, 60, 49)}, {"z": 20.0})
    brute = compute_map(grid, samples=101)
    best = np.nanmin(np.where(brute.status == 0, brute.worst_max_mm, np.nan))
    assert res.feasible and res.status == "ok"
    assert res.worst_max_mm <= best + 1e-9
    assert res.worst_max_mm <= res.coarse["best_mm"]
    assert res.center[2] == 20.0
    assert all(lo <= c <= hi for c, lo, hi in zip(res.center, box[::2], box[1::2], strict=True))
    # reported value is the objective at the reported centre
    f = objective(np.array(res.center)[:, None], samples=101)[0]
    assert f == res.worst_max_mm
    assert res.check["optimum_confirmed"]
    assert res.check["dense_worst_max_mm"] >= res.worst_max_mm - 1e-9  # sampled max <= true
    assert abs(res.check["dense_minus_sampled_mm"]) < 5e-3


def test_place_in_one_dimension_matches_brute_force():
    box = (-100.0, 100.0, 0.0, 0.0, 0.0, 0.0)
    res = place(box=box, samples=101, coarse=9, starts=2, check=False)
    xs = np.linspace(-100, 100, 2001)
    vals = objective(np.stack([xs, 0 * xs, 0 * xs]), samples=101)
    i = int(np.argmin(vals))
    assert res.worst_max_mm <= vals[i] + 1e-9
    assert abs(res.center[0] - xs[i]) <= 0.5  # the same minimiser, to the brute-force step


def test_numbers_of_the_docs_page():
    """docs/design-tools.md: the optimum printed by `place --box -120 120 -120 120 -120 120`,
    its equal axes, 13 % below T3, and the plane-z=0 map's best and corner centres."""
    opt = evaluate_centers(np.array([[120.0], [-83.3584], [0.9195]]))
    assert opt.status[0] == 0
    assert opt.max_mm[:, 0] == pytest.approx([1.09512] * 3, abs=1e-5)
    assert opt.mean_mm[:, 0] == pytest.approx([0.44208, 0.45216, 0.34630], abs=1e-5)
    t3 = objective([[0.0], [0.0], [0.0]])[0]
    assert t3 == pytest.approx(1.2605, abs=1e-4)
    assert 1 - opt.worst_max_mm[0] / t3 == pytest.approx(0.13, abs=0.005)
    best, corner = objective([[115.0, -120.0], [-85.0, -120.0], [0.0, 0.0]])
    assert best == pytest.approx(1.0989, abs=1e-4) and corner > 2.0


def test_infeasible_box():
    res = place(box=(400, 420, 0, 10, 0, 10), coarse=3, samples=51)
    assert not res.feasible and res.status == "infeasible"
    assert res.as_dict()["worst_max_mm"] is None  # strict JSON, no Infinity


def test_bad_boxes():
    for box in ((0, 1, 0, 1, 0), (1, 0, 0, 1, 0, 1), (0, np.nan, 0, 1, 0, 1)):
        with pytest.raises(InputError):
            place(box=box)
    with pytest.raises(InputError, match="certify width"):  # refused before any work
        place(box=(0, 1, 0, 1, 0, 1), certify_width=-1.0)


def test_cli_place_json(capsys):
    argv = ["place", "--radius", "40", "--box", "-40", "40", "-40", "40", "0", "0",
            "--samples", "101", "--coarse", "5", "--starts", "1", "--serial", "--no-certify",
            "--json"]
    assert main(argv) == 0
    out = json.loads(capsys.readouterr().out)
    direct = place(box=(-40, 40, -40, 40, 0, 0), samples=101, coarse=5, starts=1,
                   certify_width=None)
    assert out["center"] == direct.center and out["worst_max_mm"] == direct.worst_max_mm
    assert out["check"]["optimum_confirmed"] is True
    assert main(argv[:-1]) == 0
    assert "optimum confirmed" in capsys.readouterr().out
    assert main(["place", "--box", "400", "420", "0", "1", "0", "1", "--serial",
                 "--samples", "21", "--coarse", "2"]) == 1
    assert "no feasible centre" in capsys.readouterr().out


def test_optimum_certified_by_ball_arithmetic():
    pytest.importorskip("orthoglide_cas.certify", reason="the certify module is not installed")
    res = place(box=(60, 120, -120, -60, 0, 0), samples=201, coarse=4, starts=1,
                check_samples=2001, check_points=3, certify_width=1e-4)
    cert = res.check["certify"]
    assert cert["status"] == "proved"
    assert set(cert["path_claims"].values()) == {"proved"}
    lo, hi = cert["worst_max_enclosure_mm"]
    # every sampled max is a lower bound of the true max: below the certified upper bound,
    # and the denser the sampling, the closer to the enclosure
    assert res.worst_max_mm <= hi and res.check["dense_worst_max_mm"] <= hi
    assert res.check["dense_worst_max_mm"] >= res.worst_max_mm
    assert lo - res.check["dense_worst_max_mm"] < 1e-4 * hi


def test_place_flags_and_counts_are_checked_up_front():
    # issue 20: a truthy string ran the 729-centre check; an array raised numpy's ValueError
    for kwargs, what in [({"check": "no"}, "check must be True or False"),
                         ({"allow_limits": np.ones(3)}, "allow_limits must be True or False"),
                         ({"progress": 1}, "progress must be True or False"),
                         ({"coarse": 10**7}, "coarse must be at most"),
                         ({"box": np.float64(3.0)}, "box must be")]:
        with pytest.raises(InputError, match=what):
            place(**{"box": (-20, 20, -20, 20, 0, 0), "coarse": 2, "samples": 11, **kwargs})


def test_place_objective_is_described_and_orthoglide_has_no_rad():
    res = place(box=(-20, 20, -20, 20, 0, 0), coarse=2, samples=21, starts=1, check=False)
    assert res.params["objective"].startswith("max over the axes")
    assert res.worst_max_rad is None and "worst_max_rad" not in res.as_dict()
