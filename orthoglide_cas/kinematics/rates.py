"""The kinematics layer's one route choice, and the rate maps of a robot.

:func:`ops` is the one place the layer asks which robot it was given
(:func:`~orthoglide_cas.mechanisms.orthoglide.resolve`): it returns the :class:`Ops` of the
route, chosen once, as data.  The Orthoglide (a record, or a mechanism with its equations at
any ``l`` and one common joint range) gets its closed forms
(:mod:`orthoglide_cas.mechanisms.orthoglide.closed`); any other mechanism the robot-first
solvers of :mod:`orthoglide_cas.kinematics.solvers`.  The X-first
:func:`orthoglide_cas.kinematics.ikp` and its siblings, and :func:`rate_maps`, only call the
chosen :class:`Ops`.

The seven rate maps are the Jacobians ``A = ∂F/∂X`` and ``B = ∂F/∂ρ``, their determinants,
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
>>> ops(ORTHOGLIDE)[0].name, ops(LINEAR_DELTA)[0].name
('closed', 'table')
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, fields

from orthoglide_cas.base.checks import show
from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.kinematics import solvers
from orthoglide_cas.mechanism import ClosedForms, Mechanism
from orthoglide_cas.mechanisms import ORTHOGLIDE, closed_forms
from orthoglide_cas.mechanisms.orthoglide import Orthoglide, resolve
from orthoglide_cas.mechanisms.orthoglide import closed as closed

__all__ = ["ROUTES", "Ops", "ops", "Rates", "rate_maps"]

#: The routes :func:`rate_maps` takes: ``auto`` (closed forms where there are), ``generic``.
ROUTES = ("auto", "generic")


@dataclass(frozen=True)
class Ops:
    """What the kinematics layer does for one robot, chosen once by :func:`ops`.

    Each kinematics map takes the robot first, then the arguments of the X-first entry of
    its name (:func:`orthoglide_cas.kinematics.ikp` ...): the robot is the
    :class:`~orthoglide_cas.mechanisms.orthoglide.Orthoglide` record on the ``closed``
    route, the :class:`~orthoglide_cas.mechanism.Mechanism` on the others.

    Attributes
    ----------
    name : str
        ``closed`` (the Orthoglide's closed forms), ``table`` (the solvers of
        :mod:`orthoglide_cas.kinematics.solvers`, and the rate maps of the mechanism's table)
        or ``generic`` (the solvers, and the mechanism's own rate methods).
    ikp, ikp_all, dkp, dkp_all : callable
        ``ikp(robot, X, mode)``, ``ikp_all(robot, X)``, ``dkp(robot, rho, assembly)``,
        ``dkp_all(robot, rho)``.
    rates : callable
        ``rates(mech)``: the closed-form rate maps the route uses, by name (a dict).

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import ORTHOGLIDE
    >>> o, og, mech = ops(ORTHOGLIDE)
    >>> o.name, o.ikp(og, [0.0, 0.0, 0.0], "-++").tolist()
    ('closed', [-310.0, 310.0, 310.0])
    >>> sorted(o.rates(mech))[:2]
    ['det_a', 'det_b']
    """

    name: str
    ikp: Callable
    ikp_all: Callable
    dkp: Callable
    dkp_all: Callable
    rates: Callable


def _closed_ikp(og: Orthoglide, X, mode):
    return closed.ikp(X, mode, og)


def _closed_ikp_all(og: Orthoglide, X):
    return closed.ikp_all(X, og)


def _closed_dkp(og: Orthoglide, rho, assembly):
    return closed.dkp(rho, assembly, og)


def _closed_dkp_all(og: Orthoglide, rho):
    return closed.dkp_all(rho, og)


def _orthoglide_rates(mech: Mechanism) -> dict:
    """The Orthoglide's closed-form rates, or those of the mechanism's own table."""
    return {**closed_forms(ORTHOGLIDE).rates, **closed_forms(mech).rates}


def _table_rates(mech: Mechanism) -> dict:
    """The rates of the mechanism's table (:func:`orthoglide_cas.mechanisms.closed_forms`)."""
    return (closed_forms(mech) or ClosedForms()).rates


def _no_rates(mech: Mechanism) -> dict:
    return {}


_SOLVERS = {"ikp": solvers.ikp, "ikp_all": solvers.ikp_all, "dkp": solvers.dkp,
            "dkp_all": solvers.dkp_all}
#: The Orthoglide's closed forms.
_CLOSED = Ops("closed", _closed_ikp, _closed_ikp_all, _closed_dkp, _closed_dkp_all,
              _orthoglide_rates)
#: Any other mechanism: the solvers (their own fast route included) and its table's rates.
_TABLE = Ops("table", **_SOLVERS, rates=_table_rates)
#: The solvers and the mechanism's rate methods: ``route="generic"``, and the Orthoglide's
#: equations that :func:`~orthoglide_cas.mechanisms.orthoglide.as_orthoglide` refuses (pose
#: limits, unequal joint ranges: every stage of such a mechanism is generic).
_GENERIC = Ops("generic", **_SOLVERS, rates=_no_rates)


def ops(robot, route: str = "auto",
        name: str = "robot") -> tuple[Ops, Orthoglide | None, Mechanism]:
    """The kinematics layer's one dispatch: the :class:`Ops` of ``robot``'s route.

    Parameters
    ----------
    robot : Orthoglide or Mechanism
        A stage's ``robot`` argument.
    route : {"auto", "generic"}
        ``generic`` forces the solvers and the mechanism's rate methods.
    name : str
        The argument's name in the error message.

    Returns
    -------
    tuple
        ``(ops, og, mech)``: the route's :class:`Ops`, the
        :class:`~orthoglide_cas.mechanisms.orthoglide.Orthoglide` that ``robot`` is (or None)
        and ``robot`` as a Mechanism (:func:`~orthoglide_cas.mechanisms.orthoglide.resolve`).
        The robot to hand the maps is ``og or mech``.

    Raises
    ------
    InputError
        A robot that is neither an Orthoglide nor a Mechanism, or an unknown route.

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import LINEAR_DELTA, ORTHOGLIDE
    >>> [ops(r, route)[0].name for r, route in
    ...  [(ORTHOGLIDE, "auto"), (ORTHOGLIDE, "generic"), (LINEAR_DELTA, "auto")]]
    ['closed', 'generic', 'table']
    >>> o, og, mech = ops(LINEAR_DELTA)
    >>> og, o.ikp(og or mech, [0.0, 0.0, 0.0]).tolist()
    (None, [200.0, 200.0, 200.0])
    """
    og, mech = resolve(robot, name)
    if route not in ROUTES:
        raise InputError(f"route must be 'auto' or 'generic', got {show(route)}")
    if route == "generic":
        return _GENERIC, og, mech
    if og is not None:
        return _CLOSED, og, mech
    return (_GENERIC if mech.structure_key == ORTHOGLIDE.structure_key else _TABLE), og, mech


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
    o, _, mech = ops(robot, route, name)
    fast = o.rates(mech)
    maps = {n: fast[n] if n in fast else getattr(mech, n) for n in _NAMES}
    return Rates(**maps, route="closed" if fast else "generic")
