"""Angles at the interface: a pose's ``(cos φ, sin φ)`` pairs given and shown as φ.

Inside the algebra an orientation is a pair of pose variables ``(c, s)`` with the relation
``c² + s² − 1`` (:attr:`Mechanism.angle_pairs`), so every expression stays polynomial.  A
person gives and reads φ in rad: the **interface pose** replaces each pair by one angle,
``φ = atan2(s, c)`` in ``(−π, π]``, named ``phi`` (``phi1``, ``phi2``… when there are several).

* :func:`interface_names`, :func:`to_pose`, :func:`from_pose` convert names and values;
* :func:`rational_point` is the exact point of the unit circle that the exact stages use for
  a float φ: ``t = tan(φ/2)`` as the binary fraction it is (``|t| ≤ 1``; past ±π/2 the
  stereographic projection from the other pole), ``(c, s) = ((1 − t²), 2t)/(1 + t²)`` on the
  circle exactly, within a few units in the last place of φ;
* :func:`interface_jacobian` turns rows ``∂(c, s)/∂ρ`` into ``∂φ/∂ρ = c ∂s/∂ρ − s ∂c/∂ρ``,
  so a first-order error ``ΔX = (dX/dρ) Δρ`` is reported as ``Δφ`` in rad.

Examples
--------
>>> from orthoglide_cas.mechanisms import RPR3
>>> interface_names(RPR3)
('x', 'y', 'phi')
>>> X = to_pose(RPR3, [14.92, -1.34, 0.5])
>>> [round(float(v), 6) for v in X]
[14.92, -1.34, 0.877583, 0.479426]
>>> [round(float(v), 12) for v in from_pose(RPR3, X)]
[14.92, -1.34, 0.5]
"""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np

from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.base.numbers import binary_fraction

__all__ = ["angle_indices", "exact_point", "from_pose", "interface_jacobian", "interface_names",
           "layout", "rational_point", "to_pose", "unit"]


def _pairs(mech) -> tuple[tuple[int, int], ...]:
    return getattr(mech, "angle_pairs", ())


def interface_names(mech) -> tuple[str, ...]:
    """The interface coordinates: the pose names with each ``(c, s)`` pair replaced by φ.

    Parameters
    ----------
    mech : Mechanism

    Returns
    -------
    tuple of str
        The pose names in order, each angle pair as one name ``phi`` (``phi1``, ``phi2``… when
        there are several).

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import LINEAR_DELTA
    >>> interface_names(LINEAR_DELTA)
    ('x', 'y', 'z')
    """
    pairs = _pairs(mech)
    names = [s.name for s in mech.pose]
    out = []
    for k, name in enumerate(names):
        pair = next((p for p in pairs if k in p), None)
        if pair is None:
            out.append(name)
        elif pair[0] == k:
            out.append("phi" if len(pairs) == 1 else f"phi{pairs.index(pair) + 1}")
    return tuple(out)


def unit(name: str) -> str:
    """The unit of an interface coordinate by its name: ``rad`` for the angles this module
    names (``phi``, ``phi1``…), else ``mm``.

    Parameters
    ----------
    name : str
        An interface coordinate name (:func:`interface_names`).

    Returns
    -------
    str
        ``"rad"`` or ``"mm"``.

    Examples
    --------
    >>> unit("phi"), unit("phi2"), unit("x")
    ('rad', 'rad', 'mm')
    """
    return "rad" if name == "phi" or (name.startswith("phi") and name[3:].isdigit()) else "mm"


def angle_indices(mech) -> tuple[int, ...]:
    """The positions of the angles among the interface coordinates.

    Parameters
    ----------
    mech : Mechanism

    Returns
    -------
    tuple of int
        Indices into ``interface_names(mech)`` of the angles φ (rad); empty without
        angle pairs.

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import RPR3
    >>> angle_indices(RPR3)
    (2,)
    """
    return tuple(k for k, (kind, _) in enumerate(layout(mech)) if kind == "angle")


def layout(mech) -> list[tuple[str, int | tuple[int, int]]]:
    """Where each interface coordinate comes from: a pose variable or an angle pair.

    Parameters
    ----------
    mech : Mechanism

    Returns
    -------
    list of tuple
        One per interface coordinate (:func:`interface_names`), in order: ``("pose", i)``
        for the pose variable ``i``, ``("angle", (i, j))`` for the angle of the pair
        ``(c, s) = (X_i, X_j)``.

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import RPR3
    >>> layout(RPR3)
    [('pose', 0), ('pose', 1), ('angle', (2, 3))]
    """
    pairs = _pairs(mech)
    out = []
    for k in range(len(mech.pose)):
        pair = next((p for p in pairs if k in p), None)
        if pair is None:
            out.append(("pose", k))
        elif pair[0] == k:
            out.append(("angle", pair))
    return out


def to_pose(mech, values) -> np.ndarray:
    """Interface values (φ in rad) → the pose, ``c = cos φ``, ``s = sin φ`` (floats).

    ``values`` is one point or an array with the interface coordinates first.

    Parameters
    ----------
    mech : Mechanism
    values : array_like, shape (interface, ...)
        One value per interface coordinate (:func:`interface_names`): lengths in mm, angles in
        rad.

    Returns
    -------
    numpy.ndarray, shape (pose, ...)
        The pose (floats), each angle φ as its pair ``(cos φ, sin φ)``.

    Raises
    ------
    InputError
        Not one value per interface coordinate, or a non-finite value.

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import RPR3
    >>> to_pose(RPR3, [1.0, 2.0, 0.0]).tolist()
    [1.0, 2.0, 1.0, 0.0]
    """
    names = interface_names(mech)
    arr = np.asarray(values, dtype=float)
    if arr.shape[:1] != (len(names),):
        raise InputError(f"{mech.name} takes {len(names)} interface coordinates "
                         f"({' '.join(names)}), got {arr.shape[0] if arr.ndim else 1}")
    if not np.all(np.isfinite(arr)):
        raise InputError(f"{mech.name}: interface coordinates must be finite numbers")
    out = np.empty((len(mech.pose), *arr.shape[1:]))
    for k, (kind, where) in enumerate(layout(mech)):
        if kind == "pose":
            out[where] = arr[k]
        else:
            out[where[0]], out[where[1]] = np.cos(arr[k]), np.sin(arr[k])
    return out


def from_pose(mech, X) -> np.ndarray:
    """The pose → interface values, ``φ = atan2(s, c)`` in ``(−π, π]``.

    Parameters
    ----------
    mech : Mechanism
    X : array_like, shape (pose, ...)
        Pose values (mm; each angle pair as ``(c, s)``), the pose coordinates first.

    Returns
    -------
    numpy.ndarray, shape (interface, ...)
        The interface values (:func:`interface_names`): the lengths unchanged, each pair as φ in
        rad.

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import RPR3
    >>> from_pose(RPR3, [0.0, 0.0, -1.0, 0.0]).tolist()
    [0.0, 0.0, 3.141592653589793]
    """
    X = np.asarray(X, dtype=float)
    rows = []
    for kind, where in layout(mech):
        rows.append(X[where] if kind == "pose" else np.arctan2(X[where[1]], X[where[0]]))
    return np.array(rows)


def rational_point(phi) -> tuple[Fraction, Fraction]:
    """The exact point ``(c, s)`` of the unit circle that stands for the float angle φ.

    Stereographic: ``t = tan(φ/2)`` (or ``tan((φ − π)/2)`` past ±π/2, the other pole) as the
    binary fraction it is, then ``c = (1 − t²)/(1 + t²)``, ``s = 2t/(1 + t²)`` (negated for
    the other pole): ``c² + s² = 1`` exactly and ``atan2(s, c)`` within a few ulps of φ.

    Parameters
    ----------
    phi : float
        The angle, rad; finite (reduced modulo 2π first).

    Returns
    -------
    c, s : Fraction
        Exact, with ``c² + s² = 1``.

    Examples
    --------
    >>> c, s = rational_point(0.5)
    >>> c * c + s * s == 1, abs(math.atan2(s, c) - 0.5) < 1e-15
    (True, True)
    >>> rational_point(math.pi)
    (Fraction(-1, 1), Fraction(0, 1))
    """
    phi = float(phi)
    if not math.isfinite(phi):
        raise InputError(f"an angle must be finite, got {phi!r}")
    phi = math.remainder(phi, 2 * math.pi)
    far = abs(phi) > math.pi / 2
    t = Fraction(math.tan((phi - math.copysign(math.pi, phi)) / 2 if far else phi / 2))
    w = 1 + t * t
    c, s = (1 - t * t) / w, 2 * t / w
    return (-c, -s) if far else (c, s)


def exact_point(mech, values, fixed=None) -> list[Fraction]:
    """Exact pose coordinates for the exact stages: each float as the binary fraction it is,
    each angle pair that floats put only *near* the unit circle moved onto it exactly
    (:func:`rational_point` of its ``atan2``); pairs already on it exactly are kept, and so
    are pairs not both in ``fixed`` (the coordinates a path keeps constant; default all).

    Parameters
    ----------
    mech : Mechanism
    values : sequence of float or rational
        The pose coordinates (mechanism order, an angle pair as its ``(c, s)``).
    fixed : collection of int, optional
        Pose indices whose angle pairs may be moved onto the circle; default all.

    Returns
    -------
    list of Fraction
        The exact pose, one value per pose coordinate; every moved pair has ``c² + s² = 1``.

    Raises
    ------
    InputError
        An angle pair whose values are not within 1e-9 of the unit circle (the point is
        then not a pose of the mechanism).

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import RPR3
    >>> p = exact_point(RPR3, [1.0, 2.0, math.cos(0.5), math.sin(0.5)])
    >>> p[2] ** 2 + p[3] ** 2 == 1
    True
    """
    out = [binary_fraction(v) for v in values]
    for i, j in _pairs(mech):
        if fixed is not None and not {i, j} <= set(fixed):
            continue
        c, s = out[i], out[j]
        if c * c + s * s == 1:
            continue
        if abs(float(c * c + s * s) - 1) > 1e-9:
            raise InputError(f"{mech.name}: ({float(c)}, {float(s)}) is not a point of the "
                             f"unit circle ({mech.pose[i]}^2 + {mech.pose[j]}^2 = 1)")
        out[i], out[j] = rational_point(math.atan2(float(s), float(c)))
    return out


def interface_jacobian(mech, X, jac) -> np.ndarray:
    """Rows of a pose Jacobian ``∂X/∂ρ`` → rows of the interface, ``∂φ = c ∂s − s ∂c``.

    Parameters
    ----------
    mech : Mechanism
    X : array_like, shape (pose, ...)
        The pose the Jacobian is taken at (each angle pair as ``(c, s)``).
    jac : array_like, shape (pose, joints, ...)
        ``∂X/∂ρ``, one row per pose coordinate.

    Returns
    -------
    numpy.ndarray, shape (interface, joints, ...)
        One row per interface coordinate (:func:`interface_names`): the length rows
        unchanged, each angle pair's two rows replaced by the row of ``∂φ/∂ρ``.

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import RPR3
    >>> X = np.array([0.0, 0.0, 0.6, 0.8])
    >>> J = np.zeros((4, 3)); J[2, 0], J[3, 0] = -0.8, 0.6   # a pure rotation by dρ1
    >>> interface_jacobian(RPR3, X, J)[2].tolist()
    [1.0, 0.0, 0.0]
    """
    X = np.asarray(X, dtype=float)
    jac = np.asarray(jac, dtype=float)
    rows = []
    for kind, where in layout(mech):
        if kind == "pose":
            rows.append(jac[where])
        else:
            i, j = where
            rows.append(X[i][None, ...] * jac[j] - X[j][None, ...] * jac[i])
    return np.array(rows)
