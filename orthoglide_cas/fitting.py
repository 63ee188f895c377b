"""Error-model identification: fit ``Δρ_i = k1 + k2 ρ̇_i + k3 ρ̈_i`` (and richer models) to data.

The paper fits Eq. 12 to the joint errors recorded on the prototype (its Table 1, Fig. 8) and
prints the constants of Eq. 13 without saying how; this module does it by linear least
squares, with standard errors, confidence intervals, R², residual statistics and an
information criterion to compare models.

Data
----
A CSV file with a header: ``t``, then either the joints ``rho1, rho2, rho3`` or the tool
position ``x, y, z`` (converted by the IKP of the working mode), and the measured joint errors
``drho1, drho2, drho3``; optionally a ``trajectory`` column naming the run each row belongs to
(t must increase strictly within a run).  Units go in the header, ``drho1[um]``, ``t[s]``,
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

Examples
--------
>>> meas = simulate_measurements(["T3"], samples=401, noise_um=5.0, seed=1)
>>> fit = fit_error_model(meas)
>>> [round(float(v / k), 1) for v, k in zip(fit.k, (4e-5, 5e-7, 2.4e-7))]
[1.0, 1.0, 1.0]
"""

from __future__ import annotations

import csv
import io
import json
import math
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import kinematics as kin
from .errors import PAPER_MODEL
from .exceptions import InputError
from .limits import MAX_JSON_BYTES, MAX_MEASUREMENT_BYTES, MEMORY_BUDGET, check_input_file
from .model import ORTHOGLIDE
from .numbers import bounded_int, finite_float

__all__ = [
    "TERMS",
    "MODELS",
    "K_UNITS",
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
    "plot_fit",
    "load_fitted_model",
]

#: |ρ̇| (mm/s) at or below which sign(ρ̇) is taken as 0 (a joint at rest has no friction sign).
FRICTION_DEADBAND = 1e-3


def _sign(rhod):
    rhod = np.asarray(rhod, dtype=float)
    return np.where(np.abs(rhod) <= FRICTION_DEADBAND, 0.0, np.sign(rhod))


#: RMS of ρ̇ (mm/s) or ρ̈ (mm/s²) over the data at or below which a joint is taken as at rest:
#: the coefficient of that rate cannot be fitted from it.
AT_REST = 1e-9


#: Regressors: name → (description, function of (rhod, rhodd)).
TERMS = {
    "1": ("constant offset", lambda v, a: np.ones_like(v)),
    "rhod": ("joint velocity, mm/s", lambda v, a: v),
    "rhodd": ("joint acceleration, mm/s^2", lambda v, a: a),
    "sign": ("Coulomb friction sign(rhod)", lambda v, a: _sign(v)),
}

#: Models by name: their regressors, in order (k1, k2, ...).
MODELS: dict[str, tuple[str, ...]] = {
    "paper": ("1", "rhod", "rhodd"),
    "friction": ("1", "rhod", "rhodd", "sign"),
    "rate": ("1", "rhod"),
    "constant": ("1",),
}

#: Unit of the Δρ a set of k's produces → factor from mm.  "m" is the paper's convention.
K_UNITS = {"m": 1e-3, "mm": 1.0, "um": 1e3}

_TIME_UNITS = {"s": 1.0, "ms": 1e-3}
_LENGTH_UNITS = {"m": 1e3, "mm": 1.0, "um": 1e-3, "µm": 1e-3, "μm": 1e-3}
_HEADER = re.compile(r"^\s*([A-Za-z_][A-Za-z0-9_]*)\s*(?:\[\s*([^\]]*?)\s*\])?\s*$")


@dataclass
class Measurements:
    """Measured joint errors along one or more runs, in s, mm, mm (coordinate first).

    ``rho``, ``rhod``, ``rhodd``, ``drho`` are ``(3, n)``; ``run`` gives each sample's run
    index into ``runs`` (labels); ``source`` says how the rates were obtained.
    """

    t: np.ndarray
    rho: np.ndarray
    rhod: np.ndarray
    rhodd: np.ndarray
    drho: np.ndarray
    run: np.ndarray
    runs: list[str]
    source: dict = field(default_factory=dict)

    @property
    def n(self) -> int:
        return int(self.t.size)


def _parse_units(units) -> dict[str, str]:
    if units is None:
        return {}
    if isinstance(units, dict):
        return {str(k).lower(): str(v) for k, v in units.items()}
    out = {}
    for part in str(units).split(","):
        if not part.strip():
            continue
        key, sep, value = part.partition("=")
        if not sep:
            raise InputError(f"units must look like 't=s,rho=mm,drho=um', got {units!r}")
        out[key.strip().lower()] = value.strip()
    return out


def _factor(column: str, unit: str | None, where: str) -> float:
    table = _TIME_UNITS if column == "t" else _LENGTH_UNITS
    if unit is None or unit == "":
        return 1.0
    if unit not in table:
        raise InputError(f"{where}: unknown unit {unit!r} for column {column!r}; "
                         f"use one of {', '.join(table)}")
    return table[unit]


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


def read_measurements(path, units=None, window: int = 7, degree: int = 3,
                      mode=kin.DEFAULT_MODE) -> Measurements:
    """Read and validate a measurement CSV; compute ρ (IKP if needed), ρ̇ and ρ̈.

    Parameters
    ----------
    path : str or Path
    units : str or dict, optional
        Units of columns without one in the header: ``"t=s,rho=mm,drho=um"`` (``rho`` covers
        rho1..3, ``x``/``xyz`` covers x, y, z, ``drho`` covers drho1..3).
    window, degree : the local polynomial differentiation (see the module doc).
    mode : working mode of the IKP when the file gives x, y, z.

    Raises
    ------
    InputError
        One line naming the row and column of the first problem: a missing column, a cell
        that is not a finite number, an unsorted or duplicate t.  Also, up front: a path that
        is not a regular file (``/dev/zero``, a FIFO, a folder) or a file larger than
        :data:`~orthoglide_cas.limits.MAX_MEASUREMENT_BYTES` (32 MiB).

    Examples
    --------
    >>> import tempfile, os
    >>> d = tempfile.mkdtemp()
    >>> p = os.path.join(d, "bad.csv")
    >>> _ = open(p, "w").write("t,rho1,rho2,rho3,drho1,drho2,drho3\\n0,1,2,3,4,5,x\\n")
    >>> read_measurements(p)
    Traceback (most recent call last):
    ...
    orthoglide_cas.exceptions.InputError: bad.csv: row 1 (line 2), column 'drho3': not a number: 'x'
    """
    path = check_input_file(path, MAX_MEASUREMENT_BYTES, "measurement file")
    name = path.name
    user_units = _parse_units(units)
    window = bounded_int(window, "window", 1)
    degree = bounded_int(degree, "degree", 1)
    try:
        with open(path, newline="", encoding="utf-8-sig") as fh:
            text = fh.read(MAX_MEASUREMENT_BYTES + 1)  # at most the limit, even if it grows
        if len(text) > MAX_MEASUREMENT_BYTES:
            raise InputError(f"{name}: measurement file larger than the limit of "
                             f"{MAX_MEASUREMENT_BYTES} bytes")
        rows = list(csv.reader(io.StringIO(text, newline="")))
    except csv.Error as exc:
        raise InputError(f"{name}: not a readable CSV file: {exc}") from None
    except OSError as exc:
        raise InputError(f"cannot read {path}: {exc.strerror or exc}") from None
    except UnicodeDecodeError:
        raise InputError(f"{name}: not a text CSV file") from None
    while rows and not any(c.strip() for c in rows[-1]):
        rows.pop()
    if not rows:
        raise InputError(f"{name}: empty file")
    columns, header_units = [], {}
    for j, cell in enumerate(rows[0]):
        m = _HEADER.match(cell)
        if not m:
            raise InputError(f"{name}: header (line 1), column {j + 1}: cannot read {cell!r} "
                             "(expected a name such as drho1[um])")
        col = m.group(1).lower()
        if col in columns:
            raise InputError(f"{name}: header (line 1): duplicate column {col!r}")
        columns.append(col)
        header_units[col] = m.group(2)
    has_rho = all(c in columns for c in ("rho1", "rho2", "rho3"))
    has_xyz = all(c in columns for c in ("x", "y", "z"))
    need = ["t"] + (["rho1", "rho2", "rho3"] if has_rho or not has_xyz else ["x", "y", "z"])
    need += ["drho1", "drho2", "drho3"]
    for col in need:
        if col not in columns:
            raise InputError(f"{name}: header (line 1): missing column {col!r} "
                             "(need t, rho1..3 or x,y,z, and drho1..3)")
    group_col = "trajectory" if "trajectory" in columns else None
    data = {c: np.empty(len(rows) - 1) for c in need}
    labels: list[str] = []
    for r, row in enumerate(rows[1:], start=1):
        if not any(c.strip() for c in row):
            raise InputError(f"{name}: row {r} (line {r + 1}): empty row")
        if len(row) != len(columns):
            raise InputError(f"{name}: row {r} (line {r + 1}): {len(row)} cells, "
                             f"header has {len(columns)}")
        for col in need:
            text = row[columns.index(col)].strip()
            try:
                value = float(text)
            except ValueError:
                raise InputError(f"{name}: row {r} (line {r + 1}), column {col!r}: "
                                 f"not a number: {text!r}") from None
            if not math.isfinite(value):
                raise InputError(f"{name}: row {r} (line {r + 1}), column {col!r}: "
                                 f"not a finite number: {text!r}")
            data[col][r - 1] = value
        labels.append(row[columns.index(group_col)].strip() if group_col else "")
    if len(rows) < 2:
        raise InputError(f"{name}: no data rows")
    for col in need:
        family = "t" if col == "t" else ("drho" if col.startswith("drho") else
                                         ("rho" if col.startswith("rho") else "x"))
        unit = header_units.get(col) or user_units.get(col) or user_units.get(family)
        if family == "x" and not unit:
            unit = user_units.get("xyz")
        data[col] = data[col] * _factor(col, unit, name)
    runs: list[str] = []
    run = np.empty(len(labels), dtype=int)
    for i, lab in enumerate(labels):
        if lab not in runs:
            runs.append(lab)
        run[i] = runs.index(lab)
    t = data["t"]
    for k in range(len(runs)):
        rows_k = np.flatnonzero(run == k)
        dt = np.diff(t[rows_k])
        bad = np.flatnonzero(dt <= 0)
        if bad.size:
            i = int(rows_k[bad[0] + 1])
            what = "duplicate" if dt[bad[0]] == 0 else "unsorted"
            raise InputError(f"{name}: row {i + 1} (line {i + 2}), column 't': {what} time "
                             f"{t[i]:g} s after {t[rows_k[bad[0]]]:g} s"
                             + (f" in trajectory {runs[k]!r}" if runs[k] else ""))
    if has_rho or not has_xyz:
        rho = np.stack([data["rho1"], data["rho2"], data["rho3"]])
        origin = "rho1..3 columns"
    else:
        X = np.stack([data["x"], data["y"], data["z"]])
        rad = kin.radicands(X, ORTHOGLIDE.l_float)
        bad = np.flatnonzero((rad < 0).any(axis=0))
        if bad.size:
            i = int(bad[0])
            pair = ["y^2 + z^2", "x^2 + z^2", "x^2 + y^2"][int(np.flatnonzero(rad[:, i] < 0)[0])]
            raise InputError(f"{name}: row {i + 1} (line {i + 2}), columns 'x', 'y', 'z': "
                             f"no real inverse kinematics ({pair} > l^2)")
        rho = kin.ikp(X, mode)
        origin = f"IKP (mode {kin.mode_string(kin.parse_mode(mode))}) of x, y, z columns"
    rhod = np.empty_like(rho)
    rhodd = np.empty_like(rho)
    for k in range(len(runs)):
        sel = run == k
        try:
            rhod[:, sel], rhodd[:, sel] = local_polynomial_derivatives(t[sel], rho[:, sel],
                                                                       window, degree)
        except InputError as exc:
            label = f"trajectory {runs[k]!r}" if runs[k] else "the data"
            raise InputError(f"{name}: {label}: {exc}") from None
    drho = np.stack([data["drho1"], data["drho2"], data["drho3"]])
    source = {"file": str(path), "rho": origin,
              "rates": f"local polynomial fit, degree {degree}, window {window} samples",
              "units_in": "t s, lengths mm (converted)"}
    return Measurements(t, rho, rhod, rhodd, drho, run, runs, source)


def write_measurements(meas: Measurements, path, columns: str = "rho",
                       drho_unit: str = "um", mode=kin.DEFAULT_MODE) -> Path:
    """Write measurements as a CSV :func:`read_measurements` reads (units in the header).

    ``columns="rho"`` writes rho1..3; ``"xyz"`` writes the tool position (by the DKP,
    default assembly).

    Examples
    --------
    >>> import tempfile, os
    >>> m = simulate_measurements(["T3"], samples=21, noise_um=0, seed=0)
    >>> p = write_measurements(m, os.path.join(tempfile.mkdtemp(), "m.csv"))
    >>> open(p).readline().strip()
    'trajectory,t[s],rho1[mm],rho2[mm],rho3[mm],drho1[um],drho2[um],drho3[um]'
    """
    path = Path(path)
    f = 1.0 / _LENGTH_UNITS[drho_unit]
    if columns == "rho":
        pos, names = meas.rho, ["rho1[mm]", "rho2[mm]", "rho3[mm]"]
    elif columns == "xyz":
        pos, names = kin.dkp(meas.rho), ["x[mm]", "y[mm]", "z[mm]"]
    else:
        raise InputError(f"columns must be 'rho' or 'xyz', got {columns!r}")
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["trajectory", "t[s]", *names,
                    *(f"drho{i}[{drho_unit}]" for i in (1, 2, 3))])
        for i in range(meas.n):
            w.writerow([meas.runs[meas.run[i]], repr(float(meas.t[i])),
                        *(repr(float(v)) for v in pos[:, i]),
                        *(repr(float(v * f)) for v in meas.drho[:, i])])
    return path


def simulate_measurements(trajectories=("T1", "T2", "T3", "T4", "T5"), model=PAPER_MODEL,
                          friction_mm: float = 0.0, noise_um: float = 20.0,
                          samples: int = 2001, seed: int = 0, k_unit: str = "m"
                          ) -> Measurements:
    """Synthetic measurements: a known model plus Gaussian noise along the paper's circles.

    ``Δρ_i = model(ρ̇_i, ρ̈_i) / K_UNITS[k_unit] + friction_mm · sign(ρ̇_i) + N(0, noise)``
    (in mm), with exact rates from :func:`~orthoglide_cas.trajectory.joint_motion`.

    Examples
    --------
    >>> m = simulate_measurements(["T1"], samples=11, noise_um=0.0)
    >>> m.drho.shape, m.runs
    ((3, 11), ['T1'])
    >>> round(float(m.drho[0, 0]), 6)    # k1 = 4e-5 m at rest
    0.04
    """
    from .trajectory import joint_motion, paper_trajectory

    rng = np.random.default_rng(seed)
    parts = []
    for name in trajectories:
        traj = name if hasattr(name, "position") else paper_trajectory(name)
        parts.append(joint_motion(traj, samples=samples))
    t = np.concatenate([p.t for p in parts])
    rho = np.concatenate([p.rho for p in parts], axis=1)
    rhod = np.concatenate([p.rhod for p in parts], axis=1)
    rhodd = np.concatenate([p.rhodd for p in parts], axis=1)
    run = np.concatenate([np.full(p.t.size, i) for i, p in enumerate(parts)])
    drho = np.asarray(model(rhod, rhodd), dtype=float) / K_UNITS[k_unit]
    drho = drho + friction_mm * _sign(rhod) + rng.normal(0.0, noise_um * 1e-3, rhod.shape)
    runs = [getattr(n, "label", n) if not isinstance(n, str) else n for n in trajectories]
    return Measurements(t, rho, rhod, rhodd, drho, run, list(runs),
                        {"rates": "exact (simulated)", "noise_um": noise_um,
                         "friction_mm": friction_mm, "seed": seed})


def _time_average(t: np.ndarray, v: np.ndarray) -> np.ndarray:
    if t.size < 2:
        return v[..., 0]
    dt = np.diff(t)
    return (0.5 * (v[..., 1:] + v[..., :-1]) * dt).sum(axis=-1) / (t[-1] - t[0])


def data_statistics(meas: Measurements) -> list[dict]:
    """Table 1 of the data: min, max and mean |Δρ_i| (time average) per run, in µm.

    Examples
    --------
    >>> m = simulate_measurements(["T3"], samples=101, noise_um=0.0)
    >>> s = data_statistics(m)[0]
    >>> s["trajectory"], round(s["drho3"]["max_um"], 1)
    ('T3', 40.0)
    """
    out = []
    for k, label in enumerate(meas.runs):
        sel = meas.run == k
        t, d = meas.t[sel], meas.drho[:, sel] * 1e3
        avg = _time_average(t, np.abs(d))
        row = {"trajectory": label, "samples": int(sel.sum())}
        for i in range(3):
            row[f"drho{i + 1}"] = {"min_um": float(d[i].min()), "max_um": float(d[i].max()),
                                   "mean_abs_um": float(avg[i])}
        out.append(row)
    return out


# --------------------------------------------------------------------------- Student t

def student_t_cdf(x: float, df: float) -> float:
    """CDF of Student's t distribution with ``df`` degrees of freedom.

    Examples
    --------
    >>> round(student_t_cdf(1.0, 1), 12) == round(0.5 + math.atan(1.0) / math.pi, 12)
    True
    """
    import mpmath

    if df <= 0:
        raise InputError(f"degrees of freedom must be positive, got {df}")
    # the regularised incomplete beta function of mpmath (installed with sympy)
    tail = 0.5 * float(mpmath.betainc(df / 2.0, 0.5, 0, df / (df + x * x), regularized=True))
    return 1.0 - tail if x >= 0 else tail


def student_t_ppf(p: float, df: float) -> float:
    """Quantile of Student's t (bisection on :func:`student_t_cdf`, ~1e-12 absolute).

    Examples
    --------
    >>> round(student_t_ppf(0.975, 10), 6)
    2.228139
    """
    if not 0.0 < p < 1.0:
        raise InputError(f"probability must be in (0, 1), got {p}")
    if p < 0.5:
        return -student_t_ppf(1.0 - p, df)
    lo, hi = 0.0, 1.0
    while student_t_cdf(hi, df) < p:
        lo, hi = hi, hi * 2.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if student_t_cdf(mid, df) < p:
            lo = mid
        else:
            hi = mid
        if hi - lo < 1e-13 * max(1.0, hi):
            break
    return 0.5 * (lo + hi)


# --------------------------------------------------------------------------- the fit

@dataclass(frozen=True)
class FittedModel:
    """A fitted error model usable wherever an :class:`~orthoglide_cas.errors.ErrorModel` is.

    Called on ``(rhod, rhodd)`` (joint axis first, mm/s and mm/s²) it returns Δρ in the
    paper's convention (metres, so that ``PAPER_SCALE`` × Eq. 15 is in mm), whatever
    ``k_unit`` the fit was reported in.  ``k_mm`` is ``(3, p)``: one row per joint (equal
    rows for a shared fit).

    Examples
    --------
    >>> fm = FittedModel("paper", (("1", "rhod", "rhodd")), ((0.04, 5e-4, 2.4e-4),) * 3)
    >>> bool(np.allclose(fm(np.zeros((3, 2)), np.ones((3, 2))), PAPER_MODEL(0.0, 1.0)))
    True
    """

    name: str
    terms: tuple
    k_mm: tuple

    def __call__(self, rhod, rhodd):
        rhod, rhodd = np.asarray(rhod, float), np.asarray(rhodd, float)
        k = np.asarray(self.k_mm, float)
        shape = (3,) + (1,) * (rhod.ndim - 1)
        out = np.zeros(np.broadcast_shapes(rhod.shape, rhodd.shape))
        for j, term in enumerate(self.terms):
            out = out + k[:, j].reshape(shape) * TERMS[term][1](rhod, rhodd)
        return out * K_UNITS["m"]

    def as_dict(self) -> dict:
        return {"name": self.name, "terms": list(self.terms),
                "k_mm_per_joint": [list(r) for r in self.k_mm],
                "output": "delta rho in m (paper convention); x1e3 = mm"}

    @classmethod
    def from_dict(cls, data: dict) -> FittedModel:
        """Rebuild from :meth:`as_dict` (or a ``fit --json`` output's ``"model"`` entry).

        Examples
        --------
        >>> fm = FittedModel("rate", ("1", "rhod"), ((1.0, 0.0),) * 3)
        >>> FittedModel.from_dict(fm.as_dict()) == fm
        True
        """
        try:
            terms = tuple(str(t) for t in data["terms"])
            k = tuple(tuple(float(v) for v in row) for row in data["k_mm_per_joint"])
        except (KeyError, TypeError, ValueError) as exc:
            raise InputError(f"not a fitted model: {exc}") from None
        if any(t not in TERMS for t in terms) or len(k) != 3 or any(len(r) != len(terms)
                                                                    for r in k):
            raise InputError("not a fitted model: unknown terms or wrong number of constants")
        if not all(math.isfinite(v) for r in k for v in r):
            raise InputError("not a fitted model: non-finite constant")
        return cls(str(data.get("name", "fitted")), terms, k)


@dataclass
class FitResult:
    """Least-squares fit of one model; every array in ``k_unit`` unless named ``*_mm``.

    ``k``, ``se``, ``ci_low``, ``ci_high`` are ``(p,)`` for a shared fit and ``(3, p)`` per
    joint.  ``r2`` is over all joints; ``joints`` holds per-joint R² and residual statistics.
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
    rms = np.sqrt(np.mean(A**2, axis=1))  # (3, p)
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
        for i in range(3):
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
        raise InputError(f"meas must be Measurements (from read_measurements), got {meas!r:.60}")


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
        One set of constants per joint instead of one shared by the three (the paper's).
    k_unit : {"m", "mm", "um"}
        Unit of the Δρ the constants produce (default "m", the paper's convention).
    level : float
        Confidence level of the intervals (Student t with ``n - p`` degrees of freedom).

    Notes
    -----
    The standard errors assume independent residuals of equal variance (per joint for a
    per-joint fit).  Residuals of a time series are usually correlated — see the
    Durbin–Watson statistic and the lag-1 autocorrelation reported per joint; values far from
    2 and 0 mean the intervals are too narrow.  ``aic``/``bic`` are ``2k - 2 ln L`` and
    ``k ln n - 2 ln L`` of the Gaussian likelihood, the variance(s) counted in ``k``.

    Examples
    --------
    >>> m = simulate_measurements(["T3", "T5"], samples=401, noise_um=10.0, seed=3)
    >>> f = fit_error_model(m, per_joint=True)
    >>> f.k.shape, bool(f.r2 > 0.9)
    ((3, 3), True)
    """
    _check_measurements(meas)
    if not isinstance(model, str) or model not in MODELS:
        raise InputError(f"unknown model {model!r}; choose one of {', '.join(MODELS)}")
    if not isinstance(k_unit, str) or k_unit not in K_UNITS:
        raise InputError(f"unknown k unit {k_unit!r}; choose one of {', '.join(K_UNITS)}")
    level = finite_float(level, "confidence level")
    if not 0.0 < level < 1.0:
        raise InputError(f"confidence level must be in (0, 1), got {level}")
    terms = MODELS[model]
    p = len(terms)
    A = _design(meas.rhod, meas.rhodd, terms)  # (3, n, p)
    y = meas.drho  # (3, n), mm
    n = meas.n
    _check_excitation(A, terms, per_joint)
    fitted = np.empty_like(y)
    joints = []
    if per_joint:
        if n <= p:
            raise InputError(f"{n} samples per joint; the fit needs more than {p}")
        dof = n - p
        tq = student_t_ppf(0.5 + level / 2, dof)
        k = np.empty((3, p))
        se = np.empty((3, p))
        rss = []
        for i in range(3):
            coef, cov = _lstsq(A[i], y[i])
            fitted[i] = A[i] @ coef
            r = y[i] - fitted[i]
            rss.append(float(r @ r))
            s2 = rss[-1] / dof
            k[i], se[i] = coef, np.sqrt(np.diag(cov) * s2)
            joints.append({"joint": i + 1, **_residual_stats(r, y[i])})
        n_obs, n_params, sigma = 3 * n, 3 * p, math.sqrt(sum(rss) / (3 * dof))
        ll, n_ic_params = _loglik(rss, [n] * 3, y), 3 * p + 3
        k_rows = k
    else:
        if 3 * n <= p:
            raise InputError(f"{3 * n} observations; the fit needs more than {p}")
        dof = 3 * n - p
        tq = student_t_ppf(0.5 + level / 2, dof)
        coef, cov = _lstsq(A.reshape(-1, p), y.reshape(-1))
        fitted = A @ coef
        r_all = y - fitted
        rss_total = float((r_all**2).sum())
        s2 = rss_total / dof
        k, se = coef, np.sqrt(np.diag(cov) * s2)
        for i in range(3):
            joints.append({"joint": i + 1, **_residual_stats(r_all[i], y[i])})
        n_obs, n_params, sigma = 3 * n, p, math.sqrt(s2)
        ll, n_ic_params = _loglik([rss_total], [3 * n], y), p + 1
        k_rows = np.tile(k, (3, 1))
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

    Examples
    --------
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


def plot_fit(meas: Measurements, fit: FitResult, path) -> Path:
    """The paper's Fig. 8: measured (black dots) and modeled (red) Δρ_i per joint and run.

    Examples
    --------
    >>> import tempfile, os
    >>> m = simulate_measurements(["T3"], samples=51, noise_um=5)
    >>> p = plot_fit(m, fit_error_model(m), os.path.join(tempfile.mkdtemp(), "f.png"))
    >>> p.stat().st_size > 1000
    True
    """
    from ._design_plot import plot_fit as _plot

    return _plot(meas, fit, Path(path))


def load_fitted_model(path) -> FittedModel:
    """A :class:`FittedModel` from a ``fit --json`` output file.

    Examples
    --------
    >>> import tempfile, os
    >>> p = os.path.join(tempfile.mkdtemp(), "fit.json")
    >>> m = simulate_measurements(["T3"], samples=51, noise_um=5)
    >>> _ = open(p, "w").write(json.dumps({"fit": fit_error_model(m).as_dict()}))
    >>> load_fitted_model(p).terms
    ('1', 'rhod', 'rhodd')
    """
    path = check_input_file(path, MAX_JSON_BYTES, "fitted-model file")
    try:
        data = json.loads(Path(path).read_text())
    except (OSError, ValueError, RecursionError) as exc:
        raise InputError(f"cannot read fitted model {path}: {exc}") from None
    if isinstance(data, dict) and "fit" in data:
        data = data["fit"]
    if isinstance(data, dict) and "model_for_maps" in data:
        data = data["model_for_maps"]
    if not isinstance(data, dict):
        raise InputError(f"{path}: not a fitted model")
    return FittedModel.from_dict(data)
