"""The fit (private): linear least squares of a model on measurements, its statistics.

One SVD with column scaling per fit; standard errors from ``(AᵀA)⁻¹ s²``, Student t
intervals, R², residual statistics per joint (Durbin–Watson, lag-1 autocorrelation) and the
Gaussian AIC/BIC that :func:`compare_models` ranks models by.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from orthoglide_cas.base.checks import flag, show
from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.base.numbers import finite_float
from orthoglide_cas.errors.fitting._measurements import Measurements
from orthoglide_cas.errors.fitting._models import K_UNITS, MODELS, TERMS, FittedModel
from orthoglide_cas.errors.fitting._statistics import student_t_ppf

#: RMS of ρ̇ (mm/s) or ρ̈ (mm/s²) over the data at or below which a joint is taken as at rest:
#: the coefficient of that rate cannot be fitted from it.
AT_REST = 1e-9


@dataclass
class FitResult:
    """Least-squares fit of one model; every array in ``k_unit`` unless named ``*_mm``.

    ``k``, ``se``, ``ci_low``, ``ci_high`` are ``(p,)`` for a shared fit and ``(joints, p)``
    per joint (3 joints for the Orthoglide).  ``r2`` is over all joints; ``joints`` holds
    per-joint R² and residual statistics.
    """

    model: str
    terms: tuple
    per_joint: bool
    k_unit: str
    k: np.ndarray
    se: np.ndarray
    ci_low: np.ndarray
    ci_high: np.ndarray
    level: float
    t_quantile: float
    n_obs: int
    n_params: int
    dof: int
    sigma_mm: float
    r2: float
    adj_r2: float
    aic: float
    bic: float
    joints: list
    fitted_mm: np.ndarray = field(repr=False)
    fitted_model: FittedModel = field(repr=False)

    def as_dict(self) -> dict:
        return {
            "model": self.model, "terms": list(self.terms),
            "term_descriptions": [TERMS[t][0] for t in self.terms],
            "per_joint": self.per_joint, "k_unit": self.k_unit,
            "k_convention": ("k's give delta rho in " + self.k_unit
                             + " from rates in mm/s and mm/s^2"
                             + (" (the paper's Eq. 13 convention)" if self.k_unit == "m"
                                else "")),
            "k": self.k.tolist(), "se": self.se.tolist(),
            "ci": {"level": self.level, "low": self.ci_low.tolist(),
                   "high": self.ci_high.tolist(), "t_quantile": self.t_quantile},
            "n_obs": self.n_obs, "n_params": self.n_params, "dof": self.dof,
            "sigma_um": self.sigma_mm * 1e3, "r2": self.r2, "adj_r2": self.adj_r2,
            "aic": self.aic, "bic": self.bic, "joints": self.joints,
            "model_for_maps": self.fitted_model.as_dict(),
        }


def _design(meas_rhod, meas_rhodd, terms) -> np.ndarray:
    return np.stack([TERMS[t][1](meas_rhod, meas_rhodd) for t in terms], axis=-1)


def _check_excitation(A: np.ndarray, terms, per_joint: bool) -> None:
    """Raise if a rate regressor is (numerically) zero where its coefficient is fitted.

    Column scaling makes the rank test blind to a column of rounding noise (a joint that never
    moves has ρ̇ of order 1e-15 mm/s), so each rate column is compared with :data:`AT_REST`
    and, in a per-joint fit, with the same column of the joint that moves most.
    """
    rms = np.sqrt(np.mean(A**2, axis=1))  # (joints, p)
    for t, term in enumerate(terms):
        if term not in ("rhod", "rhodd"):
            continue
        unit = TERMS[term][0].split(", ")[1]
        if not per_joint:
            total = float(np.sqrt(np.mean(rms[:, t] ** 2)))
            if total <= AT_REST:
                raise InputError(f"no joint moves on these data (RMS of {term} {total:.1e} "
                                 f"{unit}): the model's {term} term cannot be fitted; choose "
                                 "a model without it")
            continue
        ref = float(rms[:, t].max())
        for i in range(A.shape[0]):
            if rms[i, t] <= max(AT_REST, math.sqrt(np.finfo(float).eps) * ref):
                raise InputError(f"joint {i + 1} does not move on these data (RMS of {term} "
                                 f"{rms[i, t]:.1e} {unit}, against {ref:.1e} on the joint that "
                                 f"moves most): a per-joint fit cannot determine its {term} "
                                 "term; fit the joints together or choose a simpler model")


def _lstsq(A: np.ndarray, y: np.ndarray):
    """Least squares by one SVD, with column scaling; returns (coef, (A^T A)^-1)."""
    norms = np.linalg.norm(A, axis=0)
    norms[norms == 0] = 1.0
    u, s, vt = np.linalg.svd(A / norms, full_matrices=False)
    # numpy.linalg.lstsq's default rank test (rcond = eps * max(shape))
    if s[-1] <= np.finfo(float).eps * max(A.shape) * s[0]:
        raise InputError("the regressors are linearly dependent on these data "
                         "(e.g. a joint never moves); choose a simpler model")
    coef = vt.T @ ((u.T @ y) / s)
    cov = (vt.T / s**2) @ vt
    return coef / norms, cov / np.outer(norms, norms)


def _residual_stats(res: np.ndarray, y: np.ndarray) -> dict:
    ss_res = float(res @ res)
    ss_tot = float(((y - y.mean()) ** 2).sum())
    dw = float((np.diff(res) ** 2).sum() / ss_res) if ss_res > 0 else math.nan
    c = res - res.mean()
    lag1 = float((c[1:] @ c[:-1]) / (c @ c)) if (c @ c) > 0 else math.nan
    return {"r2": 1.0 - ss_res / ss_tot if ss_tot > 0 else math.nan,
            "rms_um": math.sqrt(ss_res / res.size) * 1e3,
            "max_abs_um": float(np.abs(res).max()) * 1e3,
            "mean_um": float(res.mean()) * 1e3, "std_um": float(res.std()) * 1e3,
            "durbin_watson": dw, "lag1_autocorrelation": lag1}


def _loglik(rss_list, n_list, y: np.ndarray) -> float:
    """Gaussian log-likelihood at the ML variances RSS/n, each floored at the rounding of the
    data (an exact fit, RSS = 0, would make it infinite)."""
    floor = max((np.finfo(float).eps * float(np.abs(y).max())) ** 2, np.finfo(float).tiny)
    return sum(-0.5 * n * (math.log(2 * math.pi * max(rss / n, floor)) + 1.0)
               for rss, n in zip(rss_list, n_list, strict=True))


def _check_measurements(meas) -> None:
    if not isinstance(meas, Measurements):
        raise InputError(f"meas must be Measurements (from read_measurements), got {show(meas)}")


def fit_error_model(meas: Measurements, model: str = "paper", per_joint: bool = False,
                    k_unit: str = "m", level: float = 0.95) -> FitResult:
    """Fit ``Δρ_i = Σ_j k_j f_j(ρ̇_i, ρ̈_i)`` by linear least squares.

    Parameters
    ----------
    meas : Measurements
    model : str
        A key of :data:`MODELS`: ``"paper"`` (Eq. 12), ``"friction"`` (Eq. 12 +
        ``k4 sign(ρ̇)``), ``"rate"``, ``"constant"``.
    per_joint : bool
        One set of constants per joint instead of one shared by all joints (the paper's).
    k_unit : {"m", "mm", "um"}
        Unit of the Δρ the constants produce (default "m", the paper's convention).
    level : float
        Confidence level of the intervals (Student t with ``n - p`` degrees of freedom).

    Returns
    -------
    FitResult
        The constants ``k`` with their standard errors and confidence intervals, R², the
        residual statistics per joint, AIC and BIC.

    Notes
    -----
    The standard errors assume independent residuals of equal variance (per joint for a
    per-joint fit).  Residuals of a time series are usually correlated — see the
    Durbin–Watson statistic and the lag-1 autocorrelation reported per joint; values far from
    2 and 0 mean the intervals are too narrow.  ``aic``/``bic`` are ``2k - 2 ln L`` and
    ``k ln n - 2 ln L`` of the Gaussian likelihood, the variance(s) counted in ``k``.

    Examples
    --------
    >>> from orthoglide_cas.errors.fitting import simulate_measurements
    >>> m = simulate_measurements(["T3", "T5"], samples=401, noise_um=10.0, seed=3)
    >>> f = fit_error_model(m, per_joint=True)
    >>> f.k.shape, bool(f.r2 > 0.9)
    ((3, 3), True)
    """
    _check_measurements(meas)
    per_joint = flag(per_joint, "per_joint")
    if not isinstance(model, str) or model not in MODELS:
        raise InputError(f"unknown model {show(model)}; choose one of {', '.join(MODELS)}")
    if not isinstance(k_unit, str) or k_unit not in K_UNITS:
        raise InputError(f"unknown k unit {show(k_unit)}; choose one of {', '.join(K_UNITS)}")
    level = finite_float(level, "confidence level")
    if not 0.0 < level < 1.0:
        raise InputError(f"confidence level must be in (0, 1), got {level}")
    terms = MODELS[model]
    p = len(terms)
    A = _design(meas.rhod, meas.rhodd, terms)  # (joints, n, p)
    y = meas.drho  # (joints, n), mm
    n = meas.n
    J = y.shape[0]
    _check_excitation(A, terms, per_joint)
    fitted = np.empty_like(y)
    joints = []
    if per_joint:
        if n <= p:
            raise InputError(f"{n} samples per joint; the fit needs more than {p}")
        dof = n - p
        tq = student_t_ppf(0.5 + level / 2, dof)
        k = np.empty((J, p))
        se = np.empty((J, p))
        rss = []
        for i in range(J):
            coef, cov = _lstsq(A[i], y[i])
            fitted[i] = A[i] @ coef
            r = y[i] - fitted[i]
            rss.append(float(r @ r))
            s2 = rss[-1] / dof
            k[i], se[i] = coef, np.sqrt(np.diag(cov) * s2)
            joints.append({"joint": i + 1, **_residual_stats(r, y[i])})
        n_obs, n_params, sigma = J * n, J * p, math.sqrt(sum(rss) / (J * dof))
        ll, n_ic_params = _loglik(rss, [n] * J, y), J * p + J
        k_rows = k
    else:
        if J * n <= p:
            raise InputError(f"{J * n} observations; the fit needs more than {p}")
        dof = J * n - p
        tq = student_t_ppf(0.5 + level / 2, dof)
        coef, cov = _lstsq(A.reshape(-1, p), y.reshape(-1))
        fitted = A @ coef
        r_all = y - fitted
        rss_total = float((r_all**2).sum())
        s2 = rss_total / dof
        k, se = coef, np.sqrt(np.diag(cov) * s2)
        for i in range(J):
            joints.append({"joint": i + 1, **_residual_stats(r_all[i], y[i])})
        n_obs, n_params, sigma = J * n, p, math.sqrt(s2)
        ll, n_ic_params = _loglik([rss_total], [J * n], y), p + 1
        k_rows = np.tile(k, (J, 1))
    resid = (y - fitted).reshape(-1)
    ss_res = float(resid @ resid)
    yy = y.reshape(-1)
    ss_tot = float(((yy - yy.mean()) ** 2).sum())
    r2 = 1.0 - ss_res / ss_tot if ss_tot > 0 else math.nan
    adj = 1.0 - (1.0 - r2) * (n_obs - 1) / (n_obs - n_params) if ss_tot > 0 else math.nan
    f = K_UNITS[k_unit]
    fm = FittedModel(model, terms, tuple(tuple(float(v) for v in row) for row in k_rows))
    return FitResult(
        model=model, terms=terms, per_joint=per_joint, k_unit=k_unit,
        k=k * f, se=se * f, ci_low=(k - tq * se) * f, ci_high=(k + tq * se) * f,
        level=level, t_quantile=tq, n_obs=n_obs, n_params=n_params, dof=dof, sigma_mm=sigma,
        r2=r2, adj_r2=adj, aic=2 * n_ic_params - 2 * ll,
        bic=n_ic_params * math.log(n_obs) - 2 * ll, joints=joints, fitted_mm=fitted,
        fitted_model=fm,
    )


def compare_models(meas: Measurements, models=None, per_joint=(False, True)) -> list[dict]:
    """AIC and BIC of several models on the same data, best (lowest BIC) first.

    Parameters
    ----------
    meas : Measurements
        From :func:`read_measurements` or :func:`simulate_measurements`.
    models : sequence of str, optional
        Keys of :data:`MODELS` (default: all of them).
    per_joint : sequence of bool
        Fit each model shared by the joints (False), per joint (True), or both (default).

    Returns
    -------
    list of dict
        One row per model fitted: ``model``, ``per_joint``, ``params``, ``r2``,
        ``sigma_um``, ``aic``, ``bic``, ``delta_aic``, ``delta_bic``, ``akaike_weight``.

    Examples
    --------
    >>> from orthoglide_cas.errors.fitting import simulate_measurements
    >>> m = simulate_measurements(["T3"], samples=401, friction_mm=0.05, noise_um=5, seed=2)
    >>> compare_models(m, per_joint=(False,))[0]["model"]
    'friction'
    """
    _check_measurements(meas)
    rows = []
    for name in models or MODELS:
        for pj in per_joint:
            try:
                fit = fit_error_model(meas, name, per_joint=pj)
            except InputError:
                continue
            rows.append({"model": name, "per_joint": pj, "params": fit.n_params,
                         "r2": fit.r2, "sigma_um": fit.sigma_mm * 1e3,
                         "aic": fit.aic, "bic": fit.bic})
    rows.sort(key=lambda r: r["bic"])
    if rows:
        best_aic = min(r["aic"] for r in rows)
        weights = [math.exp(-0.5 * (r["aic"] - best_aic)) for r in rows]
        total = sum(weights)
        for r, w in zip(rows, weights, strict=True):
            r["delta_aic"] = r["aic"] - best_aic
            r["delta_bic"] = r["bic"] - rows[0]["bic"]
            r["akaike_weight"] = w / total
    return rows

