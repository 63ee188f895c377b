"""The sampled feasibility chain: workspace, joint range, det A (sign and margin), det B.

One chain for every numeric stage (:func:`orthoglide_cas.path.trajectory.joint_motion`, the
accuracy maps, placement), vectorised over many paths at once: ``X`` has shape
``(pose, paths, samples)``.  The checks run in a fixed order and each path gets the first
one it fails, with the sample where it fails.  The samples cannot see what happens between
two of them; :func:`orthoglide_cas.path.feasibility.decide_path` decides that afterwards.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from orthoglide_cas import kinematics as kin

__all__ = ["SINGULAR_TOLERANCE", "SampledVerdict", "orthoglide_samples", "mechanism_samples",
           "branch_samples",
           "relative_det", "relative_det_b"]

#: Relative det(A) (or det(B)) below which a sample is treated as singular: for the
#: Orthoglide ``|det V| / (|v1| |v2| |v3|)``, the sine-like volume of the three legs.
SINGULAR_TOLERANCE = 1e-9

#: The workspace pairs of the Orthoglide's radicands, row by row.
_PAIRS = ("y^2 + z^2", "x^2 + z^2", "x^2 + y^2")


@dataclass
class SampledVerdict:
    """Per path: the first failing check and where.

    Attributes
    ----------
    status : numpy.ndarray of str, shape (paths,)
        ``ok``, ``workspace``, ``joint_range``, ``singular`` or ``serial``.
    index : numpy.ndarray of int, shape (paths,)
        The failing sample (-1 when ``ok``).
    between : numpy.ndarray of bool, shape (paths,)
        ``singular`` only: True when det A changes sign between ``index`` and ``index + 1``
        (else it is below the tolerance at ``index``).
    detail : list of str
        What failed, for messages (``"x^2 + z^2 > l^2"``, the bound, ...).
    """

    status: np.ndarray
    index: np.ndarray
    between: np.ndarray
    detail: list

    @classmethod
    def all_ok(cls, paths: int) -> SampledVerdict:
        return cls(np.full(paths, "ok", dtype=object), np.full(paths, -1),
                   np.zeros(paths, dtype=bool), [""] * paths)

    def fail(self, mask: np.ndarray, status: str, index: np.ndarray, detail=None,
             between=None) -> None:
        """Record ``status`` for the paths in ``mask`` still ``ok``."""
        for p in np.flatnonzero(mask & (self.status == "ok")):
            self.status[p] = status
            self.index[p] = int(index[p])
            if between is not None:
                self.between[p] = bool(between[p])
            if detail is not None:
                self.detail[p] = detail(p) if callable(detail) else detail

    @property
    def ok(self) -> np.ndarray:
        return self.status == "ok"


def _first(mask: np.ndarray) -> np.ndarray:
    """The first True along the last axis (samples), per path."""
    return np.argmax(mask, axis=-1)


def relative_det(M: np.ndarray) -> np.ndarray:
    """``det M / Π |row_i|`` for square matrices stacked as ``M[i, j, ...]``, in [-1, 1].

    Hadamard's inequality bounds it by 1 in absolute value; near 0 the rows are nearly
    dependent, whatever their scale.

    Parameters
    ----------
    M : numpy.ndarray, shape (n, n, ...)
        The matrices, rows and columns first.

    Returns
    -------
    numpy.ndarray, shape (...)
        The ratio per matrix (NaN for a zero row).

    Examples
    --------
    >>> float(relative_det(np.array([[2.0, 0.0], [1.0, 1e-12]])))
    1e-12
    """
    n = M.shape[0]
    det = np.linalg.det(np.moveaxis(M, (0, 1), (-2, -1))) if n > 3 else (
        kin.det3(M) if n == 3 else M[0, 0] * M[1, 1] - M[0, 1] * M[1, 0] if n == 2 else M[0, 0])
    with np.errstate(invalid="ignore", divide="ignore"):
        return det / np.prod(np.linalg.norm(M, axis=1), axis=0)


def relative_det_b(A: np.ndarray, B: np.ndarray) -> np.ndarray:
    """``det B / Π |[A B]_i|``: det B with each row scaled by the whole row of the Jacobian.

    (B's own rows would not do: for a diagonal B the Hadamard ratio is always ±1.)

    Parameters
    ----------
    A : numpy.ndarray, shape (n, m, ...)
        ∂F/∂X per sample.
    B : numpy.ndarray, shape (n, n, ...)
        ∂F/∂ρ per sample.

    Returns
    -------
    numpy.ndarray, shape (...)
        The ratio per sample, in [-1, 1].

    Examples
    --------
    >>> A, B = np.eye(2) * 310.0, np.diag([620.0, 1e-7])
    >>> float(relative_det_b(A, B)) < 1e-9
    True
    """
    n = B.shape[0]
    det = relative_det(B) * np.prod(np.linalg.norm(B, axis=1), axis=0) if n else 1.0
    rows = np.sqrt(np.sum(A * A, axis=1) + np.sum(B * B, axis=1))
    with np.errstate(invalid="ignore", divide="ignore"):
        return det / np.prod(rows, axis=0)


def _regularity(verdict: SampledVerdict, rel: np.ndarray, status: str) -> None:
    """A relative determinant that is tiny at a sample, or changes sign between two."""
    sign = np.sign(rel)
    tiny = ~(np.abs(rel) >= SINGULAR_TOLERANCE)  # NaN counts as singular
    flips = sign[:, 1:] != sign[:, :-1]
    has_tiny, has_flip = tiny.any(axis=1), flips.any(axis=1)
    verdict.fail(has_tiny | has_flip, status, np.where(has_tiny, _first(tiny), _first(flips)),
                 between=~has_tiny)


def _range(verdict: SampledVerdict, values: np.ndarray, lo, hi, what: str) -> None:
    out = (values < lo) | (values > hi)
    bad = out.any(axis=(0, 2))
    idx = _first(out.any(axis=0))
    verdict.fail(bad, "joint_range", idx, f"{what} [{float(lo):g}, {float(hi):g}]")


def orthoglide_samples(X: np.ndarray, signs, robot) -> tuple[np.ndarray, SampledVerdict]:
    """The chain for the Orthoglide's closed forms: ``ρ`` (NaN where a path fails) and the
    verdicts, for ``X`` of shape ``(3, paths, samples)``.

    Parameters
    ----------
    X : numpy.ndarray, shape (3, paths, samples)
        The poses, mm.
    signs : sequence of int
        The working mode as three ±1.
    robot : Orthoglide
        Its leg length and joint range.

    Returns
    -------
    rho : numpy.ndarray, shape (3, paths, samples)
        The joints, mm; NaN on every failed path.
    verdict : SampledVerdict
        Per path the first failing check and its sample.

    Examples
    --------
    >>> from orthoglide_cas.mechanisms.orthoglide import PROTOTYPE
    >>> X = np.zeros((3, 3, 2))            # three paths of two samples
    >>> X[:, 1] = [[50.0], [186.0], [248.0]]  # path 1 on the boundary (rho1 = x)
    >>> X[0, 2, 1] = 320.0                 # path 2 leaves the workspace
    >>> rho, v = orthoglide_samples(X, (1, 1, 1), PROTOTYPE)
    >>> v.status.tolist(), v.index.tolist(), v.detail
    (['ok', 'serial', 'workspace'], [-1, 0, 1], ['', '', 'x^2 + z^2 > l^2'])
    """
    l = robot.l_float
    paths = X.shape[1]
    verdict = SampledVerdict.all_ok(paths)
    rad = kin.radicands(X, l)
    neg = rad < 0
    bad = neg.any(axis=(0, 2))
    idx = _first(neg.any(axis=0))
    verdict.fail(bad, "workspace", idx,
                 lambda p: _PAIRS[int(np.flatnonzero(neg[:, p, idx[p]])[0])] + " > l^2")
    with np.errstate(invalid="ignore"):
        rho = X + np.asarray(signs, dtype=float)[:, None, None] * np.sqrt(rad)
    if robot.joint_range is not None:
        _range(verdict, rho, *robot.joint_range, "joint range")
    live = verdict.ok
    rel = np.ones(X.shape[1:])
    rel[live] = kin.relative_det_a(X[:, live], rho[:, live])
    _regularity(verdict, rel, "singular")
    with np.errstate(invalid="ignore"):
        axial = np.abs(X - rho) / l
    serial = axial < SINGULAR_TOLERANCE
    verdict.fail(serial.any(axis=(0, 2)), "serial", _first(serial.any(axis=0)))
    rho[:, ~verdict.ok] = np.nan
    return rho, verdict


def _flat(fn, X: np.ndarray, rho: np.ndarray) -> np.ndarray:
    """``fn(X, rho)`` on ``(k, paths, samples)`` arrays through the 2-D API of Mechanism."""
    shape = X.shape[1:]
    out = fn(X.reshape(X.shape[0], -1), rho.reshape(rho.shape[0], -1))
    return out.reshape(out.shape[:-1] + shape)


def mechanism_samples(mech, X: np.ndarray, rho: np.ndarray,
                      verdict: SampledVerdict | None = None) -> SampledVerdict:
    """The chain for any mechanism, after its IKP: joint and pose limits, det A, det B.

    ``X`` and ``rho`` have shapes ``(pose, paths, samples)`` and ``(joints, paths, samples)``;
    a path whose IKP already failed comes in ``verdict`` (its ``rho`` may be NaN).

    Parameters
    ----------
    mech : Mechanism
    X : numpy.ndarray, shape (pose, paths, samples)
        The poses.
    rho : numpy.ndarray, shape (joints, paths, samples)
        The IKP's joints.
    verdict : SampledVerdict, optional
        Failures found already (default: every path ok so far); updated in place.

    Returns
    -------
    SampledVerdict
        ``verdict`` (or a new one) with the first failure of each path.

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import LINEAR_DELTA
    >>> X = np.zeros((3, 1, 2))
    >>> rho = np.full((3, 1, 2), 200.0)
    >>> mechanism_samples(LINEAR_DELTA, X, rho).status.tolist()
    ['ok']
    """
    paths = X.shape[1]
    verdict = verdict if verdict is not None else SampledVerdict.all_ok(paths)
    limits = dict(mech.limits or {})
    names = [s.name for s in mech.joints] + [s.name for s in mech.pose]
    values = np.concatenate([rho, X])
    for n, (lo, hi) in limits.items():
        row = values[names.index(n)][None]
        _range(verdict, row, lo, hi, f"{n} range")
    live = verdict.ok
    if live.any():
        rel = np.ones(X.shape[1:])
        rel[live] = relative_det(_flat(mech.jacobian_a_square, X[:, live], rho[:, live]))
        _regularity(verdict, rel, "singular")
        live = verdict.ok
    if live.any():
        Xl, rl = X[:, live], rho[:, live]
        relb = np.ones(X.shape[1:])
        relb[live] = relative_det_b(_flat(mech.jacobian_a, Xl, rl),
                                    _flat(mech.jacobian_b, Xl, rl))
        tiny = ~(np.abs(relb) >= SINGULAR_TOLERANCE)
        flips = np.sign(relb[:, 1:]) != np.sign(relb[:, :-1])
        bad = tiny.any(axis=1) | flips.any(axis=1)
        verdict.fail(bad, "serial", np.where(tiny.any(axis=1), _first(tiny), _first(flips)))
    return verdict


def branch_samples(mech, X: np.ndarray, rho: np.ndarray, lost) -> SampledVerdict:
    """The chain after an IKP continuation: a path whose branch was ``lost`` at a sample left
    the workspace there; the others go through :func:`mechanism_samples`.

    ``X`` and ``rho`` have shapes ``(pose, paths, samples)`` and ``(joints, paths, samples)``;
    ``lost`` is one index per path (-1: followed to the end).

    Parameters
    ----------
    mech : Mechanism
    X : numpy.ndarray, shape (pose, paths, samples)
        The poses.
    rho : numpy.ndarray, shape (joints, paths, samples)
        The joints of the followed branch (NaN after a loss).
    lost : array_like of int, shape (paths,)
        Per path the first sample where the branch was lost, or -1.

    Returns
    -------
    SampledVerdict
        Per path the first failing check and its sample.

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import LINEAR_DELTA
    >>> X, rho = np.zeros((3, 2, 2)), np.full((3, 2, 2), 200.0)
    >>> branch_samples(LINEAR_DELTA, X, rho, [-1, 1]).status.tolist()
    ['ok', 'workspace']
    """
    lost = np.asarray(lost).reshape(-1)
    verdict = SampledVerdict.all_ok(X.shape[1])
    verdict.fail(lost >= 0, "workspace", lost, "no real solution on this branch")
    return mechanism_samples(mech, X, rho, verdict)
