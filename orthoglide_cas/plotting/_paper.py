"""All of the paper's figures (private part of :mod:`orthoglide_cas.plotting`): the joint
motions of T1-T5, each figure in turn, and the files they are written to."""

from __future__ import annotations

from pathlib import Path

from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.mechanisms.orthoglide import (
    PROTOTYPE,
    Orthoglide,
    check_robot,
)
from orthoglide_cas.path.trajectory import JointMotion, joint_motion, paper_trajectories
from orthoglide_cas.plotting._errors import plot_cartesian_errors, plot_joint_errors
from orthoglide_cas.plotting._motion import (
    plot_cartesian_accelerations,
    plot_cartesian_velocities,
    plot_joint_motion,
)
from orthoglide_cas.plotting._workspace import plot_workspace

#: File formats ``reproduce --figure-format`` accepts.
FIGURE_FORMATS = ("png", "svg", "pdf")


# --------------------------------------------------------------------------------------------
# All figures, files, and the reproduce stage


def paper_motions(samples: int = 2001, robot: Orthoglide = PROTOTYPE) -> dict[str, JointMotion]:
    """The joint motions of T1…T5, by name.

    Parameters
    ----------
    samples : int, optional
        Uniform samples per trajectory.
    robot : Orthoglide, optional
        The robot the trajectories run on (default the paper's prototype).

    Returns
    -------
    dict of str to JointMotion
        ``T1`` … ``T5`` → :func:`~orthoglide_cas.path.trajectory.joint_motion` of the paper's
        circle.

    Examples
    --------
    >>> list(paper_motions(samples=11))
    ['T1', 'T2', 'T3', 'T4', 'T5']
    """
    return {name: joint_motion(traj, samples=samples, robot=robot)
            for name, traj in paper_trajectories().items()}


#: (file stem, caption) of each figure :func:`paper_figures` draws, in order.
FIGURES = (
    ("fig3_workspace", "Fig. 3: workspace, parallel singular surface and the circles T1–T5"),
    ("fig4_cartesian_velocities", "Fig. 4: Cartesian velocities along T1–T5"),
    ("fig5_cartesian_accelerations", "Fig. 5: Cartesian accelerations along T1–T5"),
    ("fig6_joint_motion", "Fig. 6: joint positions, velocities and accelerations, T1–T5"),
    ("fig8_joint_errors", "Fig. 8: modeled joint errors along T1–T5 (with Table 1's range)"),
    ("fig9_cartesian_errors", "Fig. 9: Cartesian errors along T1–T5 (Eq. 15)"),
)


def paper_figures(samples: int = 2001, polynomial=None, levels: int = 13,
                  resolution: int = 161, only=None):
    """Yield ``(stem, caption, figure)`` for each of the paper's figures, one at a time.

    ``only``: an optional collection of stems (``"fig3_workspace"``, ...) to draw.

    Parameters
    ----------
    samples : int, optional
        Samples per trajectory.
    polynomial : sympy expression or callable, optional
        ξ(X) for Fig. 3 (see :func:`plot_workspace`).
    levels, resolution : int, optional
        Fig. 3's slices per axis and grid points per slice.
    only : collection of str, optional
        Draw only these figures (stems such as ``"fig3_workspace"``); default all.

    Examples
    --------
    >>> [stem for stem, _, _ in paper_figures(samples=21, levels=2, resolution=21)][:2]
    ['fig3_workspace', 'fig4_cartesian_velocities']
    """
    motions = paper_motions(samples)
    builders = (
        lambda: plot_workspace(polynomial=polynomial, levels=levels, resolution=resolution),
        lambda: plot_cartesian_velocities(motions),
        lambda: plot_cartesian_accelerations(motions),
        lambda: plot_joint_motion(motions),
        lambda: plot_joint_errors(motions),
        lambda: plot_cartesian_errors(motions),
    )
    stems = [stem for stem, _ in FIGURES]
    unknown = set(only or ()) - set(stems)
    if unknown:
        raise InputError(f"unknown figures {sorted(unknown)}; choose from {', '.join(stems)}")
    for (stem, caption), build in zip(FIGURES, builders, strict=True):
        if only is None or stem in only:
            yield stem, caption, build()


def save_figures(out: str | Path, fmt: str = "png", dpi: int = 130, samples: int = 2001,
                 polynomial=None, levels: int = 13, resolution: int = 161,
                 progress: bool | None = None, only=None) -> list[dict]:
    """Draw every paper figure into ``out`` as ``fmt``; returns ``[{file, caption}, ...]``.

    Parameters
    ----------
    out : folder (created if missing)
    fmt : {"png", "svg", "pdf"}
    dpi : int
        Resolution of PNG files.
    samples : int
        Samples per trajectory.
    polynomial : optional ξ(X), see :func:`plot_workspace`.
    levels, resolution : Fig. 3's slicing.
    progress : bool or None
        tqdm bar: ``None`` shows it on a terminal only.
    only : collection of str, optional
        Draw only these figures (stems as in the file names).

    Returns
    -------
    list of dict
        One per figure drawn, in order: ``file`` (its name in ``out``) and ``caption``.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     items = save_figures(d, "pdf", samples=21, progress=False,
    ...                          only={"fig4_cartesian_velocities"})
    ...     [(it["file"], Path(d, it["file"]).read_bytes()[:5]) for it in items]
    [('fig4_cartesian_velocities.pdf', b'%PDF-')]
    """
    from tqdm import tqdm

    if fmt not in FIGURE_FORMATS:
        raise InputError(f"figure format must be one of {', '.join(FIGURE_FORMATS)}, got {fmt!r}")
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    items = []
    total = len(FIGURES) if only is None else len(set(only))
    bar = tqdm(paper_figures(samples, polynomial, levels, resolution, only), total=total,
               desc="figures", unit="fig", disable=None if progress is None else not progress,
               leave=False)
    for stem, caption, fig in bar:
        name = f"{stem}.{fmt}"
        fig.savefig(out / name, dpi=dpi, metadata=_metadata(fmt, caption))
        items.append({"file": name, "caption": caption})
    return items


def _metadata(fmt: str, caption: str) -> dict:
    from orthoglide_cas.base.version import __version__

    creator = f"orthoglide-cas {__version__}"
    if fmt == "png":
        return {"Title": caption, "Software": creator}
    if fmt == "svg":
        return {"Title": caption, "Creator": creator, "Date": None}
    return {"Title": caption, "Creator": creator, "CreationDate": None}


def xi_polynomial(robot: Orthoglide = PROTOTYPE):
    """The square-free part of ξ(X) for ``robot``'s leg length, from
    :mod:`orthoglide_cas.kinematics.singularity`, or None.

    ``None`` when the elimination module is not installed.  ξ(X) is the sphere ``‖X‖² = l²``
    squared times a degree-14 surface; the square-free part (their product) changes sign across
    every sheet, which is what contouring needs.

    Parameters
    ----------
    robot : Orthoglide, optional
        Its leg length ``l`` (mm) enters ξ.

    Returns
    -------
    sympy.Expr or None
        A polynomial in x, y, z of degree 16 (:data:`X_SYMBOLS`), or None.

    Examples
    --------
    >>> import sympy as sp
    >>> from orthoglide_cas.mechanisms.orthoglide import X_SYMBOLS
    >>> p = xi_polynomial()
    >>> p is None or sp.Poly(p, *X_SYMBOLS).total_degree() == 16
    True
    """
    try:
        from orthoglide_cas.kinematics.singularity import xi
    except ImportError:
        return None
    import sympy as sp

    _, factors = xi(check_robot(robot).l).factors()[0]
    return sp.Mul(*[f for f, _ in factors])
