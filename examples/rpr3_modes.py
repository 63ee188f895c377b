"""The planar 3-RPR: six assembly modes and the regions that have them
=====================================================================

The literature's 3-RPR (the built-in ``3rpr``, :data:`orthoglide_cas.mechanisms.RPR3`) at the
joints ρ = (14.98, 15.38, 12) mm has six real solutions of its direct kinematics, each
certified by a Krawczyk box. Crossing the joint-space singular curves changes how many there
are: this script prints the six poses, counts the real assembly modes exactly on a grid of the
section ρ1 = 14.98 (:func:`orthoglide_cas.analysis.assembly_modes.count_real_modes`) and draws the
section's exact curve points (:func:`orthoglide_cas.analysis.assembly_modes.singular_section`) over
the
regions coloured by that count, and the six platform poses.

Run it as::

    python3 examples/rpr3_modes.py
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from orthoglide_cas.analysis.assembly_modes import count_real_modes, grid, singular_section
from orthoglide_cas.kinematics import solvers
from orthoglide_cas.mechanisms import RPR3
from orthoglide_cas.mechanisms.rpr3 import phi
from orthoglide_cas.plotting import new_figure

RHO = ("14.98", "15.38", "12")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.partition("\n")[0])
    parser.add_argument("--step", default="2", help="grid step of the section, mm (default 2)")
    parser.add_argument("--out", default="example-output", help="output folder")
    args = parser.parse_args(argv)

    sols = solvers.dkp_solutions(RPR3, [float(r) for r in RHO])
    print(f"rho = {RHO}: {len(sols)} real assembly modes, all proved: "
          f"{all(s.proved for s in sols)}")
    poses = []
    for i, s in enumerate(sols, 1):
        x, y = float(s.value[0]), float(s.value[1])
        angle = float(phi(s.value))
        poses.append((x, y, angle))
        print(f"  mode {i} (sign of det A: {s.label}): x = {x:9.4f} mm, y = {y:9.4f} mm, "
              f"phi = {angle:8.4f} rad")

    values = grid(1, 33, args.step)
    mc = count_real_modes(RPR3, "rho1", RHO[0], values, values)
    print(f"\nreal assembly modes on the section rho1 = {RHO[0]} ({mc.counts.size} grid points):",
          dict(sorted(mc.table().items())))
    sec = singular_section(RPR3, "rho1", RHO[0])
    lines = np.arange(1, 33.01, 0.5)
    curve = np.vstack([sec.point_array("rho2", lines), sec.point_array("rho3", lines)])
    print(f"the section's singular curve: degree {sec.polynomial.degree}, "
          f"{len(curve)} exact points drawn")

    fig = new_figure(None, (10.5, 4.6))
    ax, ax2 = fig.subplots(1, 2)
    a = np.array([float(v) for v in mc.grid_a])
    b = np.array([float(v) for v in mc.grid_b])
    mesh = ax.pcolormesh(a, b, mc.counts.T, cmap="viridis", shading="nearest", vmin=0, vmax=6)
    ax.plot(curve[:, 0], curve[:, 1], "k.", ms=1.5)
    ax.plot(float(RHO[1]), float(RHO[2]), "r*", ms=12, mec="w", label="ρ of the literature")
    ax.set(xlabel="ρ2 (mm)", ylabel="ρ3 (mm)", aspect="equal", xlim=(a[0], a[-1]),
           ylim=(b[0], b[-1]), title=f"section ρ1 = {RHO[0]} mm: real assembly modes")
    fig.colorbar(mesh, ax=ax, ticks=[0, 2, 4, 6], label="number of real assembly modes")
    ax.legend(loc="upper right", fontsize=8)
    for i, ((x, y, angle), s) in enumerate(zip(poses, sols, strict=True), 1):
        ax2.plot(x, y, "o")
        ax2.annotate(f"{i} ({s.label})", (x, y), textcoords="offset points", xytext=(6, 4))
        ax2.arrow(x, y, 3 * np.cos(angle), 3 * np.sin(angle), head_width=0.6,
                  length_includes_head=True, color="0.4")
    ax2.set(xlabel="x (mm)", ylabel="y (mm)", aspect="equal",
            title="the six poses at ρ (arrow: the angle φ; sign of det A)")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    path = out / "rpr3_modes.png"
    fig.savefig(path, dpi=90)
    print(f"\nwrote {path}")
    return 0


if __name__ == "__main__":
    main()
