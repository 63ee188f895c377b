"""The path layer's one dispatch: the Orthoglide's closed forms or the generic route.

:func:`ops` is the only place of :mod:`orthoglide_cas.path` that asks what a stage's robot
is (it alone calls :func:`~orthoglide_cas.mechanisms.orthoglide.resolve`).  It returns the
:class:`Ops` of the route, chosen once, and the stages
(:func:`~orthoglide_cas.path.trajectory.joint_motion`,
:func:`~orthoglide_cas.path.trajectory.check_limits`,
:func:`~orthoglide_cas.path.feasibility.decide_path`) call its operations without a branch:
each has the same signature on both routes and takes the robot the route runs on,
``og or mech``.

Examples
--------
>>> from orthoglide_cas.mechanisms import LINEAR_DELTA, ORTHOGLIDE
>>> ops(ORTHOGLIDE)[0].name, ops(ORTHOGLIDE, "generic")[0].name, ops(LINEAR_DELTA)[0].name
('closed', 'generic', 'generic')
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from orthoglide_cas import kinematics as kin
from orthoglide_cas.kinematics.solvers import follow_ikp
from orthoglide_cas.mechanism.actuators import check_mechanism_limits
from orthoglide_cas.mechanisms.orthoglide import ActuatorLimits, choose
from orthoglide_cas.path.feasibility._mechanism import decide_mechanism_path
from orthoglide_cas.path.feasibility._orthoglide import decide_orthoglide_path
from orthoglide_cas.path.feasibility._sampled import (
    SampledVerdict,
    branch_samples,
    orthoglide_samples,
)

if TYPE_CHECKING:
    from orthoglide_cas.mechanism import Mechanism
    from orthoglide_cas.mechanisms.orthoglide import Orthoglide

__all__ = ["Ops", "Followed", "LimitCheck", "peak_check", "ops", "ROUTES"]


class Followed(NamedTuple):
    """A path's samples mapped to joint space on one route, before the rates."""

    #: The working mode: a sign tuple on the closed route, the IKP label on the generic one.
    mode: tuple | str
    #: The mode as the messages show it (``"+++"``).
    text: str
    #: The joints, shape ``(joints, 1, samples)`` (one path).
    rho: np.ndarray
    #: The sampled feasibility chain's verdict on the path.
    verdict: SampledVerdict


@dataclass(frozen=True)
class LimitCheck:
    """Peak joint speed and acceleration per joint against ActuatorLimits
    (:func:`orthoglide_cas.path.trajectory.check_limits`)."""

    peak_velocity: tuple[float, ...]
    peak_acceleration: tuple[float, ...]
    max_velocity: float
    max_acceleration: float

    @property
    def ok(self) -> bool:
        return all(v <= self.max_velocity for v in self.peak_velocity) and all(
            a <= self.max_acceleration for a in self.peak_acceleration
        )

    def as_dict(self) -> dict:
        return {
            "peak_velocity_mm_s": list(self.peak_velocity),
            "peak_acceleration_mm_s2": list(self.peak_acceleration),
            "max_velocity_mm_s": self.max_velocity,
            "max_acceleration_mm_s2": self.max_acceleration,
            "velocity_ok": [v <= self.max_velocity for v in self.peak_velocity],
            "acceleration_ok": [a <= self.max_acceleration for a in self.peak_acceleration],
            "ok": self.ok,
        }



def peak_check(motion, limits: ActuatorLimits) -> LimitCheck:
    """The sampled peaks |ρ̇_i|, |ρ̈_i| of ``motion`` against ``limits``.

    Parameters
    ----------
    motion : JointMotion
        Its ``rhod``, ``rhodd`` of shape ``(joints, n)``.
    limits : ActuatorLimits

    Returns
    -------
    LimitCheck

    Examples
    --------
    >>> from types import SimpleNamespace
    >>> m = SimpleNamespace(rhod=np.array([[1.0, -3.0]]), rhodd=np.array([[2.0, 5.0]]))
    >>> peak_check(m, ActuatorLimits(2.0, 10.0))
    LimitCheck(peak_velocity=(3.0,), peak_acceleration=(5.0,), max_velocity=2.0, \
max_acceleration=10.0)
    """
    return LimitCheck(
        tuple(float(v) for v in np.abs(motion.rhod).max(axis=1)),
        tuple(float(a) for a in np.abs(motion.rhodd).max(axis=1)),
        limits.max_velocity,
        limits.max_acceleration,
    )


@dataclass(frozen=True)
class Ops:
    """What the path layer does for one robot: the same signatures on both routes."""

    #: ``"closed"`` (the Orthoglide's closed forms) or ``"generic"`` (the mechanism's).
    name: str
    #: ``mode(mode)``: the working mode a stage works in, from the user's (None: the default).
    mode: Callable
    #: ``follow(robot, X, mode) -> Followed``: the samples ``X`` (pose, samples) in joint
    #: space, and the sampled feasibility chain's verdict.
    follow: Callable
    #: ``decide(traj, mode, robot) -> Feasibility | None``: the decision for all t.
    decide: Callable
    #: ``limits(motion, robot)``: the motion's rates against the robot's own actuator limits.
    limits: Callable


def _closed_mode(mode) -> tuple:
    return kin.parse_mode(kin.DEFAULT_MODE if mode is None else mode)


def _generic_mode(mode):
    return mode  # the IKP label, None for the home's: follow_ikp reads it


def _closed_follow(og: Orthoglide, X: np.ndarray, mode) -> Followed:
    rho, verdict = orthoglide_samples(X[:, None], mode, og)
    return Followed(mode, kin.mode_string(mode), rho, verdict)


def _generic_follow(mech: Mechanism, X: np.ndarray, mode) -> Followed:
    branch = follow_ikp(mech, X, mode)
    rho = branch.rho[:, None]
    return Followed(branch.label, branch.label, rho,
                    branch_samples(mech, X[:, None], rho, [branch.lost]))


def _closed_decide(traj, mode, og: Orthoglide):
    return decide_orthoglide_path(traj, kin.DEFAULT_MODE if mode is None else mode, og)


def _closed_limits(motion, og: Orthoglide) -> LimitCheck:
    return peak_check(motion, og.limits)


def _generic_limits(motion, mech: Mechanism):
    return check_mechanism_limits(motion, mech)


#: The two routes, by name.
ROUTES = {
    "closed": Ops("closed", _closed_mode, _closed_follow, _closed_decide, _closed_limits),
    "generic": Ops("generic", _generic_mode, _generic_follow, decide_mechanism_path,
                   _generic_limits),
}


def ops(robot, route: str = "auto") -> tuple[Ops, Orthoglide | None, Mechanism]:
    """The route a path stage takes for ``robot``: its operations, the Orthoglide, the mechanism.

    Parameters
    ----------
    robot : Orthoglide or Mechanism
        A stage's ``robot`` argument.
    route : {"auto", "generic"}
        ``auto``: the closed forms when ``robot`` is the Orthoglide
        (:func:`~orthoglide_cas.mechanisms.orthoglide.resolve`), else the generic route;
        ``generic`` forces the mechanism's route (to cross-check the closed forms).

    Returns
    -------
    tuple
        ``(ops, og, mech)``: the :class:`Ops` of the route, the Orthoglide the closed route
        runs on (None on the generic route) and ``robot`` as a Mechanism.  The operations
        take ``og or mech``.

    Raises
    ------
    InputError
        A robot that is neither an Orthoglide nor a Mechanism, or an unknown route.

    Examples
    --------
    >>> from orthoglide_cas.mechanisms.orthoglide import PROTOTYPE
    >>> o, og, mech = ops(PROTOTYPE)
    >>> o.name, og is PROTOTYPE, mech.name
    ('closed', True, 'orthoglide')
    >>> o, og, mech = ops(PROTOTYPE, route="generic")
    >>> o.name, og, mech.name
    ('generic', None, 'orthoglide')
    >>> ops(PROTOTYPE, route="closed")
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.exceptions.InputError: route must be 'auto' or 'generic', got 'closed'
    """
    return choose(robot, route, ROUTES["closed"], ROUTES["generic"])
