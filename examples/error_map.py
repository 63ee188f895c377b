"""An accuracy map
===============

A map of the maximum projected error over circle centres in a plane.

Every centre (cx, cy) of a grid in the plane z = Z gets the paper's circle (radius 40 mm, 1 s,
quintic time law) and the worst axis of its Eq. 15 maximum (the paper's convention, mm).
Centres whose circle leaves the workspace or meets a singularity are left blank.  All circles
are evaluated together by :func:`orthoglide_cas.maps.accuracy_map.compute_map` (the engine of
``orthoglide-cas map``, which also writes NPZ/CSV and can run on Dask); each centre's numbers
equal those of ``joint_motion`` + ``trajectory_errors`` for its circle.

Run it as::

    python3 examples/error_map.py [--z 80] [--n 25] [--half-width 200] [--out DIR]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
from matplotlib.colors import LogNorm
from matplotlib.figure import Figure
from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter

import orthoglide_cas as og
from orthoglide_cas.maps.accuracy_map import Grid, compute_map
from orthoglide_cas.path.trajectory import PAPER_CENTERS


def error_map(z: float, n: int, half_width: float, samples: int = 201):
    """(grid, worst-axis max error (n, n) indexed [y, x], NaN where the circle is not feasible)."""
    grid = np.linspace(-half_width, half_width, n)
    # a progress bar on a terminal, nothing in CI or in a pipe
    amap = compute_map(Grid({"x": grid, "y": grid}, {"z": z}), radius=40, samples=samples)
    return grid, amap.worst_max_mm.reshape(n, n).T


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.partition("\n")[0])
    parser.add_argument("--z", type=float, default=80.0, help="height of the plane (mm)")
    parser.add_argument("--n", type=int, default=25, help="grid points per side")
    parser.add_argument("--half-width", type=float, default=200.0, help="mm")
    parser.add_argument("--out", default="example-output")
    args = parser.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)

    grid, worst = error_map(args.z, args.n, args.half_width)
    ok = np.isfinite(worst)
    i, j = np.unravel_index(np.nanargmin(worst), worst.shape)
    print(f"plane z = {args.z:g} mm, {args.n}x{args.n} centres, {ok.sum()} feasible circles")
    print(f"worst-axis max error: {np.nanmin(worst):.3f} to {np.nanmax(worst):.3f} mm")
    print(f"best centre: ({grid[j]:.1f}, {grid[i]:.1f}, {args.z:g}) mm")

    fig = Figure(figsize=(6.4, 5.4), layout="constrained")
    ax = fig.add_subplot()
    # log scale: near the singular surface the error grows without bound
    top = max(min(np.nanmax(worst), 20.0), 1.01 * np.nanmin(worst))
    mesh = ax.pcolormesh(grid, grid, worst, shading="nearest", cmap="viridis",
                         norm=LogNorm(vmin=np.nanmin(worst), vmax=top))
    bar = fig.colorbar(mesh, ax=ax, extend="max",
                       label="max over t and axes of |ΔX| (mm, log scale)")
    # ticks at 1, 2, 5 × 10^k written as plain numbers (not "2×10⁰"), unlabelled minor ticks
    bar.ax.yaxis.set_major_locator(LogLocator(subs=(1.0, 2.0, 5.0)))
    bar.ax.yaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
    bar.ax.yaxis.set_minor_formatter(NullFormatter())
    ax.plot(grid[j], grid[i], "w*", markersize=12, mec="k", label="best centre")
    for name, c in PAPER_CENTERS.items():
        if c[2] == args.z:
            ax.plot(c[0], c[1], "ro", label=f"{name} (paper)")
            res = og.trajectory_errors(og.joint_motion(og.paper_trajectory(name), samples=201))
            print(f"{name} at its centre: worst axis {max(res.max_mm):.3f} mm")
    ax.set_xlabel("circle centre x (mm)")
    ax.set_ylabel("circle centre y (mm)")
    ax.set_aspect("equal")
    ax.set_title(f"Worst-axis max error of the r = 40 mm circle, z = {args.z:g} mm\n"
                 "(Eq. 15, paper's convention; blank: infeasible)", fontsize=10)
    ax.legend(loc="lower left", fontsize=8)
    fig.savefig(out / "error_map.png", dpi=100)
    print(f"map: {out}/error_map.png")
    return 0


if __name__ == "__main__":
    main()
