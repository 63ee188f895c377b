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
  implied by the operation counts of the generated C (after the batch inversion);
* an ablation of the C schedule (``codegen._schedule``) in the same run: one loop without
  the batch inversion (the generator before the schedule), one loop with it, phase loops cut
  at the roots and divisions only, the phase loops also cut by the latency model, and these
  with the hoisting, as generated (all with the status tested on the outputs).

Medians of several repetitions; the table goes to stdout and, with ``--write``, replaces the
"## Code generation" section of docs/benchmarks.md.

Run: ``python3 benchmarks/bench_codegen.py --write``
"""

from __future__ import annotations

import argparse
import ctypes
import platform
import re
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

import _common  # noqa: E402

from orthoglide_cas import codegen as cg  # noqa: E402
from orthoglide_cas import kinematics as kin  # noqa: E402
from orthoglide_cas.codegen import _c, _schedule  # noqa: E402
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


def _one_loop(prog):
    """The whole program as one phase: the batch loop of the generator before the schedule."""
    ph = _schedule.Phase(0)
    ph.steps = list(prog.steps)
    ph.outputs = list(range(len(prog.outputs)))
    ph.checks = list(prog.checks)
    return [ph]


#: label -> (batch inversion?, hoisting?, phase function, SPAN) of the ablation
ABLATION = {
    "one loop, 4 divisions": (False, False, _one_loop, _schedule.SPAN),
    "one loop, batch inversion (1 division)": (True, False, _one_loop, _schedule.SPAN),
    "phase loops at the roots and the division": (True, False, _schedule.phases, float("inf")),
    "phase loops, also cut every 30 cycles": (True, False, _schedule.phases, _schedule.SPAN),
    "the same with sums and products hoisted by level (as generated)":
        (True, True, _schedule.phases, _schedule.SPAN),
}


def compile_variant(label: str):
    """The projection compiled with one schedule of the ablation (module settings restored)."""
    merge, hoist, split, span = ABLATION[label]
    saved = (_c.batch_reciprocals, _c.hoist_by_level, _c.phases, _schedule.SPAN)
    try:
        if not merge:
            _c.batch_reciprocals = lambda prog: prog
        if not hoist:
            _c.hoist_by_level = lambda prog: prog
        _c.phases, _schedule.SPAN = split, span
        files = cg.generate("c", ["projection"], params="fixed")
        return cg.CLibrary(files, cg.programs(["projection"], params="fixed"), "orthoglide")
    finally:
        _c.batch_reciprocals, _c.hoist_by_level, _c.phases, _schedule.SPAN = saved


def vector_loop_instructions(cflags) -> list[int]:
    """Instructions of each vectorised loop of the batch projection, from GCC's assembly.

    A loop is a backward jump; it is vectorised when most of its instructions work on packed
    doubles (``...pd``).  One iteration handles one vector of samples.
    """
    files = cg.generate("c", ["projection"], params="fixed")
    with tempfile.TemporaryDirectory() as tmp:
        for name, text in files.items():
            (Path(tmp) / name).write_text(text)
        asm = Path(tmp) / "p.s"
        subprocess.run([cg.c_compiler(), *cflags, "-S", "-o", str(asm),
                        str(Path(tmp) / "orthoglide.c")], check=True)
        lines = asm.read_text().splitlines()
    start = next(i for i, ln in enumerate(lines) if ln.startswith("orthoglide_projection_batch:"))
    labels, counts = {}, []
    for i, ln in enumerate(lines[start:], start):
        if ln.startswith(".cfi_endproc") or ln.strip() == ".cfi_endproc":
            break
        if re.match(r"^\.L\d+:", ln):
            labels[ln[:-1]] = i
        jump = re.match(r"\s+j\w+\s+(\.L\d+)", ln)
        if jump and labels.get(jump.group(1), i) < i:
            body = [b.split()[0] for b in lines[labels[jump.group(1)] + 1:i + 1]
                    if b.strip() and not b.strip().startswith(".")]
            if sum(op.endswith("pd") for op in body) > len(body) / 2:
                counts.append(len(body))
    return counts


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


def run(repeats: int, n_c: int, n_np: int, flag_sets) -> dict:
    """Every variant once per round, ``repeats`` rounds (all variants see the same load)."""
    spec = cg.function_spec("projection", params="fixed")
    counts = cg.operation_counts(cg.batch_reciprocals(cg.program("projection", "fixed")))
    counts_j = cg.operation_counts(cg.batch_reciprocals(cg.program("projection_joints",
                                                                   "fixed")))
    counts_plain = cg.operation_counts(cg.program("projection", "fixed"))
    lam = sp.lambdify(spec.inputs, list(spec.composed()), modules="numpy", cse=True)
    dp = ctypes.POINTER(ctypes.c_double)

    Xc, Xdc, Xddc = points(n_c)
    rho_c = kin.ikp(Xc)
    rhod_c = kin.joint_velocities(Xc, rho_c, Xdc)
    rhodd_c = kin.joint_accelerations(Xc, rho_c, Xdc, rhod_c, Xddc)
    ins = [np.ascontiguousarray(r) for r in np.vstack([Xc, Xdc, Xddc])]
    ins_j = [np.ascontiguousarray(r) for r in np.vstack([rho_c, rhod_c, rhodd_c])]
    outs = [np.empty(n_c) for _ in range(3)]
    ptrs = [a.ctypes.data_as(dp) for a in ins + outs]
    ptrs_j = [a.ctypes.data_as(dp) for a in ins_j + outs]

    X, Xd, Xdd = points(n_np)
    rows = list(np.vstack([X, Xd, Xdd]))
    # the variants agree (a benchmark of wrong code is worthless); random points of the cube
    # come close to singularities, so the agreement is reported as a median and a maximum
    ref = library_path(X, Xd, Xdd)
    err_lam = np.max(np.abs(np.vstack(lam(*rows)) - ref), axis=0) / ref.max(axis=0)
    variants = {
        "lambdify": (lambda: lam(*rows), n_np, 0.2),
        "library": (lambda: library_path(X, Xd, Xdd), n_np, 0.2),
    }
    err_c = None
    for i, flags in enumerate(flag_sets):
        lib = cg.compile_c(["projection", "projection_joints"], params="fixed",
                           cflags=tuple(flags))
        *got, status = lib.projection(*rows)
        assert status == 0
        e = np.max(np.abs(np.vstack(got) - ref), axis=0) / ref.max(axis=0)
        err_c = e if err_c is None else np.maximum(err_c, e)
        b, bj = lib.projection._batch, lib.projection_joints._batch
        variants[f"c{i}"] = (lambda b=b: b(n_c, *ptrs), n_c, 0.05)
        variants[f"cj{i}"] = (lambda b=bj: b(n_c, *ptrs_j), n_c, 0.05)
        for k, (f, per) in micro_kernels(flags).items():
            variants[f"{k}{i}"] = (f, per, 0.05)
        variants[f"lib{i}"] = (lambda lib=lib: lib, 1, 0.0)  # keep the library loaded
    for k, label in enumerate(ABLATION):
        lib = compile_variant(label)
        *got, status = lib.projection(*rows)
        assert status == 0 and np.max(np.abs(np.vstack(got) - ref)) <= 1e-10 * ref.max()
        b = lib.projection._batch
        variants[f"abl{k}"] = (lambda b=b: b(n_c, *ptrs), n_c, 0.05)
        variants[f"ablib{k}"] = (lambda lib=lib: lib, 1, 0.0)
    assert np.median(err_c) < 1e-14 and np.median(err_lam) < 1e-14
    for fn, _, _ in variants.values():
        fn()  # warm up
    rounds = []
    for _ in range(repeats):
        rounds.append({k: sample_time(fn, t) / per * 1e9 for k, (fn, per, t) in variants.items()
                       if t > 0})
    med = {k: statistics.median(r[k] for r in rounds) for k in rounds[0]}
    best = {k: min(r[k] for r in rounds) for k in rounds[0]}
    return {"med": med, "best": best, "counts": counts, "counts_j": counts_j,
            "loops": vector_loop_instructions(flag_sets[0]),
            "counts_plain": counts_plain,
            "flags": [" ".join(f) for f in flag_sets], "n_c": n_c, "n_np": n_np,
            "repeats": repeats,
            "err_c": (float(np.median(err_c)), float(np.max(err_c))),
            "err_lam": (float(np.median(err_lam)), float(np.max(err_lam)))}


def table(res: dict) -> str:
    med, best, c, cj = res["med"], res["best"], res["counts"], res["counts_j"]
    lam = med["lambdify"]

    def bound(stats, i, cnt):
        return cnt["div"] * stats[f"divs{i}"] + cnt["sqrt"] * stats[f"sqrts{i}"]

    lines = [
        f"Eq. 15 projection from (X, Xd, Xdd), l = 310 and Eq. 13 fixed; {platform.machine()}, "
        f"{cpu_name()}, 2 cores shared with other work; C through ctypes on n = {res['n_c']} "
        f"points (12 arrays, {12 * 8 * res['n_c'] / 2**20:.1f} MiB), the numpy paths on "
        f"n = {res['n_np']}. {res['repeats']} rounds, "
        "every variant once per round: medians over the rounds, and the best round.",
        "",
        f"Operations per evaluation of the generated C (counted on its expression tree, after "
        f"the batch inversion): {c['mul']} multiplications, {c['add']} "
        f"additions/subtractions, {c['div']} division, {c['sqrt']} square roots (before it: "
        f"{res['counts_plain']['mul']}, {res['counts_plain']['add']}, "
        f"{res['counts_plain']['div']}, {res['counts_plain']['sqrt']}); `projection_joints` "
        f"(from ρ, ρ̇, ρ̈ through the DKP): {cj['mul']}, {cj['add']}, {cj['div']}, "
        f"{cj['sqrt']}.",
        "",
        f"Agreement with the library at the {res['n_np']} points (normwise relative): C median "
        f"{res['err_c'][0]:.1e}, max {res['err_c'][1]:.1e}; lambdify median "
        f"{res['err_lam'][0]:.1e}, max {res['err_lam'][1]:.1e} (the maxima are near a parallel "
        "singularity in a corner of the cube).",
        "",
        "| variant | ns / evaluation (median) | evaluations / s | vs lambdify | best round (ns) |",
        "|---|---:|---:|---:|---:|",
        f"| `sympy.lambdify(cse=True)` (numpy) | {lam:.0f} | {1e9 / lam:.3g} | 1.0x | "
        f"{best['lambdify']:.0f} |",
        f"| library numpy path (`kinematics` + `errors.project_rss`) | {med['library']:.0f} | "
        f"{1e9 / med['library']:.3g} | {lam / med['library']:.1f}x | {best['library']:.0f} |",
    ]
    for i, flags in enumerate(res["flags"]):
        t = med[f"c{i}"]
        lines.append(f"| generated C batch `projection`, `{flags}` | {t:.1f} | {1e9 / t:.3g} | "
                     f"{lam / t:.0f}x | {best[f'c{i}']:.1f} |")
    lines += ["", "| flags | function | ns per division | ns per sqrt | ns per add/mul | "
              "div+sqrt bound (ns) | C (ns) | C reaches | best round: bound / C |",
              "|---|---|---:|---:|---:|---:|---:|---:|---:|"]
    for i, flags in enumerate(res["flags"]):
        for name, key, cnt in (("projection", "c", c), ("projection_joints", "cj", cj)):
            b, t = bound(med, i, cnt), med[f"{key}{i}"]
            bb, tb = bound(best, i, cnt), best[f"{key}{i}"]
            lines.append(
                f"| `{flags}` | `{name}` | {med[f'divs{i}']:.2f} | {med[f'sqrts{i}']:.2f} | "
                f"{med[f'adds{i}']:.2f} | {b:.1f} | {t:.1f} | {100 * b / t:.0f}% | "
                f"{bb:.1f} / {tb:.1f} = {100 * bb / tb:.0f}% |")
    lines += ["", "The bound is `n_div * t_div + n_sqrt * t_sqrt`, with the throughputs of "
              "vectorised division and square root measured by a C microbenchmark (8 "
              "independent operations per element, L1-resident) compiled with the same flags "
              "in the same run: divisions and square roots share the divider. C reaches is "
              "bound / measured time. Targets of issue 5: >= 50x lambdify and >= 60% of the "
              "bound."]
    lines += ["", "Ablation of the C schedule (default flags, same run; every row tests the "
              "outputs for the status; the first row is otherwise the generator before the "
              "schedule):", "",
              "| schedule of the batch `projection` | ns / evaluation (median) | best round | "
              "vs first row |", "|---|---:|---:|---:|"]
    first = med["abl0"]
    for k, label in enumerate(ABLATION):
        lines.append(f"| {label} | {med[f'abl{k}']:.1f} | {best[f'abl{k}']:.1f} | "
                     f"{first / med[f'abl{k}']:.2f}x |")
    # the reading uses the best round: compute-bound loops are only ever slowed by the load
    b0 = bound(best, 0, c)
    t0, lam = best["c0"], best["lambdify"]
    lines += ["", f"Reading (best round, the least disturbed by other work): the "
              f"division/square-root bound of `projection` is {b0:.1f} ns ({best['divs0']:.2f} ns "
              f"per division, {best['sqrts0']:.2f} ns per square root). Code with fewer would "
              "need an identity between the six radicands (three leg roots, three Eq. 15 "
              "roots): each root at most doubles the degree of the field the values lie in, and "
              "one division is needed. It is {lam / b0:.0f}x lambdify ({lam:.0f} ns here, not "
              "the 800-920 ns of the planning notes), so the 50x target is "
              f"{'within' if lam / b0 >= 50 else 'out of'} reach of any correctly rounded code on "
              f"this machine. The generated loop reaches {100 * b0 / t0:.0f}% of the bound at "
              f"{lam / t0:.0f}x lambdify. What is left is not the divider but the instruction "
              f"stream: the {len(res['loops'])} vectorised phase loops are "
              f"{' + '.join(map(str, res['loops']))} = {sum(res['loops'])} instructions per "
              "pair of samples in GCC's assembly, the loads and stores of the values passed "
              "between them included, and the arithmetic between the roots (the rates, ρ̇ and "
              "ρ̈, after the division) has no root or division to hide "
"behind. Running the early phases of the next block inside the loops of the "
              "current one (software pipelining by blocks) was measured and gained nothing. "
              "GCC 12 vectorises every phase loop with 128-bit vectors (2 doubles), with or "
              "without `-march=native` on this CPU."]
    return "\n".join(lines)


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
    text = table(run(args.repeats, args.n, args.n_numpy, flag_sets))
    print(text)
    if args.write:
        _common.write_section("## Code generation",
                              f"Run: `python3 benchmarks/bench_codegen.py --write`\n\n{text}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
