"""Core benchmark: ``reproduce`` end to end and the Eq. 15 projection per sample.

Prints a table and, with ``--write``, replaces the "Core" section of docs/benchmarks.md.
Baselines measured in the same run: a batched ``numpy.linalg.solve`` for dX/dρ and
``sympy.lambdify(cse=True)`` of the symbolic Eq. 15.

    python3 benchmarks/bench_core.py [--write]
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time

import _common
import numpy as np
import sympy as sp
from _common import median_time

from orthoglide_cas import kinematics as kin
from orthoglide_cas.errors import PAPER_MODEL, project_rss
from orthoglide_cas.mechanisms.orthoglide import RHO_SYMBOLS, X_SYMBOLS
from orthoglide_cas.mechanisms.orthoglide import symbolic as ex
from orthoglide_cas.path.trajectory import Circle, joint_motion
from orthoglide_cas.report import reproduce


def main() -> str:
    rows = []
    with tempfile.TemporaryDirectory() as d:
        t_inproc = median_time(lambda: reproduce(d, echo=lambda *a: None), repeat=3)
        t_proc = median_time(lambda: subprocess.run(
            [sys.executable, "-m", "orthoglide_cas", "reproduce", "--out", d],
            check=True, capture_output=True), repeat=3)
        t_import = median_time(lambda: subprocess.run(
            [sys.executable, "-c", "import orthoglide_cas"], check=True), repeat=3)
    rows.append(("`reproduce` (all stages, in process)", t_inproc, None))
    with tempfile.TemporaryDirectory() as d:
        stages = reproduce(d, echo=lambda *a: None)["timings_s"]
    rows += [(f"&nbsp;&nbsp;stage `{name}` (one run)", t, None) for name, t in stages.items()]
    rows.append(("`orthoglide-cas reproduce` (new process)", t_proc, None))
    rows.append(("`import orthoglide_cas` (new process)", t_import, None))

    # Eq. 15 per sample, n samples along a circle with its rates.
    n = 200_000
    m = joint_motion(Circle((20, -10, 30), radius=60, duration=1.0), samples=n)
    X, rho, rhod, rhodd = m.X, m.rho, m.rhod, m.rhodd

    def ours():
        return project_rss(kin.dx_drho(X, rho), PAPER_MODEL(rhod, rhodd))

    def solve_baseline():
        A = np.moveaxis(kin.jacobian_a(X, rho), -1, 0)
        B = np.moveaxis(kin.jacobian_b(X, rho), -1, 0)
        J = -np.linalg.solve(A, B)
        e = PAPER_MODEL(rhod, rhodd)
        return np.sqrt(np.einsum("nij,jn->in", J**2, e**2))

    f = sp.lambdify([*X_SYMBOLS, *RHO_SYMBOLS, *ex.RHOD_SYMBOLS, *ex.RHODD_SYMBOLS],
                    list(ex.projection_expressions(310, PAPER_MODEL.k)), "numpy", cse=True)

    def lambdified():
        return np.array(f(*X, *rho, *rhod, *rhodd))

    ref = ours()
    np.testing.assert_allclose(solve_baseline(), ref, rtol=1e-9)
    np.testing.assert_allclose(lambdified(), ref, rtol=1e-9)
    timed = [(label, median_time(fn)) for label, fn in (
        ("batched `numpy.linalg.solve` (baseline)", solve_baseline),
        ("`sympy.lambdify(cse=True)`", lambdified),
        ("library numpy path (closed-form dX/dρ)", ours))]
    t_base = timed[0][1]
    rows += [(f"Eq. 15, {n} samples: {label}", t, t_base / t) for label, t in timed]

    lines = ["| task | median time | speed-up vs baseline |", "|---|---:|---:|"]
    for label, t, ratio in rows:
        per = f"{t * 1e9 / n:.0f} ns/sample" if label.startswith("Eq. 15") else f"{t:.3f} s"
        lines.append(f"| {label} | {per} | {'' if ratio is None else f'{ratio:.1f}x'} |")
    return "\n".join(lines)


def write_section(table: str, heading: str = "## Core: `reproduce` and the error projection"):
    body = (f"Measured by `python3 benchmarks/bench_core.py --write` (median of "
            f"3–5 runs, {time.strftime('%Y-%m-%d')}).\n\n{table}\n")
    _common.write_section(heading, body)


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--write", action="store_true", help="update docs/benchmarks.md")
    args = parser.parse_args()
    table = main()
    print(table)
    if args.write:
        write_section(table)
