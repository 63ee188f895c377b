"""Per-centre results of a map (private part of :mod:`orthoglide_cas.maps.accuracy_map`):
the errors, peaks and status of each centre's circle, the worst-axis objective over them, and
what both routes of :mod:`orthoglide_cas.maps._routes` share (the status codes, the check of
the centres, the recording of a chunk's errors, the model's description).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.errors import ErrorModel, time_average

#: Status codes, by index.
STATUS: tuple[str, ...] = ("ok", "limits", "workspace", "singular", "serial")
OK, LIMITS, WORKSPACE, SINGULAR, SERIAL = range(5)
#: The status code of each status of the feasibility chain and of an exact decision.
EXACT_STATUS = {"ok": OK, "workspace": WORKSPACE, "joint_range": WORKSPACE,
                "serial": SERIAL, "singular": SINGULAR}


@dataclass
class CenterErrors:
    """Per-centre results, coordinate first: ``max_mm``, ``mean_mm`` are ``(pose, m)`` (the
    Orthoglide's 3), the peaks ``(joints, m)``.

    ``feasibility`` (a mechanism other than the Orthoglide; else None) says per centre how
    its path was decided for all t: ``exact`` or ``certified``
    (:func:`~orthoglide_cas.path.feasibility.decide_circle`), ``sampled`` (no decision available:
    the status is the sampled chain's), or ``""`` (refused by the samples already).

    ``angle_rows`` are the rows of ``max_mm``/``mean_mm`` that are angles (a mechanism's φ,
    in rad; the others are lengths in mm).  The **objective** of maps and placements never
    mixes the two: :attr:`worst_max_mm` is the max over the length rows only (mm), and
    :attr:`worst_max_rad` over the angle rows only (rad), reported beside it.  A pose with
    no length coordinate (a pure orientation mechanism) takes the angle max as its objective.
    """

    max_mm: np.ndarray
    mean_mm: np.ndarray
    peak_velocity: np.ndarray
    peak_acceleration: np.ndarray
    status: np.ndarray
    feasibility: np.ndarray | None = None
    angle_rows: tuple[int, ...] = ()

    def _worst(self, angles: bool) -> np.ndarray:
        rows = [i for i in range(self.max_mm.shape[0]) if (i in self.angle_rows) == angles]
        if not rows:
            return np.full(self.max_mm.shape[1:], np.nan)
        return self.max_mm[rows].max(axis=0)

    @property
    def worst_max_mm(self) -> np.ndarray:
        """max over the length axes (mm) of the per-axis max; NaN where not computed, or when
        the pose has no length axis.  Angle axes are not in it (see :attr:`worst_max_rad`)."""
        return self._worst(False)

    @property
    def worst_max_rad(self) -> np.ndarray:
        """max over the angle axes (rad) of the per-axis max; NaN where not computed or when
        the pose has no angle."""
        return self._worst(True)

    @property
    def objective_unit(self) -> str:
        """``"mm"`` (the max over the length axes), or ``"rad"`` for a pose of angles only."""
        return "rad" if len(self.angle_rows) == self.max_mm.shape[0] else "mm"

    @property
    def objective(self) -> np.ndarray:
        """The worst-axis max that maps rank and placements minimise, in
        :attr:`objective_unit`: :attr:`worst_max_mm`, or :attr:`worst_max_rad` when the pose
        has no length axis.

        Examples
        --------
        >>> res = CenterErrors(np.array([[1.0], [2.0], [0.5]]), np.zeros((3, 1)),
        ...                    np.zeros((3, 1)), np.zeros((3, 1)), np.zeros(1, dtype=np.int8),
        ...                    angle_rows=(2,))
        >>> res.objective.tolist(), res.worst_max_rad.tolist(), res.objective_unit
        ([2.0], [0.5], 'mm')
        """
        return self.worst_max_rad if self.objective_unit == "rad" else self.worst_max_mm

    @staticmethod
    def concatenate(parts: list[CenterErrors]) -> CenterErrors:
        if not parts:
            raise InputError("no centres to evaluate")
        cat = {name: np.concatenate([getattr(p, name) for p in parts], axis=-1)
               for name in ("max_mm", "mean_mm", "peak_velocity", "peak_acceleration", "status")}
        if any(p.feasibility is not None for p in parts):
            cat["feasibility"] = np.concatenate([
                p.feasibility if p.feasibility is not None
                else np.full(p.status.shape, "", dtype=object) for p in parts])
        return CenterErrors(**cat, angle_rows=parts[0].angle_rows)


def objective_description(pose, angle_rows) -> str:
    """What the worst-axis objective is over ``pose`` (names) with angles at ``angle_rows``.

    Parameters
    ----------
    pose : sequence of str
        The interface coordinate names (:func:`pose_names`).
    angle_rows : collection of int
        The positions in ``pose`` of the angle coordinates (rad); the others are lengths (mm).

    Returns
    -------
    str
        One sentence naming the axes the objective maximises over and their unit.

    Examples
    --------
    >>> objective_description(("x", "y", "phi"), (2,))
    'max over the length axes (x, y) of max over t of |dX_i|, mm; the angle axes (phi) ...'
    """
    lengths = [p for i, p in enumerate(pose) if i not in angle_rows]
    angles = [p for i, p in enumerate(pose) if i in angle_rows]
    if not angles:
        return "max over the axes of max over t of |dX_i| (mm, Table 2 convention)"
    if not lengths:
        return (f"max over the angle axes ({', '.join(angles)}) of max over t of |dX_i|, rad "
                "(the pose has no length axis)")
    return (f"max over the length axes ({', '.join(lengths)}) of max over t of |dX_i|, mm; "
            f"the angle axes ({', '.join(angles)}) are not in it: their max is worst_max_rad, rad")


def centre_array(centers, rows: int, what: str = "") -> np.ndarray:
    """``centers`` as a finite float array of shape ``(rows, m)``.

    Parameters
    ----------
    centers : array_like
        Circle centres, coordinate first.
    rows : int
        The number of coordinates.
    what : str, optional
        Said after the expected shape in the error message.

    Returns
    -------
    numpy.ndarray, shape (rows, m)

    Examples
    --------
    >>> centre_array([[0], [1], [2]], 3).shape
    (3, 1)
    >>> centre_array([[0, 1]], 3)
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.exceptions.InputError: centers must have shape (3, m), got (1, 2)
    """
    try:
        centers = np.asarray(centers, dtype=float)
    except (TypeError, ValueError, OverflowError) as exc:
        raise InputError(f"centers must be finite numbers of shape ({rows}, m): {exc}") from None
    if centers.ndim != 2 or centers.shape[0] != rows:
        raise InputError(f"centers must have shape ({rows}, m){what}, got {centers.shape}")
    if not np.all(np.isfinite(centers)):
        raise InputError("centers contain a non-finite value")
    return centers


def record(out: CenterErrors, idx: np.ndarray, dx: np.ndarray, rhod: np.ndarray,
           rhodd: np.ndarray) -> None:
    """Write the errors and peak rates of the centres ``idx`` into ``out``.

    Parameters
    ----------
    out : CenterErrors
        The chunk's results (changed in place).
    idx : numpy.ndarray of int
        The centres computed, in ``out``'s order.
    dx : numpy.ndarray, shape (pose, len(idx), n)
        The projected errors ``|ΔX_i|`` per sample.
    rhod, rhodd : numpy.ndarray, shape (joints, len(idx), n)
        The joint velocities and accelerations per sample.

    Examples
    --------
    >>> out = CenterErrors(*(np.full((1, 2), np.nan) for _ in range(4)), np.zeros(2, np.int8))
    >>> record(out, np.array([1]), np.array([[[1.0, 3.0]]]), np.ones((1, 1, 2)),
    ...        -np.ones((1, 1, 2)))
    >>> out.max_mm.tolist(), out.mean_mm.tolist(), out.peak_acceleration.tolist()
    ([[nan, 3.0]], [[nan, 2.0]], [[nan, 1.0]])
    """
    out.max_mm[:, idx] = dx.max(axis=-1)
    out.mean_mm[:, idx] = time_average(dx.reshape(-1, dx.shape[-1])).reshape(dx.shape[0], -1)
    out.peak_velocity[:, idx] = np.abs(rhod).max(axis=-1)
    out.peak_acceleration[:, idx] = np.abs(rhodd).max(axis=-1)


def model_description(model) -> dict:
    """What a map or a placement records of its error model.

    Parameters
    ----------
    model : ErrorModel or a fitted model
        The model of the joint errors.

    Returns
    -------
    dict
        The paper form's k's, or the fitted model's ``as_dict()``, or its repr.

    Examples
    --------
    >>> model_description(ErrorModel(1.0, 2.0, 3.0))
    {'k': [1.0, 2.0, 3.0], 'form': 'k1 + k2 rhod + k3 rhodd'}
    """
    if isinstance(model, ErrorModel):
        return {"k": list(model.k), "form": "k1 + k2 rhod + k3 rhodd"}
    describe = getattr(model, "as_dict", None)
    return describe() if describe else {"model": repr(model)}
