"""Workspace accuracy maps: the projected error of one path placed at every centre of a grid.

For each centre ``c`` of a plane or a 3-D box of centres, the circle ``c + r (sin θ, cos θ, 0)``
(the paper's Eq. 8 time law, any plane, radius and duration) is sampled, mapped to joint space
(IKP, exact ρ̇ and ρ̈), and its modeled joint errors are projected into the workspace with
Eq. 15.  Each centre gets the max and the time-average of ``|Δx|, |Δy|, |Δz|`` over the whole
path, the peak joint rates, and a status:

``ok``
    the path is regular and within the actuator limits;
``limits``
    regular, errors computed, but a peak |ρ̇| or |ρ̈| exceeds the actuator limits;
``workspace``
    the path leaves the workspace (no real IKP in the working mode, or the joint range);
``singular``
    the path meets or crosses a parallel singularity (det(A) = 0);
``serial``
    the path meets a serial singularity (det(B) = 0).

The centres are evaluated *together*: all circles are sampled at once as numpy arrays of
shape ``(3, centres, samples)`` (a translated circle has the same offsets, velocities and
accelerations at every centre), in chunks of :data:`DEFAULT_CHUNK` centres.  The per-centre
computation does not depend on which other centres share its chunk, so the serial and the
distributed paths (:mod:`orthoglide_cas.maps.distributed`) give bit-identical arrays.

Errors are in the paper's Table 2 convention (``scale = 1e3``, k's applied to mm/s and mm/s²);
see :mod:`orthoglide_cas.errors`.

Any mechanism (``robot=``): the centres have one coordinate per pose variable (grids in its
pose names, ``pose=robot``), its IKP branch is followed along all circles at once
(:func:`orthoglide_cas.kinematics.solvers.follow_ikp_paths`), the samples go through the chain of
:func:`~orthoglide_cas.path.trajectory.joint_motion` and each surviving centre is decided for all t
where a decision is available (``CenterErrors.feasibility``); the Orthoglide's results are
unchanged.

Examples
--------
>>> grid = plane_grid("z=0", (-40, 40), step=40)
>>> amap = compute_map(grid, samples=201)
>>> amap.shape, amap.status_names().tolist()[4]
((3, 3), 'ok')
>>> amap.max_mm[:, 4].round(2).tolist()        # T3, the centre of the grid
[1.26, 1.22, 0.16]
"""

from __future__ import annotations

import csv
import math
import sys
import time
from dataclasses import dataclass, field
from functools import cached_property, lru_cache
from pathlib import Path

import numpy as np

from orthoglide_cas import kinematics as kin
from orthoglide_cas.base.checks import flag, sequence, show
from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.base.limits import MAX_POINTS, check_centres, check_points, check_samples
from orthoglide_cas.base.numbers import bounded_int, finite_float
from orthoglide_cas.errors import (
    PAPER_MODEL,
    PAPER_SCALE,
    ErrorModel,
    _time_average,
    check_model,
    project_rss,
)
from orthoglide_cas.kinematics.robots import Robot
from orthoglide_cas.kinematics.solvers import follow_ikp_paths
from orthoglide_cas.mechanisms._orthoglide_model import ORTHOGLIDE, Orthoglide, check_robot
from orthoglide_cas.path.feasibility import branch_samples, decide_circle, orthoglide_samples
from orthoglide_cas.path.trajectory import Circle

__all__ = [
    "STATUS",
    "DEFAULT_SAMPLES",
    "DEFAULT_CHUNK",
    "Grid",
    "objective_description",
    "plane_grid",
    "box_grid",
    "parse_plane",
    "pose_names",
    "mode_label",
    "CenterErrors",
    "evaluate_centers",
    "AccuracyMap",
    "compute_map",
]

#: Status codes, by index.
STATUS: tuple[str, ...] = ("ok", "limits", "workspace", "singular", "serial")
OK, LIMITS, WORKSPACE, SINGULAR, SERIAL = range(5)

#: Samples per circle for maps.  At 401 samples the max of the paper's five circles is within
#: 4e-4 mm of its 20001-sample value and the time average within 1e-7 mm (docs/design-tools.md);
#: the paper prints its Table 2 to 0.1 mm or 0.01 mm.
DEFAULT_SAMPLES = 401
#: Centres per vectorised chunk (also the unit of work of a distributed task).
DEFAULT_CHUNK = 128

_AXES = "xyz"


def _axis_values(lo: float, hi: float, step: float, name: str) -> np.ndarray:
    if not (math.isfinite(lo) and math.isfinite(hi) and math.isfinite(step)):
        raise InputError(f"{name}: range and step must be finite")
    if step <= 0:
        raise InputError(f"step must be positive, got {step:g}")
    if hi < lo:
        raise InputError(f"{name}: range must satisfy min <= max, got [{lo:g}, {hi:g}]")
    span = (hi - lo) / step
    if not span < 100000:  # also an overflow to inf (a step of 5e-324)
        raise InputError(f"{name}: more than 100000 grid values from step {step:g}; use a "
                         "larger step")
    n = int(math.floor(span + 1e-9)) + 1
    if n > 100000:
        raise InputError(f"{name}: {n} grid values; use a larger step")
    return lo + step * np.arange(n)


@dataclass(frozen=True)
class Grid:
    """A rectangular grid of circle centres.

    ``axes`` maps the varying coordinates (in grid order) to their values, ``fixed`` the fixed
    ones; ``pose`` names every coordinate in order (the Orthoglide's x, y, z by default, or a
    mechanism's pose variables); :attr:`centers` is ``(pose, m)`` in C order over
    :attr:`shape` (computed once).
    """

    axes: dict
    fixed: dict = field(default_factory=dict)
    pose: tuple = tuple(_AXES)

    @property
    def shape(self) -> tuple[int, ...]:
        return tuple(len(v) for v in self.axes.values())

    @property
    def size(self) -> int:
        return int(np.prod(self.shape))

    @cached_property
    def centers(self) -> np.ndarray:
        mesh = np.meshgrid(*self.axes.values(), indexing="ij")
        out = np.empty((len(self.pose), self.size))
        for i, name in enumerate(self.pose):
            if name in self.axes:
                out[i] = mesh[list(self.axes).index(name)].ravel()
            else:
                out[i] = self.fixed[name]
        return out

    def describe(self) -> dict:
        out = {"axes": {k: [float(v[0]), float(v[-1]), len(v)] for k, v in self.axes.items()},
               "fixed": {k: float(v) for k, v in self.fixed.items()}}
        if tuple(self.pose) != tuple(_AXES):
            out["pose"] = list(self.pose)
        return out


def pose_names(pose=None) -> tuple[str, ...]:
    """The coordinate names of a grid: x, y, z (the Orthoglide, ``None``), a mechanism's pose
    variables (a robot), or the given names.

    Parameters
    ----------
    pose : None, Orthoglide, Mechanism or sequence of str, optional
        ``None`` or an :class:`~orthoglide_cas.kinematics.Orthoglide`: x, y, z; a mechanism:
        its interface coordinates (:func:`orthoglide_cas.mechanism.angles.interface_names`); else
        the
        distinct non-empty names themselves.

    Returns
    -------
    tuple of str
        The coordinate names, in order.

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import LINEAR_DELTA
    >>> pose_names(), pose_names(LINEAR_DELTA), pose_names(["a", "b"])
    (('x', 'y', 'z'), ('x', 'y', 'z'), ('a', 'b'))
    """
    from orthoglide_cas.mechanism import Mechanism

    if pose is None or isinstance(pose, Orthoglide):
        return tuple(_AXES)
    if isinstance(pose, Mechanism):  # an angle pair (c, s) is one coordinate φ
        from orthoglide_cas.mechanism.angles import interface_names

        return interface_names(pose)
    if isinstance(pose, str | bytes) or not hasattr(pose, "__iter__"):
        raise InputError(f"pose must be a robot or a sequence of names, got {show(pose)}")
    names = tuple(pose)
    if not names or not all(isinstance(n, str) and n for n in names) or \
            len(set(names)) != len(names):
        raise InputError(f"pose must be distinct non-empty names, got {show(pose)}")
    return names


def _one_of(names) -> str:
    return ", ".join(names[:-1]) + " or " + names[-1] if len(names) > 1 else names[0]


def parse_plane(text: str, pose=None) -> tuple[str, float]:
    """``"z=0"`` → ``("z", 0.0)``: the fixed coordinate of a plane of centres.

    ``pose`` names the coordinates (default x, y, z; a mechanism: its pose variables).

    Parameters
    ----------
    text : str
        ``"<name>=<number>"``, spaces allowed; the number finite (mm, or rad for an angle).
    pose : None, Orthoglide, Mechanism or sequence of str, optional
        What names the coordinates (:func:`pose_names`); default x, y, z.

    Returns
    -------
    name : str
        The fixed coordinate, one of ``pose_names(pose)``.
    value : float
        Its value.

    Examples
    --------
    >>> parse_plane("x = -20.5")
    ('x', -20.5)
    >>> parse_plane("w=1")
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.exceptions.InputError: plane must look like z=0 (x, y or z), got 'w=1'
    >>> parse_plane("w=1", ["x", "y", "w"])
    ('w', 1.0)
    """
    names = pose_names(pose)
    example = f"{names[-1]}=0 ({_one_of(names)})"
    if not isinstance(text, str):
        raise InputError(f"plane must look like {example}, got {show(text)}")
    name, sep, value = text.replace(" ", "").partition("=")
    try:
        number = float(value)
    except ValueError:
        number = math.nan
    if not sep or name not in names or not math.isfinite(number):
        raise InputError(f"plane must look like {example}, got {show(text)}")
    return name, number


def plane_grid(plane: str, bounds, step: float, pose=None) -> Grid:
    """Centres on a coordinate plane: ``bounds`` is ``(lo, hi)`` for both free axes or
    ``(lo1, hi1, lo2, hi2)``.

    For a mechanism (``pose``: the robot or its pose names), ``plane`` fixes one pose
    variable and every other one varies: ``bounds`` is ``(lo, hi)`` for all of them or one
    pair per free axis, in pose order.

    Parameters
    ----------
    plane : str
        The fixed coordinate and its value, e.g. ``"z=0"``.
    bounds : sequence of float
        ``(lo, hi)`` for every free axis, or one pair per free axis, mm.
    step : float
        Grid step, mm.
    pose : Mechanism or sequence of str, optional
        For a mechanism: the robot or its pose variables' names (default: the Orthoglide's
        x, y, z).

    Returns
    -------
    Grid
        The centres (``centers``, one column per centre), the grid's ``shape`` and the values
        along each free axis (``axes``).

    Examples
    --------
    >>> g = plane_grid("z=10", (-10, 10), step=10)
    >>> g.shape, g.centers[:, 1].tolist()
    ((3, 3), [-10.0, 0.0, 10.0])
    >>> plane_grid("x=0", (0, 10, -5, 5), 5).axes["z"].tolist()
    [-5.0, 0.0, 5.0]
    >>> plane_grid("x=0", (-5, 5), 5, pose=["x", "y"]).centers.tolist()
    [[0.0, 0.0, 0.0], [-5.0, 0.0, 5.0]]
    """
    names = pose_names(pose)
    name, value = parse_plane(plane, names)
    bounds = _numbers(bounds, "range")
    step = finite_float(step, "step")
    free = [a for a in names if a != name]
    if len(bounds) == 2:
        bounds = bounds * len(free)
    if len(bounds) != 2 * len(free):
        raise InputError(f"range must be 2 or {2 * len(free)} numbers, got {len(bounds)}")
    axes = {a: _axis_values(bounds[2 * i], bounds[2 * i + 1], step, a)
            for i, a in enumerate(free)}
    check_centres(int(np.prod([len(v) for v in axes.values()])))
    return Grid(axes, {name: value}, names)


def box_grid(box, step: float, pose=None) -> Grid:
    """Centres in a box ``(xmin, xmax, ymin, ymax, zmin, zmax)``.

    For a mechanism (``pose``: the robot or its pose names), one ``(min, max)`` pair per pose
    variable, in order.

    Parameters
    ----------
    box : sequence of float
        ``(min, max)`` per pose variable, in order, mm.
    step : float
        Grid step, mm.
    pose : Mechanism or sequence of str, optional
        For a mechanism: the robot or its pose variables' names (default: the Orthoglide's
        x, y, z).

    Returns
    -------
    Grid
        The centres (``centers``, one column per centre), the grid's ``shape`` and the values
        along each free axis (``axes``).

    Examples
    --------
    >>> box_grid((0, 10, 0, 0, -5, 5), 5).shape
    (3, 1, 3)
    >>> box_grid((0, 10, -5, 5), 5, pose=["x", "y"]).shape
    (3, 3)
    """
    names = pose_names(pose)
    box = _numbers(box, "box")
    step = finite_float(step, "step")
    if len(box) != 2 * len(names):
        bounds = " ".join(f"{a.upper()}MIN {a.upper()}MAX" for a in names)
        raise InputError(f"box must be {2 * len(names)} numbers {bounds}, got {len(box)}")
    grid = Grid({a: _axis_values(box[2 * i], box[2 * i + 1], step, a)
                 for i, a in enumerate(names)}, {}, names)
    check_centres(grid.size)
    return grid


def _numbers(values, name: str) -> list[float]:
    return [finite_float(v, name) for v in sequence(values, name)]


@dataclass
class CenterErrors:
    """Per-centre results, coordinate first: ``max_mm``, ``mean_mm`` are ``(pose, m)`` (the
    Orthoglide's 3), the peaks ``(joints, m)``.

    ``feasibility`` (a mechanism other than the Orthoglide; else None) says per centre how
    its path was decided for all t: ``exact`` or ``certified``
    (:func:`~orthoglide_cas.path.feasibility.decide_circle`), ``sampled`` (no decision available:
    the status is the sampled chain's), or ``""`` (refused by the samples already).

    ``angle_rows`` are the rows of ``max_mm``/``mean_mm`` that are angles (a mechanism's φ,
    in rad; the others are lengths in mm).  The **objective** of maps and placements never
    mixes the two: :attr:`worst_max_mm` is the max over the length rows only (mm), and
    :attr:`worst_max_rad` over the angle rows only (rad), reported beside it.  A pose with
    no length coordinate (a pure orientation mechanism) takes the angle max as its objective.
    """

    max_mm: np.ndarray
    mean_mm: np.ndarray
    peak_velocity: np.ndarray
    peak_acceleration: np.ndarray
    status: np.ndarray
    feasibility: np.ndarray | None = None
    angle_rows: tuple[int, ...] = ()

    def _worst(self, angles: bool) -> np.ndarray:
        rows = [i for i in range(self.max_mm.shape[0]) if (i in self.angle_rows) == angles]
        if not rows:
            return np.full(self.max_mm.shape[1:], np.nan)
        return self.max_mm[rows].max(axis=0)

    @property
    def worst_max_mm(self) -> np.ndarray:
        """max over the length axes (mm) of the per-axis max; NaN where not computed, or when
        the pose has no length axis.  Angle axes are not in it (see :attr:`worst_max_rad`)."""
        return self._worst(False)

    @property
    def worst_max_rad(self) -> np.ndarray:
        """max over the angle axes (rad) of the per-axis max; NaN where not computed or when
        the pose has no angle."""
        return self._worst(True)

    @property
    def objective_unit(self) -> str:
        """``"mm"`` (the max over the length axes), or ``"rad"`` for a pose of angles only."""
        return "rad" if len(self.angle_rows) == self.max_mm.shape[0] else "mm"

    @property
    def objective(self) -> np.ndarray:
        """The worst-axis max that maps rank and placements minimise, in
        :attr:`objective_unit`: :attr:`worst_max_mm`, or :attr:`worst_max_rad` when the pose
        has no length axis.

        Examples
        --------
        >>> res = CenterErrors(np.array([[1.0], [2.0], [0.5]]), np.zeros((3, 1)),
        ...                    np.zeros((3, 1)), np.zeros((3, 1)), np.zeros(1, dtype=np.int8),
        ...                    angle_rows=(2,))
        >>> res.objective.tolist(), res.worst_max_rad.tolist(), res.objective_unit
        ([2.0], [0.5], 'mm')
        """
        return self.worst_max_rad if self.objective_unit == "rad" else self.worst_max_mm

    @staticmethod
    def concatenate(parts: list[CenterErrors]) -> CenterErrors:
        if not parts:
            raise InputError("no centres to evaluate")
        cat = {name: np.concatenate([getattr(p, name) for p in parts], axis=-1)
               for name in ("max_mm", "mean_mm", "peak_velocity", "peak_acceleration", "status")}
        if any(p.feasibility is not None for p in parts):
            cat["feasibility"] = np.concatenate([
                p.feasibility if p.feasibility is not None
                else np.full(p.status.shape, "", dtype=object) for p in parts])
        return CenterErrors(**cat, angle_rows=parts[0].angle_rows)


def _centres(centers, rows: int, what: str) -> np.ndarray:
    try:
        centers = np.asarray(centers, dtype=float)
    except (TypeError, ValueError, OverflowError) as exc:
        raise InputError(f"centers must be finite numbers of shape ({rows}, m): {exc}") from None
    if centers.ndim != 2 or centers.shape[0] != rows:
        raise InputError(f"centers must have shape ({rows}, m){what}, got {centers.shape}")
    if not np.all(np.isfinite(centers)):
        raise InputError("centers contain a non-finite value")
    return centers


def mode_label(mode, robot) -> str:
    """The working mode as a sign string: the Orthoglide's (default ``+++``) or a
    mechanism's IKP label (one sign per joint; default the home's).

    Parameters
    ----------
    mode : None, str or sequence of int
        ``None`` (the default mode), a sign string such as ``"+-+"``, or one sign per joint
        as ±1 integers.
    robot : Orthoglide or Mechanism or str
        The robot (anything :func:`orthoglide_cas.kinematics.robots.resolve` accepts).

    Returns
    -------
    str
        One ``+`` or ``-`` per joint.

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import LINEAR_DELTA
    >>> mode_label(None, ORTHOGLIDE), mode_label((1, -1, 1), LINEAR_DELTA)
    ('+++', '+-+')
    >>> mode_label("++", LINEAR_DELTA)
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.exceptions.InputError: mode for linear_delta needs 3 signs (+ or -), got
    '++'
    """
    from orthoglide_cas.kinematics.robots import resolve
    from orthoglide_cas.kinematics.solvers import home_label

    og, mech = resolve(robot)
    if og is not None:
        return kin.mode_string(kin.parse_mode(kin.DEFAULT_MODE if mode is None else mode))
    k = len(mech.joints)
    if mode is None:
        return home_label(mech, "ikp")
    if isinstance(mode, tuple | list) and all(
            isinstance(v, int | np.integer) and not isinstance(v, bool) and v in (-1, 1)
            for v in mode):
        mode = "".join("+" if v > 0 else "-" for v in mode)
    if not isinstance(mode, str) or len(mode) != k or set(mode) - {"+", "-"}:
        raise InputError(f"mode for {mech.name} needs {k} signs (+ or -), got {show(mode)}")
    return mode


def evaluate_centers(
    centers,
    radius: float = 40.0,
    plane: str = "xy",
    duration: float = 1.0,
    samples: int = DEFAULT_SAMPLES,
    model=PAPER_MODEL,
    scale: float = PAPER_SCALE,
    mode=None,
    robot: Robot = ORTHOGLIDE,
    engine: str = "numpy",
) -> CenterErrors:
    """Errors of the circle placed at each centre, all centres at once (one numpy pass).

    Parameters
    ----------
    centers : array_like, shape (pose, m)
        Circle centres, mm (coordinate first): 3 for the Orthoglide, one per pose variable
        of a mechanism.
    radius, plane, duration : the circle (see :class:`~orthoglide_cas.path.trajectory.Circle`;
        ``plane`` as there: ``"xy"``, ``"yz"``, ``"zx"`` for the first three coordinates, or
        two coordinate indices ``(i, j)``)
    samples : int
        Uniform samples per circle, ends included.
    model : callable ``(rhod, rhodd) -> e``
        An :class:`~orthoglide_cas.errors.ErrorModel` or a fitted model
        (:class:`~orthoglide_cas.errors.fitting.FittedModel`), applied to arrays ``(joints, m, n)``.
    scale : float
        Factor on the projected errors (default: the paper's Table 2 convention, 1e3).
    mode : working mode
        The Orthoglide's (default ``+++``) or a mechanism's IKP label (default the home's).
    robot : Orthoglide or Mechanism
        The Orthoglide (or a mechanism with its equations) runs today's closed forms; any
        other mechanism follows its IKP branch along all circles at once
        (:func:`orthoglide_cas.kinematics.solvers.follow_ikp_paths`), runs the feasibility chain of
        :func:`~orthoglide_cas.path.trajectory.joint_motion`
        (:func:`~orthoglide_cas.path.feasibility.mechanism_samples`), decides each surviving
        circle exactly where a decision is available (``CenterErrors.feasibility``) and takes
        the rates and dX/dρ from the mechanism's exact derivatives; its actuator limits are
        those it declares (:attr:`Mechanism.actuator_limits`; none: no centre is flagged).
    engine : {"numpy", "c"}
        Who evaluates the rates and Eq. 15 once the feasibility checks (numpy) are done:
        numpy, or the C generated by :mod:`orthoglide_cas.codegen` (compiled on first use,
        needs a C compiler; paper-form :class:`~orthoglide_cas.errors.ErrorModel` and the
        Orthoglide only).  The two agree to rounding (~1e-13 relative), not bit for bit.

    Returns
    -------
    CenterErrors
        NaN errors where the status is ``workspace``, ``singular`` or ``serial``.

    Examples
    --------
    >>> res = evaluate_centers([[0.0, 280.0], [0.0, 0.0], [0.0, 100.0]], samples=101)
    >>> [STATUS[s] for s in res.status]
    ['ok', 'workspace']
    >>> bool(np.isnan(res.max_mm[:, 1]).all())
    True

    Any mechanism, here the linear Delta:

    >>> from orthoglide_cas.mechanisms import LINEAR_DELTA
    >>> res = evaluate_centers([[0.0, 300.0], [0.0, 0.0], [0.0, 0.0]], radius=20, samples=51,
    ...                        robot=LINEAR_DELTA)
    >>> [STATUS[s] for s in res.status], res.feasibility.tolist()
    (['ok', 'workspace'], ['certified', ''])
    """
    from orthoglide_cas.kinematics.robots import resolve

    if engine not in ("numpy", "c"):
        raise InputError(f"engine must be 'numpy' or 'c', got {show(engine)}")
    if engine == "c" and not isinstance(model, ErrorModel):
        raise InputError("the C engine evaluates the paper's model form k1 + k2 rhod + k3 rhodd "
                         "only; use engine='numpy' for fitted models")
    og, mech = resolve(robot)
    if og is None:
        return _evaluate_mechanism(centers, radius, plane, duration, samples, model, scale,
                                   mode, mech, engine)
    robot = og
    centers = _centres(centers, 3, "")
    samples = check_samples(samples)
    check_points(centers.shape[1], samples)  # the arrays below are (3, centres, samples)
    check_model(model)
    check_robot(robot)
    scale = finite_float(scale, "scale", positive=True)
    if not isinstance(samples, int | np.integer) or samples < 2:
        raise InputError(f"samples must be an integer >= 2, got {show(samples)}")
    mode = kin.DEFAULT_MODE if mode is None else mode
    signs = kin.parse_mode(mode)
    m = centers.shape[1]
    shape3 = (3, m)
    out = CenterErrors(np.full(shape3, np.nan), np.full(shape3, np.nan),
                       np.full(shape3, np.nan), np.full(shape3, np.nan),
                       np.zeros(m, dtype=np.int8))
    if m == 0:
        return out
    circle = Circle((0.0, 0.0, 0.0), radius, plane, duration)
    t = np.linspace(0.0, circle.duration, int(samples))
    offset, vel, acc = circle.position(t), circle.velocity(t), circle.acceleration(t)

    X = centers[:, :, None] + offset[:, None, :]  # (3, m, n)
    rho, verdict = orthoglide_samples(X, signs, robot)  # the feasibility chain of joint_motion
    for name, code in _EXACT_STATUS.items():
        out.status[verdict.status == name] = code
    idx = np.flatnonzero(verdict.ok)
    X, rho = X[:, idx], rho[:, idx]
    # the samples cannot see a singularity crossed between two of them: decide exactly
    exact = np.array([_exact_status(centers[:, n], radius, plane, mode, robot) for n in idx],
                     dtype=np.int8)
    bad = exact != OK
    out.status[idx[bad]] = exact[bad]
    if bad.any():
        idx, X, rho = idx[~bad], X[:, ~bad], rho[:, ~bad]
    if idx.size == 0:
        return out

    Xd = np.broadcast_to(vel[:, None, :], X.shape)
    Xdd = np.broadcast_to(acc[:, None, :], X.shape)
    if engine == "c":
        rhod, rhodd, dx = _rates_and_projection_c(X, Xd, Xdd, model, mode, robot)
        dx = scale * dx
    else:
        rhod = kin.joint_velocities(X, rho, Xd)
        rhodd = kin.joint_accelerations(X, rho, Xd, rhod, Xdd)
        jac = kin.dx_drho(X, rho, check=False)
        dx = scale * project_rss(jac, np.asarray(model(rhod, rhodd), dtype=float))
    out.max_mm[:, idx] = dx.max(axis=-1)
    out.mean_mm[:, idx] = _time_average(dx.reshape(-1, dx.shape[-1])).reshape(3, -1)
    out.peak_velocity[:, idx] = np.abs(rhod).max(axis=-1)
    out.peak_acceleration[:, idx] = np.abs(rhodd).max(axis=-1)
    over = ((out.peak_velocity[:, idx] > robot.limits.max_velocity).any(axis=0)
            | (out.peak_acceleration[:, idx] > robot.limits.max_acceleration).any(axis=0))
    out.status[idx[over]] = LIMITS
    return out


def _evaluate_mechanism(centers, radius, plane, duration, samples, model, scale, mode, mech,
                        engine) -> CenterErrors:
    """:func:`evaluate_centers` for a mechanism other than the Orthoglide."""
    if engine == "c":
        raise InputError(f"the C engine is generated for the Orthoglide only; use "
                         f"engine='numpy' for {mech.name}")
    from orthoglide_cas.mechanism.angles import (
        angle_indices,
        interface_jacobian,
        interface_names,
        to_pose,
    )

    pose = list(interface_names(mech))
    dim, k = len(pose), len(mech.joints)
    centers = _centres(centers, dim, f" (one row per pose coordinate of {mech.name}: "
                                     f"{', '.join(pose)})")
    samples = check_samples(samples)
    check_points(centers.shape[1], samples)
    check_model(model)
    scale = finite_float(scale, "scale", positive=True)
    if not isinstance(samples, int | np.integer) or samples < 2:
        raise InputError(f"samples must be an integer >= 2, got {show(samples)}")
    label = mode_label(mode, mech)
    m = centers.shape[1]
    out = CenterErrors(np.full((dim, m), np.nan), np.full((dim, m), np.nan),
                       np.full((k, m), np.nan), np.full((k, m), np.nan),
                       np.zeros(m, dtype=np.int8), np.full(m, "", dtype=object),
                       angle_rows=angle_indices(mech))
    circle = Circle((0.0,) * len(mech.pose), radius, plane, duration)
    if m == 0:
        return out
    centers = to_pose(mech, centers)  # interface → pose: (c, s) = (cos φ, sin φ)
    t = np.linspace(0.0, circle.duration, int(samples))
    offset, vel, acc = circle.position(t), circle.velocity(t), circle.acceleration(t)

    X = centers[:, :, None] + offset[:, None, :]  # (pose, m, n)
    branch = follow_ikp_paths(mech, X, label)  # the IKP of joint_motion, all paths at once
    verdict = branch_samples(mech, X, branch.rho, branch.lost)  # joint_motion's chain
    for name, code in _EXACT_STATUS.items():
        out.status[verdict.status == name] = code
    idx = np.flatnonzero(verdict.ok)
    for n in idx:  # the samples cannot see what happens between two of them: decide
        decision = decide_circle(tuple(centers[:, n]), radius, plane, label, mech)
        if decision is None:
            out.feasibility[n] = "sampled"
            continue
        out.feasibility[n] = decision.method
        out.status[n] = _EXACT_STATUS[decision.status]
    idx = idx[out.status[idx] == OK]
    if idx.size == 0:
        return out
    Xs, rho = X[:, idx], branch.rho[:, idx]
    n_all = idx.size * X.shape[2]
    full = len(mech.pose)
    Xf, rf = Xs.reshape(full, n_all), rho.reshape(k, n_all)
    Vf = np.broadcast_to(vel[:, None, :], Xs.shape).reshape(full, n_all)
    Af = np.broadcast_to(acc[:, None, :], Xs.shape).reshape(full, n_all)
    rhod = mech.joint_velocities(Xf, rf, Vf)
    rhodd = mech.joint_accelerations(Xf, rf, Vf, rhod, Af)
    with np.errstate(over="ignore", invalid="ignore"):
        e = np.asarray(model(rhod, rhodd), dtype=float)
    if e.shape != rhod.shape:
        raise InputError(f"the error model returned shape {e.shape} for {k} joints, expected "
                         f"{rhod.shape}")
    with np.errstate(over="ignore", invalid="ignore"):
        dx = scale * project_rss(interface_jacobian(mech, Xf, mech.dx_drho(Xf, rf)), e)
    shape = (idx.size, X.shape[2])
    dx, rhod, rhodd = (a.reshape(a.shape[0], *shape) for a in (dx, rhod, rhodd))
    out.max_mm[:, idx] = dx.max(axis=-1)
    out.mean_mm[:, idx] = _time_average(dx.reshape(-1, dx.shape[-1])).reshape(dim, -1)
    out.peak_velocity[:, idx] = np.abs(rhod).max(axis=-1)
    out.peak_acceleration[:, idx] = np.abs(rhodd).max(axis=-1)
    from orthoglide_cas.mechanism.actuators import (
        exceeded,  # the mechanism's own declared limits, if any
    )

    out.status[idx[exceeded(mech, rhod, rhodd)]] = LIMITS
    return out


_EXACT_STATUS = {"ok": OK, "workspace": WORKSPACE, "joint_range": WORKSPACE,
                 "serial": SERIAL, "singular": SINGULAR}


def _exact_status(center, radius, plane, mode, robot) -> int:
    """The status code of :func:`orthoglide_cas.path.feasibility.decide_circle` for one centre."""
    return _EXACT_STATUS[decide_circle(tuple(center), radius, plane, mode, robot).status]


@lru_cache(maxsize=4)
def _c_library(mode: str):
    """Generated C for the rates and Eq. 15 (``l`` and the k's as arguments), compiled once."""
    from orthoglide_cas.codegen import compile_c

    return compile_c(["joint_velocities", "joint_accelerations", "projection"],
                     params="args", mode=mode)


def _rates_and_projection_c(X, Xd, Xdd, model: ErrorModel, mode, robot: Orthoglide):
    lib = _c_library(kin.mode_string(kin.parse_mode(mode)))
    shape = X.shape
    Xf, Vf, Af = (np.ascontiguousarray(a).reshape(3, -1) for a in (X, Xd, Xdd))
    l = robot.l_float
    *rd, _ = lib.joint_velocities(l, *Xf, *Vf)
    *rdd, _ = lib.joint_accelerations(l, *Xf, *Vf, *Af)
    *d, _ = lib.projection(l, *model.k, *Xf, *Vf, *Af)
    return (np.stack(rd).reshape(shape), np.stack(rdd).reshape(shape),
            np.stack(d).reshape(shape))


def _chunks(centers: np.ndarray, chunk: int) -> list[np.ndarray]:
    if chunk < 1:
        raise InputError(f"chunk must be a positive integer, got {chunk}")
    return [centers[:, i:i + chunk] for i in range(0, centers.shape[1], chunk)]


@dataclass
class AccuracyMap:
    """A computed map: the grid, the per-centre results and the inputs that made them."""

    grid: Grid
    result: CenterErrors
    params: dict
    elapsed_s: float = 0.0

    @property
    def shape(self) -> tuple[int, ...]:
        return self.grid.shape

    @property
    def centers(self) -> np.ndarray:
        return self.grid.centers

    @property
    def max_mm(self) -> np.ndarray:
        return self.result.max_mm

    @property
    def mean_mm(self) -> np.ndarray:
        return self.result.mean_mm

    @property
    def status(self) -> np.ndarray:
        return self.result.status

    @property
    def worst_max_mm(self) -> np.ndarray:
        """See :attr:`CenterErrors.worst_max_mm` (the length axes only, mm)."""
        return self.result.worst_max_mm

    @property
    def worst_max_rad(self) -> np.ndarray:
        """See :attr:`CenterErrors.worst_max_rad` (the angle axes only, rad)."""
        return self.result.worst_max_rad

    def status_names(self) -> np.ndarray:
        """Status of each centre as strings.

        Examples
        --------
        >>> compute_map(plane_grid("z=0", (0, 0), 1), samples=11).status_names().tolist()
        ['ok']
        """
        return np.array(STATUS, dtype=object)[self.status]

    def counts(self) -> dict[str, int]:
        return {name: int(np.sum(self.status == code)) for code, name in enumerate(STATUS)}

    def best(self, feasible_only: bool = True) -> dict | None:
        """The grid centre with the smallest worst-axis max error (:attr:`CenterErrors.objective`:
        over the length axes in mm; a mechanism with angles also gets ``worst_max_rad``, the
        max over its angle axes in rad, which is not part of the ranking).

        Examples
        --------
        >>> compute_map(plane_grid("z=0", (-40, 40), 40), samples=101).best()["status"]
        'ok'
        """
        worst = self.result.objective.copy()
        if feasible_only:
            worst[self.status != OK] = np.nan
        if np.all(np.isnan(worst)):
            return None
        i = int(np.nanargmin(worst))
        length = float(self.worst_max_mm[i])
        out = {"center": self.centers[:, i].tolist(),
               "worst_max_mm": length if np.isfinite(length) else None,
               "max_mm": self.max_mm[:, i].tolist(), "mean_mm": self.mean_mm[:, i].tolist(),
               "status": STATUS[self.status[i]]}
        if self.result.angle_rows:
            out["worst_max_rad"] = float(self.worst_max_rad[i])
            out["objective"] = objective_description(self.grid.pose, self.result.angle_rows)
        return out

    def summary(self) -> dict:
        return {"grid": self.grid.describe(), "centres": self.grid.size,
                "counts": self.counts(), "best": self.best(), "params": self.params,
                "elapsed_s": self.elapsed_s}

    def _csv_header(self) -> list[str]:
        if self.result.feasibility is None:  # the Orthoglide: today's columns
            return ["cx", "cy", "cz", "status", "max_x_mm", "max_y_mm", "max_z_mm",
                    "mean_x_mm", "mean_y_mm", "mean_z_mm", "worst_max_mm",
                    "peak_v1", "peak_v2", "peak_v3", "peak_a1", "peak_a2", "peak_a3"]
        pose = list(self.grid.pose)
        joints = self.params.get("joints") or [
            f"rho{i + 1}" for i in range(self.result.peak_velocity.shape[0])]
        # each pose coordinate in its own unit (mm for lengths, rad for angles)
        worst = ["worst_max_mm", "worst_max_rad"] if self.result.angle_rows else ["worst_max_mm"]
        return [*(f"c{a}" for a in pose), "status", "feasibility",
                *(f"max_{a}" for a in pose), *(f"mean_{a}" for a in pose), *worst,
                *(f"peak_v_{j}" for j in joints), *(f"peak_a_{j}" for j in joints)]

    def save(self, out_dir, stem: str = "accuracy_map", command=None, plot: bool = True
             ) -> list[str]:
        """Write ``stem.npz``, ``stem.csv``, ``stem.json`` (sidecar) and ``stem.png``.

        Returns the file names written.

        Examples
        --------
        >>> import tempfile
        >>> amap = compute_map(plane_grid("z=0", (-40, 40), 40), samples=51)
        >>> with tempfile.TemporaryDirectory() as d:
        ...     amap.save(d, plot=False)
        ['accuracy_map.npz', 'accuracy_map.csv', 'accuracy_map.json']
        """
        from orthoglide_cas.base.jsonio import dump_json
        from orthoglide_cas.report import versions

        out = Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
        names = [f"{stem}.npz", f"{stem}.csv", f"{stem}.json"]
        axes = {f"axis_{k}": v for k, v in self.grid.axes.items()}
        extra = {} if self.result.feasibility is None else {
            "feasibility": self.result.feasibility.astype(str)}
        np.savez_compressed(
            out / names[0], centers=self.centers, shape=np.array(self.shape),
            max_mm=self.max_mm, mean_mm=self.mean_mm, worst_max_mm=self.worst_max_mm,
            peak_velocity_mm_s=self.result.peak_velocity,
            peak_acceleration_mm_s2=self.result.peak_acceleration,
            status=self.status, status_names=np.array(STATUS), **axes, **extra)
        with open(out / names[1], "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(self._csv_header())
            c, r = self.centers, self.result
            for i in range(c.shape[1]):
                how = [] if r.feasibility is None else [r.feasibility[i]]
                w.writerow([*(f"{v:.10g}" for v in c[:, i]), STATUS[r.status[i]], *how,
                            *(_fmt(v) for v in r.max_mm[:, i]),
                            *(_fmt(v) for v in r.mean_mm[:, i]), _fmt(r.worst_max_mm[i]),
                            *([_fmt(r.worst_max_rad[i])] if r.angle_rows else []),
                            *(_fmt(v) for v in r.peak_velocity[:, i]),
                            *(_fmt(v) for v in r.peak_acceleration[:, i])])
        plot = plot and len(self.shape) in (2, 3)  # a heat map per plane of two axes
        if plot:
            from orthoglide_cas.plotting.design import plot_map

            names.append(f"{stem}.png")
            plot_map(self, out / names[-1])
        sidecar = {
            "what": "workspace accuracy map (issue 7): Eq. 15 errors of a circle per centre",
            "convention": "mm = scale * Eq.15 output; k's applied to rates in mm/s, mm/s^2",
            **self.summary(),
            "status_codes": list(STATUS),
            "files": names,
            "command": command if command is not None else list(sys.argv),
            "versions": versions(),
        }
        (out / names[2]).write_text(dump_json(sidecar))
        return names


def objective_description(pose, angle_rows) -> str:
    """What the worst-axis objective is over ``pose`` (names) with angles at ``angle_rows``.

    Parameters
    ----------
    pose : sequence of str
        The interface coordinate names (:func:`pose_names`).
    angle_rows : collection of int
        The positions in ``pose`` of the angle coordinates (rad); the others are lengths (mm).

    Returns
    -------
    str
        One sentence naming the axes the objective maximises over and their unit.

    Examples
    --------
    >>> objective_description(("x", "y", "phi"), (2,))
    'max over the length axes (x, y) of max over t of |dX_i|, mm; the angle axes (phi) ...'
    """
    lengths = [p for i, p in enumerate(pose) if i not in angle_rows]
    angles = [p for i, p in enumerate(pose) if i in angle_rows]
    if not angles:
        return "max over the axes of max over t of |dX_i| (mm, Table 2 convention)"
    if not lengths:
        return (f"max over the angle axes ({', '.join(angles)}) of max over t of |dX_i|, rad "
                "(the pose has no length axis)")
    return (f"max over the length axes ({', '.join(lengths)}) of max over t of |dX_i|, mm; "
            f"the angle axes ({', '.join(angles)}) are not in it: their max is worst_max_rad, rad")


def _fmt(v: float) -> str:
    return "" if not np.isfinite(v) else f"{v:.10g}"


def _model_description(model) -> dict:
    if isinstance(model, ErrorModel):
        return {"k": list(model.k), "form": "k1 + k2 rhod + k3 rhodd"}
    describe = getattr(model, "as_dict", None)
    return describe() if describe else {"model": repr(model)}


def compute_map(
    grid: Grid,
    radius: float = 40.0,
    plane: str = "xy",
    duration: float = 1.0,
    samples: int = DEFAULT_SAMPLES,
    model=PAPER_MODEL,
    scale: float = PAPER_SCALE,
    mode=None,
    robot: Robot = ORTHOGLIDE,
    chunk: int = DEFAULT_CHUNK,
    client=None,
    progress: bool | None = None,
    engine: str = "numpy",
) -> AccuracyMap:
    """Evaluate :func:`evaluate_centers` over a grid, serially or on a Dask client.

    Parameters
    ----------
    grid : Grid
        From :func:`plane_grid` or :func:`box_grid`.
    radius : float
        Circle radius, mm (default 40, the paper's).
    plane : str
        Plane of the circle: ``"xy"``, ``"yz"`` or ``"zx"`` (for a mechanism, two pose
        variables).
    duration : float
        Duration of one revolution, s.
    samples : int
        Samples per circle.
    model : ErrorModel
        The constants of Eq. 12 (default Eq. 13's).
    scale : float
        Factor applied to the errors reported (default Table 2's convention).
    chunk : int
        Centres per vectorised block (and per Dask task); lowered, if need be, so that a
        block holds at most :data:`~orthoglide_cas.base.limits.MAX_POINTS` centre-samples (the
        results do not depend on it).  The grid has at most
        :data:`~orthoglide_cas.base.limits.MAX_CENTRES` centres.
    client : dask.distributed.Client, optional
        Run the blocks on this client (see :mod:`orthoglide_cas.maps.distributed`); the result is
        identical to the serial one.
    progress : bool or None
        tqdm progress bar; ``None`` shows it on a terminal only.
    engine : {"numpy", "c"}
        See :func:`evaluate_centers`.
    mode, robot : the working mode and the robot (see :func:`evaluate_centers`); for a
        mechanism the grid's coordinates are its pose variables (``pose=robot`` in
        :func:`plane_grid` / :func:`box_grid`).

    Returns
    -------
    AccuracyMap
        The grid, the results per centre (``result``: the errors of its circle, or why it
        is infeasible) and the inputs that made them (``params``).

    Examples
    --------
    >>> amap = compute_map(box_grid((-50, 50, 0, 0, 0, 0), 50), samples=101)
    >>> amap.counts()["ok"]
    3
    >>> from orthoglide_cas.mechanisms import LINEAR_DELTA
    >>> delta = compute_map(plane_grid("z=0", (-20, 20), 20, pose=LINEAR_DELTA), radius=20,
    ...                     samples=51, robot=LINEAR_DELTA)
    >>> delta.counts()["ok"], delta.params["robot"], delta.params["feasibility"]
    (9, 'linear_delta', {'certified': 9})
    """
    from tqdm import tqdm

    from orthoglide_cas.kinematics.robots import resolve

    if not isinstance(grid, Grid):
        raise InputError(f"grid must be a Grid (from plane_grid or box_grid), got {show(grid)}")
    og, mech = resolve(robot)
    if og is None and len(mech.relations) > len(mech.angle_pairs):
        raise InputError(f"maps of {mech.name} are not implemented: its pose coordinates are "
                         f"tied by {', '.join(f'{r} = 0' for r in mech.R)}, which a grid of them "
                         "would leave (a grid keeps only (cos, sin) pairs, as an angle)")
    if og is None:
        pose = pose_names(mech)
        if tuple(grid.pose) != pose:
            raise InputError(f"the grid's coordinates ({', '.join(grid.pose)}) are not "
                             f"{mech.name}'s pose coordinates ({', '.join(pose)}); make the grid "
                             "with pose=robot")
    check_centres(grid.size)
    samples = check_samples(samples)
    if progress is not None:
        progress = flag(progress, "progress")
    # the same per-centre results whatever the chunk: keep chunk x samples within MAX_POINTS
    chunk = min(bounded_int(chunk, "chunk", 1), max(1, MAX_POINTS // samples))
    kwargs = dict(radius=radius, plane=plane, duration=duration, samples=samples, model=model,
                  scale=scale, mode=mode, robot=robot, engine=engine)
    Circle((0,) * len(grid.pose), radius, plane, duration)  # validate before any work
    mode_label(mode, robot)
    blocks = _chunks(grid.centers, chunk)
    start = time.perf_counter()
    disable = None if progress is None else not progress
    if client is None:
        parts = [evaluate_centers(b, **kwargs)
                 for b in tqdm(blocks, desc="map", unit="chunk", disable=disable)]
    else:
        from orthoglide_cas.maps.distributed import map_blocks

        parts = map_blocks(client, evaluate_centers, blocks, kwargs, progress=progress)
    elapsed = time.perf_counter() - start
    result = CenterErrors.concatenate(parts)
    if og is not None:
        params = {"radius_mm": float(radius), "circle_plane": plane,
                  "duration_s": float(duration), "samples": int(samples),
                  "scale": float(scale), "model": _model_description(model),
                  "mode": mode_label(mode, og), "l_mm": str(og.l),
                  "max_velocity_mm_s": og.limits.max_velocity,
                  "max_acceleration_mm_s2": og.limits.max_acceleration,
                  "chunk": int(chunk), "backend": "serial" if client is None else "dask",
                  "engine": engine}
        return AccuracyMap(grid, result, params, elapsed)
    from orthoglide_cas.mechanism.actuators import summary

    methods = result.feasibility[result.feasibility != ""]
    counts = {k: int(np.sum(methods == k)) for k in ("exact", "certified", "sampled")}
    params = {"robot": mech.name, "robot_params": {k: str(v) for k, v in mech.params.items()},
              "pose": list(grid.pose), "joints": [s.name for s in mech.joints],
              "radius": float(radius),
              "circle_plane": plane if isinstance(plane, str) else list(plane),
              "duration_s": float(duration), "samples": int(samples), "scale": float(scale),
              "model": _model_description(model), "mode": mode_label(mode, mech),
              "actuator_limits": summary(mech),
              "feasibility": {k: v for k, v in counts.items() if v},
              "chunk": int(chunk), "backend": "serial" if client is None else "dask",
              "engine": engine}
    if counts["sampled"]:
        params["feasibility_note"] = (
            f"{counts['sampled']} centre(s) decided on the samples only: no exact decision is "
            f"available for {mech.name}'s circles (feasibility.decide_circle returned None); "
            "a singularity crossed between two samples would not be seen there")
    return AccuracyMap(grid, result, params, elapsed)
