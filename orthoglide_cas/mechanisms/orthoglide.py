"""The Orthoglide 3-axis as a :class:`~orthoglide_cas.mechanism.Mechanism`, with its closed forms.

Joints ``rho1..rho3``, pose ``x, y, z``, parameter ``l = 310`` (mm) and the constraints of
:func:`orthoglide_cas.mechanisms._orthoglide_model.constraints` (the same symbols), ``F_i = |X − ρ_i
e_i|² − l²``; home
``X = 0``, ``ρ = (l, l, l)``.  It carries the closed forms of
:mod:`orthoglide_cas.mechanisms._orthoglide_closed` (:class:`~orthoglide_cas.mechanism.ClosedForms`)
as the fast route of :mod:`orthoglide_cas.kinematics.solvers`, its rate maps in closed form
(:mod:`orthoglide_cas.mechanisms._orthoglide_rates`, chosen by
:func:`orthoglide_cas.kinematics.rates.rate_maps`), and
:func:`orthoglide_cas.mechanisms.closed_forms` gives them to every mechanism with these
equations (at any ``l``).

Examples
--------
>>> ORTHOGLIDE.F == tuple(sp.expand(f) for f in model.constraints(310))
True
"""

from __future__ import annotations

import numpy as np
import sympy as sp  # noqa: F401 - used by the module's doctest

from orthoglide_cas.base.exceptions import WorkspaceError
from orthoglide_cas.mechanism import ClosedForms, Mechanism
from orthoglide_cas.mechanisms import _orthoglide_closed as kin
from orthoglide_cas.mechanisms import _orthoglide_model as model
from orthoglide_cas.mechanisms import _orthoglide_rates as rates

__all__ = ["ORTHOGLIDE", "CLOSED_FORMS", "make_orthoglide"]


def make_orthoglide(l=310) -> Mechanism:
    """The Orthoglide with leg length ``l`` (mm, exact) as a Mechanism.

    Parameters
    ----------
    l : int, Fraction or str, optional
        The leg length, mm, read exactly (default the prototype's 310).

    Returns
    -------
    Mechanism
        Joints ``rho1..3``, pose ``x, y, z``, parameter ``l``, home pose ``(0, 0, 0)`` with
        the joints at ``l``.

    Examples
    --------
    >>> make_orthoglide("621/2").home_joints
    (621/2, 621/2, 621/2)
    """
    home = {s.name: 0 for s in model.X_SYMBOLS}
    home.update({s.name: model.L for s in model.RHO_SYMBOLS})
    return Mechanism(name="orthoglide", joints=model.RHO_SYMBOLS, pose=model.X_SYMBOLS,
                     constraints=model.constraints(), params={"l": l}, home=home,
                     closed_forms=CLOSED_FORMS)


def _robot(mech: Mechanism) -> model.Orthoglide:
    return model.Orthoglide(l=mech.params["l"])


def _per_sample(fn, values: np.ndarray, rows: int) -> dict:
    """``fn`` (a dict-valued closed form) sample by sample, NaN where it has no solution."""
    if values.ndim == 1:
        try:
            return fn(values)
        except WorkspaceError:
            return {}
    out: dict = {}
    n = values.shape[1]
    for k in range(n):
        try:
            sols = fn(values[:, k])
        except WorkspaceError:
            continue
        for label, v in sols.items():
            out.setdefault(label, np.full((rows, n), np.nan))[:, k] = v
    return out


def _closed_ikp(mech: Mechanism, X: np.ndarray) -> dict[str, np.ndarray]:
    robot = _robot(mech)
    try:
        return kin.ikp_all(X, robot)
    except WorkspaceError:
        return _per_sample(lambda v: kin.ikp_all(v, robot), X, 3)


def _closed_dkp(mech: Mechanism, rho: np.ndarray) -> dict[str, np.ndarray]:
    robot = _robot(mech)

    def both(r):
        return {("+" if a > 0 else "-"): v for a, v in kin.dkp_all(r, robot).items()}
    try:
        return both(rho)
    except WorkspaceError:
        return _per_sample(both, rho, 3)


#: The Orthoglide's closed-form IKP (8 working modes) and DKP (2 assembly modes), at any ``l``,
#: and its rate maps (:mod:`orthoglide_cas.mechanisms._orthoglide_rates`, independent of ``l``).
CLOSED_FORMS = ClosedForms(ikp=_closed_ikp, dkp=_closed_dkp,
                           jacobian_a=rates.jacobian_a, jacobian_b=rates.jacobian_b,
                           det_a=rates.det_a, det_b=rates.det_b, dx_drho=rates.dx_drho,
                           joint_velocities=rates.joint_velocities,
                           joint_accelerations=rates.joint_accelerations)

#: The prototype of the paper, l = 310 mm.
ORTHOGLIDE: Mechanism = make_orthoglide()
