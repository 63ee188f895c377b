"""Point certificates: a Krawczyk box around each numeric IKP or DKP solution.

:func:`certify_ikp` and :func:`certify_dkp` prove that a box around each float solution holds
exactly one solution of ``F(ρ, X) = 0`` of the requested working / assembly mode, with the
shared Krawczyk operator on ``arb_mat`` (:func:`orthoglide_cas.algebra.krawczyk.krawczyk`); the
results are :class:`PointCertificates`.
"""

from __future__ import annotations

import math

import numpy as np
from flint import arb, arb_mat

from orthoglide_cas import kinematics as kin
from orthoglide_cas.algebra.balls import to_arb
from orthoglide_cas.algebra.krawczyk import box_radius, krawczyk, preconditioner
from orthoglide_cas.base.checks import coordinate_arrays
from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.certify._geometry import _det_a, _legs
from orthoglide_cas.certify._point_certificates import PointCertificates
from orthoglide_cas.certify._route import route
from orthoglide_cas.mechanisms.orthoglide import PROTOTYPE, check_robot


def _as_balls(values, name: str) -> list[list[arb]]:
    """(3, n) floats or a list of ball triples → n triples of arb."""
    if isinstance(values, list | tuple) and values and isinstance(values[0], list | tuple) \
            and values[0] and isinstance(values[0][0], arb):
        return [list(v) for v in values]
    arr = coordinate_arrays(3, max_abs=math.inf, **{name: values})[0].reshape(3, -1)
    return [[arb(float(v)) for v in arr[:, n]] for n in range(arr.shape[1])]


_NAN3 = (np.full(3, np.nan), np.full(3, np.nan))


def _krawczyk_ikp(Xb: list[arb], y: np.ndarray, mode, l2: arb, scale: float):
    """The IKP as one 3-D Krawczyk test: ``(ρ_i - X_i)² = P_i`` with a diagonal Jacobian."""
    P, deriv = [], []
    for i in range(3):
        j, k = [m for m in range(3) if m != i]
        P.append(l2 - Xb[j] * Xb[j] - Xb[k] * Xb[k])  # (rho_i - X_i)^2 = P_i
        if P[i] < 0:
            return "disproved", *_NAN3
        deriv.append(2.0 * (float(y[i]) - float(Xb[i].mid())))
        if deriv[i] == 0 or not math.isfinite(deriv[i]):
            return "undecided", *_NAN3
    C = np.diag([1.0 / d for d in deriv])

    def F(Y):
        return [(Y[i] - Xb[i]) * (Y[i] - Xb[i]) - P[i] for i in range(3)]

    def J(Y):
        return arb_mat([[2 * (Y[i] - Xb[i]) if i == j else 0 for j in range(3)]
                        for i in range(3)])

    f0 = F([arb(float(v)) for v in y])
    radius = [box_radius(C[i, i] * float(f0[i].mid()), scale) for i in range(3)]
    test = krawczyk(F, J, y, radius, C, f0=f0)
    if test.status != "proved":
        return test.status, test.lower, test.upper
    sides = [test.box[i] - Xb[i] for i in range(3)]
    right_mode = all(s > 0 if m > 0 else s < 0 for s, m in zip(sides, mode, strict=True))
    return ("proved" if right_mode else "undecided"), test.lower, test.upper


def certify_ikp(X, rho=None, mode=None, robot=PROTOTYPE) -> PointCertificates:
    """Krawczyk certificates for the inverse kinematics at each pose.

    Parameters
    ----------
    X : array_like (3,) or (3, n), or a list of ``arb`` triples
        Poses (floats are exact binary numbers; balls mean "for every X in the ball").
    rho : array_like or None
        The numeric solutions to certify; ``None`` computes them with
        :func:`orthoglide_cas.kinematics.ikp`.
    mode : working mode the solution must belong to (sign of ``rho_i - X_i``; default
        ``+++``; for another mechanism its IKP label, default the home's).
    robot : Orthoglide or Mechanism
        Any other mechanism than the Orthoglide goes through the generic solvers
        (:func:`~._mechanism.certify_mechanism_ikp`: ``X`` one value per pose coordinate).

    Returns
    -------
    PointCertificates
        Per pose: ``proved``, ``disproved`` or ``undecided``, with the certified box of the
        joints and the solution it contains.

    Examples
    --------
    >>> cert = certify_ikp(np.array([[10.0, 250.0], [-20.0, 0.0], [30.0, 0.0]]))
    >>> cert.status.tolist()
    ['proved', 'proved']
    >>> certify_ikp([0.0, 0.0, 0.0], rho=[310.0, 310.0, 311.0]).status.tolist()
    ['disproved']
    """
    og, generic = route(robot, "ikp")
    if generic is not None:
        return generic(X, rho, mode)
    robot = og
    mode = kin.parse_mode("+++" if mode is None else mode)
    return _certify_points("ikp", X, rho, ("X", "poses", "rho"),
                           lambda mids: kin.ikp(mids, mode, robot), _krawczyk_ikp, mode, robot)


def _certify_points(kind, given, guess, names, solve, prove, branch, robot):
    """Krawczyk at every sample: ``given`` balls, ``guess`` floats (solved when None)."""
    given_name, what, guess_name = names
    check_robot(robot)
    balls = _as_balls(given, given_name)
    if guess is None:
        mids = np.array([[float(b.mid()) for b in triple] for triple in balls]).T
        guess = solve(mids)
    guess = coordinate_arrays(3, max_abs=math.inf, **{guess_name: guess})[0].reshape(3, -1)
    if guess.shape[1] != len(balls):
        raise InputError(f"{given_name} has {len(balls)} {what} but {guess_name} has "
                         f"{guess.shape[1]}")
    length = to_arb(robot.l)
    l2, scale = length * length, robot.l_float
    n = len(balls)
    status = np.empty(n, dtype=object)
    lo, hi = np.empty((3, n)), np.empty((3, n))
    for idx in range(n):
        status[idx], lo[:, idx], hi[:, idx] = prove(balls[idx], guess[:, idx], branch, l2,
                                                    scale)
    return PointCertificates(kind, status.astype(str), lo, hi, guess)


def _krawczyk_dkp(rb: list[arb], y: np.ndarray, assembly: int, l2: arb, scale: float):
    """The DKP as one 3-D Krawczyk test on ``|v_i|² = l²``, then the sign of det(A)."""

    def F(P):
        return [v[0] * v[0] + v[1] * v[1] + v[2] * v[2] - l2 for v in _legs(P, rb)]

    def J(P):
        return arb_mat([[2 * e for e in row] for row in _legs(P, rb)])

    C = preconditioner(kin.jacobian_a(y, [float(b.mid()) for b in rb]))
    if C is None:
        return "undecided", *_NAN3
    f0 = F([arb(float(v)) for v in y])
    step = C @ np.array([float(v.mid()) for v in f0])
    test = krawczyk(F, J, y, box_radius(float(np.max(np.abs(step))), scale), C, f0=f0)
    if test.status != "proved":
        return test.status, test.lower, test.upper
    det = _det_a(_legs(test.box, rb))
    if not (det < 0 if assembly < 0 else det > 0):
        return "undecided", test.lower, test.upper
    return "proved", test.lower, test.upper


def certify_dkp(rho, X=None, assembly: int | None = None, robot=PROTOTYPE) -> PointCertificates:
    """Krawczyk certificates for the direct kinematics at each joint vector.

    A ``proved`` box contains exactly one solution X of F(ρ, X) = 0, and det(A) has the sign
    ``assembly`` on the whole box (so it is the solution of that assembly mode).

    Parameters
    ----------
    rho : array_like (3,) or (3, n), or a list of ``arb`` triples
    X : array_like or None
        Numeric solutions; ``None`` computes them with :func:`orthoglide_cas.kinematics.dkp`.
    assembly : {-1, +1} or None
        Default the home's (-1 for the Orthoglide).
    robot : Orthoglide or Mechanism
        Any other mechanism than the Orthoglide goes through the generic solvers
        (:func:`~._mechanism.certify_mechanism_dkp`).

    Returns
    -------
    PointCertificates
        Per joint vector: ``proved``, ``disproved`` or ``undecided``, with the certified box
        of the pose and the solution it contains.

    Examples
    --------
    >>> certify_dkp([310.0, 310.0, 310.0]).status.tolist()
    ['proved']
    >>> certify_dkp([310.0, 310.0, 310.0], assembly=1).contains([620 / 3] * 3).tolist()
    [True]
    """
    og, generic = route(robot, "dkp")
    if generic is not None:
        return generic(rho, X, assembly)
    robot = og
    assembly = kin.check_assembly(kin.DEFAULT_ASSEMBLY if assembly is None else assembly)
    return _certify_points("dkp", rho, X, ("rho", "joint vectors", "X"),
                           lambda mids: kin.dkp(mids, assembly, robot), _krawczyk_dkp, assembly,
                           robot)
