"""The paper's figures: the singular surface is where det(A) vanishes, the plotted data are the
library's numbers (Table 2 within rounding), every axis has units, nothing touches pyplot."""

from __future__ import annotations

import json

import matplotlib
import numpy as np
import pytest
import sympy as sp

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from orthoglide_cas import kinematics as kin  # noqa: E402
from orthoglide_cas import plotting as P  # noqa: E402
from orthoglide_cas.base.exceptions import InputError  # noqa: E402
from orthoglide_cas.base.paper import TABLE1, TABLE2, table2_tolerance  # noqa: E402
from orthoglide_cas.errors import ErrorModel, trajectory_errors  # noqa: E402
from orthoglide_cas.mechanisms.orthoglide import X_SYMBOLS  # noqa: E402
from orthoglide_cas.path.trajectory import (  # noqa: E402
    Circle,
    Segment,
    joint_motion,
    paper_trajectory,
)
from orthoglide_cas.report import reproduce  # noqa: E402

L = 310.0


@pytest.fixture(scope="module")
def motions():
    return P.paper_motions(samples=2001)


@pytest.fixture(scope="module")
def small_motions():
    return P.paper_motions(samples=101)


def _points(slices):
    return np.concatenate([p for stack in slices.values() for _, lines in stack for p in lines])


def _distance_to_zero_set(f, pts, h=1e-3):
    """First-order distance |f| / |grad f| (central differences), per point."""
    X = pts.T
    grad = np.empty_like(X)
    for k in range(3):
        e = np.zeros((3, 1))
        e[k] = h
        grad[k] = (f(X + e) - f(X - e)) / (2 * h)
    return np.abs(f(X)) / np.linalg.norm(grad, axis=0), np.linalg.norm(grad, axis=0)


# ------------------------------------------------------------------------- the singular surface

def test_singular_function_is_det_a_of_the_ikp_over_8_l_cubed():
    rng = np.random.default_rng(1)
    X = rng.uniform(-150, 150, size=(3, 50))
    f = P.singular_function()
    expected = kin.det_a(X, kin.ikp(X)) / (8 * L**3)
    assert np.allclose(f(X), expected, rtol=1e-13, atol=1e-15)
    # legs have length l: the normalised determinant is a volume of unit vectors, in [-1, 1]
    assert np.all(np.abs(f(X)) <= 1 + 1e-12)


def _bisect(g, lo, hi, iters=80):
    glo = g(lo)
    for _ in range(iters):
        mid = 0.5 * (lo + hi)
        if np.sign(g(mid)) == np.sign(glo):
            lo, glo = mid, g(mid)
        else:
            hi = mid
    return 0.5 * (lo + hi)


def test_singular_surface_crosses_the_diagonal_at_l_over_sqrt6():
    f = P.singular_function()
    d = np.ones(3)

    def g(a):
        return float(f(a * d))

    assert g(0.0) < 0 < g(170.0)
    assert _bisect(g, 0.0, 170.0) == pytest.approx(L / np.sqrt(6), rel=1e-12)
    # the closed form (2a - s)(s + a)^2, s = sqrt(l^2 - 2a^2), matches at other points too
    for a in (-100.0, 30.0, 150.0):
        s = np.sqrt(L**2 - 2 * a * a)
        assert g(a) == pytest.approx((2 * a - s) * (s + a) ** 2 / L**3, rel=1e-12)


def test_sphere_where_two_coordinates_are_negative_is_singular():
    # |X| = l and X_i < 0 give rho_i = X_i + |X_i| = 0 in mode +++: that leg is X itself;
    # with two such legs two rows of A coincide.
    f = P.singular_function()
    rng = np.random.default_rng(7)
    for _ in range(20):
        u = rng.normal(size=3)
        u[:2] = -np.abs(u[:2])
        X = L * u / np.linalg.norm(u)
        assert abs(float(f(X))) < 1e-12


def test_slices_lie_on_det_a_zero_set_within_a_grid_step():
    res = 81
    s = P.singular_slices(levels=5, resolution=res)
    pts = _points(s)
    assert len(pts) > 200
    assert np.all((kin.radicands(pts.T, L) >= -1e-6).all(axis=0))  # never outside
    dist, grad = _distance_to_zero_set(P.singular_function(), pts)
    step = 2 * L / (res - 1)
    keep = grad > 1e-6
    assert keep.mean() > 0.9
    assert np.max(dist[keep]) < step
    # and mostly much closer (linear interpolation error is second order)
    assert np.median(dist[keep]) < 0.1 * step


def test_slice_levels_are_the_requested_stack():
    s = P.singular_slices(levels=4, resolution=21, axes="xz")
    assert set(s) == {"x", "z"}
    levels = [lv for lv, _ in s["x"]]
    assert levels == pytest.approx(list(np.linspace(-L, L, 6)[1:-1]))
    for lv, lines in s["x"]:
        for p in lines:
            assert np.all(p[:, 0] == lv)


def test_polynomial_plug_in_sphere_and_callable_agree():
    x, y, z = X_SYMBOLS
    res = 121
    sym = P.singular_slices(x**2 + y**2 + z**2 - 200**2, levels=5, resolution=res)
    call = P.singular_slices(lambda a, b, c: a * a + b * b + c * c - 200.0**2, levels=5,
                             resolution=res)
    p1, p2 = _points(sym), _points(call)
    assert p1.shape == p2.shape and np.allclose(p1, p2)
    r = np.linalg.norm(p1, axis=1)
    step = 2 * L / (res - 1)
    assert np.max(np.abs(r - 200)) < step**2 / 200  # chord error of the linear interpolation


def test_polynomial_with_other_symbols_is_refused():
    with pytest.raises(InputError, match="x, y, z only"):
        P.singular_function(sp.Symbol("q") * X_SYMBOLS[0])
    with pytest.raises(InputError):
        P.singular_slices(levels=0)
    with pytest.raises(InputError):
        P.singular_slices(axes="w")


def test_xi_vanishes_on_the_det_a_sheets():
    """Two routes to the same surface: the eliminated xi(X) (exact polynomial) vanishes on the
    zero set of the numeric det(A)(X, IKP(X)) of the default mode."""
    xi = P.xi_polynomial()
    if xi is None:
        pytest.skip("orthoglide_cas.kinematics.singularity (the elimination) is not installed")
    res = 81
    pts = _points(P.singular_slices(levels=5, resolution=res))
    f = P.singular_function(xi)
    dist, grad = _distance_to_zero_set(f, pts)
    keep = grad > 0
    assert keep.mean() > 0.9
    assert np.median(dist[keep]) < 2 * L / (res - 1)
    # away from the det(A) sheets xi is far from zero: the home pose is not singular
    assert abs(float(f(np.zeros(3)))) > 0


# ------------------------------------------------------------------------------ the figures

FIGURES = {
    "fig4": lambda m: P.plot_cartesian_velocities(m),
    "fig5": lambda m: P.plot_cartesian_accelerations(m),
    "fig6": lambda m: P.plot_joint_motion(m),
    "fig8": lambda m: P.plot_joint_errors(m),
    "fig9": lambda m: P.plot_cartesian_errors(m),
}


@pytest.mark.parametrize("name", sorted(FIGURES))
def test_every_axis_has_units_and_every_title_names_the_trajectory(name, small_motions):
    fig = FIGURES[name](small_motions)
    assert isinstance(fig, Figure)
    assert fig.get_suptitle().startswith(f"Fig. {name[3:]}")
    first_column = fig.axes[::3] if len(fig.axes) > 3 else fig.axes
    for ax in fig.axes:
        assert ax.get_xlabel() in ("t (s)", "")
        # Fig. 8 says its one unit once per row (left column); every other panel has its own
        if ax in first_column or name != "fig8":
            assert "(" in ax.get_ylabel() and ax.get_ylabel().endswith(")")
        else:
            assert ax.get_ylabel() == ""
        assert any(t in ax.get_title() for t in small_motions)
    assert fig.legends or any(ax.get_legend() is not None for ax in fig.axes)
    assert fig.axes[-1].get_xlabel() == "t (s)"


def test_fig3_labels_legend_and_circles():
    fig = P.plot_workspace(levels=3, resolution=31)
    ax = fig.axes[0]
    assert (ax.get_xlabel(), ax.get_ylabel(), ax.get_zlabel()) == ("x (mm)", "y (mm)", "z (mm)")
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    assert labels[-5:] == ["T1", "T2", "T3", "T4", "T5"]
    assert any("det(A) = 0" in t for t in labels)
    # the workspace boundary says what j and k are
    boundary = next(t for t in labels if "workspace boundary" in t)
    assert "j ≠ k ∈ {x, y, z}" in boundary and "det(B) = 0" in boundary
    # each circle is drawn at its centre's height with radius 40
    for name in TABLE2:
        line = next(li for li in ax.lines if li.get_label() == name)
        xs, ys, zs = line.get_data_3d()
        c = paper_trajectory(name).center
        assert np.allclose(zs, c[2])
        assert np.allclose(np.hypot(xs - c[0], ys - c[1]), 40)


def test_fig9_plots_eq15_and_reproduces_table2_maxima(motions):
    fig = P.plot_cartesian_errors(motions)
    for k, axis in enumerate("xyz"):
        lines = [li for li in fig.axes[k].lines if li.get_label() in TABLE2]
        assert [li.get_label() for li in lines] == list(TABLE2)
        for li in lines:
            name = li.get_label()
            series = trajectory_errors(motions[name]).series["dX"][k]
            assert np.array_equal(li.get_ydata(), series)
            pmax = TABLE2[name][axis][0]
            assert abs(li.get_ydata().max() - float(pmax)) <= table2_tolerance(pmax)


def test_fig6_plots_the_joint_motion(small_motions):
    fig = P.plot_joint_motion(small_motions)
    axes = np.array(fig.axes).reshape(5, 3)
    for r, (name, m) in enumerate(small_motions.items()):
        for c, attr in enumerate(("rho", "rhod", "rhodd")):
            for i in range(3):
                assert np.array_equal(axes[r, c].lines[i].get_ydata(), getattr(m, attr)[i])
        cx, cy, cz = paper_trajectory(name).center
        assert f"[{cx:.0f}, {cy:.0f}, {cz:.0f}]" in axes[r, 0].get_title()


def test_fig8_model_and_table1_band(small_motions):
    model = ErrorModel(1e-5, 2e-7, 1e-7)
    fig = P.plot_joint_errors(small_motions, model=model)
    axes = np.array(fig.axes).reshape(5, 3)
    for r, (name, m) in enumerate(small_motions.items()):
        for i in range(3):
            ax = axes[r, i]
            expected = 1e3 * (1e-5 + 2e-7 * m.rhod[i] + 1e-7 * m.rhodd[i])
            assert np.allclose(ax.lines[0].get_ydata(), expected, rtol=1e-12)
            lo, hi, _ = TABLE1[name][f"rho{i + 1}"]
            band = sorted(float(li.get_ydata()[0]) for li in ax.lines[1:])
            assert band == pytest.approx([float(lo) / 1e3, float(hi) / 1e3])
    # the raw model (scale 1) has no Table 1 band: the units differ
    raw = P.plot_joint_errors(small_motions, scale=1.0)
    assert all(len(ax.lines) == 1 for ax in raw.axes)


def test_identical_rates_are_said_only_when_true():
    same = {n: joint_motion(paper_trajectory(n), 51) for n in ("T1", "T5")}
    assert "identical" in P.plot_cartesian_velocities(same).get_suptitle()
    other = dict(same, small=joint_motion(Circle((0, 0, 0), radius=20), 51))
    assert "identical" not in P.plot_cartesian_velocities(other).get_suptitle()


# ------------------------------------------------------ what each figure says (issue 15)

def _renderer(fig):
    """A renderer of ``fig`` once drawn (``loc="best"`` legends are placed at draw time)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    return canvas.get_renderer()


def _legends(fig):
    return list(fig.legends) + [ax.get_legend() for ax in fig.axes if ax.get_legend()]


def _legend_labels(fig):
    return [t.get_text() for leg in _legends(fig) for t in leg.get_texts()]


@pytest.mark.parametrize("name", sorted(FIGURES))
def test_no_legend_covers_a_data_point(name, small_motions):
    """Geometric: no legend's box holds a (drawn) point of any curve, nor, for a figure
    legend, overlaps any panel."""
    fig = FIGURES[name](small_motions)
    renderer = _renderer(fig)
    for leg in _legends(fig):
        box = leg.get_window_extent(renderer)
        for ax in fig.axes:
            if leg in fig.legends:
                assert not box.overlaps(ax.get_window_extent(renderer)), (name, ax.get_title())
            for line in ax.lines:
                xy = line.get_transform().transform(line.get_xydata())
                inside = ((xy[:, 0] > box.x0) & (xy[:, 0] < box.x1)
                          & (xy[:, 1] > box.y0) & (xy[:, 1] < box.y1))
                assert not inside.any(), (name, ax.get_title(), line.get_label())


def test_fig6_has_one_legend_for_the_joints_outside_the_panels(small_motions):
    fig = P.plot_joint_motion(small_motions)
    assert all(ax.get_legend() is None for ax in fig.axes)
    assert len(fig.legends) == 1
    labels = _legend_labels(fig)
    assert labels == ["joint 1: ρ₁, ρ̇₁, ρ̈₁", "joint 2: ρ₂, ρ̇₂, ρ̈₂", "joint 3: ρ₃, ρ̇₃, ρ̈₃"]
    colors = [h.get_color() for h in fig.legends[0].legend_handles]
    for ax in fig.axes:
        assert [li.get_color() for li in ax.lines] == colors


@pytest.mark.parametrize("plot, attr", [(P.plot_cartesian_velocities, "Xd"),
                                        (P.plot_cartesian_accelerations, "Xdd")])
def test_fig45_coincident_curves_drawn_once_and_zero_said(plot, attr, small_motions):
    # the data: the five circles have the same rates, and z is exactly constant
    first = getattr(small_motions["T1"], attr)
    for m in small_motions.values():
        assert np.allclose(getattr(m, attr), first, rtol=1e-12, atol=1e-9)
        assert np.all(getattr(m, attr)[2] == 0.0)
    fig = plot(small_motions)
    labels = _legend_labels(fig)
    assert len(labels) == len(set(labels)), labels           # no duplicated entries
    assert not set(labels) & set(small_motions)              # no per-trajectory entry
    assert "T1–T5 (identical)" in labels
    for k in (0, 1):
        (line,) = fig.axes[k].lines
        assert line.get_label() == "T1–T5 (identical)"
        assert np.array_equal(line.get_ydata(), first[k])
    ax = fig.axes[2]
    (line,) = ax.lines
    assert np.all(line.get_ydata() == 0.0)
    assert "= 0 along T1–T5" in line.get_label() and "plane z = const" in line.get_label()
    assert ax.get_legend() is not None
    # a fixed scale, that of the other panels, not autoscaled around zero
    lo, hi = ax.get_ylim()
    assert lo == -hi and hi == pytest.approx(1.05 * np.abs(first[:2]).max())


def test_fig45_groups_only_what_coincides():
    same = {n: joint_motion(paper_trajectory(n), 51) for n in ("T1", "T5")}
    other = dict(same, small=joint_motion(Circle((0, 0, 0), radius=20), 51))
    fig = P.plot_cartesian_velocities(other)
    assert [li.get_label() for li in fig.axes[0].lines] == ["T1, T5 (identical)", "small"]
    assert np.array_equal(fig.axes[0].lines[1].get_ydata(), other["small"].Xd[0])
    seg = {"seg": joint_motion(Segment((0, 0, 0), (50, 20, 30), duration=1.0), 51)}
    fig = P.plot_cartesian_velocities(dict(other, **seg))
    assert [len(ax.lines) for ax in fig.axes] == [3, 3, 2]   # z is no longer zero for all
    assert [li.get_label() for li in fig.axes[2].lines] == ["T1, T5, small (identical)", "seg"]


def test_fig8_y_label_once_per_row_and_the_convention_once(small_motions):
    """Issue 20: the y label was repeated on all 15 panels.  One unit for the grid, said on
    the left column; which multiple of Eq. 12 and the Table 2 convention said once, at the
    figure's left edge; each panel's title names its joint."""
    fig = P.plot_joint_errors(small_motions)
    for i, ax in enumerate(fig.axes):
        assert ax.get_ylabel() == ("Δρᵐ (mm)" if i % 3 == 0 else "")
        assert ax.get_title().endswith(f"Δρ{'₁₂₃'[i % 3]}ᵐ")
    label = fig.get_supylabel()
    assert "10³ × Eq. 12 (mm)" in label and "Table 2 convention" in label and "metres" in label
    raw = P.plot_joint_errors(small_motions, scale=1.0)
    assert raw.axes[0].get_ylabel() == "Δρᵐ (1 × k-units)"
    assert raw.get_supylabel() == "Δρᵐ = 1 × Eq. 12 (k-units)"
    assert "Table 2" not in raw.get_supylabel()


def _unit_text(k, unit):
    """The k's with their units, written here from Eq. 12: Δρ = k1 + k2 ρ̇ + k3 ρ̈ with ρ̇ in
    mm/s and ρ̈ in mm/s², the output in ``unit``: k1 in unit, k2 in unit per (mm/s), k3 in
    unit per (mm/s²)."""
    return [f"k1 = {k[0]:g} {unit}", f"k2 = {k[1]:g} {unit}·s/mm", f"k3 = {k[2]:g} {unit}·s²/mm"]


@pytest.mark.parametrize("plot", [P.plot_joint_errors, P.plot_cartesian_errors])
def test_fig8_fig9_give_the_k_with_units(plot, small_motions):
    """Issue 20: the titles gave k = (4e-05, 5e-07, 2.4e-07) without units.  In the Table 2
    convention the output is read as metres."""
    from orthoglide_cas.errors import PAPER_MODEL

    title = plot(small_motions).get_suptitle()
    assert "k = (" not in title
    for part in _unit_text(PAPER_MODEL.k, "m"):
        assert part in title, (part, title)
    model = ErrorModel(1e-5, 2e-7, 1e-7)
    raw = plot(small_motions, model=model, scale=1.0).get_suptitle()
    for part in _unit_text(model.k, "u"):
        assert part in raw, (part, raw)


@pytest.mark.parametrize("plot", [P.plot_joint_motion, P.plot_joint_errors])
def test_panel_centres_have_units(plot, small_motions):
    fig = plot(small_motions)
    for r, name in enumerate(small_motions):
        c = paper_trajectory(name).center
        for ax in fig.axes[3 * r:3 * r + 3]:
            assert f"{name} at [{c[0]:.0f}, {c[1]:.0f}, {c[2]:.0f}] mm:" in ax.get_title()


def _dashes(line):
    """The line's dash pattern in points (on, off, ...) at its width, or None for solid."""
    offset, seq = line._dash_pattern
    return None if seq is None else tuple(float(v) for v in seq)


def _alike(a, b, tol=0.15):
    """Two dash patterns that look the same: both solid, or the same number of dashes with
    on/off fractions of the period within ``tol``."""
    if a is None or b is None:
        return a is b
    if len(a) != len(b):
        return False
    return bool(np.max(np.abs(np.array(a) / sum(a) - np.array(b) / sum(b))) < tol)


def test_fig9_every_trajectory_has_its_own_line_style(small_motions):
    """Issue 20: T3 ('-.') and T5 ((5, 1, 1, 1), a dash-dot too) looked the same.  Every pair
    of trajectories differs in line style (not only in colour), and each legend handle is
    long enough to show a whole period of its pattern."""
    fig = P.plot_cartesian_errors(small_motions)
    legend = fig.legends[0]
    renderer = _renderer(fig)
    for ax in fig.axes:
        lines = [li for li in ax.lines if li.get_label() in small_motions]
        assert [li.get_label() for li in lines] == list(small_motions)
        for a in range(len(lines)):
            for b in range(a + 1, len(lines)):
                pa, pb = _dashes(lines[a]), _dashes(lines[b])
                assert not _alike(pa, pb), (lines[a].get_label(), lines[b].get_label(), pa, pb)
                assert lines[a].get_color() != lines[b].get_color()
    handles = {t.get_text(): h for h, t in zip(legend.legend_handles, legend.get_texts(),
                                               strict=True)}
    length = legend.handlelength * legend.prop.get_size_in_points()
    for name in small_motions:
        line = next(li for li in fig.axes[0].lines if li.get_label() == name)
        assert handles[name].get_linestyle() == line.get_linestyle()
        pattern = _dashes(line)
        assert pattern is None or sum(pattern) <= length, (name, pattern, length)
    assert renderer is not None


def test_rows_of_different_durations_get_their_own_time_axis():
    """Issue 20: custom_trajectory.py drew a 0.8 s segment on a 1.2 s axis (shared x)."""
    motions = {"circle": joint_motion(Circle((40, 0, -60), radius=70, plane="yz",
                                             duration=1.2), 101),
               "segment": joint_motion(Segment((-100, -50, 0), (120, 80, 60), duration=0.8),
                                       101)}
    for plot in (P.plot_joint_motion, P.plot_joint_errors):
        fig = plot(motions)
        axes = np.array(fig.axes).reshape(2, 3)
        for r, duration in enumerate((1.2, 0.8)):
            for ax in axes[r]:
                assert ax.get_xlim() == pytest.approx((0.0, duration))
                assert ax.lines[0].get_xdata()[-1] == pytest.approx(duration)
    # panels that draw both: from the first start to the last end
    for ax in P.plot_cartesian_errors(motions).axes:
        assert ax.get_xlim() == pytest.approx((0.0, 1.2))
    # the paper's five circles (1 s each) still share one axis, without margins
    same = {n: joint_motion(paper_trajectory(n), 21) for n in ("T1", "T2")}
    fig = P.plot_joint_motion(same)
    assert all(ax.get_xlim() == pytest.approx((0.0, 1.0)) for ax in fig.axes)
    assert fig.axes[0].get_shared_x_axes().joined(fig.axes[0], fig.axes[-1])


def _example(name):
    import importlib.util
    from pathlib import Path

    path = Path(__file__).resolve().parents[2] / "examples" / f"{name}.py"
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _saved_figures(monkeypatch):
    """Every Figure saved from now on (not written)."""
    saved = []
    monkeypatch.setattr(Figure, "savefig", lambda fig, *a, **k: saved.append(fig))
    return saved


def test_custom_trajectory_example_time_axes_equal_the_durations(monkeypatch, tmp_path,
                                                                 capsys):
    saved = _saved_figures(monkeypatch)
    assert _example("custom_trajectory").main(["--out", str(tmp_path)]) == 0
    motion_fig, errors_fig = saved
    axes = np.array(motion_fig.axes).reshape(-1, 3)
    for row in axes:
        for ax in row:
            t = ax.lines[0].get_xdata()
            assert ax.get_xlim() == pytest.approx((t[0], t[-1]))
    assert {round(row[0].get_xlim()[1], 9) for row in axes} == {1.2, 0.8}
    ends = [li.get_xdata()[-1] for li in errors_fig.axes[0].lines if li.get_label()[0] != "_"]
    assert errors_fig.axes[0].get_xlim() == pytest.approx((0.0, max(ends)))


def _tick_texts(axis, renderer):
    """The tick labels drawn on ``axis`` (major and minor, inside the view), as text."""
    lo, hi = sorted(axis.get_view_interval())
    out = []
    for tick in axis.get_major_ticks() + axis.get_minor_ticks():
        for label in (tick.label1, tick.label2):   # a colour bar labels its right side
            if label.get_visible() and label.get_text() and \
                    lo * (1 - 1e-9) <= tick.get_loc() <= hi * (1 + 1e-9):
                out.append((tick.get_loc(), label.get_text()))
    return out


def _check_plain_log_ticks(bar_axis, renderer):
    texts = _tick_texts(bar_axis, renderer)
    assert len(texts) >= 2, texts
    for value, text in texts:
        assert "×" not in text and "10^" not in text and "$" not in text, text
        assert float(text.replace("\u2212", "-")) == pytest.approx(value, rel=1e-9), text


def test_error_map_colour_bar_reads_plain_numbers(monkeypatch, tmp_path, capsys):
    """Issue 20: the log colour bar read "2×10⁰"."""
    saved = _saved_figures(monkeypatch)
    assert _example("error_map").main(["--n", "7", "--out", str(tmp_path)]) == 0
    (fig,) = saved
    renderer = _renderer(fig)
    _check_plain_log_ticks(fig.axes[1].yaxis, renderer)


def test_design_map_colour_bar_reads_plain_numbers(monkeypatch, tmp_path):
    from orthoglide_cas.maps.accuracy_map import Grid, compute_map
    from orthoglide_cas.plotting.design import plot_map

    grid = np.linspace(-200, 200, 11)   # reaches centres near the singular surface
    amap = compute_map(Grid({"x": grid, "y": grid}, {"z": 80.0}), radius=40, samples=101)
    finite = amap.worst_max_mm[np.isfinite(amap.worst_max_mm)]
    assert finite.max() / finite.min() > 20          # the map is drawn on a log scale
    saved = _saved_figures(monkeypatch)
    plot_map(amap, tmp_path / "map.png")
    (fig,) = saved
    bar = next(ax for ax in fig.axes if ax.get_label() == "<colorbar>")
    assert bar.yaxis.get_scale() == "log"
    _check_plain_log_ticks(bar.yaxis, _renderer(fig))


def test_fig9_published_maxima_are_markers_outside_the_data(small_motions):
    fig = P.plot_cartesian_errors(small_motions)
    assert "Table 2 (published max)" in _legend_labels(fig)
    handle = next(h for h, t in zip(fig.legends[0].legend_handles, fig.legends[0].get_texts(),
                                    strict=True) if t.get_text() == "Table 2 (published max)")
    renderer = _renderer(fig)
    size = None
    for k, ax in enumerate(fig.axes):
        marks = [li for li in ax.lines if li.get_label().startswith("_table2")]
        assert [li.get_label().split()[-1] for li in marks] == list(TABLE2)
        box = ax.get_window_extent(renderer)
        centres = []
        for li in marks:
            name = li.get_label().split()[-1]
            # at the published value, drawn like the legend's entry (not like a trajectory)
            assert li.get_ydata()[0] == pytest.approx(float(TABLE2[name]["xyz"[k]][0]))
            assert (li.get_marker(), li.get_color()) == (handle.get_marker(), handle.get_color())
            assert li.get_linestyle() == "None"
            size = li.get_markersize() * fig.dpi / 72
            (cx, cy), = li.get_transform().transform(li.get_xydata())
            assert cx - size / 2 >= box.x1 - 0.5                # outside the panel
            centres.append((cx, cy))
        for a in range(len(centres)):                            # never on each other
            for b in range(a + 1, len(centres)):
                assert np.hypot(*np.subtract(centres[a], centres[b])) >= size
        texts = [t for t in ax.texts if t.get_text() in TABLE2]
        assert sorted(t.get_text() for t in texts) == sorted(TABLE2)
        boxes = [t.get_window_extent(renderer) for t in texts]
        for a, ba in enumerate(boxes):
            assert not ba.overlaps(box)
            for other in fig.axes:                               # nor on a neighbour's ticks
                if other is not ax:
                    assert not ba.overlaps(other.get_tightbbox(renderer))
            for bb in boxes[a + 1:]:
                assert not ba.overlaps(bb)
    # without the paper's scale there is nothing published to compare with
    raw = P.plot_cartesian_errors(small_motions, scale=1.0)
    assert "Table 2 (published max)" not in _legend_labels(raw)
    assert not any(li.get_label().startswith("_table2") for ax in raw.axes for li in ax.lines)


def test_fig3_marks_t5_closest_to_the_singular_sheet():
    """The marked closest approach is T5's, and it is the distance from T5 to det(A) = 0:
    the marked point is on the surface, the segment is normal to the surface and to the path
    (a critical point of the distance), and no point of a dense 3-D sampling of the surface
    is closer to T5."""
    from scipy.spatial import cKDTree

    fig = P.plot_workspace(levels=5, resolution=81)
    labels = _legend_labels(fig)
    closest = next(t for t in labels if t.startswith("closest approach"))
    assert closest.startswith("closest approach: T5, ")
    ax3d, ax2 = fig.axes
    line = next(li for li in ax3d.lines if li.get_label() == "_closest")
    q, p = np.array(line.get_data_3d()).T
    d = float(np.linalg.norm(q - p))
    assert f"{d:.1f} mm" in closest
    f = P.singular_function()
    h = 1e-4
    grad = np.array([(f((p + h * e)[:, None]) - f((p - h * e)[:, None]))[0] / (2 * h)
                     for e in np.eye(3)])
    assert abs(float(f(p[:, None])[0])) / np.linalg.norm(grad) < 0.05        # on it (mm)
    n = (q - p) / d
    assert abs(abs(n @ grad) / np.linalg.norm(grad) - 1) < 1e-3              # normal to it
    t5 = paper_trajectory("T5")
    t = np.linspace(0, 1, 4001)
    path = t5.position(t)
    k = int(np.argmin(np.linalg.norm(path.T - q, axis=1)))
    tangent = t5.velocity(t[k : k + 1]).ravel()
    assert abs(tangent @ n) / np.linalg.norm(tangent) < 1e-2                 # and to T5
    cloud = np.concatenate([line for stack in P.singular_slices(levels=41, resolution=241)
                            .values() for _, lines in stack for line in lines])
    dist, _ = cKDTree(cloud).query(path[:, ::4].T)
    assert d <= dist.min() + 1e-6
    assert dist.min() - d < 2.0        # the cloud's spacing, not a different sheet
    assert 13.0 < d < 14.0
    # the section panel: the circles' centres, edge-on, and the same segment
    assert ax2.get_xlabel() == "(x + y)/√2 (mm), in the plane x = y"
    seg = next(li for li in ax2.lines if li.get_label() == "_closest")
    assert np.allclose(seg.get_xdata(), [(q[0] + q[1]) / np.sqrt(2), (p[0] + p[1]) / np.sqrt(2)])
    assert np.allclose(seg.get_ydata(), [q[2], p[2]])


def test_fig3_without_section_is_one_panel():
    fig = P.plot_workspace(levels=3, resolution=31, section=False)
    assert len(fig.axes) == 1
    assert not any(t.startswith("closest") for t in _legend_labels(fig))


def test_no_pyplot_state_and_drawing_into_a_given_figure(small_motions):
    before = plt.get_fignums()
    P.plot_cartesian_errors(small_motions)
    P.plot_workspace(levels=2, resolution=21)
    assert plt.get_fignums() == before
    fig = Figure()
    assert P.plot_joint_motion({"T3": small_motions["T3"]}, fig=fig) is fig
    assert len(fig.axes) == 3


def test_bad_input_is_an_input_error():
    with pytest.raises(InputError):
        P.plot_joint_motion({})
    with pytest.raises(InputError, match="JointMotion"):
        P.plot_cartesian_errors({"T1": paper_trajectory("T1")})


# ---------------------------------------------------------------------- files and the stage

MAGIC = {"png": b"\x89PNG", "svg": b"<?xml", "pdf": b"%PDF"}


@pytest.mark.parametrize("fmt", sorted(MAGIC))
def test_save_figures_formats(tmp_path, fmt):
    items = P.save_figures(tmp_path, fmt, dpi=20, samples=21, progress=False,
                           only={"fig9_cartesian_errors"})
    assert [it["file"] for it in items] == [f"fig9_cartesian_errors.{fmt}"]
    assert (tmp_path / items[0]["file"]).read_bytes().startswith(MAGIC[fmt])


def test_save_figures_refuses_unknown_format_and_figure(tmp_path):
    with pytest.raises(InputError, match="png, svg, pdf"):
        P.save_figures(tmp_path, "jpeg")
    with pytest.raises(InputError, match="unknown figures"):
        P.save_figures(tmp_path, only={"fig7"}, progress=False)


def test_reproduce_stage_writes_every_figure_and_reports_it(tmp_path):
    from orthoglide_cas.report import STAGES

    by_name = {s.__name__.lstrip("_"): s for s in STAGES}
    stages = [by_name["stage_table2"], by_name["stage_figures"], by_name["stage_report_md"]]
    rep = reproduce(tmp_path, samples=101, stages=stages, echo=lambda *a: None,
                    options={"figure_format": "svg", "figure_dpi": 20, "figure_levels": 3,
                             "figure_resolution": 31})
    figs = sorted(p.name for p in (tmp_path / "figures").iterdir())
    assert figs == sorted(f"{stem}.svg" for stem, _ in P.FIGURES)
    assert all(f"figures/{f}" in rep["files"] for f in figs)
    saved = json.loads((tmp_path / "report.json").read_text())
    assert saved["figures"]["format"] == "svg"
    assert [it["file"] for it in saved["figures"]["items"]] == [
        f"figures/{stem}.svg" for stem, _ in P.FIGURES]
    md = (tmp_path / "report.md").read_text()
    assert md.count("](figures/") == len(P.FIGURES)


def test_cli_figure_format_option():
    from orthoglide_cas.cli import build_parser

    parser = build_parser()
    assert parser.parse_args(["reproduce"]).figure_format == "png"
    assert parser.parse_args(["reproduce", "--figure-format", "pdf"]).figure_format == "pdf"
    with pytest.raises(SystemExit) as exc:
        parser.parse_args(["reproduce", "--figure-format", "gif"])
    assert exc.value.code == 2


# ------------------------------------------------ the 3-RPR's figures (issue 20: readable)

RHO1 = "14.98"
#: Cusp 2 of the section ρ1 = 14.98 (docs/3rpr.md): joints, pose (x, y, φ), the horn's
#: direction in (ρ2, ρ3); inputs of the figure, rounded from `orthoglide-cas cusp`.
CUSP2 = {"joints": (14.98, 13.85146, 6.2601004), "xy": (-14.9637, 0.698219), "phi": -0.045376,
         "horn": (-0.0531, 0.9986)}


@pytest.fixture(scope="module")
def cusp_figure():
    """The cusp figure of a loop of 0.1 mm around cusp 2, from its horn, mode 4 first (the
    CLI's default loop), drawn once."""
    from types import SimpleNamespace

    from orthoglide_cas.analysis import cuspidal
    from orthoglide_cas.mechanisms import RPR3
    from orthoglide_cas.plotting.cuspidal import plot_cusp_loop

    change = cuspidal.assembly_mode_change(
        RPR3, list(CUSP2["joints"]), 0.1, 100, plane=(1, 2), start=4,
        start_angle=float(np.arctan2(CUSP2["horn"][1], CUSP2["horn"][0])))
    x, y = CUSP2["xy"]
    phi = CUSP2["phi"]
    cusp = SimpleNamespace(joints=np.array(CUSP2["joints"]), phi=phi,
                           pose=np.array([x, y, np.cos(phi), np.sin(phi)]))
    trace = cuspidal.singular_trace(RPR3, "rho1", RHO1,
                                    phis=np.linspace(-np.pi, np.pi, 1501)[1:])
    fig = plot_cusp_loop(change, [cusp], cusp=1, trace=trace)
    return change, fig, _renderer(fig)


def test_cusp_figure_panels_do_not_hide_each_other(cusp_figure):
    """Issue 20: the loop's inset sat on the section and hid its singular curve.  The loop is
    its own panel now: no two panels overlap, and no point of the singular curve drawn in (a)
    lies under another panel."""
    _, fig, renderer = cusp_figure
    assert len(fig.axes) == 4
    boxes = [ax.get_window_extent(renderer) for ax in fig.axes]
    for a in range(4):
        for b in range(a + 1, 4):
            assert not boxes[a].overlaps(boxes[b]), (fig.axes[a].get_title(),
                                                     fig.axes[b].get_title())
    ax = fig.axes[0]
    curve = next(li for li in ax.lines if li.get_label() == "_singular")
    xy = curve.get_transform().transform(curve.get_xydata())
    frame = boxes[0]
    shown = xy[(xy[:, 0] >= frame.x0) & (xy[:, 0] <= frame.x1)
               & (xy[:, 1] >= frame.y0) & (xy[:, 1] <= frame.y1)]
    assert len(shown) > 1000
    for box in boxes[1:]:
        under = ((shown[:, 0] > box.x0) & (shown[:, 0] < box.x1)
                 & (shown[:, 1] > box.y0) & (shown[:, 1] < box.y1))
        assert not under.any()


def _marker_box(line, renderer, k=0):
    from matplotlib.transforms import Bbox

    (x, y), = line.get_transform().transform(line.get_xydata()[k:k + 1])
    r = line.get_markersize() * line.get_figure().dpi / 72 / 2
    return Bbox.from_extents(x - r, y - r, x + r, y + r)


def test_cusp_figure_modes_stay_visible_next_to_the_cusp(cusp_figure):
    """Issue 20: "mode 2" (its marker at the cusp's pose, 0.0002 rad away) was hidden under
    the cusp's marker.  The cusp's marker is hollow or below every mode's marker it touches,
    and no mode's label overlaps the cusp's marker."""
    _, fig, renderer = cusp_figure
    bx = fig.axes[1]
    cusp = next(li for li in bx.lines if "cusp" in li.get_label())
    cbox = _marker_box(cusp, renderer)
    hollow = cusp.get_markerfacecolor() == "none"
    modes = [li for li in bx.lines if li.get_marker() == "o"]
    touching = [li for li in modes if _marker_box(li, renderer).overlaps(cbox)]
    assert touching, "the figure no longer shows a mode at the cusp's pose"
    for li in touching:
        assert hollow or li.get_zorder() > cusp.get_zorder()
    labels = [t for t in bx.texts if t.get_text().startswith("mode ")]
    assert len(labels) >= 3
    for t in labels:
        assert not t.get_window_extent(renderer).overlaps(cbox), t.get_text()


def _det_by_differences(mech, X, rho, h=1e-6):
    """det of ∂(F, c² + s² − 1)/∂(x, y, c, s) by central differences of the constraint
    values (an independent reference for mech.det_a)."""
    n = X.shape[1]
    J = np.empty((n, 4, 4))
    for k in range(4):
        e = np.zeros((4, 1))
        e[k] = h
        up = np.vstack([mech.constraint_values(X + e, rho), (X + e)[2] ** 2 + (X + e)[3] ** 2])
        dn = np.vstack([mech.constraint_values(X - e, rho), (X - e)[2] ** 2 + (X - e)[3] ** 2])
        J[:, :, k] = ((up - dn) / (2 * h)).T
    return np.linalg.det(J)


def test_cusp_figure_traces_det_a_along_the_lifted_path(cusp_figure):
    """Issue 20: near cusp 2 the lifted path and det A = 0 look touching in (b).  Panel (d)
    draws |det A| along it (checked against a finite-difference Jacobian), the certified lower
    bound per segment (below the samples, above 0 where proved) and the zero line."""
    from orthoglide_cas.mechanisms import RPR3

    change, fig, _ = cusp_figure
    dx = fig.axes[3]
    assert dx.get_ylabel() == "|det A| (mm⁴)" and dx.get_xlabel().startswith("loop parameter")
    line = next(li for li in dx.lines if li.get_label().startswith("|det A|"))
    t, values = line.get_xdata(), line.get_ydata()
    assert np.array_equal(t, np.arange(change.samples + 1) / change.samples)
    reference = np.abs(_det_by_differences(RPR3, change.poses, change.rho))
    assert np.allclose(values, reference, rtol=1e-6)
    zero = [li for li in dx.lines if li.get_label() == "det A = 0"]
    assert zero and np.all(np.asarray(zero[0].get_ydata()) == 0)
    (stairs,) = [p for p in dx.patches if "certified" in p.get_label()]
    lower, edges, _ = stairs.get_data()
    assert np.allclose(edges, t)
    assert np.all(lower <= np.minimum(values[:-1], values[1:]) * (1 + 1e-9))
    if change.claim("det A != 0").status == "proved":
        assert np.all(lower > 0)
    # the path's lowest |det A| is where it passes the cusp, far from 0 on the drawn scale
    assert values.min() > 0.02 * values.max()
    assert dx.get_ylim()[0] <= 0 < values.min()


@pytest.fixture(scope="module")
def section_figure():
    from orthoglide_cas.analysis.assembly_modes import count_real_modes, grid, singular_section
    from orthoglide_cas.mechanisms import RPR3
    from orthoglide_cas.plotting.sections import plot_section

    sec = singular_section(RPR3, "rho1", RHO1)
    mc = count_real_modes(RPR3, "rho1", RHO1, grid(2, 34, 4), grid(2, 34, 4))
    fig = plot_section(sec, mc, point=("15.38", "12"), point_modes=6)
    return sec, fig, _renderer(fig)


def test_section_title_names_the_mechanism_not_its_identifier(section_figure):
    _, fig, _ = section_figure
    titles = [fig.get_suptitle()] + [ax.get_title() for ax in fig.axes]
    assert not any("3rpr" in t for t in titles), titles
    assert "3-RPR" in fig.get_suptitle()


def test_section_point_drawn_at_its_place_clear_of_the_curve(section_figure):
    """Issue 20: the star sat on the boundary it is 0.40 mm from.  Panel (b) draws it to scale
    at its exact place, the marker clear of every curve point drawn there; the drawn gap ends
    on the curve: the exact number of real modes changes across its end (6 before, 4 after),
    and the star is on the six-mode side."""
    from orthoglide_cas.analysis.assembly_modes import real_mode_count
    from orthoglide_cas.mechanisms import RPR3

    _, fig, renderer = section_figure
    ax, zx = fig.axes
    for axes in (ax, zx):
        (star,) = [li for li in axes.lines if li.get_label() == "_point"]
        assert star.get_xydata().tolist() == [[15.38, 12.0]]
        lo_x, hi_x = axes.get_xlim()
        lo_y, hi_y = axes.get_ylim()
        assert lo_x < 15.38 < hi_x and lo_y < 12 < hi_y
    (star,) = [li for li in zx.lines if li.get_label() == "_point"]
    (curve,) = [li for li in zx.lines if li.get_label() == "_curve"]
    centre = star.get_transform().transform(star.get_xydata())[0]
    pts = curve.get_transform().transform(curve.get_xydata())
    radius = star.get_markersize() * fig.dpi / 72 / 2
    dot = curve.get_markersize() * fig.dpi / 72 / 2
    assert len(pts) > 20
    assert np.min(np.hypot(*(pts - centre).T)) > radius + dot
    # the gap along ρ3 = 12: an arrow from the star to the curve, of the length it says
    arrows = [t for t in zx.texts if t.arrow_patch is not None and t.get_text() == ""]
    ends = [np.array(t.xy, dtype=float) for t in arrows]
    (end,) = [e for e in ends if e[1] == 12.0]
    assert 0.3 < end[0] - 15.38 < 0.5
    assert any(f"{end[0] - 15.38:.2f} mm" in t.get_text() for t in zx.texts)
    before = real_mode_count(RPR3, [RHO1, str(round(end[0] - 0.01, 6)), "12"])
    after = real_mode_count(RPR3, [RHO1, str(round(end[0] + 0.01, 6)), "12"])
    assert (before, after) == (6, 4)
    assert real_mode_count(RPR3, [RHO1, "15.38", "12"]) == 6
