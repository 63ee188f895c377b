"""The default cusp of a mode-changing loop: the one nearest the robot's home joints in the
section plane (the plane of the two free joints of :func:`orthoglide_cas.analysis.cuspidal.
cusp_points`)."""

from __future__ import annotations

import math

__all__ = ["nearest_cusp"]


def nearest_cusp(mech, cusps) -> int:
    """Index of the cusp nearest the mechanism's home joints in the section plane.

    Parameters
    ----------
    mech : Mechanism
        The mechanism (its :attr:`home_joints`).
    cusps : sequence of Cusp
        The cusps of one section (each with ``joints`` and the free joints' ``plane``), not
        empty.

    Returns
    -------
    int
        The index into ``cusps`` of the nearest one (the first of equally near ones).

    Examples
    --------
    >>> from types import SimpleNamespace as NS
    >>> mech = NS(home_joints=(0, 10, 10))
    >>> cusps = [NS(joints=(0, 1, 1), plane=(1, 2)), NS(joints=(0, 9, 12), plane=(1, 2))]
    >>> nearest_cusp(mech, cusps)
    1
    """
    home = [float(v) for v in mech.home_joints]
    p, q = cusps[0].plane
    return min(range(len(cusps)), key=lambda k: math.hypot(cusps[k].joints[p] - home[p],
                                                           cusps[k].joints[q] - home[q]))
