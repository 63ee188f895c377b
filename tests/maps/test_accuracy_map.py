"""Workspace accuracy maps: agreement with the per-trajectory pipeline, statuses, symmetry, I/O."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from orthoglide_cas.base.exceptions import InputError, SingularityError, WorkspaceError
from orthoglide_cas.base.paper import TABLE2, table2_tolerance
from orthoglide_cas.cli import main
from orthoglide_cas.errors import ErrorModel, trajectory_errors
from orthoglide_cas.maps.accuracy_map import (
    LIMITS,
    OK,
    SERIAL,
    SINGULAR,
    STATUS,
    WORKSPACE,
    Grid,
    box_grid,
    compute_map,
    evaluate_centers,
    plane_grid,
)
from orthoglide_cas.path.trajectory import PAPER_CENTERS, Circle, check_limits, joint_motion
from orthoglide_cas.plotting.design import plot_map

PAPER_C = np.array(list(PAPER_CENTERS.values()), dtype=float).T


def test_paper_centres_equal_the_trajectory_pipeline():
    res = evaluate_centers(PAPER_C, samples=401)
    for i, center in enumerate(PAPER_CENTERS.values()):
        ref = trajectory_errors(joint_motion(Circle(center), samples=401))
        assert np.allclose(res.max_mm[:, i], ref.max_mm, rtol=1e-12, atol=0)
        assert np.allclose(res.mean_mm[:, i], ref.mean_mm, rtol=1e-12, atol=0)
        assert np.allclose(res.peak_velocity[:, i], ref.limits.peak_velocity, rtol=1e-12)
        assert np.allclose(res.peak_acceleration[:, i], ref.limits.peak_acceleration,
                           rtol=1e-12)
    assert res.status.tolist() == [OK] * 5


def test_table2_from_a_map_of_the_paper_centres():
    res = evaluate_centers(PAPER_C, samples=2001)
    for i, name in enumerate(PAPER_CENTERS):
        for j, axis in enumerate("xyz"):
            pmax, pmean = TABLE2[name][axis]
            assert abs(res.max_mm[j, i] - float(pmax)) <= table2_tolerance(pmax)
            assert abs(res.mean_mm[j, i] - float(pmean)) <= table2_tolerance(pmean)


@pytest.mark.parametrize(("samples", "max_diff", "mean_diff"),
                         [(101, 2.7e-3, 1.5e-5), (201, 1.5e-3, 9.5e-7), (401, 3.6e-4, 7.2e-8),
                          (801, 1.6e-4, 5.8e-9), (2001, 1.7e-5, 1.6e-12)])
def test_samples_table_of_the_docs(samples, max_diff, mean_diff):
    """docs/design-tools.md, "Samples per circle": the largest change of the max and mean of
    the paper's five circles against 20001 samples (and DEFAULT_SAMPLES' comment: 401)."""
    ref = evaluate_centers(PAPER_C, samples=20001)
    res = evaluate_centers(PAPER_C, samples=samples)
    assert np.abs(res.max_mm - ref.max_mm).max() == pytest.approx(max_diff, rel=0.05)
    assert np.abs(res.mean_mm - ref.mean_mm).max() == pytest.approx(mean_diff, rel=0.05,
                                                                    abs=1e-11)
    assert np.all(res.max_mm <= ref.max_mm + 1e-12)  # a sampled max is a lower bound here


def test_status_agrees_with_joint_motion():
    """Every centre: WorkspaceError ↔ workspace, SingularityError ↔ singular/serial,
    check_limits ↔ ok/limits."""
    grid = Grid({"x": np.arange(-260.0, 261.0, 65.0), "y": np.arange(-260.0, 261.0, 65.0)},
                {"z": 60.0})
    res = evaluate_centers(grid.centers, radius=90.0, duration=1.0, samples=301)
    seen = set()
    for i in range(grid.size):
        c = grid.centers[:, i]
        try:
            motion = joint_motion(Circle(c, radius=90.0, duration=1.0), samples=301)
        except WorkspaceError:
            expected = WORKSPACE
        except SingularityError as exc:
            expected = SERIAL if "serial" in str(exc) else SINGULAR
        else:
            expected = OK if check_limits(motion).ok else LIMITS
            ref = trajectory_errors(motion)
            assert np.allclose(res.max_mm[:, i], ref.max_mm, rtol=1e-12)
        assert res.status[i] == expected, (c, STATUS[res.status[i]], STATUS[expected])
        seen.add(expected)
    assert {OK, WORKSPACE, SINGULAR, LIMITS} <= seen  # the grid exercises each case


def test_nan_exactly_where_not_computed():
    grid = plane_grid("z=0", (-330, 330), 110)
    res = evaluate_centers(grid.centers, samples=101)
    computed = (res.status == OK) | (res.status == LIMITS)
    assert np.all(np.isfinite(res.max_mm[:, computed]))
    assert np.all(np.isnan(res.max_mm[:, ~computed]))
    assert (~computed).any()
    assert np.all(res.mean_mm[:, computed] <= res.max_mm[:, computed])
    assert np.all(res.mean_mm[:, computed] >= 0)


def test_chunking_does_not_change_a_bit():
    grid = plane_grid("z=20", (-150, 150), 15)
    a = compute_map(grid, samples=101, chunk=7)
    b = compute_map(grid, samples=101, chunk=10_000)
    for name in ("max_mm", "mean_mm", "peak_velocity", "peak_acceleration", "status"):
        assert np.array_equal(getattr(a.result, name), getattr(b.result, name), equal_nan=True)


@settings(max_examples=15, deadline=None)
@given(c=st.tuples(*[st.floats(-100, 100)] * 3))
def test_cyclic_symmetry_of_the_mechanism(c):
    """(x, y, z) → (z, x, y) with joints permuted likewise is a symmetry of the Orthoglide:
    the xy circle at (a, b, c) becomes the yz circle at (c, a, b), errors permuted."""
    a, b, cz = c
    r1 = evaluate_centers([[a], [b], [cz]], plane="xy", samples=151)
    r2 = evaluate_centers([[cz], [a], [b]], plane="yz", samples=151)
    assert r1.status[0] == r2.status[0]
    if r1.status[0] in (OK, LIMITS):
        assert np.allclose(r2.max_mm[:, 0], r1.max_mm[[2, 0, 1], 0], rtol=1e-9)
        assert np.allclose(r2.mean_mm[:, 0], r1.mean_mm[[2, 0, 1], 0], rtol=1e-9)


def test_error_model_linearity():
    """Eq. 15 is homogeneous of degree 1 in the k's."""
    grid = plane_grid("z=0", (-80, 80), 40)
    base = compute_map(grid, samples=101)
    k = np.array([4e-5, 5e-7, 2.4e-7])
    doubled = compute_map(grid, samples=101, model=ErrorModel(*(2.5 * k)))
    assert np.allclose(doubled.max_mm, 2.5 * base.max_mm, rtol=1e-12)


def test_grids():
    g = plane_grid("y=5", (-10, 10, 0, 7), 5)
    assert list(g.axes) == ["x", "z"] and g.shape == (5, 2)
    assert np.all(g.centers[1] == 5.0)
    assert g.centers[:, 1].tolist() == [-10.0, 5.0, 5.0]
    b = box_grid((0, 1, 0, 2, 0, 3), 1)
    assert b.shape == (2, 3, 4) and b.size == 24
    for bad in (lambda: plane_grid("q=1", (0, 1), 1), lambda: plane_grid("z=0", (1, 0), 1),
                lambda: plane_grid("z=0", (0, 1), 0), lambda: box_grid((0, 1, 0, 1), 1)):
        with pytest.raises(InputError):
            bad()


def test_actuator_limits_are_flagged():
    fast = evaluate_centers(PAPER_C, duration=0.25, samples=201)
    assert (fast.status == LIMITS).all()
    motion = joint_motion(Circle(PAPER_CENTERS["T3"], duration=0.25), samples=201)
    assert not check_limits(motion).ok
    assert np.allclose(fast.peak_acceleration[:, 2], check_limits(motion).peak_acceleration)


def test_save_writes_consistent_files(tmp_path):
    amap = compute_map(box_grid((-300, 100, -100, 100, 0, 100), 100), samples=51)
    files = amap.save(tmp_path, command=["test"], plot=plot_map)
    assert files == ["accuracy_map.npz", "accuracy_map.csv", "accuracy_map.json",
                     "accuracy_map.png"]
    npz = np.load(tmp_path / "accuracy_map.npz")
    assert np.array_equal(npz["max_mm"], amap.max_mm, equal_nan=True)
    assert tuple(npz["shape"]) == amap.shape
    with open(tmp_path / "accuracy_map.csv") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == amap.grid.size
    for row, code, worst in zip(rows, amap.status, amap.worst_max_mm, strict=True):
        assert row["status"] == STATUS[code]
        assert (row["worst_max_mm"] == "") == bool(np.isnan(worst))
        if row["worst_max_mm"]:
            assert float(row["worst_max_mm"]) == pytest.approx(worst, rel=1e-9)
    side = json.loads((tmp_path / "accuracy_map.json").read_text())
    assert side["command"] == ["test"] and "numpy" in side["versions"]
    assert sum(side["counts"].values()) == amap.grid.size
    assert (tmp_path / "accuracy_map.png").stat().st_size > 5000
    # a map computes, it does not draw: the figure is the caller's drawing function
    assert amap.save(tmp_path / "bare", command=["test"])[-1] == "accuracy_map.json"
    with pytest.raises(TypeError, match="plot_map"):
        amap.save(tmp_path / "bare", plot=True)


def test_cli_map(tmp_path, capsys):
    out = tmp_path / "m"
    assert main(["map", "--plane", "z=0", "--range", "-120", "120", "--step", "60",
                 "--serial", "--samples", "101", "--out", str(out), "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["centres"] == 25
    npz = np.load(out / "accuracy_map.npz")
    ref = compute_map(plane_grid("z=0", (-120, 120), 60), samples=101)
    assert np.array_equal(npz["max_mm"], ref.max_mm, equal_nan=True)
    best = ref.best()
    assert summary["best"]["center"] == best["center"]
    assert main(["map", "--box", "-50", "50", "-50", "50", "0", "50", "--step", "50",
                 "--serial", "--samples", "51", "--out", str(tmp_path / "b")]) == 0
    assert "18 centres (3 x 3 x 2)" in capsys.readouterr().out


@pytest.mark.parametrize("argv", [["--plane", "w=3"], ["--step", "-1"], ["--range", "1", "0"],
                                  ["--k", "1", "2", "nan"], ["--range", "1", "2", "3"],
                                  ["--range", "0", "0", "--samples", "11", "--no-plot",
                                   "--name", "no/such/folder/m"]])
def test_cli_map_bad_input(tmp_path, capsys, argv):
    try:
        status = main(["map", "--serial", "--out", str(tmp_path), *argv])
    except SystemExit as exc:  # argparse's own errors
        status = exc.code
    err = capsys.readouterr().err
    assert status == 2 and err.count("\n") == 1 and "Traceback" not in err


def _have_cc():
    try:
        from orthoglide_cas.codegen import c_compiler
    except ImportError:
        return False
    return c_compiler() is not None


@pytest.mark.skipif(not _have_cc(), reason="needs orthoglide_cas.codegen and a C compiler (cc)")
def test_generated_c_engine_agrees_with_numpy():
    grid = plane_grid("z=30", (-300, 300), 60)
    a = compute_map(grid, samples=201)
    b = compute_map(grid, samples=201, engine="c")
    assert np.array_equal(a.status, b.status)
    ok = np.isfinite(a.max_mm)
    assert ok.any() and np.array_equal(ok, np.isfinite(b.max_mm))
    for name in ("max_mm", "mean_mm", "peak_velocity", "peak_acceleration"):
        x, y = getattr(a.result, name)[ok], getattr(b.result, name)[ok]
        # a joint at rest has rates that are 0 up to rounding: absolute tolerance at 1e-12
        # of the array's scale
        assert np.allclose(x, y, rtol=1e-10, atol=1e-12 * np.abs(x).max()), name
    with pytest.raises(InputError, match="C engine"):
        from orthoglide_cas.errors.fitting import FittedModel

        evaluate_centers(np.zeros((3, 1)), engine="c",
                         model=FittedModel("rate", ("1", "rhod"), ((1.0, 0.0),) * 3))


# ------------------------------------------------- issue 20: no rad value in a mm objective

def test_objective_keeps_angles_out_of_the_mm_max():
    from orthoglide_cas.maps.accuracy_map import CenterErrors

    # phi's error (rad) is the largest number: a mixed max would pick it
    max_mm = np.array([[0.2, np.nan], [0.1, np.nan], [0.7, np.nan]])
    res = CenterErrors(max_mm, max_mm / 2, np.zeros((3, 2)), np.zeros((3, 2)),
                       np.array([0, 1], dtype=np.int8), angle_rows=(2,))
    assert res.worst_max_mm[0] == 0.2 and res.worst_max_rad[0] == 0.7
    assert res.objective[0] == 0.2 and res.objective_unit == "mm"
    assert np.isnan(res.objective[1])
    angles_only = CenterErrors(max_mm[2:], max_mm[2:], np.zeros((3, 2)), np.zeros((3, 2)),
                               np.array([0, 1], dtype=np.int8), angle_rows=(0,))
    assert angles_only.objective_unit == "rad" and angles_only.objective[0] == 0.7
    assert np.isnan(angles_only.worst_max_mm[0])
    both = CenterErrors.concatenate([res, res])
    assert both.angle_rows == (2,) and both.worst_max_mm.tolist()[::2] == [0.2, 0.2]


def test_3rpr_map_objective_is_over_the_length_axes(tmp_path):
    from orthoglide_cas.maps.placement import objective
    from orthoglide_cas.mechanism.angles import interface_names, unit
    from orthoglide_cas.mechanisms import RPR3

    grid = plane_grid("phi=0.9", (14.92, 14.92, -1.34, -1.34), 1, pose=RPR3)
    amap = compute_map(grid, radius=1, samples=21, robot=RPR3, progress=False)
    assert amap.counts()["ok"] == 1
    names = interface_names(RPR3)
    lengths = [i for i, n in enumerate(names) if unit(n) == "mm"]
    angles = [i for i, n in enumerate(names) if unit(n) == "rad"]
    assert lengths == [0, 1] and angles == [2]
    best = amap.best()
    assert best["worst_max_mm"] == max(amap.max_mm[i, 0] for i in lengths)
    assert best["worst_max_rad"] == amap.max_mm[2, 0]
    assert "length axes (x, y)" in best["objective"] and "(phi)" in best["objective"]
    assert objective(amap.centers, radius=1, samples=21, robot=RPR3)[0] == best["worst_max_mm"]
    amap.save(tmp_path, plot=False)
    with open(tmp_path / "accuracy_map.csv") as fh:
        row = next(csv.DictReader(fh))
    assert float(row["worst_max_mm"]) == pytest.approx(best["worst_max_mm"], rel=1e-9)
    assert float(row["worst_max_rad"]) == pytest.approx(best["worst_max_rad"], rel=1e-9)
