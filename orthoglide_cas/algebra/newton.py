"""Newton's method in floats: the one iteration every float polish of the package runs.

:func:`newton` iterates ``y ← y − J(y)⁻¹ F(y)`` on one point or on a batch of points (the
columns of ``y``), each column on its own: the caller gives the Newton step (``solve``, in
its own arithmetic, so each caller's floats are those it always computed) and the stopping
rule, either

* a *step* rule: a column has converged when its step is at most ``tol · scale`` (in the
  max norm) and fails when the step cannot be computed or leaves the finite floats; or
* a *residual* rule: a step is kept only if it lowers the residual ``residual(y)``; the
  column stops at the first step that does not (or when the residual is 0), keeping its
  best iterate.

Examples
--------
>>> import numpy as np
>>> def solve(y, idx):                  # x² = 2 and x² = 9, one column each
...     return (y * y - np.array([2.0, 9.0])[idx]) / (2 * y), np.ones(y.shape[1], bool)
>>> y, ok = newton(solve, np.ones((1, 2)), steps=30, tol=1e-15)
>>> y.round(12).tolist(), ok.tolist()
([[1.414213562373, 3.0]], [True, True])
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

__all__ = ["newton"]


def newton(solve: Callable, y, *, steps: int, tol: float | None = None, scale=1.0,
           residual: Callable | None = None):
    """Newton iterations on one point or on the columns of a batch, each column on its own.

    Parameters
    ----------
    solve : callable
        The Newton step.  Batch (``y`` of shape ``(k, m)``): ``solve(Y, idx) -> (step, ok)``
        with ``Y = y[:, idx]`` the live columns, ``step`` of shape ``(k, len(idx))`` and
        ``ok`` a boolean ``(len(idx),)``, False where the step could not be computed.  One
        point (``y`` of shape ``(k,)``): ``solve(y) -> step``, raising
        :class:`numpy.linalg.LinAlgError` when it cannot be computed.
    y : array_like, shape (k,) or (k, m)
        The start(s), copied.
    steps : int
        The most Newton steps.
    tol : float, optional
        The step rule: a column has converged once ``max |step| <= tol * scale``.  A column
        fails (and stops) when its step cannot be computed or its iterate is not finite.
    scale : float or array_like, shape (m,)
        The scale of the step rule, per column.
    residual : callable, optional
        The residual rule instead: ``residual(Y, idx)`` (batch, shape ``(len(idx),)``) or
        ``residual(y)`` (one point, a float).  A step is kept only if it lowers the residual;
        a column stops at the first that does not, or at a residual of 0.

    Returns
    -------
    y : numpy.ndarray
        The last kept iterates, the shape of the start.
    converged : numpy.ndarray of bool, shape (m,), or bool
        Step rule: the columns that converged.  Residual rule: those whose residual is 0.

    Examples
    --------
    >>> import numpy as np
    >>> y, ok = newton(lambda v: (v * v - 2.0) / (2 * v), np.array([1.0]), steps=30, tol=1e-15)
    >>> y.round(12).tolist(), ok
    ([1.414213562373], True)
    >>> newton(lambda v: (v * v - 2.0) / (2 * v), np.array([1.0]), steps=2,
    ...        residual=lambda v: abs(float(v[0] * v[0] - 2.0)))[0].tolist()
    [1.4166666666666667]
    """
    if np.ndim(y) == 1:
        return _point(solve, y, steps, tol, scale, residual)
    y = np.array(y, dtype=float)
    m = y.shape[1]
    scale = np.broadcast_to(np.asarray(scale, dtype=float), (m,))
    done = np.zeros(m, dtype=bool)
    stop = ~np.isfinite(y).all(axis=0)
    res = None if residual is None else np.asarray(residual(y, np.arange(m)), dtype=float)
    if res is not None:
        done = res == 0
    for _ in range(steps):
        act = np.flatnonzero(~done & ~stop)
        if act.size == 0:
            break
        step, ok = solve(y[:, act], act)
        new = y[:, act] - step
        ok = ok & np.isfinite(new).all(axis=0)
        if res is not None:
            r = np.full(act.size, np.nan)
            if ok.any():
                r[ok] = residual(new[:, ok], act[ok])
            ok &= r < res[act]
            stop[act[~ok]] = True
            y[:, act[ok]] = new[:, ok]
            res[act[ok]] = r[ok]
            done[act[ok]] = r[ok] == 0
            continue
        stop[act[~ok]] = True
        good = act[ok]
        y[:, good] = new[:, ok]
        with np.errstate(invalid="ignore"):
            conv = np.abs(step[:, ok]).max(axis=0, initial=0.0) <= tol * scale[good]
        done[good[conv]] = True
    return y, done


def _point(solve: Callable, y, steps: int, tol: float | None, scale,
           residual: Callable | None):
    """:func:`newton` on one point: the iteration of a batch of one column, step for step
    (the same floats), without the batch's bookkeeping (twice as fast per call)."""
    y = np.array(y, dtype=float)
    scale = float(np.broadcast_to(np.asarray(scale, dtype=float), (1,))[0])
    stop = not np.isfinite(y).all()
    res = None if residual is None else float(residual(y))
    done = res == 0
    for _ in range(steps):
        if done or stop:
            break
        try:
            step = solve(y)
        except np.linalg.LinAlgError:
            break
        new = y - step
        if not np.isfinite(new).all():
            break
        if res is not None:
            r = float(residual(new))
            if not r < res:
                break
            y, res, done = new, r, r == 0
            continue
        y = new  # finite, so is the step
        done = bool(np.abs(step).max(initial=0.0) <= tol * scale)
    return y, bool(done)
