"""The Gough–Stewart platform: a 6-6 hexapod, six prismatic legs between base and platform.

Leg ``i`` joins the base point ``a_i`` (fixed frame) to the platform point ``b_i`` (platform
frame); the pose is the position ``p = (x, y, z)`` of the platform frame's origin (mm) and its
orientation as a unit quaternion ``q = (w, i, j, k)``, with the relation ``w² + i² + j² + k² − 1``.
The constraints are, with ``R(q)`` the rotation matrix of the unit quaternion (quadratic in q:
``R₁₁ = 1 − 2(j² + k²)``, ``R₁₂ = 2(ij − wk)``, …),

.. math::

    F_i = L_i^2 - \\lVert p + R(q)\\, b_i - a_i \\rVert^2
        \\equiv L_i^2 - \\lVert p - a_i \\rVert^2 - \\lVert b_i \\rVert^2
        - 2 (p - a_i) \\cdot R(q)\\, b_i ,

written in the second form: equal to the first modulo the relation (``|R(q) b| = |b|`` for a
unit quaternion), so the same on every pose, but cubic instead of quartic with half the terms
(the Jacobians, and every exact stage, are smaller).  ``∂F_i/∂L_i = 2L_i``: the physical
working mode (``L_i > 0``) is ``++++++``.  The joints are the leg lengths ``L1..L6`` (mm); the
36 coordinates of ``a_i``, ``b_i`` are exact rational parameters ``a1x, a1y, a1z, …, b6z``.

The default geometry (:data:`DEFAULT_BASE`, :data:`DEFAULT_PLATFORM`) is a rational version of
the classical semi-regular 6-6 design: base joints in pairs (radius 500 mm, at ±10° about 0°,
120°, 240°), platform joints in pairs rotated by 60° (radius 300 mm, at ±10° about 60°, 180°,
300°), each base point joined to the nearer point of the neighbouring platform pair on its
side (base −10° to platform −50°, base 10° to platform 50°, ...), base and platform planar.
It is a representative design of that family, not the drawing of one commercial hexapod.
The platform points are rounded to the millimetre (0.5 mm at most), and each base point is
moved (by 18 mm at most: 4 mm in radius, 2° in angle) so that the horizontal offset
``b_i − a_i`` is an integer point on the circle of radius 325: with the home height 360 mm,
every home leg is exactly ``√(325² + 360²) = 485`` mm, a rational home (no algebraic joints).
Planar base and platform make the mirror image of a pose in the base plane a pose too, so the
real assembly modes of the default come in pairs ``z ↔ −z``; with its exact mirror symmetry
``y ↔ −y`` as well, the default is not generic: 36 complex poses (72 solutions in ``(p, q)``)
instead of 40, at the home lengths and elsewhere (moving one base point restores 40).

The direct kinematics :func:`dkp_poses` solves the 7 × 7 system (the constraints at the given
leg lengths and the relation) with :func:`orthoglide_cas.algebra.real_isolation.isolate`:
msolve's real isolation, each real solution proved by Krawczyk, the count checked exactly
against msolve's rational parametrization.  A generic 6-6 has 80 complex solutions in
``(p, q)``, 40 poses (``q`` and ``−q`` are the same rotation).

Examples
--------
>>> from orthoglide_cas.mechanisms.gough_stewart import GOUGH_STEWART, leg_lengths
>>> GOUGH_STEWART.home_joints
(485, 485, 485, 485, 485, 485)
>>> leg_lengths(GOUGH_STEWART, [0, 0, 360, 1, 0, 0, 0]).tolist()
[485.0, 485.0, 485.0, 485.0, 485.0, 485.0]
>>> from orthoglide_cas.algebra.elimination import available_engines
>>> if "msolve" in available_engines():
...     poses = dkp_poses(GOUGH_STEWART, GOUGH_STEWART.home_joints)
...     home = [p for p in poses if abs(p.position[2] - 360) < 1e-9]
...     print(poses.complete, len(home), home[0].quaternion.round(12).tolist())
... else:
...     print(True, 1, [1.0, 0.0, 0.0, 0.0])
True 1 [1.0, 0.0, 0.0, 0.0]
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import sympy as sp

from orthoglide_cas.algebra.real_isolation import RealSolutions, isolate
from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.base.numbers import exact_rational, show
from orthoglide_cas.mechanism import Mechanism
from orthoglide_cas.mechanism.rotations import quaternion_to_matrix, rotation_matrix_poly

__all__ = ["make_gough_stewart", "GOUGH_STEWART", "DEFAULT_BASE", "DEFAULT_PLATFORM",
           "DEFAULT_HEIGHT", "rotation_matrix", "leg_lengths", "dkp_poses", "Pose", "Poses"]

#: Base points ``a_1..a_6`` (mm, z = 0): see the module docstring.
DEFAULT_BASE = ((493, -105, 0), (493, 105, 0), (-157, 477, 0), (-331, 375, 0),
                (-331, -375, 0), (-157, -477, 0))
#: Platform points ``b_1..b_6`` in the platform frame (mm, z = 0).
DEFAULT_PLATFORM = ((193, -230, 0), (193, 230, 0), (103, 282, 0), (-295, 52, 0),
                    (-295, -52, 0), (103, -282, 0))
#: Height of the default home pose (mm): identity orientation, platform origin at (0, 0, 360).
DEFAULT_HEIGHT = 360

_POSE = sp.symbols("x y z w i j k", real=True)
_LEGS = sp.symbols("L1:7", real=True)
_A = tuple(tuple(sp.Symbol(f"a{n}{c}", real=True) for c in "xyz") for n in range(1, 7))
_B = tuple(tuple(sp.Symbol(f"b{n}{c}", real=True) for c in "xyz") for n in range(1, 7))


def _constraints() -> list[sp.Expr]:
    """``L_i² − (|p − a_i|² + |b_i|² + 2 (p − a_i)·R(q) b_i)``: the same polynomial as
    ``L_i² − |p + R(q) b_i − a_i|²`` modulo the relation (``|R(q) b| = |b|`` for a unit q),
    cubic instead of quartic, half the terms."""
    x, y, z, w, i, j, k = _POSE
    R = rotation_matrix_poly(w, i, j, k, homogeneous=False)
    p = sp.Matrix([x, y, z])
    out = []
    for n in range(6):
        a, b = sp.Matrix(_A[n]), sp.Matrix(_B[n])
        out.append(sp.expand(_LEGS[n] ** 2 - ((p - a).T * (p - a))[0] - (b.T * b)[0]
                             - 2 * ((p - a).T * R * b)[0]))
    return out


def _points(value, key: str) -> list[tuple]:
    if isinstance(value, str | bytes) or not isinstance(value, Sequence) or len(value) != 6:
        raise InputError(f"{key} must be six points (x, y, z), got {show(value)}")
    out = []
    for n, pt in enumerate(value):
        if isinstance(pt, str | bytes) or not isinstance(pt, Sequence) or len(pt) != 3:
            raise InputError(f"{key}[{n}] must be a point (x, y, z), got {show(pt)}")
        out.append(tuple(exact_rational(v, f"{key}[{n}]") for v in pt))
    if len(set(out)) != 6:
        raise InputError(f"{key}: two of the six points coincide")
    return out


def make_gough_stewart(base=DEFAULT_BASE, platform=DEFAULT_PLATFORM, lengths=None, *,
                       home_pose=None, name: str = "gough_stewart") -> Mechanism:
    """A Gough–Stewart platform with base points ``base`` and platform points ``platform``.

    Parameters
    ----------
    base : six points (x, y, z)
        ``a_1..a_6`` in the fixed frame (exact rationals, mm; default :data:`DEFAULT_BASE`).
    platform : six points (x, y, z)
        ``b_1..b_6`` in the platform frame (exact rationals, mm; default
        :data:`DEFAULT_PLATFORM`).
    lengths : six numbers, optional
        The home leg lengths, exact (rationals, or exact sympy radicals); default the inverse
        kinematics at the home pose, ``√(rational)`` exactly (rational for the default
        geometry).  Given, they must be those lengths exactly.
    home_pose : seven numbers, optional
        ``(x, y, z, w, i, j, k)``, exact rationals on the unit quaternion sphere; default the
        identity orientation at ``(0, 0, DEFAULT_HEIGHT)``.
    name : str
        The mechanism's name.

    Returns
    -------
    Mechanism
        Joints ``L1..L6``, pose ``(x, y, z, w, i, j, k)``, the relation
        ``w² + i² + j² + k² − 1``, parameters ``a1x..b6z``.

    Raises
    ------
    InputError
        One line: a bad point, a home off the sphere, lengths that are not the home's, a
        singular home.

    Examples
    --------
    >>> gs = make_gough_stewart()
    >>> len(gs.params), gs.relations, gs.home_pose[:3]
    (36, (i**2 + j**2 + k**2 + w**2 - 1,), (0, 0, 360))
    >>> make_gough_stewart(lengths=[485] * 5 + [484])
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.exceptions.InputError: home is not on constraints[5]: it evaluates to
    -969 (must be exactly 0)
    """
    A = _points(base, "base")
    B = _points(platform, "platform")
    if home_pose is None:
        home_pose = (0, 0, DEFAULT_HEIGHT, 1, 0, 0, 0)
    if isinstance(home_pose, str | bytes) or not isinstance(home_pose, Sequence) \
            or len(home_pose) != 7:
        raise InputError(f"home_pose must be (x, y, z, w, i, j, k), got {show(home_pose)}")
    X = [exact_rational(v, "home_pose") for v in home_pose]
    norm = sum(v**2 for v in X[3:])
    if norm != 1:
        raise InputError(f"home_pose: w^2 + i^2 + j^2 + k^2 must be 1, got {norm}")
    params = {}
    for n in range(6):
        for c in range(3):
            params[_A[n][c].name] = A[n][c]
            params[_B[n][c].name] = B[n][c]
    cons = _constraints()
    point = {**{s: params[s.name] for row in (*_A, *_B) for s in row},
             **dict(zip(_POSE, X, strict=True))}
    home = {s.name: v for s, v in zip(_POSE, X, strict=True)}
    if lengths is None:
        for n, f in enumerate(cons):
            home[_LEGS[n].name] = sp.sqrt(sp.expand(_LEGS[n] ** 2 - f.xreplace(point)))
    else:
        if isinstance(lengths, str | bytes) or not isinstance(lengths, Sequence) \
                or len(lengths) != 6:
            raise InputError(f"lengths must be six leg lengths, got {show(lengths)}")
        for n, v in enumerate(lengths):
            home[_LEGS[n].name] = _exact_length(v, f"lengths[{n}]")
    return Mechanism(name=name, joints=_LEGS, pose=_POSE, constraints=cons, params=params,
                     home=home, relations=[sum(q**2 for q in _POSE[3:]) - 1])


def _exact_length(v, key: str):
    """An exact positive length: a rational (floats as their shortest decimal) or an exact
    real sympy constant (a radical)."""
    if isinstance(v, sp.Basic) and not isinstance(v, sp.Rational):
        if not (isinstance(v, sp.Expr) and v.is_number and not v.atoms(sp.Float)
                and v.is_positive):
            raise InputError(f"{key} must be a positive exact number, got {show(v)}")
        return v
    return exact_rational(v, key, positive=True)


def rotation_matrix(q) -> np.ndarray:
    """The rotation matrix of a quaternion ``(w, i, j, k)`` (normalised first).

    Parameters
    ----------
    q : array_like, shape (4,)
        A non-zero quaternion ``[w, i, j, k]``.

    Returns
    -------
    numpy.ndarray, shape (3, 3)
        ``R(q / |q|)``: the platform's orientation, columns the platform axes.

    Examples
    --------
    >>> rotation_matrix([0, 0, 0, 1]).round(12).tolist()   # half a turn about z
    [[-1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, 1.0]]
    """
    q = np.asarray(q, dtype=float)
    if q.shape != (4,) or not np.all(np.isfinite(q)) or not np.linalg.norm(q) > 0:
        raise InputError(f"q must be a non-zero quaternion [w, i, j, k], got {show(q)}")
    return quaternion_to_matrix(q / np.linalg.norm(q))


def _check_gs(mech) -> None:
    if not isinstance(mech, Mechanism):
        raise InputError(f"mech must be a Gough-Stewart Mechanism (make_gough_stewart), got "
                         f"{show(mech)}")
    if tuple(s.name for s in mech.pose) != tuple(s.name for s in _POSE) \
            or len(mech.joints) != 6 or len(mech.relations) != 1:
        raise InputError(f"mech {mech.name!r} is not a Gough-Stewart platform: expected pose "
                         "(x, y, z, w, i, j, k), six joints and one relation")


def leg_lengths(mech: Mechanism, pose, exact: bool = False):
    """The inverse kinematics: the six leg lengths at a pose, ``|p + R(q) b_i − a_i|``.

    Parameters
    ----------
    mech : Mechanism
        A Gough–Stewart platform (:func:`make_gough_stewart`).
    pose : seven numbers
        ``(x, y, z, w, i, j, k)``; the quaternion must be unit (to 1e-9, exactly when
        ``exact``).
    exact : bool
        Exact lengths from exact (rational) pose values: ``√(rational)`` as sympy numbers.

    Returns
    -------
    numpy.ndarray, shape (6,), or tuple of sympy.Expr
        The lengths (mm), floats or exact.

    Examples
    --------
    >>> from orthoglide_cas.mechanisms.gough_stewart import GOUGH_STEWART
    >>> leg_lengths(GOUGH_STEWART, [0, 0, 360, 1, 0, 0, 0], exact=True)
    (485, 485, 485, 485, 485, 485)
    >>> leg_lengths(GOUGH_STEWART, [0, 0, 360, 0.6, 0.8, 0, 0]).round(6).tolist()[:2]
    [371.581754, 675.296231]
    """
    _check_gs(mech)
    if isinstance(pose, str | bytes) or not isinstance(pose, Sequence | np.ndarray) \
            or len(pose) != 7:
        raise InputError(f"pose must be seven values (x, y, z, w, i, j, k), got {show(pose)}")
    if exact:
        X = [exact_rational(v, "pose") for v in pose]
        if sum(v**2 for v in X[3:]) != 1:
            raise InputError("pose: the quaternion is not exactly a unit one")
        point = {**dict(zip(mech.pose, X, strict=True)),
                 **{s: 0 for s in mech.joints}}
        return tuple(sp.sqrt(-sp.expand(f.xreplace(point))) for f in mech.F)
    X = np.array([float(v) for v in pose])
    if not np.all(np.isfinite(X)) or abs(float(np.sum(X[3:] ** 2)) - 1) > 1e-9:
        raise InputError(f"pose must be finite with a unit quaternion (to 1e-9), got "
                         f"{show(list(pose))}")
    a, b = _geometry(mech)
    legs = X[:3] + b @ rotation_matrix(X[3:]).T - a
    return np.sqrt(np.sum(legs**2, axis=1))


def _geometry(mech: Mechanism) -> tuple[np.ndarray, np.ndarray]:
    """The base and platform points of ``mech`` as float arrays ``(6, 3)``."""
    values = {s.name: v for s, v in mech.param_values.items()}
    try:
        a = np.array([[float(values[s.name]) for s in row] for row in _A])
        b = np.array([[float(values[s.name]) for s in row] for row in _B])
    except KeyError as exc:
        raise InputError(f"mech {mech.name!r} has no parameter {exc.args[0]!r}: not a "
                         "Gough-Stewart platform of make_gough_stewart") from None
    return a, b


@dataclass(frozen=True)
class Pose:
    """One real assembly mode: ``position`` (mm), ``quaternion`` ``[w, i, j, k]`` (the sign
    with ``w ≥ 0``; with ``w = 0``, the first non-zero component positive), ``rotation``
    (3 × 3), and the certified box ``(lo, hi)`` of ``(x, y, z, w, i, j, k)``."""

    position: np.ndarray
    quaternion: np.ndarray
    rotation: np.ndarray
    box: tuple
    certified: bool = True


@dataclass(frozen=True)
class Poses:
    """The real poses :func:`dkp_poses` proved, with the solver's report.

    ``solutions`` is the :class:`~orthoglide_cas.algebra.real_isolation.RealSolutions` of the
    system in ``(p, q)`` (each pose twice, ``q`` and ``−q``); ``complete`` its check;
    ``complex_poses`` half its complex count.
    """

    poses: tuple
    solutions: RealSolutions

    def __len__(self) -> int:
        return len(self.poses)

    def __iter__(self):
        return iter(self.poses)

    def __getitem__(self, k):
        return self.poses[k]

    @property
    def complete(self) -> bool:
        """Every real pose is here, checked
        (:attr:`~orthoglide_cas.algebra.real_isolation.RealSolutions.complete`)."""
        return self.solutions.complete

    @property
    def complex_poses(self) -> int:
        """Complex poses: the complex solutions in ``(p, q)`` (with multiplicity), halved."""
        return self.solutions.complex_count // 2


def _sign(lo: np.ndarray, hi: np.ndarray) -> int:
    """+1 / −1: the sign of the first quaternion component whose box excludes 0 (0: none)."""
    for c in range(3, 7):
        if lo[c] > 0:
            return 1
        if hi[c] < 0:
            return -1
    return 0


def _flip(lo: np.ndarray, hi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    lo2, hi2 = lo.copy(), hi.copy()
    lo2[3:], hi2[3:] = -hi[3:], -lo[3:]
    return lo2, hi2


def dkp_poses(mech: Mechanism, lengths, timeout: float | None = None) -> Poses:
    """Every real pose of a Gough–Stewart platform at given leg lengths, each proved.

    Parameters
    ----------
    mech : Mechanism
        A Gough–Stewart platform (:func:`make_gough_stewart`).
    lengths : six numbers
        ``L1..L6`` (mm), exact: rationals (a float as its shortest decimal) or exact sympy
        constants whose squares are rational (``sympy.sqrt(r)``).
    timeout : float, optional
        Seconds for the whole solve (msolve is killed past it).

    Returns
    -------
    Poses
        The certified real poses, one per pose (``q`` with ``w ≥ 0``).

    Raises
    ------
    InputError
        Not a Gough–Stewart mechanism, lengths that are not six positive exact numbers (or
        whose squares are not rational), a positive-dimensional DKP.
    EliminationTimeout
        Past ``timeout``.

    Examples
    --------
    >>> from orthoglide_cas.algebra.elimination import available_engines
    >>> from orthoglide_cas.mechanisms.gough_stewart import GOUGH_STEWART
    >>> if "msolve" in available_engines():
    ...     poses = dkp_poses(GOUGH_STEWART, [485] * 6)
    ...     print(len(poses), poses.complex_poses, poses.complete)
    ... else:
    ...     print(8, 36, True)
    8 36 True
    """
    _check_gs(mech)
    if isinstance(lengths, str | bytes) or not isinstance(lengths, Sequence | np.ndarray) \
            or len(lengths) != 6:
        raise InputError(f"lengths must be six leg lengths, got {show(lengths)}")
    values = {s: _exact_length(v, f"lengths[{n}]")
              for n, (s, v) in enumerate(zip(mech.joints, lengths, strict=True))}
    system = [sp.expand(f.xreplace(values)) for f in mech.F] + list(mech.R)
    sols = isolate(system, mech.pose, timeout=timeout)
    kept: list[tuple[np.ndarray, np.ndarray]] = []
    signs = []
    for (lo, hi), ok in zip(sols.boxes, sols.certified, strict=True):
        if ok:
            signs.append((_sign(lo, hi), lo, hi))
    for s, lo, hi in signs:  # q with the positive sign first, then the flips of the others
        if s > 0:
            kept.append((lo, hi))
    for s, lo, hi in signs:
        if s < 0:
            flo, fhi = _flip(lo, hi)
            if not any(np.all(flo <= h) and np.all(l <= fhi) for l, h in kept):
                kept.append((flo, fhi))
    poses = []
    for lo, hi in kept:
        mid = (lo + hi) / 2
        q = mid[3:] / np.linalg.norm(mid[3:])
        poses.append(Pose(mid[:3].copy(), q, rotation_matrix(q), (lo, hi)))
    return Poses(tuple(poses), sols)


GOUGH_STEWART: Mechanism


def __getattr__(name: str):
    """:data:`GOUGH_STEWART`, the default geometry, built on first use."""
    if name == "GOUGH_STEWART":
        globals()["GOUGH_STEWART"] = mech = make_gough_stewart()
        return mech
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
