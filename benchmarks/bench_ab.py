"""Same-run A/B: this tree's benchmarks against another revision's, row by row.

Each benchmark script prints a Markdown table (``| task | time | ... |``). This runs every
script named on the command line in the other revision (extracted with ``git archive``, so the
checkout is untouched) and in this tree, alternating A B, B A, … (from one script to the next
as well) so that a slow spell of the machine falls on both, and prints each row's median
time in both and the ratio this/base.
With ``--write`` the table replaces the "A/B" section of docs/benchmarks.md.

    python3 benchmarks/bench_ab.py --base 23b470a bench_core.py bench_certify.py \
        "bench_map.py --step 10 --repeats 1"
"""

from __future__ import annotations

import argparse
import os
import re
import shlex
import statistics
import subprocess
import sys
import tarfile
import tempfile
import time
from pathlib import Path

import _common

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
#: A table cell holding a time: a number and its unit.
TIME = re.compile(r"^\s*([0-9.]+(?:e[-+]?\d+)?)\s*(ns|µs|us|ms|s)(?:/[\w ]+)?\s*$")
SCALE = {"ns": 1e-9, "µs": 1e-6, "us": 1e-6, "ms": 1e-3, "s": 1.0}


def extract(rev: str, into: Path) -> Path:
    """The tree of ``rev`` written under ``into`` (``git archive``: no checkout changes)."""
    archive = into / "tree.tar"
    with archive.open("wb") as out:
        subprocess.run(["git", "-C", str(ROOT), "archive", rev], stdout=out, check=True)
    with tarfile.open(archive) as tar:
        tar.extractall(into / "tree", filter="data")
    return into / "tree"


#: A header cell that says its column holds seconds: "... (s)", "s per map", "s".
SECONDS_HEADER = re.compile(r"\(s\)|^s\b")
NUMBER = re.compile(r"^\s*([0-9.]+(?:e[-+]?\d+)?)\s*$")


def rows(table: str) -> dict[str, float]:
    """``{task: seconds}`` for the rows of Markdown tables whose second cell is a time: a
    number with its unit, or a bare number under a header that says seconds."""
    out, seconds = {}, False
    for line in table.splitlines():
        if not line.lstrip().startswith("|"):
            seconds = False  # a table ended
            continue
        cells = [c.strip().strip("*").strip() for c in line.strip().strip("|").split("|")]
        if len(cells) < 2 or set(cells[1]) <= set("-: "):
            continue
        if SECONDS_HEADER.search(cells[1]):
            seconds = True
            continue
        m, bare = TIME.match(cells[1]), NUMBER.match(cells[1])
        if m:
            out[cells[0]] = float(m.group(1)) * SCALE[m.group(2)]
        elif bare and seconds:
            out[cells[0]] = float(bare.group(1))
    return out


def run(tree: Path, script: str) -> dict[str, float]:
    """One run of ``benchmarks/<script>`` in ``tree`` (``script`` may carry its options:
    ``"bench_map.py --step 10"``), its rows."""
    env = {**os.environ, "PYTHONPATH": str(tree), "MPLBACKEND": "Agg"}
    name, *options = shlex.split(script)
    proc = subprocess.run([sys.executable, str(tree / "benchmarks" / name), *options], cwd=tree,
                          env=env, capture_output=True, text=True, check=True)
    return rows(proc.stdout)


def main() -> str:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--base", required=True, help="the revision to compare with")
    parser.add_argument("--rounds", type=int, default=2, help="A B B A rounds (default 2)")
    parser.add_argument("--write", action="store_true", help="update docs/benchmarks.md")
    parser.add_argument("scripts", nargs="+")
    args = parser.parse_args()
    lines = [f"| benchmark | task | base `{args.base}` | this tree | this / base |",
             "|---|---|---:|---:|---:|"]
    with tempfile.TemporaryDirectory() as tmp:
        base = extract(args.base, Path(tmp))
        for j, script in enumerate(args.scripts):
            times: dict[str, dict[str, list[float]]] = {"base": {}, "this": {}}
            for k in range(args.rounds):
                order = [("base", base), ("this", ROOT)]
                # A B, then B A (and the first of each script alternates too)
                for name, tree in (order if (k + j) % 2 == 0 else order[::-1]):
                    for task, t in run(tree, script).items():
                        times[name].setdefault(task, []).append(t)
            for task, ts in times["this"].items():
                if task not in times["base"]:
                    continue
                a, b = statistics.median(times["base"][task]), statistics.median(ts)
                lines.append(f"| `{script}` | {task} | {a:.4g} s | {b:.4g} s | {b / a:.2f} |")
    table = "\n".join(lines)
    if args.write:
        _common.write_section(
            "## A/B: the layered package against the flat one",
            f"Measured by `python3 benchmarks/bench_ab.py --base {args.base} --rounds "
            f"{args.rounds} {shlex.join(args.scripts)} --write` ({time.strftime('%Y-%m-%d')}; "
            f"medians of {args.rounds} runs each, alternating A B, B A in one session)."
            f"\n\n{table}\n")
    return table


if __name__ == "__main__":
    print(main())
