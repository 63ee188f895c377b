"""Certificates for any mechanism: the path claims from the exact decision, Krawczyk point
boxes from the generic solvers.

The Orthoglide's certificates (Taylor models in t, its closed forms) run for the Orthoglide
and any mechanism with its equations; every other :class:`~orthoglide_cas.mechanism.Mechanism`
comes here:

* :func:`certify_mechanism_path`: the claims ``workspace``, ``det_A_nonzero`` and
  ``det_B_nonzero`` of :func:`~orthoglide_cas.certify.certify_path`, read from the exact
  decision :func:`orthoglide_cas.path.feasibility.decide_path` (exact root isolation of the
  serial- and pose-singularity projections on the path, a Krawczyk tube along the branch):
  ``proved`` when it says ``ok``, ``disproved`` with its detail where it finds the failure,
  ``undecided`` where it gives no decision;
* :func:`certify_mechanism_ikp` / :func:`certify_mechanism_dkp`: the Krawczyk boxes of
  :func:`orthoglide_cas.kinematics.solvers.ikp_solutions` / ``dkp_solutions`` (or of a given numeric
  solution, :func:`orthoglide_cas.kinematics.solvers.certify_solution`) as
  :class:`~._point_certificates.PointCertificates`;
* :func:`mechanism_sample_claims`: ``ikp_point_certificates`` and ``dkp_point_certificates``
  at uniform samples along the branch.

Certified extrema and means of Eq. 15 for these mechanisms (without relations) are in
:mod:`._mechanism_extrema` (:func:`~orthoglide_cas.certify.certify_mechanism_extrema`, which
:func:`~orthoglide_cas.certify.certify_extrema` calls for them); they start from the path
claims made here.

Examples
--------
>>> from orthoglide_cas.mechanisms import LINEAR_DELTA
>>> from orthoglide_cas.path.trajectory import Circle
>>> [(c.claim, c.status) for c in certify_mechanism_path(Circle((0, 0, 0), 20), None,
...                                                      LINEAR_DELTA)]
[('workspace', 'proved'), ('det_A_nonzero', 'proved'), ('det_B_nonzero', 'proved')]
"""

from __future__ import annotations

import numpy as np

from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.certify._claims import Claim, _fmt_t, _sample_claim
from orthoglide_cas.certify._point_certificates import PointCertificates
from orthoglide_cas.mechanism import Mechanism, as_coords

__all__ = ["certify_mechanism_path", "certify_mechanism_ikp", "certify_mechanism_dkp",
           "mechanism_sample_claims"]

_STATEMENTS = {
    "workspace": "the path stays inside the workspace of working mode {label}: its IKP branch "
                 "stays real for all t in [0, T]",
    "det_A_nonzero": "det(A) != 0 for all t in [0, T] (no parallel singularity)",
    "det_B_nonzero": "det(B) != 0 for all t in [0, T] (no serial singularity)",
}


def _label(mode, mech: Mechanism, problem: str = "ikp") -> str:
    from orthoglide_cas.kinematics.solvers import home_label

    if mode is None:
        return home_label(mech, problem)
    if problem == "dkp":
        if not isinstance(mode, bool) and mode in (-1, 1):
            return "+" if mode > 0 else "-"
        if mode in ("+", "-"):
            return mode
        raise InputError(f"assembly mode must be -1, +1, '+' or '-', got {mode!r}")
    if isinstance(mode, tuple | list):
        mode = "".join("+" if s > 0 else "-" for s in mode)
    if not isinstance(mode, str) or len(mode) != len(mech.joints) or set(mode) - {"+", "-"}:
        raise InputError(f"mode for {mech.name} must be {len(mech.joints)} signs (one per "
                         f"joint, e.g. {'+' * len(mech.joints)!r}), got {mode!r}")
    return mode


def certify_mechanism_path(traj, mode, mech: Mechanism) -> list[Claim]:
    """``workspace``, ``det_A_nonzero``, ``det_B_nonzero`` for all t, from the exact decision.

    Parameters
    ----------
    traj : Circle or Segment
        In the mechanism's pose space.
    mode : str, sign tuple or None
        The IKP working mode at the path's start (None: the home's).
    mech : Mechanism
        Any mechanism: even one with the Orthoglide's equations runs the generic decision
        here (:func:`~orthoglide_cas.certify.certify_path` sends those to the Orthoglide's
        own certificates).

    Returns
    -------
    list of Claim
        ``workspace``, ``det_A_nonzero`` and ``det_B_nonzero``, each ``proved``, ``disproved``
        (``data["t_range"]`` where the first failure is known) or ``undecided``.

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import load
    >>> from orthoglide_cas.path.trajectory import Circle
    >>> claims = certify_mechanism_path(Circle((200, 200), 50, (0, 1)), None,
    ...                                 load("examples/biglide.toml"))
    >>> [(c.claim, c.status) for c in claims]
    [('workspace', 'proved'), ('det_A_nonzero', 'disproved'), ('det_B_nonzero', 'proved')]
    """
    from orthoglide_cas.path.feasibility import decide_mechanism_path
    from orthoglide_cas.path.trajectory import Circle, Segment

    if not isinstance(mech, Mechanism):
        raise InputError(f"mech must be a Mechanism, got {mech!r:.60}")
    if not isinstance(traj, Circle | Segment):
        raise InputError(f"cannot certify a {type(traj).__name__}: only Circle and Segment")
    label = _label(mode, mech)
    verdict = decide_mechanism_path(traj, label, mech)
    names = ("workspace", "det_A_nonzero", "det_B_nonzero")
    statements = {n: s.format(label=label) for n, s in _STATEMENTS.items()}

    def claim(name, status, detail, t=None):
        data = {"method": verdict.method} if verdict is not None else {}
        if t is not None:
            data["t_range"] = [t, t]
        return Claim(name, statements[name], status, detail, data)

    if verdict is None:
        why = ("no exact decision for this path and mechanism (relations or limits, data of "
               "more than 256 bits, or a zero the certificates cannot settle)")
        return [claim(n, "undecided", why) for n in names]
    if verdict.ok:
        return [claim(n, "proved", verdict.detail) for n in names]
    t = verdict.t
    where = "" if t is None else f" ({_fmt_t(t)})"
    if verdict.status == "singular":
        return [claim("workspace", "proved", "the branch stays real with det(B) != 0 on all "
                      "of [0, T] (no serial-singularity zero on the path is this branch's)"),
                claim("det_A_nonzero", "disproved", verdict.detail, t),
                claim("det_B_nonzero", "proved", "no zero of the serial-singularity projection "
                      "on the path is this branch's (Krawczyk tube)")]
    undefined = f"not decided: the branch is undefined after it leaves the workspace{where}"
    if verdict.status == "workspace" and t == 0.0:
        return [claim("workspace", "disproved", verdict.detail, t),
                claim("det_A_nonzero", "undecided", undefined),
                claim("det_B_nonzero", "undecided", undefined)]
    if verdict.status == "workspace":
        return [claim("workspace", "disproved", verdict.detail, t),
                claim("det_A_nonzero", "undecided", undefined),
                claim("det_B_nonzero", "disproved", "the branch ends where det(B) = 0: "
                      + verdict.detail, t)]
    return [claim("workspace", "undecided", verdict.detail),  # pragma: no cover - not produced
            claim("det_A_nonzero", "undecided", verdict.detail),
            claim("det_B_nonzero", "disproved" if verdict.status == "serial" else "undecided",
                  verdict.detail, t)]


def _points(values, rows: int, name: str) -> np.ndarray:
    if isinstance(values, list | tuple) and values and isinstance(values[0], list | tuple) \
            and values[0] and type(values[0][0]).__name__ == "arb":
        raise InputError(f"{name} as balls is implemented for the Orthoglide; give floats")
    return as_coords(values, rows, name).reshape(rows, -1)


def _certify(kind: str, given, guess, label: str, mech: Mechanism) -> PointCertificates:
    from orthoglide_cas.kinematics import solvers

    names = ("X", "rho") if kind == "ikp" else ("rho", "X")
    sizes = ((len(mech.pose), len(mech.joints)) if kind == "ikp"
             else (len(mech.joints), len(mech.pose)))
    G = _points(given, sizes[0], names[0])
    n = G.shape[1]
    if guess is not None:
        guess = _points(guess, sizes[1], names[1])
        if guess.shape[1] != n:
            raise InputError(f"{names[0]} has {n} samples but {names[1]} has {guess.shape[1]}")
    status = np.empty(n, dtype=object)
    lo, hi = np.full((sizes[1], n), np.nan), np.full((sizes[1], n), np.nan)
    sol = np.full((sizes[1], n), np.nan)
    solve = solvers.ikp_solutions if kind == "ikp" else solvers.dkp_solutions
    home = np.array([float(v) for v in (mech.home_pose if kind == "dkp"
                                        else mech.home_joints)])
    for k in range(n):
        if guess is not None:
            s = solvers.certify_solution(mech, kind, G[:, k], guess[:, k])
        else:
            found = [s for s in solve(mech, G[:, k]) if s.label == label]
            if not found:
                status[k] = "disproved"  # every real solution found exactly: none of this mode
                continue
            s = min(found, key=lambda s: float(np.sum((s.value - home) ** 2)))
        status[k] = s.status if s.label == label or s.status != "proved" else "undecided"
        lo[:, k], hi[:, k], sol[:, k] = s.lower, s.upper, s.value
    return PointCertificates(kind, status.astype(str), lo, hi, sol)


def certify_mechanism_ikp(X, rho=None, mode=None, mech: Mechanism | None = None
                          ) -> PointCertificates:
    """Krawczyk certificates for any mechanism's IKP at each pose (coordinates first).

    ``rho`` None: every real solution is found exactly (:func:`orthoglide_cas.kinematics.solvers.
    ikp_solutions`) and the one of working mode ``mode`` (None: the home's) certified —
    ``disproved`` when there is none; otherwise the given numeric solutions are certified
    and must carry that label.

    Parameters
    ----------
    X : array_like, shape (pose,) or (pose, n)
        Poses (mm; an angle pair as its ``(c, s)``), the pose coordinate first.
    rho : array_like, shape (joints,) or (joints, n), optional
        Numeric IKP solutions to certify, one per pose; default found exactly.
    mode : str, sign tuple or None, optional
        The IKP working mode (one sign per joint; None: the home's).
    mech : Mechanism
        The mechanism (required).

    Returns
    -------
    PointCertificates
        Per pose a status (``proved``, ``disproved``, ``undecided``) and a box
        ``[lower, upper]`` around the joint ``solution``, shape (joints, n).

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import load
    >>> cert = certify_mechanism_ikp([10.0, -20.0], mech=load("examples/biglide.toml"))
    >>> cert.status.tolist(), cert.solution[:, 0].round(6).tolist()
    (['proved'], [319.354166, 289.838668])
    """
    if not isinstance(mech, Mechanism):
        raise InputError(f"mech must be a Mechanism, got {mech!r:.60}")
    return _certify("ikp", X, rho, _label(mode, mech), mech)


def certify_mechanism_dkp(rho, X=None, assembly=None, mech: Mechanism | None = None
                          ) -> PointCertificates:
    """Krawczyk certificates for any mechanism's DKP at each joint vector.

    ``assembly`` is the sign of det(A) (``+1``/``-1`` or ``"+"``/``"-"``; None: the home's).
    Without ``X`` the real solution of that sign nearest the home pose is certified.

    Parameters
    ----------
    rho : array_like, shape (joints,) or (joints, n)
        Joint vectors (mm, or rad for an angular joint), the joint coordinate first.
    X : array_like, shape (pose,) or (pose, n), optional
        Numeric DKP solutions to certify, one per joint vector; default found exactly.
    assembly : int, str or None, optional
        The assembly mode: the sign of det(A).
    mech : Mechanism
        The mechanism (required).

    Returns
    -------
    PointCertificates
        Per joint vector a status (``proved``, ``disproved``, ``undecided``) and a box
        ``[lower, upper]`` around the pose ``solution``, shape (pose, n).

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import load
    >>> cert = certify_mechanism_dkp([310.0, 310.0], mech=load("examples/biglide.toml"))
    >>> cert.status.tolist(), cert.contains([0.0, 0.0]).tolist()
    (['proved'], [True])
    """
    if not isinstance(mech, Mechanism):
        raise InputError(f"mech must be a Mechanism, got {mech!r:.60}")
    return _certify("dkp", rho, X, _label(assembly, mech, "dkp"), mech)


def mechanism_sample_claims(traj, samples: int, mode, mech: Mechanism) -> list[Claim]:
    """``ikp_point_certificates`` and ``dkp_point_certificates`` at uniform samples along the
    branch (followed by :func:`orthoglide_cas.kinematics.solvers.follow_ikp`).

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import LINEAR_DELTA
    >>> from orthoglide_cas.path.trajectory import Circle
    >>> [(c.claim, c.status) for c in mechanism_sample_claims(Circle((0, 0, 0), 20), 5, None,
    ...                                                       LINEAR_DELTA)]
    [('ikp_point_certificates', 'proved'), ('dkp_point_certificates', 'proved')]
    """
    from orthoglide_cas.kinematics.solvers import follow_ikp

    label = _label(mode, mech)
    t = np.linspace(0.0, float(traj.duration), samples)
    X = np.asarray(traj.position(t), dtype=float)
    branch = follow_ikp(mech, X, label)
    names = ("ikp_point_certificates", "dkp_point_certificates")
    if branch.lost >= 0:
        why = f"the branch has no real solution near t = {t[branch.lost]:.6g} s"
        return [Claim(n, "at the samples", "undecided", why) for n in names]
    ikp = certify_mechanism_ikp(X, branch.rho, label, mech)
    signs = np.sign(mech.det_a(X, branch.rho))
    status = []
    for k in range(samples):
        if signs[k] == 0:
            status.append("undecided")
            continue
        dkp = certify_mechanism_dkp(branch.rho[:, k], X[:, k], int(signs[k]), mech)
        status.append(str(dkp.status[0]))
    return [_sample_claim("ikp_point_certificates", f"a Krawczyk box around each numeric IKP "
                          f"solution at {samples} samples holds exactly one solution of the "
                          "working mode", ikp.status, t,
                          extra={"max_box_radius": ikp.max_radius}),
            _sample_claim("dkp_point_certificates", f"a Krawczyk box around the pose at each of "
                          f"{samples} samples holds exactly one DKP solution of the float "
                          "rho(t_k), of the sign of det(A) there", np.array(status), t)]
