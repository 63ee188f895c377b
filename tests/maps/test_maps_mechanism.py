"""map, place and fit for any mechanism: the linear Delta against joint_motion, the orthogonal
Delta on the generic route against the Orthoglide's closed forms, the biglide file through the
CLI, and the vectorised IKP continuation against the one-path one."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

from orthoglide_cas.base.exceptions import InputError, SingularityError, WorkspaceError
from orthoglide_cas.cli import main
from orthoglide_cas.errors import ErrorModel, trajectory_errors
from orthoglide_cas.errors.fitting import (
    fit_error_model,
    read_measurements,
    simulate_measurements,
    write_measurements,
)
from orthoglide_cas.kinematics import solvers
from orthoglide_cas.maps.accuracy_map import (
    LIMITS,
    OK,
    SERIAL,
    SINGULAR,
    STATUS,
    WORKSPACE,
    compute_map,
    evaluate_centers,
    plane_grid,
)
from orthoglide_cas.maps.placement import place
from orthoglide_cas.mechanism import Mechanism
from orthoglide_cas.mechanisms import LINEAR_DELTA, ORTHOGLIDE, load, make_linear_delta
from orthoglide_cas.mechanisms.orthoglide import PROTOTYPE, resolve
from orthoglide_cas.path.trajectory import Circle, joint_motion

BIGLIDE = Path(__file__).resolve().parents[2] / "examples" / "biglide.toml"


def _generic_orthogonal_delta() -> Mechanism:
    """The orthogonal linear Delta (the Orthoglide's equations) with its pose renamed, so that
    :func:`resolve` routes it to the generic solvers instead of the closed forms."""
    mech = make_linear_delta()
    new = {s: sp.Symbol(n, real=True) for s, n in zip(mech.pose, ("u", "v", "w"), strict=True)}
    home = {new.get(s, s).name: v for s, v in mech.home_point.items() if s in
            (*mech.pose, *mech.joints)}
    return Mechanism(name="orthogonal_delta", joints=mech.joints, pose=tuple(new.values()),
                     constraints=[c.xreplace(new) for c in mech.constraints],
                     params=dict(mech.params), home=home)


def _motion_status(center, radius, samples, mode, robot, plane="xy"):
    """joint_motion's verdict on the circle: ('ok', motion) or (exception class, None)."""
    try:
        return "ok", joint_motion(Circle(tuple(center), radius, plane), samples=samples,
                                  mode=mode, robot=robot)
    except WorkspaceError:
        return WorkspaceError, None
    except SingularityError:
        return SingularityError, None


@pytest.mark.parametrize("mode, z", [("+++", 0.0), ("-++", 50.0)])
def test_delta_map_agrees_with_joint_motion(mode, z):
    """Each centre's status is joint_motion's verdict (ok/limits: it succeeds; workspace:
    WorkspaceError; singular/serial: SingularityError) and its errors trajectory_errors'."""
    radius, samples = 20.0, 101
    grid = plane_grid(f"z={z}", (-120, 120) if mode == "+++" else (-40, 40),
                      80 if mode == "+++" else 20, pose=LINEAR_DELTA)
    amap = compute_map(grid, radius=radius, samples=samples, mode=mode, robot=LINEAR_DELTA)
    seen = set()
    for i in range(grid.size):
        c = grid.centers[:, i]
        status, motion = _motion_status(c, radius, samples, mode, LINEAR_DELTA)
        code = int(amap.status[i])
        seen.add(STATUS[code])
        if status == "ok":
            assert code in (OK, LIMITS), (c, STATUS[code])
            res = trajectory_errors(motion)
            np.testing.assert_allclose(amap.max_mm[:, i], res.max_mm, rtol=1e-9)
            np.testing.assert_allclose(amap.mean_mm[:, i], res.mean_mm, rtol=1e-9)
            np.testing.assert_allclose(amap.result.peak_velocity[:, i],
                                       res.limits.peak_velocity, rtol=1e-9)
            assert amap.result.feasibility[i] == motion.feasibility
            assert (code == LIMITS) == (res.limits.ok is False)
        elif status is WorkspaceError:
            assert code == WORKSPACE, (c, STATUS[code])
            assert np.isnan(amap.max_mm[:, i]).all()
        else:
            assert code in (SINGULAR, SERIAL), (c, STATUS[code])
    # the grids reach outside the workspace (+++) and across det(A) = 0 (-++)
    assert "ok" in seen and ("workspace" in seen if mode == "+++" else "singular" in seen)
    assert amap.params["robot"] == "linear_delta" and amap.params["mode"] == mode


def test_orthogonal_delta_on_the_generic_route_gives_the_orthoglide_map():
    mech = _generic_orthogonal_delta()
    assert resolve(mech)[0] is None  # the generic route, not the closed forms
    kwargs = dict(radius=40.0, samples=101)
    ortho = compute_map(plane_grid("z=0", (-80, 80), 80), **kwargs)
    generic = compute_map(plane_grid("w=0", (-80, 80), 80, pose=mech), robot=mech, **kwargs)
    assert generic.status.tolist() == ortho.status.tolist()
    assert (ortho.status == OK).sum() >= 8
    for name in ("max_mm", "mean_mm", "peak_velocity", "peak_acceleration"):
        np.testing.assert_allclose(getattr(generic.result, name), getattr(ortho.result, name),
                                   rtol=1e-9, equal_nan=True)
    assert generic.params["pose"] == ["u", "v", "w"]


def test_the_maps_route_is_the_robot_s_whatever_form_it_is_given_in():
    """The record and the Mechanism take the closed forms (no feasibility column, the C
    engine), another mechanism the generic route (its feasibility, numpy only)."""
    centers = [[0.0], [0.0], [0.0]]
    for robot in (PROTOTYPE, ORTHOGLIDE):
        res = evaluate_centers(centers, samples=51, robot=robot)
        assert res.feasibility is None and res.status.tolist() == [OK]
    res = evaluate_centers(centers, radius=20, samples=51, robot=LINEAR_DELTA)
    assert res.feasibility.tolist() == ["certified"]
    with pytest.raises(InputError, match="C engine is generated for the Orthoglide only"):
        evaluate_centers(centers, samples=51, robot=LINEAR_DELTA, engine="c")
    with pytest.raises(InputError, match=r"\(one pair per pose variable of linear_delta\), got 2"):
        place(box=(0, 1), robot=LINEAR_DELTA)
    with pytest.raises(InputError, match=r"ZMIN ZMAX$"):
        place(box=(0, 1), robot=ORTHOGLIDE)


def test_place_on_the_delta_is_no_worse_than_the_grid():
    box = (-40.0, 40.0, -40.0, 40.0, 0.0, 0.0)
    kwargs = dict(radius=20.0, samples=101, robot=LINEAR_DELTA)
    res = place(box=box, coarse=5, starts=1, check=False, **kwargs)
    grid = plane_grid("z=0", (-40, 40), 10, pose=LINEAR_DELTA)
    best = compute_map(grid, **kwargs).best()
    assert res.feasible and res.status == "ok"
    assert res.worst_max_mm <= best["worst_max_mm"] + 1e-12
    assert res.params["robot"] == "linear_delta" and len(res.center) == 3
    # the value at the reported centre is the map's there
    again = evaluate_centers(np.array(res.center)[:, None], **kwargs)
    assert float(again.worst_max_mm[0]) == pytest.approx(res.worst_max_mm, rel=1e-12)


def test_fit_recovers_known_constants_from_delta_pose_data(tmp_path):
    truth = (3e-5, 6e-7, 2e-7)
    paths = [Circle((0, 0, 0), 40, name="A"), Circle((20, -10, 30), 30, "yz", name="B")]
    # 601 samples a run: the bias of the differentiated rates is well inside the intervals
    sim = simulate_measurements(paths, model=ErrorModel(*truth), samples=601, noise_um=10.0,
                                seed=0, robot=LINEAR_DELTA)
    csv = write_measurements(sim, tmp_path / "delta.csv", columns="xyz", robot=LINEAR_DELTA)
    assert Path(csv).read_text().splitlines()[0] == \
        "trajectory,t[s],x,y,z,drho1[um],drho2[um],drho3[um]"
    meas = read_measurements(csv, robot=LINEAR_DELTA)
    np.testing.assert_allclose(meas.rho, sim.rho, rtol=1e-12)  # the IKP of the pose columns
    fit = fit_error_model(meas)
    assert all(lo <= k <= hi for lo, k, hi in zip(fit.ci_low, truth, fit.ci_high, strict=True))
    assert fit.fitted_model(meas.rhod, meas.rhodd).shape == (3, meas.n)


def test_biglide_through_map_and_fit_cli(tmp_path, capsys):
    out = tmp_path / "map"
    assert main(["map", "--robot", str(BIGLIDE), "--serial", "--out", str(out), "--range",
                 "-20", "20", "--step", "20", "--radius", "20", "--samples", "51",
                 "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["centres"] == 9 and summary["counts"]["ok"] == 9
    assert summary["params"]["pose"] == ["x", "y"] and summary["params"]["mode"] == "++"
    assert summary["params"]["feasibility"] in ({"exact": 9}, {"certified": 9}, {"sampled": 9})
    assert len(summary["best"]["center"]) == 2
    header = (out / "accuracy_map.csv").read_text().splitlines()[0]
    assert header.startswith("cx,cy,status,feasibility,max_x,max_y,")
    assert (out / "accuracy_map.png").is_file()

    mech = load(BIGLIDE)
    paths = [Circle((0, 0), 40, (0, 1), name="A"), Circle((20, -10), 30, (0, 1), name="B")]
    sim = simulate_measurements(paths, samples=201, noise_um=10.0, seed=1, robot=mech)
    data = write_measurements(sim, tmp_path / "biglide.csv", columns="xyz", robot=mech)
    fit_json = tmp_path / "fit.json"
    assert main(["fit", str(data), "--robot", str(BIGLIDE), "--json", "--save",
                 str(fit_json)]) == 0
    report = json.loads(capsys.readouterr().out)
    np.testing.assert_allclose(report["fit"]["k"], (4e-5, 5e-7, 2.4e-7), rtol=0.03)
    assert list(report["table1_um"][0]) == ["trajectory", "samples", "drho1", "drho2"]
    assert len(report["fit"]["model_for_maps"]["k_mm_per_joint"]) == 2
    # the fitted model (two joints) maps the biglide
    assert main(["map", "--robot", str(BIGLIDE), "--serial", "--out", str(out), "--range",
                 "-20", "20", "--step", "40", "--radius", "20", "--samples", "51",
                 "--fit", str(fit_json), "--no-plot"]) == 0
    assert "4 centres" in capsys.readouterr().out


@pytest.mark.parametrize("argv, message", [
    (["map", "--robot", "BIGLIDE", "--box", "-20", "20"], "box must be 4 numbers"),
    (["map", "--robot", "BIGLIDE", "--plane", "z=0"], "plane must look like y=0 (x or y)"),
    (["map", "--robot", "linear_delta", "--plane", "w=0"], "plane must look like z=0"),
    (["map", "--robot", "BIGLIDE", "--circle-plane", "xz"], "biglide's pose variables are x"),
    (["map", "--robot", "linear_delta", "--mode", "++"], "needs 3 signs"),
    (["map", "--robot", "linear_delta", "--engine", "c"], "Orthoglide only"),
    (["place", "--robot", "BIGLIDE", "--box", "-20", "20", "-20", "20", "0", "0"],
     "box must be 4 finite numbers"),
    (["place", "--robot", "linear_delta", "--box", "-20", "20", "-20", "20"],
     "box must be 6 finite numbers"),
    (["map", "--circle-plane", "uv"], "--circle-plane must be one of xy, yz, zx"),
])
def test_bad_inputs_exit_2_with_one_line(argv, message, capsys, tmp_path):
    argv = [str(BIGLIDE) if a == "BIGLIDE" else a for a in argv]
    assert main([*argv, "--serial", "--out", str(tmp_path)]
                if argv[0] == "map" else [*argv, "--serial"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err and message in err, err


def test_library_refuses_centres_of_the_wrong_dimension():
    mech = load(BIGLIDE)
    with pytest.raises(InputError, match=r"shape \(2, m\) \(one row per pose coordinate of "
                                         r"biglide: x, y\)"):
        evaluate_centers(np.zeros((3, 1)), robot=mech)
    with pytest.raises(InputError, match="are not biglide's pose coordinates"):
        compute_map(plane_grid("z=0", (0, 0), 1), robot=mech)


def test_vectorised_continuation_equals_the_one_path_continuation():
    circle = Circle((0.0, 0.0, 0.0), 40.0)
    offset = circle.position(np.linspace(0.0, 1.0, 201))
    centres = np.array([[0.0, 60.0, -200.0, 10.0], [0.0, -30.0, 0.0, 10.0],
                        [0.0, 0.0, 0.0, 400.0]])
    X = centres[:, :, None] + offset[:, None, :]
    for label in ("+++", "-+-"):
        many = solvers.follow_ikp_paths(LINEAR_DELTA, X, label)
        for p in range(X.shape[1]):
            one = solvers.follow_ikp(LINEAR_DELTA, X[:, p], label)
            assert many.lost[p] == one.lost and many.label == one.label
            np.testing.assert_allclose(many.rho[:, p], one.rho, rtol=1e-12, equal_nan=True)
        assert (many.lost >= 0).any() and (many.lost < 0).any()


def test_vectorised_continuation_solves_exactly_where_the_label_is_ambiguous():
    """A joint-coupled mechanism (B not diagonal): every first sample by the exact solve."""
    mech = Mechanism(name="coupled", joints=["q1", "q2"], pose=["x", "y"],
                     constraints=["(x - q1)^2 + y^2 - l^2", "x^2 + (y - q1 - q2)^2 - l^2"],
                     params={"l": 10}, home={"x": 0, "y": 0, "q1": 10, "q2": 0})
    assert not solvers.label_determines_solution(mech)
    assert solvers.label_determines_solution(LINEAR_DELTA)
    circle = Circle((0.0, 0.0), 2.0, (0, 1))
    X = np.stack([circle.position(np.linspace(0, 1, 21)) + d for d in (0.0, 1.0)], axis=1)
    many = solvers.follow_ikp_paths(mech, X)
    assert many.start.tolist() == ["exact", "exact"]
    for p in range(2):
        np.testing.assert_allclose(many.rho[:, p], solvers.follow_ikp(mech, X[:, p]).rho,
                                   rtol=1e-12)
