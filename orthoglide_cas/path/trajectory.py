"""Trajectories: time laws, paths, the paper's five circles, and their joint-space motion.

A path maps a normalised time law ``s(t)`` to ``X(t)``; position, velocity and acceleration are
analytic (the chain rule on the time law, no finite differences).  Lengths in mm, time in s.

Examples
--------
>>> traj = paper_trajectory("T3")
>>> motion = joint_motion(traj, samples=5)
>>> motion.rho.shape
(3, 5)
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import sympy as sp

from orthoglide_cas import kinematics as kin
from orthoglide_cas.base.checks import sequence, show
from orthoglide_cas.base.exceptions import InputError, SingularityError, WorkspaceError
from orthoglide_cas.base.limits import MAX_DURATION, MAX_LENGTH, MIN_DURATION, check_samples
from orthoglide_cas.base.numbers import exact_rational, finite_float
from orthoglide_cas.kinematics.robots import Robot, resolve, robot_name
from orthoglide_cas.kinematics.solvers import follow_ikp
from orthoglide_cas.mechanisms._orthoglide_model import ORTHOGLIDE, ActuatorLimits, T
from orthoglide_cas.path.feasibility import (
    SINGULAR_TOLERANCE,
    branch_samples,
    decide_path,
    orthoglide_samples,
)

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
PAPER_CENTERS: dict[str, tuple[int, int, int]] = {
    "T1": (-80, -80, -140),
    "T2": (-80, -80, -80),
    "T3": (0, 0, 0),
    "T4": (80, 80, 80),
    "T5": (80, 80, 140),
}
PAPER_RADIUS = 40
PAPER_DURATION = 1

def _positive(value, name: str, maximum: float, minimum: float | None = None) -> float:
    """A positive finite float within the documented range (:mod:`orthoglide_cas.base.limits`)."""
    return finite_float(value, name, positive=True, minimum=minimum, maximum=maximum)


#: The most pose coordinates a path may have (a spatial pose with a rotation matrix has 12).
MAX_POSE_DIM = 12


def _point(value, name: str, dim: int | None = None, other: str = "") -> tuple[float, ...]:
    """Finite coordinates (mm) from a sequence: ``dim`` of them, or 1 to :data:`MAX_POSE_DIM`
    when ``dim`` is None; a string, a bool or a wrong length is refused."""
    coords = sequence(value, name)
    if dim is not None and len(coords) != dim:
        raise InputError(f"{name} must be {dim} numbers (as many as {other}), got "
                         f"{len(coords)}: {show(value)}")
    if not 1 <= len(coords) <= MAX_POSE_DIM:
        raise InputError(f"{name} must have 1 to {MAX_POSE_DIM} coordinates, got "
                         f"{len(coords)}")
    return tuple(finite_float(c, f"{name} coordinate") for c in coords)  # type: ignore


#: Named planes: the pose coordinates (x, y, z) = (0, 1, 2) that a circle moves.
_AXIS_LETTERS = "xyz"


def plane_axes(plane, dim: int) -> tuple[int, int]:
    """The two coordinates ``(i, j)`` a circle in ``plane`` moves, in a pose of ``dim``.

    ``plane`` is two of the letters x, y, z (the first three coordinates: ``"xy"``, ``"yz"``,
    ``"zx"``, or reversed) or two distinct coordinate indices ``(i, j)``.  Coordinate i gets
    ``r sin θ`` and j ``r cos θ``.

    Parameters
    ----------
    plane : str or tuple of int
        ``"xy"``, ``"yz"``, ``"zx"`` (or reversed), or two coordinate indices.
    dim : int
        The number of pose coordinates.

    Returns
    -------
    tuple of int
        The two coordinate indices ``(i, j)``.

    Examples
    --------
    >>> plane_axes("zx", 3), plane_axes((1, 3), 4)
    ((2, 0), (1, 3))
    >>> plane_axes("xz", 2)
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.exceptions.InputError: plane 'xz' needs coordinate 2, but the pose has 2
    """
    if isinstance(plane, str):
        if len(plane) != 2 or any(c not in _AXIS_LETTERS for c in plane):
            raise InputError(f"plane must be two of x, y, z (xy, yz, zx) or two coordinate "
                             f"indices, got {show(plane)}")
        axes = tuple(_AXIS_LETTERS.index(c) for c in plane)
    elif isinstance(plane, tuple | list) and len(plane) == 2 and all(
            isinstance(a, int | np.integer) and not isinstance(a, bool) for a in plane):
        axes = tuple(int(a) for a in plane)
    else:
        raise InputError(f"plane must be two of x, y, z (xy, yz, zx) or two coordinate "
                         f"indices, got {show(plane)}")
    if axes[0] == axes[1] or min(axes) < 0:
        raise InputError(f"plane must name two different coordinates, got {show(plane)}")
    if max(axes) >= dim:
        raise InputError(f"plane {show(plane)} needs coordinate {max(axes)}, but the pose has "
                         f"{dim}")
    return axes  # type: ignore[return-value]


def _label(name) -> str:
    if not isinstance(name, str):
        raise InputError(f"name must be a string, got {show(name)}")
    return name


def check_trajectory(trajectory, name: str = "trajectory"):
    """Refuse an object that is not a path: it needs ``duration``, ``position``, ``velocity``
    and ``acceleration`` (a :class:`Circle`, a :class:`Segment` or a compatible object).

    Parameters
    ----------
    trajectory : Circle, Segment or path-like object
        The value to check.
    name : str
        The argument's name in the error message.

    Returns
    -------
    object
        ``trajectory``, checked (its duration finite and positive).

    Examples
    --------
    >>> check_trajectory(paper_trajectory("T3")).name
    'T3'
    >>> check_trajectory("T3")
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.exceptions.InputError: trajectory must be a path (Circle, Segment, or an
    object with duration, position, velocity, acceleration), got 'T3'
    """
    if isinstance(trajectory, str) or not all(
            hasattr(trajectory, a) for a in ("duration", "position", "velocity", "acceleration")):
        raise InputError(f"{name} must be a path (Circle, Segment, or an object with duration, "
                         f"position, velocity, acceleration), got {show(trajectory)}")
    finite_float(trajectory.duration, f"{name}.duration", positive=True, maximum=MAX_DURATION)
    return trajectory


@dataclass(frozen=True)
class QuinticTimeLaw:
    """The fifth-order time law ``s(τ) = 10τ³ - 15τ⁴ + 6τ⁵``, ``τ = t / T``.

    Zero velocity and acceleration at both ends; ``s`` runs from 0 to 1 over ``[0, T]``.

    Examples
    --------
    >>> law = QuinticTimeLaw(2.0)
    >>> float(law.s(1.0)), float(law.ds(1.0)), float(law.dds(0.0))
    (0.5, 0.9375, 0.0)
    """

    duration: float = 1.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "duration", _positive(self.duration, "duration", MAX_DURATION,
                                                       MIN_DURATION))

    def s(self, t):
        tau = np.asarray(t, dtype=float) / self.duration
        return tau**3 * (10 - 15 * tau + 6 * tau**2)

    def ds(self, t):
        tau = np.asarray(t, dtype=float) / self.duration
        return 30 * tau**2 * (1 - tau) ** 2 / self.duration

    def dds(self, t):
        tau = np.asarray(t, dtype=float) / self.duration
        return 60 * tau * (1 - tau) * (1 - 2 * tau) / self.duration**2

    def symbolic(self) -> sp.Expr:
        """``s`` as a sympy expression in :data:`orthoglide_cas.mechanisms._orthoglide_model.T`
        (exact duration).

        Examples
        --------
        >>> sp.expand(QuinticTimeLaw(1).symbolic())
        6*t**5 - 15*t**4 + 10*t**3
        """
        tau = T / exact_rational(self.duration, "duration")
        return tau**3 * (10 - 15 * tau + 6 * tau**2)


@dataclass(frozen=True)
class Circle:
    """A full circle run once with a time law (the paper's Eq. 8).

    In the ``xy`` plane: ``x = cx + r sin(2π s(t))``, ``y = cy + r cos(2π s(t))``, ``z = cz``.
    The planes ``yz`` and ``zx`` permute the axes cyclically.

    For a pose of any dimension (a mechanism's pose coordinates), the two coordinates named
    by ``plane`` move and the others keep the centre's values.

    Parameters
    ----------
    center : numbers, mm
        Finite, one per pose coordinate (three for the Orthoglide; at least two); anywhere
        (far away, the circle is simply outside the workspace).
    radius : float, mm (default 40)
        Positive, at most :data:`~orthoglide_cas.base.limits.MAX_LENGTH` (1e6 mm).
    plane : {"xy", "yz", "zx"} or (i, j)
        The moving coordinates (:func:`plane_axes`).
    duration : float, s (default 1)
        In [1e-6, 1e6] s (:mod:`orthoglide_cas.base.limits`).
    name : str, optional label

    Examples
    --------
    >>> c = Circle((0, 0, 0), radius=40)
    >>> c.position([0.0, 1.0]).round(12).tolist()
    [[0.0, -0.0], [40.0, 40.0], [0.0, 0.0]]
    >>> Circle((1, 2, 0.5, 7), radius=1, plane=(0, 1)).position([0.5]).round(12).ravel().tolist()
    [1.0, 1.0, 0.5, 7.0]
    """

    center: tuple[float, ...]
    radius: float = PAPER_RADIUS
    plane: str = "xy"
    duration: float = PAPER_DURATION
    name: str = ""
    law: QuinticTimeLaw = field(init=False)

    def __post_init__(self) -> None:
        center = _point(self.center, "centre")
        if len(center) < 2:
            raise InputError(f"a circle needs at least two coordinates, got centre {center}")
        axes = plane_axes(self.plane, len(center))
        if isinstance(self.plane, list):
            object.__setattr__(self, "plane", tuple(axes))
        _label(self.name)
        object.__setattr__(self, "center", center)
        object.__setattr__(self, "radius", _positive(self.radius, "radius", MAX_LENGTH))
        object.__setattr__(self, "law", QuinticTimeLaw(self.duration))
        object.__setattr__(self, "duration", self.law.duration)

    @property
    def label(self) -> str:
        c = ", ".join(f"{v:g}" for v in self.center)
        plane = self.plane if isinstance(self.plane, str) else ",".join(map(str, self.plane))
        return self.name or f"circle r={self.radius:g} at [{c}] ({plane})"

    @property
    def axes(self) -> tuple[int, int]:
        """The two moving coordinates ``(i, j)``: i gets ``r sin θ``, j ``r cos θ``."""
        return plane_axes(self.plane, len(self.center))

    @property
    def fixed_axes(self) -> tuple[int, ...]:
        """The coordinates that keep the centre's values, in order."""
        return tuple(k for k in range(len(self.center)) if k not in self.axes)

    def _embed(self, u, v, rest) -> np.ndarray:
        i, j = self.axes
        out = [rest(k) for k in range(len(self.center))]
        out[i], out[j] = u, v
        return np.stack(np.broadcast_arrays(*out))

    def position(self, t) -> np.ndarray:
        th = 2 * np.pi * self.law.s(t)
        i, j = self.axes
        c, r = self.center, self.radius
        return self._embed(c[i] + r * np.sin(th), c[j] + r * np.cos(th),
                           lambda k: c[k] + 0 * th)

    def velocity(self, t) -> np.ndarray:
        th = 2 * np.pi * self.law.s(t)
        thd = 2 * np.pi * self.law.ds(t)
        r = self.radius
        return self._embed(r * np.cos(th) * thd, -r * np.sin(th) * thd, lambda k: 0 * th)

    def acceleration(self, t) -> np.ndarray:
        th = 2 * np.pi * self.law.s(t)
        thd = 2 * np.pi * self.law.ds(t)
        thdd = 2 * np.pi * self.law.dds(t)
        r = self.radius
        return self._embed(
            r * (np.cos(th) * thdd - np.sin(th) * thd**2),
            -r * (np.sin(th) * thdd + np.cos(th) * thd**2),
            lambda k: 0 * th,
        )

    def symbolic(self) -> tuple[sp.Expr, ...]:
        """X(t) as exact sympy expressions (rational centre and radius).

        Examples
        --------
        >>> x, y, z = paper_trajectory("T1").symbolic()
        >>> sp.simplify(sp.diff(x, T) - 2400 * T**2 * sp.pi * (T**2 - 2*T + 1)
        ...             * sp.cos(2 * T**3 * (6 * T**2 - 15 * T + 10) * sp.pi))
        0
        """
        th = 2 * sp.pi * self.law.symbolic()
        i, j = self.axes
        out = [exact_rational(v, "centre coordinate") for v in self.center]
        r = exact_rational(self.radius, "radius")
        out[i], out[j] = out[i] + r * sp.sin(th), out[j] + r * sp.cos(th)
        return tuple(out)


@dataclass(frozen=True)
class Segment:
    """A straight line from ``start`` to ``end`` with the quintic time law.

    Examples
    --------
    >>> seg = Segment((0, 0, 0), (30, 0, 0), duration=1.0)
    >>> seg.position([0.5]).ravel().tolist()
    [15.0, 0.0, 0.0]
    """

    start: tuple[float, ...]
    end: tuple[float, ...]
    duration: float = 1.0
    name: str = ""
    law: QuinticTimeLaw = field(init=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "start", _point(self.start, "start"))
        object.__setattr__(self, "end", _point(self.end, "end", len(self.start), "start"))
        _label(self.name)
        length = math.hypot(*(e - s for s, e in zip(self.start, self.end, strict=True)))
        if not length <= MAX_LENGTH:
            raise InputError(f"segment length |end - start| must be at most {MAX_LENGTH:g} mm, "
                             f"got {length:g} mm")
        object.__setattr__(self, "law", QuinticTimeLaw(self.duration))
        object.__setattr__(self, "duration", self.law.duration)

    @property
    def label(self) -> str:
        return self.name or f"segment {list(self.start)} -> {list(self.end)}"

    def _delta(self) -> np.ndarray:
        return np.subtract(self.end, self.start)[:, None]

    def position(self, t) -> np.ndarray:
        s = np.atleast_1d(self.law.s(t))
        return np.asarray(self.start)[:, None] + self._delta() * s

    def velocity(self, t) -> np.ndarray:
        return self._delta() * np.atleast_1d(self.law.ds(t))

    def acceleration(self, t) -> np.ndarray:
        return self._delta() * np.atleast_1d(self.law.dds(t))


def paper_trajectory(name: str) -> Circle:
    """One of the paper's circles T1…T5 (radius 40 mm, 1 s, xy plane).

    Parameters
    ----------
    name : str
        ``"T1"`` … ``"T5"``.

    Returns
    -------
    Circle
        The circle of Table 2, its centre as printed in the paper, mm.

    Examples
    --------
    >>> paper_trajectory("T5").center
    (80.0, 80.0, 140.0)
    >>> paper_trajectory("T6")
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.exceptions.InputError: unknown trajectory 'T6'; choose one of T1, T2, T3,
    T4, T5
    """
    key = name.upper() if isinstance(name, str) else None
    if key not in PAPER_CENTERS:
        raise InputError(f"unknown trajectory {show(name)}; choose one of "
                         f"{', '.join(PAPER_CENTERS)}")
    return Circle(PAPER_CENTERS[key], PAPER_RADIUS, "xy", PAPER_DURATION, name=key)


def paper_trajectories() -> dict[str, Circle]:
    """All five, by name.

    Returns
    -------
    dict of str to Circle
        ``"T1"`` … ``"T5"`` to their circles (:func:`paper_trajectory`), in that order.

    Examples
    --------
    >>> list(paper_trajectories())
    ['T1', 'T2', 'T3', 'T4', 'T5']
    """
    return {name: paper_trajectory(name) for name in PAPER_CENTERS}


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
        trajectory_errors` then uses the mechanism's dX/dρ too).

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
    og, mech = resolve(robot)
    if route not in ("auto", "generic"):
        raise InputError(f"route must be 'auto' or 'generic', got {show(route)}")
    if route == "generic":
        og, robot = None, mech
    if og is not None:
        mode = kin.parse_mode(kin.DEFAULT_MODE if mode is None else mode)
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
    if og is not None:
        rho, verdict = orthoglide_samples(X[:, None], mode, og)
        mode_text = kin.mode_string(mode)
    else:
        branch = follow_ikp(mech, X, mode)
        mode, mode_text, rho = branch.label, branch.label, branch.rho[:, None]
        verdict = branch_samples(mech, X[:, None], rho, [branch.lost])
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
    if og is not None:
        rhod = kin.joint_velocities(X, rho, Xd)
        rhodd = kin.joint_accelerations(X, rho, Xd, rhod, Xdd)
    else:
        rhod = mech.joint_velocities(X, rho, Xd)
        rhodd = mech.joint_accelerations(X, rho, Xd, rhod, Xdd)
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


@dataclass(frozen=True)
class LimitCheck:
    """Peak joint speed and acceleration per joint against the actuator limits."""

    peak_velocity: tuple[float, ...]
    peak_acceleration: tuple[float, ...]
    max_velocity: float
    max_acceleration: float

    @property
    def ok(self) -> bool:
        return all(v <= self.max_velocity for v in self.peak_velocity) and all(
            a <= self.max_acceleration for a in self.peak_acceleration
        )

    def as_dict(self) -> dict:
        return {
            "peak_velocity_mm_s": list(self.peak_velocity),
            "peak_acceleration_mm_s2": list(self.peak_acceleration),
            "max_velocity_mm_s": self.max_velocity,
            "max_acceleration_mm_s2": self.max_acceleration,
            "velocity_ok": [v <= self.max_velocity for v in self.peak_velocity],
            "acceleration_ok": [a <= self.max_acceleration for a in self.peak_acceleration],
            "ok": self.ok,
        }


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
    robot = motion.robot if robot is None else robot
    og, mech = resolve(robot)
    if limits is None and og is None:
        from orthoglide_cas.mechanism.actuators import check_mechanism_limits

        return check_mechanism_limits(motion, mech)
    if limits is None:
        limits = og.limits
    elif not isinstance(limits, ActuatorLimits):
        raise InputError(f"limits must be an ActuatorLimits, got {limits!r:.60}")
    return LimitCheck(
        tuple(float(v) for v in np.abs(motion.rhod).max(axis=1)),
        tuple(float(a) for a in np.abs(motion.rhodd).max(axis=1)),
        limits.max_velocity,
        limits.max_acceleration,
    )
