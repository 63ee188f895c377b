"""The result of point certificates: :class:`PointCertificates`, per solution a status and a box.

What :func:`~._points.certify_ikp`, :func:`~._points.certify_dkp` (the Orthoglide's) and
:func:`~._mechanism.certify_mechanism_ikp`, :func:`~._mechanism.certify_mechanism_dkp` (any
other mechanism's) return; a part of its own so that both import it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass
class PointCertificates:
    """Krawczyk certificates for an array of IKP or DKP solutions (coordinate first).

    ``status[n]`` is ``proved`` (exactly one solution of the requested mode in the box
    ``[lower[:, n], upper[:, n]]``, which contains ``solution[:, n]``), ``disproved`` (no
    solution in the box: the float is not a solution) or ``undecided``.

    Examples
    --------
    >>> from orthoglide_cas.certify import certify_ikp
    >>> cert = certify_ikp([0.0, 0.0, 0.0])
    >>> cert.status.tolist(), bool(cert.contains(np.array([310.0, 310.0, 310.0]))[0])
    (['proved'], True)
    """

    problem: str
    status: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    solution: np.ndarray

    @property
    def proved(self) -> np.ndarray:
        return self.status == "proved"

    @property
    def all_proved(self) -> bool:
        return bool(np.all(self.proved))

    @property
    def max_radius(self) -> float:
        ok = self.proved
        return float(np.max(self.upper[:, ok] - self.lower[:, ok]) / 2) if ok.any() else math.nan

    def contains(self, values) -> np.ndarray:
        values = np.asarray(values, dtype=float).reshape(self.lower.shape[0], -1)
        return np.all((self.lower <= values) & (values <= self.upper), axis=0)
