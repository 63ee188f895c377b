"""Non-singular changes of assembly mode: cusps of a joint-space section, loops around them.

A robot is **cuspidal** when it can move from one assembly mode (one DKP solution) to another
without meeting a parallel singularity ``det A_square = 0``: the sign of ``det A`` then does not
tell the modes apart.  For a planar 3-RPR the mechanism is a **cusp** of the joint-space
singular curve: at a point where the DKP has a *triple* solution, three solutions meet; near
it, inside the cusp's horn, three of them are real, and a loop in joint space around the cusp
lifts to a path that leaves on the lowest of the three and comes back on the highest (or the
reverse), crossing the singular curve only where the *other* two meet (Zein, Wenger & Chablat
2008, "Non-singular assembly-mode changing motions for 3-RPR parallel manipulators", the same
geometry as :data:`~orthoglide_cas.mechanisms.RPR3`).

The functions:

:func:`cusp_points` (the 3-RPR: its DKP sextic)
    The cusps of the section ``ρ_i = value`` (exact), as the real solutions ``(t, ρ_j, ρ_k)``
    of ``S = ∂S/∂t = ∂²S/∂t² = 0``, ``S`` the sextic in ``t = tan(φ/2)`` over ``ℚ(h)``
    (:func:`~orthoglide_cas.mechanisms.rpr3.dkp_univariate`).  Exact where it pays, certified
    where numbers are needed (see its docstring).
:func:`assembly_mode_change` (any mechanism whose DKP solver and :func:`solvers.track` work)
    A circle in the plane of two joints around a point, the DKP solutions at its first sample,
    each followed once around by :func:`orthoglide_cas.kinematics.solvers.track` (a Krawczyk test
    per
    segment), then a second, independent chain of boxes on which ``det A`` is evaluated in
    ball arithmetic, and a proof that the loop's end is another assembly mode than its start
    (disjoint Krawczyk boxes at the same joints).
:func:`choose_radius`
    The smallest of a few radii whose loop proves a change (and why the smallest).
:func:`loop_path`, :func:`singular_trace`
    The closed joint circle; the section's singular set sampled in floats (for figures:
    ``orthoglide-cas cusp --output``).

The parts (private modules, each importable on its own; this package re-exports the API):

``_cusps``
    :class:`Cusp`, :class:`CuspPoints`, :func:`cusp_points`, ``CUSP_PRECISION``; the pose
    and horn direction of a certified cusp.
``_section``
    The sextic on one section (``_Section``; the symbolic sextic, cached per mechanism), the
    exact real roots, the univariate eliminants and the test at ``t = ∞``, the Krawczyk test
    of the cusp system, the exact test ``D(t₀) = 0``.
``_boxes``
    The mechanism on balls (``_BallSystem``), a Krawczyk box per segment with the joints as
    balls, bisected where needed, and the chain of boxes with det A_square on each.
``_loop``
    :func:`loop_path`, :class:`LoopAttempt`, the float screening and the modes' order, one
    start mode followed once around with every claim decided.
``_change``
    :class:`ModeChange`, :func:`assembly_mode_change`, :func:`choose_radius`,
    :data:`DEFAULT_RADII`.
``_trace``
    :class:`SingularTrace`, :func:`singular_trace`.
``_common``
    The ``flint`` precision context, the mechanism check, a joint's index.

Examples
--------
The literature robot's section ``ρ1 = 14.98`` has six cusps; a circle of 0.25 mm around the
second lifts, from mode 4 of the six at its first sample, to mode 1, every segment certified
and det A < 0 throughout (about 10 s; :func:`cusp_points` is kept per process):

>>> from orthoglide_cas.mechanisms import RPR3
>>> cusps = cusp_points(RPR3, "rho1", "14.98")
>>> change = assembly_mode_change(RPR3, cusps[1], radius=0.25, samples=100)
>>> change.status, change.start_mode, change.end_mode, len(change.modes)
('proved', 4, 1, 6)
>>> [c.status for c in change.claims]
['proved', 'proved', 'proved', 'proved', 'proved', 'proved']
"""

from __future__ import annotations

# The ``X as X`` imports are not in __all__ but stay importable from here: the precision
# constant (a module-level name of the former single module) and the private helpers that
# tests/analysis/test_cuspidal.py reaches.
from orthoglide_cas.analysis.cuspidal._boxes import _ball_system as _ball_system
from orthoglide_cas.analysis.cuspidal._change import (
           DEFAULT_RADII,
           ModeChange,
           assembly_mode_change,
           choose_radius,
)
from orthoglide_cas.analysis.cuspidal._cusps import CUSP_PRECISION as CUSP_PRECISION
from orthoglide_cas.analysis.cuspidal._cusps import Cusp, CuspPoints, cusp_points
from orthoglide_cas.analysis.cuspidal._loop import LoopAttempt, loop_path
from orthoglide_cas.analysis.cuspidal._section import _symbolic_sextic as _symbolic_sextic
from orthoglide_cas.analysis.cuspidal._trace import SingularTrace, singular_trace

__all__ = ["Cusp", "CuspPoints", "cusp_points", "loop_path", "LoopAttempt", "ModeChange",
           "assembly_mode_change", "choose_radius", "DEFAULT_RADII", "SingularTrace",
           "singular_trace"]
