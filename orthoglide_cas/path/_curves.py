"""Paths in pose space: circles and segments run with the quintic time law, and the paper's
five circles T1…T5.

A path maps the time law ``s(t)`` to ``X(t)``; position, velocity and acceleration are analytic
(the chain rule on the time law, no finite differences).  Lengths in mm, time in s.
Re-exported by :mod:`orthoglide_cas.path.trajectory` (where they are documented).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import sympy as sp

from orthoglide_cas.base.checks import sequence, show
from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.base.limits import MAX_DURATION, MAX_LENGTH
from orthoglide_cas.base.numbers import exact_rational, finite_float
from orthoglide_cas.mechanisms.orthoglide import T  # noqa: F401 - doctests
from orthoglide_cas.path._time_law import QuinticTimeLaw, _positive

__all__ = ["Circle", "Segment", "PAPER_CENTERS", "PAPER_RADIUS", "PAPER_DURATION",
           "paper_trajectory", "paper_trajectories", "plane_axes", "check_trajectory",
           "MAX_POSE_DIM"]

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
