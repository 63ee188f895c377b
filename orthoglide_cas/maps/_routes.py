"""The maps layer's one dispatch: the Orthoglide's closed forms or the generic route, as data.

:func:`ops` resolves a stage's ``robot`` argument once (the only module of
:mod:`orthoglide_cas.maps` that calls :func:`~orthoglide_cas.mechanisms.orthoglide.resolve`)
and hands back what the stages of :mod:`~orthoglide_cas.maps.accuracy_map` and
:mod:`~orthoglide_cas.maps.placement` do for that robot (:class:`Ops`): the same signatures
on both routes, so that no stage asks which robot it has.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from orthoglide_cas.maps import _closed, _generic
from orthoglide_cas.mechanism import Mechanism
from orthoglide_cas.mechanisms.orthoglide import Orthoglide, choose

__all__ = ["Ops", "ROUTES", "ops"]


@dataclass(frozen=True)
class Ops:
    """What the maps layer does for one robot, chosen once by :func:`ops`.

    Every callable takes the robot first: the Orthoglide record on the ``closed`` route, the
    Mechanism on the ``generic`` one.

    Attributes
    ----------
    name : str
        ``"closed"`` or ``"generic"``.
    engines : tuple of str
        The ``engine=`` values of :func:`~orthoglide_cas.maps.accuracy_map.evaluate_centers`.
    evaluate : callable
        ``(robot, centers, radius, plane, duration, samples, model, scale, mode, engine)``
        → :class:`~orthoglide_cas.maps.accuracy_map.CenterErrors`.
    check_grid : callable
        ``(robot, grid)``: refuses a grid the route cannot evaluate.
    map_params : callable
        ``(robot, grid, result, kw, run)`` → the map's ``params``.
    place_params : callable
        ``(robot, names, params, amap_params)`` → the placement's ``params``.
    box_note : str
        Appended to the refusal of a box of the wrong length (``{name}``: the robot's name,
        ``{n}``: the numbers given).
    certified_max : bool
        Whether a placement encloses the max at its optimum with
        :func:`orthoglide_cas.certify.certify_extrema`.
    """

    name: str
    engines: tuple[str, ...]
    evaluate: Callable
    check_grid: Callable
    map_params: Callable
    place_params: Callable
    box_note: str
    certified_max: bool


#: The two routes: the Orthoglide's closed forms and any mechanism's equations.
ROUTES: dict[str, Ops] = {
    "closed": Ops("closed", _closed.ENGINES, _closed.evaluate, _closed.check_grid,
                  _closed.map_params, _closed.place_params, box_note="", certified_max=True),
    "generic": Ops("generic", _generic.ENGINES, _generic.evaluate, _generic.check_grid,
                   _generic.map_params, _generic.place_params,
                   box_note=" (one pair per pose variable of {name}), got {n}",
                   certified_max=False),
}


def ops(robot, route: str = "auto") -> tuple[Ops, Orthoglide | None, Mechanism]:
    """The route of ``robot`` and the robot both ways.

    Parameters
    ----------
    robot : Orthoglide or Mechanism
        A stage's ``robot`` argument.
    route : {"auto", "closed", "generic"}
        ``"auto"``: the closed forms for the Orthoglide (or a mechanism with its equations),
        the generic route for any other mechanism; ``"generic"`` forces the generic route.

    Returns
    -------
    (Ops, Orthoglide or None, Mechanism)
        The route, the Orthoglide record when the route is ``closed`` (else None), and the
        robot as a Mechanism; ``og or mech`` is the robot the route's callables take.

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import LINEAR_DELTA, ORTHOGLIDE
    >>> [ops(r)[0].name for r in (ORTHOGLIDE, LINEAR_DELTA)]
    ['closed', 'generic']
    >>> o, og, mech = ops(ORTHOGLIDE, route="generic")
    >>> o.name, og, mech.name
    ('generic', None, 'orthoglide')

    Forced onto the Orthoglide, the generic route gives the closed forms' errors:

    >>> import numpy as np
    >>> from orthoglide_cas.errors import PAPER_MODEL
    >>> args = ([[-50.0, 0.0, 60.0], [0.0, 20.0, -30.0], [0.0, 0.0, 10.0]], 40.0, "xy", 1.0, 51,
    ...         PAPER_MODEL, 1e3, None, "numpy")
    >>> closed, og, _ = ops(ORTHOGLIDE)
    >>> a, b = closed.evaluate(og, *args), o.evaluate(mech, *args)
    >>> a.status.tolist() == b.status.tolist() == [0, 0, 0], b.feasibility.tolist()
    (True, ['exact', 'exact', 'exact'])
    >>> bool(np.allclose(a.max_mm, b.max_mm, rtol=1e-9, atol=0))
    True
    """
    return choose(robot, route, ROUTES["closed"], ROUTES["generic"], closed_route=True)
