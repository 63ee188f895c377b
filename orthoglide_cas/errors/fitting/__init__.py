"""Error-model identification: fit ``Δρ_i = k1 + k2 ρ̇_i + k3 ρ̈_i`` (and richer models) to data.

The paper fits Eq. 12 to the joint errors recorded on the prototype (its Table 1, Fig. 8) and
prints the constants of Eq. 13 without saying how; this module does it by linear least
squares, with standard errors, confidence intervals, R², residual statistics and an
information criterion to compare models.  Without the samples, :func:`fit_statistics` fits
the model's min, max and mean |Δρ| along the joint motions to published ones (Table 1:
:func:`table1_statistics`), a nonlinear least squares.

Data
----
A CSV file with a header: ``t``, then either the joints ``rho1, rho2, rho3`` or the tool
position ``x, y, z`` (converted by the IKP of the working mode), and the measured joint errors
``drho1, drho2, drho3``; optionally a ``trajectory`` column naming the run each row belongs to
(t must increase strictly within a run).  The robot is an argument (the paper's Orthoglide by
default): for any other mechanism the columns are named after its variables, one per joint or
one per pose variable, and ``d<joint>`` per joint; pose data go through its IKP branch by
Newton continuation along each run.  Units go in the header, ``drho1[um]``, ``t[s]``,
``rho1[mm]``, or are given by option; without either, t is in s and lengths in mm.

Rates
-----
The data are sampled, so ρ̇ and ρ̈ are obtained by numerical differentiation of ρ(t):
a **local polynomial fit** (Savitzky–Golay generalised to non-uniform t): at each sample a
polynomial of ``degree`` (default 3) is fitted by least squares to the ``window`` (default 7)
nearest samples of its run, and its first and second derivatives at the sample are taken.
The window is shifted inwards at the ends of a run.  For a noise-free smooth ρ the error is
``O(h^(degree))`` in ρ̇ and ``O(h^(degree-1))`` in ρ̈; a wider window averages encoder noise.

Units of the constants
----------------------
Rates are always in mm/s and mm/s².  The paper's constants (Eq. 13) give Δρ in **metres**
(Table 2 = 10³ × Eq. 15's output, labelled mm), so by default (``k_unit="m"``) the fitted k's
are in that convention and can be passed to ``orthoglide-cas map --k`` or
:class:`~orthoglide_cas.errors.ErrorModel` as they are; ``k_unit="mm"`` or ``"um"`` gives
constants producing Δρ in mm or µm.

Layout
------
The concepts live in private modules, the API is this package's: ``_measurements`` (the
CSV reader and writer, units, synthetic data), ``_derivatives`` (the rates), ``_models``
(regressors, named models, the fitted model), ``_statistics`` (Table 1 of the data,
Student's t), ``_fit`` (the least squares and its statistics) and ``_summary`` (the fit to
published summary statistics: min, max and mean |Δρ| per run and joint, such as the paper's
Table 1, when the samples are not available).

Examples
--------
>>> meas = simulate_measurements(["T3"], samples=401, noise_um=5.0, seed=1)
>>> fit = fit_error_model(meas)
>>> [round(float(v / k), 1) for v, k in zip(fit.k, (4e-5, 5e-7, 2.4e-7))]
[1.0, 1.0, 1.0]
"""

from __future__ import annotations

from orthoglide_cas.errors.fitting._derivatives import local_polynomial_derivatives
from orthoglide_cas.errors.fitting._fit import (
    AT_REST,
    FitResult,
    compare_models,
    fit_error_model,
)
from orthoglide_cas.errors.fitting._measurements import (
    Measurements,
    read_measurements,
    simulate_measurements,
    write_measurements,
)
from orthoglide_cas.errors.fitting._models import (
    FRICTION_DEADBAND,
    K_UNITS,
    MODELS,
    TERMS,
    FittedModel,
    load_fitted_model,
)
from orthoglide_cas.errors.fitting._statistics import data_statistics, student_t_cdf, student_t_ppf
from orthoglide_cas.errors.fitting._summary import (
    STATISTICS,
    StatisticsFit,
    fit_statistics,
    model_statistics,
    statistics_blocks,
    table1_statistics,
)

__all__ = [
    "TERMS",
    "MODELS",
    "K_UNITS",
    "FRICTION_DEADBAND",
    "AT_REST",
    "Measurements",
    "read_measurements",
    "write_measurements",
    "simulate_measurements",
    "local_polynomial_derivatives",
    "data_statistics",
    "FitResult",
    "FittedModel",
    "fit_error_model",
    "compare_models",
    "student_t_cdf",
    "student_t_ppf",
    "load_fitted_model",
    "STATISTICS",
    "StatisticsFit",
    "table1_statistics",
    "model_statistics",
    "fit_statistics",
    "statistics_blocks",
]
