"""Certification benchmark: time to certify T1…T5 (all claims) and point certificates per second.

Prints a table and, with ``--write``, replaces the "Certification" section of
docs/benchmarks.md.  Baselines measured in the same run: the uncertified numeric Table 2
computation (``trajectory_errors(joint_motion(traj, 2001))``) and the numeric IKP/DKP on the
same sample arrays.  Also prints the certified bounds at width 1e-6 beside the paper's
Table 2 and the 2001-sample maxima (the table of docs/certification.md).

    python3 benchmarks/bench_certify.py [--write] [--repeat N]
"""

from __future__ import annotations

import argparse
import time

import _common
import numpy as np
from _common import timed

from orthoglide_cas import certify as C
from orthoglide_cas import kinematics as kin
from orthoglide_cas.base.paper import TABLE2
from orthoglide_cas.errors import trajectory_errors
from orthoglide_cas.path.trajectory import joint_motion, paper_trajectories


def bounds_rows(name, cert, sampled) -> list[str]:
    """Rows of the certified-bounds table for one circle (7 decimals, as in the docs)."""
    mx, mean = cert.claim("max_abs_error").data, cert.claim("mean_abs_error").data
    rows = []
    for i, axis in enumerate("xyz"):
        pmax, pmean = TABLE2[name][axis]
        below = " (below)" if sampled[i] < mx["lower_mm"][i] else ""
        rows.append(f"| {name} | {axis} | [{mx['lower_mm'][i]:.7f}, {mx['upper_mm'][i]:.7f}] | "
                    f"{pmax} | [{mean['lower_mm'][i]:.7f}, {mean['upper_mm'][i]:.7f}] | "
                    f"{pmean} | {sampled[i]:.7f}{below} |")
    return rows


def split_times(traj, width):
    """(path, extrema, projection) seconds and subintervals for one fresh certification."""
    start = time.perf_counter()
    tree = C._Tree(C._Path(traj))
    path = C.certify_path(traj, _tree=tree)
    t1 = time.perf_counter()
    extrema = C.certify_extrema(traj, width, path_claims=path, _tree=tree)
    t2 = time.perf_counter()
    proj = C.projection_certificates(traj, 101)
    t3 = time.perf_counter()
    ok = all(c.proved for c in path + extrema + proj)
    return t1 - start, t2 - t1, t3 - t2, tree.count, ok


def main(repeat: int = 3) -> str:
    trajs = paper_trajectories()
    C.certify_trajectory(trajs["T3"], width=1e-3, samples=5)  # warm-up: one-time sympy setup
    lines = [
        "| trajectory | all claims, width 1e-6 (s) | path (s) | extrema + means (s) | "
        "projections, 101 samples (s) | subintervals | all proved | numeric Table 2 row (s) "
        "| ratio | all claims, width 1e-4 (s) |",
        "|---|---:|---:|---:|---:|---:|:---:|---:|---:|---:|",
    ]
    totals, bounds = [], []
    for name, traj in trajs.items():
        full, cert = timed(lambda t=traj: C.certify_trajectory(t, width=1e-6), repeat)
        coarse, _ = timed(lambda t=traj: C.certify_trajectory(t, width=1e-4), repeat)
        numeric, res = timed(lambda t=traj: trajectory_errors(joint_motion(t, 2001)),
                                   repeat)
        p, e, q, count, ok = split_times(traj, 1e-6)
        totals.append(full)
        bounds += bounds_rows(name, cert, res.max_mm)
        lines.append(f"| {name} | {full:.2f} | {p:.3f} | {e:.2f} | {q:.2f} | {count} | "
                     f"{'yes' if ok else 'NO'} | {numeric:.4f} | {full / numeric:.0f}x | "
                     f"{coarse:.2f} |")
    lines.append(f"| **total** | **{sum(totals):.2f}** | | | | | | | | |")
    # point certificates per second
    rng = np.random.default_rng(0)
    X = rng.uniform(-150, 150, (3, 2000))
    rho = kin.ikp(X)
    Xf = kin.dkp(rho)
    rows = []
    for label, cert, num in (
        ("IKP (Krawczyk, 1-D per joint)", lambda: C.certify_ikp(X, rho),
         lambda: kin.ikp(X)),
        ("DKP (Krawczyk, 3-D)", lambda: C.certify_dkp(rho, Xf), lambda: kin.dkp(rho)),
    ):
        tc, result = timed(cert, repeat)
        tn, _ = timed(num, repeat)
        proved = int(np.sum(result.proved))
        rows.append(f"| {label} | {X.shape[1] / tc:,.0f} | {proved}/{X.shape[1]} | "
                    f"{X.shape[1] / tn:,.0f} | {tc / tn:,.0f}x |")
    lines += ["", "| point certificates | per second | proved | numeric per second | ratio |",
              "|---|---:|---:|---:|---:|", *rows]
    lines += ["", "Certified bounds, width 1e-6 (mm, 10³ × Eq. 15), beside the paper's Table 2 "
              "and the 2001-sample maxima of the numeric code ('below': under the certified "
              "lower bound, the samples miss the peak):", "",
              "| circle | axis | certified max | paper max | certified mean | paper mean "
              "| 2001-sample max |", "|---|---|---|---:|---|---:|---:|", *bounds]
    return "\n".join(lines)


def mechanism_table(repeat: int = 3) -> str:
    """Any mechanism: the generic decision and certified extrema against the numeric run."""
    from orthoglide_cas.mechanism.angles import to_pose
    from orthoglide_cas.mechanisms import LINEAR_DELTA, RPR3, load
    from orthoglide_cas.path.feasibility import decide_path
    from orthoglide_cas.path.trajectory import Circle

    cases = [("linear Delta, circle r = 40 at 0", LINEAR_DELTA, Circle((0, 0, 0), 40)),
             ("biglide, circle r = 50 at 0", load(_common.ROOT / "examples" / "biglide.toml"),
              Circle((0, 0), 50)),
             ("3-RPR, circle r = 1 in (x, y) at (14.92, -1.34), phi = 0.5", RPR3,
              Circle(tuple(to_pose(RPR3, [14.92, -1.34, 0.5])), 1.0, (0, 1)))]
    lines = ["| mechanism, path | exact decision (s) | all claims, width 1e-3 (s) | "
             "all claims, width 1e-6 (s) | all proved | numeric errors, 2001 samples (s) | "
             "ratio at 1e-3 |", "|---|---:|---:|---:|:---:|---:|---:|"]
    for name, mech, traj in cases:
        C.certify_trajectory(traj, width=1e-3, samples=5, robot=mech)  # one-time set-up
        dec, _ = timed(lambda t=traj, m=mech: decide_path(t, robot=m), repeat)
        coarse, cert = timed(lambda t=traj, m=mech: C.certify_trajectory(t, width=1e-3, robot=m),
                             repeat)
        fine, cert6 = timed(lambda t=traj, m=mech: C.certify_trajectory(t, width=1e-6, robot=m),
                            repeat)
        numeric, _ = timed(lambda t=traj, m=mech: trajectory_errors(joint_motion(t, robot=m)),
                           repeat)
        ok = all(c.status == "proved" for c in (*cert.claims, *cert6.claims))
        lines.append(f"| {name} | {dec:.3f} | {coarse:.2f} | {fine:.2f} | "
                     f"{'yes' if ok else 'NO'} | {numeric:.3f} | {coarse / numeric:.0f}x |")
    return "\n".join(lines)


def write_section(table: str, heading: str = "## Certification"):
    body = (f"Measured by `python3 benchmarks/bench_certify.py --write` (median of "
            f"3 runs, {time.strftime('%Y-%m-%d')}, 2 shared cores; one warm-up certification "
            "first, so the one-time sympy set-up of the DKP and Υ is not counted). 'ratio' is "
            "against the uncertified numeric computation measured in the same run.\n\n"
            f"{table}\n")
    _common.write_section(heading, body)


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--write", action="store_true", help="update docs/benchmarks.md")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--mechanisms", action="store_true",
                        help="only the 'Certification, any mechanism' section")
    args = parser.parse_args()
    table = mechanism_table(args.repeat)
    print(table)
    if args.write:
        write_section(table, "## Certification, any mechanism")
    if not args.mechanisms:
        table = main(args.repeat)
        print(table)
        if args.write:
            write_section(table)
