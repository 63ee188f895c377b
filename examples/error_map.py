"""A map of the maximum projected error over circle centres in a plane.

Every centre (cx, cy) of a grid in the plane z = Z gets the paper's circle (radius 40 mm, 1 s,
quintic time law) and the worst axis of its Eq. 15 maximum (the paper's convention, mm).
Centres whose circle leaves the workspace or meets a parallel singularity are left blank.
Written with the core API only: joint_motion + trajectory_errors in a loop.

    python3 examples/error_map.py [--z 80] [--n 25] [--half-width 200] [--out DIR]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
from matplotlib.colors import LogNorm
from matplotlib.figure import Figure
from tqdm import tqdm

import orthoglide_cas as og
from orthoglide_cas.trajectory import PAPER_CENTERS


def error_map(z: float, n: int, half_width: float, samples: int = 201):
    """(grid, worst-axis max error (n, n), NaN where the circle is not feasible)."""
    grid = np.linspace(-half_width, half_width, n)
    worst = np.full((n, n), np.nan)
    # a progress bar on a terminal, nothing in CI or in a pipe
    for i, cy in enumerate(tqdm(grid, desc="rows of centres", leave=False, disable=None)):
        for j, cx in enumerate(grid):
            circle = og.Circle((cx, cy, z), radius=40)
            try:
                motion = og.joint_motion(circle, samples=samples)
            except (og.WorkspaceError, og.SingularityError):
                continue
            worst[i, j] = max(og.trajectory_errors(motion).max_mm)
    return grid, worst


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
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
    fig.colorbar(mesh, ax=ax, extend="max", label="max over t and axes of |ΔX| (mm, log scale)")
    ax.plot(grid[j], grid[i], "w*", markersize=12, label="best centre")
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
    raise SystemExit(main())
