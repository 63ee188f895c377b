"""Figures of the design tools: accuracy heat maps and the Fig. 8-like fit plot.

Matplotlib with the Agg backend (no display needed); no mathematics lives here: each function
draws what :mod:`orthoglide_cas.maps.accuracy_map` or :mod:`orthoglide_cas.errors.fitting`
computed.  :func:`plot_map` is what ``AccuracyMap.save(..., plot=plot_map)`` calls.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

__all__ = ["plot_map", "plot_fit"]


def _pyplot():
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    return plt


def _plain_log_ticks(axis) -> None:
    """A log axis ticked at 1, 2, 5 × 10^k, written as plain numbers (``2``, ``50``, ``0.1``:
    not matplotlib's ``2×10⁰``); the other decade subdivisions as unlabelled minor ticks.

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> ax = Figure().add_subplot()
    >>> ax.set_yscale("log")
    >>> _ = ax.set_ylim(1.1, 20)
    >>> _plain_log_ticks(ax.yaxis)
    >>> [ax.yaxis.get_major_formatter()(v) for v in (2.0, 10.0, 0.05)]
    ['2', '10', '0.05']
    """
    from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter

    axis.set_major_locator(LogLocator(subs=(1.0, 2.0, 5.0)))
    axis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
    axis.set_minor_formatter(NullFormatter())


def plot_map(amap, path) -> Path:
    """Heat map of the worst-axis max error per centre; marked centres are not ``ok``.

    A plane map is one panel; a 3-D box one panel per level of its last axis (at most 9,
    evenly chosen).

    Parameters
    ----------
    amap : AccuracyMap
        From :func:`orthoglide_cas.maps.accuracy_map.compute_map` on a plane or a box.
    path : str or Path
        The image file to write (its suffix chooses the format).

    Returns
    -------
    Path
        ``path``.

    Examples
    --------
    >>> import tempfile, os
    >>> from orthoglide_cas.maps.accuracy_map import compute_map, plane_grid
    >>> amap = compute_map(plane_grid("z=0", (-40, 40), 40), samples=51)
    >>> plot_map(amap, os.path.join(tempfile.mkdtemp(), "m.png")).stat().st_size > 1000
    True
    """
    from orthoglide_cas.maps.accuracy_map import LIMITS, OK, SERIAL, SINGULAR, WORKSPACE
    from orthoglide_cas.mechanism.angles import unit

    plt = _pyplot()
    names = list(amap.grid.axes)
    shape = amap.shape
    worst = amap.worst_max_mm.reshape(shape)
    status = amap.status.reshape(shape)
    if len(shape) == 2:
        plane = ", ".join(f"centres at {k} = {v:g} {unit(k)}" for k, v in amap.grid.fixed.items())
        panels = [(worst, status, plane)]
    else:
        levels = np.unique(np.linspace(0, shape[2] - 1, min(9, shape[2])).round().astype(int))
        zs = amap.grid.axes[names[2]]
        panels = [(worst[:, :, k], status[:, :, k], f"{names[2]} = {zs[k]:g} {unit(names[2])}")
                  for k in levels]
    ncol = min(3, len(panels))
    nrow = -(-len(panels) // ncol)
    fig, axs = plt.subplots(nrow, ncol, figsize=(4.8 * ncol + 1.0, 4.2 * nrow), squeeze=False,
                            layout="constrained")
    finite = worst[np.isfinite(worst)]
    vmin, vmax = (float(finite.min()), float(finite.max())) if finite.size else (0.0, 1.0)
    # near singularities the error grows without bound: a log scale keeps the useful range
    norm = None
    if finite.size and vmin > 0 and vmax / vmin > 20:
        from matplotlib.colors import LogNorm

        norm = LogNorm(vmin=vmin, vmax=vmax)
    u, v = amap.grid.axes[names[0]], amap.grid.axes[names[1]]
    du = (u[1] - u[0]) if len(u) > 1 else 1.0
    dv = (v[1] - v[0]) if len(v) > 1 else 1.0
    extent = (u[0] - du / 2, u[-1] + du / 2, v[0] - dv / 2, v[-1] + dv / 2)
    marks = {LIMITS: ("x", "actuator limits"), WORKSPACE: ("s", "leaves workspace"),
             SINGULAR: ("^", "singularity"), SERIAL: ("v", "serial singularity")}
    image = None
    for ax, (w, s, title) in zip(axs.ravel(), panels, strict=False):
        scale = {"norm": norm} if norm is not None else {"vmin": vmin, "vmax": vmax}
        image = ax.imshow(w.T, origin="lower", extent=extent, cmap="viridis", aspect="equal",
                          interpolation="nearest", **scale)
        uu, vv = np.meshgrid(u, v, indexing="ij")
        for code, (marker, label) in marks.items():
            sel = s == code
            if sel.any():
                ax.scatter(uu[sel], vv[sel], marker=marker, s=12, c="0.55" if code != LIMITS
                           else "red", label=label, linewidths=0.6)
        ok = np.where(s == OK, w, np.nan)
        if np.isfinite(ok).any():
            i, j = np.unravel_index(np.nanargmin(ok), ok.shape)
            ax.plot(u[i], v[j], "w*", ms=10, mec="k",
                    label="best" if len(panels) == 1 else "best of the panel")
        ax.set_xlabel(f"{names[0]} ({unit(names[0])})")
        ax.set_ylabel(f"{names[1]} ({unit(names[1])})")
        ax.set_title(title, fontsize=9)
    for ax in axs.ravel()[len(panels):]:
        ax.axis("off")
    seen = {}
    for ax in axs.ravel():
        for h, lab in zip(*ax.get_legend_handles_labels(), strict=True):
            seen.setdefault(lab, h)
    if seen:
        fig.legend(list(seen.values()), list(seen), loc="outside lower center",
                   ncol=len(seen), fontsize=8)
    if image is not None:
        bar = fig.colorbar(image, ax=axs.ravel().tolist(), shrink=0.8,
                           label="worst-axis max error (mm, Table 2 convention)")
        if norm is not None:
            _plain_log_ticks(bar.ax.yaxis)
    p = amap.params
    if "robot" in p:  # a mechanism other than the Orthoglide
        plane = p["circle_plane"]
        plane = plane if isinstance(plane, str) else ",".join(p["pose"][i] for i in plane)
        fig.suptitle(f"{p['robot']} (mode {p['mode']}): circle r = {p['radius']:g} "
                     f"({plane}), {p['duration_s']:g} s, {p['samples']} samples", fontsize=10)
    else:
        fig.suptitle(f"circle r = {p['radius_mm']:g} mm ({p['circle_plane']}), "
                     f"{p['duration_s']:g} s, {p['samples']} samples", fontsize=10)
    path = Path(path)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_fit(meas, fit, path) -> Path:
    """The paper's Fig. 8: measured (black dots) and modeled (red) Δρ_i per joint (rows) and
    run (columns), in µm.

    Parameters
    ----------
    meas : Measurements
        The measurements the model was fitted to
        (:class:`orthoglide_cas.errors.fitting.Measurements`).
    fit : FitResult
        From :func:`orthoglide_cas.errors.fitting.fit_error_model` on ``meas``.
    path : str or Path
        The image file to write (its suffix chooses the format).

    Returns
    -------
    Path
        ``path``.

    Examples
    --------
    >>> import tempfile, os
    >>> from orthoglide_cas.errors.fitting import fit_error_model, simulate_measurements
    >>> m = simulate_measurements(["T3"], samples=51, noise_um=5)
    >>> p = plot_fit(m, fit_error_model(m), os.path.join(tempfile.mkdtemp(), "f.png"))
    >>> p.stat().st_size > 1000
    True
    """
    path = Path(path)
    plt = _pyplot()
    runs = meas.runs or [""]
    ncol = len(runs)
    joints = meas.drho.shape[0]
    fig, axs = plt.subplots(joints, ncol, figsize=(3.2 * ncol + 1.0, 7.0 * joints / 3),
                            squeeze=False, sharey="row")
    names = getattr(meas, "joints", None)
    for k, label in enumerate(runs):
        sel = meas.run == k
        t = meas.t[sel]
        for i in range(joints):
            ax = axs[i, k]
            ax.plot(t, meas.drho[i, sel] * 1e3, "k.", ms=1.5, label="measured")
            ax.plot(t, fit.fitted_mm[i, sel] * 1e3, "r-", lw=1.0, label="model")
            if k == 0:
                name = f"ρ{i + 1}" if names is None or names[i] == f"rho{i + 1}" else names[i]
                ax.set_ylabel(f"Δ{name} (µm)")
            if i == 0:
                ax.set_title(label or "data", fontsize=9)
            if i == joints - 1:
                ax.set_xlabel("t (s)")
    axs[0, 0].legend(fontsize=7, loc="best")
    kind = "per joint" if fit.per_joint else "shared"
    fig.suptitle(f"model {fit.model!r} ({kind}), R² = {fit.r2:.4f}, "
                 f"σ = {fit.sigma_mm * 1e3:.1f} µm", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
