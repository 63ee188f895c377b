"""The error models (private): regressors, named models, units of the constants, the fitted model.

:data:`TERMS` are the functions of ``(ρ̇, ρ̈)`` a model is a linear combination of,
:data:`MODELS` names the combinations, :data:`K_UNITS` the units of the Δρ the constants
produce; a :class:`FittedModel` is a fit's model as a callable, usable wherever an
:class:`~orthoglide_cas.errors.ErrorModel` is, and saved to and read from JSON.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from orthoglide_cas.base.checks import check_path
from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.base.limits import MAX_JSON_BYTES, check_input_file

#: |ρ̇| (mm/s) at or below which sign(ρ̇) is taken as 0 (a joint at rest has no friction sign).
FRICTION_DEADBAND = 1e-3


def _sign(rhod):
    rhod = np.asarray(rhod, dtype=float)
    return np.where(np.abs(rhod) <= FRICTION_DEADBAND, 0.0, np.sign(rhod))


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


@dataclass(frozen=True)
class FittedModel:
    """A fitted error model usable wherever an :class:`~orthoglide_cas.errors.ErrorModel` is.

    Called on ``(rhod, rhodd)`` (joint axis first, mm/s and mm/s²) it returns Δρ in the
    paper's convention (metres, so that ``PAPER_SCALE`` × Eq. 15 is in mm), whatever
    ``k_unit`` the fit was reported in.  ``k_mm`` is ``(joints, p)``: one row per joint
    (equal rows for a shared fit; 3 for the Orthoglide).

    Examples
    --------
    >>> from orthoglide_cas.errors import PAPER_MODEL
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
        if rhod.ndim and rhod.shape[0] != k.shape[0]:
            raise InputError(f"the fitted model has constants for {k.shape[0]} joints, but the "
                             f"rates have shape {rhod.shape} (joints first)")
        shape = (k.shape[0],) + (1,) * max(rhod.ndim - 1, 0)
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
        if any(t not in TERMS for t in terms) or not 1 <= len(k) <= 12 or any(
                len(r) != len(terms) for r in k):
            raise InputError("not a fitted model: unknown terms or wrong number of constants")
        if not all(math.isfinite(v) for r in k for v in r):
            raise InputError("not a fitted model: non-finite constant")
        return cls(str(data.get("name", "fitted")), terms, k)


def load_fitted_model(path) -> FittedModel:
    """A :class:`FittedModel` from a ``fit --json`` output file.

    Parameters
    ----------
    path : str or Path
        A JSON file: ``fit --json``'s output (its ``fit`` or ``model_for_maps`` entry) or a
        bare :meth:`FittedModel.as_dict`.

    Returns
    -------
    FittedModel
        The model, callable on ``(rhod, rhodd)`` like :data:`~orthoglide_cas.errors.PAPER_MODEL`.

    Examples
    --------
    >>> import tempfile, os
    >>> from orthoglide_cas.errors.fitting import fit_error_model, simulate_measurements
    >>> p = os.path.join(tempfile.mkdtemp(), "fit.json")
    >>> m = simulate_measurements(["T3"], samples=51, noise_um=5)
    >>> _ = open(p, "w").write(json.dumps({"fit": fit_error_model(m).as_dict()}))
    >>> load_fitted_model(p).terms
    ('1', 'rhod', 'rhodd')
    """
    path = check_input_file(check_path(path), MAX_JSON_BYTES, "fitted-model file")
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
