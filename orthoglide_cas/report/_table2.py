"""Table 2 beside the paper: the rows, the rounding rule, the agreement, the tables, the stages.

* :func:`table2_rows` recomputes Table 2 (Eq. 15 along T1…T5) and compares every entry by the
  rule of :func:`orthoglide_cas.base.paper.check_entry` (:data:`TABLE2_RULE`;
  :func:`within_rounding`);
* :func:`table2_agreement` counts the comparison and :func:`table2_headline` states it;
* :func:`format_table2` is the Markdown table (ours, the bracket, the paper, the difference,
  the rounded value, the verdict);
* ``_stage_table2`` writes ``table2.csv``, ``table2.md`` and ``table2_rounding.csv``;
  ``_stage_table2_brackets`` (after the certificates) writes the last two again with the
  certified brackets, certifying an entry that straddles a rounding boundary at a finer width
  (down to :data:`FINEST_WIDTH`).

Re-exported by :mod:`orthoglide_cas.report`.
"""

from __future__ import annotations

import csv
import json
import math
from decimal import ROUND_CEILING, ROUND_FLOOR, Decimal
from fractions import Fraction
from pathlib import Path

from orthoglide_cas.base.paper import TABLE2, check_entry, round_half_even, table2_value
from orthoglide_cas.errors import PAPER_MODEL, PAPER_SCALE, trajectory_errors
from orthoglide_cas.mechanisms.orthoglide import PROTOTYPE, Orthoglide
from orthoglide_cas.path.trajectory import joint_motion, paper_trajectories

__all__ = ["DEFAULT_SAMPLES", "TABLE2_COLUMNS", "TABLE2_RULE", "FINEST_WIDTH", "table2_rows",
           "within_rounding", "table2_agreement", "table2_headline", "format_table2"]

#: Samples per trajectory for Table 2: max and time-average converge to < 1e-5 mm here
#: (see docs/reproducing.md for the convergence table).
DEFAULT_SAMPLES = 2001
TABLE2_COLUMNS = ("trajectory", "axis", "max_mm", "mean_mm", "paper_max_mm", "paper_mean_mm")


def _compare(row: dict) -> dict:
    """Fill the comparison columns of one Table 2 row (value or certified bracket)."""
    for kind in ("max", "mean"):
        printed = row[f"paper_{kind}"]
        bracket = row.get(f"{kind}_certified_mm")
        check = check_entry(tuple(bracket) if bracket else row[f"{kind}_mm"], printed)
        row[f"{kind}_difference_mm"] = row[f"{kind}_mm"] - table2_value(printed)
        row[f"{kind}_relative_difference"] = _relative(row[f"{kind}_mm"], printed)
        row[f"{kind}_decimals"] = check.decimals
        row[f"{kind}_rounded"] = check.rounded_text()
        row[f"{kind}_verdict"] = check.verdict
        row[f"{kind}_tie"] = check.tie
    return row


def _relative(value: float, printed: str) -> float | None:
    """(reproduced − printed) / printed, None for an entry printed as zero.

    Examples
    --------
    >>> round(_relative(0.1613693769632822, "0.20"), 4)
    -0.1932
    """
    paper = table2_value(printed)
    return None if paper == 0 else (value - paper) / paper


def table2_rows(samples: int = DEFAULT_SAMPLES, results: dict | None = None,
                robot: Orthoglide = PROTOTYPE) -> list[dict]:
    """Table 2 recomputed, one row per trajectory and axis, beside the paper's values.

    Each row holds the reproduced ``max_mm`` and ``mean_mm``, the printed entries
    (``paper_max``, ``paper_mean``, strings) and their values, and the comparison of
    :func:`~orthoglide_cas.base.paper.check_entry`: ``*_difference_mm`` (reproduced − printed),
    ``*_relative_difference`` (the same over the printed value, None for a zero entry),
    ``*_decimals`` (significant decimals of the entry), ``*_rounded`` (the reproduced value
    at those decimals), ``*_verdict`` (``yes``, ``no``, ``straddles``) and ``*_tie``.

    Parameters
    ----------
    samples : int
        Uniform samples per trajectory.
    results : dict, optional
        Filled with the :class:`~orthoglide_cas.errors.TrajectoryErrors` per trajectory.
    robot : Orthoglide
        The robot the trajectories run on (default the paper's prototype).

    Returns
    -------
    list of dict
        Fifteen rows, T1 … T5 by x, y, z, with the keys above (mm).

    Examples
    --------
    >>> r = table2_rows(samples=201)[3]
    >>> r["trajectory"], r["axis"], r["paper_mean"], r["mean_rounded"], r["mean_verdict"]
    ('T2', 'x', '0.50', '0.5', 'yes')
    """
    rows = []
    for name, traj in paper_trajectories().items():
        res = trajectory_errors(joint_motion(traj, samples=samples, robot=robot))
        if results is not None:
            results[name] = res
        for i, axis in enumerate("xyz"):
            pmax, pmean = TABLE2[name][axis]
            rows.append(_compare({
                "trajectory": name,
                "axis": axis,
                "max_mm": res.max_mm[i],
                "mean_mm": res.mean_mm[i],
                "paper_max_mm": table2_value(pmax),
                "paper_mean_mm": table2_value(pmean),
                "paper_max": pmax,
                "paper_mean": pmean,
            }))
    return rows


def within_rounding(row: dict) -> tuple[bool, bool]:
    """Whether a Table 2 row's max and mean round to the paper's entries.

    The rule of :func:`orthoglide_cas.base.paper.check_entry`: the reproduced value (both ends of
    its certified bracket ``*_certified_mm`` where the row has one), rounded half-even to the
    entry's significant decimals (one for a padded entry such as ``1.70``), equals the entry.

    Parameters
    ----------
    row : dict
        A Table 2 row (:func:`table2_rows`): ``max_mm``, ``mean_mm``, ``paper_max``,
        ``paper_mean`` and optionally the brackets ``max_certified_mm``,
        ``mean_certified_mm``.

    Returns
    -------
    max_agrees, mean_agrees : bool
        Whether the max, the mean rounds to its entry.

    Examples
    --------
    >>> within_rounding({"max_mm": 1.75, "paper_max": "1.70",
    ...                  "mean_mm": 0.2636, "paper_mean": "0.26"})
    (False, True)
    >>> within_rounding({"max_mm": 1.74, "paper_max": "1.70",
    ...                  "mean_mm": 0.8849891, "paper_mean": "0.88",
    ...                  "mean_certified_mm": [0.88495, 0.88503]})  # the bracket straddles
    (True, False)
    """
    out = []
    for kind in ("max", "mean"):
        bracket = row.get(f"{kind}_certified_mm")
        value = tuple(bracket) if bracket else row[f"{kind}_mm"]
        out.append(check_entry(value, row[f"paper_{kind}"]).agrees)
    return out[0], out[1]


def table2_agreement(rows: list[dict]) -> dict:
    """Counts of the comparison: padded entries (one significant decimal) and the others.

    ``face_value`` counts the entries the reproduced value matches when every entry is read
    with its two printed decimals; ``closest`` is the entry whose reproduced value lies
    nearest a rounding boundary of its entry's decimals (distance in mm);
    ``largest_relative`` the entry farthest from its printed value relative to it.

    Parameters
    ----------
    rows : list of dict
        From :func:`table2_rows`.

    Returns
    -------
    dict
        Counts ``entries``, ``padded``, ``padded_agree``, ``two_decimal``,
        ``two_decimal_agree``, ``straddles``, ``ties``, ``face_value``; the lists
        ``two_decimal_entries`` and ``disagree``; the dicts ``closest`` and
        ``largest_relative`` (None without rows).

    Examples
    --------
    >>> a = table2_agreement(table2_rows(samples=201))
    >>> a["padded"], a["padded_agree"], a["two_decimal"], a["two_decimal_agree"]
    (26, 26, 4, 4)
    """
    out = {"entries": 0, "padded": 0, "padded_agree": 0, "two_decimal": 0,
           "two_decimal_agree": 0, "straddles": 0, "ties": 0, "face_value": 0,
           "two_decimal_entries": [], "disagree": [], "closest": None, "largest_relative": None}
    for r in rows:
        for kind in ("max", "mean"):
            printed, value = r[f"paper_{kind}"], r[f"{kind}_mm"]
            ok = r[f"{kind}_verdict"] == "yes"
            key = "padded" if r[f"{kind}_decimals"] < len(printed.split(".")[-1]) else \
                "two_decimal"
            label = f"{r['trajectory']} {r['axis']} {kind}"
            out["entries"] += 1
            out[key] += 1
            out[f"{key}_agree"] += ok
            out["straddles"] += r[f"{kind}_verdict"] == "straddles"
            out["ties"] += bool(r[f"{kind}_tie"])
            out["face_value"] += round_half_even(value, 2) == Decimal(printed)
            if key == "two_decimal":
                out["two_decimal_entries"].append(printed)
            if not ok:
                out["disagree"].append(f"{label} ({r[f'{kind}_verdict']})")
            rel = _relative(value, printed)
            big = out["largest_relative"]
            if rel is not None and (big is None or abs(rel) > abs(big["relative"])):
                out["largest_relative"] = {"entry": label, "printed": printed,
                                           "value_mm": value, "relative": rel,
                                           "verdict": r[f"{kind}_verdict"]}
            step = 10.0 ** -r[f"{kind}_decimals"]
            distance = abs((value / step) % 1.0 - 0.5) * step
            if out["closest"] is None or distance < out["closest"]["distance_mm"]:
                out["closest"] = {"entry": label, "printed": printed, "value_mm": value,
                                  "distance_mm": distance}
    return out


def table2_headline(agreement: dict) -> str:
    """The verdict as one sentence, from :func:`table2_agreement`.

    Parameters
    ----------
    agreement : dict
        From :func:`table2_agreement`.

    Returns
    -------
    str
        One Markdown paragraph (bold counts).

    Examples
    --------
    >>> print(table2_headline(table2_agreement(table2_rows(samples=201))))  # doctest: +ELLIPSIS
    **All 26 padded entries** ... **all 4 two-decimal entries** (0.26, 0.08, 0.47, 0.88) ...
    """
    a = agreement

    def part(n_ok, n, what):
        return f"**all {n} {what}**" if n_ok == n else f"**{n_ok} of {n} {what}**"

    text = (part(a["padded_agree"], a["padded"], "padded entries").replace("**all", "**All", 1)
            + " (printed with a padding zero, such as 1.70: one significant decimal) equal the "
            "reproduced value rounded to one decimal, and "
            + part(a["two_decimal_agree"], a["two_decimal"], "two-decimal entries")
            + f" ({', '.join(a['two_decimal_entries'])}) equal it rounded to two.")
    if a["straddles"]:
        text += (f" {a['straddles']} certified bracket(s) straddle a rounding boundary at "
                 "the certification width.")
    if a["disagree"]:
        text += " Not matched: " + ", ".join(a["disagree"]) + "."
    text += (f" Read at face value (every entry to its two printed decimals) "
             f"{a['face_value']} of {a['entries']} agree.")
    return text


def _display(value: float, decimals: int) -> str:
    """The value with 3 decimals, or more where 3 would put it at or across the rounding
    boundary of an entry with ``decimals`` (0.5495 shows as 0.5495, not 0.550).

    Examples
    --------
    >>> _display(1.6542, 1), _display(0.5495443, 1), _display(0.8849891, 2)
    ('1.654', '0.5495', '0.88499')
    """
    target = round_half_even(value, decimals)
    for digits in range(3, 10):
        text = f"{value:.{digits}f}"
        if round_half_even(text, decimals) == target and not _at_half(text, decimals):
            return text
    return repr(value)


def _at_half(text: str, decimals: int) -> bool:
    q = Fraction(text) * 10**decimals
    return q - math.floor(q) == Fraction(1, 2)


def _signed(value: float, digits: int) -> str:
    """``+0.016`` / ``-0.046``, and ``+0.000`` rather than ``-0.000``."""
    value = round(value, digits)
    return f"{value + 0.0 if value else 0.0:+.{digits}f}"


def _cell_bracket(row: dict, kind: str) -> str:
    """The bracket rounded outwards, with as many decimals (≥ 6) as tell its ends apart."""
    b = row.get(f"{kind}_certified_mm")
    if not b:
        return ""
    lo, hi = Decimal(b[0]), Decimal(b[1])
    for digits in range(6, 13):
        q = Decimal(1).scaleb(-digits)
        a, z = lo.quantize(q, rounding=ROUND_FLOOR), hi.quantize(q, rounding=ROUND_CEILING)
        if a != z or lo == hi:
            break
    return f"[{a}, {z}]"


def _percent(value: float | None) -> str:
    """``-19.3 %``, ``+0.6 %``; ``—`` for no value (an entry printed as zero).

    Examples
    --------
    >>> _percent(-0.19324), _percent(0.0056), _percent(None), _percent(-0.00001)
    ('-19.3 %', '+0.6 %', '—', '+0.0 %')
    """
    return "—" if value is None else _signed(100.0 * value, 1) + " %"


def _verdict(row: dict, kind: str) -> str:
    v = row[f"{kind}_verdict"]
    text = {"yes": "yes", "no": "NO", "straddles": "straddles"}[v]
    return text + (" (tie)" if row[f"{kind}_tie"] else "")


def format_table2(rows: list[dict]) -> str:
    """Markdown table: ours beside the paper's, the difference, the rounded value, the verdict.

    Per statistic: the reproduced value, its certified bracket (a column only when the rows
    carry ``*_certified_mm``), the printed entry, reproduced − printed in mm and relative to
    the entry ("rel."), the reproduced value (bracket) rounded to the entry's significant
    decimals, and whether it equals the entry (:func:`~orthoglide_cas.base.paper.check_entry`:
    ``yes``, ``NO``, or ``straddles`` for a bracket whose ends round differently).

    Parameters
    ----------
    rows : list of dict
        From :func:`table2_rows` (optionally with ``*_certified_mm`` brackets).

    Returns
    -------
    str
        The Markdown table, one row per trajectory and axis.

    Examples
    --------
    >>> print(format_table2(table2_rows(samples=201))[:82])
    | trajectory | axis | max (mm) | paper | − paper | rel. | rounded | agrees | mean
    """
    certified = any(r.get("max_certified_mm") for r in rows)
    cols = ["max (mm)", *(["certified max"] if certified else []), "paper", "− paper", "rel.",
            "rounded", "agrees", "mean (mm)", *(["certified mean"] if certified else []),
            "paper", "− paper", "rel.", "rounded", "agrees"]
    align = ["---:", *(["---"] if certified else []), "---:", "---:", "---:", "---:",
             ":---:"] * 2
    lines = ["| trajectory | axis | " + " | ".join(cols) + " |",
             "|---|---|" + "|".join(align) + "|"]
    for r in rows:
        cells = [r["trajectory"], r["axis"]]
        for kind in ("max", "mean"):
            cells += [_display(r[f"{kind}_mm"], r[f"{kind}_decimals"]),
                      *([_cell_bracket(r, kind)] if certified else []),
                      r[f"paper_{kind}"], _signed(r[f"{kind}_difference_mm"], 3),
                      _percent(r.get(f"{kind}_relative_difference",
                                     _relative(r[f"{kind}_mm"], r[f"paper_{kind}"]))),
                      r[f"{kind}_rounded"], _verdict(r, kind)]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


#: The comparison rule, as the report and the docs state it beside Table 2.
TABLE2_RULE = (
    "How an entry is compared: Table 2 pads every entry to two decimals, but its text quotes "
    "the same values with one (3.0 mm, 1.20 mm), so an entry whose second decimal is a "
    "padding zero (1.70) carries one significant decimal and one like 0.26 carries two. A "
    "reproduced value agrees when, rounded to the entry's significant decimals, it equals the "
    "entry; where a certified bracket is given both of its ends must round to the entry "
    "('straddles' if they round differently). Rounding is exact (the float's binary value) "
    "and half to even, as Python's `round` and `format` do, so the 'rounded' column is the "
    "value compared; a value exactly at a half would be marked '(tie)', since the paper does "
    "not say how it rounded. '− paper' is the reproduced value minus the printed entry, 'rel.' "
    "the same over the entry: an entry with one significant decimal admits a wide relative "
    "range (0.20 stands for [0.15, 0.25], ±25 %).")


_ROUNDING_COLUMNS = ("trajectory", "axis", "statistic", "reproduced_mm", "certified_lower_mm",
                     "certified_upper_mm", "paper", "decimals", "difference_mm",
                     "relative_difference", "rounded",
                     "verdict", "tie")


def _write_table2(out: Path, context: dict, rows: list[dict], note: str = "") -> None:
    agreement = table2_agreement(rows)
    context["table2_agreement"] = agreement
    with open(out / "table2_rounding.csv", "w", newline="") as fh:
        writer = csv.writer(fh)
        writer.writerow(_ROUNDING_COLUMNS)
        for r in rows:
            for kind in ("max", "mean"):
                b = r.get(f"{kind}_certified_mm") or ("", "")
                writer.writerow([r["trajectory"], r["axis"], kind, f"{r[f'{kind}_mm']:.9f}",
                                 *(f"{v:.9f}" if v != "" else "" for v in b),
                                 r[f"paper_{kind}"], r[f"{kind}_decimals"],
                                 f"{r[f'{kind}_difference_mm']:.9f}",
                                 "" if r.get(f"{kind}_relative_difference") is None
                                 else f"{r[f'{kind}_relative_difference']:.6f}",
                                 r[f"{kind}_rounded"],
                                 r[f"{kind}_verdict"], r[f"{kind}_tie"]])
    close = agreement["closest"]
    md = [
        "# Table 2: maximum and mean absolute Cartesian errors",
        "",
        f"Eq. 15 along T1…T5, {context.get('samples', DEFAULT_SAMPLES)} uniform samples in t, "
        f"k = {PAPER_MODEL.k}; values are {PAPER_SCALE:g} × Eq. 15's output (the paper's "
        "convention), in mm. 'mean' is the time average of |ΔX|.",
        "",
        table2_headline(agreement),
        "",
        TABLE2_RULE,
        "",
        format_table2(rows),
        "",
        f"The value nearest a rounding boundary is {close['entry']} "
        f"({close['value_mm']:.6f} mm against {close['printed']}): "
        f"{close['distance_mm']:.1e} mm from it." + (f" {note}" if note else ""),
        "",
        *([f"The largest relative difference is {big['entry']}: {big['value_mm']:.3f} mm "
           f"against {big['printed']}, {_percent(big['relative'])} (verdict: "
           f"{big['verdict']})."]
          if (big := agreement["largest_relative"]) else []),
        "",
    ]
    (out / "table2.md").write_text("\n".join(md))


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
    _write_table2(out, context, rows)
    context["summary"].append(format_table2(rows))
    return ["table2.csv", "table2.md", "table2_rounding.csv"]


#: Finest width the bracket stage certifies at to decide an entry that straddles.
FINEST_WIDTH = 1e-9


def _stage_table2_brackets(out: Path, context: dict) -> list[str]:
    """After the certificates: Table 2 with the certified brackets, the rule on the brackets.

    An entry whose bracket straddles a rounding boundary at the certification width is
    certified again at a width 100 times finer, down to :data:`FINEST_WIDTH`.
    """
    path = out / "certificates.json"
    rows = context.get("table2_rows")
    if not rows or not path.is_file():
        return []
    data = json.loads(path.read_text())
    width = data.get("width")
    brackets = {(c["trajectory"], c["axis"]): c for c in data.get("table2_certified", [])}
    for r in rows:
        c = brackets.get((r["trajectory"], r["axis"]))
        if c is None:
            continue
        for kind in ("max", "mean"):
            r[f"{kind}_certified_mm"] = [c[f"{kind}_lower_mm"], c[f"{kind}_upper_mm"]]
            r[f"{kind}_certified_width"] = width
        _compare(r)
    refined = []
    for r in rows:
        for kind in ("max", "mean"):
            w = r.get(f"{kind}_certified_width")
            while r.get(f"{kind}_verdict") == "straddles" and w and w / 100 >= FINEST_WIDTH:
                from orthoglide_cas.certify import certify_trajectory

                w = w / 100
                claim = certify_trajectory(r["trajectory"], width=w, samples=3).claim(
                    f"{kind}_abs_error")
                i = "xyz".index(r["axis"])
                before = list(r[f"{kind}_certified_mm"])
                r[f"{kind}_certified_mm"] = [claim.data["lower_mm"][i], claim.data["upper_mm"][i]]
                r[f"{kind}_certified_width"] = w
                _compare(r)
                refined.append({"entry": f"{r['trajectory']} {r['axis']} {kind}", "width": w,
                                "bracket_at_reproduce_width": before,
                                "bracket": r[f"{kind}_certified_mm"],
                                "verdict": r[f"{kind}_verdict"]})
    note = (f"Brackets: certified at relative width {width:g} (certificates.json)")
    if refined:
        note += "; " + "; ".join(
            f"{f['entry']} straddled at {width:g} ([{f['bracket_at_reproduce_width'][0]:.7f}, "
            f"{f['bracket_at_reproduce_width'][1]:.7f}]) and was certified again at "
            f"{f['width']:g}: [{f['bracket'][0]:.7f}, {f['bracket'][1]:.7f}], {f['verdict']}"
            for f in refined)
    _write_table2(out, context, rows, note + ".")
    context["table2_refined"] = refined
    context["summary"].append("Table 2 with the certified brackets (table2.md): "
                              + table2_headline(context["table2_agreement"]).replace("**", "")
                              + f" {note}.")
    return []
