"""The one place of the maps layer that asks which robot a stage was given.

:func:`robot_of` is the layer's only call of
:func:`orthoglide_cas.kinematics.robots.resolve`; :func:`rates` gives the rate maps the
kinematics layer chose (:func:`orthoglide_cas.kinematics.rate_maps`), for the Orthoglide's
maps and a mechanism's alike.  The branches that stay on ``og is None`` in this layer produce
different output for the Orthoglide (its feasibility chain and C engine, the parameters a map
or a placement records, the box message, the certified enclosure that is its only), so they
are not a choice of function.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from orthoglide_cas.kinematics.rates import Rates, rate_maps
from orthoglide_cas.kinematics.robots import resolve

if TYPE_CHECKING:
    from orthoglide_cas.mechanism import Mechanism
    from orthoglide_cas.mechanisms._orthoglide_model import Orthoglide

__all__ = ["robot_of", "rates"]


def robot_of(robot, name: str = "robot") -> tuple[Orthoglide | None, Mechanism]:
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
        As :func:`orthoglide_cas.kinematics.robots.resolve`.

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import LINEAR_DELTA, ORTHOGLIDE
    >>> robot_of(ORTHOGLIDE)[0] is not None, robot_of(LINEAR_DELTA)[0] is None
    (True, True)
    """
    return resolve(robot, name)


def rates(robot) -> Rates:
    """The rate maps of ``robot`` (:func:`orthoglide_cas.kinematics.rate_maps`, route auto).

    Parameters
    ----------
    robot : Orthoglide or Mechanism
        A stage's ``robot`` argument.

    Returns
    -------
    Rates
        The seven rate maps and the route taken.

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import LINEAR_DELTA, ORTHOGLIDE
    >>> rates(ORTHOGLIDE).route, rates(LINEAR_DELTA).route
    ('closed', 'generic')
    """
    return rate_maps(robot)
