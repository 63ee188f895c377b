"""A mechanism of your own (TOML)
==============================

A 2-dof biglide written as a file, ``examples/biglide.toml``: two prismatic joints along x and
y, each with a leg of length ``l = 310`` mm to the tool point. Loaded with
:func:`orthoglide_cas.mechanisms.load`, it gets the same exact derivations, certified
kinematics and error projection as the built-in robots: this script prints its Jacobians, the
certified IKP and DKP solutions at one pose, decides exactly that a circle stays clear of the
parallel singularities, and computes the Eq. 15 errors along it. The figure shows the circle
in the pose plane over ``|det A|`` with the singular curve ``det A = 0``, and the projected
errors along the circle.

Run it as::

    python3 examples/user_mechanism.py
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import sympy as sp

from orthoglide_cas import mechanisms
from orthoglide_cas.errors import trajectory_errors
from orthoglide_cas.kinematics import solvers
from orthoglide_cas.path.feasibility import decide_path
from orthoglide_cas.path.trajectory import Circle, joint_motion
from orthoglide_cas.plotting import new_figure

# the folder of this script (the gallery of the docs runs it with no __file__, in the folder
# it copied the script and biglide.toml to)
HERE = Path(__file__).resolve().parent if "__file__" in globals() else Path.cwd()
CENTER, RADIUS = (40.0, -30.0), 60.0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.partition("\n")[0])
    parser.add_argument("--out", default="example-output", help="output folder")
    args = parser.parse_args(argv)

    mech = mechanisms.load(HERE / "biglide.toml")
    print(f"{mech.name}: joints {mech.joints}, pose {mech.pose}, params {dict(mech.params)}")
    print("F     =", mech.F)
    print("det A =", sp.factor(mech.det_A), "  det B =", sp.factor(mech.det_B))

    pose = [CENTER[0], CENTER[1]]
    print(f"\nIKP at X = {pose} (every real branch, each Krawczyk-certified):")
    for s in solvers.ikp_solutions(mech, pose):
        print(f"  {s.label:>4}  rho = {np.round(s.value, 6).tolist()}  proved: {s.proved}")
    rho = solvers.ikp(mech, pose)
    print(f"DKP at rho = {np.round(rho, 6).tolist()}:")
    for s in solvers.dkp_solutions(mech, rho):
        print(f"  {s.label:>4}  X = {np.round(s.value, 6).tolist()}  proved: {s.proved}")

    circle = Circle(CENTER, RADIUS, "xy")
    verdict = decide_path(circle, None, mech)
    print(f"\ncircle centre {CENTER}, radius {RADIUS} mm: {verdict.status} ({verdict.method})")
    motion = joint_motion(circle, samples=401, robot=mech)
    res = trajectory_errors(motion)
    for axis, top, mean in zip(res.axes, res.max_mm, res.mean_mm, strict=True):
        print(f"  Eq. 15 error along {axis}: max {top:.4f} mm, mean {mean:.4f} mm")

    # the figure: |det A| over the pose plane on the home branch "++" (its zero set: the
    # parallel singularities), the circle, and the errors along it. On a grid, this file's IKP
    # in closed form (rho1 = x + sqrt(l^2 - y^2), rho2 = y + sqrt(l^2 - x^2)) is used: the
    # certified solver above is for individual poses
    det_a = sp.lambdify([*mech.joints, *mech.pose], mech.det_A, "numpy")
    l = float(mech.params["l"])
    xs = np.linspace(-305, 305, 183)
    ys = xs
    gx, gy = np.meshgrid(xs, ys)
    det = det_a(gx + np.sqrt(l**2 - gy**2), gy + np.sqrt(l**2 - gx**2), gx, gy)
    values = np.abs(det) / 1e4
    fig = new_figure(None, (10, 4.2))
    ax, ax2 = fig.subplots(1, 2, width_ratios=[1, 1.3])
    mesh = ax.pcolormesh(xs, ys, values, cmap="viridis", shading="auto")
    ax.contour(xs, ys, det, levels=[0], colors="w")
    ax.plot(motion.X[0], motion.X[1], "r-", lw=2, label="the circle")
    ax.plot(*CENTER, "r+")
    ax.set(xlabel="x (mm)", ylabel="y (mm)", aspect="equal",
           title=f"{mech.name}: |det A| (white: det A = 0)")
    fig.colorbar(mesh, ax=ax, label="|det A| (10⁴ mm²)")
    ax.legend(loc="lower left")
    t, dx = res.series["t"], res.series["dX"]
    for k, axis in enumerate(res.axes):
        ax2.plot(t, dx[k], label=f"Δ{axis}")
    ax2.set(xlabel="t (s)", ylabel="Eq. 15 error (mm, Table 2 convention)",
            title="projected error along the circle")
    ax2.legend()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    path = out / "user_mechanism.png"
    fig.savefig(path, dpi=90)
    print(f"\nwrote {path}")
    return 0


if __name__ == "__main__":
    main()
