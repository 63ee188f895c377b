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

import re
from collections.abc import Callable, Mapping
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from orthoglide_cas import kinematics as kin
from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.base.paper import TABLE1, TABLE2, table2_value
from orthoglide_cas.errors import (
    PAPER_MODEL,
    PAPER_SCALE,
    ErrorModel,
    joint_errors,
    trajectory_errors,
)
from orthoglide_cas.mechanisms._orthoglide_model import (
    ORTHOGLIDE,
    X_SYMBOLS,
    Orthoglide,
    check_robot,
)
from orthoglide_cas.path.trajectory import JointMotion, joint_motion, paper_trajectories

__all__ = [
    "FIGURE_FORMATS",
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
    "stage_figures",
]

#: File formats ``reproduce --figure-format`` accepts.
FIGURE_FORMATS = ("png", "svg", "pdf")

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
    >>> from orthoglide_cas.path.trajectory import paper_trajectory
    >>> _center_text(joint_motion(paper_trajectory("T1"), samples=21))
    'at [-80, -80, -140] mm'
    """
    if not (m.label in TABLE2 or m.label.startswith("circle")):
        return ""
    c = 0.5 * (m.X.min(axis=1) + m.X.max(axis=1))
    c = np.where(np.abs(c) < 1e-9, 0.0, np.round(c, 6))
    return "at [" + ", ".join(f"{v:.5g}" for v in c) + "] mm"


# --------------------------------------------------------------------------------------------
# Fig. 3: the workspace and the parallel singular surface


def singular_function(polynomial=None, mode=kin.DEFAULT_MODE,
                      robot: Orthoglide = ORTHOGLIDE) -> Callable[[np.ndarray], np.ndarray]:
    """The function whose zero set is drawn as the singular surface of Fig. 3.

    Parameters
    ----------
    polynomial : sympy expression, callable or None
        ``None`` (default): ``det A(X, IKP(X)) / (8 l^3)`` in ``mode`` (the legs have length
        l, so this is the signed volume of the three unit leg vectors, in [-1, 1]).
        A sympy expression in :data:`~orthoglide_cas.mechanisms._orthoglide_model.X_SYMBOLS` (e.g.
        ξ(X)) or a
        vectorised callable ``f(x, y, z)``: evaluated as given.
    mode : working mode used by the default.
    robot : Orthoglide

    Returns
    -------
    callable
        ``f(X)`` with ``X`` of shape (3, ...) (points inside the workspace), same trailing shape.

    Examples
    --------
    >>> f = singular_function()
    >>> float(f(np.zeros(3)))                    # home pose: det A = -8 l^3
    -1.0
    >>> a = 310 / np.sqrt(6)                     # (a, a, a) is singular in mode +++
    >>> abs(float(f(np.array([a, a, a])))) < 1e-12
    True
    >>> import sympy as sp
    >>> x, y, z = sp.symbols("x y z", real=True)
    >>> float(singular_function(x**2 + y**2 + z**2 - 100)(np.array([10.0, 0, 0])))
    0.0
    """
    if polynomial is None:
        mode = kin.parse_mode(mode)
        scale = 8.0 * robot.l_float**3

        def det_a_of_x(X):
            X = np.asarray(X, dtype=float)
            return kin.det_a(X, kin.ikp(X, mode, robot)) / scale

        return det_a_of_x
    if callable(polynomial) and not hasattr(polynomial, "free_symbols"):
        func = polynomial
    else:
        import sympy as sp

        if not isinstance(polynomial, sp.Basic | sp.Poly):  # never sympify user text
            raise InputError(f"the polynomial must be a sympy expression in x, y, z or a "
                             f"callable, got {polynomial!r:.60} (a {type(polynomial).__name__})")
        expr = polynomial.as_expr() if isinstance(polynomial, sp.Poly) else polynomial
        extra = expr.free_symbols - set(X_SYMBOLS)
        if extra:
            raise InputError(
                f"the polynomial must be in x, y, z only; it also has {sorted(map(str, extra))}")
        lam = sp.lambdify(X_SYMBOLS, expr, modules="numpy")

        def func(x, y, z):
            return np.broadcast_to(np.asarray(lam(x, y, z), dtype=float), np.shape(x))

    def wrapped(X):
        X = np.asarray(X, dtype=float)
        return np.asarray(func(X[0], X[1], X[2]), dtype=float)

    return wrapped


def _in_workspace(X: np.ndarray, l: float) -> np.ndarray:
    return (kin.radicands(X, l) >= 0).all(axis=0)


def singular_slices(polynomial=None, mode=kin.DEFAULT_MODE, robot: Orthoglide = ORTHOGLIDE,
                    levels: int = 13, resolution: int = 161, axes: str = "xyz") -> dict:
    """Zero set of :func:`singular_function` on planar slices through the workspace.

    Parameters
    ----------
    polynomial, mode, robot
        As for :func:`singular_function`.
    levels : int
        Number of slices per axis, evenly spaced strictly inside ``(-l, l)``.
    resolution : int
        Grid points per side of each slice.
    axes : str
        Which stacks to compute: any of ``"x"``, ``"y"``, ``"z"`` (the constant coordinate).

    Returns
    -------
    dict
        ``{axis: [(level, [array (k, 3), ...]), ...]}``: polylines of 3-D points on the
        surface, per slice.  Grid cells outside the workspace are masked, so no line leaves it.

    Examples
    --------
    >>> s = singular_slices(levels=3, resolution=41, axes="z")
    >>> [round(level, 1) for level, _ in s["z"]]
    [-155.0, 0.0, 155.0]
    >>> pts = np.concatenate([p for _, lines in s["z"] for p in lines])
    >>> pts.shape[1], bool(np.all(np.abs(pts[:, 2]) <= 155.0 + 1e-9))
    (3, True)
    """
    import contourpy

    if levels < 1 or resolution < 3:
        raise InputError("levels must be >= 1 and resolution >= 3")
    f = singular_function(polynomial, mode, robot)
    l = robot.l_float
    grid = np.linspace(-l, l, int(resolution))
    stack = np.linspace(-l, l, int(levels) + 2)[1:-1]
    out: dict = {}
    for axis in axes:
        if axis not in _AXES:
            raise InputError(f"axes must be made of x, y, z; got {axes!r}")
        k = _AXES.index(axis)
        i, j = [a for a in range(3) if a != k]
        U, V = np.meshgrid(grid, grid, indexing="xy")
        slices = []
        for level in stack:
            X = np.empty((3,) + U.shape)
            X[i], X[j], X[k] = U, V, level
            inside = _in_workspace(X, l)
            values = np.full(U.shape, np.nan)
            if inside.any():
                values[inside] = f(X[:, inside])
            masked = np.ma.masked_invalid(values)
            gen = contourpy.contour_generator(grid, grid, masked, line_type="Separate")
            lines = []
            for line in gen.lines(0.0):
                if len(line) < 2:
                    continue
                P = np.empty((len(line), 3))
                P[:, i], P[:, j], P[:, k] = line[:, 0], line[:, 1], level
                lines.append(P)
            slices.append((float(level), lines))
        out[axis] = slices
    return out


def _workspace_patches(l: float, n: int = 73):
    """The boundary of the tricylinder ``x_j^2 + x_k^2 <= l^2``: three cylinder patches."""
    theta = np.linspace(0, 2 * np.pi, 4 * (n // 4) + 1)
    s = np.linspace(-1, 1, 21)
    TH, S = np.meshgrid(theta, s)
    half = l * np.minimum(np.abs(np.sin(TH)), np.abs(np.cos(TH)))
    u, v, w = l * np.cos(TH), l * np.sin(TH), S * half
    # cylinder around axis k: the two other coordinates on the circle
    return [(w, u, v), (v, w, u), (u, v, w)]


def _section_lines(f, l: float, resolution: int, field: str = "f"):
    """Zero-set polylines, in plane coordinates ``(s, z)``, of ``f`` on the plane ``x = y``.

    ``s = (x + y)/√2`` is the coordinate along ``(1, 1, 0)/√2``, so ``(s, z)`` is an isometric
    chart of the plane (distances in it are distances in space).  ``field="f"`` contours ``f``
    inside the workspace; ``field="boundary"`` contours the smallest IKP radicand (the
    workspace boundary).  Returns a list of arrays (k, 2).
    """
    import contourpy

    grid = np.linspace(-1.03 * l, 1.03 * l, int(resolution))  # a margin: the boundary |s| = l
    S, Z = np.meshgrid(grid, grid, indexing="xy")
    X = np.stack([S / np.sqrt(2.0), S / np.sqrt(2.0), Z])
    rad = kin.radicands(X, l).min(axis=0)
    if field == "boundary":
        values = rad
    else:
        values = np.full(S.shape, np.nan)
        inside = rad >= 0
        values[inside] = f(X[:, inside])
    gen = contourpy.contour_generator(grid, grid, np.ma.masked_invalid(values),
                                      line_type="Separate")
    return [line for line in gen.lines(0.0) if len(line) >= 2]


def _section_to_3d(line: np.ndarray) -> np.ndarray:
    """Plane coordinates ``(s, z)`` of the section ``x = y`` back to points ``(x, y, z)``."""
    a = line[:, 0] / np.sqrt(2.0)
    return np.stack([a, a, line[:, 1]], axis=1)


def _closest_drawn(P: np.ndarray, lines) -> tuple[float, np.ndarray, np.ndarray]:
    """The smallest distance between the path samples ``P`` (3, n) and the drawn polylines
    ``lines`` (3-D points, each (k, 3)): ``(distance, point of P, point on a line)``.

    A measurement on what is drawn (vertices, then the two segments at the nearest vertex),
    not a computation of the surface: the section lines lie on the surface, so this is an
    upper bound of the distance from the path to the surface, equal to it where the closest
    point of the surface lies in the section."""
    best = (np.inf, None, None)
    Q = P.T
    q2 = np.einsum("ij,ij->i", Q, Q)
    for V in lines:
        d2 = q2[:, None] + np.einsum("ij,ij->i", V, V)[None, :] - 2.0 * Q @ V.T
        i, j = np.unravel_index(int(np.argmin(d2)), d2.shape)
        for a, b in ((max(j - 1, 0), j), (j, min(j + 1, len(V) - 1))):
            seg = V[b] - V[a]
            w = float(seg @ seg)
            u = 0.0 if w == 0 else float(np.clip((Q[i] - V[a]) @ seg / w, 0.0, 1.0))
            p = V[a] + u * seg
            d = float(np.linalg.norm(Q[i] - p))
            if d < best[0]:
                best = (d, Q[i].copy(), p)
    return best


def plot_workspace(trajectories=None, polynomial=None, mode=kin.DEFAULT_MODE,
                   robot: Orthoglide = ORTHOGLIDE, levels: int = 13, resolution: int = 161,
                   fig: Figure | None = None, elev: float = 16.0, azim: float = -50.0,
                   polynomial_label: str = "ξ(X)", section: bool = True) -> Figure:
    """Fig. 3: the workspace, the parallel singular surface and the circles.

    Panel (a) is the 3-D view; with ``section`` a panel (b) shows the section of the same
    surfaces by the plane ``x = y``, which holds the centres of the paper's five circles (each
    circle is seen edge-on there, as the segment it projects to).  The path that comes closest
    to the drawn section of ``det(A) = 0`` is marked in both panels, with that distance: for a
    circle symmetric about ``x = y`` (all five of the paper's) the closest point of the surface
    lies in that plane, so this is the path's distance to the singular surface (otherwise an
    upper bound of it).

    Parameters
    ----------
    trajectories : mapping name → path, optional
        Paths with ``duration`` and ``position(t)`` (default: the paper's T1…T5).
    polynomial : sympy expression or callable, optional
        Also draw this polynomial's zero set (e.g. the eliminated ξ(X), which covers the eight
        working modes), in thin light lines, behind the sheets ``det A(X, IKP(X)) = 0`` of
        ``mode`` (always drawn, darker).  Pass a square-free polynomial: a squared factor does
        not change sign, and contouring finds sign changes.  See :func:`singular_function`.
    polynomial_label : str
        Its name in the legend.
    mode, robot
        Working mode and mechanism.
    levels, resolution
        Slices per axis and grid points per slice (see :func:`singular_slices`); the section
        is contoured on a grid twice as fine.
    fig : Figure, optional
    elev, azim : float
        View angles (degrees) of panel (a).
    section : bool
        Draw panel (b), the section ``x = y``, and mark the closest approach.

    Returns
    -------
    Figure
        A matplotlib figure not registered with pyplot.

    Examples
    --------
    >>> fig = plot_workspace(levels=3, resolution=31)
    >>> ax = fig.axes[0]
    >>> ax.get_xlabel(), ax.get_zlabel()
    ('x (mm)', 'z (mm)')
    >>> fig.axes[1].get_xlabel()
    '(x + y)/√2 (mm), in the plane x = y'
    """
    from mpl_toolkits.mplot3d.art3d import Line3DCollection

    if trajectories is None:
        trajectories = paper_trajectories()
    l = robot.l_float
    fig = new_figure(fig, (14.0, 7.6) if section else (8.0, 8.2))
    if section:
        grid = fig.add_gridspec(1, 2, width_ratios=(1.3, 1.0))
        ax = fig.add_subplot(grid[0], projection="3d")
        ax2 = fig.add_subplot(grid[1])
    else:
        ax, ax2 = fig.add_subplot(projection="3d"), None
    for xs, ys, zs in _workspace_patches(l):
        ax.plot_surface(xs, ys, zs, color="0.6", alpha=0.06, linewidth=0, shade=False)
        ax.plot_wireframe(xs, ys, zs, color="0.6", linewidth=0.2, rstride=10, cstride=12,
                          alpha=0.35)
    mode_name = kin.mode_string(kin.parse_mode(mode))
    handles = []
    xi_color, det_color = "#f4a5a5", "#b2182b"
    if polynomial is not None:
        # the polynomial's zero set (e.g. ξ(X): all eight working modes): sparse, thin, light
        slices = singular_slices(polynomial, mode, robot, max(3, levels // 2),
                                 max(3, (3 * resolution) // 4))
        segs = [line for stack in slices.values() for _, lines in stack for line in lines]
        if segs:
            ax.add_collection3d(Line3DCollection(segs, colors=xi_color, linewidths=0.35,
                                                 alpha=0.45))
        handles.append(Line2D([], [], color=xi_color, linewidth=1.2,
                              label=f"{polynomial_label} = 0 (parallel singularities of all "
                                    f"eight working modes)"))
    # ... and the sheets of the working mode in use, darker
    sheets = singular_slices(None, mode, robot, levels, resolution)
    segs = [line for stack in sheets.values() for _, lines in stack for line in lines]
    if segs:
        ax.add_collection3d(Line3DCollection(segs, colors=det_color, linewidths=0.5,
                                             alpha=0.55))
    handles.append(Line2D([], [], color=det_color, linewidth=1.5,
                          label=f"parallel singularity det(A) = 0, working mode {mode_name}"))
    handles.append(Line2D([], [], color="0.55", linewidth=1.5,
                          label="workspace boundary $x_j^2 + x_k^2 = l^2$ (j ≠ k ∈ {x, y, z}): "
                                "serial singularity, det(B) = 0"))
    paths = {}
    for idx, (label, traj) in enumerate(trajectories.items()):
        t = np.linspace(0.0, float(traj.duration), 2001)
        P = traj.position(t)
        paths[label] = P
        color = _TRAJ_COLORS[idx % len(_TRAJ_COLORS)]
        ax.plot(P[0], P[1], P[2], color=color, linewidth=2.4, label=f"{label}")
        top = P[:, int(np.argmax(P[2]))]
        ax.text(top[0], top[1], top[2] + 22, str(idx + 1) if label.startswith("T") else label,
                color=color, fontsize=11, fontweight="bold", ha="center")
    ax.set_xlim(-l, l)
    ax.set_ylim(-l, l)
    ax.set_zlim(-l, l)
    ax.set_box_aspect((1, 1, 1))
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.set_zlabel("z (mm)")
    ax.view_init(elev=elev, azim=azim)
    ax.set_title("(a) workspace, singular surfaces and the circles", fontsize=10)
    if ax2 is not None:
        _draw_section(ax, ax2, paths, polynomial, mode, robot, 2 * resolution, xi_color,
                      det_color, handles)
    names = ", ".join(trajectories)
    fig.suptitle(f"Fig. 3: workspace (l = {l:g} mm), parallel singular surface and "
                 f"trajectories {names}", fontsize=11)
    # two columns: the surfaces and marks on the left, the paths on the right
    right = [line for line in ax.lines if line.get_label() in paths]
    blank = Line2D([], [], linestyle="none", label=" ")
    left = handles + [blank] * max(0, len(right) - len(handles))
    right += [blank] * max(0, len(left) - len(right))
    fig.legend(handles=left + right, loc="outside lower center", ncols=2, fontsize=8,
               frameon=False)
    return fig


def _draw_section(ax3d, ax, paths: dict, polynomial, mode, robot: Orthoglide, resolution: int,
                  xi_color: str, det_color: str, handles: list) -> None:
    """Panel (b) of Fig. 3: the section ``x = y`` and the closest approach to det(A) = 0."""
    l = robot.l_float
    for line in _section_lines(None, l, resolution, "boundary"):
        ax.plot(line[:, 0], line[:, 1], color="0.55", linewidth=1.2)
    if polynomial is not None:
        f = singular_function(polynomial, mode, robot)
        for line in _section_lines(f, l, resolution):
            ax.plot(line[:, 0], line[:, 1], color=xi_color, linewidth=1.0)
    det_lines = _section_lines(singular_function(None, mode, robot), l, resolution)
    for line in det_lines:
        ax.plot(line[:, 0], line[:, 1], color=det_color, linewidth=1.6)
    for idx, (label, P) in enumerate(paths.items()):
        color = _TRAJ_COLORS[idx % len(_TRAJ_COLORS)]
        s = (P[0] + P[1]) / np.sqrt(2.0)
        ax.plot(s, P[2], color=color, linewidth=2.4, solid_capstyle="butt", label="_" + label)
        k = int(np.argmin(s))
        ax.annotate(str(idx + 1) if label.startswith("T") else label, (s[k], P[2, k]),
                    xytext=(-6, 0), textcoords="offset points", ha="right", va="center",
                    color=color, fontsize=10, fontweight="bold")
    # the closest approach to the drawn section of det(A) = 0
    a = l / np.sqrt(2.0)  # the section's outline in panel (a)
    ax3d.plot([-a, a, a, -a, -a], [-a, a, a, -a, -a], [-l, -l, l, l, -l], color="0.35",
              linestyle=(0, (4, 3)), linewidth=0.7, label="_section")
    handles.append(Line2D([], [], color="0.35", linestyle=(0, (4, 3)), linewidth=0.9,
                          label="the plane x = y of panel (b)"))
    det3d = [_section_to_3d(line) for line in det_lines]
    if det3d and paths:
        found = {name: _closest_drawn(P, det3d) for name, P in paths.items()}
        name = min(found, key=lambda n: found[n][0])
        d, q, p = found[name]
        if np.isfinite(d):
            style = dict(color="k", linestyle="--", linewidth=1.3, marker="o", markersize=4)
            ax.plot([(q[0] + q[1]) / np.sqrt(2.0), (p[0] + p[1]) / np.sqrt(2.0)], [q[2], p[2]],
                    **style, label="_closest")
            ax3d.plot([q[0], p[0]], [q[1], p[1]], [q[2], p[2]], **style, label="_closest")
            ax.annotate(f"{name}: {d:.1f} mm\nto det(A) = 0",
                        ((q[0] + q[1] + p[0] + p[1]) / (2 * np.sqrt(2.0)), (q[2] + p[2]) / 2),
                        xytext=(-18, 26), textcoords="offset points", ha="right", fontsize=9,
                        arrowprops=dict(arrowstyle="-", color="k", linewidth=0.6))
            handles.append(Line2D([], [], **style,
                                  label=f"closest approach: {name}, {d:.1f} mm from "
                                        f"det(A) = 0 (in the plane x = y)"))
    ax.set_xlim(-1.04 * l, 1.04 * l)  # the boundary |s| = l shows inside the frame
    ax.set_ylim(-1.04 * l, 1.04 * l)
    ax.set_aspect("equal")
    ax.set_xlabel("(x + y)/√2 (mm), in the plane x = y")
    ax.set_ylabel("z (mm)")
    ax.grid(alpha=0.3)
    ax.set_title("(b) section x = y (it holds the five centres; circles seen edge-on)",
                 fontsize=10)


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
    >>> from orthoglide_cas.path.trajectory import Segment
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


# --------------------------------------------------------------------------------------------
# All figures, files, and the reproduce stage


def paper_motions(samples: int = 2001, robot: Orthoglide = ORTHOGLIDE) -> dict[str, JointMotion]:
    """The joint motions of T1…T5, by name.

    Parameters
    ----------
    samples : int, optional
        Uniform samples per trajectory.
    robot : Orthoglide, optional
        The robot the trajectories run on (default the paper's prototype).

    Returns
    -------
    dict of str to JointMotion
        ``T1`` … ``T5`` → :func:`~orthoglide_cas.path.trajectory.joint_motion` of the paper's
        circle.

    Examples
    --------
    >>> list(paper_motions(samples=11))
    ['T1', 'T2', 'T3', 'T4', 'T5']
    """
    return {name: joint_motion(traj, samples=samples, robot=robot)
            for name, traj in paper_trajectories().items()}


#: (file stem, caption) of each figure :func:`paper_figures` draws, in order.
_FIGURES = (
    ("fig3_workspace", "Fig. 3: workspace, parallel singular surface and the circles T1–T5"),
    ("fig4_cartesian_velocities", "Fig. 4: Cartesian velocities along T1–T5"),
    ("fig5_cartesian_accelerations", "Fig. 5: Cartesian accelerations along T1–T5"),
    ("fig6_joint_motion", "Fig. 6: joint positions, velocities and accelerations, T1–T5"),
    ("fig8_joint_errors", "Fig. 8: modeled joint errors along T1–T5 (with Table 1's range)"),
    ("fig9_cartesian_errors", "Fig. 9: Cartesian errors along T1–T5 (Eq. 15)"),
)


def paper_figures(samples: int = 2001, polynomial=None, levels: int = 13,
                  resolution: int = 161, only=None):
    """Yield ``(stem, caption, figure)`` for each of the paper's figures, one at a time.

    ``only``: an optional collection of stems (``"fig3_workspace"``, ...) to draw.

    Parameters
    ----------
    samples : int, optional
        Samples per trajectory.
    polynomial : sympy expression or callable, optional
        ξ(X) for Fig. 3 (see :func:`plot_workspace`).
    levels, resolution : int, optional
        Fig. 3's slices per axis and grid points per slice.
    only : collection of str, optional
        Draw only these figures (stems such as ``"fig3_workspace"``); default all.

    Examples
    --------
    >>> [stem for stem, _, _ in paper_figures(samples=21, levels=2, resolution=21)][:2]
    ['fig3_workspace', 'fig4_cartesian_velocities']
    """
    motions = paper_motions(samples)
    builders = (
        lambda: plot_workspace(polynomial=polynomial, levels=levels, resolution=resolution),
        lambda: plot_cartesian_velocities(motions),
        lambda: plot_cartesian_accelerations(motions),
        lambda: plot_joint_motion(motions),
        lambda: plot_joint_errors(motions),
        lambda: plot_cartesian_errors(motions),
    )
    stems = [stem for stem, _ in _FIGURES]
    unknown = set(only or ()) - set(stems)
    if unknown:
        raise InputError(f"unknown figures {sorted(unknown)}; choose from {', '.join(stems)}")
    for (stem, caption), build in zip(_FIGURES, builders, strict=True):
        if only is None or stem in only:
            yield stem, caption, build()


def save_figures(out: str | Path, fmt: str = "png", dpi: int = 130, samples: int = 2001,
                 polynomial=None, levels: int = 13, resolution: int = 161,
                 progress: bool | None = None, only=None) -> list[dict]:
    """Draw every paper figure into ``out`` as ``fmt``; returns ``[{file, caption}, ...]``.

    Parameters
    ----------
    out : folder (created if missing)
    fmt : {"png", "svg", "pdf"}
    dpi : int
        Resolution of PNG files.
    samples : int
        Samples per trajectory.
    polynomial : optional ξ(X), see :func:`plot_workspace`.
    levels, resolution : Fig. 3's slicing.
    progress : bool or None
        tqdm bar: ``None`` shows it on a terminal only.
    only : collection of str, optional
        Draw only these figures (stems as in the file names).

    Returns
    -------
    list of dict
        One per figure drawn, in order: ``file`` (its name in ``out``) and ``caption``.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     items = save_figures(d, "pdf", samples=21, progress=False,
    ...                          only={"fig4_cartesian_velocities"})
    ...     [(it["file"], Path(d, it["file"]).read_bytes()[:5]) for it in items]
    [('fig4_cartesian_velocities.pdf', b'%PDF-')]
    """
    from tqdm import tqdm

    if fmt not in FIGURE_FORMATS:
        raise InputError(f"figure format must be one of {', '.join(FIGURE_FORMATS)}, got {fmt!r}")
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    items = []
    total = len(_FIGURES) if only is None else len(set(only))
    bar = tqdm(paper_figures(samples, polynomial, levels, resolution, only), total=total,
               desc="figures", unit="fig", disable=None if progress is None else not progress,
               leave=False)
    for stem, caption, fig in bar:
        name = f"{stem}.{fmt}"
        fig.savefig(out / name, dpi=dpi, metadata=_metadata(fmt, caption))
        items.append({"file": name, "caption": caption})
    return items


def _metadata(fmt: str, caption: str) -> dict:
    from orthoglide_cas.base.version import __version__

    creator = f"orthoglide-cas {__version__}"
    if fmt == "png":
        return {"Title": caption, "Software": creator}
    if fmt == "svg":
        return {"Title": caption, "Creator": creator, "Date": None}
    return {"Title": caption, "Creator": creator, "CreationDate": None}


def xi_polynomial(robot: Orthoglide = ORTHOGLIDE):
    """The square-free part of ξ(X) for ``robot``'s leg length, from
    :mod:`orthoglide_cas.kinematics.singularity`, or None.

    ``None`` when the elimination module is not installed.  ξ(X) is the sphere ``‖X‖² = l²``
    squared times a degree-14 surface; the square-free part (their product) changes sign across
    every sheet, which is what contouring needs.

    Parameters
    ----------
    robot : Orthoglide, optional
        Its leg length ``l`` (mm) enters ξ.

    Returns
    -------
    sympy.Expr or None
        A polynomial in x, y, z of degree 16 (:data:`X_SYMBOLS`), or None.

    Examples
    --------
    >>> import sympy as sp
    >>> p = xi_polynomial()
    >>> p is None or sp.Poly(p, *X_SYMBOLS).total_degree() == 16
    True
    """
    try:
        from orthoglide_cas.kinematics.singularity import xi
    except ImportError:
        return None
    import sympy as sp

    _, factors = xi(check_robot(robot).l).factors()[0]
    return sp.Mul(*[f for f, _ in factors])


def stage_figures(out: Path, context: dict) -> list[str]:
    """The ``reproduce`` stage: the paper's figures into ``out/figures/``.

    Reads ``context["figure_format"]`` (default ``png``), ``context["figure_dpi"]`` (130),
    ``context["samples"]`` and ``context["figure_xi"]`` (default True: overlay ξ(X) from
    :func:`xi_polynomial` when the elimination module is installed); leaves a JSON-able summary
    under ``context["figures"]``.

    Parameters
    ----------
    out : Path
        The reproduce run's output folder; the figures go into ``out/figures/``.
    context : dict
        The stages' shared context (read and updated as above; needs ``summary``, a list).

    Returns
    -------
    list of str
        The files written, relative to ``out`` (``figures/<stem>.<format>``).

    Examples
    --------
    ``orthoglide-cas reproduce --figure-format svg`` runs it with
    ``context["figure_format"] = "svg"``; a format matplotlib cannot write here is refused
    before anything is drawn:

    >>> stage_figures(Path("results"), {"summary": [], "figure_format": "gif"})
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.exceptions.InputError: figure format must be one of png, svg, pdf, got 'gif'
    """
    fmt = context.get("figure_format", "png") or "png"
    if fmt not in FIGURE_FORMATS:
        raise InputError(f"figure format must be one of {', '.join(FIGURE_FORMATS)}, got {fmt!r}")
    polynomial, note = context.get("xi_polynomial"), None
    if polynomial is None and context.get("figure_xi", True):
        try:
            polynomial = xi_polynomial()
        except Exception as exc:  # noqa: BLE001 - the figures must not fail with another stage
            note = f"xi(X) unavailable ({type(exc).__name__}: {exc}); det(A) sheets only"
    items = save_figures(
        Path(out) / "figures", fmt, dpi=int(context.get("figure_dpi", 130)),
        samples=int(context.get("samples", 2001)), polynomial=polynomial,
        levels=int(context.get("figure_levels", 13)),
        resolution=int(context.get("figure_resolution", 161)),
    )
    files = [f"figures/{it['file']}" for it in items]
    context["figures"] = {
        "format": fmt,
        "folder": "figures",
        "singular_surface": (
            ("square-free part of xi(X) from orthoglide_cas.kinematics.singularity (light) and "
             if polynomial is not None else "")
            + "det A(X, IKP(X)) = 0 in the default working mode +++ (dark)"),
        "items": [{"file": f, "caption": it["caption"]} for f, it in zip(files, items,
                                                                            strict=True)],
    }
    if note:
        context["figures"]["note"] = note
    context["summary"].append(f"figures: {len(files)} {fmt.upper()} files in {out}/figures/")
    return files
