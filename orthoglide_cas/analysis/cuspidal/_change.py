"""The certified non-singular change of assembly mode (private part of
:mod:`orthoglide_cas.analysis.cuspidal`): :class:`ModeChange`, :func:`assembly_mode_change` (every
start mode tried around one loop, the first proved change kept) and :func:`choose_radius`
(the smallest radius whose loop proves a change)."""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from orthoglide_cas.analysis.cuspidal._common import _check_mech, _joint_index
from orthoglide_cas.analysis.cuspidal._cusps import Cusp
from orthoglide_cas.analysis.cuspidal._loop import (
    LoopAttempt,
    _attempt,
    _min_abs,
    _mode_order,
    _phi_of,
    _screen,
    loop_path,
)
from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.base.limits import MAX_CERTIFY_SAMPLES
from orthoglide_cas.certify import Claim
from orthoglide_cas.kinematics import solvers
from orthoglide_cas.mechanism import Mechanism

#: Radii (mm) :func:`choose_radius` tries, smallest first.
DEFAULT_RADII = (0.1, 0.25, 0.5, 1.0, 2.0)


@dataclass(frozen=True, eq=False)
class ModeChange:
    """A closed joint-space loop lifted to the pose space, certified.

    Attributes
    ----------
    mechanism : str
    center : numpy.ndarray
        The loop's centre (joints, mm).
    plane : tuple of int
        The two joints the loop moves.
    radius : float
        mm.
    samples : int
        Joint samples on the circle (``rho`` has one more: the closing copy of the first).
    start_angle : float
        The first sample's angle in the plane (rad).
    rho, poses : numpy.ndarray
        ``(joints, samples + 1)`` and ``(pose, samples + 1)``: the joint path and the lifted
        path (the tracked poses).
    segment_status : numpy.ndarray of str
        :func:`solvers.track`'s status per segment.
    box_segment, box_lower, box_upper : numpy.ndarray
        The second certificate's boxes (a segment may have several, bisected): the track
        segment of each, and its bounds ``(boxes, pose)``.
    det_bounds : numpy.ndarray, shape (boxes, 2)
        det A_square on each box, ball arithmetic (outward-rounded bounds).
    modes : list of Solution
        Every DKP solution at ``rho[:, 0]``, ordered by φ (mode ``k`` is ``modes[k - 1]``).
    start, end : Solution
        The start (a Krawczyk box of :func:`solvers.dkp_solutions`) and the end (a Krawczyk
        box at the same joints, :func:`solvers.certify_solution`).
    start_mode, end_mode : int or None
        1-based indices into :attr:`modes` (``end_mode`` proved by disjointness from every
        other mode's box; None when not decided).
    claims : list of Claim
    attempts : list of LoopAttempt
        Every start mode tried, in order.
    seconds : float
    status : str
        ``proved`` (a certified change of assembly mode: every claim proved; the fields
        describe it), ``returned`` (every mode tried is proved to come back to itself; the
        fields describe the first) or ``undecided`` (some loop could not be certified and
        none changed mode; the fields describe the first such loop).
    """

    mechanism: str
    center: np.ndarray
    plane: tuple
    radius: float
    samples: int
    start_angle: float
    clockwise: bool
    rho: np.ndarray
    poses: np.ndarray
    segment_status: np.ndarray
    box_segment: np.ndarray
    box_lower: np.ndarray
    box_upper: np.ndarray
    det_bounds: np.ndarray
    modes: list
    start: solvers.Solution
    end: solvers.Solution
    start_mode: int | None
    end_mode: int | None
    claims: list
    attempts: list
    seconds: float
    status: str
    angle: tuple | None = None
    mech: Mechanism | None = field(default=None, repr=False)

    @property
    def proved(self) -> bool:
        """True when the change of assembly mode is proved."""
        return self.status == "proved"

    @property
    def phi(self) -> np.ndarray | None:
        """φ along the lifted path (rad, unwrapped), when the pose has an angle pair."""
        if self.angle is None:
            return None
        i, j = self.angle
        return np.unwrap(np.arctan2(self.poses[j], self.poses[i]))

    def mode_phi(self, k: int | None) -> float | None:
        """φ of mode ``k`` (1-based) at the loop's joints, rad."""
        if k is None or self.angle is None:
            return None
        i, j = self.angle
        v = self.modes[k - 1].value
        return float(np.arctan2(v[j], v[i]))

    def claim(self, name: str) -> Claim:
        """The claim called ``name``."""
        for c in self.claims:
            if c.claim == name:
                return c
        raise KeyError(name)

    def as_dict(self) -> dict:
        """JSON-able summary (no per-sample arrays but the joint and pose paths' ends)."""
        def sol(s):
            return {"X": s.value.tolist(), "status": s.status, "sign_det_A": s.label,
                    "lower": s.lower.tolist(), "upper": s.upper.tolist()}

        return {"mechanism": self.mechanism, "status": self.status,
                "center": self.center.tolist(), "plane": list(self.plane),
                "radius": self.radius, "samples": self.samples,
                "start_angle": self.start_angle, "clockwise": self.clockwise,
                "start_joints": self.rho[:, 0].tolist(),
                "modes": [{"mode": k + 1, "phi": self.mode_phi(k + 1), **sol(s)}
                          for k, s in enumerate(self.modes)],
                "start_mode": self.start_mode, "end_mode": self.end_mode,
                "start": sol(self.start), "end": sol(self.end),
                "segments": {"count": int(self.segment_status.size),
                             "proved": int(np.sum(self.segment_status == "proved"))},
                "boxes": int(self.box_segment.size),
                "min_abs_det_A": _min_abs(self.det_bounds),
                "claims": [c.as_dict() for c in self.claims],
                "attempts": [a.__dict__ for a in self.attempts],
                "seconds": round(self.seconds, 3)}


def assembly_mode_change(mech: Mechanism, cusp, radius: float, samples: int = 100, *,
                         plane=None, start: int | None = None, start_angle: float | None = None,
                         clockwise: bool = False, max_depth: int = 14,
                         exhaustive: bool = False) -> ModeChange:
    """A certified loop in joint space whose lift changes assembly mode without det A = 0.

    The loop is the circle of ``radius`` around ``cusp`` in the plane of two joints (the
    others fixed, bitwise), starting at ``start_angle`` (default for a :class:`Cusp`: into
    its horn, where three solutions near the triple root are real), closed exactly.  At its
    first sample every DKP solution is listed (:func:`solvers.dkp_solutions`, Krawczyk boxes,
    ordered by φ: modes 1, 2, ...).  Each start mode (``start``, or all in turn, those a float
    screening finds regular first) is followed once around by :func:`solvers.track`, which
    certifies every segment by a Krawczyk test whose joints range over the segment's box.

    The claims, each ``proved``, ``disproved`` or ``undecided`` (:attr:`ModeChange.claims`):

    ``segments``
        every :func:`solvers.track` segment proved.  A proved Krawczyk test shows every
        Jacobian ``A_square`` in its box regular, so ``det A ≠ 0`` along the lifted path.
    ``enclosure``
        a second, independent chain: per segment a box holding exactly one pose for every
        joint vector of the segment's bounding box (bisected where needed), and a point box
        (:func:`solvers.certify_solution`) at every sample inside both neighbouring boxes,
        the first one disjoint from every other mode's box (so it is the start mode: the
        DKP list is complete); so the lifted path (the unique continuous lift, by the
        implicit function theorem) lies in the union of the boxes, from the start's box to
        the end's.  (:func:`solvers.track` does not return its boxes, hence this chain.)
    ``det A != 0``
        det A_square evaluated on every chain box in ball arithmetic: every ball excludes 0
        (the explicit second check; the bound is :attr:`ModeChange.det_bounds`).
    ``closed``
        the last joint sample is the first, bitwise.
    ``distinct modes``
        the start's and the end's Krawczyk boxes (same joints) are disjoint: two different
        DKP solutions, two assembly modes; ``disproved`` when the end is proved to be the
        start mode (its box disjoint from every other mode's).
    ``same sign``
        sign det A (certified on the boxes) is the same at both ends: a change of assembly
        mode within one sign of det A, the cuspidal behaviour.

    Parameters
    ----------
    mech : Mechanism
        Any mechanism whose DKP :func:`solvers.dkp_solutions` and :func:`solvers.track`
        handle.
    cusp : Cusp or array_like
        The centre: a :class:`Cusp` (its joints, plane and horn), or a joint vector.
    radius : float
        mm, > 0.
    samples : int
        Joint samples on the circle (at least 8).
    plane : (int, int), optional
        The two joints the circle moves (default the cusp's; for a joint vector of three
        joints, the last two).
    start : int, optional
        The start mode (1-based, by φ); default: try each, keep the first proved change.
    start_angle : float, optional
        rad (default: a cusp's horn direction, else 0).
    clockwise : bool
        Direction around the circle (default counter-clockwise in the plane).
    max_depth : int
        Bisections per segment, in :func:`solvers.track` and in the second chain.
    exhaustive : bool
        Follow every start mode even after a change is proved (default: stop at the first).

    Returns
    -------
    ModeChange
        ``status`` ``proved``, ``returned`` or ``undecided`` (never ``proved`` without every
        claim proved).

    Raises
    ------
    InputError
        A radius that is not a positive finite number, too few samples, a bad plane or start,
        no real assembly mode at the loop's first sample.

    Examples
    --------
    A small circle far from the singular curve comes back to its start mode:

    >>> from orthoglide_cas.mechanisms import RPR3
    >>> r = assembly_mode_change(RPR3, [14.98, 15.38, 12.0], 0.05, 16, start=1)
    >>> r.status, r.start_mode, r.end_mode, r.claim("det A != 0").status
    ('returned', 1, 1, 'proved')
    >>> assembly_mode_change(RPR3, [14.98, 15.38, 12.0], 0.0, 16)
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.exceptions.InputError: radius must be a positive finite number (mm), got 0.0
    """
    began = time.perf_counter()
    _check_mech(mech)
    if isinstance(radius, bool) or not isinstance(radius, int | float | np.floating) \
            or not math.isfinite(float(radius)) or not float(radius) > 0:
        raise InputError(f"radius must be a positive finite number (mm), got {radius!r:.40}")
    radius = float(radius)
    if isinstance(samples, bool) or not isinstance(samples, int | np.integer) \
            or not 8 <= int(samples) <= MAX_CERTIFY_SAMPLES:
        raise InputError(f"samples must be an integer in [8, {MAX_CERTIFY_SAMPLES}], got "
                         f"{samples!r:.40}")
    samples = int(samples)
    if isinstance(max_depth, bool) or not isinstance(max_depth, int) or not 0 <= max_depth <= 20:
        raise InputError(f"max_depth must be an integer in [0, 20], got {max_depth!r:.40}")
    nj = len(mech.joints)
    if isinstance(cusp, Cusp):
        center = np.array(cusp.joints, dtype=float)
        plane = cusp.plane if plane is None else plane
        if start_angle is None:
            start_angle = float(math.atan2(cusp.inside[1], cusp.inside[0]))
    else:
        center = np.asarray(cusp, dtype=float)
        if center.shape != (nj,) or not np.all(np.isfinite(center)):
            raise InputError(f"cusp must be a Cusp or {nj} finite joint values, got "
                             f"{cusp!r:.60}")
        if plane is None:
            if nj != 3:
                raise InputError(f"{mech.name} has {nj} joints: give plane=(i, j)")
            plane = (1, 2)
    plane = tuple(_joint_index(mech, p) for p in plane) if isinstance(plane, Sequence) \
        and not isinstance(plane, str) and len(plane) == 2 else None
    if plane is None or plane[0] == plane[1]:
        raise InputError("plane must be two different joints (names or indices)")
    start_angle = 0.0 if start_angle is None else float(start_angle)
    if not math.isfinite(start_angle):
        raise InputError("start_angle must be finite (rad)")
    path = loop_path(center, plane, radius, samples, start_angle=start_angle,
                     clockwise=bool(clockwise))
    sols = solvers.dkp_solutions(mech, path[:, 0])
    if not sols:
        raise InputError(f"no real assembly mode at the loop's first sample {path[:, 0]}")
    modes, angle = _mode_order(mech, sols)
    if start is not None:
        if isinstance(start, bool) or not isinstance(start, int | np.integer) \
                or not 1 <= int(start) <= len(modes):
            raise InputError(f"start must be a mode number in 1..{len(modes)} (by phi), got "
                             f"{start!r:.40}")
        order = [int(start)]
    else:
        screened, moved, stayed = [], [], []
        for k, m in enumerate(modes):
            why, X = _screen(mech, path, m.value)
            screened.append((why, k + 1))
            if why is None:  # likely changers (the float end is nearer another mode) first
                near = min(range(len(modes)), key=lambda j: float(np.max(np.abs(
                    modes[j].value - X))))
                (stayed if near == k else moved).append(k + 1)
        order = moved + stayed or [1]
    attempts, results = [], []
    for k in order:
        res = _attempt(mech, path, modes, k, max_depth)
        attempts.append(res["attempt"])
        results.append(res)
        if res["attempt"].outcome == "changed" and not exhaustive:
            break
    tried = {a.start_mode for a in attempts}
    if start is None:  # the others: reported, not certified
        attempts += [LoopAttempt(k, _phi_of(mech, modes[k - 1].value), "singular", None,
                                 f"float screening: {why}") for why, k in screened
                     if why is not None and k not in tried]
        attempts += [LoopAttempt(k, _phi_of(mech, modes[k - 1].value), "not tried", None,
                                 "a change was proved first") for k in order
                     if k not in tried]
    outcomes = [r["attempt"].outcome for r in results]
    if "changed" in outcomes:  # shown: the first proved change
        best, status = results[outcomes.index("changed")], "proved"
    elif all(o == "returned" for o in outcomes):  # every certified loop came back
        best, status = results[0], "returned"
    else:  # shown: the first loop that could not be certified
        best = next(r for r in results if r["attempt"].outcome != "returned")
        status = "undecided"
    ch = best["chain"]
    nb = len(ch.segment) if ch is not None else 0
    return ModeChange(
        mech.name, center, plane, radius, samples, start_angle, bool(clockwise), path,
        best["poses"], best["status"], np.array(ch.segment if ch else [], dtype=int),
        np.array(ch.lower if ch else [], dtype=float).reshape(nb, len(mech.pose)),
        np.array(ch.upper if ch else [], dtype=float).reshape(nb, len(mech.pose)),
        np.array(ch.det if ch else [], dtype=float).reshape(nb, 2), modes,
        modes[best["attempt"].start_mode - 1], best["end"], best["attempt"].start_mode,
        best["attempt"].end_mode, best["claims"], attempts, time.perf_counter() - began,
        status, angle, mech)


def choose_radius(mech: Mechanism, cusp, radii=DEFAULT_RADII, samples: int = 100,
                  **options) -> tuple[ModeChange, list[dict]]:
    """The smallest radius of ``radii`` whose loop around ``cusp`` proves a change of mode.

    Why the smallest: the loop should show the cusp's own effect, and a larger circle may
    reach other sheets of the singular curve (around the literature robot's cusp at
    ``(ρ2, ρ3) ≈ (13.85, 6.26)``, a 4 mm circle loses a segment).  Why not smaller still:
    near the cusp the lifted path passes close to the singular surface (min |det A| along it
    grows with the radius, and the Krawczyk tests need ever shorter segments), so a small
    loop needs more samples or bisections to stay certifiable.

    Parameters
    ----------
    mech, cusp, samples, options
        As :func:`assembly_mode_change`.
    radii : sequence of float
        mm, tried in increasing order.
    **options
        Keyword options of :func:`assembly_mode_change` (``plane``, ``start``, ...).

    Returns
    -------
    (ModeChange, list of dict)
        The first proved change (else the last loop tried) and one row per radius tried:
        ``radius, status, start_mode, end_mode, min_abs_det_A, seconds``.

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import RPR3
    >>> best, rows = choose_radius(RPR3, [14.98, 15.38, 12.0], radii=[0.05], samples=16)
    >>> best.status, [r["radius"] for r in rows]
    ('returned', [0.05])
    """
    if isinstance(radii, str | bytes) or not isinstance(radii, Sequence) or not radii:
        raise InputError("radii must be a non-empty sequence of positive numbers (mm)")
    rows, result = [], None
    for r in sorted(radii):
        result = assembly_mode_change(mech, cusp, r, samples, **options)
        rows.append({"radius": result.radius, "status": result.status,
                     "start_mode": result.start_mode, "end_mode": result.end_mode,
                     "min_abs_det_A": _min_abs(result.det_bounds),
                     "seconds": round(result.seconds, 3)})
        if result.proved:
            break
    return result, rows
