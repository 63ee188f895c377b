"""report.md: each section appears exactly when its file exists, in reading order, with the
Table 2 verdict computed from the rows (all 30 printed numbers within rounding)."""

from __future__ import annotations

import json

import pytest

from orthoglide_cas._report_md import _SOURCE_DOCS, demote_headings, stage_report_md
from orthoglide_cas.report import reproduce, table2_rows


def _headings(text, level=2):
    prefix = "#" * level + " "
    return [line[len(prefix):] for line in text.splitlines() if line.startswith(prefix)]


def test_only_existing_sections_and_the_file_list(tmp_path):
    stage_report_md(tmp_path, {"summary": []})
    text = (tmp_path / "report.md").read_text()
    heads = _headings(text)
    assert "Table 2 beside the paper" not in heads and "Eliminations" not in heads
    assert "Certificates" not in heads and "Generated code" not in heads
    assert "Figures" not in heads
    assert heads[-1] == "Files"
    assert ("Errata in the paper" in heads) == (_SOURCE_DOCS / "errata.md").is_file()


def test_all_sections_in_order(tmp_path):
    (tmp_path / "table2.md").write_text("# Table 2\n\n| T1 | x | 1.654 |\n")
    (tmp_path / "table2_certified.md").write_text("# Certified\n\n| T1 | [1.65, 1.66] |\n")
    (tmp_path / "eliminations.md").write_text("# Eliminations\n\n## eps\n\nQ - 4 l^2 M\n")
    (tmp_path / "certificates.json").write_text(json.dumps({"claims": [
        {"trajectory": "T1", "claim": "inside the workspace", "status": "proved"},
        {"trajectory": "T1", "claim": "max |dx|", "status": "proved",
         "lower_mm": [1.6543, 1.8, 1.0], "upper_mm": [1.6544, 1.9, 1.1]},
        {"trajectory": "T2", "claim": "no singularity", "status": "undecided"},
    ]}))
    (tmp_path / "code" / "c").mkdir(parents=True)
    (tmp_path / "code" / "c" / "orthoglide.c").write_text("int main(void) { return 0; }\n")
    (tmp_path / "errata.md").write_text("# Errata\n\n## Eq. 5\n\n-16 should be -4 l^2\n")
    (tmp_path / "figures").mkdir()
    (tmp_path / "figures" / "fig9_cartesian_errors.png").write_bytes(b"\x89PNG")
    ctx = {"summary": [], "samples": 2001, "figures": {"items": [
        {"file": "figures/fig9_cartesian_errors.png", "caption": "Fig. 9: errors"},
        {"file": "figures/missing.png", "caption": "not there"}]}}
    files = stage_report_md(tmp_path, ctx)
    assert files == ["report.md"]
    text = (tmp_path / "report.md").read_text()
    assert _headings(text) == ["Table 2 beside the paper", "Eliminations", "Certificates",
                               "Generated code", "Figures", "Errata in the paper", "Files"]
    # the inputs' own headings are demoted one level under the section, their titles dropped
    assert "### eps" in text and "### Eq. 5" in text and "\n# Eliminations" not in text
    assert "### With certified bounds" in text and "[1.65, 1.66]" in text
    assert "2 proved, 1 undecided claims." in text
    assert "lower_mm = [1.6543, 1.8, 1]" in text and "max \\|dx\\|" in text
    assert "[`code/c/orthoglide.c`](code/c/orthoglide.c)" in text
    assert "![Fig. 9: errors](figures/fig9_cartesian_errors.png)" in text
    assert "missing.png" not in text
    assert "-16 should be -4 l^2" in text  # the results folder's errata take precedence
    for name in ("table2.md", "certificates.json", "code/c/orthoglide.c", "report.json"):
        assert f"- `{name}`" in text
    assert "1. [Table 2 beside the paper](#table-2-beside-the-paper)" in text


def test_pdf_figures_are_linked_not_embedded(tmp_path):
    (tmp_path / "figures").mkdir()
    (tmp_path / "figures" / "fig3_workspace.pdf").write_bytes(b"%PDF-1.4")
    stage_report_md(tmp_path, {"summary": []})
    text = (tmp_path / "report.md").read_text()
    assert "- [fig3_workspace](figures/fig3_workspace.pdf)" in text and "![" not in text


def test_unreadable_certificates_are_reported_not_fatal(tmp_path):
    (tmp_path / "certificates.json").write_text("{not json")
    stage_report_md(tmp_path, {"summary": []})
    assert "could not be read" in (tmp_path / "report.md").read_text()


def test_table2_verdict_counts_the_papers_numbers(tmp_path):
    rows = table2_rows()
    (tmp_path / "table2.md").write_text("# Table 2\n")
    stage_report_md(tmp_path, {"summary": [], "table2_rows": rows})
    assert "**30 of 30** printed numbers" in (tmp_path / "report.md").read_text()
    # a row off by more than the tolerance is counted out
    bad = [dict(r) for r in rows]
    bad[0]["max_mm"] += 2 * bad[0]["max_tolerance_mm"]
    stage_report_md(tmp_path, {"summary": [], "table2_rows": bad})
    assert "**29 of 30** printed numbers" in (tmp_path / "report.md").read_text()


@pytest.mark.parametrize("text, expected", [
    ("# T\n\n## A\n### B", "### A\n#### B"),
    ("## A\n```md\n# code\n```\n#hashtag", "### A\n```md\n# code\n```\n#hashtag"),
    ("###### deep", "###### deep"),
])
def test_demote_headings(text, expected):
    assert demote_headings(text) == expected


def test_report_md_is_last_and_lists_every_stage_file(tmp_path):
    stages = ["orthoglide_cas.report:_stage_table2", "orthoglide_cas._report_md:stage_report_md"]
    rep = reproduce(tmp_path, samples=201, stages=stages, echo=lambda *a: None)
    assert rep["files"][-2:] == ["report.md", "report.json"]
    text = (tmp_path / "report.md").read_text()
    assert "| T5 | z |" in text and "- `table2.csv`" in text


def test_nested_certificates_with_details(tmp_path):
    doc = {"all_proved": False, "width": 1e-4, "note": "coarse width in reproduce",
           "trajectories": {
               "T1": {"trajectory": "T1", "claims": [
                   {"claim": "workspace", "status": "proved", "detail": "min radicand >= 6e4"},
                   {"claim": "max_abs_error", "status": "proved", "lower_mm": [1.6, 1.8, 1.0],
                    "upper_mm": [1.7, 1.9, 1.1]}]},
               "T5": {"claims": [{"claim": "det_A_nonzero", "status": "disproved",
                                  "detail": "sign change on t in [0.37, 0.38] s"}]}}}
    (tmp_path / "certificates.json").write_text(json.dumps(doc))
    stage_report_md(tmp_path, {"summary": []})
    text = (tmp_path / "report.md").read_text()
    assert "- all_proved: False" in text and "- note: coarse width in reproduce" in text
    assert "1 disproved, 2 proved claims." in text
    assert "| T1 | workspace | proved | min radicand >= 6e4 |" in text
    assert ("| T1 | max_abs_error | proved | lower_mm = [1.6, 1.8, 1]; "
            "upper_mm = [1.7, 1.9, 1.1] |") in text
    assert "| T5 | det_A_nonzero | disproved | sign change on t in [0.37, 0.38] s |" in text
