"""Figs. 4-6 (private part of :mod:`orthoglide_cas.plotting`): Cartesian velocities and
accelerations, and the joint positions, velocities and accelerations along trajectories."""

from __future__ import annotations

import re
from collections.abc import Callable

import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from orthoglide_cas.path.trajectory import JointMotion
from orthoglide_cas.plotting._figure import (
    _AXES,
    _HANDLE_LENGTH,
    _JOINT_COLORS,
    _TRAJ_COLORS,
    _TRAJ_STYLES,
    _band_legend,
    _center_text,
    _grid_adjust,
    _named,
    new_figure,
)

# --------------------------------------------------------------------------------------------
# Figs. 4-5: Cartesian rates


def _trajectory_lines(ax, motions: dict, values: Callable[[str, JointMotion], np.ndarray]):
    for idx, (name, m) in enumerate(motions.items()):
        ax.plot(m.t, values(name, m), color=_TRAJ_COLORS[idx % len(_TRAJ_COLORS)],
                linestyle=_TRAJ_STYLES[idx % len(_TRAJ_STYLES)], linewidth=1.4, label=name)


def _same(a: JointMotion, b: JointMotion, attr: str, k: int | None = None) -> bool:
    """Whether two motions draw the same curve of ``attr`` (component ``k``, or all)."""
    u, v = getattr(a, attr), getattr(b, attr)
    if k is not None:
        u, v = u[k], v[k]
    return (a.t.shape == b.t.shape and u.shape == v.shape and np.allclose(a.t, b.t)
            and np.allclose(u, v, rtol=1e-9, atol=1e-9))


def _identical(motions: dict, attr: str) -> bool:
    first, *rest = motions.values()
    return all(_same(first, m, attr) for m in rest)


def _coincident_groups(motions: dict, attr: str, k: int) -> list[list[str]]:
    """The motions' names grouped by coincident curves of component ``k`` of ``attr``."""
    groups: list[list[str]] = []
    for name, m in motions.items():
        for group in groups:
            if _same(motions[group[0]], m, attr, k):
                group.append(name)
                break
        else:
            groups.append([name])
    return groups


def _group_label(group: list[str]) -> str:
    """``"T1–T5 (identical)"`` for three or more consecutively numbered names (T1, T2, T3,
    ...), ``"T1, T3, small (identical)"`` else."""
    if len(group) == 1:
        return group[0]
    parts = [re.fullmatch(r"(.*?)(\d+)", n) for n in group]
    run = (len(group) > 2 and all(parts) and len({m.group(1) for m in parts}) == 1
           and [int(m.group(2)) for m in parts] == list(range(int(parts[0].group(2)),
                                                              int(parts[0].group(2)) + len(group))))
    return (f"{group[0]}–{group[-1]}" if run else ", ".join(group)) + " (identical)"


def _cartesian_rates(motions, attr: str, what: str, unit: str, number: str,
                     fig: Figure | None) -> Figure:
    """Figs. 4-5: one panel per axis.  Coincident curves are drawn once and named together
    (``T1–T5 (identical)``); a component that is zero all along every path is drawn as one
    zero line on the scale of the other panels, and the legend says why it is zero."""
    motions = _named(motions)
    names = list(motions)
    fig = new_figure(fig, (12.0, 3.8), layout=None)
    axes = fig.subplots(1, 3, sharex=True)
    _grid_adjust(fig, 1)
    symbols = ("ẋ", "ẏ", "ż") if attr == "Xd" else ("ẍ", "ÿ", "z\u0308")
    data = [getattr(m, attr) for m in motions.values()]
    peak = max(float(np.max(np.abs(d))) for d in data)
    zero = [all(np.all(np.abs(d[k]) <= 1e-12 * peak) for d in data) for k in range(3)]
    scale = max((float(np.max(np.abs(d[k]))) for d in data for k in range(3) if not zero[k]),
                default=1.0)
    shown = None
    for k, ax in enumerate(axes):
        ax.set_title(f"({'abc'[k]}) {symbols[k]} along {', '.join(motions)}", fontsize=10)
        ax.set_xlabel("t (s)")
        ax.set_ylabel(f"{symbols[k]} ({unit})")
        ax.grid(alpha=0.3)
        if zero[k]:
            planes = all(np.ptp(m.X[k]) == 0 for m in motions.values())
            why = (f":\neach lies in a plane {_AXES[k]} = const"
                   f"\n(parallel to the {_AXES.replace(_AXES[k], '')} plane)" if planes else "")
            group = _group_label(names).replace(" (identical)", "")
            m = next(iter(motions.values()))
            ax.plot(m.t, np.zeros_like(m.t), color="k", linewidth=1.4,
                    label=f"{symbols[k]} = 0 along {group}{why}")
            ax.set_ylim(-1.05 * scale, 1.05 * scale)
            ax.legend(fontsize=8, loc="upper center")
            continue
        groups = _coincident_groups(motions, attr, k)
        for group in groups:
            idx = names.index(group[0])
            merged = len(group) == len(names) > 1
            m = motions[group[0]]
            ax.plot(m.t, getattr(m, attr)[k], linewidth=1.4,
                    color="k" if merged else _TRAJ_COLORS[idx % len(_TRAJ_COLORS)],
                    linestyle="-" if merged else _TRAJ_STYLES[idx % len(_TRAJ_STYLES)],
                    label=_group_label(group))
        if groups != shown:  # a legend where the grouping differs from the last one shown
            # long handles only where dash patterns tell the lines apart
            ax.legend(fontsize=8, handlelength=_HANDLE_LENGTH if len(groups) > 1 else None)
            shown = groups
    axes[0].set_xlim(*_time_range(motions))
    note = " (identical for all the trajectories)" if len(motions) > 1 and _identical(
        motions, attr) else ""
    fig.suptitle(f"Fig. {number}: Cartesian {what} along {', '.join(motions)}{note}",
                 fontsize=11, y=1 - 0.12 / fig.get_figheight())
    return fig


def plot_cartesian_velocities(motions, fig: Figure | None = None) -> Figure:
    """Fig. 4: ẋ, ẏ, ż (mm/s) against t, one line per trajectory (coincident ones drawn once,
    named together: the paper's five circles give one curve, "T1–T5 (identical)", and ż = 0).

    Parameters
    ----------
    motions : JointMotion, mapping of str to JointMotion, or sequence of JointMotion
        The trajectories (:func:`~orthoglide_cas.path.trajectory.joint_motion`), named by the
        mapping's keys or by their labels.
    fig : Figure, optional
        Draw into this figure (resized); default a new one.

    Returns
    -------
    Figure
        A matplotlib figure not registered with pyplot.

    Examples
    --------
    >>> from orthoglide_cas.path.trajectory import joint_motion, paper_trajectory
    >>> fig = plot_cartesian_velocities({"T3": joint_motion(paper_trajectory("T3"), 51)})
    >>> fig.axes[0].get_ylabel(), fig.axes[0].get_xlabel()
    ('ẋ (mm/s)', 't (s)')
    """
    return _cartesian_rates(motions, "Xd", "velocities", "mm/s", "4", fig)


def plot_cartesian_accelerations(motions, fig: Figure | None = None) -> Figure:
    """Fig. 5: ẍ, ÿ, z̈ (mm/s²) against t, one line per trajectory (coincident ones drawn
    once, as in :func:`plot_cartesian_velocities`).

    Parameters
    ----------
    motions : JointMotion, mapping of str to JointMotion, or sequence of JointMotion
        The trajectories (:func:`~orthoglide_cas.path.trajectory.joint_motion`), named by the
        mapping's keys or by their labels.
    fig : Figure, optional
        Draw into this figure (resized); default a new one.

    Returns
    -------
    Figure
        A matplotlib figure not registered with pyplot.

    Examples
    --------
    >>> from orthoglide_cas.path.trajectory import joint_motion, paper_trajectory
    >>> fig = plot_cartesian_accelerations({"T3": joint_motion(paper_trajectory("T3"), 51)})
    >>> fig.axes[2].get_ylabel()
    'z̈ (mm/s²)'
    """
    return _cartesian_rates(motions, "Xdd", "accelerations", "mm/s²", "5", fig)


# --------------------------------------------------------------------------------------------
# Fig. 6: joint motion


def _time_grid(fig: Figure, motions: dict) -> np.ndarray:
    """The n × 3 panels of Figs. 6 and 8, one row per motion, each row's time axis exactly its
    motion's ``[t0, t1]``: shared by every panel when the motions have the same time range,
    else per row (a 0.8 s path is never drawn on a 1.2 s axis), each row with its ticks.

    Examples
    --------
    >>> from orthoglide_cas.path.trajectory import Segment, joint_motion
    >>> ms = {n: joint_motion(Segment((0, 0, 0), (10, 0, 0), duration=d), samples=11)
    ...       for n, d in (("a", 1.2), ("b", 0.8))}
    >>> axes = _time_grid(new_figure(None, (6.0, 4.0), layout=None), ms)
    >>> [tuple(float(v) for v in axes[r, 2].get_xlim()) for r in range(2)]
    [(0.0, 1.2), (0.0, 0.8)]
    """
    spans = [_span(m) for m in motions.values()]
    axes = fig.subplots(len(motions), 3, sharex=True if _same_span(motions) else "row",
                        squeeze=False)
    for r, (t0, t1) in enumerate(spans):
        axes[r, 0].set_xlim(t0, t1)
    return axes


def _span(m: JointMotion) -> tuple[float, float]:
    return float(m.t[0]), float(m.t[-1])


def _time_range(motions: dict) -> tuple[float, float]:
    """The time axis of panels that draw every motion: from the first start to the last end."""
    spans = [_span(m) for m in motions.values()]
    return min(a for a, _ in spans), max(b for _, b in spans)


def _same_span(motions: dict) -> bool:
    """Whether every motion runs over the same time interval."""
    return len({_span(m) for m in motions.values()}) == 1


def plot_joint_motion(motions, fig: Figure | None = None) -> Figure:
    """Fig. 6: ρ_i (mm), ρ̇_i (mm/s), ρ̈_i (mm/s²) per trajectory: a grid of n × 3 panels.

    Rows are trajectories (named in the panel titles with their centre), columns (a) joint
    positions, (b) velocities, (c) accelerations; three lines ρ1, ρ2, ρ3 per panel, in the
    same colour per joint everywhere, named once in a legend above the panels.

    Parameters
    ----------
    motions : JointMotion, mapping of str to JointMotion, or sequence of JointMotion
        The trajectories (:func:`~orthoglide_cas.path.trajectory.joint_motion`), named by the
        mapping's keys or by their labels.
    fig : Figure, optional
        Draw into this figure (resized); default a new one.

    Returns
    -------
    Figure
        A matplotlib figure not registered with pyplot.

    Examples
    --------
    >>> from orthoglide_cas.path.trajectory import joint_motion, paper_trajectory
    >>> fig = plot_joint_motion({"T1": joint_motion(paper_trajectory("T1"), 51)})
    >>> [ax.get_ylabel() for ax in fig.axes]
    ['ρ (mm)', 'ρ̇ (mm/s)', 'ρ̈ (mm/s²)']
    """
    motions = _named(motions)
    n = len(motions)
    fig = new_figure(fig, (12.0, 2.5 * n + 0.8), layout=None)
    axes = _time_grid(fig, motions)
    _grid_adjust(fig, n, legend=True, hspace=0.3 if _same_span(motions) else 0.4)
    columns = (("rho", "ρ", "mm", "positions"), ("rhod", "ρ̇", "mm/s", "velocities"),
               ("rhodd", "ρ̈", "mm/s²", "accelerations"))
    for r, (name, m) in enumerate(motions.items()):
        for c, (attr, sym, unit, what) in enumerate(columns):
            ax = axes[r, c]
            data = getattr(m, attr)
            for i in range(3):
                ax.plot(m.t, data[i], color=_JOINT_COLORS[i], linewidth=1.3,
                        label=f"{sym}{'₁₂₃'[i]}")
            ax.set_title(f"({'abc'[c]}{r + 1}) {name} {_center_text(m)}".rstrip()
                         + f": joint {what}", fontsize=9)
            ax.set_ylabel(f"{sym} ({unit})")
            ax.grid(alpha=0.3)
            if r == n - 1:
                ax.set_xlabel("t (s)")
    # the colours mean the same joint in every panel: one legend, above the panels
    _band_legend(fig, [Line2D([], [], color=_JOINT_COLORS[i], linewidth=1.6,
                              label=f"joint {i + 1}: ρ{s}, ρ̇{s}, ρ̈{s}")
                       for i, s in enumerate("₁₂₃")])
    fig.suptitle(f"Fig. 6: joint positions, velocities and accelerations along "
                 f"{', '.join(motions)}", fontsize=11, y=1 - 0.12 / fig.get_figheight())
    return fig
