"""Grids of circle centres (private part of :mod:`orthoglide_cas.maps.accuracy_map`).

A plane or a 3-D box of centres in the Orthoglide's x, y, z or a mechanism's pose
coordinates (:func:`pose_names`); the grid's centres in C order over its shape.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from orthoglide_cas.base.checks import sequence, show
from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.base.limits import check_centres
from orthoglide_cas.base.numbers import finite_float
from orthoglide_cas.mechanisms.orthoglide import Orthoglide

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
