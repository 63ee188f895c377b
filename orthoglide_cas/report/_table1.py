"""Table 1 and Fig. 8: Eq. 13 against the measured statistics, the fit to them, its Table 2.

* :func:`table1_comparison` and :func:`table1_ratio_ranges`: the model's min, max and mean
  |Δρ| against Table 1's, and their ratios (:func:`format_table1_comparison`);
* :func:`format_constant`, :func:`format_statistics_fit`, :func:`format_fit_residuals`: the
  constants fitted to Table 1 (:func:`orthoglide_cas.errors.fitting.fit_statistics`), to the
  precision their intervals support, and the residuals;
* :func:`fitted_table2_rows` and :func:`format_table2_fitted`: Table 2 under the fitted
  constants, beside the paper's and Eq. 13's;
* :func:`table1_analysis`: all of it, with the singularity margins and the paper's
  conclusion (``report._conclusion``); ``_stage_table1`` writes ``table1.md``,
  ``table1.csv``, ``table2_fitted.csv`` and ``conclusion.md``.

Re-exported by :mod:`orthoglide_cas.report`.
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np

from orthoglide_cas.base.paper import TABLE2
from orthoglide_cas.errors import PAPER_MODEL, trajectory_errors
from orthoglide_cas.path.trajectory import joint_motion, paper_trajectories
from orthoglide_cas.report._conclusion import (
    _conclusion_markdown,
    _max_over_axes,
    conclusion_rows,
    conclusion_verdict,
    singularity_margins,
)
from orthoglide_cas.report._table2 import DEFAULT_SAMPLES, _signed

__all__ = ["table1_comparison", "table1_ratio_ranges", "format_table1_comparison",
           "format_constant", "format_statistics_fit", "format_fit_residuals",
           "fitted_table2_rows", "format_table2_fitted", "table1_analysis"]


_JOINT_LABEL = {"drho1": "Δρ1", "drho2": "Δρ2", "drho3": "Δρ3"}
_STAT_LABEL = {"min_um": "min", "max_um": "max", "mean_abs_um": "mean |·|"}
#: The same inside a Markdown table cell (a bare | would end the cell).
_STAT_CELL = {"min_um": "min", "max_um": "max", "mean_abs_um": "mean \\|·\\|"}


def table1_comparison(model: list[dict], table1: list[dict]) -> list[dict]:
    """Model statistics against Table 1, per trajectory and joint, with model / Table 1.

    Both in the format of :func:`orthoglide_cas.errors.fitting.data_statistics` (µm).  ``ratio``
    is None where the two have opposite signs; ``constant`` marks a model that is constant
    along the run (T3's Δρ3: the joint is at rest, the model is k1).

    Parameters
    ----------
    model : list of dict
        The model's statistics per trajectory
        (:func:`orthoglide_cas.errors.fitting.model_statistics`), µm.
    table1 : list of dict
        Table 1's (:func:`orthoglide_cas.errors.fitting.table1_statistics`), µm; trajectories
        missing here are skipped.

    Returns
    -------
    list of dict
        One per trajectory and joint: ``trajectory``, ``joint``, ``model_um``, ``table1_um``
        and ``ratio`` (statistic → float or None), ``constant`` (bool).

    Examples
    --------
    >>> from orthoglide_cas.errors.fitting import model_statistics, table1_statistics
    >>> from orthoglide_cas.path.trajectory import joint_motion, paper_trajectory
    >>> m = model_statistics(PAPER_MODEL.k, {"T1": joint_motion(paper_trajectory("T1"))})
    >>> c = table1_comparison(m, table1_statistics())[0]
    >>> c["trajectory"], c["joint"], round(c["model_um"]["min_um"], 1), c["table1_um"]["min_um"]
    ('T1', 'drho1', -1312.7, -280.6)
    >>> round(c["ratio"]["min_um"], 2), round(c["ratio"]["mean_abs_um"], 2)
    (4.68, 3.67)
    """
    measured = {r["trajectory"]: r for r in table1}
    out = []
    for row in model:
        ref = measured.get(row["trajectory"])
        if ref is None:
            continue
        for joint, stats in row.items():
            if not (joint.startswith("d") and isinstance(stats, dict)):
                continue
            ratio = {}
            for key, value in stats.items():
                t = ref[joint][key]
                ratio[key] = value / t if t != 0 and value * t > 0 else None
            out.append({"trajectory": row["trajectory"], "joint": joint,
                        "model_um": dict(stats), "table1_um": dict(ref[joint]),
                        "ratio": ratio,
                        "constant": abs(stats["max_um"] - stats["min_um"])
                        <= 1e-9 * max(abs(stats["max_um"]), abs(stats["min_um"]), 1.0)})
    return out


def _ratio(value) -> str:
    return "—" if value is None else f"{value:.2f}"


def format_table1_comparison(comparison: list[dict]) -> str:
    """Markdown: the model's min, max, mean |Δρ| beside Table 1's, µm, and their ratio.

    Parameters
    ----------
    comparison : list of dict
        From :func:`table1_comparison`.

    Returns
    -------
    str
        A Markdown table, one row per trajectory and joint: per statistic Table 1's value, the
        model's (µm) and their ratio.

    Examples
    --------
    >>> row = {"trajectory": "T1", "joint": "drho1", "ratio": {"min_um": 2.0},
    ...        "model_um": {"min_um": -2.0}, "table1_um": {"min_um": -1.0}}
    >>> print(format_table1_comparison([row]).splitlines()[2])
    | T1 | Δρ1 | -1.0 | -2.0 | 2.00 |
    """
    keys = list(comparison[0]["model_um"]) if comparison else []
    head = ["trajectory", "joint"]
    for key in keys:
        head += [f"{_STAT_CELL.get(key, key)}: Table 1", "model", "ratio"]
    lines = ["| " + " | ".join(head) + " |",
             "|---|---|" + "|".join(["---:"] * (3 * len(keys))) + "|"]
    for c in comparison:
        cells = [c["trajectory"], _JOINT_LABEL.get(c["joint"], c["joint"])]
        for key in keys:
            cells += [f"{c['table1_um'][key]:.1f}", f"{c['model_um'][key]:.1f}",
                      _ratio(c["ratio"][key])]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def table1_ratio_ranges(comparison: list[dict]) -> dict:
    """Per joint and statistic, the smallest and largest model / Table 1 ratio over the runs.

    Runs where the model is constant (a joint at rest) are left out: there the model is k1
    alone, and its ratio says nothing about the rate terms.

    Parameters
    ----------
    comparison : list of dict
        From :func:`table1_comparison`.

    Returns
    -------
    dict
        Joint → statistic → ``(smallest, largest)`` ratio, or None where no run has a ratio.

    Examples
    --------
    >>> row = {"trajectory": "T1", "joint": "drho1", "ratio": {"min_um": 2.0, "max_um": None},
    ...        "model_um": {}, "table1_um": {}}
    >>> table1_ratio_ranges([row, dict(row, ratio={"min_um": 9.0}, constant=True)])
    {'drho1': {'min_um': (2.0, 2.0), 'max_um': None}}
    """
    out: dict = {}
    for c in comparison:
        if c.get("constant"):
            continue
        for key, r in c["ratio"].items():
            slot = out.setdefault(c["joint"], {}).setdefault(key, None)
            if r is not None:
                out[c["joint"]][key] = (r, r) if slot is None else (min(slot[0], r),
                                                                    max(slot[1], r))
    return out


def _format_ranges(ranges: dict) -> str:
    parts = []
    for joint, stats in ranges.items():
        items = [f"{_STAT_LABEL[k]} {lo:.2f}–{hi:.2f}×" for k, v in stats.items()
                 if v is not None for lo, hi in [v]]
        parts.append(f"{_JOINT_LABEL.get(joint, joint)}: " + ", ".join(items))
    return "; ".join(parts)


def format_constant(value: float, low: float, high: float) -> str:
    """A fitted constant to the precision its interval supports: a tenth of the leading
    decimal of the interval's half-width (the digits beyond are optimiser noise).

    Parameters
    ----------
    value : float
        The fitted constant.
    low, high : float
        Its interval; a non-finite or empty width prints ``value`` to three significant digits.

    Returns
    -------
    str
        ``value`` rounded to a tenth of the half-width's leading decimal (``"0"`` when that
        rounds to zero), in exponent notation.

    Examples
    --------
    >>> format_constant(9.9065e-06, -1.27e-05, 3.31e-05)
    '1.0e-05'
    >>> format_constant(-2.3e-10, -8.8e-08, 6e-08)  # k3 of the Table 1 fit: noise
    '0'
    >>> format_constant(-1.50197e-06, -1.572e-06, -1.106e-06), format_constant(1.5, 1.5, 1.5)
    ('-1.50e-06', '1.5')
    """
    half = 0.5 * (high - low)
    if not (math.isfinite(half) and half > 0):
        return f"{value:.3g}"
    quantum = 10.0 ** (math.floor(math.log10(half)) - 1)
    q = round(value / quantum)
    if q == 0:
        return "0"
    exponent = math.floor(math.log10(abs(q * quantum)))
    digits = max(exponent - round(math.log10(quantum)), 0)
    return f"{q * quantum:.{digits}e}"


def format_statistics_fit(fit, paper_rms_um: float) -> str:
    """Markdown: the constants fitted to Table 1's statistics beside Eq. 13's, and the quality.

    ``fit`` is a :class:`orthoglide_cas.errors.fitting.StatisticsFit` (k in m, Eq. 13's unit);
    ``paper_rms_um`` the RMS misfit of Eq. 13's constants on the same statistics.

    Parameters
    ----------
    fit : StatisticsFit
        From :func:`orthoglide_cas.errors.fitting.fit_statistics`.
    paper_rms_um : float
        The RMS misfit of Eq. 13's constants on the same statistics, µm.

    Returns
    -------
    str
        A Markdown table (constant, Eq. 13's value, the fitted value, its profile interval,
        unit), a blank line and one paragraph on the fit's quality.

    Examples
    --------
    >>> from orthoglide_cas.errors.fitting import fit_statistics, model_statistics
    >>> from orthoglide_cas.path.trajectory import joint_motion, paper_trajectory
    >>> m = {"T3": joint_motion(paper_trajectory("T3"), samples=201)}
    >>> fit = fit_statistics(model_statistics((1e-5, 1e-6, 1e-7), m), m)
    >>> print(format_statistics_fit(fit, 100.0).splitlines()[2])
    | k1 | 4e-05 | 1e-05 | [1e-05, 1e-05] | m |
    """
    names = ("k1", "k2", "k3")
    units = ("m", "m/(mm/s)", "m/(mm/s²)")
    lines = ["| constant | Eq. 13 | fitted to Table 1 | profile interval | unit |",
             "|---|---:|---:|---|---|"]
    for j, (name, unit) in enumerate(zip(names, units, strict=False)):
        lines.append(f"| {name} | {PAPER_MODEL.k[j]:.3g} | "
                     f"{format_constant(fit.k[j], fit.low[j], fit.high[j])} | "
                     f"[{fit.low[j]:.3g}, {fit.high[j]:.3g}] | {unit} |")
    res = np.asarray(fit.residual_um)
    target = np.abs(np.asarray(fit.target_um))
    worst = int(np.argmax(np.abs(res)))
    name, joint, stat = fit.labels[worst]
    rel = np.abs(res) / np.where(target > 0, target, np.inf)
    lines += ["", (
        f"RMS residual **{fit.rms_um:.1f} µm** over the {len(res)} statistics (their own RMS "
        f"is {float(np.sqrt(np.mean(target**2))):.1f} µm; Eq. 13's constants miss them by "
        f"{paper_rms_um:.1f} µm RMS). Largest residual {res[worst]:+.1f} µm "
        f"({name} {_JOINT_LABEL.get(joint, joint)} {_STAT_LABEL[stat]}); "
        f"{int((rel <= 0.10).sum())} of {len(res)} statistics within 10 % of Table 1, "
        f"{int((rel <= 0.25).sum())} within 25 %. Active set "
        + ("stable: the fit is the exact least squares of its linear region."
           if fit.stable else "not stable: the minimum sits on a kink of the piecewise "
           "quadratic cost (a boundary between linear regions); the least-squares solution "
           "is reported."))]
    return "\n".join(lines)


def format_fit_residuals(fit) -> str:
    """Markdown: Table 1 against the fitted model, statistic by statistic (µm).

    Parameters
    ----------
    fit : StatisticsFit
        From :func:`orthoglide_cas.errors.fitting.fit_statistics`.

    Returns
    -------
    str
        A Markdown table, one row per trajectory and joint: per statistic Table 1's value, the
        fitted model's and the residual (µm).

    Examples
    --------
    >>> from orthoglide_cas.errors.fitting import fit_statistics, model_statistics
    >>> from orthoglide_cas.path.trajectory import joint_motion, paper_trajectory
    >>> m = {"T3": joint_motion(paper_trajectory("T3"), samples=201)}
    >>> fit = fit_statistics(model_statistics((1e-5, 1e-6, 1e-7), m), m)
    >>> print(format_fit_residuals(fit).splitlines()[2])
    | T3 | Δρ1 | -747.0 | -747.0 | +0.0 | 365.4 | 365.4 | +0.0 | 237.3 | 237.3 | +0.0 |
    """
    head = ["trajectory", "joint"]
    keys = list(fit.rows()[0]["target_um"])
    for key in keys:
        head += [f"{_STAT_CELL.get(key, key)}: Table 1", "fit", "residual"]
    lines = ["| " + " | ".join(head) + " |",
             "|---|---|" + "|".join(["---:"] * (3 * len(keys))) + "|"]
    for r in fit.rows():
        cells = [r["trajectory"], _JOINT_LABEL.get(r["joint"], r["joint"])]
        for key in keys:
            cells += [f"{r['target_um'][key]:.1f}", f"{r['fitted_um'][key]:.1f}",
                      _signed(r["residual_um"][key], 1)]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def fitted_table2_rows(model, motions: dict) -> list[dict]:
    """Table 2 under another error model (same convention), beside the paper and Eq. 13.

    Parameters
    ----------
    model : ErrorModel
        The joint error model (Eq. 12 constants, the Table 2 convention of
        :func:`~orthoglide_cas.errors.trajectory_errors`).
    motions : dict
        Trajectory name (``T1`` … ``T5``) → its
        :class:`~orthoglide_cas.path.trajectory.JointMotion`.

    Returns
    -------
    list of dict
        One row per trajectory and axis: ``trajectory``, ``axis``, ``max_mm`` and ``mean_mm``
        under ``model`` (floats), ``paper_max`` and ``paper_mean`` (Table 2's printed strings).

    Examples
    --------
    >>> from orthoglide_cas.path.trajectory import joint_motion, paper_trajectory
    >>> rows = fitted_table2_rows(PAPER_MODEL, {"T3": joint_motion(paper_trajectory("T3"))})
    >>> rows[0]["axis"], round(rows[0]["max_mm"], 3), rows[0]["paper_max"]
    ('x', 1.261, '1.30')
    """
    rows = []
    for name, motion in motions.items():
        res = trajectory_errors(motion, model)
        for i, axis in enumerate("xyz"):
            pmax, pmean = TABLE2[name][axis]
            rows.append({"trajectory": name, "axis": axis, "max_mm": res.max_mm[i],
                         "mean_mm": res.mean_mm[i], "paper_max": pmax, "paper_mean": pmean})
    return rows


def format_table2_fitted(fitted: list[dict], eq13: list[dict]) -> str:
    """Markdown: the paper's Table 2, Eq. 13's reproduction and the fitted model's, side by side.

    Parameters
    ----------
    fitted : list of dict
        From :func:`fitted_table2_rows` under the fitted model.
    eq13 : list of dict
        The same rows under Eq. 13's constants (:func:`table2_rows` or
        :func:`fitted_table2_rows`), matched by trajectory and axis.

    Returns
    -------
    str
        A Markdown table: per trajectory and axis the max and mean of the paper, Eq. 13 and
        the fitted model (mm).

    Examples
    --------
    >>> row = {"trajectory": "T1", "axis": "x", "max_mm": 1.0, "mean_mm": 0.5,
    ...        "paper_max": "1.70", "paper_mean": "0.60"}
    >>> print(format_table2_fitted([row], [dict(row, max_mm=1.65)]).splitlines()[2])
    | T1 | x | 1.70 | 1.650 | 1.000 | 0.60 | 0.500 | 0.500 |
    """
    ref = {(r["trajectory"], r["axis"]): r for r in eq13}
    lines = ["| trajectory | axis | max: paper | Eq. 13 | fitted | mean: paper | Eq. 13 | "
             "fitted |", "|---|---|---:|---:|---:|---:|---:|---:|"]
    for r in fitted:
        e = ref[(r["trajectory"], r["axis"])]
        lines.append(f"| {r['trajectory']} | {r['axis']} | {r['paper_max']} | "
                     f"{e['max_mm']:.3f} | {r['max_mm']:.3f} | {r['paper_mean']} | "
                     f"{e['mean_mm']:.3f} | {r['mean_mm']:.3f} |")
    return "\n".join(lines)


def _fit_discussion(fit, comparison: list[dict], motions: dict) -> str:
    """What the fit says, every number from the fit, Table 1 and the motions."""
    names = ("k1", "k2", "k3")
    outside = [n for j, n in enumerate(names)
               if not fit.low[j] <= PAPER_MODEL.k[j] <= fit.high[j]]
    zero = [n for j, n in enumerate(names) if fit.low[j] <= 0.0 <= fit.high[j]]
    k3_um = [abs(fit.k[2]) * 1e6 * float(np.abs(m.rhodd).max()) for m in motions.values()]
    eq13_um = [PAPER_MODEL.k[2] * 1e6 * float(np.abs(m.rhodd).max()) for m in motions.values()]
    t1 = {(c["trajectory"], c["joint"]): c["table1_um"] for c in comparison}
    joints = list(dict.fromkeys(c["joint"] for c in comparison))
    rest = [(name, joints[i]) for name, m in motions.items() for i in range(len(joints))
            if float(np.abs(m.rhod[i]).max()) <= 1e-9 * float(np.abs(m.rhod).max())
            and (name, joints[i]) in t1]
    size = float(np.sqrt(np.mean(np.square(fit.target_um))))
    text = (
        f"How well three constants shared by the joints can match {len(fit.labels)} "
        f"statistics: the RMS residual ({fit.rms_um:.0f} µm) is {fit.rms_um / size:.0%} of the "
        f"statistics' own RMS ({size:.0f} µm), where Table 1 prints them to 0.1 µm. "
        f"The fit has k2 {'<' if fit.k[1] < 0 else '>'} 0 and its acceleration term reaches "
        f"only {max(k3_um):.0f} µm (Eq. 13's: {max(eq13_um):.0f} µm)"
        + (f"; {', '.join(zero)} {'is' if len(zero) == 1 else 'are'} indistinguishable from "
           "0 within the profile interval" if zero else "")
        + (f"; Eq. 13's {', '.join(outside)} lie{'s' if len(outside) == 1 else ''} outside "
           "the profile interval" if outside else "")
        + ". The statistics hardly see k3: the extremes of the velocity term are attained "
        "where ρ̈ = 0, so k3 moves them only at second order. The measured ranges are "
        "asymmetric in ways one shared model cannot follow for every joint at once (T1: Δρ1 "
        f"from {t1[('T1', 'drho1')]['min_um']:.1f} to {t1[('T1', 'drho1')]['max_um']:.1f} µm, "
        f"Δρ2 from {t1[('T1', 'drho2')]['min_um']:.1f} to {t1[('T1', 'drho2')]['max_um']:.1f} "
        "µm)")
    for name, joint in rest:
        r = next(r for r in fit.rows() if (r["trajectory"], r["joint"]) == (name, joint))
        text += (f", and on {name} {_JOINT_LABEL.get(joint, joint)}'s joint is at rest: "
                 f"the model is the constant k1, min = max = mean |·| = "
                 f"{r['fitted_um']['max_um']:.1f} µm, where Table 1 has "
                 f"{r['target_um']['min_um']:.1f}, {r['target_um']['max_um']:.1f} and "
                 f"{r['target_um']['mean_abs_um']:.1f} µm")
    return text + (". Per-joint constants or a friction term (`orthoglide-cas fit --model "
                   "friction`) could do better; Eq. 12 has neither, and without the samples "
                   "of Fig. 7 no fit can be checked against the measurements themselves.")


_NOT_REPRODUCIBLE = (
    "Fig. 7 (the joint errors measured on the prototype) and Table 1 (their min, max and mean "
    "|Δρ|) are measurements: the paper publishes neither the samples nor the controller "
    "settings that produced them, so no computation here reproduces them. Table 1 is used as "
    "published data (`orthoglide_cas.base.paper.TABLE1`) to test the error model, and Fig. 8's "
    "measured curves cannot be redrawn: the figures stage draws the model with Table 1's min "
    "and max as lines.")


def table1_analysis(samples: int = DEFAULT_SAMPLES, table2: list[dict] | None = None) -> dict:
    """Eq. 13 against Table 1, the fit to Table 1, its Table 2, and the singularity margins.

    Parameters
    ----------
    samples : int
        Uniform samples per trajectory.
    table2 : list of dict, optional
        :func:`table2_rows` already computed (Eq. 13's Table 2); recomputed if absent.

    Returns
    -------
    dict
        ``motions``, ``comparison`` (:func:`table1_comparison`), ``ranges``
        (:func:`table1_ratio_ranges`), ``eq13_rms_um``, ``fit``
        (:class:`~orthoglide_cas.errors.fitting.StatisticsFit`), ``fitted`` and ``eq13``
        (Table 2 rows), ``margins``, ``conclusion`` (:func:`conclusion_rows`) and
        ``verdicts`` (:func:`conclusion_verdict` per source), ``centers``.

    Examples
    --------
    >>> a = table1_analysis(samples=401)
    >>> a["conclusion"][0]["trajectory"], a["conclusion"][-1]["trajectory"]
    ('T5', 'T3')
    """
    from orthoglide_cas.errors.fitting import fit_statistics, model_statistics, table1_statistics

    trajectories = paper_trajectories()
    motions = {n: joint_motion(t, samples=samples) for n, t in trajectories.items()}
    table1 = table1_statistics()
    comparison = table1_comparison(model_statistics(PAPER_MODEL.k, motions), table1)
    misfit = [c["model_um"][k] - c["table1_um"][k] for c in comparison for k in c["model_um"]]
    fit = fit_statistics(table1, motions)
    fitted = fitted_table2_rows(fit.fitted_model, motions)
    eq13 = table2 or fitted_table2_rows(PAPER_MODEL, motions)
    margins = singularity_margins(motions)
    sources = {"paper": {n: max(float(p) for p, _ in TABLE2[n].values()) for n in TABLE2},
               "Eq. 13": _max_over_axes(eq13, "max_mm"),
               "fitted model": _max_over_axes(fitted, "max_mm")}
    conclusion = conclusion_rows(margins, sources)
    return {"samples": samples, "motions": motions, "comparison": comparison,
            "ranges": table1_ratio_ranges(comparison),
            "eq13_rms_um": float(np.sqrt(np.mean(np.square(misfit)))), "fit": fit,
            "fitted": fitted, "eq13": eq13, "margins": margins, "conclusion": conclusion,
            "verdicts": {src: conclusion_verdict(conclusion, src) for src in sources},
            "centers": {n: t.center for n, t in trajectories.items()}}


def _eq13_discussion(a: dict) -> str:
    """What Eq. 13 against Table 1 shows, every number computed."""
    k1_um = PAPER_MODEL.k1 * 1e6
    acc = {n: PAPER_MODEL.k3 * 1e6 * np.abs(m.rhodd).max(axis=1) for n, m in a["motions"].items()}
    vel = {n: PAPER_MODEL.k2 * 1e6 * np.abs(m.rhod).max(axis=1) for n, m in a["motions"].items()}
    top = max(acc, key=lambda n: acc[n][0])
    text = ("model / Table 1, smallest–largest over the five trajectories: "
            + _format_ranges(a["ranges"]) + ". '—': opposite signs.")
    for c in a["comparison"]:
        if c.get("constant"):
            t = c["table1_um"]
            text += (f" Left out of these ranges: {c['trajectory']} {_JOINT_LABEL[c['joint']]}, "
                     f"whose joint is at rest: the model is the constant k1 = {k1_um:g} µm, "
                     f"against a measured {t['min_um']:.1f} … {t['max_um']:.1f} µm.")
    return text + (
        f" The acceleration term dominates: k3 |ρ̈1| reaches {acc[top][0]:.0f} µm on {top}, "
        f"k2 |ρ̇1| only {vel[top][0]:.0f} µm, k1 is {k1_um:g} µm.")


def _table1_markdown(a: dict) -> str:
    fit = a["fit"]
    md = [
        "# Table 1 and Fig. 8: the error model against the measurements", "",
        _NOT_REPRODUCIBLE, "",
        "## Eq. 13 against Table 1", "",
        "The model of Eq. 12 with the constants of Eq. 13, in the convention that reproduces "
        "Table 2 (output read as metres; here in µm), along the same joint motions "
        f"({a['samples']} samples): its min, max and time-averaged |Δρ| beside Table 1's.", "",
        format_table1_comparison(a["comparison"]), "",
        _eq13_discussion(a), "",
        "## The constants fitted to Table 1", "",
        "Table 1 gives statistics, not samples, so the fit is to them: the model's min, max "
        "and mean |Δρ| along the five joint motions are functions of (k1, k2, k3), linear "
        "where the sample attaining each extreme and the sign pattern of Δρ stay fixed, "
        "piecewise linear overall (mean |·| is not linear where Δρ changes sign). The squared "
        "residuals are minimised by nonlinear least squares (scipy `least_squares` from "
        f"{fit.starts} starts, then the exact active-set iteration; "
        "`orthoglide_cas.errors.fitting.fit_statistics`). Profile interval: where the best RSS "
        "over "
        f"the other constants has risen by RSS/({len(fit.labels)} − {len(fit.terms)}), about "
        "one standard deviation if the misfit were noise, which it is not.", "",
        format_statistics_fit(fit, a["eq13_rms_um"]), "",
        _fit_discussion(fit, a["comparison"], a["motions"]), "",
        "Residuals, statistic by statistic (fit − Table 1, µm):", "",
        format_fit_residuals(fit), "",
        "## Table 2 under the fitted constants", "",
        "Eq. 15 with the fitted k's, same convention (10³ × the output, mm), beside the "
        "paper's Table 2 and its reproduction with Eq. 13's constants:", "",
        format_table2_fitted(a["fitted"], a["eq13"]), "",
    ]
    return "\n".join(md)


def _stage_table1(out: Path, context: dict) -> list[str]:
    a = table1_analysis(context.get("samples", DEFAULT_SAMPLES), context.get("table2_rows"))
    fit, comparison, ranges, fitted = a["fit"], a["comparison"], a["ranges"], a["fitted"]
    paper_rms, conclusion, verdicts = a["eq13_rms_um"], a["conclusion"], a["verdicts"]
    (out / "table1.md").write_text(_table1_markdown(a))
    (out / "conclusion.md").write_text(_conclusion_markdown(a))

    with open(out / "table1.csv", "w", newline="") as fh:
        writer = csv.writer(fh)
        writer.writerow(["trajectory", "joint", "statistic", "table1_um", "eq13_um",
                         "eq13_over_table1", "fitted_um", "fit_residual_um"])
        fitted_by = {(n, j, st): (f, r) for (n, j, st), f, r in
                     zip(fit.labels, fit.fitted_um, fit.residual_um, strict=True)}
        for c in comparison:
            for key in c["model_um"]:
                f, r = fitted_by[(c["trajectory"], c["joint"], key)]
                writer.writerow([c["trajectory"], c["joint"], key, c["table1_um"][key],
                                 f"{c['model_um'][key]:.6f}",
                                 "" if c["ratio"][key] is None else f"{c['ratio'][key]:.6f}",
                                 f"{f:.6f}", f"{r:.6f}"])
    with open(out / "table2_fitted.csv", "w", newline="") as fh:
        writer = csv.writer(fh)
        writer.writerow(["trajectory", "axis", "max_mm", "mean_mm", "paper_max", "paper_mean"])
        for r in fitted:
            writer.writerow([r["trajectory"], r["axis"], f"{r['max_mm']:.6f}",
                             f"{r['mean_mm']:.6f}", r["paper_max"], r["paper_mean"]])
    context["table1"] = {
        "eq13_vs_table1": comparison,
        "ratio_ranges": {j: {k: list(v) if v else None for k, v in d.items()}
                         for j, d in ranges.items()},
        "eq13_rms_um": paper_rms,
        "fit": fit.as_dict(),
        "table2_fitted": fitted,
        "conclusion": {"rows": conclusion, "verdicts": verdicts},
    }
    k = ", ".join(format_constant(v, lo, hi)
                  for v, lo, hi in zip(fit.k, fit.low, fit.high, strict=True))
    context["summary"].append(
        f"Table 1: Eq. 13 gives {_format_ranges(ranges)} of the measured statistics; fitted "
        f"k = ({k}) m, RMS residual {fit.rms_um:.1f} µm (Eq. 13: {paper_rms:.1f} µm).")
    return ["table1.md", "table1.csv", "table2_fitted.csv", "conclusion.md"]
