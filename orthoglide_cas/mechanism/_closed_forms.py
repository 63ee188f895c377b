"""Closed forms as data: the fast IKP and DKP solvers and rate maps a :class:`Mechanism` may
carry."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from orthoglide_cas.base.exceptions import InputError

#: The rate entries of a :class:`ClosedForms`, named as the Mechanism methods they replace.
RATE_NAMES = ("jacobian_a", "jacobian_b", "det_a", "det_b", "dx_drho", "joint_velocities",
              "joint_accelerations")


@dataclass(frozen=True)
class ClosedForms:
    """Closed-form solvers and rate maps of a mechanism family (its fast routes).

    Each is a function ``(mech, values) -> {label: array}``: ``values`` coordinate first
    (``(k,)`` or ``(k, n)``), every real branch keyed by the generic label, NaN at samples
    where that branch has no real solution.  The functions take the parameter values from
    the ``mech`` they are given, so they hold at any parameter values.  A
    :class:`~orthoglide_cas.mechanism.Mechanism` carries them (``closed_forms=``, kept by
    :meth:`~orthoglide_cas.mechanism.Mechanism.with_params`);
    :func:`orthoglide_cas.mechanisms.closed_forms` looks them up.

    The rate entries have the signatures of the :class:`~orthoglide_cas.mechanism.Mechanism`
    methods of the same names, without ``mech`` (``jacobian_a(X, rho)``,
    ``joint_velocities(X, rho, Xd)``, ``joint_accelerations(X, rho, Xd, rhod, Xdd)``, ...):
    they must not depend on the parameter values.
    :func:`orthoglide_cas.kinematics.rates.rate_maps` chooses between them and the methods.

    Parameters
    ----------
    ikp, dkp : callable, optional
        ``(mech, values) -> {label: array}``; None leaves that problem to the generic solvers.
    jacobian_a, jacobian_b, det_a, det_b, dx_drho : callable, optional
        ``(X, rho) -> array``, coordinate first, as the Mechanism methods; None: the method.
    joint_velocities, joint_accelerations : callable, optional
        ``(X, rho, Xd) -> rhod`` and ``(X, rho, Xd, rhod, Xdd) -> rhodd``; None: the method.

    Raises
    ------
    InputError
        A value that is neither None nor callable.

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import ORTHOGLIDE
    >>> ORTHOGLIDE.closed_forms.ikp is not None, ORTHOGLIDE.closed_forms.dx_drho is not None
    (True, True)
    >>> ClosedForms().rates
    {}
    >>> ClosedForms(ikp=1)
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.exceptions.InputError: ikp must be callable
    """

    ikp: Callable | None = None
    dkp: Callable | None = None
    jacobian_a: Callable | None = None
    jacobian_b: Callable | None = None
    det_a: Callable | None = None
    det_b: Callable | None = None
    dx_drho: Callable | None = None
    joint_velocities: Callable | None = None
    joint_accelerations: Callable | None = None

    def __post_init__(self) -> None:
        for name in ("ikp", "dkp", *RATE_NAMES):
            fn = getattr(self, name)
            if fn is not None and not callable(fn):
                raise InputError(f"{name} must be callable")

    @property
    def rates(self) -> dict[str, Callable]:
        """The rate entries that are set, by name (in :data:`RATE_NAMES` order)."""
        return {name: fn for name in RATE_NAMES if (fn := getattr(self, name)) is not None}
