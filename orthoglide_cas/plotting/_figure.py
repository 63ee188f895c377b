"""What every figure of :mod:`orthoglide_cas.plotting` starts from (private): a bare
``Figure``, the colours and dash patterns of the joints and trajectories, the panel grid and
its legend band."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
from matplotlib.figure import Figure

from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.base.paper import TABLE2
from orthoglide_cas.path.trajectory import JointMotion

_AXES = "xyz"
_JOINT_COLORS = ("tab:blue", "tab:orange", "tab:green")
# no red: red is the singular surface of Fig. 3 and the model of Fig. 8
_TRAJ_COLORS = ("tab:blue", "tab:orange", "tab:green", "tab:purple", "tab:cyan",
                "tab:brown", "tab:pink", "tab:gray", "tab:olive", "black")
# five dash patterns told apart at a glance (each has its own number of dashes per period or
# its own on/off ratio): solid, dashed, dash-dot, dotted, dash-dot-dot; each period is short
# enough to show whole in a legend's handle (_HANDLE_LENGTH)
_TRAJ_STYLES = ("-", (0, (4.0, 1.8)), (0, (5.0, 1.5, 1.0, 1.5)), (0, (1.0, 1.5)),
                (0, (5.0, 1.5, 1.0, 1.5, 1.0, 1.5)))
#: Legend handle length (font sizes) of the trajectories' legends: two periods of a pattern.
_HANDLE_LENGTH = 3.2


def new_figure(fig: Figure | None, size: tuple[float, float],
               layout: str | None = "constrained") -> Figure:
    """A bare Figure (no pyplot state), or ``fig`` resized: what every figure starts from.

    ``layout=None`` for the big grids: constrained layout costs ~0.5 s per 15 panels, so
    those are placed by :meth:`Figure.subplots_adjust`.

    Parameters
    ----------
    fig : Figure or None
        The figure to reuse, or None for a new one.
    size : tuple of float
        ``(width, height)`` in inches.
    layout : str or None, optional
        The layout engine (``"constrained"`` by default; None for none).

    Returns
    -------
    Figure
        ``fig`` (resized, its layout engine set) or a new figure not registered with pyplot.

    Examples
    --------
    >>> new_figure(None, (4.0, 3.0)).get_size_inches().tolist()
    [4.0, 3.0]
    """
    if fig is None:
        fig = Figure(figsize=size, layout=layout)
    else:
        fig.set_size_inches(*size)
        fig.set_layout_engine(layout)
    return fig


#: The height (inches) of a second line of a suptitle at fontsize 10.
_TITLE_LINE = 0.19


def _grid_adjust(fig: Figure, rows: int, legend: bool = False, left: float = 0.07,
                 right: float = 0.985, title_lines: int = 1, hspace: float = 0.3) -> None:
    """Place a grid of panels; ``legend`` leaves a band under the suptitle (of
    ``title_lines`` lines) for :func:`_band_legend`."""
    height = fig.get_figheight()
    top = ((0.62 if rows > 1 else 0.72) + (0.3 if legend else 0.0)
           + _TITLE_LINE * (title_lines - 1))
    fig.subplots_adjust(left=left, right=right, bottom=0.5 / height, top=1 - top / height,
                        wspace=0.26, hspace=hspace)


def _band_legend(fig: Figure, handles, ncols: int | None = None, title_lines: int = 1):
    """One legend for the whole figure, in the band between the suptitle and the panels
    (left by :func:`_grid_adjust` with ``legend=True``): never over data."""
    y = 1 - (0.43 + _TITLE_LINE * (title_lines - 1)) / fig.get_figheight()
    return fig.legend(handles=handles, loc="center", ncols=ncols or len(handles), fontsize=8,
                      frameon=False, bbox_to_anchor=(0.5, y), bbox_transform=fig.transFigure,
                      handlelength=_HANDLE_LENGTH)


def _named(motions) -> dict[str, JointMotion]:
    if isinstance(motions, JointMotion):
        return {motions.label or "trajectory": motions}
    if isinstance(motions, Mapping):
        out = dict(motions)
    else:
        out = {m.label or f"trajectory {i + 1}": m for i, m in enumerate(motions)}
    if not out:
        raise InputError("no trajectory to plot")
    for name, m in out.items():
        if not isinstance(m, JointMotion):
            raise InputError(f"{name!r} is not a JointMotion (use trajectory.joint_motion)")
    return out


def _center_text(m: JointMotion) -> str:
    """``at [cx, cy, cz] mm`` for a circle (the centre of its bounding box), ``""`` otherwise.

    Examples
    --------
    >>> from orthoglide_cas.path.trajectory import joint_motion, paper_trajectory
    >>> _center_text(joint_motion(paper_trajectory("T1"), samples=21))
    'at [-80, -80, -140] mm'
    """
    if not (m.label in TABLE2 or m.label.startswith("circle")):
        return ""
    c = 0.5 * (m.X.min(axis=1) + m.X.max(axis=1))
    c = np.where(np.abs(c) < 1e-9, 0.0, np.round(c, 6))
    return "at [" + ", ".join(f"{v:.5g}" for v in c) + "] mm"
