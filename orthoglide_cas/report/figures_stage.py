"""The ``reproduce`` stage of the figures: the paper's figures in ``results/figures/``.

The figures are drawn by :func:`orthoglide_cas.plotting.save_figures`; this stage reads the
run's options from the context, draws them into the run's folder and records what it wrote
(``context["figures"]``) for report.json and report.md.
"""

from __future__ import annotations

from pathlib import Path

from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.plotting import FIGURE_FORMATS, save_figures, xi_polynomial

__all__ = ["stage_figures"]


def stage_figures(out: Path, context: dict) -> list[str]:
    """The ``reproduce`` stage: the paper's figures into ``out/figures/``.

    Reads ``context["figure_format"]`` (default ``png``), ``context["figure_dpi"]`` (130),
    ``context["samples"]`` and ``context["figure_xi"]`` (default True: overlay ξ(X) from
    :func:`xi_polynomial` when the elimination module is installed); leaves a JSON-able summary
    under ``context["figures"]``.

    Parameters
    ----------
    out : Path
        The reproduce run's output folder; the figures go into ``out/figures/``.
    context : dict
        The stages' shared context (read and updated as above; needs ``summary``, a list).

    Returns
    -------
    list of str
        The files written, relative to ``out`` (``figures/<stem>.<format>``).

    Examples
    --------
    ``orthoglide-cas reproduce --figure-format svg`` runs it with
    ``context["figure_format"] = "svg"``; a format matplotlib cannot write here is refused
    before anything is drawn:

    >>> stage_figures(Path("results"), {"summary": [], "figure_format": "gif"})
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.exceptions.InputError: figure format must be one of png, svg, pdf, got 'gif'
    """
    fmt = context.get("figure_format", "png") or "png"
    if fmt not in FIGURE_FORMATS:
        raise InputError(f"figure format must be one of {', '.join(FIGURE_FORMATS)}, got {fmt!r}")
    polynomial, note = context.get("xi_polynomial"), None
    if polynomial is None and context.get("figure_xi", True):
        try:
            polynomial = xi_polynomial()
        except Exception as exc:  # noqa: BLE001 - the figures must not fail with another stage
            note = f"xi(X) unavailable ({type(exc).__name__}: {exc}); det(A) sheets only"
    items = save_figures(
        Path(out) / "figures", fmt, dpi=int(context.get("figure_dpi", 130)),
        samples=int(context.get("samples", 2001)), polynomial=polynomial,
        levels=int(context.get("figure_levels", 13)),
        resolution=int(context.get("figure_resolution", 161)),
    )
    files = [f"figures/{it['file']}" for it in items]
    context["figures"] = {
        "format": fmt,
        "folder": "figures",
        "singular_surface": (
            ("square-free part of xi(X) from orthoglide_cas.kinematics.singularity (light) and "
             if polynomial is not None else "")
            + "det A(X, IKP(X)) = 0 in the default working mode +++ (dark)"),
        "items": [{"file": f, "caption": it["caption"]} for f, it in zip(files, items,
                                                                            strict=True)],
    }
    if note:
        context["figures"]["note"] = note
    context["summary"].append(f"figures: {len(files)} {fmt.upper()} files in {out}/figures/")
    return files
