"""The paper's figures, drawn with matplotlib (headless-safe: nothing here calls ``plt.show``).

Every function returns a :class:`matplotlib.figure.Figure`.  By default it is a bare
``Figure`` that does not touch pyplot's global state (so it works under any backend, Agg
included, and is garbage-collected normally); pass ``fig=plt.figure()`` to draw into a pyplot
figure you want to show interactively.  No mathematics lives here: the numbers come from
:mod:`orthoglide_cas.trajectory`, :mod:`orthoglide_cas.kinematics` and
:mod:`orthoglide_cas.errors`.

====================================  ==============================================
function                              paper
====================================  ==============================================
:func:`plot_workspace`                Fig. 3: workspace, parallel singular surface, circles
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

Examples
--------
>>> from orthoglide_cas.trajectory import joint_motion, paper_trajectories
>>> motions = {n: joint_motion(t, samples=101) for n, t in paper_trajectories().items()}
>>> fig = plot_cartesian_errors(motions)
>>> [ax.get_ylabel() for ax in fig.axes]
['Δx (mm)', 'Δy (mm)', 'Δz (mm)']
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from . import kinematics as kin
from .errors import PAPER_MODEL, PAPER_SCALE, ErrorModel, joint_errors, trajectory_errors
from .exceptions import InputError
from .model import ORTHOGLIDE, X_SYMBOLS, Orthoglide, check_robot
from .paper import TABLE1, TABLE2, table2_value
from .trajectory import JointMotion, joint_motion, paper_trajectories

__all__ = [
    "FIGURE_FORMATS",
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
_TRAJ_STYLES = ("-", "--", "-.", ":", (0, (5, 1, 1, 1)))


def _new_figure(fig: Figure | None, size: tuple[float, float],
                layout: str | None = "constrained") -> Figure:
    """A bare Figure (or ``fig``, resized).  ``layout=None`` for the big grids: constrained
    layout costs ~0.5 s per 15 panels, so those are placed by :meth:`Figure.subplots_adjust`."""
    if fig is None:
        fig = Figure(figsize=size, layout=layout)
    else:
        fig.set_size_inches(*size)
        fig.set_layout_engine(layout)
    return fig


def _grid_adjust(fig: Figure, rows: int) -> None:
    height = fig.get_figheight()
    fig.subplots_adjust(left=0.07, right=0.985, bottom=0.5 / height,
                        top=1 - (0.62 if rows > 1 else 0.72) / height, wspace=0.26, hspace=0.3)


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
    """``[cx, cy, cz]`` for a circle (the centre of its bounding box), ``""`` otherwise."""
    if not (m.label in TABLE2 or m.label.startswith("circle")):
        return ""
    c = 0.5 * (m.X.min(axis=1) + m.X.max(axis=1))
    c = np.where(np.abs(c) < 1e-9, 0.0, np.round(c, 6))
    return "[" + ", ".join(f"{v:.5g}" for v in c) + "]"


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
        A sympy expression in :data:`~orthoglide_cas.model.X_SYMBOLS` (e.g. ξ(X)) or a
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


def plot_workspace(trajectories=None, polynomial=None, mode=kin.DEFAULT_MODE,
                   robot: Orthoglide = ORTHOGLIDE, levels: int = 13, resolution: int = 161,
                   fig: Figure | None = None, elev: float = 22.0, azim: float = -58.0,
                   polynomial_label: str = "ξ(X)") -> Figure:
    """Fig. 3: the workspace, the parallel singular surface and the circles, in 3-D.

    Parameters
    ----------
    trajectories : mapping name → path, optional
        Paths with ``duration`` and ``position(t)`` (default: the paper's T1…T5).
    polynomial : sympy expression or callable, optional
        Also draw this polynomial's zero set (e.g. the eliminated ξ(X), which covers the eight
        working modes), in thin light lines, behind the sheets ``det A(X, IKP(X)) = 0`` of
        ``mode`` (always drawn, dark).  Pass a square-free polynomial: a squared factor does
        not change sign, and contouring finds sign changes.  See :func:`singular_function`.
    polynomial_label : str
        Its name in the legend.
    mode, robot
        Working mode and mechanism.
    levels, resolution
        Slices per axis and grid points per slice (see :func:`singular_slices`).
    fig : Figure, optional
    elev, azim : float
        View angles (degrees).

    Examples
    --------
    >>> fig = plot_workspace(levels=3, resolution=31)
    >>> ax = fig.axes[0]
    >>> ax.get_xlabel(), ax.get_zlabel()
    ('x (mm)', 'z (mm)')
    """
    from mpl_toolkits.mplot3d.art3d import Line3DCollection

    if trajectories is None:
        trajectories = paper_trajectories()
    l = robot.l_float
    fig = _new_figure(fig, (7.5, 7.0))
    ax = fig.add_subplot(projection="3d")
    for xs, ys, zs in _workspace_patches(l):
        ax.plot_surface(xs, ys, zs, color="0.6", alpha=0.10, linewidth=0, shade=False)
        ax.plot_wireframe(xs, ys, zs, color="0.55", linewidth=0.25, rstride=5, cstride=6,
                          alpha=0.5)
    mode_name = kin.mode_string(kin.parse_mode(mode))
    if polynomial is not None:
        # the polynomial's zero set (e.g. ξ(X): all eight working modes), thin and light ...
        slices = singular_slices(polynomial, mode, robot, max(3, (2 * levels) // 3),
                                 max(3, (3 * resolution) // 4))
        segs = [line for stack in slices.values() for _, lines in stack for line in lines]
        if segs:
            ax.add_collection3d(Line3DCollection(segs, colors="lightcoral", linewidths=0.45,
                                                 alpha=0.6))
        ax.plot([], [], [], color="lightcoral", label=f"{polynomial_label} = 0 (all modes)")
    # ... and the sheets of the working mode in use, dark
    slices = singular_slices(None, mode, robot, levels, resolution)
    colors = {"x": "tab:red", "y": "firebrick", "z": "darkred"}
    for axis, stack in slices.items():
        segs = [line for _, lines in stack for line in lines]
        if segs:
            ax.add_collection3d(Line3DCollection(segs, colors=colors[axis], linewidths=0.8,
                                                 alpha=0.85))
    ax.plot([], [], [], color="tab:red",
            label=f"parallel singularity det(A) = 0, working mode {mode_name}")
    ax.plot([], [], [], color="0.55", label="workspace boundary $x_j^2 + x_k^2 = l^2$")
    for idx, (label, traj) in enumerate(trajectories.items()):
        t = np.linspace(0.0, float(traj.duration), 241)
        P = traj.position(t)
        color = _TRAJ_COLORS[idx % len(_TRAJ_COLORS)]
        ax.plot(P[0], P[1], P[2], color=color, linewidth=2.2, label=f"{label}")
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
    ax.set_title(f"Fig. 3: workspace (l = {l:g} mm), parallel singular surface and "
                 f"trajectories {', '.join(trajectories)}", fontsize=10)
    ax.legend(loc="upper left", fontsize=8, framealpha=0.9)
    return fig


# --------------------------------------------------------------------------------------------
# Figs. 4-5: Cartesian rates


def _trajectory_lines(ax, motions: dict, values: Callable[[str, JointMotion], np.ndarray]):
    for idx, (name, m) in enumerate(motions.items()):
        ax.plot(m.t, values(name, m), color=_TRAJ_COLORS[idx % len(_TRAJ_COLORS)],
                linestyle=_TRAJ_STYLES[idx % len(_TRAJ_STYLES)], linewidth=1.4, label=name)


def _identical(motions: dict, attr: str) -> bool:
    arrays = [getattr(m, attr) for m in motions.values()]
    first = arrays[0]
    return all(a.shape == first.shape and np.allclose(a, first, rtol=1e-9, atol=1e-9)
               for a in arrays[1:])


def _cartesian_rates(motions, attr: str, what: str, unit: str, number: str,
                     fig: Figure | None) -> Figure:
    motions = _named(motions)
    fig = _new_figure(fig, (12.0, 3.8), layout=None)
    axes = fig.subplots(1, 3, sharex=True)
    _grid_adjust(fig, 1)
    symbols = ("ẋ", "ẏ", "ż") if attr == "Xd" else ("ẍ", "ÿ", "z\u0308")
    for k, ax in enumerate(axes):
        _trajectory_lines(ax, motions, lambda _, m, k=k: getattr(m, attr)[k])
        ax.set_title(f"({'abc'[k]}) {symbols[k]} along {', '.join(motions)}", fontsize=10)
        ax.set_xlabel("t (s)")
        ax.set_ylabel(f"{symbols[k]} ({unit})")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    note = " (identical for all the trajectories)" if len(motions) > 1 and _identical(
        motions, attr) else ""
    fig.suptitle(f"Fig. {number}: Cartesian {what} along {', '.join(motions)}{note}",
                 fontsize=11, y=1 - 0.12 / fig.get_figheight())
    return fig


def plot_cartesian_velocities(motions, fig: Figure | None = None) -> Figure:
    """Fig. 4: ẋ, ẏ, ż (mm/s) against t, one line per trajectory.

    Examples
    --------
    >>> from orthoglide_cas.trajectory import joint_motion, paper_trajectory
    >>> fig = plot_cartesian_velocities({"T3": joint_motion(paper_trajectory("T3"), 51)})
    >>> fig.axes[0].get_ylabel(), fig.axes[0].get_xlabel()
    ('ẋ (mm/s)', 't (s)')
    """
    return _cartesian_rates(motions, "Xd", "velocities", "mm/s", "4", fig)


def plot_cartesian_accelerations(motions, fig: Figure | None = None) -> Figure:
    """Fig. 5: ẍ, ÿ, z̈ (mm/s²) against t, one line per trajectory.

    Examples
    --------
    >>> from orthoglide_cas.trajectory import joint_motion, paper_trajectory
    >>> fig = plot_cartesian_accelerations({"T3": joint_motion(paper_trajectory("T3"), 51)})
    >>> fig.axes[2].get_ylabel()
    'z̈ (mm/s²)'
    """
    return _cartesian_rates(motions, "Xdd", "accelerations", "mm/s²", "5", fig)


# --------------------------------------------------------------------------------------------
# Fig. 6: joint motion


def plot_joint_motion(motions, fig: Figure | None = None) -> Figure:
    """Fig. 6: ρ_i (mm), ρ̇_i (mm/s), ρ̈_i (mm/s²) per trajectory: a grid of n × 3 panels.

    Rows are trajectories (named in the panel titles with their centre), columns (a) joint
    positions, (b) velocities, (c) accelerations; three lines ρ1, ρ2, ρ3 per panel.

    Examples
    --------
    >>> from orthoglide_cas.trajectory import joint_motion, paper_trajectory
    >>> fig = plot_joint_motion({"T1": joint_motion(paper_trajectory("T1"), 51)})
    >>> [ax.get_ylabel() for ax in fig.axes]
    ['ρ (mm)', 'ρ̇ (mm/s)', 'ρ̈ (mm/s²)']
    """
    motions = _named(motions)
    n = len(motions)
    fig = _new_figure(fig, (12.0, 2.5 * n + 0.8), layout=None)
    axes = fig.subplots(n, 3, sharex=True, squeeze=False)
    _grid_adjust(fig, n)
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
            if r == 0:
                ax.legend(fontsize=8, ncols=3, loc="best")
    fig.suptitle(f"Fig. 6: joint positions, velocities and accelerations along "
                 f"{', '.join(motions)}", fontsize=11, y=1 - 0.12 / fig.get_figheight())
    return fig


# --------------------------------------------------------------------------------------------
# Figs. 8-9: errors


def _unit(scale: float) -> str:
    return "mm" if scale == PAPER_SCALE else f"{scale:g} × k-units"


def plot_joint_errors(motions, model: ErrorModel = PAPER_MODEL, scale: float = PAPER_SCALE,
                      show_table1: bool = True, fig: Figure | None = None) -> Figure:
    """Fig. 8-like: the modeled joint errors ``Δρ_i = k1 + k2 ρ̇_i + k3 ρ̈_i`` per trajectory.

    A grid of n × 3 panels (rows trajectories, columns Δρ1, Δρ2, Δρ3), in the paper's Table 2
    convention (``scale`` × the model with the k's as printed, labelled mm).  The measured
    series of the paper's Fig. 8 are not published; with ``show_table1`` the measured minimum
    and maximum of Table 1 (µm, converted to mm) are drawn as dotted lines for the paper's
    trajectories, for comparison.

    Examples
    --------
    >>> from orthoglide_cas.trajectory import joint_motion, paper_trajectory
    >>> fig = plot_joint_errors({"T2": joint_motion(paper_trajectory("T2"), 51)})
    >>> fig.axes[1].get_ylabel()
    'Δρ₂ (mm)'
    """
    motions = _named(motions)
    n = len(motions)
    fig = _new_figure(fig, (12.0, 2.5 * n + 0.8), layout=None)
    axes = fig.subplots(n, 3, sharex=True, squeeze=False)
    _grid_adjust(fig, n)
    unit = _unit(scale)
    for r, (name, m) in enumerate(motions.items()):
        e = scale * joint_errors(m, model)
        for i in range(3):
            ax = axes[r, i]
            ax.plot(m.t, e[i], color="tab:red", linewidth=1.3, label="model (Eq. 12)")
            if show_table1 and name in TABLE1 and scale == PAPER_SCALE:
                lo, hi, _ = TABLE1[name][f"rho{i + 1}"]
                for value, text in ((lo, "Table 1 measured min/max"), (hi, None)):
                    ax.axhline(float(value) / 1000.0, color="k", linestyle=":", linewidth=1.0,
                               label=text)
            ax.set_title(f"({'abc'[i]}{r + 1}) {name} {_center_text(m)}".rstrip()
                         + f": Δρ{'₁₂₃'[i]}", fontsize=9)
            ax.set_ylabel(f"Δρ{'₁₂₃'[i]} ({unit})")
            ax.grid(alpha=0.3)
            if r == n - 1:
                ax.set_xlabel("t (s)")
            if r == 0 and i == 0:
                ax.legend(fontsize=7, loc="best")
    fig.suptitle(
        f"Fig. 8: modeled joint errors Δρ = k1 + k2 ρ̇ + k3 ρ̈, k = {model.k}, along "
        f"{', '.join(motions)} ({scale:g} × model, the paper's convention)", fontsize=10,
        y=1 - 0.12 / fig.get_figheight())
    return fig


def plot_cartesian_errors(motions, model: ErrorModel = PAPER_MODEL, scale: float = PAPER_SCALE,
                          show_table2: bool = True, fig: Figure | None = None) -> Figure:
    """Fig. 9: the Cartesian errors Δx, Δy, Δz of Eq. 15 along each trajectory.

    Three panels (x, y, z), one line per trajectory, in the paper's Table 2 convention.  With
    ``show_table2`` the maxima printed in Table 2 are drawn as short dotted lines in each
    paper trajectory's colour.

    Examples
    --------
    >>> from orthoglide_cas.trajectory import joint_motion, paper_trajectory
    >>> m = joint_motion(paper_trajectory("T5"))
    >>> fig = plot_cartesian_errors({"T5": m})
    >>> round(float(fig.axes[1].lines[0].get_ydata().max()), 1)   # Table 2: 3.20
    3.2
    """
    motions = _named(motions)
    dX = {name: trajectory_errors(m, model, scale).series["dX"] for name, m in motions.items()}
    fig = _new_figure(fig, (12.0, 3.9), layout=None)
    axes = fig.subplots(1, 3, sharex=True)
    _grid_adjust(fig, 1)
    unit = _unit(scale)
    for k, ax in enumerate(axes):
        _trajectory_lines(ax, motions, lambda name, _, k=k: dX[name][k])
        if show_table2 and scale == PAPER_SCALE:
            for idx, name in enumerate(motions):
                if name in TABLE2:
                    ax.axhline(table2_value(TABLE2[name][_AXES[k]][0]), xmin=0.88, xmax=1.0,
                               color=_TRAJ_COLORS[idx % len(_TRAJ_COLORS)], linestyle=":",
                               linewidth=1.6)
        ax.set_title(f"({'abc'[k]}) Δ{_AXES[k]} along {', '.join(motions)}", fontsize=10)
        ax.set_xlabel("t (s)")
        ax.set_ylabel(f"Δ{_AXES[k]} ({unit})")
        ax.set_ylim(bottom=0)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8, loc="best")
    extra = "; dotted ticks at right: Table 2 maxima" if show_table2 and any(
        n in TABLE2 for n in motions) and scale == PAPER_SCALE else ""
    fig.suptitle(f"Fig. 9: Cartesian errors (Eq. 15, {scale:g} × output, k = {model.k}) along "
                 f"{', '.join(motions)}{extra}", fontsize=10,
                 y=1 - 0.12 / fig.get_figheight())
    return fig


# --------------------------------------------------------------------------------------------
# All figures, files, and the reproduce stage


def paper_motions(samples: int = 2001, robot: Orthoglide = ORTHOGLIDE) -> dict[str, JointMotion]:
    """The joint motions of T1…T5, by name.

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
    from . import __version__

    creator = f"orthoglide-cas {__version__}"
    if fmt == "png":
        return {"Title": caption, "Software": creator}
    if fmt == "svg":
        return {"Title": caption, "Creator": creator, "Date": None}
    return {"Title": caption, "Creator": creator, "CreationDate": None}


def xi_polynomial(robot: Orthoglide = ORTHOGLIDE):
    """The square-free part of ξ(X) for ``robot``'s leg length, from
    :mod:`orthoglide_cas.singularity`, or None.

    ``None`` when the elimination module is not installed.  ξ(X) is the sphere ``‖X‖² = l²``
    squared times a degree-14 surface; the square-free part (their product) changes sign across
    every sheet, which is what contouring needs.

    Examples
    --------
    >>> import sympy as sp
    >>> p = xi_polynomial()
    >>> p is None or sp.Poly(p, *X_SYMBOLS).total_degree() == 16
    True
    """
    try:
        from .singularity import xi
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

    Examples
    --------
    ``orthoglide-cas reproduce --figure-format svg`` runs it with
    ``context["figure_format"] = "svg"``; a format matplotlib cannot write here is refused
    before anything is drawn:

    >>> stage_figures(Path("results"), {"summary": [], "figure_format": "gif"})
    Traceback (most recent call last):
    ...
    orthoglide_cas.exceptions.InputError: figure format must be one of png, svg, pdf, got 'gif'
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
            ("square-free part of xi(X) from orthoglide_cas.singularity (light) and "
             if polynomial is not None else "")
            + "det A(X, IKP(X)) = 0 in the default working mode +++ (dark)"),
        "items": [{"file": f, "caption": it["caption"]} for f, it in zip(files, items,
                                                                            strict=True)],
    }
    if note:
        context["figures"]["note"] = note
    context["summary"].append(f"figures: {len(files)} {fmt.upper()} files in {out}/figures/")
    return files
