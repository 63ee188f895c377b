"""The rate maps of a robot, one route: its closed forms where it has them, else the generic
methods of the :class:`~orthoglide_cas.mechanism.Mechanism`.

The seven maps are the Jacobians ``A = ∂F/∂X`` and ``B = ∂F/∂ρ``, their determinants,
``dX/dρ = −A⁻¹B`` and the joint velocities and accelerations.  A mechanism family may carry
them in closed form, as data (:class:`~orthoglide_cas.mechanism.ClosedForms`, found by
:func:`orthoglide_cas.mechanisms.closed_forms`); :func:`rate_maps` gives a stage the maps to call,
so no stage branches on which robot it was given.

Examples
--------
>>> import numpy as np
>>> from orthoglide_cas.mechanisms import LINEAR_DELTA, ORTHOGLIDE
>>> rate_maps(ORTHOGLIDE).joint_velocities([0.0, 0.0, 0.0], [310.0, 310.0, 310.0], [1.0, 2.0, 3.0])
array([1., 2., 3.])
>>> rate_maps(LINEAR_DELTA).route
'generic'
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, fields

from orthoglide_cas.base.checks import show
from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.mechanisms import ORTHOGLIDE, closed_forms
from orthoglide_cas.mechanisms.orthoglide import resolve

__all__ = ["ROUTES", "Rates", "rate_maps"]

#: The routes :func:`rate_maps` takes: ``auto`` (closed forms where there are), ``generic``.
ROUTES = ("auto", "generic")


@dataclass(frozen=True)
class Rates:
    """The seven rate maps of one robot, each with the signature of the
    :class:`~orthoglide_cas.mechanism.Mechanism` method of its name (coordinate first).

    ``route`` is ``"closed"`` when at least one map is a closed form, else ``"generic"``.

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import ORTHOGLIDE
    >>> r = rate_maps(ORTHOGLIDE)
    >>> r.route, float(r.det_b([0.0, 0.0, 0.0], [310.0, 310.0, 310.0])) == 8 * 310.0**3
    ('closed', True)
    """

    jacobian_a: Callable
    jacobian_b: Callable
    det_a: Callable
    det_b: Callable
    dx_drho: Callable
    joint_velocities: Callable
    joint_accelerations: Callable
    route: str = "generic"


#: The rate maps, in :class:`Rates` order.
_NAMES = tuple(f.name for f in fields(Rates) if f.name != "route")


def rate_maps(robot, route: str = "auto", name: str = "robot") -> Rates:
    """The rate maps a stage calls for ``robot``.

    With ``route="auto"`` each map is the closed form of the robot's table
    (:func:`orthoglide_cas.mechanisms.closed_forms`) when the stages treat the robot as its
    family: for the Orthoglide's equations exactly when
    :func:`~orthoglide_cas.mechanisms.orthoglide.as_orthoglide` recognises it (one common joint
    range, no pose limits; otherwise the generic methods, as for every other stage of such a
    mechanism); for any other mechanism whenever its table has that map.  A map the table
    lacks, and every map with ``route="generic"``, is the mechanism's method.

    Parameters
    ----------
    robot : Orthoglide or Mechanism
        A stage's ``robot`` argument.
    route : {"auto", "generic"}
        ``generic`` forces the mechanism's methods (to cross-check the closed forms).
    name : str
        The argument's name in the error message.

    Returns
    -------
    Rates
        ``jacobian_a(X, rho)``, ``jacobian_b(X, rho)``, ``det_a(X, rho)``, ``det_b(X, rho)``,
        ``dx_drho(X, rho)``, ``joint_velocities(X, rho, Xd)``,
        ``joint_accelerations(X, rho, Xd, rhod, Xdd)`` and the route taken.

    Raises
    ------
    InputError
        A robot that is neither an Orthoglide nor a Mechanism, or an unknown route.

    Examples
    --------
    >>> import numpy as np
    >>> from orthoglide_cas import kinematics
    >>> from orthoglide_cas.mechanisms import ORTHOGLIDE, RPR3
    >>> rate_maps(ORTHOGLIDE).dx_drho is kinematics.dx_drho
    True
    >>> generic = rate_maps(ORTHOGLIDE, route="generic")
    >>> generic.route, generic.dx_drho == ORTHOGLIDE.dx_drho
    ('generic', True)
    >>> X, rho = np.array([10.0, -20.0, 30.0]), kinematics.ikp([10.0, -20.0, 30.0])
    >>> bool(np.allclose(rate_maps(ORTHOGLIDE).dx_drho(X, rho), generic.dx_drho(X, rho)))
    True
    >>> rate_maps(RPR3).route
    'generic'
    >>> rate_maps(ORTHOGLIDE, route="closed")
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.exceptions.InputError: route must be 'auto' or 'generic', got 'closed'
    """
    og, mech = resolve(robot, name)
    if route not in ROUTES:
        raise InputError(f"route must be 'auto' or 'generic', got {show(route)}")
    if route == "generic":
        fast = {}
    elif og is not None:  # as the stages: the Orthoglide's closed forms, or its table's own
        fast = {**closed_forms(ORTHOGLIDE).rates, **closed_forms(mech).rates}
    elif mech.structure_key == ORTHOGLIDE.structure_key:
        fast = {}  # the Orthoglide's equations with pose limits or unequal joint ranges
    else:
        table = closed_forms(mech)
        fast = {} if table is None else table.rates
    maps = {n: fast[n] if n in fast else getattr(mech, n) for n in _NAMES}
    return Rates(**maps, route="closed" if fast else "generic")
