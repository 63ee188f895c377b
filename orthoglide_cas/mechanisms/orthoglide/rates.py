"""The Orthoglide's Jacobians and rate maps in closed form, vectorised over samples.

Coordinate first, as :mod:`orthoglide_cas.mechanisms.orthoglide.closed`: the leg vectors
``v_i = X − ρ_i e_i``, ``A = ∂F/∂X`` (rows ``2 v_i``), the diagonal ``B = ∂F/∂ρ``, their
determinants, ``dX/dρ = −A⁻¹B`` and the joint velocities and accelerations, each refusing a
singular sample with a :class:`~orthoglide_cas.base.exceptions.SingularityError`.

Examples
--------
>>> float(det_a([0.0, 0.0, 0.0], [310.0, 310.0, 310.0])) == -8 * 310.0**3
True
"""

from __future__ import annotations

import math

import numpy as np

from orthoglide_cas.base.checks import coordinate_arrays, flag, where_sample
from orthoglide_cas.base.exceptions import InputError, SingularityError
from orthoglide_cas.mechanism import as_coords

__all__ = ["leg_vectors", "det3", "relative_det_a", "jacobian_a", "jacobian_b", "det_a",
           "det_b", "dx_drho", "joint_velocities", "joint_accelerations"]


def _finite_rates(values: np.ndarray, X: np.ndarray, what: str, why: str) -> np.ndarray:
    """``values`` if all finite, else the SingularityError of the first sample that is not."""
    if np.all(np.isfinite(values)):
        return values
    bad = ~np.isfinite(values).reshape((-1,) + values.shape[values.ndim - X.ndim + 1:])
    raise SingularityError(f"{what} is not representable as a float ({why}) "
                           f"{where_sample(X, bad.any(axis=0))}")



def leg_vectors(X, rho) -> np.ndarray:
    """Leg vectors ``v_i = X - rho_i e_i`` stacked as rows: shape (3, 3, ...).

    Parameters
    ----------
    X : array_like, shape (3,) or (3, n)
        Tool-centre position(s), mm.
    rho : array_like, shape (3,) or (3, n)
        Joint values, mm, on the same samples as ``X``.

    Returns
    -------
    numpy.ndarray
        ``v[i]`` the leg vector of joint i, shape (3, 3) or (3, 3, n), mm.

    Examples
    --------
    >>> leg_vectors(np.zeros(3), np.full(3, 310.0))[0].tolist()
    [-310.0, 0.0, 0.0]
    """
    X, rho = coordinate_arrays(3, X=X, rho=rho)
    legs = np.broadcast_to(X, (3,) + X.shape).copy()
    for i in range(3):
        legs[i, i] = X[i] - rho[i]
    return legs


def relative_det_a(X, rho) -> np.ndarray:
    """``det V / (|v1| |v2| |v3|)``: the sine-like volume of the three leg vectors, in [-1, 1].

    Its sign is the assembly mode's; near 0 the pose is near a parallel singularity, whatever
    the scale of X.

    Parameters
    ----------
    X : array_like, shape (3,) or (3, n)
        Tool-centre position(s), mm.
    rho : array_like, shape (3,) or (3, n)
        Joint values, mm, on the same samples as ``X``.

    Returns
    -------
    numpy.ndarray
        The relative volume, in [-1, 1], a scalar array or shape (n,).

    Examples
    --------
    >>> float(relative_det_a(np.zeros(3), np.full(3, 310.0)))
    -1.0
    """
    legs = leg_vectors(X, rho)
    norms = np.prod(np.linalg.norm(legs, axis=1), axis=0)
    if np.any(norms == 0):
        X = coordinate_arrays(3, X=X, rho=rho)[0]
        raise SingularityError(f"a leg vector X - rho_i e_i is zero {where_sample(X, norms == 0)}")
    return det3(legs) / norms


def jacobian_a(X, rho) -> np.ndarray:
    """A = ∂F/∂X, shape (3, 3) or (3, 3, n): row i is ``2 (X - rho_i e_i)``.

    Parameters
    ----------
    X : array_like, shape (3,) or (3, n)
        Tool-centre position(s) (x, y, z), mm.
    rho : array_like, shape (3,) or (3, n)
        Joint values (ρ1, ρ2, ρ3), mm, on the same samples as ``X``.

    Returns
    -------
    numpy.ndarray
        A, shape (3, 3) or (3, 3, n), mm.

    Examples
    --------
    >>> jacobian_a([0.0, 0.0, 0.0], [310.0, 310.0, 310.0])[0]
    array([-620.,    0.,    0.])
    """
    return 2.0 * leg_vectors(X, rho)


def jacobian_b(X, rho) -> np.ndarray:
    """B = ∂F/∂ρ, diagonal with ``B_ii = -2 (X_i - rho_i)``.

    Parameters
    ----------
    X : array_like, shape (3,) or (3, n)
        Tool-centre position(s) (x, y, z), mm.
    rho : array_like, shape (3,) or (3, n)
        Joint values (ρ1, ρ2, ρ3), mm, on the same samples as ``X``.

    Returns
    -------
    numpy.ndarray
        B, shape (3, 3) or (3, 3, n), mm.

    Examples
    --------
    >>> jacobian_b([0.0, 0.0, 0.0], [310.0, 310.0, 310.0]).diagonal().tolist()
    [620.0, 620.0, 620.0]
    """
    X, rho = coordinate_arrays(3, X=X, rho=rho)
    out = np.zeros((3, 3) + X.shape[1:])
    for i in range(3):
        out[i, i] = -2.0 * (X[i] - rho[i])
    return out


def det3(m) -> np.ndarray:
    """The determinant of 3×3 matrices stacked as ``m[i, j, ...]`` (vectorised cofactors).

    Parameters
    ----------
    m : array_like, shape (3, 3) or (3, 3, n)
        The matrices.

    Returns
    -------
    numpy.ndarray
        Their determinants, a scalar array or shape (n,).

    Examples
    --------
    >>> float(det3(np.diag([1.0, 2.0, 3.0])))
    6.0
    """
    m = as_coords(m, 3, "m", max_ndim=None)
    if m.ndim < 2 or m.shape[1] != 3:
        raise InputError(f"m must be 3x3 matrices stacked as m[i, j, ...], got shape {m.shape}")
    if np.max(np.abs(m), initial=0.0) > 1e100:
        raise InputError("m must have entries of magnitude at most 1e+100 (a float product of "
                         "three stays finite)")
    return (
        m[0, 0] * (m[1, 1] * m[2, 2] - m[1, 2] * m[2, 1])
        - m[0, 1] * (m[1, 0] * m[2, 2] - m[1, 2] * m[2, 0])
        + m[0, 2] * (m[1, 0] * m[2, 1] - m[1, 1] * m[2, 0])
    )


def det_a(X, rho) -> np.ndarray:
    """det(A); zero on parallel singularities.

    Parameters
    ----------
    X : array_like, shape (3,) or (3, n)
        Tool-centre position(s) (x, y, z), mm.
    rho : array_like, shape (3,) or (3, n)
        Joint values (ρ1, ρ2, ρ3), mm, on the same samples as ``X``.

    Returns
    -------
    numpy.ndarray
        det(A), a scalar array or shape (n,), mm³.

    Examples
    --------
    >>> float(det_a([0.0, 0.0, 0.0], [310.0, 310.0, 310.0])) == -8 * 310.0**3
    True
    """
    return det3(jacobian_a(X, rho))


def det_b(X, rho) -> np.ndarray:
    """det(B) = -8 prod(X_i - rho_i); zero on serial singularities.

    Parameters
    ----------
    X : array_like, shape (3,) or (3, n)
        Tool-centre position(s) (x, y, z), mm.
    rho : array_like, shape (3,) or (3, n)
        Joint values (ρ1, ρ2, ρ3), mm, on the same samples as ``X``.

    Returns
    -------
    numpy.ndarray
        det(B), a scalar array or shape (n,), mm³.

    Examples
    --------
    >>> float(det_b([0.0, 0.0, 0.0], [310.0, 310.0, 310.0])) == 8 * 310.0**3
    True
    """
    X, rho = coordinate_arrays(3, X=X, rho=rho)
    return -8.0 * np.prod(X - rho, axis=0)


def dx_drho(X, rho, check: bool = True) -> np.ndarray:
    """dX/dρ = -A⁻¹B, shape (3, 3) or (3, 3, n), in closed form (no matrix solve).

    Each sample is first scaled by a power of two to magnitude ~1 (exact; dX/dρ does not
    change), so tiny and huge configurations are as accurate as ordinary ones.
    With ``d_i = X_i - rho_i`` and the leg vectors ``v_i = X - rho_i e_i`` (the rows of A/2),
    ``A⁻¹`` has columns ``v_2×v_3, v_3×v_1, v_1×v_2`` over ``2 det V`` and ``B = diag(-2 d)``,
    so column j of dX/dρ is ``d_j (v_{j+1} × v_{j+2}) / det V``.  Written out::

        det V · dX/dρ = [[(d2 d3 - y z) d1,  y rho3 d2,         z rho2 d3       ],
                         [x rho3 d1,         (d1 d3 - x z) d2,  z rho1 d3       ],
                         [x rho2 d1,         y rho1 d2,         (d1 d2 - x y) d3]]

    Parameters
    ----------
    X : array_like, shape (3,) or (3, n)
        Tool-centre position(s) (x, y, z), mm.
    rho : array_like, shape (3,) or (3, n)
        Joint values (ρ1, ρ2, ρ3), mm, on the same samples as ``X``.
    check : bool, optional
        Raise :class:`~orthoglide_cas.base.exceptions.SingularityError` at a singular sample
        (default) instead of returning non-finite entries.

    Returns
    -------
    numpy.ndarray
        dX/dρ, shape (3, 3) or (3, 3, n), dimensionless (mm per mm).

    Raises
    ------
    InputError
        A coordinate that is not a finite real number; shapes that do not match; ``check``
        not a bool.
    SingularityError
        If ``check`` and det(A) = 0 at a sample, or so close to 0 that an entry is not
        representable as a float.  With ``check=False`` such entries are ±inf or NaN.

    Examples
    --------
    >>> dx_drho([0.0, 0.0, 0.0], [310.0, 310.0, 310.0]).round(12)
    array([[1., 0., 0.],
           [0., 1., 0.],
           [0., 0., 1.]])
    """
    check = flag(check, "check")
    X, rho = coordinate_arrays(3, max_abs=math.inf, X=X, rho=rho)
    # dX/drho is homogeneous of degree 0 in (X, rho): scale each sample by a power of two
    # (exact) to magnitude ~1, so that no product of three overflows or goes subnormal
    peak = np.maximum(np.abs(X).max(axis=0), np.abs(rho).max(axis=0))
    shift = np.where(peak > 0, np.frexp(peak)[1], 0)
    x, y, z = np.ldexp(X, -shift)
    r1, r2, r3 = np.ldexp(rho, -shift)
    d1, d2, d3 = x - r1, y - r2, z - r3
    c11, c22, c33 = d2 * d3 - y * z, d1 * d3 - x * z, d1 * d2 - x * y
    det = d1 * c11 + x * (y * r3 + z * r2)
    if check and np.any(det == 0):
        raise SingularityError(f"parallel singularity, det(A) = 0 {where_sample(X, det == 0)}")
    with np.errstate(all="ignore"):
        e1, e2, e3 = d1 / det, d2 / det, d3 / det
        out = np.array([
            [c11 * e1, y * r3 * e2, z * r2 * e3],
            [x * r3 * e1, c22 * e2, z * r1 * e3],
            [x * r2 * e1, y * r1 * e2, c33 * e3],
        ])
    if check:
        _finite_rates(out, X, "dX/drho", "det(A) too close to 0: near a parallel singularity")
    return out


def joint_velocities(X, rho, Xd) -> np.ndarray:
    """ρ̇ = -B⁻¹AẊ, i.e. ``rho_dot_i = (v_i · Ẋ) / (X_i - rho_i)``.

    Parameters
    ----------
    X : array_like, shape (3,) or (3, n)
        Tool-centre position(s) (x, y, z), mm.
    rho : array_like, shape (3,) or (3, n)
        Joint values (ρ1, ρ2, ρ3), mm, on the same samples as ``X``.
    Xd : array_like, shape (3,) or (3, n)
        Tool velocity Ẋ, mm/s.

    Returns
    -------
    numpy.ndarray
        Joint velocities ρ̇, shape (3,) or (3, n), mm/s.

    Raises
    ------
    InputError
        A coordinate that is not a finite real number, or of magnitude over 1e100; shapes
        that do not match.
    SingularityError
        If det(B) = 0 (a leg orthogonal to its actuator axis) at a sample, or so close to 0
        that a joint velocity is not representable as a float.

    Examples
    --------
    >>> joint_velocities([0.0, 0.0, 0.0], [310.0, 310.0, 310.0], [1.0, 2.0, 3.0])
    array([1., 2., 3.])
    """
    X, rho, Xd = coordinate_arrays(3, X=X, rho=rho, Xd=Xd)
    v = leg_vectors(X, rho)
    denom = X - rho
    if np.any(denom == 0):
        raise SingularityError("serial singularity, det(B) = 0 "
                               f"{where_sample(X, (denom == 0).any(0))}")
    with np.errstate(all="ignore"):
        out = np.einsum("ij...,j...->i...", v, Xd) / denom
    return _finite_rates(out, X, "a joint velocity", "X_i - rho_i too close to 0: near a "
                         "serial singularity")


def joint_accelerations(X, rho, Xd, rhod, Xdd) -> np.ndarray:
    """ρ̈ from ``d²F_i/dt² = 0``: ``(|Ẋ - ρ̇_i e_i|² + v_i · Ẍ) / (X_i - rho_i)``.

    Exact: it differentiates the velocity relation, no finite differences.

    Parameters
    ----------
    X : array_like, shape (3,) or (3, n)
        Tool-centre position(s) (x, y, z), mm.
    rho : array_like, shape (3,) or (3, n)
        Joint values (ρ1, ρ2, ρ3), mm, on the same samples as ``X``.
    Xd : array_like, shape (3,) or (3, n)
        Tool velocity Ẋ, mm/s.
    rhod : array_like, shape (3,) or (3, n)
        Joint velocities ρ̇ (:func:`joint_velocities`), mm/s.
    Xdd : array_like, shape (3,) or (3, n)
        Tool acceleration Ẍ, mm/s².

    Returns
    -------
    numpy.ndarray
        Joint accelerations ρ̈, shape (3,) or (3, n), mm/s².

    Raises
    ------
    InputError
        A coordinate that is not a finite real number, or of magnitude over 1e100; shapes
        that do not match.
    SingularityError
        If det(B) = 0 at a sample, or so close to 0 that an acceleration is not
        representable as a float.

    Examples
    --------
    >>> joint_accelerations([0.0, 0.0, 0.0], [310.0, 310.0, 310.0],
    ...                     [0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [1.0, 2.0, 3.0])
    array([1., 2., 3.])
    """
    X, rho, Xd, rhod, Xdd = coordinate_arrays(3, X=X, rho=rho, Xd=Xd, rhod=rhod, Xdd=Xdd)
    v = leg_vectors(X, rho)
    w = leg_vectors(Xd, rhod)  # Xd - rhod_i e_i
    denom = X - rho
    if np.any(denom == 0):
        raise SingularityError("serial singularity, det(B) = 0 "
                               f"{where_sample(X, (denom == 0).any(0))}")
    with np.errstate(all="ignore"):
        num = np.einsum("ij...,ij...->i...", w, w) + np.einsum("ij...,j...->i...", v, Xdd)
        out = num / denom
    return _finite_rates(out, X, "a joint acceleration", "X_i - rho_i too close to 0: near a "
                         "serial singularity")
