"""Everything about one trajectory (:func:`certify_trajectory`) and enclosures at one time
(:func:`enclose_at`, for checking the numeric code).

The top layer of :mod:`orthoglide_cas.certify`: it runs the path, extrema and projection
certificates on one shared subdivision.
"""

from __future__ import annotations

import math
import time

from flint import arb

from orthoglide_cas import kinematics as kin
from orthoglide_cas.algebra.balls import bounds, coef
from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.base.limits import MAX_CERTIFY_SAMPLES, check_samples
from orthoglide_cas.base.numbers import bounded_int
from orthoglide_cas.certify._claims import DEFAULT_WIDTH, TrajectoryCertificate, check_width
from orthoglide_cas.certify._extrema import certify_extrema
from orthoglide_cas.certify._path import certify_path
from orthoglide_cas.certify._projections import locate_parallel_singularity, projection_certificates
from orthoglide_cas.certify._route import route
from orthoglide_cas.certify._taylor import _AXES, _model_k, _Path, _Tree
from orthoglide_cas.errors import PAPER_SCALE
from orthoglide_cas.mechanisms.orthoglide import PROTOTYPE
from orthoglide_cas.path.trajectory import Circle, paper_trajectory

# --------------------------------------------------------------------------------------
# Enclosures at given times (for checking the numeric code)
# --------------------------------------------------------------------------------------


def enclose_at(traj, t: float, mode="+++", robot=PROTOTYPE, model=None,
               scale: float = PAPER_SCALE) -> dict:
    """Certified enclosures of the kinematic quantities at one time ``t`` (exact float).

    Returns a dict of ``(lower, upper)`` float pairs (or lists of them): ``X``, ``rho``,
    ``rhod``, ``rhodd``, ``detA``, ``detB``, ``dX`` (Eq. 15 × ``scale``); keys that are
    undefined at t (outside the workspace, singular) are missing.

    Parameters
    ----------
    traj : Circle or Segment
        The path (mm, s).
    t : float
        The time, s (read exactly).
    mode : str, optional
        The working mode (three signs).
    robot : Orthoglide, optional
        The Orthoglide (another mechanism is refused).
    model : ErrorModel, optional
        The joint error model of ``dX`` (default Eq. 12 with Eq. 13's constants).
    scale : float, optional
        The factor on Eq. 15 (default the Table 2 convention, 10³: ``dX`` in mm).

    Returns
    -------
    dict
        Key → ``(lower, upper)`` or a list of them, one per coordinate: ``X`` (mm), ``rho``
        (mm), ``rhod`` (mm/s), ``rhodd`` (mm/s²), ``detA``, ``detB``, the radicands ``R1`` …
        ``R3`` (mm²) and ``dX``.

    Examples
    --------
    >>> from orthoglide_cas.path.trajectory import joint_motion
    >>> enc = enclose_at(paper_trajectory("T2"), 0.5)
    >>> m = joint_motion(paper_trajectory("T2"), samples=3)
    >>> lo, hi = enc["rho"][0]
    >>> bool(lo <= m.rho[0, 1] <= hi)
    True
    """
    og, generic = route(robot, "enclose_at")
    if generic is not None:
        return generic(traj, t, mode, model, scale)
    path = _Path(traj, mode, og, model, scale)
    try:
        t = float(t)
    except (TypeError, ValueError):
        raise InputError(f"t must be a number, got {t!r}") from None
    if not math.isfinite(t):
        raise InputError(f"t must be finite, got {t!r}")
    out = path.chain(arb(t), n=3)
    res: dict = {}
    for key in ("X", "rho", "rhod", "rhodd"):
        if key in out:
            res[key] = [bounds(coef(v, 0)) for v in out[key]]
    for key in ("detA", "detB", "R1", "R2", "R3"):
        if key in out:
            res[key] = bounds(coef(out[key], 0))
    if all(f"d{a}" in out for a in _AXES):
        res["dX"] = [bounds(coef(out[f"d{a}"], 0)) for a in _AXES]
    return res


# --------------------------------------------------------------------------------------
# Everything about one trajectory
# --------------------------------------------------------------------------------------


def certify_trajectory(traj, width: float = DEFAULT_WIDTH, mode=None,
                       robot=PROTOTYPE, model=None,
                       scale: float = PAPER_SCALE, samples: int = 101,
                       max_nodes: int = 60000) -> TrajectoryCertificate:
    """All claims about one trajectory: path, extrema, means and projections.

    Parameters
    ----------
    traj : Circle or Segment, or one of ``"T1"`` … ``"T5"``
    width : float
        Relative width of the certified extrema and means (default 1e-6).
    samples : int
        Samples for the point and projection certificates (at most
        :data:`~orthoglide_cas.base.limits.MAX_CERTIFY_SAMPLES`).
    max_nodes : int
        Subdivision budget (subintervals of [0, T], at most 1e6); past it, claims become
        undecided.
    model : ErrorModel, three numbers or None
        As in :func:`certify_extrema`.  With k1 = k2 = k3 = 0 exactly, Eq. 15 vanishes
        identically: on a regular path the max and mean are proved to be exactly 0.
    mode : working mode (default ``+++``; for another mechanism its IKP label, default the
        home's)
    robot : Orthoglide or Mechanism
        Any other mechanism than the Orthoglide gets the path claims of its exact decision,
        the certified extrema and means of
        :func:`~orthoglide_cas.certify.certify_mechanism_extrema` (``max_nodes`` its budget)
        and the IKP/DKP point certificates at the samples (an angle pair's errors as φ in
        rad, :mod:`orthoglide_cas.mechanism.angles`).
    scale : float
        Factor applied to the certified errors (default Table 2's convention,
        :data:`~orthoglide_cas.errors.PAPER_SCALE`).

    Returns
    -------
    TrajectoryCertificate
        Every claim (workspace, det A and det B nonzero, the error extrema and means, the
        point certificates), each ``proved``, ``disproved`` or ``undecided``.

    Examples
    --------
    >>> cert = certify_trajectory("T3", width=1e-3, samples=5)
    >>> cert.all_proved, len(cert.claims)
    (True, 10)
    """
    if isinstance(traj, str):
        traj = paper_trajectory(traj)
    width = check_width(width)
    samples = check_samples(samples, maximum=MAX_CERTIFY_SAMPLES)
    max_nodes = bounded_int(max_nodes, "max_nodes", 1, 10**6)
    start = time.perf_counter()
    og, generic = route(robot, "trajectory")
    if generic is not None:
        return generic(traj, width, mode, model, scale, samples, max_nodes, start)
    robot = og
    mode = "+++" if mode is None else mode
    path = _Path(traj, mode, robot, model, scale)
    tree = _Tree(path, max_nodes=max_nodes)
    claims = certify_path(traj, mode, robot, _tree=tree)
    claims += certify_extrema(traj, width, mode, robot, model, scale, path_claims=claims,
                              _tree=tree)
    if isinstance(traj, Circle):
        claims += projection_certificates(traj, samples, mode, robot)
    det_a = claims[1]
    if det_a.status == "disproved":
        sing = locate_parallel_singularity(traj, mode, robot, _tree=tree)
        if sing is not None:
            det_a.data["singular_configuration"] = sing
    inputs = {"mode": kin.mode_string(path.mode), "leg_length_mm": str(robot.l),
              "k": [str(v) for v in _model_k(model)], "scale": scale,
              "subintervals": tree.count}
    if isinstance(traj, Circle):
        inputs.update(center=list(traj.center), radius=traj.radius, plane=traj.plane,
                      duration=traj.duration)
    return TrajectoryCertificate(path.label, float(width), claims,
                                 time.perf_counter() - start, inputs)

