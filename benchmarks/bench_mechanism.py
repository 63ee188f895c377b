"""The Mechanism layer's generic IKP/DKP against the Orthoglide closed forms.

Prints a table (it does not write docs/benchmarks.md): one point and ``--points`` points
(default 1000), for the closed forms of :mod:`orthoglide_cas.kinematics`, the generic route
of :mod:`orthoglide_cas.solvers` without certification (exact elimination per point), and
with Krawczyk certificates.  Run ``python3 benchmarks/bench_mechanism.py [--points N]``.
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from orthoglide_cas import kinematics as kin
from orthoglide_cas import solvers
from orthoglide_cas.mechanisms import ORTHOGLIDE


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
    print(f"| problem | route | 1 point | {args.points} points | per point |")
    print("|---|---|---:|---:|---:|")
    for problem, route, one, many in rows:
        t1 = _time(one, 7)
        tn = _time(many, 1)
        print(f"| {problem} | {route} | {t1 * 1e3:.3f} ms | {tn * 1e3:.1f} ms | "
              f"{tn / args.points * 1e6:.1f} µs |")


if __name__ == "__main__":
    main()
