"""The ``reproduce`` pipeline: the paper's results in one folder.

Each stage is a function ``stage(out_dir, context) -> list[str]`` (the files it wrote),
named ``"module:function"`` in :data:`STAGES`; later parts of the toolkit (eliminations,
certificates, generated code, figures) append theirs.  ``context`` carries ``samples``,
``summary`` (a list of text blocks printed at the end), and what earlier stages left
(``table2_rows``, ``trajectory_results``); a stage may add a JSON-able entry under its own key
(``eliminations``, ``certificates``, ``codegen``, ``figures``) to be copied into report.json.
``report.json`` records the inputs, versions, command line and every file written.

Examples
--------
>>> import tempfile, pathlib
>>> rows = table2_rows(samples=201)
>>> rows[0]["trajectory"], rows[0]["axis"], rows[0]["paper_max_mm"]
('T1', 'x', 1.7)
"""

from __future__ import annotations

import csv
import importlib
import json
import platform
import sys
import time
from collections.abc import Callable
from pathlib import Path

from . import __version__
from .errors import PAPER_MODEL, PAPER_SCALE, trajectory_errors
from .exceptions import InputError
from .limits import check_samples
from .model import ORTHOGLIDE, Orthoglide
from .paper import TABLE2, table2_tolerance, table2_value
from .trajectory import joint_motion, paper_trajectories

__all__ = ["DEFAULT_SAMPLES", "TABLE2_COLUMNS", "table2_rows", "within_rounding", "format_table2",
           "reproduce",
           "STAGES", "versions"]

#: Samples per trajectory for Table 2: max and time-average converge to < 1e-5 mm here
#: (see docs/reproducing.md for the convergence table).
DEFAULT_SAMPLES = 2001
TABLE2_COLUMNS = ("trajectory", "axis", "max_mm", "mean_mm", "paper_max_mm", "paper_mean_mm")

Stage = Callable[[Path, dict], list[str]]


def versions() -> dict[str, str]:
    """Versions of the toolkit and of the libraries that compute its results.

    Examples
    --------
    >>> sorted(versions())[:3]
    ['matplotlib', 'numpy', 'orthoglide-cas']
    """
    import flint
    import matplotlib
    import numpy
    import sympy

    return {
        "orthoglide-cas": __version__,
        "python": platform.python_version(),
        "sympy": sympy.__version__,
        "python-flint": flint.__version__,
        "numpy": numpy.__version__,
        "matplotlib": matplotlib.__version__,
    }


def table2_rows(samples: int = DEFAULT_SAMPLES, results: dict | None = None,
                robot: Orthoglide = ORTHOGLIDE) -> list[dict]:
    """Table 2 recomputed, one row per trajectory and axis, beside the paper's values.

    Parameters
    ----------
    samples : int
        Uniform samples per trajectory.
    results : dict, optional
        Filled with the :class:`~orthoglide_cas.errors.TrajectoryErrors` per trajectory.
    robot : Orthoglide
        The robot the trajectories run on (default the paper's prototype).
    """
    rows = []
    for name, traj in paper_trajectories().items():
        res = trajectory_errors(joint_motion(traj, samples=samples, robot=robot))
        if results is not None:
            results[name] = res
        for i, axis in enumerate("xyz"):
            pmax, pmean = TABLE2[name][axis]
            rows.append({
                "trajectory": name,
                "axis": axis,
                "max_mm": res.max_mm[i],
                "mean_mm": res.mean_mm[i],
                "paper_max_mm": table2_value(pmax),
                "paper_mean_mm": table2_value(pmean),
                "max_tolerance_mm": table2_tolerance(pmax),
                "mean_tolerance_mm": table2_tolerance(pmean),
            })
    return rows


def within_rounding(row: dict) -> tuple[bool, bool]:
    """Whether a Table 2 row's max and mean agree with the paper within its printed rounding.

    Examples
    --------
    >>> within_rounding({"max_mm": 1.75, "paper_max_mm": 1.7, "max_tolerance_mm": 0.06,
    ...                  "mean_mm": 0.3, "paper_mean_mm": 0.26, "mean_tolerance_mm": 0.006})
    (True, False)
    """
    return (abs(row["max_mm"] - row["paper_max_mm"]) <= row["max_tolerance_mm"],
            abs(row["mean_mm"] - row["paper_mean_mm"]) <= row["mean_tolerance_mm"])


def format_table2(rows: list[dict]) -> str:
    """Markdown table: ours beside the paper's, with the difference and the verdict.

    Examples
    --------
    >>> print(format_table2(table2_rows(samples=201))[:60])
    | trajectory | axis | max (mm) | paper max | mean (mm) | pap
    """
    head = ("| trajectory | axis | max (mm) | paper max | mean (mm) | paper mean | "
            "within rounding |")
    lines = [head, "|---|---|---:|---:|---:|---:|:---:|"]
    for r in rows:
        ok = all(within_rounding(r))
        lines.append(
            f"| {r['trajectory']} | {r['axis']} | {r['max_mm']:.3f} | {r['paper_max_mm']:.2f} "
            f"| {r['mean_mm']:.3f} | {r['paper_mean_mm']:.2f} | {'yes' if ok else 'NO'} |"
        )
    return "\n".join(lines)


def _json_number(q) -> int | float:
    """An exact rational for report.json: an int when integral, else the nearest float."""
    return int(q) if q.is_Integer else float(q)


def _stage_table2(out: Path, context: dict) -> list[str]:
    results: dict = {}
    rows = table2_rows(context.get("samples", DEFAULT_SAMPLES), results)
    context["table2_rows"] = rows
    context["trajectory_results"] = results
    with open(out / "table2.csv", "w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=TABLE2_COLUMNS, extrasaction="ignore")
        writer.writeheader()
        for r in rows:
            writer.writerow({k: (f"{r[k]:.6f}" if isinstance(r[k], float) else r[k])
                             for k in TABLE2_COLUMNS})
    md = [
        "# Table 2: maximum and mean absolute Cartesian errors",
        "",
        f"Eq. 15 along T1…T5, {context.get('samples', DEFAULT_SAMPLES)} uniform samples in t, "
        f"k = {PAPER_MODEL.k}; values are {PAPER_SCALE:g} × Eq. 15's output (the paper's "
        "convention), in mm. 'mean' is the time average of |ΔX|.",
        "",
        format_table2(rows),
        "",
    ]
    (out / "table2.md").write_text("\n".join(md))
    context["summary"].append(format_table2(rows))
    return ["table2.csv", "table2.md"]


#: The stages of ``reproduce``, in order, as ``"module:function"``.  Later issues append theirs.
STAGES: list[str] = ["orthoglide_cas.report:_stage_table2",
                     "orthoglide_cas.plotting:stage_figures",
                     "orthoglide_cas.codegen._stage:stage_codegen",
                     "orthoglide_cas.projections:stage_eliminations",
                     "orthoglide_cas._certify_stage:stage_certificates",
                     # keep the report.md writer LAST: it assembles what the others wrote
                     "orthoglide_cas._report_md:stage_report_md"]


def _load(entry: str) -> Stage:
    module, func = entry.split(":")
    return getattr(importlib.import_module(module), func)


def reproduce(out: str | Path = "results", samples: int = DEFAULT_SAMPLES,
              argv: list[str] | None = None, stages=None, echo=print,
              options: dict | None = None) -> dict:
    """Run every stage into ``out`` and write ``report.json``; returns the report.

    ``options`` are copied into the stages' context (e.g. ``{"figure_format": "svg"}``).
    ``samples`` is at most :data:`~orthoglide_cas.limits.MAX_SAMPLES`.

    Raises
    ------
    InputError
        ``samples`` out of range, or ``out`` cannot be a folder (an existing file, a path
        through a file, an unwritable place); checked before any computation.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     rep = reproduce(d, samples=201, echo=lambda *a: None, stages=STAGES[:1])
    ...     sorted(rep["files"])[:2]
    ['report.json', 'table2.csv']
    """
    samples = check_samples(samples)
    out = Path(out)
    try:
        out.mkdir(parents=True, exist_ok=True)
        probe = out / ".orthoglide-cas-write-test"
        probe.write_text("")
        probe.unlink()
    except OSError as exc:
        raise InputError(f"cannot write into {str(out)!r}: {exc.strerror or exc}") from None
    context: dict = {**(options or {}), "samples": samples, "summary": []}
    files: list[str] = []
    timings: dict[str, float] = {}
    from tqdm import tqdm

    # A bar over the stages on a terminal; ``disable=None`` hides it where stderr is not a tty.
    for entry in tqdm(stages if stages is not None else STAGES, desc="reproduce", unit="stage",
                      disable=None, leave=False):
        start = time.perf_counter()
        files += _load(entry)(out, context)
        timings[entry.split(":")[1].lstrip("_")] = round(time.perf_counter() - start, 4)
    report = {
        "command": argv if argv is not None else sys.argv,
        "inputs": {
            "samples": samples,
            "k": list(PAPER_MODEL.k),
            "scale": PAPER_SCALE,
            "leg_length_mm": _json_number(ORTHOGLIDE.l),
            "trajectories": {n: {"center": list(t.center), "radius": t.radius,
                                 "duration": t.duration, "plane": t.plane}
                             for n, t in paper_trajectories().items()},
        },
        "versions": versions(),
        "timings_s": timings,
        "files": files + ["report.json"],
        "table2": context.get("table2_rows", []),
        "trajectories": {n: r.as_dict() for n, r in context.get("trajectory_results", {}).items()},
    }
    for key in ("eliminations", "certificates", "codegen", "figures"):
        if key in context:
            report[key] = context[key]
    (out / "report.json").write_text(json.dumps(report, indent=2))
    for block in context["summary"]:
        echo(block)
    echo(f"\nwrote {len(report['files'])} files to {out}/")
    return report
