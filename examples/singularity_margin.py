"""Singularity margins
===================

How close the paper's circles come to the parallel singular surface.

Along each trajectory: the smallest ``|det A| / (8 l³)`` (the volume spanned by the three unit leg
vectors: 1 at the home pose, 0 on a parallel singularity), where it happens, and the largest
amplification of joint errors ``max_ij |∂X_i/∂ρ_j|``.  Then a circle is pushed along the
diagonal towards the singular point (l/√6)(1, 1, 1) until the toolkit refuses it.

Run it as::

    python3 examples/singularity_margin.py
"""

from __future__ import annotations

import numpy as np

import orthoglide_cas as og
from orthoglide_cas.kinematics import det_a, dx_drho

L = float(og.ORTHOGLIDE.params["l"])  # the leg length, mm


def margin(motion):
    volume = det_a(motion.X, motion.rho) / (8 * L**3)
    k = int(np.argmin(np.abs(volume)))
    gain = np.abs(dx_drho(motion.X, motion.rho)).max(axis=(0, 1))
    return float(np.abs(volume[k])), float(motion.t[k]), motion.X[:, k], float(gain.max())


def main(argv=None) -> int:
    print(f"{'trajectory':>10} {'min |det A|/8l³':>16} {'at t (s)':>9} {'max |dX/drho|':>14}")
    for name, traj in og.paper_trajectories().items():
        v, t, _, gain = margin(og.joint_motion(traj, samples=2001))
        print(f"{name:>10} {v:16.4f} {t:9.3f} {gain:14.3f}")

    a_star = L / np.sqrt(6)
    print(f"\nsingular point on the diagonal: a = l/sqrt(6) = {a_star:.3f} mm")
    for a in (80.0, 100.0, 110.0, 115.0, 120.0, 125.0, 130.0):
        circle = og.Circle((a, a, a), radius=12)
        try:
            v, t, _, gain = margin(og.joint_motion(circle, samples=2001))
        except og.SingularityError as exc:
            print(f"centre {a:5.1f}: refused: {exc}")
            break
        print(f"centre {a:5.1f}: min volume {v:.4f}, max |dX/drho| {gain:8.2f}")
    return 0


if __name__ == "__main__":
    main()
