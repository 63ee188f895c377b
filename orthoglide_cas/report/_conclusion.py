"""The paper's conclusion against the singularity margins (``conclusion.md``).

:func:`singularity_margins` gives each motion's smallest |relative det A|;
:func:`conclusion_rows` orders the trajectories by it beside each source's largest Table 2
maximum, :func:`conclusion_verdict` tests the paper's two claims on them and
:func:`format_conclusion` writes the table.  ``report._table1`` computes them
(:func:`~orthoglide_cas.report.table1_analysis`) and its ``_stage_table1`` writes the page.

Re-exported by :mod:`orthoglide_cas.report`.
"""

from __future__ import annotations

import numpy as np

__all__ = ["singularity_margins", "conclusion_rows", "conclusion_verdict", "format_conclusion"]


def singularity_margins(motions: dict) -> dict[str, float]:
    """Per motion, the smallest |relative det A| along it: 1 at the isotropic pose, 0 on a
    parallel singularity (:func:`orthoglide_cas.kinematics.relative_det_a`, the sine-like
    volume of the three legs the feasibility chain tests).

    Parameters
    ----------
    motions : dict
        Trajectory name → its :class:`~orthoglide_cas.path.trajectory.JointMotion`.

    Returns
    -------
    dict of str to float
        Name → the minimum over the samples of |relative det A|, in [0, 1].

    Examples
    --------
    >>> from orthoglide_cas.path.trajectory import joint_motion, paper_trajectory
    >>> m = {n: joint_motion(paper_trajectory(n), samples=201) for n in ("T3", "T5")}
    >>> {n: round(v, 3) for n, v in singularity_margins(m).items()}
    {'T3': 0.975, 'T5': 0.111}
    """
    from orthoglide_cas import kinematics as kin

    return {name: float(np.abs(kin.relative_det_a(m.X, m.rho)).min())
            for name, m in motions.items()}


def conclusion_rows(margins: dict, errors: dict[str, dict[str, float]]) -> list[dict]:
    """Trajectories by singularity margin, with their largest Table 2 maximum per source.

    ``errors`` maps a source name (``"paper"``, ``"Eq. 13"``, ...) to {trajectory: max mm}.

    Parameters
    ----------
    margins : dict
        Trajectory name → its singularity margin (:func:`singularity_margins`).
    errors : dict of str to dict of str to float
        Source name → {trajectory: largest Table 2 maximum, mm}; every source has every
        trajectory of ``margins``.

    Returns
    -------
    list of dict
        One row per trajectory, smallest margin first: ``trajectory``, ``margin`` and one key
        per source with its error (mm).

    Examples
    --------
    >>> rows = conclusion_rows({"T3": 0.9, "T1": 0.3}, {"paper": {"T1": 1.8, "T3": 1.3}})
    >>> rows[0]
    {'trajectory': 'T1', 'margin': 0.3, 'paper': 1.8}
    """
    order = sorted(margins, key=margins.get)
    return [{"trajectory": n, "margin": margins[n], **{k: v[n] for k, v in errors.items()}}
            for n in order]


def conclusion_verdict(rows: list[dict], source: str) -> dict:
    """Does ``source``'s largest error sit at the smallest margin, its smallest at the largest,
    and do the errors fall as the margin grows?  Rows as from :func:`conclusion_rows`.

    Parameters
    ----------
    rows : list of dict
        From :func:`conclusion_rows` (smallest margin first).
    source : str
        The error source to judge (a key of the rows).

    Returns
    -------
    dict
        ``largest_at_smallest_margin`` and ``smallest_at_largest_margin`` (bool), and
        ``inversions``: the pairs of consecutive trajectories ``(a, b)`` whose error grows
        from ``a`` to ``b`` although ``b``'s margin is larger.

    Examples
    --------
    >>> rows = conclusion_rows({"T1": 0.3, "T2": 0.5, "T3": 0.9},
    ...                        {"e": {"T1": 1.8, "T2": 1.9, "T3": 1.3}})
    >>> v = conclusion_verdict(rows, "e")
    >>> v["largest_at_smallest_margin"], v["smallest_at_largest_margin"], v["inversions"]
    (False, True, [('T1', 'T2')])
    """
    values = [r[source] for r in rows]
    inversions = [(rows[i]["trajectory"], rows[i + 1]["trajectory"])
                  for i in range(len(rows) - 1) if values[i + 1] > values[i]]
    return {"largest_at_smallest_margin": values[0] == max(values),
            "smallest_at_largest_margin": values[-1] == min(values),
            "inversions": inversions}


def format_conclusion(rows: list[dict], centers: dict, sources: list[str]) -> str:
    """Markdown: trajectory → margin → largest Table 2 maximum, and whether the ordering holds.

    Parameters
    ----------
    rows : list of dict
        From :func:`conclusion_rows`.
    centers : dict
        Trajectory name → its centre (mm, three numbers).
    sources : list of str
        The error sources to show, in column order (``"paper"`` printed with two decimals).

    Returns
    -------
    str
        A Markdown table, a blank line, then one verdict line per source
        (:func:`conclusion_verdict`).

    Examples
    --------
    >>> rows = conclusion_rows({"T1": 0.3, "T3": 0.9}, {"paper": {"T1": 1.8, "T3": 1.3}})
    >>> text = format_conclusion(rows, {"T1": (-80, -80, -140), "T3": (0, 0, 0)}, ["paper"])
    >>> print(text.splitlines()[2])
    | T1 | (-80, -80, -140) | 180.0 | 0.300 | 1.80 |
    >>> text.splitlines()[-1].endswith("errors fall as the margin grows: yes (ties allowed).")
    True
    """
    head = ("| trajectory | centre (mm) | distance from the isotropic pose (mm) | "
            "min \\|det A\\| (relative) | " + " | ".join(f"max error: {s} (mm)" for s in sources)
            + " |")
    lines = [head, "|---|---|---:|---:|" + "|".join(["---:"] * len(sources)) + "|"]
    for r in rows:
        c = centers[r["trajectory"]]
        lines.append(f"| {r['trajectory']} | ({', '.join(f'{v:g}' for v in c)}) | "
                     f"{float(np.linalg.norm(c)):.1f} | {r['margin']:.3f} | "
                     + " | ".join(f"{r[s]:.3f}" if s != "paper" else f"{r[s]:.2f}"
                                  for s in sources) + " |")
    lines.append("")
    for s in sources:
        v = conclusion_verdict(rows, s)
        inv = ", ".join(f"{a} < {b}" for a, b in v["inversions"])
        lines.append(
            f"- {s}: largest error at the smallest margin ({rows[0]['trajectory']}): "
            f"{'yes' if v['largest_at_smallest_margin'] else 'NO'}; smallest at the largest "
            f"margin ({rows[-1]['trajectory']}): "
            f"{'yes' if v['smallest_at_largest_margin'] else 'NO'}; errors fall as the margin "
            "grows: " + ("yes (ties allowed)" if not inv else f"no, inverted: {inv}") + ".")
    return "\n".join(lines)


def _max_over_axes(rows: list[dict], key: str) -> dict[str, float]:
    out: dict[str, float] = {}
    for r in rows:
        value = float(r[key]) if not isinstance(r[key], str) else float(r[key])
        out[r["trajectory"]] = max(out.get(r["trajectory"], 0.0), value)
    return out


def _conclusion_discussion(rows: list[dict], centers: dict, verdicts: dict) -> str:
    nearest_iso = min(centers, key=lambda n: float(np.linalg.norm(centers[n])))
    holds = [s for s, v in verdicts.items()
             if v["largest_at_smallest_margin"] and v["smallest_at_largest_margin"]]
    text = (f"The trajectory nearest the isotropic pose ({nearest_iso}) "
            + ("is" if rows[-1]["trajectory"] == nearest_iso else "is not")
            + " the one with the largest margin. ")
    text += ("The paper's two claims (largest error at the smallest margin, smallest at the "
             "largest) hold for " + (("all of: " if len(holds) == len(verdicts) else "")
                                     + ", ".join(holds) if holds else "none of the sources")
             + ". ")
    return text + ("Table 2 is the model's projection, not a measurement, so this is a "
                   "statement about dX/dρ along the paths weighted by the joint-error model, "
                   "not a measured finding.")


def _conclusion_markdown(a: dict) -> str:
    md = [
        "# The paper's conclusion: singular margin and error", "",
        "The paper concludes that the trajectory closest to the singular surface has the "
        "largest error and the one closest to the isotropic posture the smallest. The margin "
        "here is the smallest |relative det A| along the path (the sine-like volume of the "
        "three legs: 1 at the isotropic pose X = 0, where the legs are orthogonal, 0 on a "
        "parallel singularity; `orthoglide_cas.kinematics.relative_det_a`), the error the "
        "largest of a trajectory's three Table 2 maxima.", "",
        format_conclusion(a["conclusion"], a["centers"], list(a["verdicts"])), "",
        _conclusion_discussion(a["conclusion"], a["centers"], a["verdicts"]), "",
    ]
    return "\n".join(md)
