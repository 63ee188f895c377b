"""Fig. 3 (private part of :mod:`orthoglide_cas.plotting`): the workspace, the parallel
singular surface as contour lines on planar slices, and the section x = y."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from orthoglide_cas import kinematics as kin
from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.mechanisms.orthoglide import (
    PROTOTYPE,
    X_SYMBOLS,
    Orthoglide,
)
from orthoglide_cas.path.trajectory import paper_trajectories
from orthoglide_cas.plotting._figure import _AXES, _TRAJ_COLORS, new_figure


def singular_function(polynomial=None, mode=kin.DEFAULT_MODE,
                      robot: Orthoglide = PROTOTYPE) -> Callable[[np.ndarray], np.ndarray]:
    """The function whose zero set is drawn as the singular surface of Fig. 3.

    Parameters
    ----------
    polynomial : sympy expression, callable or None
        ``None`` (default): ``det A(X, IKP(X)) / (8 l^3)`` in ``mode`` (the legs have length
        l, so this is the signed volume of the three unit leg vectors, in [-1, 1]).
        A sympy expression in :data:`~orthoglide_cas.mechanisms.orthoglide.X_SYMBOLS` (e.g.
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


def singular_slices(polynomial=None, mode=kin.DEFAULT_MODE, robot: Orthoglide = PROTOTYPE,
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
                   robot: Orthoglide = PROTOTYPE, levels: int = 13, resolution: int = 161,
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
