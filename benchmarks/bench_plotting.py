"""Time the figures stage of ``reproduce``: each figure built and saved, against baselines.

Baselines measured in the same run (in interleaved rounds; the ratio is the median of the
per-round ratios):

* Figs. 6 and 8 (15 panels each) with matplotlib's constrained layout — the package places
  those grids with ``subplots_adjust`` instead;
* Fig. 3's singular surface from the eliminated ξ(X) (a degree-16 square-free polynomial,
  evaluated by ``lambdify``) against the numeric det A(X, IKP(X)) of the default mode.

    python3 benchmarks/bench_plotting.py [--repeat 3] [--write]

``--write`` replaces the text under "## Figures and report" in docs/benchmarks.md.
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import tempfile
import time
from pathlib import Path

os.environ.setdefault("MPLBACKEND", "Agg")

import _common  # noqa: E402
import matplotlib  # noqa: E402
from _common import median_time  # noqa: E402

from orthoglide_cas import plotting as P  # noqa: E402
from orthoglide_cas.report import (  # noqa: E402
    _stage_table2,
    reproduce,
    stage_figures,
    stage_report_md,
)

HEADING = "## Figures and report"
DOCS = Path(__file__).resolve().parent.parent / "docs" / "benchmarks.md"


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--write", action="store_true", help="update docs/benchmarks.md")
    args = parser.parse_args(argv)
    n = args.repeat
    motions = P.paper_motions(2001)
    xi = P.xi_polynomial()
    rows = []
    with tempfile.TemporaryDirectory() as d:
        out = Path(d)

        def save(fig, name):
            fig.savefig(out / name, dpi=130)

        def grid(plot, layout):
            def run():
                fig = plot(motions)
                if layout:
                    fig.set_layout_engine("constrained")
                save(fig, "g.png")
            return run

        for label, plot in (("Fig. 6 (5 x 3 panels)", P.plot_joint_motion),
                            ("Fig. 8 (5 x 3 panels)", P.plot_joint_errors)):
            # interleaved rounds: the machine is shared, so each ratio compares neighbours
            base_t, ours_t = [], []
            for _ in range(n):
                base_t.append(median_time(grid(plot, True), 1))
                ours_t.append(median_time(grid(plot, False), 1))
            ratio = statistics.median(b / o for b, o in zip(base_t, ours_t, strict=True))
            rows.append((f"{label}, constrained layout (baseline)", statistics.median(base_t),
                         1.0))
            rows.append((f"{label}, subplots_adjust (package)", statistics.median(ours_t),
                         ratio))
        base = median_time(lambda: P.singular_slices(None), n)
        rows.append(("Fig. 3 slices: numeric det A(X, IKP(X)), 3 x 13 slices, 161²", base, 1.0))
        if xi is not None:
            t = median_time(lambda: P.singular_slices(xi, levels=8, resolution=120), n)
            rows.append(("Fig. 3 slices: ξ(X) square-free (lambdify), 3 x 8 slices, 120²", t,
                         base / t))
        for label, plot in (("Fig. 3 with ξ overlay", lambda: P.plot_workspace(polynomial=xi)),
                            ("Fig. 4", lambda: P.plot_cartesian_velocities(motions)),
                            ("Fig. 9", lambda: P.plot_cartesian_errors(motions))):
            rows.append((f"{label}: build + save PNG", median_time(
                lambda plot=plot: save(plot(), "f.png"), n), None))
        stages = [_stage_table2, stage_figures, stage_report_md]
        total = median_time(lambda: reproduce(out / "r", stages=stages, echo=lambda *a: None), n)
        rows.append(("reproduce: Table 2 + all figures (PNG, 130 dpi) + report.md", total, None))

    lines = [f"Measured by `python3 benchmarks/bench_plotting.py --write` (median of {n} runs, "
             f"{time.strftime('%Y-%m-%d')}, {os.cpu_count()} cores shared with other work, Python "
             f"{platform.python_version()}, matplotlib {matplotlib.__version__}).", "",
             "| task | median time | speed-up vs baseline |", "|---|---:|---:|"]
    for label, seconds, ratio in rows:
        lines.append(f"| {label} | {seconds:.3f} s | {'' if ratio is None else f'{ratio:.2f}x'} |")
    table = "\n".join(lines)
    print(table)
    if args.write:
        _common.write_section(HEADING, table, DOCS)
        print(f"updated {DOCS}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
