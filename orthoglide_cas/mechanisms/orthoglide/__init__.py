"""The Orthoglide 3-axis: a :class:`~orthoglide_cas.mechanism.Mechanism` with its closed forms.

The one home of the Orthoglide.  Joints ``rho1..rho3``, pose ``x, y, z``, parameter
``l = 310`` (mm) and the constraints of :func:`constraints` (the symbols :data:`X_SYMBOLS`,
:data:`RHO_SYMBOLS`, :data:`L`), ``F_i = |X − ρ_i e_i|² − l²``; home
``X = 0``, ``ρ = (l, l, l)``.  It carries the closed forms of
:mod:`orthoglide_cas.mechanisms.orthoglide.closed` (:class:`~orthoglide_cas.mechanism.ClosedForms`)
as the fast route of :mod:`orthoglide_cas.kinematics.solvers`, its rate maps in closed form
(:mod:`orthoglide_cas.mechanisms.orthoglide.rates`, chosen by
:func:`orthoglide_cas.kinematics.rates.rate_maps`), and
:func:`orthoglide_cas.mechanisms.closed_forms` gives them to every mechanism with these
equations (at any ``l``).

The closed forms read their parameters from an :class:`Orthoglide` record (leg length, joint
range, actuator limits; :data:`PROTOTYPE` is the paper's).  A stage's ``robot`` argument is
either; :func:`resolve` is the one test "is this robot the Orthoglide?" (a mechanism with the
Orthoglide's equations, at any ``l``, and one common joint range), so the Orthoglide's numbers
never depend on which of the two objects the user passed.

Examples
--------
>>> ORTHOGLIDE.F == tuple(sp.expand(f) for f in constraints(310))
True
>>> og, mech = resolve(make_orthoglide("621/2"))
>>> og.l, mech.name
(621/2, 'orthoglide')
>>> from orthoglide_cas.mechanisms.linear_delta import LINEAR_DELTA
>>> resolve(LINEAR_DELTA)[0] is None
True
>>> resolve("delta")
Traceback (most recent call last):
...
orthoglide_cas.base.exceptions.InputError: robot must be an Orthoglide or a Mechanism (see
orthoglide_cas.mechanisms), got 'delta' (a str)
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
import sympy as sp  # noqa: F401 - used by the module's doctest

from orthoglide_cas.base.exceptions import InputError, WorkspaceError
from orthoglide_cas.base.numbers import show
from orthoglide_cas.mechanism import ClosedForms, Mechanism
from orthoglide_cas.mechanisms.orthoglide import closed as kin
from orthoglide_cas.mechanisms.orthoglide import rates
from orthoglide_cas.mechanisms.orthoglide._model import (
    PROTOTYPE,
    RHO_SYMBOLS,
    X_SYMBOLS,
    ActuatorLimits,
    L,
    Orthoglide,
    T,
    check_robot,
    constraints,
    exact_length,
    flint_constraints,
)

__all__ = [
    "ORTHOGLIDE", "CLOSED_FORMS", "make_orthoglide",
    "X_SYMBOLS", "RHO_SYMBOLS", "L", "T", "ActuatorLimits", "Orthoglide", "PROTOTYPE",
    "check_robot", "exact_length", "constraints", "flint_constraints",
    "Robot", "resolve", "choose", "as_mechanism", "as_orthoglide", "robot_name",
]


def make_orthoglide(l=310) -> Mechanism:
    """The Orthoglide with leg length ``l`` (mm, exact) as a Mechanism.

    Parameters
    ----------
    l : int, Fraction or str, optional
        The leg length, mm, read exactly (default the prototype's 310).

    Returns
    -------
    Mechanism
        Joints ``rho1..3``, pose ``x, y, z``, parameter ``l``, home pose ``(0, 0, 0)`` with
        the joints at ``l``.

    Examples
    --------
    >>> make_orthoglide("621/2").home_joints
    (621/2, 621/2, 621/2)
    """
    home = {s.name: 0 for s in X_SYMBOLS}
    home.update({s.name: L for s in RHO_SYMBOLS})
    return Mechanism(name="orthoglide", joints=RHO_SYMBOLS, pose=X_SYMBOLS,
                     constraints=constraints(), params={"l": l}, home=home,
                     closed_forms=CLOSED_FORMS)


def _robot(mech: Mechanism) -> Orthoglide:
    return Orthoglide(l=mech.params["l"])


def _per_sample(fn, values: np.ndarray, rows: int) -> dict:
    """``fn`` (a dict-valued closed form) sample by sample, NaN where it has no solution."""
    if values.ndim == 1:
        try:
            return fn(values)
        except WorkspaceError:
            return {}
    out: dict = {}
    n = values.shape[1]
    for k in range(n):
        try:
            sols = fn(values[:, k])
        except WorkspaceError:
            continue
        for label, v in sols.items():
            out.setdefault(label, np.full((rows, n), np.nan))[:, k] = v
    return out


def _closed_ikp(mech: Mechanism, X: np.ndarray) -> dict[str, np.ndarray]:
    robot = _robot(mech)
    try:
        return kin.ikp_all(X, robot)
    except WorkspaceError:
        return _per_sample(lambda v: kin.ikp_all(v, robot), X, 3)


def _closed_dkp(mech: Mechanism, rho: np.ndarray) -> dict[str, np.ndarray]:
    robot = _robot(mech)

    def both(r):
        return {("+" if a > 0 else "-"): v for a, v in kin.dkp_all(r, robot).items()}
    try:
        return both(rho)
    except WorkspaceError:
        return _per_sample(both, rho, 3)


#: The Orthoglide's closed-form IKP (8 working modes) and DKP (2 assembly modes), at any ``l``,
#: and its rate maps (:mod:`orthoglide_cas.mechanisms.orthoglide.rates`, independent of ``l``).
CLOSED_FORMS = ClosedForms(ikp=_closed_ikp, dkp=_closed_dkp,
                           jacobian_a=rates.jacobian_a, jacobian_b=rates.jacobian_b,
                           det_a=rates.det_a, det_b=rates.det_b, dx_drho=rates.dx_drho,
                           joint_velocities=rates.joint_velocities,
                           joint_accelerations=rates.joint_accelerations)

#: The prototype of the paper, l = 310 mm.
ORTHOGLIDE: Mechanism = make_orthoglide()


#: What a stage accepts as its ``robot``.
Robot = Orthoglide | Mechanism


def _refuse(robot, name: str):
    raise InputError(f"{name} must be an Orthoglide or a Mechanism (see "
                     f"orthoglide_cas.mechanisms), got {robot!r:.60} (a {type(robot).__name__})")


def as_orthoglide(robot, name: str = "robot") -> Orthoglide | None:
    """The :class:`Orthoglide` that ``robot`` is, or None for another mechanism.

    A mechanism is the Orthoglide when it has the Orthoglide's equations in the Orthoglide's
    variables (:attr:`~orthoglide_cas.mechanism.Mechanism.structure_key`) and no limits
    other than one common joint range.

    Parameters
    ----------
    robot : Orthoglide or Mechanism
        A stage's ``robot`` argument.
    name : str
        The argument's name in the error message.

    Returns
    -------
    Orthoglide or None
        The Orthoglide (with its leg length and limits), or None.

    Examples
    --------
    >>> as_orthoglide(ORTHOGLIDE).l
    310
    """
    if isinstance(robot, Orthoglide):
        return robot
    if not isinstance(robot, Mechanism):
        _refuse(robot, name)
    if robot.structure_key != ORTHOGLIDE.structure_key:
        return None
    limits = dict(robot.limits or {})
    ranges = {limits.pop(s.name, None) for s in robot.joints}
    if limits or len(ranges) != 1:
        return None  # pose limits, or joints with different ranges: the generic route
    (joint_range,) = ranges
    return Orthoglide(l=robot.params["l"],
                      joint_range=None if joint_range is None else tuple(joint_range))


def as_mechanism(robot, name: str = "robot") -> Mechanism:
    """``robot`` as a Mechanism (an Orthoglide becomes the built-in with its ``l``).

    Parameters
    ----------
    robot : Orthoglide or Mechanism
        A stage's ``robot`` argument.
    name : str
        The argument's name in the error message.

    Returns
    -------
    Mechanism
        ``robot`` itself, or the built-in Orthoglide mechanism with its ``l``.

    Examples
    --------
    >>> as_mechanism(Orthoglide(l=250)).params["l"]
    250
    >>> as_mechanism(Orthoglide(joint_range=(100, 400))).limits["rho1"]
    (100, 400)
    """
    if isinstance(robot, Mechanism):
        return robot
    if not isinstance(robot, Orthoglide):
        _refuse(robot, name)
    return _orthoglide_mechanism(robot.l, robot.joint_range)


@lru_cache(maxsize=32)
def _orthoglide_mechanism(l, joint_range) -> Mechanism:
    """The built-in with leg length ``l`` and the joint range (built once: a Mechanism
    derives its Jacobians exactly when it is made)."""
    mech = make_orthoglide(l)
    if joint_range is not None:
        lo, hi = joint_range
        if lo < float(l) < hi:  # a mechanism's limits must hold at its home
            mech = Mechanism(name=mech.name, joints=mech.joints, pose=mech.pose,
                             constraints=mech.constraints, params=dict(mech.params),
                             home=dict(mech.home),
                             limits={s.name: (lo, hi) for s in mech.joints})
    return mech


def resolve(robot, name: str = "robot") -> tuple[Orthoglide | None, Mechanism]:
    """``(orthoglide or None, mechanism)`` for a stage's ``robot`` argument.

    Parameters
    ----------
    robot : Orthoglide or Mechanism
        A stage's ``robot`` argument.
    name : str
        The argument's name in the error message.

    Returns
    -------
    tuple
        ``(orthoglide, mechanism)``: the
        :class:`Orthoglide` that
        ``robot`` is (or None for another mechanism), and ``robot`` as a Mechanism.

    Examples
    --------
    >>> og, mech = resolve(PROTOTYPE)
    >>> og is PROTOTYPE, mech.name
    (True, 'orthoglide')
    """
    og = as_orthoglide(robot, name)
    if isinstance(robot, Mechanism):
        return og, robot
    return og, as_mechanism(robot, name)


def choose(robot, route: str, closed, generic, *, closed_route: bool = False):
    """A layer's route table for ``robot``: ``(closed, og, mech)`` for the Orthoglide,
    ``(generic, None, mech)`` for any other mechanism or under ``route="generic"``.

    The one rule every layer's dispatch (``ops``) applies, so the layers agree on what "the
    Orthoglide" is (:func:`resolve`) and on the route names.

    Parameters
    ----------
    robot : Orthoglide or Mechanism
        A stage's ``robot`` argument.
    route : str
        ``"auto"`` (the closed forms when the robot has them) or ``"generic"``; with
        ``closed_route`` also ``"closed"`` (refused for a robot without them).
    closed, generic : object
        The layer's two tables.
    closed_route : bool
        Whether the layer accepts ``route="closed"``.

    Returns
    -------
    tuple
        ``(table, og, mech)``: the chosen table, the Orthoglide record (None on the generic
        route) and the robot as a Mechanism.

    Raises
    ------
    InputError
        An unknown route, ``route="closed"`` for a robot without closed forms, or a robot that
        is neither an Orthoglide nor a Mechanism.

    Examples
    --------
    >>> choose(PROTOTYPE, "auto", "closed", "generic")[:2] == ("closed", PROTOTYPE)
    True
    >>> choose(ORTHOGLIDE, "generic", "closed", "generic")[:2]
    ('generic', None)
    >>> choose(ORTHOGLIDE, "closed", "c", "g")
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.exceptions.InputError: route must be 'auto' or 'generic', got 'closed'
    """
    names = ("auto", "closed", "generic") if closed_route else ("auto", "generic")
    if route not in names:
        shown = " or ".join(repr(n) for n in names) if len(names) == 2 else \
            "'auto', 'closed' or 'generic'"
        raise InputError(f"route must be {shown}, got {show(route)}")
    og, mech = resolve(robot)
    if route == "closed" and og is None:
        raise InputError(f"route='closed' needs the Orthoglide's closed forms; {mech.name} "
                         "has none")
    if og is None or route == "generic":
        return generic, None, mech
    return closed, og, mech


def robot_name(robot) -> str:
    """The name a stage shows for ``robot``.

    Parameters
    ----------
    robot : Orthoglide or Mechanism
        Any robot.

    Returns
    -------
    str
        Its name, e.g. ``"orthoglide"``.

    Examples
    --------
    >>> robot_name(PROTOTYPE)
    'orthoglide'
    """
    return robot.name if isinstance(robot, Mechanism) else "orthoglide"
