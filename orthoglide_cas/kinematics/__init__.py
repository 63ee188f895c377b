"""Numeric kinematics of the Orthoglide 3-axis, vectorised over samples.

Arrays are *coordinate first*: a pose is ``X`` of shape ``(3,)`` or ``(3, n)`` (rows x, y, z),
joints ``rho`` likewise, and a Jacobian has shape ``(3, 3)`` or ``(3, 3, n)``.  All lengths
in mm.  The formulas are those of :mod:`orthoglide_cas.mechanisms._orthoglide_symbolic`, written out
for numpy
(the tests compare both); the direct kinematics are evaluated from the derived expressions.
The formulas live in :mod:`orthoglide_cas.mechanisms._orthoglide_closed` and
:mod:`orthoglide_cas.mechanisms._orthoglide_rates` (re-exported here); :func:`ikp`,
:func:`ikp_all`, :func:`dkp` and :func:`dkp_all` also take any other mechanism, for
:mod:`orthoglide_cas.kinematics.solvers`.  :func:`rate_maps` gives a stage the rate maps of
any robot (these closed forms for the Orthoglide, a mechanism's methods otherwise).

Examples
--------
>>> import numpy as np
>>> X = np.array([10.0, -20.0, 30.0])
>>> rho = ikp(X)
>>> bool(np.allclose(dkp(rho), X))
True
"""

from __future__ import annotations

import numpy as np

from orthoglide_cas.kinematics.rates import Rates, rate_maps
from orthoglide_cas.mechanisms import _orthoglide_closed as _closed
from orthoglide_cas.mechanisms._orthoglide_closed import (
    DEFAULT_ASSEMBLY,
    DEFAULT_MODE,
    WORKING_MODES,
    check_assembly,
    mode_string,
    parse_mode,
    radicands,
)
from orthoglide_cas.mechanisms._orthoglide_rates import (
    det3,
    det_a,
    det_b,
    dx_drho,
    jacobian_a,
    jacobian_b,
    joint_accelerations,
    joint_velocities,
    leg_vectors,
    relative_det_a,
)
from orthoglide_cas.mechanisms.orthoglide import PROTOTYPE, Orthoglide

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
    "Rates",
    "rate_maps",
]

def _generic(robot):
    """The Mechanism when ``robot`` is not the Orthoglide (its closed forms below), else None,
    and the Orthoglide to use."""
    from orthoglide_cas.mechanisms.orthoglide import resolve

    if isinstance(robot, Orthoglide):
        return None, robot
    og, mech = resolve(robot)
    return (None, og) if og is not None else (mech, None)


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
    return _closed.ikp(X, mode, robot)


def ikp_all(X, robot: Orthoglide = PROTOTYPE) -> dict[str, np.ndarray]:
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
    return _closed.ikp_all(X, robot)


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
    return _closed.dkp(rho, assembly, robot)


def dkp_all(rho, robot: Orthoglide = PROTOTYPE) -> dict:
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
    return _closed.dkp_all(rho, robot)
