"""report.md: each section appears exactly when its file exists, in reading order, with the
Table 2 verdict computed from the rows by the rounding rule (26 padded entries to one decimal,
4 to two); the rule itself on hand-made cases; the tables of docs/reproducing.md are the
library's."""

from __future__ import annotations

import json
from decimal import ROUND_HALF_EVEN, Decimal
from pathlib import Path

import pytest

from orthoglide_cas.base.paper import TABLE2, check_entry, round_half_even, table2_decimals
from orthoglide_cas.report import (
    STAGES,
    demote_headings,
    format_conclusion,
    format_fit_residuals,
    format_statistics_fit,
    format_table1_comparison,
    format_table2,
    format_table2_fitted,
    reproduce,
    table1_analysis,
    table2_agreement,
    table2_rows,
    within_rounding,
)

DOCS = Path(__file__).resolve().parents[2] / "docs" / "reproducing.md"
#: The reproduce pipeline's stages, by name (as report.json's ``timings_s`` names them).
STAGE = {stage.__name__.lstrip("_"): stage for stage in STAGES}
stage_report_md = STAGE["stage_report_md"]


@pytest.fixture(scope="module")
def rows():
    return table2_rows()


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
    assert ("Errata in the paper" in heads) == (DOCS.parent / "errata.md").is_file()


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


def test_table2_verdict_counts_the_papers_numbers(tmp_path, rows):
    (tmp_path / "table2.md").write_text("# Table 2\n")
    stage_report_md(tmp_path, {"summary": [], "table2_rows": rows})
    text = (tmp_path / "report.md").read_text()
    assert "**All 26 padded entries**" in text and "**all 4 two-decimal entries**" in text
    assert "8 of 30 agree" in text
    # a row whose max no longer rounds to the entry is counted out, and named
    bad = [dict(r) for r in rows]
    bad[0]["max_mm"] = 1.75  # rounds to 1.8, not the paper's 1.70
    bad[0]["max_verdict"] = check_entry(1.75, bad[0]["paper_max"]).verdict
    stage_report_md(tmp_path, {"summary": [], "table2_rows": bad})
    text = (tmp_path / "report.md").read_text()
    assert "**25 of 26 padded entries**" in text and "Not matched: T1 x max (no)" in text


@pytest.mark.parametrize("value, printed, verdict, rounded", [
    (1.75, "1.70", "no", "1.8"),        # ±0.06 accepted it; an exact binary half: 1.8 either way
    (1.74, "1.70", "yes", "1.7"),
    (1.65, "1.70", "no", "1.6"),        # the float 1.65 is 1.6499999999999999...
    (0.5495443713, "0.50", "yes", "0.5"),   # padded: compared at one decimal
    (0.55, "0.50", "no", "0.6"),        # the float 0.55 is 0.55000000000000004...
    (0.5495443713, "0.55", "yes", "0.55"),  # two decimals
    (0.2636, "0.26", "yes", "0.26"),
    (0.2650001, "0.26", "no", "0.27"),
    ("0.25", "0.20", "yes", "0.2"),     # an exact half: half-even gives 0.2 (flagged tie)
    ("0.35", "0.40", "yes", "0.4"),     # an exact half: half-even gives 0.4
    ("0.45", "0.40", "yes", "0.4"),     # half-up would give 0.5
    ((1.69, 1.71), "1.70", "yes", "1.7"),
    ((0.88495, 0.88503), "0.88", "straddles", "0.88…0.89"),
    ((1.84, 1.86), "1.70", "no", "1.8…1.9"),
])
def test_the_rounding_rule_on_hand_made_cases(value, printed, verdict, rounded):
    c = check_entry(value, printed)
    assert (c.verdict, c.rounded_text()) == (verdict, rounded)
    ends = value if isinstance(value, tuple) else (value,)
    # Decimal(float) and Decimal(str) are exact: a tie is a remainder of exactly one half
    assert c.tie == any(Decimal(v) * 10 ** c.decimals % 1 == Decimal("0.5") for v in ends)


def test_rounding_is_decimals_half_even_on_the_exact_value():
    """An independent route: Decimal(float) is the float's exact value; quantize half-even."""
    import random

    rng = random.Random(5)
    for _ in range(2000):
        v = rng.uniform(0, 4)
        for d in (1, 2):
            ref = Decimal(v).quantize(Decimal(1).scaleb(-d), rounding=ROUND_HALF_EVEN)
            assert round_half_even(v, d) == ref
    for d in (1, 2):  # exact halves of decimal strings
        for n in range(0, 400, 5):
            text = f"{n / 10 ** (d + 1):.{d + 1}f}"
            ref = Decimal(text).quantize(Decimal(1).scaleb(-d), rounding=ROUND_HALF_EVEN)
            assert round_half_even(text, d) == ref


def test_within_rounding_tests_the_rule_and_the_whole_bracket():
    row = {"max_mm": 1.75, "paper_max": "1.70", "mean_mm": 0.2636, "paper_mean": "0.26"}
    assert within_rounding(row) == (False, True)
    row.update(max_mm=1.74, mean_certified_mm=[0.2649, 0.2651])  # the bracket straddles
    assert within_rounding(row) == (True, False)


def test_the_26_4_split_from_the_reproduced_table2(rows):
    padded = [p for name in TABLE2 for pair in TABLE2[name].values() for p in pair
              if p.split(".")[1][1] == "0"]
    others = [p for name in TABLE2 for pair in TABLE2[name].values() for p in pair
              if p.split(".")[1][1] != "0"]
    assert len(padded) == 26 and others == ["0.26", "0.08", "0.47", "0.88"]
    assert all(table2_decimals(p) == 1 for p in padded)
    agree = {1: 0, 2: 0}
    face = 0
    for r in rows:
        for kind in ("max", "mean"):
            printed = TABLE2[r["trajectory"]][r["axis"]][("max", "mean").index(kind)]
            d = 1 if printed in padded else 2
            q = Decimal(r[f"{kind}_mm"]).quantize(Decimal(1).scaleb(-d), ROUND_HALF_EVEN)
            agree[d] += q == Decimal(printed)
            face += Decimal(r[f"{kind}_mm"]).quantize(Decimal("0.01"), ROUND_HALF_EVEN) == \
                Decimal(printed)
    assert agree == {1: 26, 2: 4} and face == 8
    a = table2_agreement(rows)
    assert (a["padded"], a["padded_agree"], a["two_decimal"], a["two_decimal_agree"],
            a["face_value"]) == (26, 26, 4, 4, 8)


def test_the_difference_and_rounded_columns(rows):
    lines = format_table2(rows).splitlines()[2:]
    assert len(lines) == 15
    for r, line in zip(rows, lines, strict=True):
        cells = [c.strip() for c in line.strip("|").split("|")]
        assert cells[:2] == [r["trajectory"], r["axis"]]
        for kind, at in (("max", 2), ("mean", 8)):
            value, printed = r[f"{kind}_mm"], r[f"paper_{kind}"]
            shown, paper, diff, rel, rounded, verdict = cells[at:at + 6]
            assert paper == printed
            assert float(diff) == round(value - float(printed), 3)
            # the relative difference, recomputed from the printed decimal string
            assert rel.endswith(" %")
            assert float(rel[:-2]) == round(100 * (value - float(printed)) / float(printed), 1)
            d = table2_decimals(printed)
            assert Decimal(rounded) == Decimal(value).quantize(Decimal(1).scaleb(-d),
                                                               ROUND_HALF_EVEN)
            assert len(rounded.split(".")[1]) == d and verdict == "yes"
            # the shown value rounds the same way, unambiguously (0.5495, not 0.550)
            assert abs(float(shown) - value) < 10 ** -(len(shown.split(".")[1]))
            assert round_half_even(shown, d) == Decimal(rounded)
    t2x = next(r for r in rows if (r["trajectory"], r["axis"]) == ("T2", "x"))
    assert "| 0.5495 | 0.50 | +0.050 | +9.9 % | 0.5 | yes |" in format_table2([t2x])
    # deviations of up to 19 % from an entry still agree: 0.20 has one significant decimal
    worst = table2_agreement(rows)["largest_relative"]
    t3z = next(r for r in rows if (r["trajectory"], r["axis"]) == ("T3", "z"))
    assert worst["entry"] == "T3 z max" and worst["verdict"] == "yes"
    assert worst["relative"] == (t3z["max_mm"] - 0.2) / 0.2 and -0.2 < worst["relative"] < -0.19
    assert all(abs(r[f"{k}_relative_difference"]) <= abs(worst["relative"])
               for r in rows for k in ("max", "mean"))


def test_certified_table_applies_the_strict_rule_to_the_brackets(tmp_path, rows):
    """table2_certified.md and reproduce's stdout print the rounding rule on the whole bracket:
    T5's mean |dz| bracket at reproduce's width 1e-4 straddles 0.885 and is never 'yes', though
    the loose closeness test (± half a unit + 20 %) accepts it."""
    from orthoglide_cas.base.paper import table2_tolerance
    from orthoglide_cas.report import certify_stage as stage

    context = {"summary": [], "samples": 2001, "table2_rows": rows, "certify_samples": 3}
    stage.stage_certificates(tmp_path, context)
    data = json.loads((tmp_path / "certificates.json").read_text())
    checked = 0
    for r in data["table2_certified"]:
        for kind in ("max", "mean"):
            lo, hi = r[f"{kind}_lower_mm"], r[f"{kind}_upper_mm"]
            printed = r[f"paper_{kind}"]
            d = table2_decimals(printed)
            ends = {Decimal(v).quantize(Decimal(1).scaleb(-d), ROUND_HALF_EVEN) for v in (lo, hi)}
            expected = ("yes" if ends == {Decimal(printed)} else
                        "straddles" if len(ends) > 1 and min(ends) <= Decimal(printed) <= max(ends)
                        else "no")
            assert r[f"paper_{kind}_verdict"] == expected
            # the loose test is only closeness: it may say True where the rule does not
            tol = table2_tolerance(printed)
            assert r[f"paper_{kind}_consistent"] == (lo <= float(printed) + tol
                                                     and hi >= float(printed) - tol)
            checked += 1
    assert checked == 30
    t5z = next(r for r in data["table2_certified"] if (r["trajectory"], r["axis"]) == ("T5", "z"))
    assert t5z["paper_mean_verdict"] == "straddles" and t5z["paper_mean_consistent"]
    line = next(x for x in (tmp_path / "table2_certified.md").read_text().splitlines()
                if x.startswith("| T5 | z |"))
    cells = [c.strip() for c in line.strip("|").split("|")]
    assert cells[-1] == "straddles" and cells[-2] == "+0.6 %"
    assert "within its rounding" not in "\n".join(context["summary"])
    stdout = next(b for b in context["summary"] if b.startswith("Certified bounds"))
    assert "| straddles |" in stdout and "consistent" not in stdout


def test_brackets_stage_refines_a_straddling_entry(tmp_path, rows):
    """At reproduce's width 1e-4 T5's mean |dz| bracket straddles 0.885; the stage certifies
    it again finer and the bracket then rounds to 0.88."""
    from orthoglide_cas.certify import certify_trajectory
    from orthoglide_cas.report.certify_stage import certified_rows

    cert = {"T5": certify_trajectory("T5", width=1e-4, samples=3)}
    (tmp_path / "certificates.json").write_text(json.dumps(
        {"width": 1e-4, "table2_certified": certified_rows(cert, rows)}))
    context = {"summary": [], "table2_rows": [dict(r) for r in rows]}
    STAGE["stage_table2_brackets"](tmp_path, context)
    t5z = next(r for r in context["table2_rows"] if (r["trajectory"], r["axis"]) == ("T5", "z"))
    lo, hi = t5z["mean_certified_mm"]
    assert lo <= t5z["mean_mm"] <= hi and t5z["mean_verdict"] == "yes"
    assert t5z["mean_certified_width"] < 1e-4
    [refined] = context["table2_refined"]
    assert refined["entry"] == "T5 z mean"
    assert check_entry(tuple(refined["bracket_at_reproduce_width"]), "0.88").verdict == \
        "straddles"
    text = (tmp_path / "table2.md").read_text()
    assert text.count("| T") == 15 and "certified mean" in text and "straddled at 0.0001" in text
    assert context["table2_agreement"]["straddles"] == 0
    # reproduce's stdout ends with the verdict on the brackets, not the coarse 'straddles'
    [line] = [b for b in context["summary"] if b.startswith("Table 2 with the certified")]
    assert "T5 z mean straddled at 0.0001" in line and ", yes" in line and "NO" not in line


def test_docs_tables_are_the_librarys(rows):
    """Every table on docs/reproducing.md is regenerated from the library and found verbatim."""
    page = DOCS.read_text()
    a = table1_analysis(table2=rows)
    blocks = {
        "Table 2": format_table2(rows),
        "Eq. 13 against Table 1": format_table1_comparison(a["comparison"]),
        "fitted constants": format_statistics_fit(a["fit"], a["eq13_rms_um"]),
        "residuals": format_fit_residuals(a["fit"]),
        "fitted Table 2": format_table2_fitted(a["fitted"], a["eq13"]),
        "conclusion": format_conclusion(a["conclusion"], a["centers"], list(a["verdicts"])),
    }
    for name, block in blocks.items():
        assert block in page, f"docs/reproducing.md: the {name} table is not the library's"
    # Table 2 is a Markdown table, not pipe text in a code box
    before = page[:page.index(blocks["Table 2"])]
    assert before.count("```") % 2 == 0
    # the prose ratios are the computed ones, rounded
    r = a["ranges"]
    for joint, key in (("drho1", "min_um"), ("drho2", "max_um")):
        lo, hi = r[joint][key]
        assert f"{lo:.1f}–{hi:.1f}×" in page
    lo = min(v[0] for v in r["drho3"].values())
    hi = max(v[1] for v in r["drho3"].values())
    assert f"within {lo:.2f}–{hi:.2f}×" in page
    assert "about twice" not in page


@pytest.mark.parametrize("text, expected", [
    ("# T\n\n## A\n### B", "### A\n#### B"),
    ("## A\n```md\n# code\n```\n#hashtag", "### A\n```md\n# code\n```\n#hashtag"),
    ("###### deep", "###### deep"),
])
def test_demote_headings(text, expected):
    assert demote_headings(text) == expected


def test_report_md_is_last_and_lists_every_stage_file(tmp_path):
    stages = [STAGE["stage_table2"], stage_report_md]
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


def test_eliminations_lead_with_a_summary_and_the_polynomials_go_to_an_appendix(tmp_path):
    gen = {"polynomial": "x**2 + 1", "degree": 18, "terms": 97,
           "factors": [{"degree": 2, "multiplicity": 2, "terms": 4},
                       {"degree": 14, "multiplicity": 1, "terms": 33}]}
    quad = {"polynomial": "rho1**2 - 1", "degree": 2, "terms": 3,
            "factors": [{"degree": 2, "multiplicity": 1, "terms": 3}]}
    facts = {"label": "T1", "solutions": 8, "mode": "+++", "samples": 11,
             "max_abs_difference_mm": 5e-14}
    data = {"xi": {"parts": {"xi": {"generators": [gen]}}, "facts": {}},
            **{f"trajectory_{t}": {"parts": {"upsilon": {"generators": [quad, quad]}},
                                   "facts": dict(facts, label=t)} for t in ("T1", "T2")}}
    (tmp_path / "eliminations.json").write_text(json.dumps(data))
    (tmp_path / "eliminations.md").write_text(
        "# Eliminations\n\n## Trajectories\n\n### T1: T1\n\n- degree 2: `(rho1**2-1)`\n")
    stage_report_md(tmp_path, {"summary": []})
    text = (tmp_path / "report.md").read_text()
    heads = _headings(text)
    assert heads[0] == "Eliminations" and heads[-2] == "Appendix: the eliminated polynomials"
    section = text[text.index("## Eliminations"):text.index("## Appendix")]
    assert "| ξ(X), l = 310 |" in section and "| 18 (97) | (deg 2)² [4 terms] · deg 14" in section
    assert "| Υ (T1, T2) |" in section  # same shape: one row
    assert "`(rho1**2-1)`" not in section and "`(rho1**2-1)`" in text  # polynomial in appendix
    assert "T1: T1" not in text and "#### T1\n" in text
    assert "T1, T2: 8 solutions of Υ each" in section


def test_report_cites_the_paper_and_links_no_missing_page(tmp_path):
    stage_report_md(tmp_path, {"summary": []})
    text = (tmp_path / "report.md").read_text()
    assert "R. Jha, D. Chablat, F. Rouillier, G. Moroz" in text and "hal-01309190" in text
    assert "shared/" not in text
    # every relative Markdown link of the report points at a file of the results folder
    import re
    for target in re.findall(r"\]\(([^)#\s]+)(?:#[^)]*)?\)", text):
        if "://" not in target:
            assert (tmp_path / target).exists(), target


def test_report_findings_and_sections_from_the_stages(tmp_path):
    stages = [STAGE["stage_table2"], STAGE["stage_table1"], stage_report_md]
    rep = reproduce(tmp_path, samples=401, stages=stages, echo=lambda *a: None)
    text = (tmp_path / "report.md").read_text()
    assert _headings(text)[:3] == [
        "Table 2 beside the paper",
        "Table 1 and Fig. 8: the error model against the measurements",
        "The paper's conclusion: singular margin and error"]
    findings = text[text.index("Findings:"):text.index("Contents:")]
    assert "**All 26 padded entries**" in findings and "cannot be reproduced" in findings
    assert "holds for: paper, Eq. 13, fitted model" in findings
    assert (tmp_path / "table2.md").read_text().count("| T") == 15
    assert rep["table2_agreement"]["padded_agree"] == 26
    assert rep["table1"]["fit"]["statistics"] == 45
    assert {"table1.md", "table1.csv", "table2_fitted.csv", "conclusion.md",
            "table2_rounding.csv"} <= set(rep["files"])
