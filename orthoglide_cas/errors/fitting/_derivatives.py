"""Rates of sampled joints (private): local polynomial least squares, any spacing of t.

A Savitzky–Golay filter generalised to non-uniform t: at each sample a polynomial is fitted by
least squares to the nearest samples, and its first and second derivatives there are taken.
"""

from __future__ import annotations

import numpy as np

from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.base.limits import MEMORY_BUDGET


def local_polynomial_derivatives(t, y, window: int = 7, degree: int = 3):
    """First and second derivatives of sampled ``y(t)`` by local polynomial least squares.

    Parameters
    ----------
    t : array_like, shape (n,)
        Strictly increasing sample times (any spacing).
    y : array_like, shape (..., n)
    window : int
        Samples per local fit (odd, > degree).
    degree : int
        Degree of the local polynomial (>= 2).

    Returns
    -------
    (dy, ddy) : arrays shaped like ``y``

    Examples
    --------
    >>> t = np.linspace(0, 1, 21)
    >>> d1, d2 = local_polynomial_derivatives(t, t**3)
    >>> bool(np.allclose(d1, 3 * t**2) and np.allclose(d2, 6 * t))
    True
    """
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    n = t.size
    if degree < 2 or window <= degree or window % 2 == 0:
        raise InputError(f"need an odd window > degree >= 2, got window={window}, "
                         f"degree={degree}")
    if n < window:
        raise InputError(f"{n} samples in a run; differentiation needs at least {window}")
    if 4 * 8 * n * window * (degree + 1) > MEMORY_BUDGET:  # V, its powers, W: (n, w, p)
        raise InputError(f"{n} samples x window {window} x degree {degree} exceed the memory "
                         "budget of 1 GiB; use a smaller window or degree")
    h = window // 2
    start = np.clip(np.arange(n) - h, 0, n - window)
    idx = start[:, None] + np.arange(window)[None, :]  # (n, w)
    scale = (t[-1] - t[0]) / (n - 1)
    u = (t[idx] - t[:, None]) / scale  # (n, w), local abscissa around each sample
    V = u[:, :, None] ** np.arange(degree + 1)  # (n, w, p)
    # coefficients = (V^T V)^-1 V^T y; the rows of the solve that give c1, c2
    G = np.einsum("nwp,nwq->npq", V, V)
    W = np.linalg.solve(G, np.swapaxes(V, 1, 2))  # (n, p, w)
    yw = y[..., idx]  # (..., n, w)
    c1 = np.einsum("nw,...nw->...n", W[:, 1, :], yw)
    c2 = np.einsum("nw,...nw->...n", W[:, 2, :], yw)
    return c1 / scale, 2.0 * c2 / scale**2

