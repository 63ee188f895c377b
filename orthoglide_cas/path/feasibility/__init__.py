"""Feasibility of a path: inside the workspace and the joint ranges, det A ≠ 0, det B ≠ 0.

Two layers, used by every numeric stage in this order:

* the **sampled chain** (:mod:`._sampled`): the checks on the samples of one or many paths,
  vectorised, each path getting its first failing check and sample;
* the **decision** (:func:`decide_path`): for circles and segments, whether the path stays
  feasible for *all* t, not just at the samples, decided exactly (root counting on the path's
  rational parametrisation) or certified (ball arithmetic).  The Orthoglide's decision is
  :mod:`._orthoglide`; any other mechanism's is :mod:`._mechanism`; which one a robot gets is
  chosen by the path layer's one dispatch (:mod:`orthoglide_cas.path._routes`).

Examples
--------
>>> from orthoglide_cas.path.trajectory import Circle, paper_trajectory
>>> decide_path(paper_trajectory("T5")).status
'ok'
>>> res = decide_path(Circle((100, 100, 160), radius=14.321523982855124))
>>> res.status, res.method
('singular', 'exact')
"""

from __future__ import annotations

from orthoglide_cas.mechanisms import ORTHOGLIDE
from orthoglide_cas.path._curves import Circle
from orthoglide_cas.path.feasibility._conic import exact_data
from orthoglide_cas.path.feasibility._mechanism import decide_mechanism_path
from orthoglide_cas.path.feasibility._orthoglide import decide_orthoglide_path
from orthoglide_cas.path.feasibility._sampled import (
    SINGULAR_TOLERANCE,
    SampledVerdict,
    branch_samples,
    mechanism_samples,
    orthoglide_samples,
    relative_det,
    relative_det_b,
)
from orthoglide_cas.path.feasibility._verdict import STATUSES, Feasibility

__all__ = ["Feasibility", "STATUSES", "decide_path", "decide_circle", "decide_orthoglide_path",
           "decide_mechanism_path", "SINGULAR_TOLERANCE", "SampledVerdict", "branch_samples",
           "orthoglide_samples", "mechanism_samples", "relative_det", "relative_det_b",
           "exact_data"]


def decide_path(traj, mode=None, robot=ORTHOGLIDE) -> Feasibility | None:
    """Decide whether a circle or segment stays feasible for all t in [0, T].

    Parameters
    ----------
    traj : Circle or Segment
        Other path objects return ``None`` (no decision available).
    mode : working mode (sign string or tuple); default the robot's home mode
    robot : Orthoglide or Mechanism

    Returns
    -------
    Feasibility or None
        The first failing check in the order workspace, serial (det(B) = 0), joint range,
        parallel singularity (det(A) = 0); ``status == "ok"`` when all hold on the whole path.
        None when no decision is available for this path or mechanism.

    Examples
    --------
    >>> from orthoglide_cas.path.trajectory import Circle, Segment
    >>> decide_path(Circle((280, 0, 100))).status
    'workspace'
    >>> decide_path(Circle((100, 100, 100), radius=100)).detail[:35]
    'meets a parallel singularity (det(A'
    >>> decide_path(Segment((0, 0, 0), (30, 0, 0))).ok
    True
    """
    # imported here: the dispatch imports this package's submodules, so importing it first
    # must not come back here
    from orthoglide_cas.path._routes import ops

    o, og, mech = ops(robot)
    return o.decide(traj, mode, og or mech)


def decide_circle(center, radius, plane="xy", mode=None, robot=ORTHOGLIDE) -> Feasibility | None:
    """:func:`decide_path` for the circle of the given centre, radius and plane.

    Parameters
    ----------
    center : sequence of float
        The centre, mm.
    radius : float
        mm.
    plane : str, optional
        The circle's plane: two of the letters x, y, z (see :class:`~orthoglide_cas.path.trajectory.
        Circle`).
    mode : optional
        The working mode (None: the default, or the mechanism's home mode).
    robot : Orthoglide or Mechanism, optional

    Returns
    -------
    Feasibility or None
        As :func:`decide_path`.

    Examples
    --------
    >>> decide_circle((0, 0, 0), 40).ok
    True
    """
    return decide_path(Circle(tuple(center), radius, plane), mode, robot)
