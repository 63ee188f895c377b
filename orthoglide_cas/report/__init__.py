"""The ``reproduce`` pipeline: the paper's results in one folder.

Each stage is a function ``stage(out_dir, context) -> list[str]`` (the files it wrote), in
order in :data:`STAGES`: Table 2, Table 1, the figures, the generated code, the eliminations,
the certificates, Table 2's certified brackets and report.md.  ``context`` carries ``samples``,
``summary`` (a list of text blocks printed at the end), and what earlier stages left
(``table2_rows``, ``trajectory_results``); a stage may add a JSON-able entry under its own key
(``table2_agreement``, ``table1``, ``eliminations``, ``certificates``, ``codegen``,
``figures``) to be copied into report.json.  ``report.json`` records the inputs, versions,
command line and every file written.

The package's parts (the public names of the first three are re-exported here):

* ``report._table2``: Table 2 beside the paper, compared by the rounding rule of
  :func:`orthoglide_cas.base.paper.check_entry` (:data:`TABLE2_RULE`); its stages
  ``_stage_table2`` (``table2.csv``, ``table2.md``, ``table2_rounding.csv``) and
  ``_stage_table2_brackets`` (after the certificates): Table 2 again, with the certified
  brackets, the rule applied to the whole bracket; an entry that straddles a rounding
  boundary is certified again at a finer width;
* ``report._table1``: ``_stage_table1``, Eq. 13 against Table 1, the constants fitted to
  Table 1's statistics, Table 2 under them, and the paper's conclusion against the
  singularity margins (``table1.md``, ``table1.csv``, ``table2_fitted.csv``,
  ``conclusion.md``; :func:`table1_analysis`);
* ``report._conclusion``: the singularity margins and the paper's conclusion
  (:func:`singularity_margins`, :func:`conclusion_rows`, :func:`conclusion_verdict`,
  :func:`format_conclusion`);
* ``report._markdown``: ``stage_report_md``, the last stage (in :data:`STAGES`, not
  re-exported): ``report.md``, what the others wrote, read top to bottom; the inputs'
  headings demoted under its sections by :func:`demote_headings` (re-exported).

The other stages live in modules of their own: :mod:`orthoglide_cas.report.figures_stage`
(the figures, drawn by :mod:`orthoglide_cas.plotting`), :mod:`orthoglide_cas.report.codegen_stage`
(the generated code), :mod:`orthoglide_cas.report.certify_stage` (the certificates) and
:func:`orthoglide_cas.path.projections.stage_eliminations` (the eliminations).
:func:`versions` is :func:`orthoglide_cas.base.provenance.versions`, re-exported.

Examples
--------
>>> import tempfile, pathlib
>>> rows = table2_rows(samples=201)
>>> rows[0]["trajectory"], rows[0]["axis"], rows[0]["paper_max_mm"]
('T1', 'x', 1.7)
"""

from __future__ import annotations

import json
import sys
import time
from collections.abc import Callable, Sequence
from pathlib import Path

from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.base.limits import check_samples
from orthoglide_cas.base.provenance import versions
from orthoglide_cas.errors import PAPER_MODEL, PAPER_SCALE
from orthoglide_cas.mechanisms.orthoglide import PROTOTYPE
from orthoglide_cas.path.projections import stage_eliminations
from orthoglide_cas.path.trajectory import paper_trajectories
from orthoglide_cas.report._conclusion import (
    conclusion_rows,
    conclusion_verdict,
    format_conclusion,
    singularity_margins,
)
from orthoglide_cas.report._markdown import demote_headings, stage_report_md
from orthoglide_cas.report._table1 import _stage_table1 as _stage_table1
from orthoglide_cas.report._table1 import (
    fitted_table2_rows,
    format_constant,
    format_fit_residuals,
    format_statistics_fit,
    format_table1_comparison,
    format_table2_fitted,
    table1_analysis,
    table1_comparison,
    table1_ratio_ranges,
)
from orthoglide_cas.report._table2 import (
    DEFAULT_SAMPLES,
    TABLE2_COLUMNS,
    TABLE2_RULE,
    format_table2,
    table2_agreement,
    table2_headline,
    table2_rows,
    within_rounding,
)
from orthoglide_cas.report._table2 import FINEST_WIDTH as FINEST_WIDTH
from orthoglide_cas.report._table2 import _stage_table2 as _stage_table2
from orthoglide_cas.report._table2 import _stage_table2_brackets as _stage_table2_brackets
from orthoglide_cas.report.certify_stage import stage_certificates
from orthoglide_cas.report.codegen_stage import stage_codegen
from orthoglide_cas.report.figures_stage import stage_figures

__all__ = ["DEFAULT_SAMPLES", "TABLE2_COLUMNS", "TABLE2_RULE", "table2_rows", "within_rounding",
           "table2_agreement", "table2_headline", "format_table2",
           "table1_comparison", "table1_ratio_ranges", "format_table1_comparison",
           "format_constant", "format_statistics_fit", "format_fit_residuals", "fitted_table2_rows",
           "format_table2_fitted", "singularity_margins", "conclusion_rows",
           "conclusion_verdict", "format_conclusion", "table1_analysis",
           "reproduce", "STAGES", "versions", "demote_headings"]

Stage = Callable[[Path, dict], list[str]]


def _json_number(q) -> int | float:
    """An exact rational for report.json: an int when integral, else the nearest float."""
    return int(q) if q.is_Integer else float(q)


#: The stages of ``reproduce``, in order: functions ``stage(out_dir, context) -> list[str]``.
STAGES: tuple[Stage, ...] = (
    _stage_table2,
    _stage_table1,
    stage_figures,
    stage_codegen,
    stage_eliminations,
    stage_certificates,
    _stage_table2_brackets,
    stage_report_md,  # keep the report.md writer LAST: it assembles what the others wrote
)


def reproduce(out: str | Path = "results", samples: int = DEFAULT_SAMPLES,
              argv: list[str] | None = None, stages: Sequence[Stage] | None = None, echo=print,
              options: dict | None = None) -> dict:
    """Run every stage into ``out`` and write ``report.json``; returns the report.

    ``options`` are copied into the stages' context (e.g. ``{"figure_format": "svg"}``).
    ``samples`` is at most :data:`~orthoglide_cas.base.limits.MAX_SAMPLES`.

    Parameters
    ----------
    out : str or Path, optional
        The folder the files go into (created).
    samples : int, optional
        Uniform samples per trajectory.
    argv : list of str, optional
        The command line recorded in the report (default :data:`sys.argv`).
    stages : sequence of callable, optional
        The stages to run, in order (default all of :data:`STAGES`; a subset such as
        ``STAGES[:1]``, or any function ``stage(out_dir, context) -> list[str]``).
    echo : callable, optional
        Called with each stage's summary text and the final line (default :func:`print`).
    options : dict, optional
        Copied into the stages' context.

    Returns
    -------
    dict
        The report written to ``out/report.json``: ``command``, ``inputs``, ``versions``,
        ``timings_s`` (s per stage), ``files`` (written, relative to ``out``), ``table2``,
        ``trajectories`` and the stages' own sections.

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
    for stage in tqdm(stages if stages is not None else STAGES, desc="reproduce", unit="stage",
                      disable=None, leave=False):
        start = time.perf_counter()
        files += stage(out, context)
        timings[stage.__name__.lstrip("_")] = round(time.perf_counter() - start, 4)
    report = {
        "command": argv if argv is not None else sys.argv,
        "inputs": {
            "samples": samples,
            "k": list(PAPER_MODEL.k),
            "scale": PAPER_SCALE,
            "leg_length_mm": _json_number(PROTOTYPE.l),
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
    for key in ("table2_agreement", "table2_refined", "table1", "eliminations", "certificates",
                "codegen", "figures"):
        if key in context:
            report[key] = context[key]
    (out / "report.json").write_text(json.dumps(report, indent=2))
    for block in context["summary"]:
        echo(block)
    echo(f"\nwrote {len(report['files'])} files to {out}/")
    return report
