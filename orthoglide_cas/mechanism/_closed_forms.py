"""Closed forms as data: the fast IKP and DKP solvers a :class:`Mechanism` may carry."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from orthoglide_cas.base.exceptions import InputError


@dataclass(frozen=True)
class ClosedForms:
    """Closed-form solvers of a mechanism family (its fast routes).

    Each is a function ``(mech, values) -> {label: array}``: ``values`` coordinate first
    (``(k,)`` or ``(k, n)``), every real branch keyed by the generic label, NaN at samples
    where that branch has no real solution.  The functions take the parameter values from
    the ``mech`` they are given, so they hold at any parameter values.  A
    :class:`~orthoglide_cas.mechanism.Mechanism` carries them (``closed_forms=``, kept by
    :meth:`~orthoglide_cas.mechanism.Mechanism.with_params`);
    :func:`orthoglide_cas.mechanisms.closed_forms` looks them up.

    Parameters
    ----------
    ikp, dkp : callable, optional
        ``(mech, values) -> {label: array}``; None leaves that problem to the generic solvers.

    Raises
    ------
    InputError
        A value that is neither None nor callable.

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import ORTHOGLIDE
    >>> ORTHOGLIDE.closed_forms.ikp is not None
    True
    >>> ClosedForms(ikp=1)
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.exceptions.InputError: ikp must be callable
    """

    ikp: Callable | None = None
    dkp: Callable | None = None

    def __post_init__(self) -> None:
        for name in ("ikp", "dkp"):
            fn = getattr(self, name)
            if fn is not None and not callable(fn):
                raise InputError(f"{name} must be callable")
