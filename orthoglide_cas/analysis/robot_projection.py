"""The projections of any mechanism, named and labelled with the robot: its singularity
projections (joint-, pose- and serial-singularity) and the joint-space image of a circle.

A mechanism over ``ℚ`` gets its elimination as the projection's one part; one with algebraic
parameters (the 3-RPR's ``b3y``) is projected over ``ℚ(h)`` and reported by the facts of
:class:`~orthoglide_cas.analysis.assembly_modes.FieldProjection` (generators reduced modulo the
minimal polynomial, degrees, terms, factors over ``ℚ(h)`` and norms over ``ℚ``).

Examples
--------
>>> from orthoglide_cas.mechanisms import LINEAR_DELTA
>>> res = robot_projection(LINEAR_DELTA, "joint-singularity", cache=False)
>>> res.heading, list(res.parts), res.as_dict()["robot"]
('joint-singularity of linear_delta (l = 250)', ['joint-singularity'], 'linear_delta')
"""

from __future__ import annotations

from dataclasses import dataclass

from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.path.projections import Projection

__all__ = ["RobotProjection", "robot_projection", "mechanism_params",
           "SINGULARITY_PROJECTIONS"]

#: The singularity projections of any mechanism (:func:`robot_projection`).
SINGULARITY_PROJECTIONS = ("joint-singularity", "pose-singularity", "serial-singularity")


@dataclass
class RobotProjection(Projection):
    """A projection of any mechanism: the robot and its parameters instead of ``l``.

    Examples
    --------
    >>> p = RobotProjection("dkp", None, {}, {"joints": "symbolic"}, robot="3rpr",
    ...                     params={"a": "1"})
    >>> p.heading
    'dkp of 3rpr (a = 1)'
    >>> p.as_dict()["params"], p.as_dict()["facts"]
    ({'a': '1'}, {'joints': 'symbolic'})
    """

    robot: str = ""
    params: dict | None = None

    @property
    def heading(self) -> str:
        """The title line: the projection, the robot and its parameters."""
        ps = ", ".join(f"{k} = {v}" for k, v in (self.params or {}).items())
        return f"{self.name} of {self.robot}" + (f" ({ps})" if ps else "")

    def as_dict(self) -> dict:
        """JSON-able: the name, the robot, its parameters (as text), the parts and the facts."""
        return {"name": self.name, "robot": self.robot, "params": dict(self.params or {}),
                "parts": {k: v.as_dict() for k, v in self.parts.items()},
                "facts": self.facts}


def mechanism_params(mech) -> dict:
    """The mechanism's parameters as exact text, name → value.

    Parameters
    ----------
    mech : Mechanism
        Any mechanism.

    Returns
    -------
    dict of str to str
        Each parameter's name mapped to ``str`` of its exact value, in the mechanism's order
        (empty for a mechanism without parameters).

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import ORTHOGLIDE
    >>> mechanism_params(ORTHOGLIDE)
    {'l': '310'}
    """
    return {k: str(v) for k, v in mech.params.items()}


def robot_projection(mech, name: str, *, circle=None, engine: str = "auto",
                     cache=None) -> RobotProjection:
    """The projection ``name`` of a mechanism, labelled with the robot.

    Parameters
    ----------
    mech : Mechanism
        Any mechanism.
    name : str
        One of :data:`SINGULARITY_PROJECTIONS`, or ``"trajectory"`` (then ``circle`` is
        required: Υ and the joint-space curve of
        :func:`~orthoglide_cas.path.projections.mechanism_trajectory`).
    circle : Circle, optional
        The circle of ``"trajectory"``, in the mechanism's pose.
    engine : str, optional
        The elimination engine (default ``"auto"``).
    cache : bool or None, optional
        Read and write the elimination cache (None: the default).

    Returns
    -------
    RobotProjection
        Over ``ℚ``: the elimination as the part ``name``.  Over ``ℚ(h)``: no parts, and the
        :class:`~orthoglide_cas.analysis.assembly_modes.FieldProjection` facts.

    Raises
    ------
    InputError
        An unknown name (:func:`~orthoglide_cas.kinematics.singularity.mechanism_projection`),
        or ``"trajectory"`` without a circle.

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import RPR3
    >>> res = robot_projection(RPR3, "pose-singularity", cache=False)
    >>> res.parts, "over" in str(res.facts)
    ({}, True)
    """
    from orthoglide_cas.kinematics.singularity import mechanism_projection

    params = mechanism_params(mech)
    if name == "trajectory":
        if circle is None:
            raise InputError(f"the trajectory projection of {mech.name} needs a circle")
        from orthoglide_cas.path.projections import mechanism_trajectory

        parts = mechanism_trajectory(mech, circle, engine=engine, cache=cache)
        return RobotProjection("trajectory", None, parts, {}, robot=mech.name, params=params)
    el = mechanism_projection(mech, name, over="field", engine=engine, cache=cache)
    if not mech.algebraic_params:
        return RobotProjection(name, None, {name: el}, {}, robot=mech.name, params=params)
    # over Q(h): the generators other than the minimal polynomial, reduced modulo it, their
    # degree, terms, factors over Q(h) (Trager) and norms over Q; the full polynomials go to
    # the JSON only (the text output hides the facts' "derived" entries)
    from orthoglide_cas.analysis.assembly_modes import FieldProjection

    field = FieldProjection.from_elimination(mech, name, el)
    return RobotProjection(name, None, {}, field.facts(), robot=mech.name, params=params)
