"""The figure of :mod:`orthoglide_cas.analysis.assembly_modes` (private): a section of the
joint-space
singular curves over the regions coloured by the number of real assembly modes.

Like :mod:`orthoglide_cas.plotting`: a bare :class:`matplotlib.figure.Figure` (no pyplot
state, any backend, Agg included) unless ``fig=`` is given; no mathematics lives here (the
curve points are the exact roots of :meth:`~orthoglide_cas.analysis.assembly_modes.SingularSection.
point_array`, the counts those of :func:`~orthoglide_cas.analysis.assembly_modes.count_real_modes`).

Examples
--------
>>> from orthoglide_cas.mechanisms import RPR3
>>> from orthoglide_cas.analysis.assembly_modes import count_real_modes, grid, singular_section
>>> sec = singular_section(RPR3, "rho1", "14.98")
>>> mc = count_real_modes(RPR3, "rho1", "14.98", grid(10, 20, 2), grid(8, 16, 2))
>>> fig = plot_section(sec, mc, point=("15.38", "12"), zoom=None)
>>> [ax.get_xlabel() for ax in fig.axes], fig.axes[0].get_ylabel()
(['ρ2 (mm)'], 'ρ3 (mm)')
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.colors import BoundaryNorm, ListedColormap
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch, Rectangle

from orthoglide_cas.plotting._figure import new_figure

__all__ = ["plot_section", "save_section", "MODE_COLORS", "mechanism_title"]

#: Fill colour per number of real assembly modes (light, so the curves stay readable).
MODE_COLORS = {0: "#f0f0f0", 2: "#c6dbef", 4: "#c7e9c0", 6: "#fdd0a2", 8: "#dadaeb"}

#: How the built-in mechanisms are written in a sentence (their registry names are
#: identifiers: ``3rpr``); any other name is shown as it is.
_TITLES = {"3rpr": "the 3-RPR", "orthoglide": "the Orthoglide", "linear_delta": "the linear Delta"}


def joint_label(name: str) -> str:
    """``rho2`` → ``ρ2`` (the joint names of the mechanism, Greek where they say so)."""
    return name.replace("rho", "ρ")


def mechanism_title(name: str) -> str:
    """A mechanism's name as a title says it: ``3rpr`` → ``the 3-RPR``; others as they are.

    Parameters
    ----------
    name : str
        The mechanism's name (:attr:`orthoglide_cas.mechanism.Mechanism.name`).

    Returns
    -------
    str
        The name as a figure title says it.

    Examples
    --------
    >>> mechanism_title("3rpr"), mechanism_title("my cable robot")
    ('the 3-RPR', 'my cable robot')
    """
    return _TITLES.get(name, name)



def plot_section(section, count, *, curve: np.ndarray | None = None, point=None,
                 point_modes: int | None = None, unit: str = "mm", zoom: float | None = 1.0,
                 fig: Figure | None = None) -> Figure:
    """The section's singular curves over the grid coloured by the number of real modes.

    With a ``point``, a second panel (b) zooms on it (``zoom`` mm either side), drawn to
    scale: the section's exact points on lines ``zoom / 12`` apart, the point where it is,
    its distance to the curve along each grid direction (exact roots of the section on the
    point's two lines) and the exact number of real modes on each side of the nearest one.

    Parameters
    ----------
    section : SingularSection
        Its exact points are drawn (``curve``, else computed on the count's grid lines in
        both directions).
    count : ModeCount
        The grid and its counts (same fixed joint and value as ``section``).
    curve : array (n, 2), optional
        Curve points in ``section.free`` order (e.g. on a finer grid of lines).
    point : (a, b), optional
        A joint pair to mark.
    point_modes : int, optional
        Its number of real assembly modes (exact), for the legend (else the nearest grid
        point's is shown, so named).
    unit : str
        The joints' unit on the axes.
    zoom : float or None
        Half-width (in ``unit``) of panel (b) around ``point``; None: no panel (b).
    fig : Figure, optional

    Returns
    -------
    matplotlib.figure.Figure
        Axes: the section, then (with ``point`` and ``zoom``) the zoom on the point.
    """
    a_name, b_name = count.free
    ga = np.array([float(v) for v in count.grid_a])
    gb = np.array([float(v) for v in count.grid_b])
    if curve is None:
        curve = np.vstack([section.point_array(a_name, count.grid_a),
                           section.point_array(b_name, count.grid_b)])
    zoomed = point is not None and zoom is not None
    if zoomed and not float(zoom) > 0:
        from orthoglide_cas.base.exceptions import InputError

        raise InputError(f"zoom must be a positive half-width, got {zoom!r:.40}")
    fig = new_figure(fig, (12.4, 7.6) if zoomed else (7.2, 8.0))
    if zoomed:
        ax, zx = fig.subplots(1, 2, gridspec_kw={"width_ratios": [1.45, 1.0]})
    else:
        ax, zx = fig.add_subplot(), None
    modes = sorted({int(v) for v in np.unique(count.counts)} | {0, 2, 4, 6})
    colors = [MODE_COLORS.get(m, "#ffffff") for m in modes]
    bounds = [m - 1 for m in modes] + [modes[-1] + 1]
    cmap, norm = ListedColormap(colors), BoundaryNorm(bounds, len(colors))
    da = ga[1] - ga[0] if len(ga) > 1 else 1.0
    db = gb[1] - gb[0] if len(gb) > 1 else 1.0
    extent = (ga[0] - da / 2, ga[-1] + da / 2, gb[0] - db / 2, gb[-1] + db / 2)
    ax.imshow(count.counts.T, origin="lower", extent=extent, aspect="equal", cmap=cmap,
              norm=norm, interpolation="nearest")
    inside = ((curve[:, 0] >= extent[0]) & (curve[:, 0] <= extent[1])
              & (curve[:, 1] >= extent[2]) & (curve[:, 1] <= extent[3]))
    ax.plot(curve[inside, 0], curve[inside, 1], linestyle="none", marker=".", markersize=1.6,
            color="black", rasterized=True)
    table = count.table()
    handles = []
    for m in modes:
        name = f"{m} real assembly modes ({table.get(m, 0)} grid points)"
        if m == 6:
            name = f"six-solution region: 6 modes ({table.get(m, 0)} grid points)"
        handles.append(Patch(facecolor=MODE_COLORS.get(m, "#ffffff"), edgecolor="0.5",
                             label=name))
    handles.append(Line2D([], [], linestyle="none", marker=".", color="black",
                          label="singular curve (exact points)"))
    if point is not None:
        pa, pb = (float(v) for v in point)
        if point_modes is None:
            ia, ib = int(np.abs(ga - pa).argmin()), int(np.abs(gb - pb).argmin())
            modes_text = f"{int(count.counts[ia, ib])} modes at the nearest grid point"
        else:
            modes_text = f"{int(point_modes)} real assembly modes"
        shown = f"({_fmt(count.value)}, {_fmt(pa)}, {_fmt(pb)})"
        # small on the whole section (it is a fraction of a mm from a curve there): panel (b)
        # shows it to scale
        ax.plot([pa], [pb], marker="*", markersize=9 if zoomed else 13, color="crimson",
                markeredgecolor="black", markeredgewidth=0.6, linestyle="none",
                label="_point", zorder=4)
        handles.append(Line2D([], [], linestyle="none", marker="*", markersize=11,
                              color="crimson", markeredgecolor="black",
                              label=f"ρ = {shown} {unit}: {modes_text}"))
    ax.set_xlim(extent[0], extent[1])
    ax.set_ylim(extent[2], extent[3])
    ax.set_xlabel(f"{joint_label(a_name)} ({unit})")
    ax.set_ylabel(f"{joint_label(b_name)} ({unit})")
    step = f"grid step {_fmt(da)} × {_fmt(db)} {unit}"
    title = (f"Section {joint_label(section.joint)} = {_fmt(section.value)} {unit} of "
             f"{mechanism_title(section.mechanism)}'s joint-space singular curves\n"
             f"regions by the exact number of real assembly modes ({step})")
    if zoomed:
        ax.set_title("(a) the section", fontsize=10)
        handles += _zoom_panel(ax, zx, section, count, point, zoom, unit)
        fig.suptitle(title, fontsize=10)
    else:
        ax.set_title(title, fontsize=10)
    fig.legend(handles=handles, loc="outside lower center", ncols=2, fontsize=8,
               frameon=False)
    return fig


def _zoom_panel(ax, zx, section, count, point, zoom, unit: str) -> list:
    """Panel (b): ``point`` to scale in a square of half-width ``zoom``; returns legend
    handles.  The curve points are the section's exact roots on lines ``zoom / 12`` apart;
    the distances are to the exact roots on the point's own two lines."""
    from orthoglide_cas.analysis.assembly_modes import real_mode_count
    from orthoglide_cas.base.numbers import exact_fraction

    a_name, b_name = count.free
    ca, cb = (exact_fraction(v, "point") for v in point)
    exact_half = exact_fraction(zoom, "zoom")
    pa, pb, half = float(ca), float(cb), float(exact_half)
    x0, x1, y0, y1 = pa - half, pa + half, pb - half, pb + half
    step = exact_half / 12
    lines = [k * step for k in range(-12, 13)]
    pts = np.vstack([section.point_array(a_name, [ca + d for d in lines]),
                     section.point_array(b_name, [cb + d for d in lines])])
    near = (pts[:, 0] >= x0) & (pts[:, 0] <= x1) & (pts[:, 1] >= y0) & (pts[:, 1] <= y1)
    zx.plot(pts[near, 0], pts[near, 1], linestyle="none", marker=".", markersize=3.0,
            color="black", label="_curve")
    zx.plot([pa], [pb], marker="*", markersize=15, color="crimson", markeredgecolor="black",
            linestyle="none", label="_point", zorder=5)
    handles = []
    # the nearest root of the section on each of the point's lines, and the gap to it
    gaps = []
    for along, other, fixed, at in ((a_name, b_name, cb, pa), (b_name, a_name, ca, pb)):
        roots = [float(r.mid()) for r in section.roots(other, fixed)]
        inside = [r for r in roots if abs(r - at) <= half]
        if inside:
            gaps.append((along, min(inside, key=lambda r: abs(r - at))))
    sides = []
    for k, (along, r) in enumerate(gaps):
        end = (r, pb) if along == a_name else (pa, r)
        zx.annotate("", xy=end, xytext=(pa, pb), arrowprops={
            "arrowstyle": "<->", "color": "tab:red", "lw": 1.2, "shrinkA": 8, "shrinkB": 0})
        d = abs(r - (pa if along == a_name else pb))
        mid = ((pa + end[0]) / 2, (pb + end[1]) / 2)
        other = b_name if along == a_name else a_name
        zx.annotate(f"{d:.2f} {unit}\n(along {joint_label(other)} = "
                    f"{_fmt(pb if along == a_name else pa)})", mid,
                    textcoords="offset points", xytext=(0, 9) if along == a_name else (9, 0),
                    ha="center" if along == a_name else "left",
                    va="bottom" if along == a_name else "center", fontsize=8,
                    color="tab:red")
        if k == 0:  # the other side of the nearest crossing: its exact number of modes
            sides.append(((pa, pb), 0))
            mirror = (2 * r - pa, pb) if along == a_name else (pa, 2 * r - pb)
            sides.append((mirror, 1))
    mech = count.mechanism
    for (u, v), k in sides:
        rho = {count.joint: count.value, a_name: exact_fraction(u, "point"),
               b_name: exact_fraction(v, "point")}
        n = real_mode_count(mech, [rho[s.name] for s in mech.joints])
        zx.annotate(f"{n} real modes", (u, v), textcoords="offset points",
                    xytext=(-14, 0) if k == 0 else (0, 0), ha="right" if k == 0 else "center",
                    va="center", fontsize=9, fontweight="bold",
                    color="0.15" if k else "crimson",
                    bbox={"boxstyle": "round,pad=0.2", "fc": MODE_COLORS.get(n, "#ffffff"),
                          "ec": "0.6", "lw": 0.5})
    zx.set_xlim(x0, x1)
    zx.set_ylim(y0, y1)
    zx.set_aspect("equal")
    zx.set_xlabel(f"{joint_label(a_name)} ({unit})")
    zx.set_ylabel(f"{joint_label(b_name)} ({unit})")
    zx.grid(alpha=0.3)
    zx.set_title(f"(b) around the point, to scale ({_fmt(2 * half)} × {_fmt(2 * half)} "
                 f"{unit})", fontsize=10)
    ax.add_patch(Rectangle((x0, y0), 2 * half, 2 * half, fill=False, edgecolor="tab:red",
                           linewidth=1.0, zorder=5))
    ax.annotate("(b)", (x1, y1), textcoords="offset points", xytext=(3, 3), fontsize=8,
                color="tab:red")
    handles.append(Line2D([], [], color="tab:red", linewidth=1.2,
                          label="distance to the curve along a grid line (exact roots)"))
    return handles


def _fmt(value) -> str:
    return f"{float(value):g}"


def save_section(fig: Figure, path, dpi: int = 130) -> Path:
    """Write the figure (format from the suffix: png, svg, pdf).

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure to write.
    path : str or os.PathLike
        The file; it must end in ``.png``, ``.svg`` or ``.pdf``.
    dpi : int, optional
        Resolution of raster formats (default 130).

    Returns
    -------
    pathlib.Path
        The file written.

    Raises
    ------
    InputError
        For another suffix.

    Examples
    --------
    >>> import tempfile
    >>> fig = Figure()
    >>> _ = fig.add_subplot()
    >>> with tempfile.TemporaryDirectory() as d:
    ...     save_section(fig, Path(d) / "s.png").read_bytes()[:4]
    b'\\x89PNG'
    """
    from orthoglide_cas.base.exceptions import InputError

    path = Path(path)
    if path.suffix.lower() not in (".png", ".svg", ".pdf"):
        raise InputError(f"the figure's file name must end in .png, .svg or .pdf, got "
                         f"{path.name!r:.60}")
    fig.savefig(path, dpi=dpi)
    return path
