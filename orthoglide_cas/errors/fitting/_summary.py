"""A fit to summary statistics (private): the k's from Table 1's min, max and mean |Δρ|.

The paper publishes only the statistics of its measured joint errors (Table 1: min, max and
mean |Δρ_i| per joint and trajectory), not the samples, so :func:`fit_error_model` cannot be
run on them.  What can be fitted is the model's own statistics along the five joint motions:
for constants ``c`` the model ``Δρ_i(t) = Σ_j c_j f_j(ρ̇_i(t), ρ̈_i(t))`` gives, per run and
joint,

* ``min_t Δρ_i`` and ``max_t Δρ_i``: a minimum (maximum) of functions linear in ``c``, so
  concave (convex) and piecewise linear in ``c``, linear where the sample that attains it
  does not change;
* ``mean_t |Δρ_i|``: piecewise linear too, linear where no sample changes sign.

So the statistics are linear in ``c`` only region by region, and the least-squares cost is a
piecewise quadratic: a nonlinear least squares.  :func:`fit_statistics` minimises it in two
steps: ``scipy.optimize.least_squares`` (trust region, exact piecewise Jacobian) from a grid
of starting points, then an **active-set iteration** that is exact on this problem: with the
attaining samples and the signs of the best point fixed, the statistics *are* linear in
``c``; their linear least squares is solved, the samples and signs are recomputed at the
solution, and this repeats until they no longer change.  The result is then the exact
least-squares solution of the linear problem of its own region (``stable``), a stationary
point of the cost, the best over all starts.

Units: the statistics are in µm (Table 1's), the rates in mm/s and mm/s²; internally the
constants give Δρ in µm, and they are reported in ``k_unit`` (default "m", the convention of
Eq. 13 that reproduces Table 2, see :data:`~orthoglide_cas.errors.fitting.K_UNITS`).
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field

import numpy as np

from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.base.paper import TABLE1
from orthoglide_cas.errors.fitting._models import K_UNITS, MODELS, TERMS, FittedModel

#: The statistics per run and joint, in Table 1's order (keys of data_statistics' entries).
STATISTICS = ("min_um", "max_um", "mean_abs_um")

_UM_PER_MM = 1e3


def table1_statistics() -> list[dict]:
    """The paper's Table 1 in the format of :func:`~orthoglide_cas.errors.fitting.data_statistics`.

    One entry per trajectory, ``drho1..3`` each with ``min_um``, ``max_um`` and
    ``mean_abs_um`` (µm, the printed numbers as floats; ``samples`` is None: unpublished).

    Returns
    -------
    list of dict
        ``T1`` … ``T5``, each ``trajectory``, ``samples`` (None) and ``drho1``, ``drho2``,
        ``drho3`` → ``{"min_um", "max_um", "mean_abs_um"}``.

    Examples
    --------
    >>> rows = table1_statistics()
    >>> rows[0]["trajectory"], rows[0]["drho1"]
    ('T1', {'min_um': -280.6, 'max_um': 584.8, 'mean_abs_um': 125.8})
    """
    rows = []
    for name, joints in TABLE1.items():
        row: dict = {"trajectory": name, "samples": None}
        for joint, printed in joints.items():
            row[f"d{joint}"] = dict(zip(STATISTICS, (float(v) for v in printed), strict=True))
        rows.append(row)
    return rows


def _joint_keys(row: dict) -> list[str]:
    return [k for k, v in row.items() if k.startswith("d") and isinstance(v, dict)]


def _time_weights(t: np.ndarray) -> np.ndarray:
    """Trapezoid weights of the time average over ``t`` (sum 1), as data_statistics uses."""
    if t.size < 2:
        return np.ones(1)
    dt = np.diff(t)
    w = np.zeros(t.size)
    w[:-1] += 0.5 * dt
    w[1:] += 0.5 * dt
    return w / (t[-1] - t[0])


@dataclass(frozen=True)
class _Blocks:
    """The regressors of each (run, joint): ``A[b]`` is ``(n_b, p)``, ``w[b]`` its weights."""

    labels: list  # (trajectory, joint key)
    A: list
    w: list

    def statistics(self, c: np.ndarray):
        """Statistics (3 per block, µm) and their Jacobian at ``c``, with the active set.

        The last point's answer is kept: a least-squares step asks for the residual and
        then the Jacobian at the same point, and both come from this one evaluation.
        """
        key = np.asarray(c, dtype=float).tobytes()
        memo = self.__dict__.get("_last")
        if memo is not None and memo[0] == key:
            return memo[1]
        out = self._statistics(c)
        object.__setattr__(self, "_last", (key, out))
        return out

    def _statistics(self, c: np.ndarray):
        values, jac, active = [], [], []
        for A, w in zip(self.A, self.w, strict=True):
            v = A @ c
            lo, hi = int(np.argmin(v)), int(np.argmax(v))
            s = np.sign(v)
            values += [v[lo], v[hi], float(w @ np.abs(v))]
            jac += [A[lo], A[hi], (w * s) @ A]
            active.append((lo, hi, s.tobytes()))
        return np.asarray(values), np.asarray(jac), tuple(active)


def statistics_blocks(targets: list[dict], motions: dict, terms) -> _Blocks:
    """The model's regressors along each (run, joint) of ``targets``, ready for their statistics.

    For constants ``c`` (Δρ in µm) the returned object's ``statistics(c)`` gives the min, max
    and time-average |Δρ| of ``Δρ_i(t) = Σ_j c_j f_j(ρ̇_i(t), ρ̈_i(t))`` per block (3 per
    block, µm), their Jacobian in ``c`` and the active set (the attaining samples and the
    signs); the last point's answer is kept, so a residual and its Jacobian at one point share
    one evaluation.  :func:`fit_statistics` and :func:`model_statistics` run on it.

    Parameters
    ----------
    targets : list of dict
        Per-run statistics as :func:`table1_statistics` gives them: ``trajectory`` and
        ``d<joint>`` entries (only their keys are read here).
    motions : dict
        Run label → :class:`~orthoglide_cas.path.trajectory.JointMotion`.
    terms : tuple of str
        The model's terms, a value of :data:`~orthoglide_cas.errors.fitting.MODELS`.

    Returns
    -------
    object
        With ``labels`` (``(trajectory, joint key)`` per block), ``A`` (each block's
        regressors, ``(samples, len(terms))``), ``w`` (trapezoid weights of the time average)
        and ``statistics(c) -> (values, jacobian, active)``.

    Raises
    ------
    InputError
        A run without a motion, or a joint count that differs from the motion's.

    Examples
    --------
    >>> from orthoglide_cas.errors.fitting import MODELS
    >>> from orthoglide_cas.path.trajectory import joint_motion, paper_trajectory
    >>> motions = {"T3": joint_motion(paper_trajectory("T3"), samples=201)}
    >>> blocks = statistics_blocks(table1_statistics()[2:3], motions, MODELS["paper"])
    >>> blocks.labels[2], blocks.statistics([40.0, 0.0, 0.0])[0][6:].round(9).tolist()
    (('T3', 'drho3'), [40.0, 40.0, 40.0])
    """
    labels, As, ws = [], [], []
    for row in targets:
        name = row.get("trajectory")
        if name not in motions:
            raise InputError(f"no joint motion for run {name!r}; give motions={{{name!r}: ...}}")
        motion = motions[name]
        keys = _joint_keys(row)
        rhod = np.asarray(motion.rhod, float)
        rhodd = np.asarray(motion.rhodd, float)
        if len(keys) != rhod.shape[0]:
            raise InputError(f"run {name!r}: {len(keys)} joints in the statistics, "
                             f"{rhod.shape[0]} in the motion")
        w = _time_weights(np.asarray(motion.t, float))
        for i, key in enumerate(keys):
            A = np.stack([TERMS[t][1](rhod[i], rhodd[i]) for t in terms], axis=-1)
            labels.append((name, key))
            As.append(A)
            ws.append(w)
    return _Blocks(labels, As, ws)


def _paper_motions(names, samples: int) -> dict:
    from orthoglide_cas.path.trajectory import joint_motion, paper_trajectories

    paper = paper_trajectories()
    unknown = [n for n in names if n not in paper]
    if unknown:
        raise InputError(f"runs {unknown} are not the paper's trajectories; pass motions=")
    return {n: joint_motion(paper[n], samples=samples) for n in names}


def _constants_um(k, terms, k_unit: str) -> np.ndarray:
    if k_unit not in K_UNITS:
        raise InputError(f"unknown k unit {k_unit!r}; choose one of {', '.join(K_UNITS)}")
    k = np.asarray(k, dtype=float)
    if k.shape != (len(terms),) or not np.all(np.isfinite(k)):
        raise InputError(f"k must be {len(terms)} finite constants, got {k!r}")
    return k / K_UNITS[k_unit] * _UM_PER_MM


def model_statistics(k, motions: dict, model: str = "paper", k_unit: str = "m",
                     joints=("rho1", "rho2", "rho3")) -> list[dict]:
    """Min, max and mean |Δρ| (µm) of the model with constants ``k`` along each motion.

    The format of :func:`~orthoglide_cas.errors.fitting.data_statistics` (and of
    :func:`table1_statistics`), so model and measurement compare entry by entry.

    Parameters
    ----------
    k : sequence of float
        The model's constants in ``k_unit`` (default "m": Eq. 13's convention).
    motions : dict
        Run label → :class:`~orthoglide_cas.path.trajectory.JointMotion`.
    model : str
        A key of :data:`~orthoglide_cas.errors.fitting.MODELS`.
    joints : sequence of str
        The joints' names (``d<name>`` keys of the result).
    k_unit : {"m", "mm", "um"}
        Unit of the Δρ the constants produce (default "m", Eq. 13's convention).

    Returns
    -------
    list of dict
        One per motion, in order: ``trajectory``, ``samples`` and per joint ``d<joint>`` →
        ``{"min_um", "max_um", "mean_abs_um"}`` (floats, µm).

    Examples
    --------
    >>> from orthoglide_cas.path.trajectory import joint_motion, paper_trajectory
    >>> m = {"T3": joint_motion(paper_trajectory("T3"))}
    >>> s = model_statistics((4e-5, 5e-7, 2.4e-7), m)[0]
    >>> round(s["drho1"]["min_um"], 1), s["drho3"]["max_um"]  # joint 3 at rest: k1 = 40 µm
    (-1268.3, 40.0)
    """
    terms = _terms(model)
    c = _constants_um(k, terms, k_unit)
    rows = [{"trajectory": name, "samples": int(np.size(mo.t)),
             **{f"d{j}": {} for j in joints}} for name, mo in motions.items()]
    blocks = statistics_blocks(rows, motions, terms)
    values = blocks.statistics(c)[0].reshape(-1, 3)
    by_label = dict(zip(blocks.labels, values, strict=True))
    for row in rows:
        for key in _joint_keys(row):
            row[key] = dict(zip(STATISTICS, (float(v) for v in by_label[(row["trajectory"],
                                                                        key)]), strict=True))
    return rows


def _terms(model: str) -> tuple:
    if not isinstance(model, str) or model not in MODELS:
        raise InputError(f"unknown model {model!r}; choose one of {', '.join(MODELS)}")
    return MODELS[model]


@dataclass
class StatisticsFit:
    """Least squares of a model's summary statistics on published ones (µm).

    ``k`` and ``se`` are in ``k_unit``; ``labels`` name the statistics
    ``(trajectory, joint key, statistic)`` in the order of ``target_um``, ``fitted_um`` and
    ``residual_um`` (fitted − target).

    ``low`` and ``high`` bound each constant by its **profile**: the values of ``k_j`` at
    which the least RSS over the other constants has risen by ``s² = RSS/(m − p)``, about one
    standard deviation *if* the residuals were independent noise of equal variance.  A misfit
    of the model is not noise, so read them as how tightly the statistics pin each constant.
    (The usual ``(JᵀJ)⁻¹ s²`` is useless here: at ``k3 ≈ 0`` the extremes sit where ρ̈ = 0 and
    the statistics depend on k3 only to second order, so J's k3 column nearly vanishes.)
    ``stable`` says whether the active-set iteration converged: the solution is then the
    exact least squares of its own linear region; False means the minimum sits on a boundary
    between regions (a kink of the cost), which the least-squares solution still locates.
    """

    model: str
    terms: tuple
    k_unit: str
    k: np.ndarray
    low: np.ndarray
    high: np.ndarray
    labels: list
    target_um: np.ndarray
    fitted_um: np.ndarray
    residual_um: np.ndarray
    rss_um2: float
    rms_um: float
    dof: int
    stable: bool
    starts: int
    samples: int
    fitted_model: FittedModel = field(repr=False)

    def rows(self) -> list[dict]:
        """One entry per (trajectory, joint): the target, fitted and residual statistics.

        Examples
        --------
        >>> fit = fit_statistics(model_statistics((4e-5, 5e-7, 2.4e-7), _demo()), _demo())
        >>> r = fit.rows()[0]
        >>> r["trajectory"], r["joint"], abs(r["residual_um"]["max_um"]) < 1e-6
        ('T1', 'drho1', True)
        """
        out: dict = {}
        for (name, joint, stat), t, f, r in zip(self.labels, self.target_um, self.fitted_um,
                                                self.residual_um, strict=True):
            row = out.setdefault((name, joint), {"trajectory": name, "joint": joint,
                                                 "target_um": {}, "fitted_um": {},
                                                 "residual_um": {}})
            row["target_um"][stat] = float(t)
            row["fitted_um"][stat] = float(f)
            row["residual_um"][stat] = float(r)
        return list(out.values())

    def as_dict(self) -> dict:
        return {
            "model": self.model, "terms": list(self.terms),
            "term_descriptions": [TERMS[t][0] for t in self.terms],
            "k_unit": self.k_unit,
            "k_convention": ("k's give delta rho in " + self.k_unit
                             + " from rates in mm/s and mm/s^2"),
            "k": self.k.tolist(),
            "profile_interval": {"low": self.low.tolist(), "high": self.high.tolist(),
                                 "rule": "RSS rises by RSS/(m - p) with the others refitted"},
            "statistics": len(self.labels), "dof": self.dof,
            "rss_um2": self.rss_um2, "rms_um": self.rms_um,
            "max_abs_residual_um": float(np.abs(self.residual_um).max()),
            "stable": self.stable, "starts": self.starts, "samples": self.samples,
            "method": ("nonlinear least squares of min, max and mean |drho| (piecewise linear "
                       "in k): scipy least_squares from a grid of starts, then the exact "
                       "active-set iteration"),
            "rows": self.rows(),
            "model_for_maps": self.fitted_model.as_dict(),
        }


def _solve_active(jac: np.ndarray, target: np.ndarray) -> np.ndarray | None:
    sol, _, rank, _ = np.linalg.lstsq(jac, target, rcond=None)
    return sol if rank == jac.shape[1] else None


def _polish(blocks: _Blocks, target: np.ndarray, c: np.ndarray, iterations: int = 100):
    """The active-set iteration from ``c``: returns (c, cost, stable).

    Solve the linear least squares of the statistics as linear in ``c`` with the attaining
    samples and signs of the current point; ``stable`` when the statistics at the solution
    equal that linear model there (to rounding): the solution is then exact for its region
    (ties between samples, or a sign taken by rounding noise, do not matter).
    """
    values, jac, _ = blocks.statistics(c)
    cost = float(((values - target) ** 2).sum())
    tol = 1e-9 * max(1.0, float(np.abs(target).max()))
    for _ in range(iterations):
        new = _solve_active(jac, target)
        if new is None:
            return c, cost, False
        v2, j2, _ = blocks.statistics(new)
        cost2 = float(((v2 - target) ** 2).sum())
        if float(np.abs(v2 - jac @ new).max()) <= tol:  # the region's linear model holds
            return new, cost2, True
        if cost2 >= cost:
            return c, cost, False
        c, values, jac, cost = new, v2, j2, cost2
    return c, cost, False


def _profile(blocks: _Blocks, target: np.ndarray, c: np.ndarray, col: np.ndarray,
             rss: float, level: float, steps: int = 24):
    """Per constant, where the least RSS over the others reaches ``level`` on each side."""
    from scipy.optimize import least_squares

    p = c.size
    low, high = np.full(p, -math.inf), np.full(p, math.inf)
    if rss <= 1e-24 * float(target @ target):  # an exact fit (to rounding): nothing to profile
        return c.copy(), c.copy()
    for j in range(p):
        others = [i for i in range(p) if i != j]

        def best_rss(value, start, j=j, others=others):
            if not others:
                cc = c.copy()
                cc[j] = value
                return float(((blocks.statistics(cc)[0] - target) ** 2).sum()), start

            def full(u):
                cc = np.empty(p)
                cc[j] = value
                cc[others] = u / col[others]
                return cc

            sol = least_squares(lambda u: blocks.statistics(full(u))[0] - target, start,
                                jac=lambda u: blocks.statistics(full(u))[1][:, others]
                                / col[others], method="trf", x_scale="jac")
            return 2.0 * float(sol.cost), sol.x

        for side, out in ((-1.0, low), (1.0, high)):
            start = c[others] * col[others]
            inner, step = c[j], max(abs(c[j]), float(np.sqrt(rss / target.size)) / col[j])
            outer = None
            for _ in range(60):  # expand until the RSS passes the level
                trial = c[j] + side * step
                value, start_t = best_rss(trial, start)
                if value >= level:
                    outer = trial
                    break
                inner, start, step = trial, start_t, 2.0 * step
            if outer is None:
                continue
            for _ in range(steps):  # bisect
                mid = 0.5 * (inner + outer)
                value, start_m = best_rss(mid, start)
                if value >= level:
                    outer = mid
                else:
                    inner, start = mid, start_m
            out[j] = 0.5 * (inner + outer)
    return low, high


def fit_statistics(targets: list[dict], motions: dict | None = None, model: str = "paper",
                   k_unit: str = "m", samples: int = 2001, grid: int = 3) -> StatisticsFit:
    """Fit a model's min, max and mean |Δρ| per run and joint to published ones (µm).

    Parameters
    ----------
    targets : list of dict
        In the format of :func:`~orthoglide_cas.errors.fitting.data_statistics` (``trajectory``, and
        per joint ``d<joint>`` with ``min_um``, ``max_um``, ``mean_abs_um``), e.g.
        :func:`table1_statistics`.
    motions : dict, optional
        Run label → :class:`~orthoglide_cas.path.trajectory.JointMotion`; by default the paper's
        trajectories of those labels, ``samples`` samples each.
    model : str
        A key of :data:`~orthoglide_cas.errors.fitting.MODELS` (default Eq. 12).
    k_unit : {"m", "mm", "um"}
        Unit of the Δρ the constants produce (default "m", Eq. 13's convention).
    grid : int
        Starting points per constant (``grid ** p`` starts, each constant at
        ``-1, ..., 1`` × the targets' RMS over its regressor's RMS).
    samples : int, optional
        Uniform samples per default motion (ignored when ``motions`` is given).

    Returns
    -------
    StatisticsFit
        The constants ``k`` (in ``k_unit``) with their profile intervals ``low``, ``high``,
        the statistics' targets, fitted values and residuals (µm) and ``rms_um``.

    Notes
    -----
    The cost ``Σ (statistic(k) − target)²`` is a piecewise quadratic with several local
    minima; the best of the starts is returned.  A 3-parameter model shared by all joints
    fits 45 statistics of Table 1 only as well as it can: read ``rms_um`` and the residuals.

    Examples
    --------
    >>> motions = _demo()
    >>> k = (1e-5, -1e-6, 5e-8)
    >>> fit = fit_statistics(model_statistics(k, motions), motions)
    >>> bool(np.allclose(fit.k, k, rtol=1e-9, atol=0)), fit.stable, fit.rms_um < 1e-6
    (True, True, True)
    """
    from scipy.optimize import least_squares

    terms = _terms(model)
    if k_unit not in K_UNITS:
        raise InputError(f"unknown k unit {k_unit!r}; choose one of {', '.join(K_UNITS)}")
    if not isinstance(targets, list) or not targets:
        raise InputError("targets must be a non-empty list of per-run statistics")
    if motions is None:
        motions = _paper_motions([r.get("trajectory") for r in targets], samples)
    blocks = statistics_blocks(targets, motions, terms)
    target = []
    for row in targets:
        for key in _joint_keys(row):
            try:
                target += [float(row[key][s]) for s in STATISTICS]
            except (KeyError, TypeError, ValueError):
                raise InputError(f"run {row.get('trajectory')!r}, {key}: needs "
                                 f"{', '.join(STATISTICS)}") from None
    target_arr = np.asarray(target)
    if not np.all(np.isfinite(target_arr)):
        raise InputError("the target statistics must be finite")
    m, p = target_arr.size, len(terms)
    if m <= p:
        raise InputError(f"{m} statistics; the fit needs more than {p}")
    # scale each constant by its regressor's RMS: u_j = c_j * rms_j is in µm
    col = np.sqrt(np.mean(np.concatenate(blocks.A) ** 2, axis=0))
    if np.any(col == 0):
        raise InputError("a regressor vanishes on every motion: its constant cannot be fitted")
    size = max(float(np.sqrt(np.mean(target_arr**2))), 1.0)

    def residual(u):
        return blocks.statistics(u / col)[0] - target_arr

    def jacobian(u):
        return blocks.statistics(u / col)[1] / col

    best = None
    levels = np.linspace(-1.0, 1.0, grid) if grid > 1 else np.zeros(1)
    starts = [np.asarray(u0) * size for u0 in itertools.product(levels, repeat=p)]
    starts = [u0 for u0 in starts if np.any(u0 != 0)] or [np.full(p, size)]
    for u0 in starts:
        sol = least_squares(residual, u0, jac=jacobian, method="trf", x_scale="jac",
                            ftol=1e-15, xtol=1e-15, gtol=1e-15)
        c, cost, stable = _polish(blocks, target_arr, sol.x / col)
        if best is None or cost < best[1] - 1e-9 * max(best[1], 1.0):
            best = (c, cost, stable)
    c, rss, stable = best
    values = blocks.statistics(c)[0]
    dof = m - p
    low, high = _profile(blocks, target_arr, c, col, rss, rss + rss / dof)
    labels = [(name, joint, s) for name, joint in blocks.labels for s in STATISTICS]
    factor = K_UNITS[k_unit] / _UM_PER_MM
    k_mm = tuple(float(v) / _UM_PER_MM for v in c)
    return StatisticsFit(
        model=model, terms=terms, k_unit=k_unit, k=c * factor, low=low * factor,
        high=high * factor, labels=labels,
        target_um=target_arr, fitted_um=values, residual_um=values - target_arr,
        rss_um2=rss, rms_um=math.sqrt(rss / m), dof=dof, stable=stable, starts=len(starts),
        samples=int(np.size(next(iter(motions.values())).t)),
        fitted_model=FittedModel(f"{model} (fitted to statistics)", terms,
                                 (k_mm,) * len(_joint_keys(targets[0]))),
    )


def _demo() -> dict:
    """Two of the paper's motions at 401 samples, for the examples."""
    return _paper_motions(["T1", "T3"], 401)
