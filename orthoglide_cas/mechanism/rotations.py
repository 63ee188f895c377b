"""Rotations at the interface: unit quaternion, rotation vector, roll–pitch–yaw, 3×3 matrix.

Conventions (all angles in rad, all arrays *coordinate first* as everywhere in the package):

* a **quaternion** is ``(w, i, j, k)``, scalar *first* (SciPy's ``as_quat()`` is scalar
  last), shape ``(4,)`` or ``(4, ...)``; Hamilton product, ``i² = j² = k² = ijk = −1``; it
  rotates a vector actively, ``v' = q v q*``.  Every quaternion returned is **canonical**:
  of norm 1, ``w ≥ 0``, and when ``w == 0`` the first nonzero of ``(i, j, k)`` positive, so
  each rotation has exactly one quaternion.  A quaternion given must have a norm within
  :data:`UNIT_TOLERANCE` (1e-6) of 1; it is then normalised.
* a **rotation vector** is ``θ n`` (unit axis ``n``, angle θ), shape ``(3,)`` or
  ``(3, ...)``; those returned have ``θ ∈ [0, π]`` (at θ = π, the first nonzero component
  positive).
* **roll–pitch–yaw** is ``(roll, pitch, yaw)``, shape ``(3,)`` or ``(3, ...)``, the
  *extrinsic x-y-z* convention of robotics: roll about the fixed x axis, then pitch about the
  fixed y axis, then yaw about the fixed z axis, ``R = Rz(yaw) Ry(pitch) Rx(roll)`` (SciPy's
  ``Rotation.from_euler("xyz", ...)``, lower case).  Returned: ``roll, yaw ∈ (−π, π]``,
  ``pitch ∈ [−π/2, π/2]``.  At gimbal lock (``cos pitch ≤`` :data:`GIMBAL_TOLERANCE`, pitch =
  ±π/2) only ``roll ∓ yaw`` is defined: yaw is set to 0 and roll carries the rotation.
* a **rotation matrix** has shape ``(3, 3)`` or ``(3, 3, ...)``, maps platform (moving)
  coordinates to base (fixed) coordinates; one given must satisfy
  ``max |RᵀR − I| ≤`` :data:`ORTHOGONALITY_TOLERANCE` (1e-6) and ``det R > 0``.

Bad input (text, a wrong shape, NaN or ±inf, a complex value, a zero quaternion, a quaternion
far from unit, a matrix that is not a rotation) raises
:class:`~orthoglide_cas.base.exceptions.InputError` naming the argument; no NaN is returned.

For the exact stages, :func:`rotation_matrix_poly` writes the matrix of a quaternion as
quadratic sympy polynomials in ``w, i, j, k`` and :func:`unit_relation` the relation
``w² + i² + j² + k² − 1``: a pose with an orientation stays polynomial, as the
``(cos φ, sin φ)`` pairs of :mod:`orthoglide_cas.mechanism.angles` do in the plane.
:func:`angular_error` gives the rotation between a nominal and an actual orientation as a
rotation vector about the platform's own axes.

Examples
--------
>>> q = rpy_to_quaternion([0.0, 0.0, np.pi / 2])          # yaw 90°
>>> np.round(q, 6).tolist()
[0.707107, 0.0, 0.0, 0.707107]
>>> np.round(quaternion_to_matrix(q) @ [1.0, 0.0, 0.0], 12).tolist()   # x goes to y
[0.0, 1.0, 0.0]
>>> np.round(quaternion_to_rotvec(q), 6).tolist()
[0.0, 0.0, 1.570796]
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import sympy as sp

from orthoglide_cas.base.checks import as_coords, coordinate_arrays, show
from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.base.numbers import binary_fraction

__all__ = ["UNIT_TOLERANCE", "ORTHOGONALITY_TOLERANCE", "GIMBAL_TOLERANCE", "REPRESENTATIONS",
           "canonical_quaternion", "quaternion_to_matrix", "matrix_to_quaternion",
           "quaternion_to_rotvec", "rotvec_to_quaternion", "quaternion_to_rpy",
           "rpy_to_quaternion", "matrix_to_rpy", "rpy_to_matrix", "convert", "angular_error",
           "rotation_matrix_poly", "unit_relation"]

#: A quaternion given must have ``| |q| − 1 | ≤ UNIT_TOLERANCE``; it is then normalised.
UNIT_TOLERANCE = 1e-6
#: A rotation matrix given must have ``max |RᵀR − I| ≤ ORTHOGONALITY_TOLERANCE`` and det > 0.
ORTHOGONALITY_TOLERANCE = 1e-6
#: Gimbal lock of :func:`matrix_to_rpy`: ``cos(pitch) ≤ GIMBAL_TOLERANCE`` sets yaw to 0.
GIMBAL_TOLERANCE = 1e-12
#: The names :func:`convert` takes, with the number of coordinates of each.
REPRESENTATIONS = {"quaternion": 4, "matrix": 9, "rotvec": 3, "rpy": 3}

#: Below this norm of ``(i, j, k)`` the rotation vector's scale 2 atan2(n, w)/n is 2/w
#: (the next term, −2n²/(3w³), is under a double's rounding).
_SMALL = 1e-8


# ---- checked inputs -------------------------------------------------------------------------

def _quaternion(q, name: str) -> np.ndarray:
    """``q`` checked (finite, ``(4, ...)``, norm within UNIT_TOLERANCE of 1) and normalised."""
    (arr,) = coordinate_arrays(4, **{name: q})
    norm = np.hypot(np.hypot(arr[0], arr[1]), np.hypot(arr[2], arr[3]))
    if np.any(norm == 0):
        raise InputError(f"{name} must be a unit quaternion (w, i, j, k), got the zero "
                         f"quaternion")
    worst = float(np.max(np.abs(norm - 1.0)))
    if worst > UNIT_TOLERANCE:
        bad = float(np.ravel(norm)[np.argmax(np.abs(np.ravel(norm) - 1.0))])
        raise InputError(f"{name} must be a unit quaternion (w, i, j, k): its norm must be "
                         f"within {UNIT_TOLERANCE:g} of 1, got {bad:.9g}")
    return arr / norm


def _matrix(R, name: str) -> np.ndarray:
    """``R`` checked: finite, ``(3, 3, ...)``, orthogonal within the tolerance, det > 0."""
    arr = as_coords(R, 3, name, max_ndim=None)
    if arr.ndim < 2 or arr.shape[1] != 3:
        raise InputError(f"{name} must be a rotation matrix of shape (3, 3) or (3, 3, ...) "
                         f"(coordinates first), got shape {arr.shape}")
    peak = float(np.max(np.abs(arr)))
    if peak > 1.0 + ORTHOGONALITY_TOLERANCE:
        raise InputError(f"{name} must be a rotation matrix (entries at most 1 in magnitude), "
                         f"got an entry of magnitude {peak:g}")
    gram = np.einsum("ki...,kj...->ij...", arr, arr)
    off = float(np.max(np.abs(gram - np.eye(3).reshape((3, 3) + (1,) * (arr.ndim - 2)))))
    if off > ORTHOGONALITY_TOLERANCE:
        raise InputError(f"{name} must be a rotation matrix: max |RᵀR − I| must be at most "
                         f"{ORTHOGONALITY_TOLERANCE:g}, got {off:.3g}")
    det = np.moveaxis(arr.reshape(3, 3, -1), -1, 0)
    if np.any(np.linalg.det(det) <= 0):
        raise InputError(f"{name} must be a rotation matrix, got one of determinant −1 "
                         f"(a reflection)")
    return arr


def _vector(v, name: str) -> np.ndarray:
    (arr,) = coordinate_arrays(3, **{name: v})
    return arr


# ---- numeric kernels (checked, canonical arrays in; arrays out) ------------------------------

def _canonical(q: np.ndarray) -> np.ndarray:
    w, i, j, k = q
    first = np.where(i != 0, np.sign(i), np.where(j != 0, np.sign(j), np.sign(k)))
    flip = (w < 0) | ((w == 0) & (first < 0))
    return np.where(flip, -q, q) + 0.0  # + 0.0: no −0.0 in the result


def _product(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The Hamilton product ``a ⊗ b`` (rotation b first, then a)."""
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return np.stack([aw * bw - ax * bx - ay * by - az * bz,
                     aw * bx + ax * bw + ay * bz - az * by,
                     aw * by - ax * bz + ay * bw + az * bx,
                     aw * bz + ax * by - ay * bx + az * bw])


def _to_matrix(q: np.ndarray) -> np.ndarray:
    w, i, j, k = q
    return np.stack([
        np.stack([1 - 2 * (j * j + k * k), 2 * (i * j - k * w), 2 * (i * k + j * w)]),
        np.stack([2 * (i * j + k * w), 1 - 2 * (i * i + k * k), 2 * (j * k - i * w)]),
        np.stack([2 * (i * k - j * w), 2 * (j * k + i * w), 1 - 2 * (i * i + j * j)])])


def _from_matrix(R: np.ndarray) -> np.ndarray:
    """Shepperd's method: the largest of 4w², 4i², 4j², 4k² picks the well-conditioned row."""
    (r00, r01, r02), (r10, r11, r12), (r20, r21, r22) = R
    trace = r00 + r11 + r22
    rows = np.stack([  # row c is 4 q_c q, so its norm is 4 |q_c|
        np.stack([1 + trace, r21 - r12, r02 - r20, r10 - r01]),
        np.stack([r21 - r12, 1 + r00 - r11 - r22, r01 + r10, r02 + r20]),
        np.stack([r02 - r20, r01 + r10, 1 - r00 + r11 - r22, r12 + r21]),
        np.stack([r10 - r01, r02 + r20, r12 + r21, 1 - r00 - r11 + r22])])
    pick = np.argmax(np.stack([trace, r00, r11, r22]), axis=0)
    q = np.take_along_axis(rows, pick[None, None], axis=0)[0]
    return _canonical(q / np.sqrt(np.sum(q * q, axis=0)))


def _to_rotvec(q: np.ndarray) -> np.ndarray:
    w, v = q[0], q[1:]
    n = np.hypot(np.hypot(v[0], v[1]), v[2])
    with np.errstate(divide="ignore", invalid="ignore"):
        scale = np.where(n < _SMALL, 2.0 / np.maximum(w, 0.5), 2.0 * np.arctan2(n, w) / n)
    return scale * v + 0.0


def _from_rotvec(v: np.ndarray) -> np.ndarray:
    theta = np.hypot(np.hypot(v[0], v[1]), v[2])
    half = theta / 2
    # sin(θ/2)/θ = sinc(θ/(2π))/2, smooth at θ = 0
    return _canonical(np.concatenate([np.cos(half)[None], 0.5 * np.sinc(half / np.pi) * v]))


def _from_rpy(a: np.ndarray) -> np.ndarray:
    cr, cp, cy = np.cos(a / 2)
    sr, sp_, sy = np.sin(a / 2)
    return _canonical(np.stack([cr * cp * cy + sr * sp_ * sy, sr * cp * cy - cr * sp_ * sy,
                                cr * sp_ * cy + sr * cp * sy, cr * cp * sy - sr * sp_ * cy]))


def _rpy_matrix(a: np.ndarray) -> np.ndarray:
    cr, cp, cy = np.cos(a)
    sr, sp_, sy = np.sin(a)
    return np.stack([
        np.stack([cy * cp, cy * sp_ * sr - sy * cr, cy * sp_ * cr + sy * sr]),
        np.stack([sy * cp, sy * sp_ * sr + cy * cr, sy * sp_ * cr - cy * sr]),
        np.stack([-sp_, cp * sr, cp * cr])])


def _wrap(angle: np.ndarray) -> np.ndarray:
    """An atan2 result in (−π, π] (atan2 gives −π for a −0.0 sine)."""
    return np.where(angle <= -np.pi, angle + 2 * np.pi, angle) + 0.0


def _to_rpy(R: np.ndarray) -> np.ndarray:
    """Yaw from the first column, then ``M = Rz(−yaw) R = Ry(pitch) Rx(roll)`` gives pitch and
    roll exactly for that yaw: the matrix is reproduced to rounding even near gimbal lock."""
    r00, r10 = R[0, 0], R[1, 0]
    lock = np.hypot(r00, r10) <= GIMBAL_TOLERANCE
    yaw = np.where(lock, 0.0, np.arctan2(r10, r00))
    cy, sy = np.cos(yaw), np.sin(yaw)
    m00 = cy * r00 + sy * r10
    m11 = -sy * R[0, 1] + cy * R[1, 1]
    m12 = -sy * R[0, 2] + cy * R[1, 2]
    pitch = np.arctan2(-R[2, 0], np.abs(m00))
    roll = np.arctan2(-m12, m11)
    return np.stack([_wrap(roll), pitch + 0.0, _wrap(yaw)])


# ---- public conversions ----------------------------------------------------------------------

def canonical_quaternion(q) -> np.ndarray:
    """The canonical form of a unit quaternion: normalised, ``w ≥ 0`` (when ``w == 0``, the
    first nonzero of ``(i, j, k)`` positive).

    Parameters
    ----------
    q : array_like, shape (4,) or (4, ...)
        Quaternions ``(w, i, j, k)``, scalar first, of norm within :data:`UNIT_TOLERANCE`
        of 1.

    Returns
    -------
    numpy.ndarray, shape of ``q``
        The same rotations, one quaternion each (``q`` and ``−q`` give the same result).

    Raises
    ------
    InputError
        Naming ``q``: a wrong shape, a non-finite value, the zero quaternion, a norm farther
        than :data:`UNIT_TOLERANCE` from 1.

    Examples
    --------
    >>> canonical_quaternion([-1.0, 0.0, 0.0, 0.0]).tolist()
    [1.0, 0.0, 0.0, 0.0]
    >>> canonical_quaternion([0.0, 0.0, -0.6, 0.8]).tolist()
    [0.0, 0.0, 0.6, -0.8]
    >>> canonical_quaternion([0.0, 0.0, 0.0, 0.0])
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.exceptions.InputError: q must be a unit quaternion (w, i, j, k), got the
    zero quaternion
    """
    return _canonical(_quaternion(q, "q"))


def quaternion_to_matrix(q) -> np.ndarray:
    """The rotation matrix of a unit quaternion.

    Parameters
    ----------
    q : array_like, shape (4,) or (4, ...)
        Quaternions ``(w, i, j, k)``, scalar first, norm within :data:`UNIT_TOLERANCE` of 1.

    Returns
    -------
    numpy.ndarray, shape (3, 3) or (3, 3, ...)
        ``R`` with ``R[:, :, s] @ v`` the vector ``v`` (platform axes) rotated by sample ``s``.

    Raises
    ------
    InputError
        Naming ``q``, as :func:`canonical_quaternion`.

    Examples
    --------
    >>> R = quaternion_to_matrix([np.cos(0.5), np.sin(0.5), 0.0, 0.0])   # 1 rad about x
    >>> np.round(R, 6).tolist()
    [[1.0, 0.0, 0.0], [0.0, 0.540302, -0.841471], [0.0, 0.841471, 0.540302]]
    >>> quaternion_to_matrix(np.ones((4, 5)) / 2).shape
    (3, 3, 5)
    """
    return _to_matrix(_quaternion(q, "q"))


def matrix_to_quaternion(R) -> np.ndarray:
    """The canonical unit quaternion of a rotation matrix (Shepperd's method).

    Parameters
    ----------
    R : array_like, shape (3, 3) or (3, 3, ...)
        Rotation matrices, ``max |RᵀR − I| ≤`` :data:`ORTHOGONALITY_TOLERANCE`, ``det R > 0``.

    Returns
    -------
    numpy.ndarray, shape (4,) or (4, ...)
        Canonical quaternions ``(w, i, j, k)``.

    Raises
    ------
    InputError
        Naming ``R``: a wrong shape, a non-finite value, a matrix that is not orthogonal, a
        reflection.

    Examples
    --------
    >>> np.round(matrix_to_quaternion([[0, -1, 0], [1, 0, 0], [0, 0, 1]]), 6).tolist()
    [0.707107, 0.0, 0.0, 0.707107]
    >>> matrix_to_quaternion(-np.eye(3))
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.exceptions.InputError: R must be a rotation matrix, got one of
    determinant −1 (a reflection)
    """
    return _from_matrix(_matrix(R, "R"))


def quaternion_to_rotvec(q) -> np.ndarray:
    """The rotation vector ``θ n`` of a unit quaternion, angle ``θ ∈ [0, π]``.

    Parameters
    ----------
    q : array_like, shape (4,) or (4, ...)
        Quaternions ``(w, i, j, k)``, scalar first, norm within :data:`UNIT_TOLERANCE` of 1.

    Returns
    -------
    numpy.ndarray, shape (3,) or (3, ...)
        Axis times angle, rad; at θ = π the first nonzero component is positive.

    Raises
    ------
    InputError
        Naming ``q``, as :func:`canonical_quaternion`.

    Examples
    --------
    >>> np.round(quaternion_to_rotvec([0.0, 0.0, -1.0, 0.0]), 6).tolist()   # π about y
    [0.0, 3.141593, 0.0]
    """
    return _to_rotvec(_canonical(_quaternion(q, "q")))


def rotvec_to_quaternion(rotvec) -> np.ndarray:
    """The canonical unit quaternion of a rotation vector (any angle).

    Parameters
    ----------
    rotvec : array_like, shape (3,) or (3, ...)
        Axis times angle, rad, finite (magnitude at most 1e100).

    Returns
    -------
    numpy.ndarray, shape (4,) or (4, ...)
        Canonical quaternions ``(w, i, j, k)``.

    Raises
    ------
    InputError
        Naming ``rotvec``: a wrong shape, a non-finite value.

    Examples
    --------
    >>> np.round(rotvec_to_quaternion([0.0, 0.0, np.pi / 2]), 6).tolist()
    [0.707107, 0.0, 0.0, 0.707107]
    >>> rotvec_to_quaternion([0.0, 0.0, 3 * np.pi]).round(12).tolist()   # = π about z
    [0.0, 0.0, 0.0, 1.0]
    """
    return _from_rotvec(_vector(rotvec, "rotvec"))


def quaternion_to_rpy(q) -> np.ndarray:
    """Roll, pitch, yaw (extrinsic x-y-z, ``R = Rz(yaw) Ry(pitch) Rx(roll)``) of a quaternion.

    Parameters
    ----------
    q : array_like, shape (4,) or (4, ...)
        Quaternions ``(w, i, j, k)``, scalar first, norm within :data:`UNIT_TOLERANCE` of 1.

    Returns
    -------
    numpy.ndarray, shape (3,) or (3, ...)
        ``(roll, pitch, yaw)`` in rad, as :func:`matrix_to_rpy` (yaw 0 at gimbal lock).

    Raises
    ------
    InputError
        Naming ``q``, as :func:`canonical_quaternion`.

    Examples
    --------
    >>> np.round(quaternion_to_rpy(rpy_to_quaternion([0.1, -0.2, 0.3])), 12).tolist()
    [0.1, -0.2, 0.3]
    """
    return _to_rpy(_to_matrix(_quaternion(q, "q")))


def rpy_to_quaternion(rpy) -> np.ndarray:
    """The canonical quaternion of roll, pitch, yaw (extrinsic x-y-z).

    Parameters
    ----------
    rpy : array_like, shape (3,) or (3, ...)
        ``(roll, pitch, yaw)`` in rad, ``R = Rz(yaw) Ry(pitch) Rx(roll)``; any finite values
        (magnitude at most 1e100).

    Returns
    -------
    numpy.ndarray, shape (4,) or (4, ...)
        Canonical quaternions ``(w, i, j, k)``.

    Raises
    ------
    InputError
        Naming ``rpy``: a wrong shape, a non-finite value.

    Examples
    --------
    >>> np.round(rpy_to_quaternion([np.pi, 0.0, 0.0]), 12).tolist()
    [0.0, 1.0, 0.0, 0.0]
    """
    return _from_rpy(_vector(rpy, "rpy"))


def matrix_to_rpy(R) -> np.ndarray:
    """Roll, pitch, yaw (extrinsic x-y-z) of a rotation matrix.

    Parameters
    ----------
    R : array_like, shape (3, 3) or (3, 3, ...)
        Rotation matrices, as :func:`matrix_to_quaternion` takes them.

    Returns
    -------
    numpy.ndarray, shape (3,) or (3, ...)
        ``(roll, pitch, yaw)`` in rad with ``R = Rz(yaw) Ry(pitch) Rx(roll)``, roll and yaw in
        ``(−π, π]``, pitch in ``[−π/2, π/2]``.  At gimbal lock (``cos pitch ≤``
        :data:`GIMBAL_TOLERANCE`) yaw is 0 and roll carries the rotation about the locked
        axis; the matrix is reproduced to rounding everywhere.

    Raises
    ------
    InputError
        Naming ``R``, as :func:`matrix_to_quaternion`.

    Examples
    --------
    >>> np.round(matrix_to_rpy(rpy_to_matrix([0.4, np.pi / 2, 0.3])), 12).tolist()  # lock
    [0.1, 1.570796326795, 0.0]
    """
    return _to_rpy(_matrix(R, "R"))


def rpy_to_matrix(rpy) -> np.ndarray:
    """The rotation matrix ``Rz(yaw) Ry(pitch) Rx(roll)`` of roll, pitch, yaw.

    Parameters
    ----------
    rpy : array_like, shape (3,) or (3, ...)
        ``(roll, pitch, yaw)`` in rad, finite (magnitude at most 1e100).

    Returns
    -------
    numpy.ndarray, shape (3, 3) or (3, 3, ...)
        The rotation matrices.

    Raises
    ------
    InputError
        Naming ``rpy``: a wrong shape, a non-finite value.

    Examples
    --------
    >>> np.round(rpy_to_matrix([0.0, np.pi / 2, 0.0]), 12).tolist()   # 90° about y
    [[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]]
    """
    return _rpy_matrix(_vector(rpy, "rpy"))


def convert(value, source: str, target: str) -> np.ndarray:
    """Any representation to any other: ``"quaternion"``, ``"matrix"``, ``"rotvec"``, ``"rpy"``.

    Parameters
    ----------
    value : array_like
        Rotations in the ``source`` representation, coordinates first (see the module doc).
    source, target : str
        One of :data:`REPRESENTATIONS` each.

    Returns
    -------
    numpy.ndarray
        The same rotations in the ``target`` representation (canonical quaternions, rotation
        vectors of angle in [0, π], roll–pitch–yaw as :func:`matrix_to_rpy`).

    Raises
    ------
    InputError
        Naming ``source`` or ``target`` for an unknown name, or the representation's argument
        name (``q``, ``R``, ``rotvec``, ``rpy``) for a bad ``value``.

    Examples
    --------
    >>> np.round(convert([0.0, 0.0, np.pi / 2], "rotvec", "rpy"), 6).tolist()
    [0.0, 0.0, 1.570796]
    >>> convert([1, 0, 0, 0], "quaternion", "euler")
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.exceptions.InputError: target must be one of 'quaternion', 'matrix',
    'rotvec', 'rpy', got 'euler'
    """
    names = ", ".join(repr(n) for n in REPRESENTATIONS)
    for arg, name in (("source", source), ("target", target)):
        if not isinstance(name, str) or name not in REPRESENTATIONS:
            raise InputError(f"{arg} must be one of {names}, got {show(name)}")
    if source == target == "rpy":
        return _to_rpy(_rpy_matrix(_vector(value, "rpy")))
    if source == "matrix" and target == "rpy":
        return matrix_to_rpy(value)
    if source == "rpy" and target == "matrix":
        return rpy_to_matrix(value)
    q = {"quaternion": canonical_quaternion, "matrix": matrix_to_quaternion,
         "rotvec": rotvec_to_quaternion, "rpy": rpy_to_quaternion}[source](value)
    return {"quaternion": lambda x: x, "matrix": _to_matrix, "rotvec": _to_rotvec,
            "rpy": lambda x: _to_rpy(_to_matrix(x))}[target](q)


def angular_error(q_nominal, q_actual) -> np.ndarray:
    """The rotation from a nominal to an actual orientation, as a rotation vector about the
    platform's (moving) axes.

    ``δ = rotvec(q_nominal* ⊗ q_actual)``, i.e. ``R_actual = R_nominal · exp([δ]×)``: for a
    small error, ``δ`` is the first-order rotation (rad) about the nominal platform's x, y, z
    axes.  It is exact for any size (angle in [0, π], the shorter way round), does not depend on
    the sign of either quaternion, and is accurate to rounding for tiny errors (no ``arccos``).
    SciPy: ``(Ra.inv() * Rb).as_rotvec()`` with ``Ra`` nominal and ``Rb`` actual.

    Parameters
    ----------
    q_nominal, q_actual : array_like, shape (4,) or (4, ...)
        Unit quaternions ``(w, i, j, k)``, scalar first (norm within :data:`UNIT_TOLERANCE`
        of 1); their sample axes broadcast.

    Returns
    -------
    numpy.ndarray, shape (3,) or (3, ...)
        ``δ`` in rad, platform axes.

    Raises
    ------
    InputError
        Naming ``q_nominal`` or ``q_actual``: a wrong shape, a non-finite value, the zero
        quaternion, a norm farther than :data:`UNIT_TOLERANCE` from 1, samples that do not
        broadcast.

    Examples
    --------
    >>> nominal = rpy_to_quaternion([0.0, 0.0, np.pi / 2])          # platform x along base y
    >>> actual = rpy_to_quaternion([0.0, 0.0, np.pi / 2 + 1e-3])    # 1 mrad more about z
    >>> np.round(angular_error(nominal, actual), 12).tolist()
    [0.0, 0.0, 0.001]
    >>> tilted = rpy_to_quaternion([1e-3, 0.0, np.pi / 2])         # 1 mrad about base x ...
    >>> np.round(angular_error(nominal, tilted), 9).tolist()        # ... is platform −y
    [0.0, -0.001, 0.0]
    """
    nom, act = coordinate_arrays(4, q_nominal=q_nominal, q_actual=q_actual)
    nom, act = _quaternion(nom, "q_nominal"), _quaternion(act, "q_actual")
    conj = nom * np.array([1.0, -1.0, -1.0, -1.0]).reshape((4,) + (1,) * (nom.ndim - 1))
    return _to_rotvec(_canonical(_product(conj, act)))


# ---- exact forms -----------------------------------------------------------------------------

def _exact(value, name: str) -> sp.Expr:
    if isinstance(value, bool | np.bool_) or isinstance(value, str | bytes):
        raise InputError(f"{name} must be a sympy expression or an exact number, got "
                         f"{show(value)}")
    if isinstance(value, sp.Expr):
        if value.has(sp.nan, sp.oo, -sp.oo, sp.zoo):
            raise InputError(f"{name} must be finite, got {show(value)}")
        return value
    if isinstance(value, float | np.floating) and not np.isfinite(value):
        raise InputError(f"{name} must be finite, got {show(value)}")
    if isinstance(value, int | np.integer | Fraction | float | np.floating):
        frac = binary_fraction(int(value) if isinstance(value, np.integer) else value)
        return sp.Rational(frac.numerator, frac.denominator)
    raise InputError(f"{name} must be a sympy expression or an exact number, got "
                     f"{show(value)} (a {type(value).__name__})")


def rotation_matrix_poly(w, i, j, k, homogeneous: bool = True) -> sp.Matrix:
    """The rotation matrix of the quaternion ``(w, i, j, k)`` as quadratic sympy polynomials.

    With ``homogeneous=True`` (default) every entry is a quadratic form, the diagonal
    ``w² + i² − j² − k²``…: ``R(q) = |q|² R(q/|q|)``, so ``R Rᵀ = |q|⁴ I`` and
    ``det R = |q|⁶`` hold identically, for any ``q``.  With ``homogeneous=False`` the diagonal
    is ``1 − 2(j² + k²)``…, the usual unit-quaternion form (:func:`quaternion_to_matrix`).
    The two agree modulo :func:`unit_relation`; a constraint built on either needs that
    relation among the pose variables.

    Parameters
    ----------
    w, i, j, k : sympy.Expr or exact number
        The quaternion, scalar first: usually real symbols (a float is taken as its exact
        binary value).
    homogeneous : bool, optional
        Which of the two forms (default True).

    Returns
    -------
    sympy.Matrix
        3×3, expanded polynomials of degree 2 in ``w, i, j, k``.

    Raises
    ------
    InputError
        Naming the argument: text, a bool, NaN or an infinity, anything else that is not a
        number or a sympy expression; ``homogeneous`` not a bool.

    Examples
    --------
    >>> w, i, j, k = sp.symbols("w i j k", real=True)
    >>> R = rotation_matrix_poly(w, i, j, k)
    >>> R[0, :]
    Matrix([[i**2 - j**2 - k**2 + w**2, 2*i*j - 2*k*w, 2*i*k + 2*j*w]])
    >>> sp.expand((R * R.T)[0, 0] - (w**2 + i**2 + j**2 + k**2)**2)
    0
    >>> rotation_matrix_poly(w, i, j, k, homogeneous=False)[2, 2]
    -2*i**2 - 2*j**2 + 1
    """
    if not isinstance(homogeneous, bool | np.bool_):
        raise InputError(f"homogeneous must be True or False, got {show(homogeneous)}")
    w, i, j, k = (_exact(v, n) for v, n in ((w, "w"), (i, "i"), (j, "j"), (k, "k")))
    if homogeneous:
        diag = (w**2 + i**2 - j**2 - k**2, w**2 - i**2 + j**2 - k**2, w**2 - i**2 - j**2 + k**2)
    else:
        diag = (1 - 2 * (j**2 + k**2), 1 - 2 * (i**2 + k**2), 1 - 2 * (i**2 + j**2))
    R = sp.Matrix([[diag[0], 2 * (i * j - k * w), 2 * (i * k + j * w)],
                   [2 * (i * j + k * w), diag[1], 2 * (j * k - i * w)],
                   [2 * (i * k - j * w), 2 * (j * k + i * w), diag[2]]])
    return R.applyfunc(sp.expand)


def unit_relation(w, i, j, k) -> sp.Expr:
    """The unit relation ``w² + i² + j² + k² − 1`` of a quaternion, for a mechanism's relations.

    Parameters
    ----------
    w, i, j, k : sympy.Expr or exact number
        The quaternion, scalar first.

    Returns
    -------
    sympy.Expr
        The expanded polynomial, zero exactly on unit quaternions.

    Raises
    ------
    InputError
        Naming the argument, as :func:`rotation_matrix_poly`.

    Examples
    --------
    >>> w, i, j, k = sp.symbols("w i j k", real=True)
    >>> unit_relation(w, i, j, k)
    i**2 + j**2 + k**2 + w**2 - 1
    >>> unit_relation(sp.Rational(1, 2), sp.Rational(1, 2), sp.Rational(1, 2), sp.Rational(1, 2))
    0
    """
    w, i, j, k = (_exact(v, n) for v, n in ((w, "w"), (i, "i"), (j, "j"), (k, "k")))
    return sp.expand(w**2 + i**2 + j**2 + k**2 - 1)
