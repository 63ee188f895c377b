"""Trajectories: time laws, paths, the paper's five circles, and their joint-space motion.

A path maps a normalised time law ``s(t)`` to ``X(t)``; position, velocity and acceleration are
analytic (the chain rule on the time law, no finite differences).  Lengths in mm, time in s.

The path geometry lives in the private modules ``_time_law`` (:class:`QuinticTimeLaw`) and
``_curves`` (:class:`Circle`, :class:`Segment`, the paper's circles), which the feasibility
decision (:mod:`orthoglide_cas.path.feasibility`) imports without this module; this module
maps a path to joint space and re-exports them.  Which route a stage takes for its robot (the
Orthoglide's closed forms or the mechanism's) is chosen once, by the private ``_routes``.

Examples
--------
>>> traj = paper_trajectory("T3")
>>> motion = joint_motion(traj, samples=5)
>>> motion.rho.shape
(3, 5)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from orthoglide_cas.base.checks import show
from orthoglide_cas.base.exceptions import InputError, SingularityError, WorkspaceError
from orthoglide_cas.base.limits import check_samples
from orthoglide_cas.kinematics.rates import rate_maps
from orthoglide_cas.mechanisms import ORTHOGLIDE
from orthoglide_cas.mechanisms.orthoglide import ActuatorLimits, Robot, robot_name
from orthoglide_cas.path import _curves
from orthoglide_cas.path._curves import (
    MAX_POSE_DIM,  # noqa: F401 - importable from here too
    PAPER_DURATION,
    PAPER_RADIUS,
    Circle,
    Segment,
    check_trajectory,
    paper_trajectories,
    paper_trajectory,
    plane_axes,
)
from orthoglide_cas.path._routes import LimitCheck, ops, peak_check
from orthoglide_cas.path._time_law import QuinticTimeLaw
from orthoglide_cas.path.feasibility import SINGULAR_TOLERANCE, decide_path

__all__ = [
    "QuinticTimeLaw",
    "Circle",
    "Segment",
    "PAPER_CENTERS",
    "PAPER_RADIUS",
    "PAPER_DURATION",
    "paper_trajectory",
    "paper_trajectories",
    "plane_axes",
    "JointMotion",
    "joint_motion",
    "check_trajectory",
    "check_motion",
    "LimitCheck",
    "check_limits",
    "SINGULAR_TOLERANCE",
]

#: Centres of the paper's circles (Eq. 7; T4 as in Tables 1 and 2), mm.
PAPER_CENTERS = _curves.PAPER_CENTERS


@dataclass
class JointMotion:
    """A trajectory sampled in both spaces: t, X, Ẋ, Ẍ and ρ, ρ̇, ρ̈ (coordinate first)."""

    t: np.ndarray
    X: np.ndarray
    Xd: np.ndarray
    Xdd: np.ndarray
    rho: np.ndarray
    rhod: np.ndarray
    rhodd: np.ndarray
    #: The working mode: a sign tuple for the Orthoglide, the IKP label for a mechanism.
    mode: tuple | str
    label: str = ""
    #: How workspace membership and regularity were decided for all t: ``"certified"`` or
    #: ``"exact"`` (circles and segments, :mod:`orthoglide_cas.path.feasibility`), or
    #: ``"sampled"`` (other path objects, or no decision for this mechanism: at the samples).
    feasibility: str = "sampled"
    #: The robot the motion was computed for (an Orthoglide or a Mechanism).
    robot: object = ORTHOGLIDE
    #: ``generic`` when the mechanism's route was forced (:func:`joint_motion`).
    route: str = "auto"


def check_motion(motion, name: str = "motion") -> JointMotion:
    """Refuse anything that is not a :class:`JointMotion` (from :func:`joint_motion`).

    Parameters
    ----------
    motion : JointMotion
        The value to check.
    name : str
        The argument's name in the error message.

    Returns
    -------
    JointMotion
        ``motion``, checked.

    Examples
    --------
    >>> check_motion(None)
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.exceptions.InputError: motion must be a JointMotion (from joint_motion), got
    None
    """
    if not isinstance(motion, JointMotion):
        raise InputError(f"{name} must be a JointMotion (from joint_motion), got {show(motion)}")
    return motion


def joint_motion(
    trajectory,
    samples: int = 2001,
    mode=None,
    robot: Robot = ORTHOGLIDE,
    *,
    route: str = "auto",
) -> JointMotion:
    """Sample a trajectory uniformly in t and map it to joint space (IKP + exact rates).

    Parameters
    ----------
    trajectory : Circle, Segment or any object with ``duration``, ``position``, ``velocity``,
        ``acceleration``
        A path in the robot's pose space (one coordinate per pose variable).
    samples : int
        Number of uniform samples on ``[0, T]``, both ends included (at least 2, at most
        :data:`~orthoglide_cas.base.limits.MAX_SAMPLES`).
    mode : working mode, optional
        For the Orthoglide a sign string or tuple (default ``+++``); for any mechanism its
        IKP label (signs of ∂F_i/∂ρ_i at the start; default the home's).
    robot : Orthoglide or Mechanism
        The Orthoglide (or a mechanism with its equations) runs the closed forms; any other
        mechanism follows its IKP branch from the start by Newton continuation
        (:func:`orthoglide_cas.kinematics.solvers.follow_ikp`) and takes its rates from the
        mechanism's exact derivatives.
    route : {"auto", "generic"}
        ``generic`` takes the mechanism's route even for the Orthoglide (to cross-check the
        closed forms; the motion remembers it, and :func:`orthoglide_cas.errors.
        trajectory_errors` then uses the mechanism's dX/dρ too).  The decision for all t
        (:func:`~orthoglide_cas.path.feasibility.decide_path`) is the robot's own either way.

    Returns
    -------
    JointMotion
        The samples ``t``, the poses ``X`` and their rates, the joints ``rho`` and their
        exact rates ``rhod``, ``rhodd``, with the mode and how feasibility was decided.

    Raises
    ------
    WorkspaceError
        If the path leaves the workspace of the working mode, or a joint or pose range
        (names t and the point).
    SingularityError
        If the path meets or crosses a parallel singularity (det(A) changes sign or vanishes)
        or a serial one (det(B) = 0), naming t.

    Notes
    -----
    The samples are checked first by the feasibility chain of
    :mod:`orthoglide_cas.path.feasibility` (their messages name the sample).  A circle or a
    segment the samples accept is then *decided* for all t
    (:func:`~orthoglide_cas.path.feasibility.decide_path`): a singularity crossed between two
    samples is refused, and ``JointMotion.feasibility`` is ``"exact"`` or ``"certified"``.
    Other path objects are checked on the samples only (``feasibility == "sampled"``).  A
    sample whose relative det(A) (for the Orthoglide the sine-like volume of the legs) is
    below :data:`SINGULAR_TOLERANCE` = 1e-9 is refused as numerically singular even when the
    exact decision finds the path regular: the errors there would be 1e9 times the joint
    errors.

    Examples
    --------
    >>> joint_motion(Circle((100, 100, 160), radius=14.3215239828551), samples=2001)
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.exceptions.SingularityError: circle r=14.3215 at [100, 100, 160] (xy)
    meets a parallel singularity (det(A) = 0) near t = 0.269... s (exact: a real zero of
    xi(X(t)) where this working mode's det(A) encloses 0), between the samples (mode +++)
    >>> m = joint_motion(paper_trajectory("T1"), samples=3)
    >>> m.feasibility in ("certified", "exact")
    True
    >>> m.t.tolist()
    [0.0, 0.5, 1.0]
    >>> joint_motion(Circle((280, 0, 100)), samples=11)
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.exceptions.WorkspaceError: circle r=40 at [280, 0, 100] (xy) leaves the
    workspace of mode +++ at t = 0.2 s, X = [294.2377  37.3803 100.    ]: no real inverse
    kinematics (x^2 + z^2 > l^2)
    >>> joint_motion(Circle((100, 100, 100), radius=100), samples=1001)
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.exceptions.SingularityError: circle r=100 at [100, 100, 100] (xy) meets a
    parallel singularity (det(A) = 0) between t = 0.376 s and 0.377 s,
    X = [198.5796  83.2051 100.    ]

    Any mechanism, here the linear Delta:

    >>> from orthoglide_cas.mechanisms import LINEAR_DELTA
    >>> m = joint_motion(Circle((0, 0, 0), radius=20), samples=5, robot=LINEAR_DELTA)
    >>> m.mode, m.rho.shape
    ('+++', (3, 5))
    """
    samples = check_samples(samples)  # the size limit first, before any allocation
    check_trajectory(trajectory)
    o, og, mech = ops(robot, route)
    if route == "generic":
        robot = mech  # the motion remembers the mechanism whose route it took
    mode = o.mode(mode)
    if not isinstance(samples, int | np.integer) or samples < 2:
        raise InputError(f"samples must be an integer >= 2, got {show(samples)}")
    label = getattr(trajectory, "label", "trajectory")
    t = np.linspace(0.0, float(trajectory.duration), int(samples))
    X = np.asarray(trajectory.position(t), dtype=float)
    if X.ndim != 2 or X.shape[0] != len(mech.pose):
        names = ", ".join(s.name for s in mech.pose)
        raise InputError(f"{label} has {X.shape[0]} coordinates, but {robot_name(robot)}'s pose "
                         f"has {len(mech.pose)} ({names})")
    Xd, Xdd = trajectory.velocity(t), trajectory.acceleration(t)
    mode, mode_text, rho, verdict = o.follow(og or mech, X, mode)
    if not verdict.ok[0]:
        # the exact / certified decision decides, the samples only observe (issue 20): a
        # failure of another kind than the samples' is raised as its own; when it proves the
        # path feasible, the sampled failure is raised saying so
        decided = decide_path(trajectory, mode, robot)
        if decided is not None and not decided.ok and _KIND[decided.status] != _KIND[
                verdict.status[0]]:
            raise _FEASIBILITY_ERRORS[decided.status](
                f"{label} {decided.detail} (mode {mode_text})")
        _refuse(verdict, t, X, rho[:, 0], label, mode_text,
                "sampled" if decided is None or not decided.ok else decided.method)
    rho = rho[:, 0]
    feasibility = _decide_exactly(trajectory, mode, robot, label, mode_text)
    maps = rate_maps(robot, route)
    rhod = maps.joint_velocities(X, rho, Xd)
    rhodd = maps.joint_accelerations(X, rho, Xd, rhod, Xdd)
    return JointMotion(t, X, Xd, Xdd, rho, rhod, rhodd, mode, label, feasibility, robot,
                       route)


def _refuse(verdict, t, X, rho, label: str, mode: str, decided: str = "sampled"):
    """The sampled chain's first failure as the exception joint_motion raises (``decided``:
    the method of an exact decision that found the path feasible, then named as such)."""
    k, status, detail = int(verdict.index[0]), verdict.status[0], verdict.detail[0]
    at = f"at t = {t[k]:.6g} s"
    point = f"X = {np.array2string(X[:, k], precision=4)}"
    if decided != "sampled":
        point += (f" (a sampled observation: the {decided} decision proves the path inside the "
                  "workspace with det(A) != 0 and det(B) != 0 for all t, but the samples fail "
                  f"here: numerically singular (relative determinant below "
                  f"{SINGULAR_TOLERANCE:g}) or the continuation lost the branch; try more "
                  "samples)")
    if status == "workspace":
        raise WorkspaceError(f"{label} leaves the workspace of mode {mode} {at}, {point}: "
                             f"no real inverse kinematics ({detail})")
    if status == "joint_range":
        raise WorkspaceError(f"{label} leaves the {detail} mm {at}, "
                             f"rho = {np.array2string(rho[:, k], precision=4)}")
    if status == "singular":
        where = f"between t = {t[k]:.6g} s and {t[k + 1]:.6g} s" if verdict.between[0] else at
        raise SingularityError(f"{label} meets a parallel singularity (det(A) = 0) {where}, "
                               f"{point}")
    raise SingularityError(f"{label} meets a serial singularity (det(B) = 0) {at}, {point}")


_FEASIBILITY_ERRORS = {"workspace": WorkspaceError, "joint_range": WorkspaceError,
                       "serial": SingularityError, "singular": SingularityError}
#: Sampled and exact failures of the same kind (leaving the workspace ends at det(B) = 0).
_KIND = {"workspace": "boundary", "serial": "boundary", "joint_range": "joint_range",
         "singular": "singular"}


def _decide_exactly(trajectory, mode, robot, label: str, mode_text: str) -> str:
    """The decision of :mod:`orthoglide_cas.path.feasibility` for circles and segments (raises on
    a failing path): its method, ``"certified"`` or ``"exact"``; ``"sampled"`` for other
    path objects."""
    verdict = decide_path(trajectory, mode, robot)
    if verdict is None:
        return "sampled"
    if not verdict.ok:
        raise _FEASIBILITY_ERRORS[verdict.status](
            f"{label} {verdict.detail}, between the samples (mode {mode_text})")
    return verdict.method


def check_limits(motion: JointMotion, robot: Robot | None = None,
                 limits: ActuatorLimits | None = None) -> LimitCheck:
    """Compare the sampled peak |ρ̇_i| and |ρ̈_i| with the actuator limits.

    Parameters
    ----------
    motion : JointMotion
    robot : Orthoglide or Mechanism, optional
        Default the motion's.  An Orthoglide brings its own limits.
    limits : ActuatorLimits, optional
        Default the Orthoglide's.  For another mechanism without ``limits``: the actuator
        limits it declares (:attr:`Mechanism.actuator_limits`), in its units, and none when
        it declares none (a :class:`~orthoglide_cas.mechanism.actuators.MechanismLimitCheck` whose
        ``ok`` is None: "no actuator limits declared").

    Returns
    -------
    LimitCheck
        The peaks, the limits and ``ok`` (True, False, or None when no limits are declared).

    Examples
    --------
    >>> check_limits(joint_motion(paper_trajectory("T3"))).ok
    True
    """
    check_motion(motion)
    o, og, mech = ops(motion.robot if robot is None else robot)
    if limits is None:
        return o.limits(motion, og or mech)  # the robot's own
    if not isinstance(limits, ActuatorLimits):
        raise InputError(f"limits must be an ActuatorLimits, got {limits!r:.60}")
    return peak_check(motion, limits)
