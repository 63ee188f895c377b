"""Benchmark of the generated code: the batch C Eq. 15 projection vs lambdify vs the library.

One run measures, on the same machine and in the same process:

* the generated C batch projection (X, Xd, Xdd -> dX; IKP, rates, Eq. 12 and Eq. 15 in one
  loop), compiled with ``cc -std=c99 -O3 -fno-math-errno`` (the default of
  ``codegen.compile_c``; no ``-ffast-math``) and called through ctypes;
* ``sympy.lambdify(..., cse=True)`` (numpy) of the same composed expressions;
* the library's own numpy path (``kinematics.ikp``, ``joint_velocities``,
  ``joint_accelerations``, ``ErrorModel``, ``kinematics.dx_drho``, ``errors.project_rss``);
* a C microbenchmark of the throughput of vectorised division and square root compiled with
  the same flags, and from it the bound ``n_div * t_div + n_sqrt * t_sqrt`` per evaluation
  implied by the operation counts of the generated expression tree.

Medians of several repetitions; the table goes to stdout and, with ``--write``, replaces the
"## Code generation" section of docs/benchmarks.md.

Run: ``python3 benchmarks/bench_codegen.py --write``
"""

from __future__ import annotations

import argparse
import ctypes
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import sympy as sp

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from orthoglide_cas import codegen as cg  # noqa: E402
from orthoglide_cas import kinematics as kin  # noqa: E402
from orthoglide_cas.errors import PAPER_MODEL, project_rss  # noqa: E402

MICRO_C = r"""
#include <math.h>
#include <stddef.h>
/* 8 independent divisions / square roots per element: throughput, not latency; arrays small
   enough to stay in L1 so that memory does not hide the divider. */
void divs(size_t n, const double *restrict a, double *restrict o) {
    size_t i;
    for (i = 0; i < n; ++i) {
        const double x = a[i];
        o[i] = (1.0 / x + 2.0 / x) + (3.0 / (x + 1.0) + 4.0 / (x + 2.0))
             + ((5.0 / (x + 3.0) + 6.0 / (x + 4.0)) + (7.0 / (x + 5.0) + 8.0 / (x + 6.0)));
    }
}
void sqrts(size_t n, const double *restrict a, double *restrict o) {
    size_t i;
    for (i = 0; i < n; ++i) {
        const double x = a[i];
        o[i] = (sqrt(x) + sqrt(x + 1.0)) + (sqrt(x + 2.0) + sqrt(x + 3.0))
             + ((sqrt(x + 4.0) + sqrt(x + 5.0)) + (sqrt(x + 6.0) + sqrt(x + 7.0)));
    }
}
void adds(size_t n, const double *restrict a, double *restrict o) {
    size_t i;
    for (i = 0; i < n; ++i) {
        const double x = a[i];
        o[i] = ((x + 1.0) * (x + 2.0) + (x + 3.0) * (x + 4.0))
             + ((x + 5.0) * (x + 6.0) + (x + 7.0) * (x + 8.0));
    }
}
"""


def sample_time(fn, min_time: float = 0.05) -> float:
    """Time of one call, averaged over a loop of at least ``min_time`` seconds."""
    count, start = 0, time.perf_counter()
    while True:
        fn()
        count += 1
        elapsed = time.perf_counter() - start
        if elapsed >= min_time:
            return elapsed / count


def micro_kernels(cflags) -> dict:
    """name -> (call, operations per call) of the division, sqrt and add/mul loops."""
    with tempfile.TemporaryDirectory() as tmp:
        src = Path(tmp) / "micro.c"
        src.write_text(MICRO_C)
        lib_path = Path(tmp) / "libmicro.so"
        subprocess.run([cg.c_compiler(), *cflags, "-fPIC", "-shared", "-o", str(lib_path),
                        str(src), "-lm"], check=True)
        lib = ctypes.CDLL(str(lib_path))
    n = 2048
    a = np.linspace(1.0, 2.0, n)
    o = np.empty(n)
    dp = ctypes.POINTER(ctypes.c_double)
    pa, po = a.ctypes.data_as(dp), o.ctypes.data_as(dp)
    out = {}
    for name, per in (("divs", 8), ("sqrts", 8), ("adds", 15)):
        f = getattr(lib, name)
        f.restype = None
        f.argtypes = [ctypes.c_size_t, dp, dp]
        out[name] = (lambda f=f: f(n, pa, po), n * per)
    return out


def cpu_name() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown CPU"


def points(n: int, seed: int = 1):
    rng = np.random.default_rng(seed)
    X = rng.uniform(-140.0, 140.0, (3, n))
    Xd = rng.uniform(-1000.0, 1000.0, (3, n))
    Xdd = rng.uniform(-10000.0, 10000.0, (3, n))
    return X, Xd, Xdd


def library_path(X, Xd, Xdd):
    rho = kin.ikp(X)
    rhod = kin.joint_velocities(X, rho, Xd)
    rhodd = kin.joint_accelerations(X, rho, Xd, rhod, Xdd)
    return project_rss(kin.dx_drho(X, rho, check=False), PAPER_MODEL(rhod, rhodd))


def run(repeats: int, n_c: int, n_np: int, cflags) -> dict:
    spec = cg.function_spec("projection", params="fixed")
    counts = cg.operation_counts(cg.program("projection", "fixed"))
    counts_j = cg.operation_counts(cg.program("projection_joints", "fixed"))
    lib = cg.compile_c(["projection", "projection_joints"], params="fixed", cflags=tuple(cflags))
    lam = sp.lambdify(spec.inputs, list(spec.composed()), modules="numpy", cse=True)

    Xc, Xdc, Xddc = points(n_c)
    ins_c = [np.ascontiguousarray(r) for r in np.vstack([Xc, Xdc, Xddc])]
    outs_c = [np.empty(n_c) for _ in range(3)]
    dp = ctypes.POINTER(ctypes.c_double)
    ptrs = [a.ctypes.data_as(dp) for a in ins_c + outs_c]
    batch = lib.projection._batch

    def c_call():
        batch(n_c, *ptrs)

    rho_c = kin.ikp(Xc)
    rhod_c = kin.joint_velocities(Xc, rho_c, Xdc)
    rhodd_c = kin.joint_accelerations(Xc, rho_c, Xdc, rhod_c, Xddc)
    ins_j = [np.ascontiguousarray(r) for r in np.vstack([rho_c, rhod_c, rhodd_c])]
    ptrs_j = [a.ctypes.data_as(dp) for a in ins_j + outs_c]
    batch_j = lib.projection_joints._batch

    def c_call_joints():
        batch_j(n_c, *ptrs_j)

    X, Xd, Xdd = points(n_np)
    rows = list(np.vstack([X, Xd, Xdd]))
    # the three agree (a benchmark of wrong code is worthless); random points of the cube
    # come close to singularities, so the agreement is reported as a median and a maximum
    ref = library_path(X, Xd, Xdd)
    *got, status = lib.projection(*rows)
    assert status == 0
    err_c = np.max(np.abs(np.vstack(got) - ref), axis=0) / ref.max(axis=0)
    err_lam = np.max(np.abs(np.vstack(lam(*rows)) - ref), axis=0) / ref.max(axis=0)
    assert np.median(err_c) < 1e-14 and np.median(err_lam) < 1e-14

    # Rounds: every variant once per round, so that all see the same machine load; the
    # ratios are taken within a round, then the medians over the rounds are reported.
    kernels = micro_kernels(cflags)
    variants = {
        "c": (c_call, n_c, 0.05),
        "cj": (c_call_joints, n_c, 0.05),
        "lambdify": (lambda: lam(*rows), n_np, 0.2),
        "library": (lambda: library_path(X, Xd, Xdd), n_np, 0.2),
        **{k: (f, per, 0.05) for k, (f, per) in kernels.items()},
    }
    for fn, _, _ in variants.values():
        fn()  # warm up
    rounds = []
    for _ in range(repeats):
        rounds.append({k: sample_time(fn, t) / per * 1e9 for k, (fn, per, t) in variants.items()})

    def bound(r, c):
        return c["div"] * r["divs"] + c["sqrt"] * r["sqrts"]

    def med(f):
        return statistics.median(f(r) for r in rounds)

    return {
        "ns_c": med(lambda r: r["c"]), "ns_cj": med(lambda r: r["cj"]),
        "ns_lambdify": med(lambda r: r["lambdify"]), "ns_library": med(lambda r: r["library"]),
        "micro": {k: med(lambda r, k=k: r[k]) for k in kernels},
        "bound_ns": med(lambda r: bound(r, counts)),
        "bound_j_ns": med(lambda r: bound(r, counts_j)),
        "reach": med(lambda r: bound(r, counts) / r["c"]),
        "reach_j": med(lambda r: bound(r, counts_j) / r["cj"]),
        "speedup": med(lambda r: r["lambdify"] / r["c"]),
        "speedup_library": med(lambda r: r["lambdify"] / r["library"]),
        "counts": counts, "counts_j": counts_j, "cflags": " ".join(cflags), "n_c": n_c,
        "n_np": n_np, "repeats": repeats,
        "err_c": (float(np.median(err_c)), float(np.max(err_c))),
        "err_lam": (float(np.median(err_lam)), float(np.max(err_lam))),
    }


def table(results: list[dict]) -> str:
    base = results[0]
    c = base["counts"]
    lines = [
        f"Eq. 15 projection from (X, Xd, Xdd), l = 310 and Eq. 13 fixed; machine: "
        f"{platform.machine()}, {cpu_name()}; C via ctypes on n = "
        f"{base['n_c']} points (in cache), numpy paths on n = {base['n_np']}; medians.",
        "",
        f"Operations per evaluation (from the generated expression tree): {c['mul']} "
        f"multiplications, {c['add']} additions/subtractions, {c['div']} divisions, "
        f"{c['sqrt']} square roots. {base['repeats']} rounds, each variant once per round; "
        "times are medians over the rounds, ratios medians of the per-round ratios.",
        "",
        f"Agreement with the library at the {base['n_np']} points (normwise relative): C median "
        f"{base['err_c'][0]:.1e}, max {base['err_c'][1]:.1e}; lambdify median "
        f"{base['err_lam'][0]:.1e}, max {base['err_lam'][1]:.1e}.",
        "",
        "| variant | ns / evaluation | evaluations / s | vs lambdify |",
        "|---|---:|---:|---:|",
        f"| `sympy.lambdify(cse=True)` (numpy) | {base['ns_lambdify']:.0f} | "
        f"{1e9 / base['ns_lambdify']:.3g} | 1.0x |",
        f"| library numpy path (`kinematics` + `errors.project_rss`) | {base['ns_library']:.0f} "
        f"| {1e9 / base['ns_library']:.3g} | {base['speedup_library']:.1f}x |",
    ]
    for r in results:
        lines.append(
            f"| generated C batch, `{r['cflags']}` | {r['ns_c']:.1f} | {1e9 / r['ns_c']:.3g} | "
            f"{r['speedup']:.0f}x |")
    lines += ["", "| flags | function | ns per division | ns per sqrt | ns per add/mul | "
              "div+sqrt bound (ns) | C time (ns) | C reaches |",
              "|---|---|---:|---:|---:|---:|---:|---:|"]
    for r in results:
        m = r["micro"]
        for name, bound, t, reach in (
                ("projection", r["bound_ns"], r["ns_c"], r["reach"]),
                ("projection_joints", r["bound_j_ns"], r["ns_cj"], r["reach_j"])):
            lines.append(
                f"| `{r['cflags']}` | `{name}` | {m['divs']:.2f} | {m['sqrts']:.2f} | "
                f"{m['adds']:.2f} | {bound:.1f} | {t:.1f} | {100 * reach:.0f}% |")
    cj = base["counts_j"]
    lines += ["", f"`projection_joints` (Eq. 15 from ρ, ρ̇, ρ̈ through the DKP): {cj['mul']} "
              f"multiplications, {cj['add']} additions, {cj['div']} divisions, {cj['sqrt']} "
              "square roots per evaluation."]
    lines += ["", "The bound is `n_div * t_div + n_sqrt * t_sqrt` with the throughputs of "
              "vectorised division and square root measured by a C microbenchmark compiled "
              "with the same flags in the same run (they share the divider unit); \"reaches\" "
              "is bound / measured time. Targets: >= 50x lambdify, >= 60% of the bound."]
    return "\n".join(lines)


def write_section(text: str, path: Path = ROOT / "docs" / "benchmarks.md") -> None:
    heading = "## Code generation"
    doc = path.read_text()
    start = doc.index(heading)
    nxt = doc.find("\n## ", start + len(heading))
    body = f"{heading}\n\nRun: `python3 benchmarks/bench_codegen.py --write`\n\n{text}\n"
    doc = doc[:start] + body + ("\n" + doc[nxt + 1:] if nxt >= 0 else "")
    path.write_text(doc)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--n", type=int, default=16384, help="points per C call")
    parser.add_argument("--n-numpy", type=int, default=100000, help="points per numpy call")
    parser.add_argument("--native", action="store_true",
                        help="also measure with -march=native")
    parser.add_argument("--write", action="store_true", help="update docs/benchmarks.md")
    args = parser.parse_args(argv)
    if cg.c_compiler() is None:
        print("no C compiler: nothing to benchmark")
        return 1
    flag_sets = [list(cg.DEFAULT_CFLAGS)]
    if args.native:
        flag_sets.append([*cg.DEFAULT_CFLAGS, "-march=native"])
    results = [run(args.repeats, args.n, args.n_numpy, flags) for flags in flag_sets]
    text = table(results)
    print(text)
    if args.write:
        write_section(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
