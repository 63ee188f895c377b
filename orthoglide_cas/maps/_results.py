"""Per-centre results of a map (private part of :mod:`orthoglide_cas.maps.accuracy_map`):
the errors, peaks and status of each centre's circle, and the worst-axis objective over them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from orthoglide_cas.base.exceptions import InputError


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
