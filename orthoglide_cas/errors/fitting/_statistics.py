"""Statistics (private): Table 1 of the data, Student's t distribution.

Student's t is scipy's (:func:`scipy.special.stdtr` and its inverse
:func:`scipy.special.stdtrit`, what :data:`scipy.stats.t` calls, without the second it takes to
import :mod:`scipy.stats`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from orthoglide_cas.base.exceptions import InputError

if TYPE_CHECKING:
    from orthoglide_cas.errors.fitting._measurements import Measurements


def _trapezoid_mean(t: np.ndarray, v: np.ndarray) -> np.ndarray:
    if t.size < 2:
        return v[..., 0]
    dt = np.diff(t)
    return (0.5 * (v[..., 1:] + v[..., :-1]) * dt).sum(axis=-1) / (t[-1] - t[0])


def data_statistics(meas: Measurements) -> list[dict]:
    """Table 1 of the data: min, max and mean |Δρ_i| (time average) per run, in µm; one entry
    ``d<joint>`` per joint (``drho1..3`` for the Orthoglide).

    Parameters
    ----------
    meas : Measurements
        The measured (or simulated) joint errors, ``drho`` in mm.

    Returns
    -------
    list of dict
        One per run, in order: ``trajectory`` (its label), ``samples`` (int) and per joint
        ``d<joint>`` → ``{"min_um", "max_um", "mean_abs_um"}`` (floats, µm).

    Examples
    --------
    >>> from orthoglide_cas.errors.fitting import simulate_measurements
    >>> m = simulate_measurements(["T3"], samples=101, noise_um=0.0)
    >>> s = data_statistics(m)[0]
    >>> s["trajectory"], round(s["drho3"]["max_um"], 1)
    ('T3', 40.0)
    """
    out = []
    for k, label in enumerate(meas.runs):
        sel = meas.run == k
        t, d = meas.t[sel], meas.drho[:, sel] * 1e3
        avg = _trapezoid_mean(t, np.abs(d))
        row = {"trajectory": label, "samples": int(sel.sum())}
        for i, name in enumerate(getattr(meas, "joints", ("rho1", "rho2", "rho3"))):
            row[f"d{name}"] = {"min_um": float(d[i].min()), "max_um": float(d[i].max()),
                                   "mean_abs_um": float(avg[i])}
        out.append(row)
    return out


def student_t_cdf(x: float, df: float) -> float:
    """CDF of Student's t distribution with ``df`` degrees of freedom (:func:`scipy.special.stdtr`).

    Parameters
    ----------
    x : float
        The point.
    df : float
        Degrees of freedom, positive.

    Returns
    -------
    float
        ``P(T ≤ x)``.

    Examples
    --------
    >>> import math
    >>> round(student_t_cdf(1.0, 1), 12) == round(0.5 + math.atan(1.0) / math.pi, 12)
    True
    """
    from scipy.special import stdtr

    if not df > 0:
        raise InputError(f"degrees of freedom must be positive, got {df}")
    return float(stdtr(df, x))


def student_t_ppf(p: float, df: float) -> float:
    """Quantile of Student's t with ``df`` degrees of freedom (:func:`scipy.special.stdtrit`).

    Parameters
    ----------
    p : float
        The probability, in (0, 1).
    df : float
        Degrees of freedom, positive.

    Returns
    -------
    float
        The ``x`` with ``P(T ≤ x) = p``.

    Examples
    --------
    >>> round(student_t_ppf(0.975, 10), 6)
    2.228139
    """
    from scipy.special import stdtrit

    if not 0.0 < p < 1.0:
        raise InputError(f"probability must be in (0, 1), got {p}")
    if not df > 0:
        raise InputError(f"degrees of freedom must be positive, got {df}")
    return float(stdtrit(df, p))
