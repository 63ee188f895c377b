"""Elimination benchmark: ε(ρ), ξ(X) (l = 310 and symbolic), the DKP basis, det(B) and Υ for
T1…T5 with every engine present, median of several runs, all in one run.

Times are each engine's compute time (``Elimination.seconds``: python-flint and sympy measured
around the engine call, conversions included; Singular by its own ``rtimer`` around
``eliminate`` + reduced ``std``, start-up excluded — its wall time including the process start
is a separate column).  Ratios are against flint measured in the same run.

The second table runs the general systems of ``orthoglide_cas.algebra.elimination.systems``
(katsura-5/6, cyclic-5, the 3-RPR joint-space singularity, the inclined-rail Delta) under every
engine side by side with Singular, flint and sympy capped by ``--cap`` seconds (the engine is
stopped past it), and checks every finishing engine's basis equal to Singular's.

    python3 benchmarks/bench_elimination.py [--write] [--repeat N] [--cap SECONDS]
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import time

import _common
import flint
import sympy as sp

from orthoglide_cas.algebra.elimination import (
    EliminationTimeout,
    available_engines,
    eliminate,
    to_int_polys,
)
from orthoglide_cas.algebra.elimination.systems import SYSTEMS
from orthoglide_cas.kinematics import singularity as sg
from orthoglide_cas.mechanisms.orthoglide import RHO_SYMBOLS, X_SYMBOLS, constraints
from orthoglide_cas.path.projections import C, S, circle_system
from orthoglide_cas.path.trajectory import paper_trajectories

HEADING = "## Elimination"
#: (engine, task) pairs too slow to repeat: run once, or not at all (None).
SLOW = {("sympy", "ξ(X), l = 310"): 1, ("sympy", "det(B) → ρ, l = 310"): None}


def tasks():
    F310, Fsym = constraints(310), constraints(None)
    out = [
        ("ε(ρ), l = 310", [*F310, sg.det_a()], X_SYMBOLS, RHO_SYMBOLS),
        ("ε(ρ), l symbolic", [*Fsym, sg.det_a()], X_SYMBOLS, RHO_SYMBOLS),
        ("ξ(X), l = 310", [*F310, sg.det_a()], RHO_SYMBOLS, X_SYMBOLS),
        ("ξ(X), l symbolic", [*Fsym, sg.det_a()], RHO_SYMBOLS, X_SYMBOLS),
        ("DKP lex basis, l = 310", F310, [], [*X_SYMBOLS, *RHO_SYMBOLS]),
        ("det(B) → X, l = 310", [*F310, sg.det_b()], RHO_SYMBOLS, X_SYMBOLS),
        ("det(B) → ρ, l = 310", [*F310, sg.det_b()], X_SYMBOLS, RHO_SYMBOLS),
    ]
    for name, circle in paper_trajectories().items():
        system = circle_system(circle, 310)
        out.append((f"Υ{name[1]}(ρ, c, s)", system, X_SYMBOLS, [*RHO_SYMBOLS, C, S]))
        out.append((f"{name} joint-space curve", system, [*X_SYMBOLS, C, S], RHO_SYMBOLS))
    return out


def measure(engine, polys, elim, keep, repeat):
    secs, walls, result = [], [], None
    for _ in range(repeat):
        start = time.perf_counter()
        result = eliminate(polys, elim, keep, engine=engine)
        walls.append(time.perf_counter() - start)
        secs.append(result.seconds)
    return statistics.median(secs), statistics.median(walls), result


def resultant_chain_xi(repeat):
    names = ("rho1", "rho2", "rho3", "x", "y", "z")
    ctx = flint.fmpz_mpoly_ctx.get(names, "lex")
    f = [ctx.from_dict(p) for p in to_int_polys([*constraints(310), sg.det_a()],
                                                (*RHO_SYMBOLS, *X_SYMBOLS))]
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        r = f[3]
        for i in range(3):
            r = r.resultant(f[i], names[i])
        times.append(time.perf_counter() - start)
    return statistics.median(times), int(r.total_degree())


def fmt(seconds):
    if seconds is None:
        return "—"
    return f"{seconds * 1e3:.2f} ms" if seconds < 1 else f"{seconds:.2f} s"


def main(repeat: int = 5) -> str:
    engines = available_engines()
    rows = []
    for label, polys, elim, keep in tasks():
        row = {"task": label}
        ref = None
        for engine in engines:
            n = SLOW.get((engine, label), repeat)
            if n is None:
                row[engine] = None
                continue
            secs, wall, res = measure(engine, polys, elim, keep, n)
            row[engine] = secs
            row[f"{engine}_wall"] = wall
            row[f"{engine}_method"] = res.method
            row[f"{engine}_runs"] = n
            if ref is None:
                ref = res.int_polys
            elif res.int_polys != ref:
                raise SystemExit(f"engines disagree on {label}: {engine}")
            if engine == "flint":
                row["degree"] = ", ".join(str(max(sum(m) for m in p)) for p in res.int_polys)
        rows.append(row)
        print(label, {k: v for k, v in row.items() if k in engines})
    chain, chain_deg = resultant_chain_xi(repeat)

    head = ["task", "auto", "auto route", "msolve", "flint", "sympy", "sympy / flint"]
    if "singular" in engines:
        head += ["Singular (rtimer)", "Singular / flint", "Singular wall incl. start-up"]
    head += ["flint route", "degrees"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in rows:
        f = r["flint"]
        route = r.get("auto_method", "").replace("auto: ", "").replace(
            " (homogenised buchberger_naive, lex)", " (homogenised)")
        cells = [r["task"], fmt(r.get("auto")), route, fmt(r.get("msolve_wall")), fmt(f),
                 fmt(r.get("sympy")),
                 (f"{r['sympy'] / f:,.0f}×" if r.get("sympy") else "not run (> 30 s)")]
        if "singular" in engines:
            cells += [fmt(r["singular"]), f"{r['singular'] / f:.2f}×",
                      fmt(r.get("singular_wall"))]
        method = r["flint_method"].replace("flint ", "").replace(
            " (homogenised buchberger_naive, lex)", " (homogenised)")
        cells += [method, r.get("degree", "")]
        if r.get("sympy_runs") == 1:
            cells[5] += " (1 run)"
        lines.append("| " + " | ".join(cells) + " |")
    by = {r["task"]: r for r in rows}
    verdict = []
    for task in ("ξ(X), l = 310", "ξ(X), l symbolic"):
        r = by[task]
        part = f"{task}: flint {r['sympy'] / r['flint']:,.0f}× faster than sympy (target ≥ 100×)"
        if r.get("singular"):
            part += (f"; Singular takes {r['singular'] / r['flint']:.2f}× as long as flint "
                     "(target ≥ 1)")
        verdict.append(part)
    load = os.getloadavg()[0]
    text = "\n".join([
        f"Measured by `python3 benchmarks/bench_elimination.py --write` "
        f"({time.strftime('%Y-%m-%d')}, median of {repeat} runs unless marked, Python "
        f"{platform.python_version()}, python-flint {flint.__version__}, sympy {sp.__version__}"
        + (f", Singular {_singular_version()}" if "singular" in engines else "")
        + f"; load average {load:.1f} on 2 cores shared with other work). "
        "Every engine's basis is checked equal to flint's in the same run.",
        "",
        *lines,
        "",
        f"Reference: the resultant chain Res_ρ3(Res_ρ2(Res_ρ1(det A, F1), F2), F3) takes "
        f"{fmt(chain)} for ξ(X) at l = 310 but gives a degree-{chain_deg} strict multiple "
        "(the sphere factor to the 5th power instead of the 2nd); the flint engine's norm route "
        "gets the generator itself from the same products by one gcd "
        "(see docs/eliminations.md).",
        "",
        "Targets: " + "; ".join(verdict) + ".",
        "",
        "Bottleneck elsewhere: python-flint 0.9 offers only `buchberger_naive` (no F4, no block "
        "elimination orders), so where the norm route does not apply (X eliminated: ε, the DKP "
        "basis, det(B) → ρ, the joint-space curves) Singular's `std` is "
        + (_singular_lead(rows) if "singular" in engines else "faster") + ".",
        "",
    ])
    return text


def _singular_lead(rows) -> str:
    """How much faster Singular is where flint runs Buchberger, and what its start-up costs."""
    slower = [r for r in rows if "norm" not in r["flint_method"] and r.get("singular")]
    ratios = [r["flint"] / r["singular"] for r in slower]
    worst = max(slower, key=lambda r: r["flint"] / r["singular"])
    start = [r["singular_wall"] - r["singular"] for r in rows]
    return (f"{min(ratios):.0f}–{max(ratios):,.0f}× faster; {worst['task']} is the worst case "
            f"({fmt(worst['flint'])} against {fmt(worst['singular'])}). Singular's start-up "
            f"({min(start) * 1e3:.0f}–{max(start) * 1e3:.0f} ms per process) makes it slower "
            f"than flint in wall time on {sum(r['singular_wall'] > r['flint'] for r in rows)} "
            f"of the {len(rows)} tasks")


def general(repeat: int = 3, cap: float = 60.0) -> str:
    """The general systems, every engine side by side with Singular (see the module doc)."""
    engines = [e for e in ("auto", "msolve", "singular", "flint", "sympy")
               if e in available_engines()]
    capped = {"flint", "sympy"}
    rows = []
    for name, make in SYSTEMS.items():
        system = make()
        row, bases = {"task": system.note}, {}
        for engine in engines:
            n = 1 if engine in capped or engine == "singular" else repeat
            try:
                secs, wall, res = measure_capped(engine, system, n, cap if engine in capped
                                                 else None)
            except EliminationTimeout:
                row[engine] = f"> {cap:g} s"
                continue
            bases[engine] = res.int_polys
            row[engine] = fmt(wall)
            row[f"{engine}_s"], row[f"{engine}_method"] = wall, res.method
            if engine == "singular":
                row["singular_rtimer"] = secs
        ref = bases.get("singular", next(iter(bases.values())))
        bad = [e for e, b in bases.items() if b != ref]
        if bad:
            raise SystemExit(f"engines disagree on {name}: {bad}")
        row["equal"] = ", ".join(bases)
        g = ref[0] if ref else {}
        row["degree"] = f"{max(sum(m) for m in g)}, {len(g)} terms" if g else "—"
        rows.append(row)
        print(name, {e: row.get(e) for e in engines}, flush=True)
    head = ["system", "generator", *engines, "Singular / auto (wall)", "auto route",
            "equal bases"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in rows:
        ratio = (f"{r['singular_s'] / r['auto_s']:.1f}×" if "singular_s" in r and "auto_s" in r
                 else "—")
        cells = [r["task"], r["degree"], *[r.get(e, "—") for e in engines], ratio,
                 r.get("auto_method", "").replace("auto: ", ""), r["equal"]]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join([
        f"General systems (`general()` in the same script; wall time of one `eliminate` call, "
        f"process start-up included for msolve and Singular; auto and msolve median of {repeat} "
        f"runs, Singular one run, flint and sympy one run stopped after {cap:g} s). Singular's "
        "own `rtimer` (start-up excluded) is within a few ms of its wall time on every row but "
        "cyclic-5 and the Delta joint-space row, where start-up dominates. Each basis is checked "
        "equal to Singular's; the columns that finished are listed last.",
        "",
        *lines,
        "",
    ])


def measure_capped(engine, system, repeat, cap):
    secs, walls, result = [], [], None
    for _ in range(repeat):
        start = time.perf_counter()
        result = eliminate(system.polys, system.eliminate, system.keep, engine=engine,
                           timeout=cap)
        walls.append(time.perf_counter() - start)
        secs.append(result.seconds)
    return statistics.median(secs), statistics.median(walls), result


def _singular_version():
    from orthoglide_cas.algebra.elimination._singular import version

    return version()





if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--write", action="store_true", help="update docs/benchmarks.md")
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--cap", type=float, default=60.0,
                        help="seconds after which flint and sympy are stopped (general systems)")
    args = parser.parse_args()
    body = main(args.repeat) + "\n" + general(min(args.repeat, 3), args.cap)
    print(body)
    if args.write:
        _common.write_section(HEADING, body)
