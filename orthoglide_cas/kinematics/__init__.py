"""Numeric kinematics of the Orthoglide 3-axis, vectorised over samples.

Arrays are *coordinate first*: a pose is ``X`` of shape ``(3,)`` or ``(3, n)`` (rows x, y, z),
joints ``rho`` likewise, and a Jacobian has shape ``(3, 3)`` or ``(3, 3, n)``.  All lengths
in mm.  The formulas are those of :mod:`orthoglide_cas.mechanisms._orthoglide_symbolic`, written out
for numpy
(the tests compare both); the direct kinematics are evaluated from the derived expressions.

Examples
--------
>>> import numpy as np
>>> X = np.array([10.0, -20.0, 30.0])
>>> rho = ikp(X)
>>> bool(np.allclose(dkp(rho), X))
True
"""

from __future__ import annotations

import math
from fractions import Fraction
from itertools import product

import numpy as np
import sympy as sp

from orthoglide_cas.base.checks import coordinate_arrays, flag, show
from orthoglide_cas.base.exceptions import InputError, SingularityError, WorkspaceError
from orthoglide_cas.base.limits import MAX_LENGTH
from orthoglide_cas.base.numbers import finite_float
from orthoglide_cas.mechanism import as_coords
from orthoglide_cas.mechanisms._orthoglide_model import ORTHOGLIDE, Orthoglide, check_robot

__all__ = [
    "WORKING_MODES",
    "DEFAULT_MODE",
    "DEFAULT_ASSEMBLY",
    "parse_mode",
    "mode_string",
    "check_assembly",
    "ikp",
    "ikp_all",
    "dkp",
    "dkp_all",
    "radicands",
    "leg_vectors",
    "det3",
    "relative_det_a",
    "jacobian_a",
    "jacobian_b",
    "det_a",
    "det_b",
    "dx_drho",
    "joint_velocities",
    "joint_accelerations",
]

#: The eight working modes, as sign vectors; the first is the paper's.
WORKING_MODES: tuple[tuple[int, int, int], ...] = tuple(
    tuple(int(s) for s in signs) for signs in product((1, -1), repeat=3)
)
DEFAULT_MODE: tuple[int, int, int] = (1, 1, 1)
#: Sign of det(A) on the default assembly mode (that of the home pose X = 0).
DEFAULT_ASSEMBLY: int = -1


def parse_mode(mode: str | tuple[int, int, int] | list[int]) -> tuple[int, int, int]:
    """A working mode from a string of three signs (``"+-+"``) or a sign tuple.

    Parameters
    ----------
    mode : str or sequence of int
        Three signs, ``"+-+"``, or three values of ±1.

    Returns
    -------
    tuple of int
        The three signs as ±1.

    Examples
    --------
    >>> parse_mode("+-+")
    (1, -1, 1)
    >>> parse_mode("++")
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.exceptions.InputError: working mode must be three signs such as '+-+', got
    '++'
    >>> parse_mode((1.5, 1, 1))
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.exceptions.InputError: working mode must be three values of +1/-1, got
    (1.5, 1, 1)
    """
    if isinstance(mode, str):
        if len(mode) != 3 or any(c not in "+-" for c in mode):
            raise InputError(f"working mode must be three signs such as '+-+', got "
                             f"{show(mode)}")
        return tuple(1 if c == "+" else -1 for c in mode)  # type: ignore[return-value]
    try:
        values = tuple(mode)
    except TypeError:
        raise InputError(f"working mode must be three signs such as '+-+' or (1, -1, 1), got "
                         f"{show(mode)}") from None
    if len(values) != 3 or not all(
            isinstance(s, int | float | np.integer | np.floating)
            and not isinstance(s, bool | np.bool_) and s in (1, -1) for s in values):
        raise InputError(f"working mode must be three values of +1/-1, got {show(mode)}")
    return tuple(int(s) for s in values)  # type: ignore[return-value]


def mode_string(mode: tuple[int, int, int]) -> str:
    """``(1, -1, 1)`` → ``"+-+"``.

    Parameters
    ----------
    mode : tuple of int
        Three values of ±1.

    Returns
    -------
    str
        The signs as ``+`` and ``-``.

    Examples
    --------
    >>> mode_string((1, -1, -1))
    '+--'
    """
    return "".join("+" if s > 0 else "-" for s in mode)


def _as_coords(values, name: str) -> np.ndarray:
    """Finite real coordinates, 3 rows first (any magnitude: ikp and dkp say where a huge
    value is outside the workspace)."""
    return coordinate_arrays(3, max_abs=math.inf, **{name: values})[0]


def check_assembly(assembly, name: str = "assembly mode") -> int:
    """An assembly mode of the Orthoglide: the sign -1 or +1 (not a bool, not an array).

    Parameters
    ----------
    assembly : int
        The value to check.
    name : str
        The argument's name in the error message.

    Returns
    -------
    int
        ``-1`` or ``+1``.

    Examples
    --------
    >>> check_assembly(1.0)
    1
    >>> check_assembly(np.ones(2))
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.exceptions.InputError: assembly mode must be -1 or +1, got array([1., 1.])
    """
    if (isinstance(assembly, bool | np.bool_)
            or not isinstance(assembly, int | float | np.integer | np.floating)
            or assembly not in (-1, 1)):
        raise InputError(f"{name} must be -1 or +1, got {show(assembly)}")
    return int(assembly)


def _finite_rates(values: np.ndarray, X: np.ndarray, what: str, why: str) -> np.ndarray:
    """``values`` if all finite, else the SingularityError of the first sample that is not."""
    if np.all(np.isfinite(values)):
        return values
    bad = ~np.isfinite(values).reshape((-1,) + values.shape[values.ndim - X.ndim + 1:])
    raise SingularityError(f"{what} is not representable as a float ({why}) "
                           f"{_where(X, bad.any(axis=0))}")


def _where(arr: np.ndarray, mask: np.ndarray) -> str:
    """Describe the first sample where ``mask`` holds."""
    if arr.ndim == 1:
        return f"at {np.array2string(arr, precision=4)}"
    idx = int(np.flatnonzero(mask)[0])
    return f"at sample {idx} {np.array2string(arr[:, idx], precision=4)}"


def radicands(X, l: float) -> np.ndarray:
    """The three IKP radicands ``l² − X_j² − X_k²`` (j, k the other two axes), shape (3, ...).

    Negative where leg i cannot reach X: the workspace of every working mode is where all
    three are non-negative.  A radicand below the most negative float (a coordinate past
    ~1e154 mm) is that float, so the result is always finite; ``l`` is at most 1e6 mm.

    Parameters
    ----------
    X : array_like, shape (3,) or (3, n)
        Tool-centre position(s), mm.
    l : float
        Leg length, mm.

    Returns
    -------
    numpy.ndarray
        The radicands, shape (3,) or (3, n), mm².

    Examples
    --------
    >>> radicands([0.0, 0.0, 300.0], 310.0).tolist()
    [6100.0, 6100.0, 96100.0]
    """
    x, y, z = _as_coords(X, "X")
    l = finite_float(l, "leg length l", positive=True, maximum=MAX_LENGTH)
    with np.errstate(over="ignore", invalid="ignore"):
        rad = np.stack([l * l - y * y - z * z, l * l - x * x - z * z, l * l - x * x - y * y])
    # a coordinate past ~1e154 overflows the squares: the radicand is below the most negative
    # float, and saturates there (still negative: outside, said by the caller)
    return np.maximum(rad, -np.finfo(float).max)


def _generic(robot):
    """The Mechanism when ``robot`` is not the Orthoglide (its closed forms below), else None,
    and the Orthoglide to use."""
    from orthoglide_cas.kinematics.robots import resolve

    if isinstance(robot, Orthoglide):
        return None, robot
    og, mech = resolve(robot)
    return (None, og) if og is not None else (mech, None)


def ikp(
    X, mode: tuple[int, int, int] | str | None = None, robot: Orthoglide = ORTHOGLIDE
) -> np.ndarray:
    """Inverse kinematics ρ = γ(X) in one working mode (Eq. 3).

    Parameters
    ----------
    X : array_like, shape (3,) or (3, n)
        Tool centre point(s), mm.
    mode : sign tuple or string
        Working mode; the default ``+++`` is the paper's, ``rho_i = X_i + sqrt(...)``.
    robot : Orthoglide or Mechanism
        The Orthoglide (leg length), or any mechanism: then
        :func:`orthoglide_cas.kinematics.solvers.ikp` (``mode`` its label, default the home's).

    Returns
    -------
    numpy.ndarray
        Joint values, same shape as ``X``.

    Raises
    ------
    WorkspaceError
        If a point has no real solution (``X_j^2 + X_k^2 > l^2``).

    Examples
    --------
    >>> ikp([0.0, 0.0, 0.0])
    array([310., 310., 310.])
    >>> ikp([0.0, 0.0, 0.0], mode="-++")
    array([-310.,  310.,  310.])
    >>> ikp([300.0, 200.0, 0.0])
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.exceptions.WorkspaceError: no real inverse kinematics: x^2 + y^2 > l^2
    at [300. 200.   0.]
    >>> from orthoglide_cas.mechanisms import LINEAR_DELTA
    >>> ikp([0.0, 0.0, 0.0], robot=LINEAR_DELTA)
    array([200., 200., 200.])
    """
    mech, robot = _generic(robot)
    if mech is not None:
        from orthoglide_cas.kinematics import solvers

        return solvers.ikp(mech, X, mode)
    signs = np.array(parse_mode(DEFAULT_MODE if mode is None else mode), dtype=float)
    X = _as_coords(X, "X")
    rad = radicands(X, check_robot(robot).l_float)
    bad = rad < 0
    if np.any(bad):
        rows = bad.any(axis=tuple(range(1, bad.ndim))) if bad.ndim > 1 else bad
        row = int(np.flatnonzero(rows)[0])
        pair = ["y^2 + z^2", "x^2 + z^2", "x^2 + y^2"][row]
        raise WorkspaceError(f"no real inverse kinematics: {pair} > l^2 {_where(X, bad[row])}")
    shape = (3,) + (1,) * (X.ndim - 1)
    return X + signs.reshape(shape) * np.sqrt(rad)


def ikp_all(X, robot: Orthoglide = ORTHOGLIDE) -> dict[str, np.ndarray]:
    """All eight working modes, keyed by sign string.

    Parameters
    ----------
    X : array_like, shape (3,) or (3, n)
        Tool-centre position(s) (x, y, z), mm.
    robot : Orthoglide or Mechanism
        The Orthoglide (default: the paper's, l = 310 mm), or any mechanism.

    Returns
    -------
    dict of str to numpy.ndarray
        Working mode (``"+++"`` … ``"---"``, the sign of each ``X_i - rho_i``) to the joint
        values ρ, shape (3,) or (3, n), mm.

    Examples
    --------
    >>> sols = ikp_all([0.0, 0.0, 0.0])
    >>> len(sols), sols["---"].tolist()
    (8, [-310.0, -310.0, -310.0])

    Any other mechanism: :func:`orthoglide_cas.kinematics.solvers.ikp_all` (its real branches).
    """
    mech, robot = _generic(robot)
    if mech is not None:
        from orthoglide_cas.kinematics import solvers

        return solvers.ikp_all(mech, X)
    check_robot(robot)
    return {mode_string(m): ikp(X, m, robot) for m in WORKING_MODES}


def _dkp_discriminant_exact(rho: np.ndarray, l: sp.Rational) -> int:
    """The exact sign of ``D = 1/Σ(1/ρ_i²) - Σρ_i² + 4l²`` at one float ρ (all ρ_i ≠ 0)."""
    r = [Fraction(float(v)) for v in rho]
    length = Fraction(int(l.p), int(l.q))
    value = 1 / sum(1 / (v * v) for v in r) - sum(v * v for v in r) + 4 * length * length
    return (value > 0) - (value < 0)


def _dkp_both(rho: np.ndarray, l: sp.Rational) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Both real DKP solutions, scaled so that no intermediate overflows or underflows.

    Subtracting the constraints pairwise gives ``X_i = (S/ρ_i + ρ_i) / 2`` with
    ``S = |X|² - l²``, and ``S`` solves ``S² Σw_i²/4 + S/2 + Σρ_i²/4 - l² = 0`` (``w = 1/ρ``).
    With ``n = |w|``, ``ŵ = w/n`` and ``T = n S``::

        T = -1/n ± sqrt(D),   D = 1/n² - Σρ_i² + 4 l²,   X_i = (T ŵ_i + ρ_i) / 2.

    ``ŵ`` and ``1/n`` are formed from ``m w`` with ``m = min |ρ_i|`` (entries in [-1, 1]), so
    ρ of 1e-300 mm is as well conditioned as ρ of 300 mm.  A zero joint is the limit
    ``ŵ = e_i``, ``1/n = 0``.  Returns ``(X_minus, X_plus, D)``; ``D < 0``: no real solution.
    """
    absr = np.abs(rho)
    zero = rho == 0
    with np.errstate(divide="ignore", invalid="ignore", over="ignore", under="ignore"):
        m = np.where(zero, np.inf, absr).min(axis=0)
        mw = np.where(zero, 1.0, m / np.where(zero, 1.0, rho))
        mw = np.where(zero.any(axis=0), np.where(zero, 1.0, 0.0), mw)
        norm = np.sqrt((mw * mw).sum(axis=0))
        w_hat = mw / norm
        inv_n = np.where(zero.any(axis=0), 0.0, m / norm)
        lf = float(l)
        disc = inv_n * inv_n - (rho * rho).sum(axis=0) + 4.0 * lf * lf
        root = np.sqrt(np.maximum(disc, 0.0))
        # T- has no cancellation; T+ from the product of the roots, T- T+ = Σρ² - 4l²
        t_minus = -inv_n - root
        product = (rho * rho).sum(axis=0) - 4.0 * lf * lf
        t_plus = np.where(t_minus != 0, product / t_minus, 0.0)
        return (t_minus * w_hat + rho) / 2.0, (t_plus * w_hat + rho) / 2.0, disc


def dkp(rho, assembly: int | None = None, robot: Orthoglide = ORTHOGLIDE) -> np.ndarray:
    """Direct kinematics X = β(ρ) in one assembly mode.

    The two real solutions come from a scaled closed form (no overflow or underflow for any
    finite ρ, see ``_dkp_both``).  The one returned is the one whose det(A) has the sign
    ``assembly``, read exactly from ``det(A) = ∓4 ρ1ρ2ρ3 |w| √D`` (``w = 1/ρ``) on the two
    solutions, not from a float determinant.
    Whether a real solution exists is decided exactly where the float discriminant is too
    close to 0 (or too large) to tell.

    Parameters
    ----------
    rho : array_like, shape (3,) or (3, n)
        Joint values, mm.
    assembly : {-1, +1}
        Sign of det(A) on the branch.  ``-1`` (default) is the home-pose branch, the one
        reached from the paper's working mode near the isotropic pose.
    robot : Orthoglide or Mechanism
        The Orthoglide, or any mechanism: then :func:`orthoglide_cas.kinematics.solvers.dkp`
        (``assembly`` its label or ±1, default the home's).

    Returns
    -------
    numpy.ndarray
        The pose X, shape (3,) or (3, n), mm.

    Raises
    ------
    WorkspaceError
        If the joints admit no real assembly.
    InputError
        If two joints are zero (then the solutions form a circle, not two points).

    Examples
    --------
    >>> dkp([310.0, 310.0, 310.0]).round(9) + 0.0
    array([0., 0., 0.])
    >>> dkp([310.0, 310.0, 310.0], assembly=+1).round(6)
    array([206.666667, 206.666667, 206.666667])
    >>> dkp([1e-100, 1e-100, 1e-100]).round(6)     # tiny joints: legs through the origin
    array([-178.978583, -178.978583, -178.978583])
    """
    mech, robot = _generic(robot)
    if mech is not None:
        from orthoglide_cas.kinematics import solvers

        return solvers.dkp(mech, rho, assembly)
    assembly = check_assembly(DEFAULT_ASSEMBLY if assembly is None else assembly)
    robot = check_robot(robot)
    rho = _as_coords(rho, "rho")
    two_zero = (rho == 0).sum(axis=0) >= 2
    if np.any(two_zero):
        raise InputError("rho has two zero joints: the direct kinematics has a circle of solutions "
                         f"{_where(rho, two_zero)}")
    X_minus, X_plus, disc = _dkp_both(rho, robot.l)
    flat = rho.reshape(3, -1)
    d = np.atleast_1d(disc)
    with np.errstate(over="ignore"):
        scale = np.atleast_1d((rho * rho).sum(axis=0)) + 4.0 * robot.l_float**2
    unsure = ~np.isfinite(d) | (np.abs(d) <= 1e-9 * scale)
    sign = np.sign(np.nan_to_num(d, nan=-1.0))
    for k in np.flatnonzero(unsure):
        if np.any(flat[:, k] == 0):
            continue  # one zero joint: D = 4l² - Σρ², no cancellation issue in floats
        sign[k] = _dkp_discriminant_exact(flat[:, k], robot.l)
    if np.any(sign < 0):
        bad = (sign < 0).reshape(np.shape(disc))
        raise WorkspaceError(f"no real direct kinematics (radicand < 0) {_where(rho, bad)}")
    if not (np.all(np.isfinite(X_minus)) and np.all(np.isfinite(X_plus))):
        where = _where(rho, ~(np.isfinite(X_minus) & np.isfinite(X_plus)).all(axis=0))
        raise WorkspaceError(f"no finite direct kinematics {where}")
    # det V = ρ1ρ2ρ3 (Σ X_i/ρ_i - 1) (the matrix determinant lemma on V = 1 Xᵀ - diag ρ),
    # which is ρ1ρ2ρ3 n (T n + 1)/2 = ∓ρ1ρ2ρ3 n √D / 2 on the two solutions: X_minus has the
    # sign of det(A) opposite to the product of the nonzero joints (a zero joint: the limit).
    product_sign = np.prod(np.where(rho == 0, 1.0, np.sign(rho)), axis=0)
    take_minus = product_sign == -assembly
    return np.where(take_minus, X_minus, X_plus)


def dkp_all(rho, robot: Orthoglide = ORTHOGLIDE) -> dict:
    """Both assembly modes, keyed by the sign of det(A).

    Parameters
    ----------
    rho : array_like, shape (3,) or (3, n)
        Joint values (ρ1, ρ2, ρ3), mm.
    robot : Orthoglide or Mechanism
        The Orthoglide (default: the paper's, l = 310 mm), or any mechanism.

    Returns
    -------
    dict
        Sign of det(A) (``-1``, ``+1``) to the pose X, shape (3,) or (3, n), mm.

    Examples
    --------
    >>> sorted(dkp_all([310.0, 310.0, 310.0]))
    [-1, 1]

    Any other mechanism: :func:`orthoglide_cas.kinematics.solvers.dkp_all` (keyed by its labels).
    """
    mech, robot = _generic(robot)
    if mech is not None:
        from orthoglide_cas.kinematics import solvers

        return solvers.dkp_all(mech, rho)
    return {a: dkp(rho, a, robot) for a in (-1, 1)}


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
        raise SingularityError(f"a leg vector X - rho_i e_i is zero {_where(X, norms == 0)}")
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
        raise SingularityError(f"parallel singularity, det(A) = 0 {_where(X, det == 0)}")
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
        raise SingularityError(f"serial singularity, det(B) = 0 {_where(X, (denom == 0).any(0))}")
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
        raise SingularityError(f"serial singularity, det(B) = 0 {_where(X, (denom == 0).any(0))}")
    with np.errstate(all="ignore"):
        num = np.einsum("ij...,ij...->i...", w, w) + np.einsum("ij...,j...->i...", v, Xdd)
        out = num / denom
    return _finite_rates(out, X, "a joint acceleration", "X_i - rho_i too close to 0: near a "
                         "serial singularity")
