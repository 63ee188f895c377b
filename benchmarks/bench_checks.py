"""Cost of the exact checks of issue 20: msolve's answer checked before use, and a cache hit's
check (membership and minimality), against the unchecked runs measured in the same run.

For each system routed to msolve (the general systems of
``orthoglide_cas.algebra.elimination.systems`` and the 3-RPR's serial-singularity projection over
ℚ):

* ``msolve`` — ``msolve.run`` alone: the multi-modular answer, unchecked (the baseline);
* ``check`` — :func:`orthoglide_cas.algebra.elimination.check_result` on that answer (the grevlex
  Gröbner basis of the system by python-flint, each generator reduced by it, a single
  generator's quotients by its factors too), in a fresh process state (its in-memory basis
  cache cleared);
* ``checked`` — ``eliminate(engine="msolve")``, the checked run (msolve + check);
* ``hit`` — a cache hit (read, validate, check) and ``hit / checked``.

Medians of ``--repeat`` runs.  ``--write`` replaces the section of docs/benchmarks.md.

    python3 benchmarks/bench_checks.py [--write] [--repeat N]
"""

from __future__ import annotations

import argparse
import os
import platform
import tempfile

import _common

from orthoglide_cas.algebra.cache import Cache
from orthoglide_cas.algebra.elimination import check_result, eliminate, msolve, to_int_polys
from orthoglide_cas.algebra.elimination._inputs import _internal
from orthoglide_cas.algebra.elimination._verify import _grevlex_basis
from orthoglide_cas.algebra.elimination.systems import SYSTEMS

HEADING = "## Exact checks of engine answers and cache hits (issue 20)"


def _rpr3_serial():
    from types import SimpleNamespace

    from orthoglide_cas.mechanisms import RPR3

    det = RPR3.det_B_symbolic
    polys = [RPR3.over_q(e) for e in (*RPR3.constraints, *RPR3.relations, det)]
    polys += list(RPR3.minimal_polynomials)
    return SimpleNamespace(polys=polys, eliminate=(*RPR3.joints, *RPR3.algebraic_params),
                           keep=tuple(RPR3.pose))


CASES = {"katsura-5": SYSTEMS["katsura-5"], "cyclic-5": SYSTEMS["cyclic-5"],
         "3-RPR joint singularity": SYSTEMS["3-RPR"], "delta-pose": SYSTEMS["delta-pose"],
         "3-RPR serial-singularity (over Q)": _rpr3_serial}


def measure(name: str, repeat: int) -> dict:
    system = CASES[name]()
    gens = (*system.eliminate, *system.keep)
    ints = to_int_polys(list(system.polys), gens)
    names = _internal(len(gens))
    n_elim = len(system.eliminate)
    t_msolve, (basis, _meth) = _common.timed(
        lambda: msolve.run(ints, names, n_elim), repeat)

    def check():
        _grevlex_basis.cache_clear()
        return check_result(basis, ints, names, n_elim)

    t_check, (problem, checked) = _common.timed(check, repeat)

    def run_checked():
        _grevlex_basis.cache_clear()
        return eliminate(system.polys, system.eliminate, system.keep, engine="msolve")

    t_checked, res = _common.timed(run_checked, repeat)
    with tempfile.TemporaryDirectory() as d:
        cache = Cache(d)
        eliminate(system.polys, system.eliminate, system.keep, engine="msolve", cache=cache)

        def hit():
            _grevlex_basis.cache_clear()
            return eliminate(system.polys, system.eliminate, system.keep, engine="msolve",
                             cache=cache)

        t_hit, again = _common.timed(hit, repeat)
    return {"name": name, "msolve": t_msolve, "check": t_check, "checked": t_checked,
            "hit": t_hit, "status": checked if problem is None else f"FAILED: {problem}",
            "cached": again.cached, "same": res.int_polys == again.int_polys}


def table(rows) -> str:
    out = ["| system | msolve alone (s) | check (s) | checked run (s) | checked / msolve | "
           "what is established | cache hit (s) | hit / checked run |",
           "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        hit = f"{r['hit']:.3f}" + ("" if r["cached"] else " (recomputed)")
        out.append(f"| {r['name']} | {r['msolve']:.3f} | {r['check']:.3f} | {r['checked']:.3f} "
                   f"| {r['checked'] / r['msolve']:.2f} | {r['status']} | {hit} | "
                   f"{r['hit'] / r['checked']:.2f} |")
    return "\n".join(out)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--write", action="store_true", help="update docs/benchmarks.md")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--only", nargs="*", choices=sorted(CASES), default=None)
    args = parser.parse_args()
    if msolve.executable() is None:
        raise SystemExit("msolve is not installed: nothing to check")
    rows = [measure(n, args.repeat) for n in (args.only or CASES)]
    body = table(rows)
    print(body)
    if args.write:
        note = (f"Measured by `python3 benchmarks/bench_checks.py --write` (median of "
                f"{args.repeat}; {platform.processor() or platform.machine()}, "
                f"{os.cpu_count()} cores, msolve {msolve.version()}).  *msolve alone* is the "
                "unchecked multi-modular answer (what was returned, cached and used in "
                "decisions before issue 20); *check* is `check_result` on it (python-flint "
                "grevlex basis of the system, membership of every generator, minimality of a "
                "single one) from a cold in-memory basis cache; *checked run* is "
                "`eliminate(engine=\"msolve\")`, which is what every msolve answer now costs. "
                "*cache hit* reads, validates and checks a stored entry (the same check).  "
                "Ratios are against the unchecked run measured in the same run. delta-pose "
                "and katsura/cyclic-5 are checked completely (`proven`); `auto` sends "
                "delta-pose and cyclic-5 to flint (norm route, quick Buchberger) and never "
                "pays this check there. The machine is shared: repeated runs vary by up to 2x.")
        _common.write_section(HEADING, note + "\n\n" + body)


if __name__ == "__main__":
    main()
