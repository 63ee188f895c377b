"""The ``robot`` argument of every stage: an
:class:`~orthoglide_cas.mechanisms._orthoglide_model.Orthoglide` or any
:class:`~orthoglide_cas.mechanism.Mechanism`.

A stage calls :func:`resolve` once: it gets the Orthoglide (when the robot is one, or a
mechanism with the Orthoglide's equations, at any ``l``), for which the closed forms of
:mod:`orthoglide_cas.kinematics` run, and the mechanism, for which the generic route runs.
So the Orthoglide's numbers never depend on which of the two objects the user passed.

Examples
--------
>>> from orthoglide_cas.mechanisms import LINEAR_DELTA, make_orthoglide
>>> og, mech = resolve(make_orthoglide("621/2"))
>>> og.l, mech.name
(621/2, 'orthoglide')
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

from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.mechanism import Mechanism
from orthoglide_cas.mechanisms._orthoglide_model import Orthoglide

__all__ = ["Robot", "resolve", "as_mechanism", "as_orthoglide", "robot_name"]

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
    >>> from orthoglide_cas.mechanisms import ORTHOGLIDE
    >>> as_orthoglide(ORTHOGLIDE).l
    310
    """
    if isinstance(robot, Orthoglide):
        return robot
    if not isinstance(robot, Mechanism):
        _refuse(robot, name)
    from orthoglide_cas.mechanisms import ORTHOGLIDE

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
    >>> from orthoglide_cas.mechanisms._orthoglide_model import Orthoglide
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
    from orthoglide_cas.mechanisms import make_orthoglide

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
        :class:`~orthoglide_cas.mechanisms._orthoglide_model.Orthoglide` that
        ``robot`` is (or None for another mechanism), and ``robot`` as a Mechanism.

    Examples
    --------
    >>> from orthoglide_cas.mechanisms._orthoglide_model import ORTHOGLIDE
    >>> og, mech = resolve(ORTHOGLIDE)
    >>> og is ORTHOGLIDE, mech.name
    (True, 'orthoglide')
    """
    og = as_orthoglide(robot, name)
    if isinstance(robot, Mechanism):
        return og, robot
    return og, as_mechanism(robot, name)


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
    >>> from orthoglide_cas.mechanisms._orthoglide_model import ORTHOGLIDE
    >>> robot_name(ORTHOGLIDE)
    'orthoglide'
    """
    return robot.name if isinstance(robot, Mechanism) else "orthoglide"
