"""Figs. 8-9 (private part of :mod:`orthoglide_cas.plotting`): modeled joint errors
(Eq. 12) and Cartesian errors (Eq. 15) along trajectories, with the paper's published
ranges and maxima."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from orthoglide_cas.base.paper import TABLE1, TABLE2, table2_value
from orthoglide_cas.errors import (
    PAPER_MODEL,
    PAPER_SCALE,
    ErrorModel,
    joint_errors,
    trajectory_errors,
)
from orthoglide_cas.plotting._figure import (
    _AXES,
    _TRAJ_COLORS,
    _band_legend,
    _center_text,
    _grid_adjust,
    _named,
    new_figure,
)
from orthoglide_cas.plotting._motion import _same_span, _time_grid, _time_range, _trajectory_lines

# --------------------------------------------------------------------------------------------
# Figs. 8-9: errors


def _unit(scale: float) -> str:
    return "mm" if scale == PAPER_SCALE else f"{scale:g} × k-units"


def _model_ylabel(scale: float) -> str:
    """What Fig. 8's panels draw, said once for the grid (its ``supylabel``): which multiple
    of Eq. 12, in what unit, and in the paper's scale what the Table 2 convention is.

    Examples
    --------
    >>> _model_ylabel(1.0)
    'Δρᵐ = 1 × Eq. 12 (k-units)'
    """
    if scale == PAPER_SCALE:
        return ("Δρᵐ = 10³ × Eq. 12 (mm), the Table 2 convention: Eq. 12's output (k's of "
                "Eq. 13 on ρ̇ in mm/s, ρ̈ in mm/s²) taken as metres, drawn in mm")
    return f"Δρᵐ = {scale:g} × Eq. 12 (k-units)"


def _k_text(model, scale: float) -> str:
    """The model's constants with their units: with ρ̇ in mm/s and ρ̈ in mm/s², k1 is in the
    output's unit u, k2 in u per mm/s, k3 in u per mm/s²; u is the metre in the Table 2
    convention (``scale`` = 10³, the output drawn in mm), the k's own unit otherwise.

    Examples
    --------
    >>> _k_text(PAPER_MODEL, PAPER_SCALE)
    'k1 = 4e-05 m, k2 = 5e-07 m·s/mm, k3 = 2.4e-07 m·s²/mm'
    >>> _k_text(ErrorModel(1, 2, 3), 1.0)
    'k1 = 1 u, k2 = 2 u·s/mm, k3 = 3 u·s²/mm (u: the unit of the output)'
    """
    k = getattr(model, "k", None)
    if k is None:
        return f"model {getattr(model, '__name__', type(model).__name__)}"
    u = "m" if scale == PAPER_SCALE else "u"
    text = f"k1 = {k[0]:g} {u}, k2 = {k[1]:g} {u}·s/mm, k3 = {k[2]:g} {u}·s²/mm"
    return text if scale == PAPER_SCALE else text + " (u: the unit of the output)"


def plot_joint_errors(motions, model: ErrorModel = PAPER_MODEL, scale: float = PAPER_SCALE,
                      show_table1: bool = True, fig: Figure | None = None) -> Figure:
    """Fig. 8-like: the modeled joint errors ``Δρ_i = k1 + k2 ρ̇_i + k3 ρ̈_i`` per trajectory.

    A grid of n × 3 panels (rows trajectories, columns Δρ1, Δρ2, Δρ3), in the paper's Table 2
    convention (``scale`` × the model with the k's as printed, labelled mm).  The measured
    series of the paper's Fig. 8 are not published; with ``show_table1`` the measured minimum
    and maximum of Table 1 (µm, converted to mm) are drawn as dotted lines for the paper's
    trajectories, for comparison.  The unit is said once per row (``Δρᵐ (mm)``, left column);
    the figure's left edge says which multiple of Eq. 12 is drawn and states the convention,
    the title gives the k's with their units.

    Parameters
    ----------
    motions : JointMotion, mapping of str to JointMotion, or sequence of JointMotion
        The trajectories (:func:`~orthoglide_cas.path.trajectory.joint_motion`), named by the
        mapping's keys or by their labels.
    model : ErrorModel, optional
        The joint error model (default Eq. 12 with Eq. 13's constants).
    scale : float, optional
        The factor on the model's output (default the Table 2 convention, 10³: mm as labelled).
    show_table1 : bool, optional
        Draw Table 1's measured minimum and maximum of the paper's trajectories (only at the
        default ``scale``).
    fig : Figure, optional
        Draw into this figure (resized); default a new one.

    Returns
    -------
    Figure
        A matplotlib figure not registered with pyplot.

    Examples
    --------
    >>> from orthoglide_cas.path.trajectory import joint_motion, paper_trajectory
    >>> fig = plot_joint_errors({"T2": joint_motion(paper_trajectory("T2"), 51)})
    >>> [ax.get_ylabel() for ax in fig.axes]
    ['Δρᵐ (mm)', '', '']
    """
    motions = _named(motions)
    n = len(motions)
    fig = new_figure(fig, (12.0, 2.5 * n + 1.1), layout=None)
    axes = _time_grid(fig, motions)
    _grid_adjust(fig, n, legend=True, left=0.085, title_lines=2,
                 hspace=0.3 if _same_span(motions) else 0.4)
    table1 = False
    for r, (name, m) in enumerate(motions.items()):
        e = scale * joint_errors(m, model)
        for i in range(3):
            ax = axes[r, i]
            ax.plot(m.t, e[i], color="tab:red", linewidth=1.3, label="model (Eq. 12)")
            if show_table1 and name in TABLE1 and scale == PAPER_SCALE:
                lo, hi, _ = TABLE1[name][f"rho{i + 1}"]
                for value in (lo, hi):
                    ax.axhline(float(value) / 1000.0, color="k", linestyle=":", linewidth=1.0,
                               label="_table1")
                table1 = True
            ax.set_title(f"({'abc'[i]}{r + 1}) {name} {_center_text(m)}".rstrip()
                         + f": Δρ{'₁₂₃'[i]}ᵐ", fontsize=9)
            if i == 0:  # one unit for the whole grid: said once per row, on the left
                ax.set_ylabel(f"Δρᵐ ({_unit(scale)})")
            ax.grid(alpha=0.3)
            if r == n - 1:
                ax.set_xlabel("t (s)")
    handles = [Line2D([], [], color="tab:red", linewidth=1.6, label="model (Eq. 12)")]
    if table1:
        handles.append(Line2D([], [], color="k", linestyle=":", linewidth=1.2,
                              label="Table 1: measured min and max (µm, drawn in mm)"))
    _band_legend(fig, handles, title_lines=2)
    fig.supylabel(_model_ylabel(scale), x=0.006, fontsize=9, ha="left")
    what = ("10³ × model, labelled mm: the convention of Table 2" if scale == PAPER_SCALE
            else f"{scale:g} × model")
    fig.suptitle(
        f"Fig. 8: modeled joint errors Δρᵐ = k1 + k2 ρ̇ + k3 ρ̈ (Eq. 12) along "
        f"{', '.join(motions)}\n{what}; {_k_text(model, scale)}", fontsize=10,
        y=1 - 0.12 / fig.get_figheight())
    return fig


def _spread(targets: np.ndarray, gap: float) -> np.ndarray:
    """Positions as close as possible to the sorted ``targets`` and at least ``gap`` apart:
    overlapping runs are merged and centred on their targets' mean (label placement)."""
    clusters = [[float(v)] for v in targets]
    while True:
        placed = [np.mean(c) + gap * (np.arange(len(c)) - (len(c) - 1) / 2) for c in clusters]
        for i in range(len(clusters) - 1):
            if placed[i + 1][0] - placed[i][-1] < gap - 1e-9:
                clusters[i:i + 2] = [clusters[i] + clusters[i + 1]]
                break
        else:
            return np.concatenate(placed) if placed else np.array([])


def _published_maxima(ax, marks: list[tuple[str, float, str]], size: float = 5.5) -> None:
    """Table 2's maxima as black triangles on the right spine of ``ax``, outside the data,
    pointing at their value; close ones are staggered outwards, and each is named (in the
    trajectory's colour) further right, labels spread so that none overlap."""
    from matplotlib.transforms import ScaledTranslation, blended_transform_factory

    if not marks:
        return
    fig = ax.get_figure()
    edge = blended_transform_factory(ax.transAxes, ax.transData)
    lo, hi = ax.get_ylim()
    points_per_unit = ax.get_position().height * fig.get_figheight() * 72.0 / (hi - lo)
    order = sorted(range(len(marks)), key=lambda i: marks[i][1])
    columns: list[float] = []  # the last value (points) placed in each column of markers
    column_of = {}
    for i in order:
        y = marks[i][1] * points_per_unit
        c = next((c for c, last in enumerate(columns) if y - last >= size + 0.5), len(columns))
        columns[c:c + 1] = [y]
        column_of[i] = c
    for i, (name, value, _) in enumerate(marks):
        shift = ScaledTranslation((size / 2 + 1 + column_of[i] * (size + 1.5)) / 72.0, 0,
                                  fig.dpi_scale_trans)
        ax.plot([1.0], [value], linestyle="none", marker="<", markersize=size, color="k",
                markeredgewidth=0, clip_on=False, transform=edge + shift, zorder=5,
                label=f"_table2 {name}")
    fontsize = 7.5
    spread = _spread(np.array([marks[i][1] for i in order]) * points_per_unit, fontsize * 1.15)
    x_text = (len(columns) * (size + 1.5) + 2.5) / 72.0
    for i, y in zip(order, spread, strict=True):
        ax.text(1.0, y / points_per_unit, marks[i][0], color=marks[i][2], fontsize=fontsize,
                fontweight="bold", ha="left", va="center", clip_on=False,
                transform=edge + ScaledTranslation(x_text, 0, fig.dpi_scale_trans))


def plot_cartesian_errors(motions, model: ErrorModel = PAPER_MODEL, scale: float = PAPER_SCALE,
                          show_table2: bool = True, fig: Figure | None = None) -> Figure:
    """Fig. 9: the Cartesian errors Δx, Δy, Δz of Eq. 15 along each trajectory.

    Three panels (x, y, z), one line per trajectory, in the paper's Table 2 convention.  With
    ``show_table2`` the maxima printed in Table 2 for the paper's trajectories are drawn as
    black triangles on each panel's right edge (outside the data), each named in its
    trajectory's colour; the legend calls them "Table 2 (published max)".

    Parameters
    ----------
    motions : JointMotion, mapping of str to JointMotion, or sequence of JointMotion
        The trajectories (:func:`~orthoglide_cas.path.trajectory.joint_motion`), named by the
        mapping's keys or by their labels.
    model : ErrorModel, optional
        The joint error model (default Eq. 12 with Eq. 13's constants).
    scale : float, optional
        The factor on the model's output (default the Table 2 convention, 10³: mm as labelled).
    show_table2 : bool, optional
        Mark Table 2's published maxima of the paper's trajectories.
    fig : Figure, optional
        Draw into this figure (resized); default a new one.

    Returns
    -------
    Figure
        A matplotlib figure not registered with pyplot.

    Examples
    --------
    >>> from orthoglide_cas.path.trajectory import joint_motion, paper_trajectory
    >>> m = joint_motion(paper_trajectory("T5"))
    >>> fig = plot_cartesian_errors({"T5": m})
    >>> round(float(fig.axes[1].lines[0].get_ydata().max()), 1)   # Table 2: 3.20
    3.2
    >>> round(float(fig.axes[1].lines[1].get_ydata()[0]), 2)      # its published maximum
    3.2
    """
    motions = _named(motions)
    dX = {name: trajectory_errors(m, model, scale).series["dX"] for name, m in motions.items()}
    fig = new_figure(fig, (12.0, 4.6), layout=None)
    axes = fig.subplots(1, 3, sharex=True)
    _grid_adjust(fig, 1, legend=True, right=0.965, title_lines=2)
    fig.subplots_adjust(wspace=0.34)
    unit = _unit(scale)
    published = show_table2 and scale == PAPER_SCALE and any(n in TABLE2 for n in motions)
    for k, ax in enumerate(axes):
        _trajectory_lines(ax, motions, lambda name, _, k=k: dX[name][k])
        marks = [(name, table2_value(TABLE2[name][_AXES[k]][0]),
                  _TRAJ_COLORS[idx % len(_TRAJ_COLORS)])
                 for idx, name in enumerate(motions) if published and name in TABLE2]
        top = max([float(np.max(v[k])) for v in dX.values()] + [v for _, v, _ in marks])
        ax.set_ylim(0.0, 1.08 * top if top > 0 else 1.0)
        ax.set_title(f"({'abc'[k]}) Δ{_AXES[k]} along {', '.join(motions)}", fontsize=10)
        ax.set_xlabel("t (s)")
        ax.set_ylabel(f"Δ{_AXES[k]} ({unit})")
        ax.grid(alpha=0.3)
        _published_maxima(ax, marks)
    axes[0].set_xlim(*_time_range(motions))
    handles = [line for line in axes[0].lines if line.get_label() in motions]
    if published:
        handles.append(Line2D([], [], linestyle="none", marker="<", markersize=5.5, color="k",
                              markeredgewidth=0, label="Table 2 (published max)"))
    _band_legend(fig, handles, title_lines=2)
    what = ("10³ × output, labelled mm: the convention of Table 2" if scale == PAPER_SCALE
            else f"{scale:g} × output")
    fig.suptitle(f"Fig. 9: Cartesian errors (Eq. 15) along {', '.join(motions)}\n{what}; "
                 f"{_k_text(model, scale)}", fontsize=10, y=1 - 0.12 / fig.get_figheight())
    return fig
