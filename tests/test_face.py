"""The package face: ``import orthoglide_cas as og`` and the story it tells.

``og.ORTHOGLIDE`` is the built-in :class:`~orthoglide_cas.mechanism.Mechanism`, the kinematics
are robot first (:mod:`orthoglide_cas.kinematics.solvers`), and every stage that takes a
``robot`` gives the same result for ``og.ORTHOGLIDE`` as for its default: floats bit for bit,
records ``==`` (the wall-clock ``elapsed_s`` and the ``robot`` a motion carries aside).
"""

from __future__ import annotations

import dataclasses
import struct
import subprocess
import sys

import numpy as np
import pytest

import orthoglide_cas as og
from orthoglide_cas import kinematics, mechanisms
from orthoglide_cas.kinematics import solvers

#: The face, in the order of its story.
FACE = [
    "__version__",
    "Mechanism", "ORTHOGLIDE", "LINEAR_DELTA", "RPR3",
    "make_orthoglide", "make_linear_delta", "make_3rpr", "load",
    "ikp", "dkp", "ikp_all", "dkp_all",
    "QuinticTimeLaw", "Circle", "Segment", "paper_trajectory", "paper_trajectories",
    "joint_motion", "check_limits",
    "ErrorModel", "PAPER_MODEL", "trajectory_errors",
    "eliminate", "Elimination",
    "certify_trajectory", "certify_path", "certify_extrema", "certify_ikp", "certify_dkp",
    "compute_map", "place", "reproduce",
    "OrthoglideError", "InputError", "WorkspaceError", "SingularityError",
]

#: Fields that are not results: wall-clock time, and the robot object a motion carries.
NOT_RESULTS = {"elapsed_s", "robot"}


def same(a, b, path: str = "result") -> None:
    """Assert ``a`` and ``b`` are the same result: floats bit for bit, the rest ``==``."""
    assert type(a) is type(b), f"{path}: {type(a).__name__} != {type(b).__name__}"
    if isinstance(a, np.ndarray):
        assert a.dtype == b.dtype and a.shape == b.shape, path
        if a.dtype.kind in "fc":
            assert a.tobytes() == b.tobytes(), path  # bit for bit, NaNs included
        else:
            assert np.array_equal(a, b), path
    elif isinstance(a, float | np.floating):
        assert struct.pack("<d", float(a)) == struct.pack("<d", float(b)), f"{path}: {a} != {b}"
    elif isinstance(a, dict):
        assert list(a) == list(b), path
        for key in a:
            if key not in NOT_RESULTS:
                same(a[key], b[key], f"{path}[{key!r}]")
    elif isinstance(a, list | tuple):
        assert len(a) == len(b), path
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            same(x, y, f"{path}[{i}]")
    elif dataclasses.is_dataclass(a) and not isinstance(a, type):
        for field in dataclasses.fields(a):
            if field.name not in NOT_RESULTS:
                same(getattr(a, field.name), getattr(b, field.name), f"{path}.{field.name}")
    else:
        assert a == b, f"{path}: {a!r} != {b!r}"


# ------------------------------------------------------------------------------- the names

def test_the_face_is_the_story_in_order():
    assert og.__all__ == FACE
    assert len(set(og.__all__)) == len(og.__all__)
    assert all(hasattr(og, name) for name in og.__all__)
    assert set(og.__all__) <= set(dir(og))


def test_no_face_name_shadows_a_subpackage():
    assert "errors" not in og.__all__
    import orthoglide_cas.errors

    assert og.errors is orthoglide_cas.errors  # the subpackage, not a name of the face


def test_orthoglide_is_the_builtin_mechanism():
    assert isinstance(og.ORTHOGLIDE, og.Mechanism)
    assert og.ORTHOGLIDE is mechanisms.ORTHOGLIDE
    assert og.LINEAR_DELTA is mechanisms.LINEAR_DELTA and og.RPR3 is mechanisms.RPR3
    assert og.load("orthoglide") is og.ORTHOGLIDE
    assert og.make_orthoglide().F == og.ORTHOGLIDE.F


def test_face_names_are_the_objects_of_their_homes():
    from orthoglide_cas import certify, errors, path
    from orthoglide_cas.algebra import elimination
    from orthoglide_cas.maps import accuracy_map, placement
    from orthoglide_cas.report import reproduce

    assert (og.ikp, og.dkp, og.ikp_all, og.dkp_all) == (
        solvers.ikp, solvers.dkp, solvers.ikp_all, solvers.dkp_all)
    assert og.joint_motion is path.trajectory.joint_motion
    assert og.trajectory_errors is errors.trajectory_errors
    assert og.certify_trajectory is certify.certify_trajectory
    assert og.eliminate is elimination.eliminate
    assert og.compute_map is accuracy_map.compute_map and og.place is placement.place
    assert og.reproduce is reproduce


def test_import_stays_light():
    """``og.reproduce`` imports the report (and matplotlib) when first used, not on import."""
    code = ("import sys, orthoglide_cas as og; a = 'matplotlib' in sys.modules; "
            "og.reproduce; print(a, 'orthoglide_cas.report' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.split()
    assert out == ["False", "True"]
    with pytest.raises(AttributeError, match="no attribute 'ENGINES'"):
        og.ENGINES  # noqa: B018 - left the face


# ------------------------------------------------------------------------------- kinematics

X = np.array([[10.0, 0.0, -50.0], [20.0, 0.0, 40.0], [30.0, 0.0, 5.0]])


@pytest.mark.parametrize("mode", ["+++", "+-+", "---"])
def test_robot_first_ikp_is_the_closed_form_bit_for_bit(mode):
    same(og.ikp(og.ORTHOGLIDE, X, mode), kinematics.ikp(X, mode))
    same(og.ikp(og.ORTHOGLIDE, [10, 20, 30], mode), kinematics.ikp([10, 20, 30], mode))


def test_robot_first_dkp_is_the_closed_form_bit_for_bit():
    rho = kinematics.ikp(X)
    same(og.dkp(og.ORTHOGLIDE, rho), kinematics.dkp(rho))
    same(og.dkp(og.ORTHOGLIDE, rho, "+"), kinematics.dkp(rho, +1))
    same(og.dkp(og.ORTHOGLIDE, rho, "-"), kinematics.dkp(rho, -1))
    same(og.ikp_all(og.ORTHOGLIDE, X), kinematics.ikp_all(X))
    both = kinematics.dkp_all(rho)
    same(og.dkp_all(og.ORTHOGLIDE, rho), {"+": both[1], "-": both[-1]})


# ------------------------------------------------------------------------------- the stages

@pytest.fixture(scope="module")
def motions():
    traj = og.paper_trajectory("T5")
    return og.joint_motion(traj, samples=201), og.joint_motion(traj, samples=201,
                                                                 robot=og.ORTHOGLIDE)


def test_joint_motion(motions):
    default, mech = motions
    same(default, mech)
    assert mech.robot is og.ORTHOGLIDE


def test_check_limits(motions):
    default, mech = motions
    ref = og.check_limits(default)
    same(ref, og.check_limits(mech))
    same(ref, og.check_limits(default, og.ORTHOGLIDE))
    same(ref, og.check_limits(mech, og.ORTHOGLIDE))


def test_trajectory_errors(motions):
    default, mech = motions
    ref = og.trajectory_errors(default)
    same(ref, og.trajectory_errors(mech))
    same(ref, og.trajectory_errors(default, robot=og.ORTHOGLIDE))
    same(ref, og.trajectory_errors(mech, robot=og.ORTHOGLIDE))


def test_certify_trajectory():
    ref = og.certify_trajectory("T3", width=1e-2, samples=3)
    mech = og.certify_trajectory("T3", width=1e-2, samples=3, robot=og.ORTHOGLIDE)
    same(ref.as_dict(), mech.as_dict())
    assert ref.all_proved and mech.all_proved


def test_certify_points():
    X0, rho0 = [10.0, -20.0, 30.0], [310.0, 310.0, 310.0]
    same(og.certify_ikp(X0), og.certify_ikp(X0, robot=og.ORTHOGLIDE))
    same(og.certify_dkp(rho0), og.certify_dkp(rho0, robot=og.ORTHOGLIDE))


def test_compute_map_on_a_tiny_grid():
    from orthoglide_cas.maps.accuracy_map import plane_grid

    grid = plane_grid("z=0", (-10, 10), 10)
    ref = og.compute_map(grid, samples=21, progress=False)
    mech = og.compute_map(grid, samples=21, progress=False, robot=og.ORTHOGLIDE)
    same(ref.summary(), mech.summary())
    same(ref.result, mech.result)
    assert np.all(np.isfinite(ref.worst_max_mm))


def test_certify_path():
    traj = og.paper_trajectory("T3")
    same(og.certify_path(traj), og.certify_path(traj, robot=og.ORTHOGLIDE))


def test_place_on_a_tiny_box():
    kw = dict(radius=20.0, box=(-20, 20) * 3, samples=21, coarse=2, starts=1, check=False,
              certify_width=None, progress=False)
    same(og.place(**kw), og.place(**kw, robot=og.ORTHOGLIDE))
