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
                     "paper_mean_mm", "paper_max_consistent", "paper_mean_consistent")


def certified_rows(certificates: dict, table2_rows: list[dict] | None = None) -> list[dict]:
    """One row per trajectory and axis: certified bounds beside the numeric and paper values.

    ``paper_*_consistent`` says whether the paper's printed value, within its rounding
    (:func:`orthoglide_cas.paper.table2_tolerance`), meets the certified interval.

    Examples
    --------
    >>> from orthoglide_cas.certify import certify_trajectory
    >>> cert = certify_trajectory("T3", width=1e-3, samples=3)
    >>> rows = certified_rows({"T3": cert})
    >>> rows[0]["axis"], rows[0]["paper_max_consistent"]
    ('x', True)
    """
    from .paper import TABLE2, table2_tolerance, table2_value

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
            }
            for kind, printed in (("max", pmax), ("mean", pmean)):
                tol = table2_tolerance(printed)
                value = table2_value(printed)
                lo, hi = row[f"{kind}_lower_mm"], row[f"{kind}_upper_mm"]
                proved = (mx if kind == "max" else mean).proved
                row[f"paper_{kind}_consistent"] = bool(proved and lo <= value + tol
                                                       and hi >= value - tol)
            rows.append(row)
    return rows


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

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     context = {"summary": [], "certify_width": 1e-2, "certify_samples": 3}
    ...     files = stage_certificates(Path(d), context)
    >>> files, context["certificates"]["all_proved"]
    (['certificates.json', 'table2_certified.csv', 'table2_certified.md'], True)
    """
    from .certify import certify_trajectory
    from .jsonio import dump_json
    from .report import DEFAULT_SAMPLES
    from .trajectory import paper_trajectories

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
    table = [
        f"| trajectory | axis | max (mm, {context.get('samples', DEFAULT_SAMPLES)} samples) "
        "| certified max | paper max | "
        "certified mean | paper mean | paper consistent |",
        "|---|---|---:|---|---:|---|---:|:---:|",
    ]
    for r in rows:
        ok = r["paper_max_consistent"] and r["paper_mean_consistent"]
        num = "" if r["max_mm"] is None else f"{r['max_mm']:.4f}"
        table.append(
            f"| {r['trajectory']} | {r['axis']} | {num} | "
            f"[{r['max_lower_mm']:.6f}, {r['max_upper_mm']:.6f}] | {r['paper_max_mm']:.2f} | "
            f"[{r['mean_lower_mm']:.6f}, {r['mean_upper_mm']:.6f}] | "
            f"{r['paper_mean_mm']:.2f} | {'yes' if ok else 'NO'} |")
    claims = sum(len(c.claims) for c in certs.values())
    proved = sum(c.proved for cert in certs.values() for c in cert.claims)
    md = [
        "# Table 2 with certified bounds",
        "",
        f"Rigorous (python-flint ball arithmetic) enclosures of max_t |ΔX_i(t)| and of the time "
        f"average of |ΔX_i| over all t in [0, 1] s, relative width {width:g}; values "
        "are 10³ × Eq. 15's output (the paper's convention), in mm. 'paper consistent': the "
        "printed value, within its rounding, meets the certified interval.",
        "",
        *table,
        "",
        f"{proved} of {claims} claims proved (workspace, det(A) ≠ 0, det(B) ≠ 0 for all t, "
        "extrema, means, point and projection certificates); details in certificates.json.",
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
