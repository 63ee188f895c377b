"""Numeric kinematics of the Orthoglide 3-axis, vectorised over samples.

Arrays are *coordinate first*: a pose is ``X`` of shape ``(3,)`` or ``(3, n)`` (rows x, y, z),
joints ``rho`` likewise, and a Jacobian has shape ``(3, 3)`` or ``(3, 3, n)``.  All lengths
in mm.  The formulas are those of :mod:`orthoglide_cas.mechanisms.orthoglide.symbolic`, written out
for numpy
(the tests compare both); the direct kinematics are evaluated from the derived expressions.
The formulas live in :mod:`orthoglide_cas.mechanisms.orthoglide.closed` and
:mod:`orthoglide_cas.mechanisms.orthoglide.rates` (re-exported here).  :func:`rate_maps` gives
a stage the rate maps of any robot (these closed forms for the Orthoglide, a mechanism's
methods otherwise).

:func:`ikp`, :func:`ikp_all`, :func:`dkp` and :func:`dkp_all` are the X-first fronts of the
robot-first :mod:`orthoglide_cas.kinematics.solvers` (``ikp(X, mode, robot)`` is
``solvers.ikp(robot, X, mode)``), through the layer's one route choice
(:func:`orthoglide_cas.kinematics.rates.ops`): any mechanism other than the Orthoglide goes to
the solvers; the Orthoglide (the default) keeps its closed forms called directly.  Those give
the solvers' numbers bit for bit, but not their errors and keys: outside the workspace a
:class:`~orthoglide_cas.base.exceptions.WorkspaceError` that names the violated inequality and
the point (the solvers': "no real inverse kinematics on branch '+++' at some sample"), a bad
mode or assembly refused as an :class:`~orthoglide_cas.base.exceptions.InputError` (the
solvers: a branch not found), :func:`ikp_all` raising where a point is outside (the solvers:
NaN, or no branch), :func:`dkp_all` keyed by the sign ``-1``/``+1`` (the solvers: ``"-"``/``"+"``),
and one working mode computed instead of all eight.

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

from orthoglide_cas.kinematics.rates import Rates, ops, rate_maps
from orthoglide_cas.mechanisms import ORTHOGLIDE
from orthoglide_cas.mechanisms.orthoglide import PROTOTYPE, Orthoglide, Robot  # noqa: F401
from orthoglide_cas.mechanisms.orthoglide.closed import (
    DEFAULT_ASSEMBLY,
    DEFAULT_MODE,
    WORKING_MODES,
    check_assembly,
    mode_string,
    parse_mode,
    radicands,
)
from orthoglide_cas.mechanisms.orthoglide.rates import (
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


def ikp(
    X, mode: tuple[int, int, int] | str | None = None, robot: Robot = ORTHOGLIDE
) -> np.ndarray:
    """Inverse kinematics ρ = γ(X) in one working mode (Eq. 3).

    Parameters
    ----------
    X : array_like, shape (3,) or (3, n)
        Tool centre point(s), mm.
    mode : sign tuple or string
        Working mode; the default ``+++`` is the paper's, ``rho_i = X_i + sqrt(...)``.
    robot : Orthoglide or Mechanism
        The Orthoglide (default: the paper's, l = 310 mm; a record or a mechanism with its
        equations: its closed form), or any other mechanism: then
        :func:`orthoglide_cas.kinematics.solvers.ikp` ``(robot, X, mode)`` (``mode`` its
        label, default the home's).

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
    o, og, mech = ops(robot)
    return o.ikp(og or mech, X, mode)


def ikp_all(X, robot: Robot = ORTHOGLIDE) -> dict[str, np.ndarray]:
    """All eight working modes, keyed by sign string.

    Parameters
    ----------
    X : array_like, shape (3,) or (3, n)
        Tool-centre position(s) (x, y, z), mm.
    robot : Orthoglide or Mechanism
        The Orthoglide (default: the paper's, l = 310 mm), or any other mechanism: then
        :func:`orthoglide_cas.kinematics.solvers.ikp_all` ``(robot, X)``.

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
    >>> from orthoglide_cas.mechanisms import LINEAR_DELTA
    >>> ikp_all([0.0, 0.0, 0.0], LINEAR_DELTA)["+++"].tolist()
    [200.0, 200.0, 200.0]
    """
    o, og, mech = ops(robot)
    return o.ikp_all(og or mech, X)


def dkp(rho, assembly: int | None = None, robot: Robot = ORTHOGLIDE) -> np.ndarray:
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
        The Orthoglide (default: the paper's, l = 310 mm), or any other mechanism: then
        :func:`orthoglide_cas.kinematics.solvers.dkp` ``(robot, rho, assembly)``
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
    o, og, mech = ops(robot)
    return o.dkp(og or mech, rho, assembly)


def dkp_all(rho, robot: Robot = ORTHOGLIDE) -> dict:
    """Both assembly modes, keyed by the sign of det(A).

    Parameters
    ----------
    rho : array_like, shape (3,) or (3, n)
        Joint values (ρ1, ρ2, ρ3), mm.
    robot : Orthoglide or Mechanism
        The Orthoglide (default: the paper's, l = 310 mm), or any other mechanism: then
        :func:`orthoglide_cas.kinematics.solvers.dkp_all` ``(robot, rho)``.

    Returns
    -------
    dict
        Sign of det(A) (``-1``, ``+1``) to the pose X, shape (3,) or (3, n), mm.

    Examples
    --------
    >>> sorted(dkp_all([310.0, 310.0, 310.0]))
    [-1, 1]

    Any other mechanism: :func:`orthoglide_cas.kinematics.solvers.dkp_all` (keyed by its labels).

    >>> from orthoglide_cas.mechanisms import LINEAR_DELTA
    >>> sorted(dkp_all([200.0, 200.0, 200.0], LINEAR_DELTA))
    ['+', '-']
    """
    o, og, mech = ops(robot)
    return o.dkp_all(og or mech, rho)
