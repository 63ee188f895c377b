"""The fit to Table 1's summary statistics: it recovers known constants from their own
statistics, its residuals are the ones the report prints, it is the best point of a grid, and
its Table 2 is Eq. 15 with the fitted constants."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.base.paper import TABLE1
from orthoglide_cas.errors import (
    PAPER_MODEL,
    PAPER_SCALE,
    ErrorModel,
    axis_statistics,
    joint_errors,
    trajectory_errors,
)
from orthoglide_cas.errors.fitting import (
    MODELS,
    STATISTICS,
    fit_statistics,
    model_statistics,
    statistics_blocks,
    table1_statistics,
)
from orthoglide_cas.path.trajectory import joint_motion, paper_trajectories
from orthoglide_cas.report import STAGES, format_fit_residuals, table1_analysis

#: The reproduce stage of Table 1, found by its name in the pipeline.
STAGE_TABLE1 = next(s for s in STAGES if s.__name__.lstrip("_") == "stage_table1")


@pytest.fixture(scope="module")
def motions():
    return {n: joint_motion(t, samples=2001) for n, t in paper_trajectories().items()}


@pytest.fixture(scope="module")
def analysis():
    return table1_analysis()


def _statistics_by_axis_statistics(k, motions):
    """Independent of the fit's own code: ErrorModel → joint_errors → axis_statistics, µm."""
    rows = []
    for name, m in motions.items():
        s = axis_statistics(PAPER_SCALE * joint_errors(m, ErrorModel(*k)) * 1e3)
        rows.append({"trajectory": name, **{
            f"drho{i + 1}": {"min_um": s.minimum[i], "max_um": s.maximum[i],
                             "mean_abs_um": s.mean_abs[i]} for i in range(3)}})
    return rows


def test_table1_is_the_papers_data():
    rows = table1_statistics()
    assert [r["trajectory"] for r in rows] == list(TABLE1)
    for r in rows:
        for j in ("rho1", "rho2", "rho3"):
            assert tuple(r[f"d{j}"][s] for s in STATISTICS) == tuple(
                float(v) for v in TABLE1[r["trajectory"]][j])


def test_model_statistics_match_axis_statistics(motions):
    k = (1e-5, -1e-6, 5e-8)
    mine = model_statistics(k, motions)
    ref = _statistics_by_axis_statistics(k, motions)
    for a, b in zip(mine, ref, strict=True):
        for j in ("drho1", "drho2", "drho3"):
            for s in STATISTICS:
                assert a[j][s] == pytest.approx(b[j][s], rel=1e-12, abs=1e-9)


@pytest.mark.parametrize("k", [
    PAPER_MODEL.k,                      # Eq. 13 itself
    (9.9e-6, -1.5e-6, 2e-8),            # near the Table 1 fit
    (-6e-5, 8e-7, -1.2e-7),             # every sign flipped
    (2e-4, 1e-8, 3e-7),                 # offset-dominated
    (0.0, 2e-6, -4e-8),                 # no offset
])
def test_statistics_of_known_constants_are_fitted_back_to_them(motions, k):
    """The test that can fail: statistics made from known k's (by an independent route) must
    give those k's back, the residuals vanish and the active set is stable."""
    targets = _statistics_by_axis_statistics(k, motions)
    fit = fit_statistics(targets, motions)
    scale = np.array([1.0, 500.0, 5000.0])  # typical |rho_dot|, |rho_ddot|: compare effects
    assert np.allclose(np.asarray(fit.k) * scale, np.asarray(k) * scale, rtol=0, atol=1e-12)
    assert fit.rms_um < 1e-6
    assert fit.stable


def test_k3_zero_is_pinned_only_at_second_order(motions):
    """With k3 = 0 exactly the extremes of the velocity term sit where rho_ddot = 0 and the
    statistics depend on k3 at second order only: the fit reproduces the statistics to a
    nanometre, but k3 only to ~1e-9 (against Eq. 13's 2.4e-7)."""
    k = (9.9e-6, -1.5e-6, 0.0)
    fit = fit_statistics(_statistics_by_axis_statistics(k, motions), motions)
    assert fit.rms_um < 1e-2
    assert fit.k[0] == pytest.approx(k[0], rel=1e-3) and fit.k[1] == pytest.approx(k[1],
                                                                                   rel=1e-3)
    assert abs(fit.k[2]) < 1e-8


def test_fit_in_other_units_and_models(motions):
    k = (1e-5, 1e-6, 1e-7)
    targets = _statistics_by_axis_statistics(k, motions)
    fit_um = fit_statistics(targets, motions, k_unit="um")
    assert np.allclose(fit_um.k, np.asarray(k) * 1e6, rtol=1e-9)
    rate = fit_statistics(targets, motions, model="rate")  # misses the acceleration term
    assert rate.k.shape == (2,) and rate.rms_um > 1.0


def test_table1_fit_residuals_are_those_printed(analysis, tmp_path):
    fit = analysis["fit"]
    # residual = fitted − Table 1, with fitted recomputed by an independent route
    ref = _statistics_by_axis_statistics(tuple(fit.k), analysis["motions"])
    t1 = {r["trajectory"]: r for r in table1_statistics()}
    for (name, joint, stat), res in zip(fit.labels, fit.residual_um, strict=True):
        row = next(r for r in ref if r["trajectory"] == name)
        assert res == pytest.approx(row[joint][stat] - t1[name][joint][stat], abs=1e-6)
    # the report prints exactly these residuals, one decimal
    STAGE_TABLE1(tmp_path, {"summary": [], "samples": 2001})
    text = (tmp_path / "table1.md").read_text()
    assert format_fit_residuals(fit) in text
    printed = {}
    for line in text.splitlines():
        cells = [c.strip() for c in line.strip("|").split("|")]
        if len(cells) == 11 and cells[0] in TABLE1 and cells[1].startswith("Δρ"):
            printed.setdefault((cells[0], cells[1]), []).append(cells)
    rows = {(r["trajectory"], "Δρ" + r["joint"][-1]): r for r in fit.rows()}
    for key, r in rows.items():
        cells = printed[key][-1]  # the residual table is the last per trajectory and joint
        for i, stat in enumerate(STATISTICS):
            assert float(cells[2 + 3 * i]) == round(r["target_um"][stat], 1)
            assert float(cells[3 + 3 * i]) == round(r["fitted_um"][stat], 1)
            assert float(cells[4 + 3 * i]) == pytest.approx(round(r["residual_um"][stat], 1))


def test_table1_fit_is_the_best_point_of_a_grid():
    """At 201 samples, no point of a grid around the fit has a lower cost."""
    small = {n: joint_motion(t, samples=201) for n, t in paper_trajectories().items()}
    fit = fit_statistics(table1_statistics(), small)
    target = fit.target_um
    best = float(fit.residual_um @ fit.residual_um)
    k1s = np.linspace(-1e-4, 1e-4, 9)
    k2s = np.linspace(-3e-6, 3e-6, 13)
    k3s = np.linspace(-3e-7, 3e-7, 13)
    for k in itertools.product(k1s, k2s, k3s):
        rows = model_statistics(k, small)
        stats = np.array([r[j][s] for r in rows for j in ("drho1", "drho2", "drho3")
                          for s in STATISTICS])
        assert float(((stats - target) ** 2).sum()) >= best * (1 - 1e-9)


def test_table1_fit_numbers(analysis):
    fit = analysis["fit"]
    assert len(fit.labels) == 45 and fit.dof == 42
    assert fit.k[1] < 0 and abs(fit.k[2]) < 1e-8  # velocity term negative, acceleration ~0
    for j in range(3):  # Eq. 13 lies outside every profile interval
        assert fit.low[j] <= fit.k[j] <= fit.high[j]
        assert not fit.low[j] <= PAPER_MODEL.k[j] <= fit.high[j]
    assert 120 < fit.rms_um < 140 < analysis["eq13_rms_um"]


def test_fitted_table2_is_eq15_with_the_fitted_constants(analysis):
    fit = analysis["fit"]
    for name, m in analysis["motions"].items():
        res = trajectory_errors(m, ErrorModel(*fit.k))
        rows = [r for r in analysis["fitted"] if r["trajectory"] == name]
        for i, r in enumerate(rows):
            assert r["max_mm"] == pytest.approx(res.max_mm[i], rel=1e-12)
            assert r["mean_mm"] == pytest.approx(res.mean_mm[i], rel=1e-12)


def test_eq13_against_table1_ratios(analysis):
    """Under the Table 2 convention Eq. 13 runs 2-5x outside Table 1 on joint 1."""
    ranges = analysis["ranges"]
    lo, hi = ranges["drho1"]["min_um"]
    assert 4.0 < lo < hi < 5.0
    lo, hi = ranges["drho1"]["mean_abs_um"]
    assert 2.5 < lo < hi < 4.0
    t1 = next(c for c in analysis["comparison"] if (c["trajectory"], c["joint"]) ==
              ("T1", "drho1"))
    assert round(t1["model_um"]["min_um"] / 1e3, 2) == -1.31
    assert round(t1["model_um"]["mean_abs_um"] / 1e3, 2) == 0.46
    t3 = next(c for c in analysis["comparison"] if (c["trajectory"], c["joint"]) ==
              ("T3", "drho3"))
    assert t3["constant"] and t3["model_um"]["max_um"] == pytest.approx(40.0)


def test_conclusion_margins(analysis):
    order = [r["trajectory"] for r in analysis["conclusion"]]
    assert order == ["T5", "T1", "T4", "T2", "T3"]
    for verdict in analysis["verdicts"].values():
        assert verdict["largest_at_smallest_margin"] and verdict["smallest_at_largest_margin"]
    assert analysis["verdicts"]["paper"]["inversions"] == []


def test_bad_inputs_are_refused(motions):
    with pytest.raises(InputError, match="no joint motion"):
        fit_statistics([{"trajectory": "T9", "drho1": {}}], motions)
    with pytest.raises(InputError, match="unknown model"):
        fit_statistics(table1_statistics(), motions, model="cubic")
    with pytest.raises(InputError, match="needs"):
        fit_statistics([{"trajectory": "T1", "drho1": {"min_um": 1.0}, "drho2": {},
                         "drho3": {}}], motions)


def test_statistics_of_a_point_are_its_own_after_the_memo(motions):
    """The fit keeps the last point's statistics (a residual and its Jacobian share one
    evaluation): alternating points must each get their own values, equal to an independent
    numpy evaluation of min, max and trapezoid mean |Δρ| (µm)."""
    blocks = statistics_blocks(table1_statistics(), motions, MODELS["paper"])
    points = [np.array([40.0, 0.5, 0.24]), np.array([10.0, -0.2, 0.05])]
    for c in (points[0], points[1], points[0], points[0].copy(), points[1]):
        values, jac, _ = blocks.statistics(c)
        ref = []
        for motion in motions.values():
            t = np.asarray(motion.t)
            for i in range(3):
                d = c[0] + c[1] * motion.rhod[i] + c[2] * motion.rhodd[i]
                mean = float(np.sum(0.5 * (np.abs(d[1:]) + np.abs(d[:-1])) * np.diff(t))
                             / (t[-1] - t[0]))
                ref += [d.min(), d.max(), mean]
        np.testing.assert_allclose(values, ref, rtol=1e-12, atol=1e-9)
        # the Jacobian is that of a linear model: values = jac @ c where no sign changes
        assert jac.shape == (len(ref), 3)
        np.testing.assert_allclose(jac[0::3] @ c, values[0::3], rtol=1e-12, atol=1e-9)
