"""The figure of :mod:`orthoglide_cas.analysis.cuspidal` (private): a certified non-singular change
of
assembly mode of a 3-RPR around a cusp.

(a) The joint-space section (the two free joints, mm): the singular curve (the image of the
pose-space singular set, :func:`~orthoglide_cas.analysis.cuspidal.singular_trace`) and the certified
cusps.  (b) The section's pose space: with one leg's length fixed its platform point runs on a
circle, so a pose is ``(θ, φ)`` (θ the polar angle of that leg, φ the platform's, rad); the
singular set's trace, the lifted path (direction arrows), the assembly modes at the loop's
joints and the start and end modes, labelled.  (c) The loop around the chosen cusp, to scale
(its start and direction).  (d) |det A| along the lifted path, with the certified lower bound
of each segment: the path that runs close to the singular set in (b) stays clear of it.

Like :mod:`orthoglide_cas.plotting`: a bare :class:`matplotlib.figure.Figure` (no pyplot
state, any backend, Agg included) unless ``fig=`` is given; the numbers come from
:mod:`orthoglide_cas.analysis.cuspidal`.

Examples
--------
>>> from orthoglide_cas.mechanisms import RPR3
>>> from orthoglide_cas.analysis.cuspidal import assembly_mode_change
>>> change = assembly_mode_change(RPR3, [14.98, 15.38, 12.0], 0.05, 16, start=1)
>>> fig = plot_cusp_loop(change)
>>> [ax.get_xlabel() for ax in fig.axes[:2]]
['ρ2 (mm)', 'θ, polar angle of A1B1 (rad)']
>>> fig.axes[3].get_ylabel()
'|det A| (mm⁴)'
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator

from orthoglide_cas.mechanisms import get
from orthoglide_cas.plotting._figure import new_figure
from orthoglide_cas.plotting.sections import joint_label

__all__ = ["plot_cusp_loop", "save_figure", "SINGULAR_COLOR", "PATH_COLOR"]

#: The singular curve and surface (red, as the singular surface of the paper's Fig. 3).
SINGULAR_COLOR = "tab:red"
#: The loop and the lifted path.
PATH_COLOR = "tab:blue"
_START, _END = "tab:green", "tab:purple"




def _arrow(ax, xs, ys, at: float, color: str) -> None:
    """An arrowhead on the polyline ``(xs, ys)`` at the fraction ``at`` of its samples."""
    n = len(xs)
    k = int(np.clip(round(at * (n - 1)), 0, n - 2))
    ax.annotate("", xy=(xs[k + 1], ys[k + 1]), xytext=(xs[k], ys[k]),
                arrowprops={"arrowstyle": "-|>", "color": color, "lw": 1.5,
                            "mutation_scale": 16, "shrinkA": 0, "shrinkB": 0})


def _centred(theta: np.ndarray, ref: float) -> np.ndarray:
    """θ shifted into ``(ref − π, ref + π]``."""
    return ref + np.mod(theta - ref + np.pi, 2 * np.pi) - np.pi


def _det_trace(change, mech) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """|det A| along the lifted path: ``(t, float |det A| at the samples, segment edges,
    certified lower bound per segment)``; ``t`` is the fraction of the loop from its start.

    The bound is the ball-arithmetic enclosure of det A on the chain of boxes holding each
    segment's poses (:attr:`ModeChange.det_bounds`): the smallest ``|bound|`` of the
    segment's boxes where none contains 0, else 0 (nothing certified)."""
    n = change.rho.shape[1] - 1
    t = np.arange(n + 1) / n
    with np.errstate(all="ignore"):
        values = np.abs(np.asarray(mech.det_a(change.poses, change.rho), dtype=float))
    lower = np.full(n, np.nan)
    bounds = np.asarray(change.det_bounds, dtype=float).reshape(-1, 2)
    segs = np.asarray(change.box_segment, dtype=int).ravel()
    for k in range(n):
        b = bounds[segs == k]
        if b.size:
            sure = np.all(b[:, 0] * b[:, 1] > 0)
            lower[k] = float(np.min(np.abs(b))) if sure else 0.0
    return t, values, np.arange(n + 1) / n, lower


def _label_offset(u: float, v: float, avoid, span: tuple[float, float]):
    """Where to write a mode's label: up and left by default; away from a marker of
    ``avoid`` that is within 8 % of the window (``span``: its width, height), on the far side
    of it horizontally.  Returns ``(xytext, ha, va)``."""
    for a, b in avoid:
        dx, dy = (u - a) / span[0], (v - b) / span[1]
        if np.hypot(dx, dy) < 0.08:
            return ((-12, 0), "right", "center") if dx <= 0 else ((12, 0), "left", "center")
    return (-7, 5), "right", "bottom"


def plot_cusp_loop(change, cusps=None, *, cusp: int | None = None, trace=None,
                   fig: Figure | None = None) -> Figure:
    """The section with its cusps, the lifted path in pose space, the loop, |det A| on it.

    Four panels: (a) the joint-space section with the singular curve and the cusps; (b) the
    section's pose space with the singular set, the lifted path and the assembly modes;
    (c) the loop around its cusp, to scale; (d) |det A| along the lifted path against the
    loop's parameter, with its certified lower bound per segment (ball arithmetic on the
    chain of boxes) and det A = 0: how far from singular the path that looks close to the
    singular set in (b) stays.

    Parameters
    ----------
    change : ModeChange
        :func:`~orthoglide_cas.analysis.cuspidal.assembly_mode_change` of a 3-RPR whose loop keeps
        one
        joint fixed.
    cusps : CuspPoints, optional
        The section's cusps (drawn and numbered; the loop's is ``cusp``, 1-based).
    cusp : int, optional
        Which of ``cusps`` the loop goes around (default: the nearest to its centre).
    trace : SingularTrace, optional
        The section's singular set (default :func:`~orthoglide_cas.analysis.cuspidal.singular_trace`
        at the loop's fixed joint, densified around the lifted path's φ).
    fig : Figure, optional

    Returns
    -------
    matplotlib.figure.Figure
        Axes: (a) the section, (b) the pose space, (c) the loop, (d) |det A| along the path.
    """
    from orthoglide_cas.analysis.cuspidal import singular_trace

    mech = change.mech or get(change.mechanism)  # a ModeChange made without it: by name
    p, q = change.plane
    fixed = next(j for j in range(3) if j not in change.plane)
    names = [s.name for s in mech.joints]
    value = float(change.center[fixed])
    phi_path = change.phi
    good = np.all(np.isfinite(change.poses), axis=0)
    if trace is None:
        lo, hi = np.nanmin(phi_path[good]), np.nanmax(phi_path[good])
        span = max(hi - lo, 0.05)
        fine = np.linspace(lo - span, hi + span, 6000)
        phis = np.concatenate([np.linspace(-np.pi, np.pi, 3001)[1:],
                               np.mod(fine + np.pi, 2 * np.pi) - np.pi])
        trace = singular_trace(mech, names[fixed], repr(value), phis=phis)
    fig = new_figure(fig, (13.0, 11.6))
    grid = fig.add_gridspec(2, 2, width_ratios=[1.0, 1.15], height_ratios=[1.3, 1.0])
    ax = fig.add_subplot(grid[0, 0])
    bx = fig.add_subplot(grid[0, 1])
    ins = fig.add_subplot(grid[1, 0])
    dx = fig.add_subplot(grid[1, 1])

    # -- (a) the joint-space section ----------------------------------------------------
    ax.plot(trace.joints[p], trace.joints[q], ".", color=SINGULAR_COLOR, ms=0.6,
            rasterized=True, label="_singular")
    ax.plot([], [], "-", color=SINGULAR_COLOR, label="singular curve (det A = 0)")
    centre = change.center[[p, q]]
    if cusps is not None and len(cusps):
        cj = np.array([c.joints[[p, q]] for c in cusps])
        if cusp is None:
            cusp = int(np.argmin(np.hypot(*(cj - centre).T))) + 1
        ax.plot(cj[:, 0], cj[:, 1], "k^", ms=7, label="cusps (certified)")
        for k, (u, v) in enumerate(cj):
            ax.annotate(str(k + 1), (u, v), textcoords="offset points", xytext=(5, 4),
                        fontsize=9)
    ax.plot(*change.rho[[p, q]], "-", color=PATH_COLOR, lw=2.0,
            label=f"loop, radius {change.radius:g} mm (c)")
    ax.annotate("(c)", centre, textcoords="offset points", xytext=(22, -22), fontsize=9,
                color=PATH_COLOR, arrowprops={"arrowstyle": "-", "color": PATH_COLOR,
                                              "lw": 0.8, "shrinkB": 4})
    lim = np.nanmax(np.abs(trace.joints[[p, q]])) if trace.joints.size else 40.0
    lim = 1.05 * min(lim, 4 * value)
    ax.set_xlim(0, lim)
    ax.set_ylim(0, lim)
    ax.set_aspect("equal")
    ax.set_xlabel(f"{joint_label(names[p])} (mm)")
    ax.set_ylabel(f"{joint_label(names[q])} (mm)")
    ax.set_title(f"(a) joint space: section {joint_label(names[fixed])} = {value:g} mm")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.1), ncol=3, fontsize=8,
              frameon=False)

    # -- (c) the loop around its cusp, to scale -------------------------------------------
    half = 3.0 * change.radius
    near = (np.abs(trace.joints[p] - centre[0]) < 1.5 * half) & \
        (np.abs(trace.joints[q] - centre[1]) < 1.5 * half)
    ins.plot(trace.joints[p][near], trace.joints[q][near], ".", color=SINGULAR_COLOR, ms=1.6,
             label="singular curve (det A = 0)")
    xs, ys = change.rho[p], change.rho[q]
    ins.plot(xs, ys, "-", color=PATH_COLOR, lw=1.8, label="the loop")
    _arrow(ins, xs, ys, 0.3, PATH_COLOR)
    _arrow(ins, xs, ys, 0.8, PATH_COLOR)
    ins.plot(xs[0], ys[0], "o", color=_START, ms=7, zorder=5, label="start = end")
    ins.annotate("start = end", (xs[0], ys[0]), textcoords="offset points", xytext=(8, -12),
                 fontsize=8, color=_START)
    ins.plot(*centre, "k^", ms=8, label=f"cusp {cusp}" if cusp is not None else "the cusp")
    ins.set_xlim(centre[0] - half, centre[0] + half)
    ins.set_ylim(centre[1] - half, centre[1] + half)
    ins.set_aspect("equal")
    ins.xaxis.set_major_locator(MaxNLocator(5))
    ins.yaxis.set_major_locator(MaxNLocator(5))
    ins.set_xlabel(f"{joint_label(names[p])} (mm)")
    ins.set_ylabel(f"{joint_label(names[q])} (mm)")
    ins.grid(alpha=0.3)
    ins.set_title(f"(c) the loop around cusp {cusp}, to scale" if cusp is not None else
                  "(c) the loop, to scale")
    ins.legend(loc="lower right", fontsize=8, framealpha=0.9)

    # -- (b) the section's pose space (θ, φ) ----------------------------------------------
    th = trace.leg_angle(change.poses[:, good])
    ref = float(np.angle(np.mean(np.exp(1j * th))))
    th = _centred(th, ref)
    ph = phi_path[good]
    modes = change.modes
    mth = _centred(trace.leg_angle(np.array([m.value for m in modes]).T), ref)
    mph = np.array([change.mode_phi(k + 1) for k in range(len(modes))])
    # the window: the lifted path, padded; modes outside it are listed, not drawn
    pad_x = 0.35 * max(np.ptp(th), 0.05)
    pad_y = 0.35 * max(np.ptp(ph), 0.05)
    x0, x1 = th.min() - pad_x, th.max() + pad_x
    y0, y1 = ph.min() - pad_y, ph.max() + pad_y
    shown = (mth >= x0) & (mth <= x1) & (mph >= y0) & (mph <= y1)
    tt = _centred(trace.theta, ref)
    win = (tt > x0) & (tt < x1) & (trace.phi > y0) & (trace.phi < y1)
    bx.plot(tt[win], trace.phi[win], ".", color=SINGULAR_COLOR, ms=0.8, alpha=0.7,
            rasterized=True)
    bx.plot([], [], "-", color=SINGULAR_COLOR, label="singular set (det A = 0)")
    bx.plot(th, ph, "-", color=PATH_COLOR, lw=1.6, zorder=3,
            label="lifted path (certified; |det A| along it in (d))")
    for f in (0.15, 0.5, 0.85):
        _arrow(bx, th, ph, f, PATH_COLOR)
    sign = {"+": "det A > 0", "-": "det A < 0"}
    avoid = []
    if cusps is not None and cusp is not None:
        c = cusps[cusp - 1]
        cu = _centred(trace.leg_angle(c.pose[:, None]), ref)[0]
        # hollow and behind the modes: a mode at the cusp's pose stays visible
        bx.plot(cu, c.phi, "^", ms=11, mfc="none", mec="k", mew=1.3, zorder=4,
                label=f"cusp {cusp}'s pose (triple root)")
        avoid.append((cu, c.phi))
    first = True
    for k, (u, v) in enumerate(zip(mth, mph, strict=True)):
        if not shown[k]:
            continue
        bx.plot(u, v, "o", color="0.35", ms=5, zorder=6,
                label=f"assembly modes at the loop's joints ({int(shown.sum())} of "
                      f"{len(modes)} in view)" if first else None)
        first = False
        xytext, ha, va = _label_offset(u, v, avoid, (x1 - x0, y1 - y0))
        bx.annotate(f"mode {k + 1}", (u, v), textcoords="offset points", xytext=xytext,
                    ha=ha, va=va, fontsize=8, color="0.25")
    for k, color, what in ((change.start_mode, _START, "start"),
                           (change.end_mode, _END, "end")):
        if k is None:
            continue
        u, v = mth[k - 1], mph[k - 1]
        bx.plot(u, v, "o", color=color, ms=9, zorder=5,
                label=f"{what}: mode {k}, φ = {v:+.4f} rad, {sign.get(modes[k - 1].label, '')}")
    bx.set_xlim(x0, x1)
    bx.set_ylim(y0, y1)
    bx.set_xlabel(f"θ, polar angle of A{fixed + 1}B{fixed + 1} (rad)")
    bx.set_ylabel("φ, platform orientation (rad)")
    verdict = {"proved": "change of assembly mode proved",
               "returned": "the loop returns to its start mode",
               "undecided": "not certified"}[change.status]
    bx.set_title(f"(b) pose space at {joint_label(names[fixed])} = {value:g} mm: {verdict}")
    bx.legend(loc="upper center", bbox_to_anchor=(0.5, -0.1), ncol=2, fontsize=8,
              frameon=False)

    # -- (d) |det A| along the lifted path -------------------------------------------------
    t, values, edges, lower = _det_trace(change, mech)
    dx.plot(t, values, "-", color=PATH_COLOR, lw=1.6, label="|det A| at the path's samples")
    ok = np.isfinite(lower)
    if ok.any():
        dx.stairs(np.where(ok, lower, 0.0), edges, baseline=0.0, fill=True, color="tab:green",
                  alpha=0.25, label="certified: |det A| ≥ this on the segment (ball arithmetic)")
        m = float(np.nanmin(lower))
        dx.axhline(m, color="tab:green", lw=0.9, ls="--", label=f"min of the bound: {m:.4g}")
    dx.axhline(0.0, color=SINGULAR_COLOR, lw=1.6, label="det A = 0")
    if np.isfinite(values).any():
        k = int(np.nanargmin(values))
        dx.plot(t[k], values[k], "D", color=PATH_COLOR, ms=6, zorder=5,
                label=f"smallest at a sample: {values[k]:.4g} (t = {t[k]:.2f}; ◆ in (b))")
        if good[k]:
            j = int(np.count_nonzero(good[:k]))
            bx.plot(th[j], ph[j], "D", color=PATH_COLOR, mec="white", ms=6, zorder=6,
                    label="_min_det")
    top = float(np.nanmax(values)) if np.isfinite(values).any() else 1.0
    dx.set_ylim(-0.04 * top, 1.1 * top)
    dx.set_xlim(0.0, 1.0)
    dx.set_xlabel("loop parameter t (fraction of the circle from its start)")
    dx.set_ylabel("|det A| (mm⁴)")
    dx.grid(alpha=0.3)
    dx.set_title("(d) |det A| along the lifted path: never 0")
    dx.legend(loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=2, fontsize=8,
              frameon=False)
    return fig


def save_figure(fig: Figure, path, dpi: int = 130) -> Path:
    """Save ``fig`` (format from the suffix), creating the folder.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure to write.
    path : str or os.PathLike
        The file; its suffix (``.png``, ``.svg``, ``.pdf``) names the format.
    dpi : int, optional
        Resolution of raster formats (default 130).

    Returns
    -------
    pathlib.Path
        The file written.

    Examples
    --------
    >>> import tempfile
    >>> from matplotlib.figure import Figure
    >>> with tempfile.TemporaryDirectory() as d:
    ...     save_figure(Figure(), Path(d) / "sub" / "f.png").name
    'f.png'
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=dpi)
    return path
