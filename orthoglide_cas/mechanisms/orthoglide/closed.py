"""The Orthoglide's numeric closed forms, vectorised over samples.

Arrays are *coordinate first*: a pose is ``X`` of shape ``(3,)`` or ``(3, n)`` (rows x, y, z),
joints ``rho`` likewise, and a Jacobian has shape ``(3, 3)`` or ``(3, 3, n)``.  All lengths
in mm.  The formulas are those of :mod:`orthoglide_cas.mechanisms.orthoglide.symbolic`,
written out for numpy: the 8-mode IKP, the 2-solution DKP (its discriminant's sign decided
exactly where the floats cannot tell), the Jacobians, their determinants and the rate maps.
:mod:`orthoglide_cas.kinematics` re-exports them and dispatches any other mechanism to the
generic solvers; :data:`orthoglide_cas.mechanisms.ORTHOGLIDE` carries the IKP and DKP as its
closed forms.

Examples
--------
>>> X = np.array([10.0, -20.0, 30.0])
>>> bool(np.allclose(dkp(ikp(X)), X))
True
"""

from __future__ import annotations

import math
from fractions import Fraction
from itertools import product

import numpy as np
import sympy as sp

from orthoglide_cas.base.checks import coordinate_arrays, show, where_sample
from orthoglide_cas.base.exceptions import InputError, WorkspaceError
from orthoglide_cas.base.limits import MAX_LENGTH
from orthoglide_cas.base.numbers import finite_float
from orthoglide_cas.mechanisms.orthoglide._model import PROTOTYPE, Orthoglide, check_robot

__all__ = ["WORKING_MODES", "DEFAULT_MODE", "DEFAULT_ASSEMBLY", "parse_mode", "mode_string",
           "check_assembly", "ikp", "ikp_all", "dkp", "dkp_all", "radicands"]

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


def ikp(
    X, mode: tuple[int, int, int] | str | None = None, robot: Orthoglide = PROTOTYPE
) -> np.ndarray:
    """Inverse kinematics ρ = γ(X) in one working mode (Eq. 3).

    Parameters
    ----------
    X : array_like, shape (3,) or (3, n)
        Tool centre point(s), mm.
    mode : sign tuple or string
        Working mode; the default ``+++`` is the paper's, ``rho_i = X_i + sqrt(...)``.
    robot : Orthoglide
        The Orthoglide (its leg length).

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
    """
    signs = np.array(parse_mode(DEFAULT_MODE if mode is None else mode), dtype=float)
    X = _as_coords(X, "X")
    rad = radicands(X, check_robot(robot).l_float)
    bad = rad < 0
    if np.any(bad):
        rows = bad.any(axis=tuple(range(1, bad.ndim))) if bad.ndim > 1 else bad
        row = int(np.flatnonzero(rows)[0])
        pair = ["y^2 + z^2", "x^2 + z^2", "x^2 + y^2"][row]
        raise WorkspaceError(f"no real inverse kinematics: {pair} > l^2 "
                             f"{where_sample(X, bad[row])}")
    shape = (3,) + (1,) * (X.ndim - 1)
    return X + signs.reshape(shape) * np.sqrt(rad)


def ikp_all(X, robot: Orthoglide = PROTOTYPE) -> dict[str, np.ndarray]:
    """All eight working modes, keyed by sign string.

    Parameters
    ----------
    X : array_like, shape (3,) or (3, n)
        Tool-centre position(s) (x, y, z), mm.
    robot : Orthoglide
        The Orthoglide (default: the paper's, l = 310 mm).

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
    """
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


def dkp(rho, assembly: int | None = None, robot: Orthoglide = PROTOTYPE) -> np.ndarray:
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
    robot : Orthoglide
        The Orthoglide (its leg length).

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
    assembly = check_assembly(DEFAULT_ASSEMBLY if assembly is None else assembly)
    robot = check_robot(robot)
    rho = _as_coords(rho, "rho")
    two_zero = (rho == 0).sum(axis=0) >= 2
    if np.any(two_zero):
        raise InputError("rho has two zero joints: the direct kinematics has a circle of solutions "
                         f"{where_sample(rho, two_zero)}")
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
        raise WorkspaceError(f"no real direct kinematics (radicand < 0) {where_sample(rho, bad)}")
    if not (np.all(np.isfinite(X_minus)) and np.all(np.isfinite(X_plus))):
        where = where_sample(rho, ~(np.isfinite(X_minus) & np.isfinite(X_plus)).all(axis=0))
        raise WorkspaceError(f"no finite direct kinematics {where}")
    # det V = ρ1ρ2ρ3 (Σ X_i/ρ_i - 1) (the matrix determinant lemma on V = 1 Xᵀ - diag ρ),
    # which is ρ1ρ2ρ3 n (T n + 1)/2 = ∓ρ1ρ2ρ3 n √D / 2 on the two solutions: X_minus has the
    # sign of det(A) opposite to the product of the nonzero joints (a zero joint: the limit).
    product_sign = np.prod(np.where(rho == 0, 1.0, np.sign(rho)), axis=0)
    take_minus = product_sign == -assembly
    return np.where(take_minus, X_minus, X_plus)


def dkp_all(rho, robot: Orthoglide = PROTOTYPE) -> dict:
    """Both assembly modes, keyed by the sign of det(A).

    Parameters
    ----------
    rho : array_like, shape (3,) or (3, n)
        Joint values (ρ1, ρ2, ρ3), mm.
    robot : Orthoglide
        The Orthoglide (default: the paper's, l = 310 mm).

    Returns
    -------
    dict
        Sign of det(A) (``-1``, ``+1``) to the pose X, shape (3,) or (3, n), mm.

    Examples
    --------
    >>> sorted(dkp_all([310.0, 310.0, 310.0]))
    [-1, 1]
    """
    return {a: dkp(rho, a, robot) for a in (-1, 1)}
