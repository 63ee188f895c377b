"""The ``reproduce`` stage of the certification: ``certificates.json`` and Table 2 with
certified bounds (``table2_certified.csv`` / ``.md``).

To keep ``reproduce`` within seconds it certifies at :data:`REPRODUCE_WIDTH` (relative width
of the maxima and means) with :data:`REPRODUCE_SAMPLES` point samples; ``orthoglide-cas certify
--trajectory Ti`` proves the default width 1e-6.  Both are recorded in certificates.json.
"""

from __future__ import annotations

import csv
from pathlib import Path

__all__ = ["REPRODUCE_WIDTH", "REPRODUCE_SAMPLES", "CERTIFIED_COLUMNS", "certified_rows",
           "stage_certificates"]

REPRODUCE_WIDTH = 1e-4
REPRODUCE_SAMPLES = 51
CERTIFIED_COLUMNS = ("trajectory", "axis", "max_mm", "max_lower_mm", "max_upper_mm",
                     "mean_mm", "mean_lower_mm", "mean_upper_mm", "paper_max_mm",
                     "paper_mean_mm", "paper_max_verdict", "paper_mean_verdict",
                     "max_relative_difference", "mean_relative_difference",
                     "paper_max_consistent", "paper_mean_consistent")


def certified_rows(certificates: dict, table2_rows: list[dict] | None = None) -> list[dict]:
    """One row per trajectory and axis: certified bounds beside the numeric and paper values.

    ``paper_*_verdict`` is the comparison rule of the report
    (:func:`orthoglide_cas.base.paper.check_entry` on the bracket): ``yes`` when both ends, rounded
    half-even to the entry's significant decimals, equal the entry, ``no`` when they do not,
    ``straddles`` when they round differently (undecided at this width), ``unproved`` when the
    bound is not proved.  ``*_relative_difference`` is (value − entry) / entry, the value
    being the sampled one where ``table2_rows`` are given, else the bracket's midpoint.
    ``paper_*_consistent`` is only a closeness test, weaker than the rule: the bracket meets
    the entry ± (half a unit of its last significant decimal + 20 %)
    (:func:`orthoglide_cas.base.paper.table2_tolerance`).

    Parameters
    ----------
    certificates : dict
        Trajectory name → :class:`~orthoglide_cas.certify.TrajectoryCertificate`.
    table2_rows : list of dict, optional
        :func:`orthoglide_cas.report.table2_rows`, for the sampled values beside the bounds.

    Returns
    -------
    list of dict
        One row per trajectory and axis, the keys of :data:`CERTIFIED_COLUMNS`.

    Examples
    --------
    >>> from orthoglide_cas.certify import certify_trajectory
    >>> cert = certify_trajectory("T3", width=1e-3, samples=3)
    >>> rows = certified_rows({"T3": cert})
    >>> rows[0]["axis"], rows[0]["paper_max_verdict"], rows[0]["paper_max_consistent"]
    ('x', 'yes', True)
    >>> rows[2]["paper_max"], f'{rows[2]["max_relative_difference"]:+.3f}'  # z: 0.161 mm
    ('0.20', '-0.193')
    """
    from orthoglide_cas.base.paper import TABLE2, check_entry, table2_tolerance, table2_value

    numeric = {(r["trajectory"], r["axis"]): r for r in (table2_rows or [])}
    rows = []
    for name, cert in certificates.items():
        mx, mean = cert.claim("max_abs_error"), cert.claim("mean_abs_error")
        for i, axis in enumerate("xyz"):
            pmax, pmean = TABLE2[name][axis]
            num = numeric.get((name, axis), {})
            row = {
                "trajectory": name, "axis": axis,
                "max_mm": num.get("max_mm"), "mean_mm": num.get("mean_mm"),
                "max_lower_mm": mx.data["lower_mm"][i], "max_upper_mm": mx.data["upper_mm"][i],
                "mean_lower_mm": mean.data["lower_mm"][i],
                "mean_upper_mm": mean.data["upper_mm"][i],
                "paper_max_mm": table2_value(pmax), "paper_mean_mm": table2_value(pmean),
                "paper_max": pmax, "paper_mean": pmean,
            }
            for kind, printed in (("max", pmax), ("mean", pmean)):
                tol = table2_tolerance(printed)
                value = table2_value(printed)
                lo, hi = row[f"{kind}_lower_mm"], row[f"{kind}_upper_mm"]
                proved = (mx if kind == "max" else mean).proved
                row[f"paper_{kind}_consistent"] = bool(proved and lo <= value + tol
                                                       and hi >= value - tol)
                row[f"paper_{kind}_verdict"] = (check_entry((lo, hi), printed).verdict
                                                if proved else "unproved")
                sampled = row[f"{kind}_mm"]
                centre = sampled if sampled is not None else 0.5 * (lo + hi)
                row[f"{kind}_relative_difference"] = (centre - value) / value if value else None
            rows.append(row)
    return rows


_VERDICT = {"yes": "yes", "no": "NO", "straddles": "straddles", "unproved": "unproved"}


def _percent(value) -> str:
    """``-19.3 %``; ``—`` for no value."""
    return "—" if value is None else f"{100.0 * value + 0.0:+.1f} %"


def _fmt(value) -> str:
    if value is None:
        return ""
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        return f"{value:.9f}"
    return str(value)


def stage_certificates(out: Path, context: dict) -> list[str]:
    """Certify T1…T5 (all claims) and write certificates.json and table2_certified.*.

    ``context["certify_width"]`` and ``context["certify_samples"]`` (e.g. from
    ``reproduce(options=...)``) override :data:`REPRODUCE_WIDTH` and :data:`REPRODUCE_SAMPLES`.

    Parameters
    ----------
    out : pathlib.Path
        The output folder of ``reproduce``.
    context : dict
        The run's shared context: read for the options above and the Table 2 stage's results,
        written with ``context["certificates"]`` (the claims and whether all are proved) and a
        line of ``context["summary"]``.

    Returns
    -------
    list of str
        The files written, relative to ``out``.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     context = {"summary": [], "certify_width": 1e-2, "certify_samples": 3}
    ...     files = stage_certificates(Path(d), context)
    >>> files, context["certificates"]["all_proved"]
    (['certificates.json', 'table2_certified.csv', 'table2_certified.md'], True)
    """
    from orthoglide_cas.base.jsonio import dump_json
    from orthoglide_cas.certify import certify_trajectory
    from orthoglide_cas.path.trajectory import paper_trajectories
    from orthoglide_cas.report._table2 import DEFAULT_SAMPLES

    width = float(context.get("certify_width", REPRODUCE_WIDTH))
    samples = int(context.get("certify_samples", REPRODUCE_SAMPLES))
    certs = {name: certify_trajectory(traj, width=width, samples=samples)
             for name, traj in paper_trajectories().items()}
    rows = certified_rows(certs, context.get("table2_rows"))
    payload = {
        "width": width,
        "samples": samples,
        "note": (f"reproduce certifies at relative width {width:g} to stay fast; "
                 "`orthoglide-cas certify --trajectory Ti` (default --width 1e-6) proves the "
                 "same claims at 1e-6."),
        "convention": "bounds in mm = 1e3 x Eq. 15 output (k's of Eq. 13 as exact rationals, "
                      "rates in mm/s, mm/s^2), the paper's Table 2 convention",
        "all_proved": all(c.all_proved for c in certs.values()),
        "trajectories": {name: c.as_dict() for name, c in certs.items()},
        "table2_certified": rows,
    }
    (out / "certificates.json").write_text(dump_json(payload))
    with open(out / "table2_certified.csv", "w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=CERTIFIED_COLUMNS)
        writer.writeheader()
        for r in rows:
            writer.writerow({k: _fmt(r[k]) for k in CERTIFIED_COLUMNS})
    straddling = [f"{r['trajectory']} {r['axis']} {kind}" for r in rows for kind in ("max", "mean")
                  if r[f"paper_{kind}_verdict"] == "straddles"]
    table = [
        f"| trajectory | axis | max (mm, {context.get('samples', DEFAULT_SAMPLES)} samples) "
        "| certified max | paper max | rel. | rounds to it | "
        "certified mean | paper mean | rel. | rounds to it |",
        "|---|---|---:|---|---:|---:|:---:|---|---:|---:|:---:|",
    ]
    for r in rows:
        num = "" if r["max_mm"] is None else f"{r['max_mm']:.4f}"
        cells = [r["trajectory"], r["axis"], num]
        for kind in ("max", "mean"):
            cells += [f"[{r[f'{kind}_lower_mm']:.6f}, {r[f'{kind}_upper_mm']:.6f}]",
                      r[f"paper_{kind}"], _percent(r[f"{kind}_relative_difference"]),
                      _VERDICT[r[f"paper_{kind}_verdict"]]]
        table.append("| " + " | ".join(cells) + " |")
    claims = sum(len(c.claims) for c in certs.values())
    proved = sum(c.proved for cert in certs.values() for c in cert.claims)
    md = [
        "# Table 2 with certified bounds",
        "",
        f"Rigorous (python-flint ball arithmetic) enclosures of max_t |ΔX_i(t)| and of the time "
        f"average of |ΔX_i| over all t in [0, 1] s, relative width {width:g}; values "
        "are 10³ × Eq. 15's output (the paper's convention), in mm. 'rounds to it': the "
        "comparison rule of table2.md applied to the whole bracket: both ends, rounded half "
        "to even to the entry's significant decimals (one for a padded entry such as 1.70), "
        "equal the entry ('yes'), do not ('NO'), or round differently ('straddles': undecided "
        "at this width; table2.md certifies such an entry again at a finer width). 'rel.': "
        "(sampled value − entry) / entry. The CSV's `paper_*_consistent` columns are a "
        "weaker closeness test (the bracket meets the entry ± (half a unit + 20 %)), not "
        "this rule.",
        "",
        *table,
        "",
        f"{proved} of {claims} claims proved (workspace, det(A) ≠ 0, det(B) ≠ 0 for all t, "
        "extrema, means, point and projection certificates); details in certificates.json.",
        *(["", f"Straddling at width {width:g}: {', '.join(straddling)}."] if straddling
          else []),
        "",
    ]
    (out / "table2_certified.md").write_text("\n".join(md))
    context["certificates"] = {
        "width": width, "all_proved": payload["all_proved"],
        "claims": claims, "proved": proved,
        "status": {name: {c.claim: c.status for c in cert.claims} for name, cert in certs.items()},
    }
    context["summary"].append("\n".join(
        [f"Certified bounds (width {width:g}, {proved}/{claims} claims proved):",
         *table]))
    return ["certificates.json", "table2_certified.csv", "table2_certified.md"]
