"""The paper's figures, drawn with matplotlib (headless-safe: nothing here calls ``plt.show``).

Every function returns a :class:`matplotlib.figure.Figure`.  By default it is a bare
``Figure`` that does not touch pyplot's global state (so it works under any backend, Agg
included, and is garbage-collected normally); pass ``fig=plt.figure()`` to draw into a pyplot
figure you want to show interactively.  No mathematics lives here: the numbers come from
:mod:`orthoglide_cas.path.trajectory`, :mod:`orthoglide_cas.kinematics` and
:mod:`orthoglide_cas.errors`.

====================================  ==============================================
function                              paper
====================================  ==============================================
:func:`plot_workspace`                Fig. 3: workspace, parallel singular surface, circles;
                                      (b) their section x = y and T5's closest approach
:func:`plot_cartesian_velocities`     Fig. 4: Cartesian velocities
:func:`plot_cartesian_accelerations`  Fig. 5: Cartesian accelerations
:func:`plot_joint_motion`             Fig. 6: joint positions, velocities, accelerations
:func:`plot_joint_errors`             Fig. 8: modeled joint errors (Eq. 12)
:func:`plot_cartesian_errors`         Fig. 9: Cartesian errors (Eq. 15)
====================================  ==============================================

The singular surface of Fig. 3
------------------------------
A pose X is a parallel singularity of the working mode ``m`` iff ``det A(X, IKP_m(X)) = 0``.
:func:`singular_slices` extracts that zero set as contour lines on three stacks of planar
slices (``x``, ``y`` and ``z`` constant) with :mod:`contourpy` (matplotlib's own contouring
engine), which draws as a wire cage on the surface.  Pass ``polynomial=`` (a sympy expression in
``x, y, z`` such as the eliminated ξ(X), or any vectorised callable ``f(x, y, z)``) to draw
that polynomial's zero set instead; ξ(X) is the projection for all eight working modes, so it
shows more sheets than the default mode's surface.

Panel (b) is the section of the same surfaces by the plane ``x = y``, which holds the five
circles' centres: there the gap between T5 and ``det A = 0`` (the paper's point: the circle
closest to the singular surface has the largest errors) is drawn to scale and measured.

Examples
--------
>>> from orthoglide_cas.path.trajectory import joint_motion, paper_trajectories
>>> motions = {n: joint_motion(t, samples=101) for n, t in paper_trajectories().items()}
>>> fig = plot_cartesian_errors(motions)
>>> [ax.get_ylabel() for ax in fig.axes]
['Δx (mm)', 'Δy (mm)', 'Δz (mm)']
"""

from __future__ import annotations

from orthoglide_cas.plotting._errors import plot_cartesian_errors, plot_joint_errors
from orthoglide_cas.plotting._figure import new_figure
from orthoglide_cas.plotting._motion import (
    plot_cartesian_accelerations,
    plot_cartesian_velocities,
    plot_joint_motion,
)
from orthoglide_cas.plotting._paper import (
    FIGURE_FORMATS,
    FIGURES,
    paper_figures,
    paper_motions,
    save_figures,
    xi_polynomial,
)
from orthoglide_cas.plotting._workspace import plot_workspace, singular_function, singular_slices
from orthoglide_cas.plotting.design import plot_fit, plot_map

__all__ = [
    "FIGURE_FORMATS",
    "FIGURES",
    "new_figure",
    "singular_function",
    "singular_slices",
    "paper_motions",
    "plot_workspace",
    "plot_cartesian_velocities",
    "plot_cartesian_accelerations",
    "plot_joint_motion",
    "plot_joint_errors",
    "plot_cartesian_errors",
    "paper_figures",
    "save_figures",
    "xi_polynomial",
    "plot_map",
    "plot_fit",
]
