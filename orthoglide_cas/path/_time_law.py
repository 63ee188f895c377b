"""The time law of every path: the quintic ``s(t)`` that runs a path once over ``[0, T]``.

Re-exported by :mod:`orthoglide_cas.path.trajectory` (where it is documented).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import sympy as sp

from orthoglide_cas.base.limits import MAX_DURATION, MIN_DURATION
from orthoglide_cas.base.numbers import exact_rational, finite_float
from orthoglide_cas.mechanisms.orthoglide import T

__all__ = ["QuinticTimeLaw"]


def _positive(value, name: str, maximum: float, minimum: float | None = None) -> float:
    """A positive finite float within the documented range (:mod:`orthoglide_cas.base.limits`)."""
    return finite_float(value, name, positive=True, minimum=minimum, maximum=maximum)


@dataclass(frozen=True)
class QuinticTimeLaw:
    """The fifth-order time law ``s(τ) = 10τ³ - 15τ⁴ + 6τ⁵``, ``τ = t / T``.

    Zero velocity and acceleration at both ends; ``s`` runs from 0 to 1 over ``[0, T]``.

    Examples
    --------
    >>> law = QuinticTimeLaw(2.0)
    >>> float(law.s(1.0)), float(law.ds(1.0)), float(law.dds(0.0))
    (0.5, 0.9375, 0.0)
    """

    duration: float = 1.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "duration", _positive(self.duration, "duration", MAX_DURATION,
                                                       MIN_DURATION))

    def s(self, t):
        tau = np.asarray(t, dtype=float) / self.duration
        return tau**3 * (10 - 15 * tau + 6 * tau**2)

    def ds(self, t):
        tau = np.asarray(t, dtype=float) / self.duration
        return 30 * tau**2 * (1 - tau) ** 2 / self.duration

    def dds(self, t):
        tau = np.asarray(t, dtype=float) / self.duration
        return 60 * tau * (1 - tau) * (1 - 2 * tau) / self.duration**2

    def symbolic(self) -> sp.Expr:
        """``s`` as a sympy expression in :data:`orthoglide_cas.mechanisms.orthoglide.T`
        (exact duration).

        Examples
        --------
        >>> sp.expand(QuinticTimeLaw(1).symbolic())
        6*t**5 - 15*t**4 + 10*t**3
        """
        tau = T / exact_rational(self.duration, "duration")
        return tau**3 * (10 - 15 * tau + 6 * tau**2)

