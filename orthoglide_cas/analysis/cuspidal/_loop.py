"""One loop in joint space and its lift (private part of :mod:`orthoglide_cas.analysis.cuspidal`).

:func:`loop_path` (the closed circle), :class:`LoopAttempt`, the float screening and the
modes' order, and one start mode followed once around with every claim decided
(:func:`_attempt`: :func:`~orthoglide_cas.kinematics.solvers.track` segment by segment, then the
chain
of boxes of :mod:`._boxes`)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from orthoglide_cas.analysis.cuspidal._boxes import _ball_system, _BallSystem, _chain, _disjoint
from orthoglide_cas.certify import Claim
from orthoglide_cas.kinematics import solvers
from orthoglide_cas.mechanism import Mechanism


def loop_path(center, plane, radius: float, samples: int, *, start_angle: float = 0.0,
              clockwise: bool = False) -> np.ndarray:
    """A closed circle in the plane of two joints: ``(joints, samples + 1)``, last = first.

    ``ρ_p = c_p + r cos θ``, ``ρ_q = c_q + r sin θ`` for ``(p, q) = plane``, the other joints
    fixed at the centre's (bitwise), ``θ = start_angle ± 2πk/samples``; the closing column is
    a copy of the first, so start and end have exactly the same joints.

    Parameters
    ----------
    center : array_like, shape (joints,)
        The circle's centre in joint space (mm).
    plane : (int, int)
        The indices ``(p, q)`` of the two joints the circle moves.
    radius : float
        mm.
    samples : int
        Distinct points on the circle.
    start_angle : float, optional
        θ of the first point, rad.
    clockwise : bool, optional
        Run θ downwards.

    Returns
    -------
    numpy.ndarray, shape (joints, samples + 1)
        The joint vectors, the last column a copy of the first.

    Examples
    --------
    >>> P = loop_path([1.0, 2.0, 3.0], (1, 2), 0.5, 4)
    >>> P.round(6).tolist()
    [[1.0, 1.0, 1.0, 1.0, 1.0], [2.5, 2.0, 1.5, 2.0, 2.5], [3.0, 3.5, 3.0, 2.5, 3.0]]
    >>> bool(np.array_equal(P[:, 0], P[:, -1]))
    True
    """
    c = np.asarray(center, dtype=float)
    p, q = plane
    sign = -1.0 if clockwise else 1.0
    theta = start_angle + sign * 2 * np.pi * np.arange(samples) / samples
    out = np.repeat(c[:, None], samples + 1, axis=1)
    out[p, :samples] = c[p] + radius * np.cos(theta)
    out[q, :samples] = c[q] + radius * np.sin(theta)
    out[:, samples] = out[:, 0]
    return out


@dataclass(frozen=True, eq=False)
class LoopAttempt:
    """One start mode followed once around (:attr:`ModeChange.attempts`).

    ``outcome``: ``changed`` (proved: another mode at the end), ``returned`` (proved: the
    same mode), ``singular`` (a float continuation met a sign change of det A or lost
    Newton: the branch meets the singular curve; not certified), ``undecided``, or ``not
    tried`` (a change was proved first; ``exhaustive=True`` certifies every mode).
    """

    start_mode: int
    phi: float
    outcome: str
    end_mode: int | None = None
    detail: str = ""


def _min_abs(bounds: np.ndarray) -> float | None:
    """A lower bound of |det A| over all boxes (0 when a ball contains 0)."""
    if bounds.size == 0:
        return None
    lo, hi = bounds[:, 0], bounds[:, 1]
    per = np.where(lo > 0, lo, np.where(hi < 0, -hi, 0.0))
    return float(np.min(per))


def _screen(mech: Mechanism, path: np.ndarray, X0: np.ndarray, refine: int = 2):
    """A float continuation (Newton from the previous pose, ``refine`` steps a segment):
    ``(why, X)`` with ``why`` the reason the branch meets the singular curve (det A changes
    sign, or Newton is lost) or None, ``X`` the pose reached.  Only a screening, which orders
    and skips the certified attempts; it proves nothing."""
    bs = _ball_system(mech)
    X = np.asarray(X0, dtype=float)
    sign = np.sign(float(np.linalg.det(bs.jac(X, path[:, 0]))))
    for k in range(1, path.shape[1]):
        for f in np.arange(1, refine + 1) / refine:
            rho = path[:, k - 1] + f * (path[:, k] - path[:, k - 1])
            X = bs.newton(X, rho)
            if X is None:
                return f"Newton lost before sample {k}", None
            if np.sign(float(np.linalg.det(bs.jac(X, rho)))) != sign:
                return f"det A changes sign before sample {k}", X
    return None, X


def _mode_order(mech: Mechanism, sols: list) -> tuple[list, tuple | None]:
    pairs = mech.angle_pairs
    if pairs:
        i, j = pairs[0]
        return sorted(sols, key=lambda s: float(np.arctan2(s.value[j], s.value[i]))), (i, j)
    return sorted(sols, key=lambda s: tuple(s.value)), None


def _identify(end: solvers.Solution, modes: list) -> int | None:
    """The mode the end is, proved: its box is disjoint from every other mode's box (the
    DKP list being complete); None when two or more remain."""
    if not end.proved or not all(m.proved for m in modes):
        return None
    left = [k + 1 for k, m in enumerate(modes) if not _disjoint(end, m)]
    return left[0] if len(left) == 1 else None


def _attempt(mech: Mechanism, path: np.ndarray, modes: list, k: int, depth: int) -> dict:
    """Follow mode ``k`` once around ``path`` and decide every claim."""
    start = modes[k - 1]
    phi0 = _phi_of(mech, start.value)
    poses, status = _track(mech, path, start.value, depth)
    n = path.shape[1] - 1
    seg_ok = len(status) == n and all(v == "proved" for v in status)
    claims = [Claim("segments", "every segment of solvers.track is proved (a Krawczyk box "
                    "holding one pose for every joint vector of the segment's box; every "
                    "A_square in it regular, so det A != 0 along the lifted path)",
                    "proved" if seg_ok else "undecided",
                    f"{n} segments" if seg_ok else f"segment {len(status) - 1} of {n} "
                    f"undecided (after up to {depth} bisections); not followed further")]
    end = solvers.certify_solution(mech, "dkp", path[:, -1], poses[:, -1]) if seg_ok \
        else solvers.certify_solution(mech, "dkp", path[:, len(status)], poses[:, len(status)])
    chain = _chain(mech, path, poses, depth) if seg_ok else None
    if chain is not None and chain.ok and _identify(chain.points[0], modes) != k:
        # the chain must start on mode k itself: its first point box is disjoint from every
        # other mode's box (the DKP list is complete), so it holds mode k's solution
        chain.ok, chain.detail = False, f"the first point box is not identified as mode {k}"
    if chain is not None and chain.ok:
        end = chain.points[-1]
        claims.append(Claim("enclosure", "a chain of boxes holds the lifted path: one pose "
                            "per joint vector of each segment's box, each sample's point box "
                            "inside both neighbours, the first one identified as the start "
                            "mode", "proved", f"{len(chain.segment)} boxes over {n} segments"))
        dets = np.array(chain.det)
        per = _min_abs(dets)
        claims.append(Claim("det A != 0", "det A_square, evaluated on every box in ball "
                            "arithmetic, excludes 0", "proved" if per and per > 0 else
                            "undecided", f"min |det A| >= {per:.6g} over {len(dets)} boxes",
                            {"min_abs_det_A": per}))
    else:
        why = "not attempted: a track segment is undecided" if chain is None else chain.detail
        claims.append(Claim("enclosure", "a chain of boxes holds the lifted path",
                            "undecided", why))
        claims.append(Claim("det A != 0", "det A_square excludes 0 on every box",
                            "undecided", why))
    closed = bool(np.array_equal(path[:, 0], path[:, -1]))
    claims.append(Claim("closed", "the loop ends at its first joint sample, bitwise",
                        "proved" if closed else "disproved"))
    end_mode = _identify(end, modes) if seg_ok else None
    path_ok = all(c.proved for c in claims)
    if path_ok and end.proved and _disjoint(start, end):
        distinct = Claim("distinct modes", "the start's and the end's Krawczyk boxes (same "
                         "joints) are disjoint: two different DKP solutions", "proved",
                         f"mode {k} (phi {phi0:.6g}) -> mode {end_mode} "
                         f"(phi {_phi_of(mech, end.value):.6g}) of {len(modes)}")
    elif path_ok and end_mode == k:
        distinct = Claim("distinct modes", "the start's and the end's Krawczyk boxes are "
                         "disjoint", "disproved", f"the loop returns to mode {k} (its end "
                         "box is disjoint from every other mode's)")
    else:
        distinct = Claim("distinct modes", "the start's and the end's Krawczyk boxes are "
                         "disjoint", "undecided", "the lifted path is not certified"
                         if not path_ok else "the end's box meets the start's")
    claims.append(distinct)
    same = start.proved and end.proved and start.label == end.label
    claims.append(Claim("same sign", "sign det A_square (certified on both boxes) is the same "
                        "at start and end", "proved" if same else
                        "disproved" if start.proved and end.proved else "undecided",
                        f"start {start.label}, end {end.label}"))
    if all(c.proved for c in claims):
        outcome = "changed"
    elif distinct.status == "disproved" and claims[-1].proved:
        outcome = "returned"
    else:
        outcome = "undecided"
    attempt = LoopAttempt(k, phi0, outcome, end_mode,
                          "" if outcome != "undecided" else
                          "; ".join(f"{c.claim}: {c.detail}" for c in claims if not c.proved))
    return {"attempt": attempt, "poses": poses, "status": np.array(status, dtype=str),
            "chain": chain, "end": end, "claims": claims}


def _track(mech: Mechanism, path: np.ndarray, X0, depth: int):
    """:func:`solvers.track` one segment at a time, stopping at the first undecided one.

    A segment is first tracked with at most 6 bisections; when that fails, a float
    continuation on 64 sub-samples looks for a fold inside it (Newton lost, or det A
    changing sign: the branch ends there, stop) and otherwise tracks it again with the full
    ``depth`` (a hard but regular stretch, near the singular surface: the bisection then only
    refines where the test fails).  A branch that meets the singular curve would otherwise
    cost ``2^depth`` tests on its segment.  ``(poses (pose, samples + 1), statuses)``;
    poses past the stop are NaN."""
    bs = _ball_system(mech)
    n = path.shape[1] - 1
    poses = np.full((len(mech.pose), n + 1), np.nan)
    poses[:, 0] = X0
    status = []
    for k in range(n):
        tr = solvers.track(mech, path[:, k:k + 2], poses[:, k], max_depth=min(depth, 6))
        if not tr.all_proved and depth > 6 and _regular_segment(bs, path[:, k], path[:, k + 1],
                                                                tr.poses[:, 0]):
            tr = solvers.track(mech, path[:, k:k + 2], poses[:, k], max_depth=depth)
        if k == 0:
            poses[:, 0] = tr.poses[:, 0]  # track polishes the start by Newton
        poses[:, k + 1] = tr.poses[:, 1]
        status.append(str(tr.status[0]))
        if status[-1] != "proved":
            break
    return poses, status


def _phi_of(mech: Mechanism, X) -> float:
    pairs = mech.angle_pairs
    if not pairs:
        return float("nan")
    i, j = pairs[0]
    return float(np.arctan2(X[j], X[i]))


def _regular_segment(bs: _BallSystem, ga, gb, X, steps: int = 64) -> bool:
    """Float continuation over one segment: Newton converges at every sub-sample and det A
    keeps its sign (no fold inside; a screening, not a proof)."""
    sign = np.sign(float(np.linalg.det(bs.jac(X, ga))))
    for f in np.arange(1, steps + 1) / steps:
        rho = ga + f * (gb - ga)
        X = bs.newton(X, rho)
        if X is None or np.sign(float(np.linalg.det(bs.jac(X, rho)))) != sign:
            return False
    return True
