"""The Mechanism layer: generic IKP/DKP and the pipeline, against the Orthoglide closed forms.

Two tables.  The solvers: one point and ``--points`` points (default 1000), for the closed
forms of :mod:`orthoglide_cas.kinematics`, the generic route of
:mod:`orthoglide_cas.kinematics.solvers`
without certification (exact elimination per point), and with Krawczyk certificates.  The
pipeline: a circle's joint motion (2001 samples) and its Eq. 15 statistics on the closed
forms, on the generic route of the same robot, and on the linear Delta; Eq. 15 on 2·10⁵
samples by the mechanism's numpy evaluators and by the generated, compiled C.
Run ``python3 benchmarks/bench_mechanism.py [--points N] [--write]`` (``--write`` replaces the
"Any mechanism" section of docs/benchmarks.md).
"""

from __future__ import annotations

import argparse
import datetime
import statistics
import time

import numpy as np
from _common import write_section

from orthoglide_cas import codegen
from orthoglide_cas import kinematics as kin
from orthoglide_cas.errors import PAPER_MODEL, project_rss, trajectory_errors
from orthoglide_cas.kinematics import solvers
from orthoglide_cas.mechanisms import LINEAR_DELTA, ORTHOGLIDE
from orthoglide_cas.path.trajectory import Circle, joint_motion, paper_trajectory


def _time(fn, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=1000)
    parser.add_argument("--write", action="store_true",
                        help="replace the 'Any mechanism' section of docs/benchmarks.md")
    args = parser.parse_args(argv)
    rng = np.random.default_rng(1)
    X = rng.uniform(-150, 150, (3, args.points))
    rho = kin.ikp(X)
    x1, r1 = X[:, 0], rho[:, 0]
    solvers.ikp_solutions(ORTHOGLIDE, x1, route="generic")  # warm the lambdified evaluators
    solvers.dkp_solutions(ORTHOGLIDE, r1, route="generic")
    rows = [
        ("IKP, 8 modes", "closed form (kinematics.ikp_all)", lambda: kin.ikp_all(x1),
         lambda: kin.ikp_all(X)),
        ("IKP, 8 modes", "generic, exact, uncertified",
         lambda: solvers.ikp_solutions(ORTHOGLIDE, x1, route="generic", certify=False),
         lambda: solvers.ikp_all(ORTHOGLIDE, X, route="generic")),
        ("IKP, 8 modes", "generic + Krawczyk",
         lambda: solvers.ikp_solutions(ORTHOGLIDE, x1, route="generic"),
         lambda: [solvers.ikp_solutions(ORTHOGLIDE, X[:, k], route="generic")
                  for k in range(X.shape[1])]),
        ("DKP, 2 modes", "closed form (kinematics.dkp_all)", lambda: kin.dkp_all(r1),
         lambda: kin.dkp_all(rho)),
        ("DKP, 2 modes", "generic, exact, uncertified",
         lambda: solvers.dkp_solutions(ORTHOGLIDE, r1, route="generic", certify=False),
         lambda: solvers.dkp_all(ORTHOGLIDE, rho, route="generic")),
        ("DKP, 2 modes", "generic + Krawczyk",
         lambda: solvers.dkp_solutions(ORTHOGLIDE, r1, route="generic"),
         lambda: [solvers.dkp_solutions(ORTHOGLIDE, rho[:, k], route="generic")
                  for k in range(rho.shape[1])]),
    ]
    lines = [f"| problem | route | 1 point | {args.points} points | per point |",
             "|---|---|---:|---:|---:|"]
    for problem, route, one, many in rows:
        t1 = _time(one, 7)
        tn = _time(many, 1)
        lines.append(f"| {problem} | {route} | {t1 * 1e3:.3f} ms | {tn * 1e3:.1f} ms | "
                     f"{tn / args.points * 1e6:.1f} µs |")
    solver_table = "\n".join(lines)
    print(solver_table)
    pipeline_table = pipeline()
    print(pipeline_table)
    if args.write:
        today = datetime.date.today().isoformat()
        write_section("## Any mechanism", f"""
Measured by `python3 benchmarks/bench_mechanism.py --write` ({today}, medians; ratios against
the first row of each group, measured in the same run).

{solver_table}

{pipeline_table}

The generic joint motion solves the IKP exactly once (the first sample) and follows the branch
by Newton continuation; the exact decision for all t is included in each motion row.
""")


def pipeline() -> str:
    """Joint motion + Eq. 15 on the closed forms, the generic route and the Delta; Eq. 15 in C."""
    t3 = paper_trajectory("T3")
    delta = Circle((0, 0, 0), radius=40)
    cases = [
        ("T3 motion + Eq. 15, Orthoglide closed forms",
         lambda: trajectory_errors(joint_motion(t3))),
        ("T3 motion + Eq. 15, Orthoglide generic route",
         lambda: trajectory_errors(joint_motion(t3, robot=ORTHOGLIDE, route="generic"))),
        ("circle r = 40 at 0, linear Delta (generic)",
         lambda: trajectory_errors(joint_motion(delta, robot=LINEAR_DELTA))),
    ]
    lines = ["| pipeline task | median | time / closed forms |", "|---|---:|---:|"]
    base = None
    for name, fn in cases:
        fn()
        t = _time(fn, 5)
        base = base or t
        lines.append(f"| {name} | {t * 1e3:.1f} ms | {t / base:.1f}x |")
    n = 200_000
    rng = np.random.default_rng(2)
    X = rng.uniform(-30, 30, (3, n))
    Xd, Xdd = rng.uniform(-100, 100, (3, n)), rng.uniform(-1000, 1000, (3, n))
    rho = _delta_ikp(X)

    def numpy_path():
        rd = LINEAR_DELTA.joint_velocities(X, rho, Xd)
        rdd = LINEAR_DELTA.joint_accelerations(X, rho, Xd, rd, Xdd)
        return project_rss(LINEAR_DELTA.dx_drho(X, rho), PAPER_MODEL(rd, rdd))

    lib = codegen.compile_c(["projection"], robot=LINEAR_DELTA)
    args = [*PAPER_MODEL.k, *X, *rho, *Xd, *Xdd]

    def c_path():
        return lib.projection(*args)

    ref, got = numpy_path(), np.stack(c_path()[:3])
    assert np.allclose(got, ref, rtol=1e-9, atol=1e-15), "generated C disagrees"
    t_np, t_c = _time(numpy_path, 5), _time(c_path, 5)
    lines.append(f"| Eq. 15 on the Delta, {n} samples: mechanism numpy evaluators | "
                 f"{t_np / n * 1e9:.0f} ns/sample | 1.0x (baseline) |")
    lines.append(f"| Eq. 15 on the Delta, {n} samples: generated C (`export --robot`) | "
                 f"{t_c / n * 1e9:.0f} ns/sample | {t_np / t_c:.0f}x faster |")
    return "\n".join(lines)


def _delta_ikp(X: np.ndarray) -> np.ndarray:
    """The Delta's home-mode joints by Newton from the home, vectorised (a benchmark input)."""
    rho = np.full((3, X.shape[1]), 200.0)
    for _ in range(30):
        F = LINEAR_DELTA.constraint_values(X, rho)
        dF = np.einsum("iin->in", LINEAR_DELTA.jacobian_b(X, rho))  # B is diagonal
        rho = rho - F / dF
    assert np.max(np.abs(LINEAR_DELTA.constraint_values(X, rho))) < 1e-6
    return rho


if __name__ == "__main__":
    main()
