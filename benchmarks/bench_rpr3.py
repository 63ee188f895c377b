"""The 3-RPR's singular curves: the joint-singularity elimination over Q(h), section, counts.

Three tables.  The elimination of the pose from ``(F, c² + s² − 1, det A, minpoly(h))``
keeping ``(ρ1, ρ2, ρ3, h)`` (:func:`orthoglide_cas.kinematics.singularity.mechanism_projection`,
``over="field"``): msolve (the baseline), Singular natively over ℚ(h) (``ring (0, h)``
with ``minpoly``; the result compared with msolve's inside Singular: same ideal of
ℚ(h)[ρ]), Singular over ℚ with ``h`` a variable (the ``singular`` engine), and flint within
``--flint-timeout`` seconds.  The section at ρ1 = 14.98: by elimination with ρ1 fixed, by
substitution into the full polynomial, and its exact points on grid lines.  The count of real
assembly modes on a grid: the exact real-root count of the DKP univariate (specialised from the
symbolic sextic), the univariate built by sympy at each point, and the certified solver
(``solvers.dkp_solutions``, Krawczyk), the last two on a sample of the grid, which they must
agree with.  Ratios are against the first row of each table, measured in the same run.
Run ``python3 benchmarks/bench_rpr3.py [--flint-timeout S] [--singular-timeout S]
[--step S] [--sample N] [--write]`` (``--write`` replaces the "The 3-RPR's singular curves"
section of docs/benchmarks.md).
"""

from __future__ import annotations

import argparse
import datetime
import re
import shutil
import subprocess
import tempfile
import time
from pathlib import Path

import sympy as sp
from _common import write_section

from orthoglide_cas.algebra.elimination import EliminationTimeout, time_limit
from orthoglide_cas.analysis.assembly_modes import (
    FieldProjection,
    count_real_modes,
    grid,
    real_mode_count,
    singular_section,
)
from orthoglide_cas.kinematics import solvers
from orthoglide_cas.kinematics.singularity import mechanism_projection
from orthoglide_cas.mechanisms import RPR3
from orthoglide_cas.mechanisms.rpr3 import dkp_univariate

NAME = "joint-singularity"
RHO1 = "14.98"


def _singular_text(expr) -> str:
    """Singular syntax, each coefficient in parentheses first (Singular reads ``x^2/625`` as
    ``x^(2/625)``)."""
    poly = sp.Poly(sp.expand(expr), *sorted(sp.expand(expr).free_symbols, key=str))
    terms = []
    for mon, c in poly.terms():
        factors = [f"{g}^{e}" if e > 1 else str(g) for g, e in zip(poly.gens, mon, strict=True)
                   if e]
        terms.append("*".join([f"({c})", *factors]))
    return " + ".join(terms) or "0"


def singular_native(P, timeout: float) -> dict:
    """Singular over Q(h) (``minpoly``): eliminate, then compare with ``P`` inside Singular."""
    exe = shutil.which("Singular")
    if exe is None:
        return {"status": "not installed"}
    (h, alg), = RPR3.algebraic_params.items()
    names = [s.name for s in (*RPR3.pose, *RPR3.joints)]
    polys = [RPR3.over_q(e) for e in (*RPR3.constraints, *RPR3.relations,
                                      RPR3.det_A_symbolic)]
    lines = [
        'system("--ticks-per-sec", 1000000);',
        f"ring r = (0, {h.name}), ({', '.join(names)}), dp;",
        f"minpoly = {_singular_text(alg.minpoly(h))};",
        "short = 0;",
        "ideal I = " + ", ".join(_singular_text(p) for p in polys) + ";",
        "int t0 = rtimer;",
        "ideal J = eliminate(I, " + "*".join(s.name for s in RPR3.pose) + ");",
        "int t1 = rtimer;",
        'print("micros " + string(t1 - t0));',
        'print("gens " + string(size(J)));',
        "poly p = " + _singular_text(P.expr) + ";",
        "ideal G = std(J);",
        "ideal Q = std(ideal(p));",
        "int same = (size(reduce(p, G)) == 0) && (size(reduce(J, Q)) == 0);",
        'print("same " + string(same));',
        'print("deg " + string(deg(J[1])));',
        'print("terms " + string(size(J[1])));',
        "quit;",
    ]
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / "native.sing"
        path.write_text("\n".join(lines) + "\n")
        start = time.perf_counter()
        try:
            out = subprocess.run([exe, "-q", str(path)], capture_output=True, text=True,
                                 timeout=timeout)
        except subprocess.TimeoutExpired:
            return {"status": f"stopped after {timeout:g} s"}
        wall = time.perf_counter() - start
    found = dict(re.findall(r"^(micros|gens|same|deg|terms) (\d+)$", out.stdout, re.M))
    if not {"micros", "gens", "same"} <= set(found):
        return {"status": "failed: " + " ".join((out.stderr + out.stdout).split())[-300:]}
    return {"status": "ok", "seconds": int(found["micros"]) / 1e6, "wall": wall,
            "gens": int(found["gens"]), "same": found.get("same") == "1",
            "deg": int(found.get("deg", 0)), "terms": int(found.get("terms", 0))}


def eliminations(flint_timeout: float, singular_timeout: float):
    """The elimination table and the msolve result (a FieldProjection)."""
    start = time.perf_counter()
    el = mechanism_projection(RPR3, NAME, over="field", engine="msolve", cache=None)
    t_ms = time.perf_counter() - start
    fp = FieldProjection.from_elimination(RPR3, NAME, el)
    (P,) = fp.polynomials
    rows = [("msolve (F4 multi-modular, grevlex block + flint lex), h a variable",
             f"{t_ms:.1f} s", "1.0x (baseline)",
             f"degree {P.degree}, {P.terms} terms; irreducible over Q(h): {P.irreducible}")]
    nat = singular_native(P, singular_timeout)
    if nat["status"] == "ok":
        rows.append(("Singular, natively over Q(h) (`ring (0,h)`, `minpoly`)",
                     f"{nat['seconds']:.1f} s ({nat['wall']:.1f} s wall)",
                     f"{nat['seconds'] / t_ms:.2f}x",
                     f"{nat['gens']} generator, degree {nat['deg']}, {nat['terms']} terms "
                     f"over Q(h); same ideal as msolve's: {'yes' if nat['same'] else 'NO'}"))
    else:
        rows.append(("Singular, natively over Q(h) (`ring (0,h)`, `minpoly`)", "-", "-",
                     nat["status"]))
    if shutil.which("Singular"):
        try:
            with time_limit(singular_timeout):
                start = time.perf_counter()
                sg = mechanism_projection(RPR3, NAME, over="field", engine="singular")
                t = time.perf_counter() - start
            rows.append(("Singular over Q, h a variable (engine `singular`)",
                         f"{sg.seconds:.1f} s ({t:.1f} s wall)", f"{sg.seconds / t_ms:.2f}x",
                         "same basis as msolve's: "
                         + ("yes" if sg.int_polys == el.int_polys else "NO")))
        except EliminationTimeout:
            rows.append(("Singular over Q, h a variable (engine `singular`)", "-", "-",
                         f"stopped after {singular_timeout:g} s"))
    else:
        rows.append(("Singular over Q, h a variable (engine `singular`)", "-", "-",
                     "not installed"))
    try:
        with time_limit(flint_timeout):
            start = time.perf_counter()
            fl = mechanism_projection(RPR3, NAME, over="field", engine="flint")
            t = time.perf_counter() - start
        rows.append(("flint (homogenised Buchberger)", f"{t:.1f} s", f"{t / t_ms:.2f}x",
                     "same basis as msolve's: " + ("yes" if fl.int_polys == el.int_polys
                                                    else "NO")))
    except EliminationTimeout:
        rows.append(("flint (homogenised Buchberger)", f"> {flint_timeout:g} s",
                     f"> {flint_timeout / t_ms:.1f}x",
                     f"stopped by the elimination timeout ({flint_timeout:g} s)"))
    lines = ["| engine | time | vs msolve | result |", "|---|---:|---:|---|"]
    lines += [f"| {a} | {b} | {c} | {d} |" for a, b, c, d in rows]
    norm = (max(sum(m) for m in P.norm), len(P.norm), len(P.norm_factors))
    return "\n".join(lines), fp, P, norm


def sections(P) -> str:
    """The section at rho1 = 14.98: two routes, and the exact points on grid lines."""
    start = time.perf_counter()
    sec = singular_section(RPR3, "rho1", RHO1, cache=None)
    t_el = time.perf_counter() - start
    start = time.perf_counter()
    sub = P.restrict({"rho1": RHO1})
    t_sub = time.perf_counter() - start
    assert sub.int_poly == sec.polynomial.int_poly, "the two routes disagree"
    lines_a = grid("0.25", 35, "0.25")
    start = time.perf_counter()
    pts = sec.point_array("rho2", lines_a)
    t_pts = time.perf_counter() - start
    poly = sec.polynomial
    rows = [
        ("section by elimination, rho1 fixed (msolve/flint auto)", f"{t_el:.2f} s", "1.0x",
         f"degree {poly.degree}, {poly.terms} terms, irreducible: {poly.irreducible}; "
         f"norm degree {max(sum(m) for m in poly.norm)}, {len(poly.norm)} terms"),
        ("section by substitution into the full P (P at hand)", f"{t_sub:.3f} s",
         f"{t_sub / t_el:.3f}x", "the same polynomial (checked)"),
        (f"exact curve points on {len(lines_a)} lines rho2 = const", f"{t_pts:.2f} s",
         f"{t_pts / t_el:.2f}x", f"{len(pts)} points, {t_pts / len(lines_a) * 1e3:.1f} ms a "
                                 "line (norm of degree 48, 128-bit balls)"),
    ]
    lines = ["| task | time | vs elimination | result |", "|---|---:|---:|---|"]
    lines += [f"| {a} | {b} | {c} | {d} |" for a, b, c, d in rows]
    return "\n".join(lines)


def counts(step: str, sample: int) -> str:
    """Exact counts on a grid; the sympy univariate and the certified solver on a sample."""
    start = time.perf_counter()
    real_mode_count(RPR3, (RHO1, "15.38", "12"))  # builds the symbolic sextic once
    t_sextic = time.perf_counter() - start
    ga = gb = grid(step, 35, step)  # the figure's grid (docs/_static/rpr3_section.png)
    mc = count_real_modes(RPR3, "rho1", RHO1, ga, gb)
    idx = mc.sample(sample)
    start = time.perf_counter()
    uni = [len(dkp_univariate(RPR3, mc.rho(i, j)).real_roots()) for i, j in idx]
    t_uni = time.perf_counter() - start
    solvers.dkp_solutions(RPR3, [14.98, 15.38, 12.0])  # warm up
    check = mc.check(idx)
    assert uni == check.exact, "the sympy univariate disagrees with the exact count"
    n = len(idx)
    base = check.seconds / n
    table = mc.table()
    rows = [
        (f"certified solver (`solvers.dkp_solutions`, Krawczyk), {n} sampled points",
         f"{check.seconds:.1f} s", f"{base * 1e3:.0f} ms", "1x (baseline)",
         f"same count at every point, all proved: {'yes' if check.ok else 'NO'}"),
        (f"sympy univariate per point (`dkp_univariate(...).real_roots()`), {n} points",
         f"{t_uni:.1f} s", f"{t_uni / n * 1e3:.0f} ms", f"{base / (t_uni / n):.1f}x faster",
         "same count at every point"),
        (f"exact count, sextic specialised (`count_real_modes`), {mc.counts.size} points",
         f"{mc.seconds:.1f} s", f"{mc.seconds_per_point * 1e3:.2f} ms",
         f"{base / mc.seconds_per_point:.0f}x faster",
         "grid points with 0/2/4/6 modes: " + "/".join(str(table.get(k, 0))
                                                      for k in (0, 2, 4, 6))),
    ]
    lines = [f"Grid ρ2, ρ3 ∈ [{step}, 35] mm, step {step} mm ({mc.counts.size} points, the "
             f"figure's), at ρ1 = {RHO1} mm; the symbolic "
             f"sextic (once per mechanism) took {t_sextic:.1f} s.", "",
             "| count | total | per point | vs certified solver | result |",
             "|---|---:|---:|---:|---|"]
    lines += [f"| {a} | {b} | {c} | {d} | {e} |" for a, b, c, d, e in rows]
    return "\n".join(lines)


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--flint-timeout", type=float, default=300.0,
                        help="stop flint's elimination after this many seconds (default 300)")
    parser.add_argument("--singular-timeout", type=float, default=1200.0,
                        help="stop a Singular run after this many seconds (default 1200)")
    parser.add_argument("--step", default="0.25",
                        help="grid step of the counts (mm; default 0.25, the figure's grid)")
    parser.add_argument("--sample", type=int, default=30,
                        help="grid points for the certified solver and the sympy univariate")
    parser.add_argument("--write", action="store_true",
                        help="replace the section of docs/benchmarks.md")
    args = parser.parse_args(argv)
    elim_table, fp, P, norm = eliminations(args.flint_timeout, args.singular_timeout)
    print(elim_table)
    section_table = sections(P)
    print(section_table)
    count_table = counts(args.step, args.sample)
    print(count_table)
    if args.write:
        today = datetime.date.today().isoformat()
        write_section("## The 3-RPR's singular curves", f"""
Measured by `python3 benchmarks/bench_rpr3.py --write` ({today}; one run each; ratios against
the first row of each table, measured in the same run; 2 cores shared with other work, so
wall times vary by tens of percent).

The joint-singularity projection over ℚ(h) (`eliminate joint-singularity --robot 3rpr`): the
pose eliminated from `(F, c² + s² − 1, det A, minpoly(h))`, `(ρ1, ρ2, ρ3, h)` kept. Its
generator besides the minimal polynomial is `P = P0 + h P1` of degree {P.degree} in the joints,
{P.terms} terms, irreducible over ℚ(h) (Trager: its norm, degree {norm[0]}, {norm[1]} terms, is
irreducible over ℚ: {norm[2]} factor).

{elim_table}

The section at ρ1 = {RHO1} mm (`singular_section`):

{section_table}

The number of real assembly modes (`count_real_modes` and `ModeCount.check`):

{count_table}
""")


if __name__ == "__main__":
    main()
