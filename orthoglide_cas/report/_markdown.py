"""The last ``reproduce`` stage: ``report.md``, the results folder read top to bottom.

It assembles what the earlier stages wrote, each section only if its file exists:

* Table 2 beside the paper (``table2.md``, with the certified brackets when certification
  ran; else ``table2_certified.md`` is shown when present),
* Table 1 and Fig. 8: the error model against the measurements, the fit to Table 1 and the
  Table 2 of the fitted model (``table1.md``),
* the paper's conclusion against the singularity margins (``conclusion.md``),
* the eliminations, summarised (degree, terms, factors and meaning, from
  ``eliminations.json``; the full polynomials of ``eliminations.md`` in an appendix),
* the certificates (``certificates.json``, summarised claim by claim),
* the generated code (every file under ``code/``, or listed in ``context["codegen"]``),
* the figures (``figures/*``, with their captions),
* the paper's errata (``errata.md`` in the folder, else ``docs/errata.md`` of the source tree),
* the appendix (the eliminated polynomials in full),

and ends with the list of every file in the folder.  No number is computed here: the
findings at the top quote what the stages left in the context.

Examples
--------
>>> import tempfile
>>> with tempfile.TemporaryDirectory() as d:
...     _ = Path(d, "table2.md").write_text("# Table 2\\n\\n| T1 | x |\\n")
...     files = stage_report_md(Path(d), {"summary": [], "samples": 11})
...     text = Path(d, "report.md").read_text()
>>> files, "## Table 2" in text, "## Eliminations" in text
(['report.md'], True, False)
"""

from __future__ import annotations

import json
import re
from pathlib import Path

from orthoglide_cas.base.version import __version__
from orthoglide_cas.report._table1 import format_constant
from orthoglide_cas.report._table2 import table2_agreement, table2_headline

__all__ = ["stage_report_md", "demote_headings", "unlink_pages", "PAPER_CITATION"]

_TITLE = ("Reproducing *Influence of the trajectory planning on the accuracy of the "
          "Orthoglide 5-axis*")
_SOURCE_DOCS = Path(__file__).resolve().parents[2] / "docs"
#: The paper the report reproduces, as the report cites it.
PAPER_CITATION = ("R. Jha, D. Chablat, F. Rouillier, G. Moroz, *Influence of the trajectory "
                  "planning on the accuracy of the Orthoglide 5-axis*, ASME IDETC/CIE 2016, "
                  "Charlotte, NC (HAL hal-01309190, https://hal.science/hal-01309190)")
_PAGE_LINK = re.compile(r"\[([^\]]+)\]\(([A-Za-z0-9_-]+)\.md(#[^)\s]*)?\)")


def unlink_pages(text: str) -> str:
    """A docs page's links to other pages (``[x](page.md#a)``), which a results folder does
    not have, as text naming the page of the source tree.

    Examples
    --------
    >>> unlink_pages("see the [glossary](glossary.md), [Table 2](reproducing.md#table-2)")
    'see the glossary (docs/glossary.md), Table 2 (docs/reproducing.md)'
    >>> unlink_pages("[code](code/x.c) and <https://hal.science/hal-01309190>")
    '[code](code/x.c) and <https://hal.science/hal-01309190>'
    """
    return _PAGE_LINK.sub(lambda m: f"{m.group(1)} (docs/{m.group(2)}.md)", text)


def demote_headings(text: str, levels: int = 1, drop_title: bool = True) -> str:
    """Shift every Markdown ATX heading down by ``levels`` (outside code fences).

    With ``drop_title`` a first-line level-1 heading is removed (the report gives its own).

    Parameters
    ----------
    text : str
        Markdown.
    levels : int, optional
        How many levels down (a heading stops at level 6).
    drop_title : bool, optional
        Remove a level-1 heading on the first line (and the blank lines after it).

    Returns
    -------
    str
        The text with its headings demoted, code fences untouched.

    Examples
    --------
    >>> print(demote_headings("# A\\n## B\\n```\\n# not a heading\\n```", drop_title=False))
    ## A
    ### B
    ```
    # not a heading
    ```
    """
    lines = text.splitlines()
    if drop_title and lines and lines[0].startswith("# "):
        lines = lines[1:]
        while lines and not lines[0].strip():
            lines = lines[1:]
    out, fence = [], None
    for line in lines:
        stripped = line.lstrip()
        if stripped.startswith(("```", "~~~")):
            marker = stripped[:3]
            fence = None if fence == marker else (fence or marker)
            out.append(line)
        elif fence is None and line.startswith("#"):
            hashes = len(line) - len(line.lstrip("#"))
            if line[hashes:hashes + 1] in (" ", ""):
                line = "#" * min(6, hashes + levels) + line[hashes:]
            out.append(line)
        else:
            out.append(line)
    return "\n".join(out)


def _table2_verdict(context: dict) -> str | None:
    rows = context.get("table2_rows")
    if not rows:
        return None
    return table2_headline(table2_agreement(rows))


def _findings(context: dict) -> list[str]:
    """The report's findings, quoted from what the stages computed (nothing computed here)."""
    items = []
    verdict = _table2_verdict(context)
    if verdict:
        items.append("Table 2 is reproduced. " + verdict)
    t1 = context.get("table1")
    if isinstance(t1, dict) and "fit" in t1:
        fit = t1["fit"]
        ranges = t1.get("ratio_ranges", {})

        def span(joint, key):
            v = ranges.get(joint, {}).get(key)
            return f"{v[0]:.1f}–{v[1]:.1f}×" if v else "—"

        items.append(
            "Under the convention that reproduces Table 2, Eq. 13's error model runs outside "
            f"Table 1's measured range: Δρ1's minimum {span('drho1', 'min_um')} and mean |Δρ1| "
            f"{span('drho1', 'mean_abs_um')} the measured, Δρ2's maximum "
            f"{span('drho2', 'max_um')}; Δρ3 is about right ({span('drho3', 'mean_abs_um')} "
            f"in mean). Its RMS misfit on Table 1's 45 statistics is {t1['eq13_rms_um']:.0f} µm.")
        prof = fit.get("profile_interval", {})
        k = ", ".join(f"k{i + 1} = " + (format_constant(v, prof["low"][i], prof["high"][i])
                                        if prof else f"{v:.2g}")
                      for i, v in enumerate(fit["k"]))
        zero = [f"k{i + 1}" for i in range(len(fit["k"]))
                if prof and prof["low"][i] <= 0 <= prof["high"][i]]
        items.append(f"Fitted to Table 1's {fit['statistics']} statistics (Eq. 13's units): "
                     f"{k}" + (f" ({' and '.join(zero)} indistinguishable from 0 within "
                               "the profile intervals)" if zero else "")
                     + f". That leaves {fit['rms_um']:.0f} µm RMS: three shared constants "
                     "cannot match the statistics; Table 2 under the fitted k's is beside the "
                     "paper's below.")
        conc = t1.get("conclusion", {}).get("verdicts", {})
        if conc:
            holds = [s for s, v in conc.items()
                     if v["largest_at_smallest_margin"] and v["smallest_at_largest_margin"]]
            items.append("The paper's conclusion (largest error nearest the singular surface, "
                         "smallest nearest the isotropic pose) holds for: "
                         + (", ".join(holds) or "none") + ".")
    if isinstance(t1, dict) or context.get("table2_rows"):
        items.append("Fig. 7 and Table 1 are measurements on the prototype: without the "
                     "samples they cannot be reproduced, only compared with the model.")
    return [f"- {item}" for item in items]


#: What each elimination is, by (result, part) of eliminations.json: (label, meaning).
_ELIMINATION_MEANING = {
    ("epsilon", "epsilon"): ("ε(ρ), l = 310", "Eq. 5: det(A) projected into joint space"),
    ("epsilon_symbolic", "epsilon"): ("ε(ρ), symbolic l", "the same for any leg length"),
    ("xi", "xi"): ("ξ(X), l = 310", "det(A) projected into the workspace (Fig. 3's singular "
                   "surface); the squared quadric is the sphere ‖X‖ = l"),
    ("xi_symbolic", "xi"): ("ξ(X), symbolic l", "the same for any leg length"),
    ("dkp", "dkp_basis"): ("DKP basis", "the direct kinematics: lex Gröbner basis of F "
                           "(x > y > z > ρ)"),
    ("serial", "det_B_workspace"): ("det(B), workspace", "serial singularities in X"),
    ("serial", "det_B_joint"): ("det(B), joint space", "serial singularities in ρ"),
    ("trajectory", "upsilon"): ("Υ", "Eq. 11: the circle's system with X eliminated, in ρ, "
                                "c = cos θ, s = sin θ"),
    ("trajectory", "curve"): ("joint-space curve", "Υ with c, s eliminated"),
}


def _factors(gen: dict) -> str:
    factors = gen.get("factors") or []
    if not factors:
        return ""
    sup = str.maketrans("0123456789", "⁰¹²³⁴⁵⁶⁷⁸⁹")
    return " · ".join(
        (f"(deg {f['degree']})" + str(f["multiplicity"]).translate(sup)
         if f.get("multiplicity", 1) != 1 else f"deg {f['degree']}")
        + (f" [{f['terms']} terms]" if "terms" in f else "") for f in factors)


def _shape(gens: list) -> tuple:
    return tuple((g.get("degree"), g.get("terms"), _factors(g)) for g in gens)


def _eliminations_summary(path: Path) -> list[str]:
    try:
        data = json.loads(path.read_text())
    except (OSError, ValueError):
        return []
    if not isinstance(data, dict):
        return []
    rows: list[list] = []  # [label, meaning, degrees, factors, shape]
    notes, paths = [], []
    for name, result in data.items():
        if not isinstance(result, dict) or not isinstance(result.get("parts"), dict):
            continue
        kind = "trajectory" if name.startswith("trajectory_") else name
        traj = name.replace("trajectory_", "")
        facts = result.get("facts", {}) if isinstance(result.get("facts"), dict) else {}
        for part, body in result["parts"].items():
            gens = body.get("generators", []) if isinstance(body, dict) else []
            label, meaning = _ELIMINATION_MEANING.get((kind, part), (f"{name}: {part}", ""))
            degrees = ", ".join(f"{g.get('degree')} ({g.get('terms')})" for g in gens)
            factors = "; ".join(_factors(g) or "—" for g in gens)
            if len(gens) > 1 and all(len(g.get("factors") or []) <= 1 for g in gens):
                factors = "each irreducible"
            same = next((r for r in rows if kind == "trajectory" and r[4] == (part,
                                                                           _shape(gens))), None)
            if same is not None:  # the same shape as an earlier trajectory's: one row
                same[0] = same[0].rstrip(")") + f", {traj})"
                continue
            if kind == "trajectory":
                label = f"{label} ({traj})"
            rows.append([label, meaning, degrees, factors, (part, _shape(gens))])
        eq5 = facts.get("eq5")
        if name == "epsilon" and isinstance(eq5, dict):
            notes.append(f"ε: the coefficient of ρ1²ρ2² (and ρ1²ρ3², ρ2²ρ3²) is "
                         f"`{eq5.get('derived_coefficient')}` = −4l²; Eq. 5 prints "
                         f"`{eq5.get('printed_coefficient')}` (see the errata).")
        if name == "dkp" and "discriminant_over_epsilon" in facts:
            notes.append("DKP: the basis is triangular and ends in a quadratic in z whose "
                         "discriminant is ε(ρ) × "
                         f"`{facts['discriminant_over_epsilon']}`: the two assembly modes meet "
                         "exactly on the parallel singularities.")
        if kind == "trajectory" and "max_abs_difference_mm" in facts:
            paths.append((traj, facts))
    if not rows:
        return []
    if paths:
        worst = max(float(f["max_abs_difference_mm"]) for _, f in paths)
        sols = sorted({f.get("solutions") for _, f in paths}, key=str)
        notes.append(f"{', '.join(t for t, _ in paths)}: {'/'.join(map(str, sols))} solutions "
                     "of Υ each (the working modes); the "
                     f"{paths[0][1].get('mode', '+++')} one equals the IKP substitution to "
                     f"{worst:.1e} mm or better at {paths[0][1].get('samples')} samples.")
    lines = ["| elimination | what it is | generators: degree (terms) | factors over ℚ |",
             "|---|---|---|---|"]
    lines += [f"| {r[0]} | {_cell(r[1])} | {r[2]} | {r[3]} |" for r in rows]
    return lines + [""] + [f"- {n}" for n in notes] + [""]


def _fix_headings(text: str) -> str:
    """``### T1: T1`` (a label repeated as its own description) becomes ``### T1``."""
    return re.sub(r"^(#+) (\S+): \2[ \t]*$", r"\1 \2", text, flags=re.MULTILINE)


def _collect_claims(data, name: str = "") -> list[dict]:
    """Every claim in a certificates document: lists under a ``claims`` key, at any depth."""
    found: list[dict] = []
    if isinstance(data, dict):
        label = str(data.get("trajectory", name))
        if isinstance(data.get("claims"), list):
            found += [{"trajectory": label, **c} for c in data["claims"] if isinstance(c, dict)]
        for key, value in data.items():
            if key != "claims" and isinstance(value, dict | list):
                found += _collect_claims(value, str(key))
    elif isinstance(data, list):
        for item in data:
            if isinstance(item, dict) and "claim" in item and "status" in item:
                found.append({"trajectory": name, **item})
            else:
                found += _collect_claims(item, name)
    return found


def _certificates_section(path: Path) -> list[str]:
    try:
        data = json.loads(path.read_text())
    except (OSError, ValueError) as exc:
        return [f"`certificates.json` could not be read: {exc}", ""]
    lines = []
    if isinstance(data, dict):
        for key in ("all_proved", "width", "convention", "note", "method"):
            if key in data and not isinstance(data[key], dict | list):
                lines.append(f"- {key}: {data[key]}")
    if lines:
        lines.append("")
    claims = _collect_claims(data)
    if claims:
        counts: dict[str, int] = {}
        for c in claims:
            counts[str(c.get("status", "?"))] = counts.get(str(c.get("status", "?")), 0) + 1
        lines += [", ".join(f"{n} {s}" for s, n in sorted(counts.items())) + " claims.", ""]
        lines += ["| trajectory | claim | status | detail |", "|---|---|---|---|"]
        for c in claims:
            detail = c.get("detail")
            if not detail:
                detail = "; ".join(f"{key} = {_short(c[key])}" for key in
                                   ("lower_mm", "upper_mm", "interval", "t_range") if key in c)
            lines.append(f"| {c.get('trajectory', '')} | {_cell(c.get('claim', ''))} | "
                         f"{c.get('status', '')} | {_cell(detail)} |")
        lines.append("")
    else:
        lines += ["```json", json.dumps(data, indent=2)[:4000], "```", ""]
    return lines


def _short(value) -> str:
    if isinstance(value, float):
        return f"{value:.6g}"
    if isinstance(value, list | tuple):
        return "[" + ", ".join(_short(v) for v in value) + "]"
    return str(value)


def _cell(text) -> str:
    return str(text).replace("|", "\\|").replace("\n", " ")


def _code_files(out: Path, context: dict) -> list[str]:
    files = []
    code = out / "code"
    if code.is_dir():
        files = [p.relative_to(out).as_posix() for p in sorted(code.rglob("*")) if p.is_file()]
    listed = context.get("codegen", {}).get("files") if isinstance(
        context.get("codegen"), dict) else None
    if isinstance(listed, list):
        files += [f for f in listed if isinstance(f, str) and f not in files
                  and (out / f).is_file()]
    return files


def _figure_items(out: Path, context: dict) -> list[tuple[str, str]]:
    info = context.get("figures")
    if isinstance(info, dict) and isinstance(info.get("items"), list):
        return [(it["file"], it.get("caption", it["file"])) for it in info["items"]
                if (out / it["file"]).is_file()]
    folder = out / "figures"
    if not folder.is_dir():
        return []
    return [(p.relative_to(out).as_posix(), p.stem) for p in sorted(folder.iterdir())
            if p.suffix in (".png", ".svg", ".pdf")]


def _errata_path(out: Path) -> Path | None:
    for path in (out / "errata.md", _SOURCE_DOCS / "errata.md"):
        if path.is_file():
            return path
    return None


def stage_report_md(out: Path, context: dict) -> list[str]:
    """Write ``out/report.md`` from the files earlier stages wrote; returns ``["report.md"]``.

    Registered last in :data:`orthoglide_cas.report.STAGES`.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     _ = Path(d, "eliminations.md").write_text("# Eliminations\\n\\neps = ...\\n")
    ...     _ = stage_report_md(Path(d), {"summary": []})
    ...     text = Path(d, "report.md").read_text()
    >>> [line for line in text.splitlines() if line.startswith("## ")][0]
    '## Eliminations'
    >>> "eps = ..." in text
    True
    """
    out = Path(out)
    samples = context.get("samples")
    parts = [f"# {_TITLE}", "", f"The paper: {PAPER_CITATION}.", "",
             f"Written by `orthoglide-cas reproduce` (orthoglide-cas {__version__}"
             + (f", {samples} samples per trajectory" if samples else "") + "). "
             "Errors follow the paper's Table 2 convention: 10³ × the output of Eq. 15 with the "
             "k's of Eq. 13 applied to ρ̇ in mm/s and ρ̈ in mm/s², labelled mm. `report.json` "
             "beside this file records the inputs, the library versions, the timings and every "
             "file written.", ""]
    findings = _findings(context)
    if findings:
        parts += ["Findings:", "", *findings, ""]
    sections: list[tuple[str, list[str]]] = []

    table2 = out / "table2.md"
    rows = context.get("table2_rows") or []
    bracketed = any(r.get("max_certified_mm") for r in rows)
    if table2.is_file():
        body = []
        verdict = _table2_verdict(context)
        text = table2.read_text()
        if verdict:
            body += [verdict, ""]
            text = text.replace(verdict + "\n\n", "")
        body += [demote_headings(text), ""]
        certified = out / "table2_certified.md"
        if certified.is_file() and not bracketed:
            body += ["### With certified bounds", "",
                     demote_headings(certified.read_text(), 2), ""]
        elif certified.is_file():
            body += ["Every certified bound is also in [`table2_certified.md`]"
                     "(table2_certified.md) and its CSV, with the same rule applied to the "
                     "brackets at the certification width (an entry that straddles there is "
                     "decided above, at the finer width); the CSV's `paper_*_consistent` "
                     "columns are a weaker closeness test (the bracket meets the entry ± "
                     "(half a unit + 20 %)), not the rule.", ""]
        sections.append(("Table 2 beside the paper", body))

    for name, title in (("table1.md", "Table 1 and Fig. 8: the error model against the "
                                      "measurements"),
                        ("conclusion.md", "The paper's conclusion: singular margin and error")):
        if (out / name).is_file():
            sections.append((title, [demote_headings((out / name).read_text()), ""]))

    elim = out / "eliminations.md"
    appendix = []
    if elim.is_file():
        summary = _eliminations_summary(out / "eliminations.json")
        full = _fix_headings(demote_headings(elim.read_text()))
        if summary:
            sections.append(("Eliminations", [
                "Elimination ideals of the paper's systems, exact over ℚ (python-flint engine, "
                "cached). One row per elimination: its generators' degrees and numbers of "
                "terms, their factorisation over ℚ and what they mean; the polynomials "
                "themselves are in [the appendix](#appendix-the-eliminated-polynomials) and "
                "`eliminations.json`.", "", *summary]))
            appendix = [full, ""]
        else:
            sections.append(("Eliminations", [full, ""]))

    certs = out / "certificates.json"
    if certs.is_file():
        sections.append(("Certificates", ["From `certificates.json`.", "",
                                          *_certificates_section(certs)]))

    code = _code_files(out, context)
    if code:
        body = ["Generated from the same sympy expressions the library evaluates:", ""]
        body += [f"- [`{f}`]({f}) ({(out / f).stat().st_size} bytes)" for f in code]
        sections.append(("Generated code", body + [""]))

    figures = _figure_items(out, context)
    if figures:
        body = []
        for file, caption in figures:
            if file.endswith(".pdf"):
                body += [f"- [{caption}]({file})"]
            else:
                body += [f"### {caption}", "", f"![{caption}]({file})", ""]
        if figures[0][0].endswith(".pdf"):
            body.append("")
        sections.append(("Figures", body))

    errata = _errata_path(out)
    if errata is not None:
        sections.append(("Errata in the paper",
                         [unlink_pages(demote_headings(errata.read_text())), ""]))
    if appendix:
        sections.append(("Appendix: the eliminated polynomials", appendix))

    if len(sections) > 1:
        parts += ["Contents:", ""]
        parts += [f"{i}. [{title}](#{_anchor(title)})"
                  for i, (title, _) in enumerate(sections, 1)]
        parts.append("")
    for title, body in sections:
        parts += [f"## {title}", "", *body]

    listing = sorted(p.relative_to(out).as_posix() for p in out.rglob("*")
                     if p.is_file() and p.name != "report.md")
    listing += [f for f in ("report.md", "report.json") if f not in listing]
    parts += ["## Files", "", *[f"- `{f}`" for f in listing], ""]
    (out / "report.md").write_text("\n".join(parts).rstrip() + "\n")
    context["summary"].append(f"report: {out}/report.md ({len(sections)} sections)")
    return ["report.md"]


def _anchor(title: str) -> str:
    return "".join(c for c in title.lower().replace(" ", "-") if c.isalnum() or c == "-")
