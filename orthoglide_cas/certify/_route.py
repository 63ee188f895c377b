"""Which certificates a robot gets: the one place :mod:`orthoglide_cas.certify` reads its
``robot`` argument.

The Orthoglide (or a mechanism with its equations, at any ``l``:
:func:`orthoglide_cas.mechanisms.orthoglide.resolve`) gets the Orthoglide's certificates, the
Taylor models and closed-form Krawczyk tests of the modules that ask :func:`route`; any other
mechanism gets the generic certificate of the same name in :data:`GENERIC` (their numbers
differ: other algorithms), called with the same arguments less the robot.  The generic
trajectory certificate, :func:`_mechanism_certificate`, lives here beside that table.

Examples
--------
>>> from orthoglide_cas.mechanisms import LINEAR_DELTA, ORTHOGLIDE
>>> og, generic = route(ORTHOGLIDE, "path")
>>> og.l, generic
(310, None)
>>> og, generic = route(LINEAR_DELTA, "path")
>>> og is None, generic.func.__name__
(True, 'certify_mechanism_path')
"""

from __future__ import annotations

import time
from collections.abc import Callable
from functools import partial

from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.certify._claims import TrajectoryCertificate
from orthoglide_cas.certify._mechanism import (
    certify_mechanism_dkp,
    certify_mechanism_ikp,
    certify_mechanism_path,
    mechanism_sample_claims,
)
from orthoglide_cas.certify._mechanism_extrema import certify_mechanism_extrema
from orthoglide_cas.certify._taylor import _model_k
from orthoglide_cas.mechanisms.orthoglide import Orthoglide, resolve

__all__ = ["GENERIC", "route"]


def _mechanism_certificate(traj, width, mode, model, scale, samples: int, max_nodes: int,
                           start: float, *, mech) -> TrajectoryCertificate:
    """:func:`~orthoglide_cas.certify.certify_trajectory` for a mechanism other than the
    Orthoglide (``start``: the :func:`time.perf_counter` of the call)."""
    from orthoglide_cas.path.trajectory import Circle

    claims = certify_mechanism_path(traj, mode, mech)
    inputs = {"robot": mech.name, "params": {k: str(v) for k, v in mech.params.items()},
              "mode": _mode_text(mode, mech), "k": [str(v) for v in _model_k(model)],
              "scale": scale}
    claims += certify_mechanism_extrema(traj, width, mode, mech, model, scale,
                                        path_claims=claims, max_nodes=max_nodes)
    if "subintervals" in claims[-2].data:
        inputs["subintervals"] = claims[-2].data["subintervals"]
    claims += mechanism_sample_claims(traj, samples, mode, mech)
    if isinstance(traj, Circle):
        inputs.update(center=list(traj.center), radius=traj.radius,
                      plane=traj.plane if isinstance(traj.plane, str) else list(traj.plane),
                      duration=traj.duration)
    return TrajectoryCertificate(getattr(traj, "label", "trajectory"), float(width), claims,
                                 time.perf_counter() - start, inputs)


def _mode_text(mode, mech) -> str:
    from orthoglide_cas.kinematics.solvers import home_label

    if mode is None:
        return home_label(mech, "ikp")
    return mode if isinstance(mode, str) else "".join("+" if s > 0 else "-" for s in mode)


def _refuse_enclose(*args, mech, **kwargs):
    """:func:`~orthoglide_cas.certify.enclose_at` has no generic counterpart."""
    raise InputError("enclose_at is implemented for the Orthoglide (its Taylor models); "
                     "for another mechanism use certify_ikp at the pose X(t)")


#: Each certificate's generic counterpart, for a mechanism other than the Orthoglide: the
#: Orthoglide certificate's arguments less the robot, and ``mech=`` the mechanism.
GENERIC: dict[str, Callable] = {
    "path": certify_mechanism_path,
    "ikp": certify_mechanism_ikp,
    "dkp": certify_mechanism_dkp,
    "extrema": certify_mechanism_extrema,
    "trajectory": _mechanism_certificate,
    "enclose_at": _refuse_enclose,
}


def route(robot, certificate: str) -> tuple[Orthoglide | None, Callable | None]:
    """The Orthoglide that ``robot`` is, or the generic ``certificate`` for its mechanism.

    Parameters
    ----------
    robot : Orthoglide or Mechanism
        A certificate's ``robot`` argument.
    certificate : str
        A key of :data:`GENERIC`.

    Returns
    -------
    tuple
        ``(og, None)`` when the robot is the Orthoglide (``og`` its
        :class:`~orthoglide_cas.mechanisms.orthoglide.Orthoglide` record), else
        ``(None, generic)``: :data:`GENERIC`'s function with the mechanism bound as ``mech``.

    Raises
    ------
    InputError
        A robot that is neither an Orthoglide nor a Mechanism.

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import LINEAR_DELTA, make_orthoglide
    >>> route(make_orthoglide("621/2"), "ikp")[0].l
    621/2
    >>> route(LINEAR_DELTA, "ikp")[1].keywords["mech"].name
    'linear_delta'
    """
    og, mech = resolve(robot)
    if og is not None:
        return og, None
    return None, partial(GENERIC[certificate], mech=mech)
