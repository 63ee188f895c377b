"""The Krawczyk operator on ``flint.arb_mat``, in any dimension.

The one interval Newton test that proves a box holds exactly one zero of a square system
``F(y) = 0``.  For a box ``Y`` with centre ``y``, a float preconditioner ``C ≈ J(y)⁻¹`` and
an enclosure ``J(Y)`` of the Jacobian on the whole box,

    K(Y) = y - C F(y) + (I - C J(Y)) (Y - y).

If ``K(Y)`` lies in the interior of ``Y``, ``Y`` contains exactly one zero of ``F`` (and
``J`` is regular on ``Y``); if ``F(Y)`` excludes 0, ``Y`` contains none.  Shared by
:mod:`orthoglide_cas.certify` (the Orthoglide's point certificates) and
:mod:`orthoglide_cas.kinematics.solvers` (any mechanism), so neither reaches into the other.

Examples
--------
The zero of ``y² - 2`` near 1.4142:

>>> from flint import arb, arb_mat
>>> test = krawczyk(lambda Y: [Y[0] * Y[0] - 2], lambda Y: arb_mat([[2 * Y[0]]]),
...                 [1.4142135623730951], radius=1e-12)
>>> test.status, bool(test.box[0].contains(arb(2).sqrt()))
('proved', True)
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from flint import arb, arb_mat

from orthoglide_cas.algebra.balls import lower, upper

__all__ = ["MAX_BOX_RADIUS", "KrawczykTest", "box_radius", "preconditioner", "krawczyk"]

#: Largest accepted box radius, relative to the problem's scale: a float farther than this
#: from the true solution is reported as not a solution ("disproved").
MAX_BOX_RADIUS = 1e-6


@dataclass
class KrawczykTest:
    """The outcome of one Krawczyk test.

    ``status`` is ``proved`` (exactly one zero in ``box``), ``disproved`` (``F`` excludes 0
    on ``box``: no zero there) or ``undecided``; ``jacobian`` is the enclosure ``J(box)``
    (None when the test stopped before it); ``lower`` and ``upper`` are the box's float
    bounds, rounded outward.
    """

    status: str
    box: list[arb]
    jacobian: arb_mat | None
    lower: np.ndarray
    upper: np.ndarray


def box_radius(step: float, scale: float) -> float:
    """A box radius for a Newton step of size ``step``: four steps, clamped to
    ``[1e-12, MAX_BOX_RADIUS] × scale``.

    Parameters
    ----------
    step : float
        The size of the last Newton step (same unit as the solution).
    scale : float
        The problem's length scale (e.g. the leg length, mm).

    Returns
    -------
    float
        The radius, in the unit of ``step``.

    Examples
    --------
    >>> box_radius(1e-9, 310.0)
    4e-09
    >>> box_radius(1.0, 310.0) == MAX_BOX_RADIUS * 310.0
    True
    """
    return min(max(4.0 * abs(step), 1e-12 * scale), MAX_BOX_RADIUS * scale)


def preconditioner(jacobian) -> np.ndarray | None:
    """The float inverse of a float Jacobian, or None when it is singular or not finite.

    Parameters
    ----------
    jacobian : array_like, shape (n, n)
        The Jacobian at the midpoint, floats.

    Returns
    -------
    numpy.ndarray, shape (n, n) or None
        Its inverse, or None.

    Examples
    --------
    >>> preconditioner([[2.0, 0.0], [0.0, 4.0]]).tolist()
    [[0.5, 0.0], [0.0, 0.25]]
    >>> preconditioner([[1.0, 1.0], [1.0, 1.0]]) is None
    True
    """
    try:
        C = np.linalg.inv(np.asarray(jacobian, dtype=float))
    except np.linalg.LinAlgError:
        return None
    return C if np.all(np.isfinite(C)) else None


def _column(values) -> arb_mat:
    return arb_mat([[v] for v in values])


@lru_cache(maxsize=16)
def _identity(n: int) -> arb_mat:
    """The n × n identity (never mutated: arb_mat arithmetic returns new matrices)."""
    return arb_mat([[1 if i == j else 0 for j in range(n)] for i in range(n)])


def krawczyk(F: Callable[[list[arb]], Sequence[arb]], J: Callable[[list[arb]], arb_mat],
             y, radius, C=None, *, f0: Sequence[arb] | None = None,
             exclude: bool = True) -> KrawczykTest:
    """The Krawczyk test on the box ``y ± radius``.

    Parameters
    ----------
    F : callable
        Balls ``Y`` (a list of n ``arb``) → an enclosure of ``F`` on them (n ``arb``).
    J : callable
        Balls ``Y`` → an ``n × n`` ``arb_mat`` enclosing the Jacobian of ``F`` on them.
    y : sequence of float
        The centre (a float solution); its floats are exact binary numbers.
    radius : float or sequence of float
        The box's half-width, one for all coordinates or one each.
    C : array_like (n, n), optional
        The preconditioner (``≈ J(y)⁻¹``); default the float inverse of ``J`` at ``y``.
        A singular or non-finite preconditioner gives ``undecided``.
    f0 : sequence of arb, optional
        An enclosure of ``F(y)``; default ``F`` on the point balls of ``y``.  (A caller whose
        ``F`` has ball parameters may pass a tighter one, e.g. a mean-value form.)
    exclude : bool
        First test whether ``F`` excludes 0 on the box (``disproved``); default True.

    Returns
    -------
    KrawczykTest

    Examples
    --------
    >>> from flint import arb_mat
    >>> def F(Y):
    ...     return [Y[0] * Y[0] + Y[1] * Y[1] - 2, Y[0] - Y[1]]
    >>> def J(Y):
    ...     return arb_mat([[2 * Y[0], 2 * Y[1]], [1, -1]])
    >>> krawczyk(F, J, [1.0, 1.0], 1e-9).status
    'proved'
    >>> krawczyk(F, J, [1.0, 1.1], 1e-9).status
    'disproved'
    """
    n = len(y)
    Y0 = [arb(float(v)) for v in y]
    radii = [float(radius)] * n if np.ndim(radius) == 0 else [float(r) for r in radius]
    if len(radii) != n:
        raise ValueError(f"{len(radii)} radii for a box of dimension {n}")
    Y = [Y0[i] + arb(0, radii[i]) for i in range(n)]
    lo = np.array([lower(b) for b in Y])
    hi = np.array([upper(b) for b in Y])
    if C is None:
        JY0 = J(Y0)
        C = preconditioner([[float(JY0[i, j].mid()) for j in range(n)] for i in range(n)])
    else:
        C = np.asarray(C, dtype=float)
        if C.shape != (n, n) or not np.all(np.isfinite(C)):
            C = None
    if C is None:
        return KrawczykTest("undecided", Y, None, lo, hi)
    if exclude and any(v > 0 or v < 0 for v in F(Y)):
        return KrawczykTest("disproved", Y, None, lo, hi)
    f0 = F(Y0) if f0 is None else f0
    Cm = arb_mat(C.tolist())
    JY = J(Y)
    K = _column(Y0) - Cm * _column(f0) + (_identity(n) - Cm * JY) * _column(
        [Y[i] - Y0[i] for i in range(n)])
    inside = all(Y[i].contains_interior(K[i, 0]) for i in range(n))
    return KrawczykTest("proved" if inside else "undecided", Y, JY, lo, hi)
