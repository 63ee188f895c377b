"""The one place of the errors layer that asks which robot a stage was given.

:func:`robot_of` is the layer's only call of
:func:`orthoglide_cas.kinematics.robots.resolve`; :func:`rates` gives the rate maps the
kinematics layer chose (:func:`orthoglide_cas.kinematics.rate_maps`).  The branches that stay
on ``og is None`` in this layer produce different output for the Orthoglide (its column names
and units, its closed-form DKP with an assembly mode, its working-mode messages), so they are
not a choice of function.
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
    >>> from orthoglide_cas.mechanisms import LINEAR_DELTA
    >>> og, mech = robot_of(LINEAR_DELTA)
    >>> og is None, mech.name
    (True, 'linear_delta')
    """
    return resolve(robot, name)


def rates(robot, route: str = "auto") -> Rates:
    """The rate maps of ``robot`` (:func:`orthoglide_cas.kinematics.rate_maps`).

    Parameters
    ----------
    robot : Orthoglide or Mechanism
        A stage's ``robot`` argument.
    route : {"auto", "generic"}
        ``generic`` forces the mechanism's methods.

    Returns
    -------
    Rates
        The seven rate maps and the route taken.

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import ORTHOGLIDE
    >>> rates(ORTHOGLIDE).route, rates(ORTHOGLIDE, "generic").route
    ('closed', 'generic')
    """
    return rate_maps(robot, route=route)
