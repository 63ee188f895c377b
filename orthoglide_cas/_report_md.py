"""The last ``reproduce`` stage: ``report.md``, the results folder read top to bottom.

It assembles what the earlier stages wrote, each section only if its file exists:

* Table 2 beside the paper (``table2.md``; ``table2_certified.md`` when certification ran),
* the eliminations (``eliminations.md``),
* the certificates (``certificates.json``, summarised claim by claim),
* the generated code (every file under ``code/``, or listed in ``context["codegen"]``),
* the figures (``figures/*``, with their captions),
* the paper's errata (``errata.md`` in the folder, else ``docs/errata.md`` of the source tree),

and ends with the list of every file in the folder.  No number is computed here.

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
from pathlib import Path

from . import __version__
from .report import within_rounding

__all__ = ["stage_report_md", "demote_headings"]

_TITLE = ("Reproducing *Influence of the trajectory planning on the accuracy of the "
          "Orthoglide 5-axis*")
_SOURCE_DOCS = Path(__file__).resolve().parent.parent / "docs"


def demote_headings(text: str, levels: int = 1, drop_title: bool = True) -> str:
    """Shift every Markdown ATX heading down by ``levels`` (outside code fences).

    With ``drop_title`` a first-line level-1 heading is removed (the report gives its own).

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
    ok = sum(sum(within_rounding(r)) for r in rows)
    return (f"**{ok} of {2 * len(rows)}** printed numbers (max and mean of {len(rows)} "
            "trajectory-axis pairs) are reproduced within the paper's printed rounding.")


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
    parts = [f"# {_TITLE}", "",
             f"Written by `orthoglide-cas reproduce` (orthoglide-cas {__version__}"
             + (f", {samples} samples per trajectory" if samples else "") + "). "
             "Errors follow the paper's Table 2 convention: 10³ × the output of Eq. 15 with the "
             "k's of Eq. 13 applied to ρ̇ in mm/s and ρ̈ in mm/s², labelled mm. `report.json` "
             "beside this file records the inputs, the library versions, the timings and every "
             "file written.", ""]
    sections: list[tuple[str, list[str]]] = []

    table2 = out / "table2.md"
    if table2.is_file():
        body = []
        verdict = _table2_verdict(context)
        if verdict:
            body += [verdict, ""]
        body += [demote_headings(table2.read_text()), ""]
        certified = out / "table2_certified.md"
        if certified.is_file():
            body += ["### With certified bounds", "",
                     demote_headings(certified.read_text(), 2), ""]
        sections.append(("Table 2 beside the paper", body))

    elim = out / "eliminations.md"
    if elim.is_file():
        sections.append(("Eliminations", [demote_headings(elim.read_text()), ""]))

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
        sections.append(("Errata in the paper", [demote_headings(errata.read_text()), ""]))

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
