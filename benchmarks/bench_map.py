"""Accuracy maps: centres per second, serial numpy vs generated C vs Dask on 2 workers.

One run measures every row on the same grid (plane z = 0, -120..120 mm, step 5 mm: 2401
centres, 401 samples per circle, the paper's radius-40 mm, 1 s circle) and prints the median
of ``--repeats`` timings per row with its ratio to the serial numpy baseline; ``--write``
replaces the text under "## Accuracy maps" in docs/benchmarks.md.

    python3 benchmarks/bench_map.py [--repeats 3] [--step 5] [--robot linear_delta] [--write]

``--robot NAME|FILE.toml`` (default ``linear_delta``; ``none`` to skip) adds rows for that
mechanism on the generic route (vectorised IKP continuation, the mechanism's feasibility chain
and exact decision, its exact rates) over the same grid in its pose variables.

Every row's arrays are compared with the baseline's (exactly for Dask, to 1e-10 relative for
the C engine) before its time is reported.  Dask start-up (the cluster and the first task
in each worker, which imports the package) is timed apart from the map.
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import _common  # noqa: E402

from orthoglide_cas.maps.accuracy_map import compute_map, plane_grid  # noqa: E402

HEADING = "## Accuracy maps"


SPREAD: dict[float, tuple[float, float]] = {}


def _time(fn, repeats: int) -> tuple[float, object]:
    times, result = [], None
    for _ in range(repeats):
        start = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - start)
    median = statistics.median(times)
    SPREAD[median] = (min(times), max(times))
    return median, result


def _check(base, other, exact: bool) -> None:
    for name in ("max_mm", "mean_mm", "peak_velocity", "peak_acceleration"):
        a, b = getattr(base.result, name), getattr(other.result, name)
        # rounding-level values (a joint at rest: exactly 0 in exact arithmetic) need an
        # absolute tolerance relative to the array's scale
        scale = float(np.nanmax(np.abs(a))) if np.isfinite(a).any() else 0.0
        ok = (np.array_equal(a, b, equal_nan=True) if exact
              else np.allclose(a, b, rtol=1e-10, atol=1e-12 * scale, equal_nan=True))
        if not ok:
            raise SystemExit(f"benchmark aborted: {name} differs from the serial numpy map")
    if not np.array_equal(base.status, other.status):
        raise SystemExit("benchmark aborted: statuses differ from the serial numpy map")


def _robot_rows(args, kw, mock, generic_module) -> list:
    """Rows for ``--robot``: the same grid in its pose variables, with and without the exact
    decision (the statuses may differ where the samples miss a crossing)."""
    from orthoglide_cas.maps.accuracy_map import box_grid
    from orthoglide_cas.mechanisms import load

    mech = load(args.robot)
    pose = [s.name for s in mech.pose]
    if "z" in pose:
        grid = plane_grid("z=0", (-120, 120), args.step, pose=mech)
    else:
        grid = box_grid([-120, 120] * 2 + [0, 0] * (len(pose) - 2), args.step, pose=mech)
    rkw = dict(kw, robot=mech)
    r_t, r_map = _time(lambda: compute_map(grid, **rkw), args.repeats)
    decided = sum(r_map.params["feasibility"].values())
    with mock.patch.object(generic_module, "decide_circle", lambda *a, **k: None):
        s_t, _ = _time(lambda: compute_map(grid, **rkw), args.repeats)
    counts = ", ".join(f"{v} {k}" for k, v in r_map.counts().items() if v)
    per = 1e3 * (r_t - s_t) / decided if decided else float("nan")
    return [(f"serial, numpy, {mech.name} (generic route, {grid.size} centres)", r_t,
             f"{counts}; the exact decision of {decided} centres"),
            (f"serial, numpy, {mech.name}, samples only (exact decision off)", s_t,
             f"the decision costs {per:.1f} ms a decided centre")]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--step", type=float, default=5.0)
    ap.add_argument("--samples", type=int, default=401)
    ap.add_argument("--robot", default="linear_delta", metavar="NAME|FILE.toml",
                    help="a mechanism to time on the generic route too (default linear_delta; "
                    "'none' to skip)")
    ap.add_argument("--write", action="store_true", help="update docs/benchmarks.md")
    args = ap.parse_args(argv)

    grid = plane_grid("z=0", (-120, 120), args.step)
    n = grid.size
    kw = dict(samples=args.samples, progress=False)
    rows = []  # (label, seconds, note)

    base_t, base = _time(lambda: compute_map(grid, **kw), args.repeats)
    rows.append(("serial, numpy (1 process)", base_t, "baseline: sampled checks, then the "
                 "exact decision of every centre the samples accept"))

    # what the exact feasibility decision costs: the same map with it switched off (not a
    # mode the package offers; the statuses may differ where samples miss a crossing)
    from unittest import mock

    import orthoglide_cas.maps._closed as closed_module

    with mock.patch.object(closed_module, "exact_status", lambda *a, **k: closed_module.OK):
        s_t, _ = _time(lambda: compute_map(grid, **kw), args.repeats)
    rows.append(("serial, numpy, samples only (exact decision off)", s_t,
                 f"the decision costs {1e3 * (base_t - s_t) / n:.2f} ms a centre"))

    try:
        from orthoglide_cas.codegen import c_compiler
    except ImportError:
        c_compiler = None
    if c_compiler is not None and c_compiler() is not None:
        start = time.perf_counter()
        compute_map(plane_grid("z=0", (0, 0), 1), samples=11, engine="c")  # generate + compile
        compile_s = time.perf_counter() - start
        c_t, c_map = _time(lambda: compute_map(grid, engine="c", **kw), args.repeats)
        _check(base, c_map, exact=False)
        rows.append(("serial, generated C for rates + Eq. 15", c_t,
                     f"one-off generate + compile {compile_s:.1f} s, not included"))
    else:
        rows.append(("serial, generated C", None, "omitted: no orthoglide_cas.codegen or no cc"))

    dask_rows = []
    from orthoglide_cas.maps.distributed import available, dask_client

    if available():
        start = time.perf_counter()
        with dask_client(workers=2, processes=True) as client:
            compute_map(plane_grid("z=0", (0, 10), 10), samples=11, client=client, chunk=1,
                        progress=False)  # every worker imports the package once
            startup = time.perf_counter() - start
            d_t, d_map = _time(lambda: compute_map(grid, client=client, **kw), args.repeats)
            _check(base, d_map, exact=True)
            dask_rows.append(("Dask LocalCluster, 2 worker processes, numpy", d_t,
                              f"identical arrays; cluster start-up {startup:.1f} s not included"))
            if any(r[0].startswith("serial, generated C for") for r in rows):
                compute_map(plane_grid("z=0", (0, 10), 10), samples=11, client=client,
                            chunk=1, engine="c", progress=False)  # compile in each worker
                dc_t, dc_map = _time(lambda: compute_map(grid, client=client, engine="c", **kw),
                                     args.repeats)
                _check(base, dc_map, exact=False)
                dask_rows.append(("Dask LocalCluster, 2 worker processes, generated C", dc_t,
                                  "compile in each worker not included"))
    else:
        dask_rows.append(("Dask", None, "omitted: dask.distributed not installed"))
    rows += dask_rows
    if args.robot != "none":
        import orthoglide_cas.maps._generic as generic_module

        rows += _robot_rows(args, kw, mock, generic_module)

    lines = [
        f"Map of the paper's circle (r = 40 mm, 1 s, xy) over {n} centres (plane z = 0, "
        f"-120..120 mm, step {args.step:g} mm), {args.samples} samples per circle; median of "
        f"{args.repeats} runs, {os.cpu_count()} cores shared with other work, Python "
        f"{platform.python_version()}, numpy {np.__version__}.",
        "",
        "| path | s per map (median) | min–max of the runs | centres / s | vs serial numpy "
        "| note |",
        "|---|---|---|---|---|---|",
    ]
    for label, t, note in rows:
        if t is None:
            lines.append(f"| {label} | – | – | – | – | {note} |")
        else:
            lo, hi = SPREAD[t]
            lines.append(f"| {label} | {t:.3f} | {lo:.3f}–{hi:.3f} | {n / t:,.0f} | "
                         f"{base_t / t:.2f}× | {note} |")
    best = base.best()
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    lines += ["", f"Best grid centre: {best['center']} mm, worst-axis max error "
              f"{best['worst_max_mm']:.4f} mm (Table 2 convention). Load average at the end "
              f"of the run: {load:.1f} on {os.cpu_count()} cores; with other work on the "
              "machine the timings move from run to run (see the min–max column)."]
    text = "\n".join(lines)
    print(text)
    if args.write:
        _common.write_section(HEADING, "(filled by `python3 benchmarks/bench_map.py --write`)\n\n"
                              + text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
