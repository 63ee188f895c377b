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

from . import kinematics as kin
from .exceptions import InputError, SingularityError, WorkspaceError
from .limits import MAX_DURATION, MAX_LENGTH, MIN_DURATION, check_samples
from .model import ORTHOGLIDE, Orthoglide, T, check_robot
from .numbers import exact_rational, finite_float

__all__ = [
    "QuinticTimeLaw",
    "Circle",
    "Segment",
    "PAPER_CENTERS",
    "PAPER_RADIUS",
    "PAPER_DURATION",
    "paper_trajectory",
    "paper_trajectories",
    "JointMotion",
    "joint_motion",
    "check_trajectory",
    "check_motion",
    "LimitCheck",
    "check_limits",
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

_PLANES = {"xy": (0, 1, 2), "yz": (1, 2, 0), "zx": (2, 0, 1)}


def _positive(value, name: str, maximum: float, minimum: float | None = None) -> float:
    """A positive finite float within the documented range (:mod:`orthoglide_cas.limits`)."""
    return finite_float(value, name, positive=True, minimum=minimum, maximum=maximum)


def _point(value, name: str) -> tuple[float, float, float]:
    """Three finite coordinates (mm) from a sequence; a string, a bool or a wrong length is
    refused."""
    if isinstance(value, str | bytes) or not hasattr(value, "__iter__"):
        raise InputError(f"{name} must be three numbers, got {value!r}")
    coords = tuple(value)
    if len(coords) != 3:
        raise InputError(f"{name} must be three numbers, got {len(coords)}: {value!r}")
    return tuple(finite_float(c, f"{name} coordinate") for c in coords)  # type: ignore


def _label(name) -> str:
    if not isinstance(name, str):
        raise InputError(f"name must be a string, got {name!r}")
    return name


def check_trajectory(trajectory, name: str = "trajectory"):
    """Refuse an object that is not a path: it needs ``duration``, ``position``, ``velocity``
    and ``acceleration`` (a :class:`Circle`, a :class:`Segment` or a compatible object).

    Examples
    --------
    >>> check_trajectory(paper_trajectory("T3")).name
    'T3'
    >>> check_trajectory("T3")
    Traceback (most recent call last):
    ...
    orthoglide_cas.exceptions.InputError: trajectory must be a path (Circle, Segment, or an
    object with duration, position, velocity, acceleration), got 'T3'
    """
    if isinstance(trajectory, str) or not all(
            hasattr(trajectory, a) for a in ("duration", "position", "velocity", "acceleration")):
        raise InputError(f"{name} must be a path (Circle, Segment, or an object with duration, "
                         f"position, velocity, acceleration), got {trajectory!r:.80}")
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
        """``s`` as a sympy expression in :data:`orthoglide_cas.model.T` (exact duration).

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

    Parameters
    ----------
    center : three numbers, mm
        Finite; anywhere (far away, the circle is simply outside the workspace).
    radius : float, mm (default 40)
        Positive, at most :data:`~orthoglide_cas.limits.MAX_LENGTH` (1e6 mm).
    plane : {"xy", "yz", "zx"}
    duration : float, s (default 1)
        In [1e-6, 1e6] s (:mod:`orthoglide_cas.limits`).
    name : str, optional label

    Examples
    --------
    >>> c = Circle((0, 0, 0), radius=40)
    >>> c.position([0.0, 1.0]).round(12).tolist()
    [[0.0, -0.0], [40.0, 40.0], [0.0, 0.0]]
    """

    center: tuple[float, float, float]
    radius: float = PAPER_RADIUS
    plane: str = "xy"
    duration: float = PAPER_DURATION
    name: str = ""
    law: QuinticTimeLaw = field(init=False)

    def __post_init__(self) -> None:
        center = _point(self.center, "centre")
        if not isinstance(self.plane, str) or self.plane not in _PLANES:
            raise InputError(f"plane must be one of xy, yz, zx, got {self.plane!r}")
        _label(self.name)
        object.__setattr__(self, "center", center)
        object.__setattr__(self, "radius", _positive(self.radius, "radius", MAX_LENGTH))
        object.__setattr__(self, "law", QuinticTimeLaw(self.duration))
        object.__setattr__(self, "duration", self.law.duration)

    @property
    def label(self) -> str:
        c = ", ".join(f"{v:g}" for v in self.center)
        return self.name or f"circle r={self.radius:g} at [{c}] ({self.plane})"

    def _embed(self, u, v, w) -> np.ndarray:
        i, j, k = _PLANES[self.plane]
        out = [None, None, None]
        out[i], out[j], out[k] = u, v, w
        return np.stack(np.broadcast_arrays(*out))

    def position(self, t) -> np.ndarray:
        th = 2 * np.pi * self.law.s(t)
        i, j, k = _PLANES[self.plane]
        c, r = self.center, self.radius
        return self._embed(c[i] + r * np.sin(th), c[j] + r * np.cos(th), c[k] + 0 * th)

    def velocity(self, t) -> np.ndarray:
        th = 2 * np.pi * self.law.s(t)
        thd = 2 * np.pi * self.law.ds(t)
        r = self.radius
        return self._embed(r * np.cos(th) * thd, -r * np.sin(th) * thd, 0 * th)

    def acceleration(self, t) -> np.ndarray:
        th = 2 * np.pi * self.law.s(t)
        thd = 2 * np.pi * self.law.ds(t)
        thdd = 2 * np.pi * self.law.dds(t)
        r = self.radius
        return self._embed(
            r * (np.cos(th) * thdd - np.sin(th) * thd**2),
            -r * (np.sin(th) * thdd + np.cos(th) * thd**2),
            0 * th,
        )

    def symbolic(self) -> tuple[sp.Expr, sp.Expr, sp.Expr]:
        """X(t) as exact sympy expressions (rational centre and radius).

        Examples
        --------
        >>> x, y, z = paper_trajectory("T1").symbolic()
        >>> sp.simplify(sp.diff(x, T) - 2400 * T**2 * sp.pi * (T**2 - 2*T + 1)
        ...             * sp.cos(2 * T**3 * (6 * T**2 - 15 * T + 10) * sp.pi))
        0
        """
        th = 2 * sp.pi * self.law.symbolic()
        i, j, k = _PLANES[self.plane]
        c = [exact_rational(v, "centre coordinate") for v in self.center]
        r = exact_rational(self.radius, "radius")
        out = [None, None, None]
        out[i], out[j], out[k] = c[i] + r * sp.sin(th), c[j] + r * sp.cos(th), c[k]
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

    start: tuple[float, float, float]
    end: tuple[float, float, float]
    duration: float = 1.0
    name: str = ""
    law: QuinticTimeLaw = field(init=False)

    def __post_init__(self) -> None:
        for attr in ("start", "end"):
            object.__setattr__(self, attr, _point(getattr(self, attr), attr))
        _label(self.name)
        length = math.hypot(*(e - s for s, e in zip(self.start, self.end, strict=True)))
        if not length <= MAX_LENGTH:
            raise InputError(f"segment length must be at most {MAX_LENGTH:g} mm, got "
                             f"{length:g} mm")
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

    Examples
    --------
    >>> paper_trajectory("T5").center
    (80.0, 80.0, 140.0)
    >>> paper_trajectory("T6")
    Traceback (most recent call last):
    ...
    orthoglide_cas.exceptions.InputError: unknown trajectory 'T6'; choose one of T1, T2, T3, T4, T5
    """
    key = name.upper() if isinstance(name, str) else None
    if key not in PAPER_CENTERS:
        raise InputError(f"unknown trajectory {name!r}; choose one of {', '.join(PAPER_CENTERS)}")
    return Circle(PAPER_CENTERS[key], PAPER_RADIUS, "xy", PAPER_DURATION, name=key)


def paper_trajectories() -> dict[str, Circle]:
    """All five, by name.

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
    mode: tuple[int, int, int]
    label: str = ""
    #: How workspace membership and regularity were decided for all t: ``"certified"`` or
    #: ``"exact"`` (circles and segments, :mod:`orthoglide_cas.feasibility`), or
    #: ``"sampled"`` (other path objects: at the samples only).
    feasibility: str = "sampled"


def check_motion(motion, name: str = "motion") -> JointMotion:
    """Refuse anything that is not a :class:`JointMotion` (from :func:`joint_motion`).

    Examples
    --------
    >>> check_motion(None)
    Traceback (most recent call last):
    ...
    orthoglide_cas.exceptions.InputError: motion must be a JointMotion (from joint_motion), got
    None
    """
    if not isinstance(motion, JointMotion):
        raise InputError(f"{name} must be a JointMotion (from joint_motion), got {motion!r:.60}")
    return motion


#: Relative det(A) below which a sample is treated as singular:
#: ``|det V| / (|v1| |v2| |v3|)`` is the sine-like volume of the three legs.
SINGULAR_TOLERANCE = 1e-9


def joint_motion(
    trajectory,
    samples: int = 2001,
    mode=kin.DEFAULT_MODE,
    robot: Orthoglide = ORTHOGLIDE,
) -> JointMotion:
    """Sample a trajectory uniformly in t and map it to joint space (IKP + exact rates).

    Parameters
    ----------
    trajectory : Circle, Segment or any object with ``duration``, ``position``, ``velocity``,
        ``acceleration``
    samples : int
        Number of uniform samples on ``[0, T]``, both ends included (at least 2, at most
        :data:`~orthoglide_cas.limits.MAX_SAMPLES`).
    mode : working mode
    robot : Orthoglide

    Raises
    ------
    WorkspaceError
        If the path leaves the workspace of the working mode (names t and the point).
    SingularityError
        If the path meets or crosses a parallel singularity (det(A) changes sign or vanishes)
        or a serial one (det(B) = 0), naming t.

    Notes
    -----
    The samples are checked first (their messages name the sample).  A circle or a segment
    the samples accept is then *decided* exactly for all t (:func:`~orthoglide_cas.
    feasibility.decide_path`): a singularity crossed between two samples is refused, and
    ``JointMotion.feasibility`` is ``"exact"``.  Other path objects are checked on the
    samples only (``feasibility == "sampled"``).  A sample whose relative det(A) (the
    sine-like volume of the legs) is below :data:`SINGULAR_TOLERANCE` = 1e-9 is refused as
    numerically singular even when the exact decision finds the path regular: the errors
    there would be 1e9 times the joint errors.

    Examples
    --------
    >>> joint_motion(Circle((100, 100, 160), radius=14.3215239828551), samples=2001)
    Traceback (most recent call last):
    ...
    orthoglide_cas.exceptions.SingularityError: circle r=14.3215 at [100, 100, 160] (xy)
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
    orthoglide_cas.exceptions.WorkspaceError: circle r=40 at [280, 0, 100] (xy) leaves the
    workspace of mode +++ at t = 0.2 s, X = [294.2377  37.3803 100.    ]: no real inverse
    kinematics (x^2 + z^2 > l^2)
    >>> joint_motion(Circle((100, 100, 100), radius=100), samples=1001)
    Traceback (most recent call last):
    ...
    orthoglide_cas.exceptions.SingularityError: circle r=100 at [100, 100, 100] (xy) meets a
    parallel singularity (det(A) = 0) between t = 0.376 s and 0.377 s,
    X = [198.5796  83.2051 100.    ]
    """
    samples = check_samples(samples)  # the size limit first, before any allocation
    check_trajectory(trajectory)
    check_robot(robot)
    mode = kin.parse_mode(mode)
    if not isinstance(samples, int | np.integer) or samples < 2:
        raise InputError(f"samples must be an integer >= 2, got {samples!r}")
    label = getattr(trajectory, "label", "trajectory")
    t = np.linspace(0.0, float(trajectory.duration), int(samples))
    X = trajectory.position(t)
    Xd, Xdd = trajectory.velocity(t), trajectory.acceleration(t)
    l = robot.l_float
    rad = kin.radicands(X, l)
    bad = (rad < 0).any(axis=0)
    if bad.any():
        idx = int(np.flatnonzero(bad)[0])
        row = int(np.flatnonzero(rad[:, idx] < 0)[0])
        pair = ["y^2 + z^2", "x^2 + z^2", "x^2 + y^2"][row]
        raise WorkspaceError(
            f"{label} leaves the workspace of mode {kin.mode_string(mode)} at t = {t[idx]:.6g} s, "
            f"X = {np.array2string(X[:, idx], precision=4)}: no real inverse kinematics "
            f"({pair} > l^2)"
        )
    rho = kin.ikp(X, mode, robot)
    if robot.joint_range is not None:
        lo, hi = robot.joint_range
        out = ((rho < lo) | (rho > hi)).any(axis=0)
        if out.any():
            idx = int(np.flatnonzero(out)[0])
            raise WorkspaceError(
                f"{label} leaves the joint range [{lo:g}, {hi:g}] mm at t = {t[idx]:.6g} s, "
                f"rho = {np.array2string(rho[:, idx], precision=4)}"
            )
    legs = kin.leg_vectors(X, rho)
    det_v = kin.det3(legs)
    norms = np.prod(np.linalg.norm(legs, axis=1), axis=0)
    rel = det_v / norms
    flips = np.flatnonzero(np.sign(rel[1:]) != np.sign(rel[:-1]))
    tiny = np.flatnonzero(np.abs(rel) < SINGULAR_TOLERANCE)
    if tiny.size or flips.size:
        idx = int(tiny[0]) if tiny.size else int(flips[0])
        where = (
            f"at t = {t[idx]:.6g} s"
            if tiny.size
            else f"between t = {t[idx]:.6g} s and {t[idx + 1]:.6g} s"
        )
        raise SingularityError(
            f"{label} meets a parallel singularity (det(A) = 0) {where}, "
            f"X = {np.array2string(X[:, idx], precision=4)}"
        )
    axial = np.abs(X - rho) / l
    if np.any(axial < SINGULAR_TOLERANCE):
        idx = int(np.flatnonzero((axial < SINGULAR_TOLERANCE).any(axis=0))[0])
        raise SingularityError(
            f"{label} meets a serial singularity (det(B) = 0) at t = {t[idx]:.6g} s, "
            f"X = {np.array2string(X[:, idx], precision=4)}"
        )
    feasibility = _decide_exactly(trajectory, mode, robot, label)
    rhod = kin.joint_velocities(X, rho, Xd)
    rhodd = kin.joint_accelerations(X, rho, Xd, rhod, Xdd)
    return JointMotion(t, X, Xd, Xdd, rho, rhod, rhodd, mode, label, feasibility)


_FEASIBILITY_ERRORS = {"workspace": WorkspaceError, "joint_range": WorkspaceError,
                       "serial": SingularityError, "singular": SingularityError}


def _decide_exactly(trajectory, mode, robot: Orthoglide, label: str) -> str:
    """The decision of :mod:`orthoglide_cas.feasibility` for circles and segments (raises on
    a failing path): its method, ``"certified"`` or ``"exact"``; ``"sampled"`` for other
    path objects."""
    from .feasibility import decide_path

    verdict = decide_path(trajectory, mode, robot)
    if verdict is None:
        return "sampled"
    if not verdict.ok:
        raise _FEASIBILITY_ERRORS[verdict.status](
            f"{label} {verdict.detail}, between the samples (mode {kin.mode_string(mode)})")
    return verdict.method


@dataclass(frozen=True)
class LimitCheck:
    """Peak joint speed and acceleration per joint against the actuator limits."""

    peak_velocity: tuple[float, float, float]
    peak_acceleration: tuple[float, float, float]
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


def check_limits(motion: JointMotion, robot: Orthoglide = ORTHOGLIDE) -> LimitCheck:
    """Compare the sampled peak |ρ̇_i| and |ρ̈_i| with the actuator limits.

    Examples
    --------
    >>> check_limits(joint_motion(paper_trajectory("T3"))).ok
    True
    """
    check_motion(motion)
    check_robot(robot)
    return LimitCheck(
        tuple(float(v) for v in np.abs(motion.rhod).max(axis=1)),
        tuple(float(a) for a in np.abs(motion.rhodd).max(axis=1)),
        robot.limits.max_velocity,
        robot.limits.max_acceleration,
    )
