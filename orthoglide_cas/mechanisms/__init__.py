"""Built-in mechanisms and the mechanism-file reader.

:data:`BUILTINS` maps a name to a :class:`~orthoglide_cas.mechanism.Mechanism`; :func:`get`
looks one up and :func:`load` takes a built-in's name or the path of a TOML file
(:mod:`orthoglide_cas.mechanism.toml`).  :func:`closed_forms` is where the fast routes are
found: a mechanism's own :class:`~orthoglide_cas.mechanism.ClosedForms`, else those of the
built-in with the same equations.

Examples
--------
>>> sorted(BUILTINS)
['3rpr', 'linear_delta', 'orthoglide']
>>> get("orthoglide").params["l"]
310
"""

from __future__ import annotations

import os
from pathlib import Path

from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.base.numbers import show
from orthoglide_cas.mechanism import ClosedForms, Mechanism
from orthoglide_cas.mechanism.toml import read as read_toml
from orthoglide_cas.mechanism.toml import reads as reads_toml
from orthoglide_cas.mechanisms._orthoglide_model import ActuatorLimits, Orthoglide
from orthoglide_cas.mechanisms.linear_delta import LINEAR_DELTA, make_linear_delta
from orthoglide_cas.mechanisms.orthoglide import ORTHOGLIDE, make_orthoglide
from orthoglide_cas.mechanisms.rpr3 import RPR3, make_3rpr

__all__ = ["BUILTINS", "get", "load", "closed_forms", "ORTHOGLIDE", "LINEAR_DELTA", "RPR3",
           "make_orthoglide", "make_linear_delta", "make_3rpr", "read_toml", "reads_toml",
           # the Orthoglide's closed-form record and its actuators (the fast route's parameters)
           "Orthoglide", "ActuatorLimits"]

#: The built-in mechanisms by name.
BUILTINS: dict[str, Mechanism] = {"orthoglide": ORTHOGLIDE, "linear_delta": LINEAR_DELTA,
                                  "3rpr": RPR3}


def get(name: str) -> Mechanism:
    """The built-in mechanism called ``name``.

    Parameters
    ----------
    name : str
        A built-in's name (``orthoglide-cas robots`` lists them).

    Returns
    -------
    Mechanism
        The built-in mechanism.

    Examples
    --------
    >>> get("linear_delta").name
    'linear_delta'
    >>> get("hexapod")
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.exceptions.InputError: no built-in mechanism 'hexapod'
    (built-ins: 3rpr, linear_delta, orthoglide)
    """
    if not isinstance(name, str) or name not in BUILTINS:
        raise InputError(f"no built-in mechanism {name!r} (built-ins: "
                         f"{', '.join(sorted(BUILTINS))})")
    return BUILTINS[name]


def load(path_or_name: str | os.PathLike) -> Mechanism:
    """A built-in by name, or a mechanism read from a TOML file.

    Parameters
    ----------
    path_or_name : str or os.PathLike
        A built-in's name, or the path of a TOML mechanism file (``docs/mechanisms.md``).

    Returns
    -------
    Mechanism
        The built-in, or the mechanism the file describes (checked exactly).

    Examples
    --------
    >>> load("orthoglide") is ORTHOGLIDE
    True
    >>> load("no/such/file.toml")
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.exceptions.InputError: no built-in mechanism 'no/such/file.toml' and no
    such file (built-ins: 3rpr, linear_delta, orthoglide)
    """
    if isinstance(path_or_name, str) and path_or_name in BUILTINS:
        return BUILTINS[path_or_name]
    if not isinstance(path_or_name, str | os.PathLike):
        raise InputError(f"expected a built-in name or a path, got {show(path_or_name)}")
    path = Path(path_or_name)
    if not path.is_file():
        raise InputError(f"no built-in mechanism {str(path_or_name)!r} and no such file "
                         f"(built-ins: {', '.join(sorted(BUILTINS))})")
    return read_toml(path)


def _by_structure() -> dict[str, ClosedForms]:
    """The built-ins' closed forms keyed by their :attr:`Mechanism.structure_key` (computed
    once, on the first lookup)."""
    if not _CLOSED_BY_KEY:
        _CLOSED_BY_KEY.update({m.structure_key: m.closed_forms for m in BUILTINS.values()
                               if m.closed_forms is not None})
    return _CLOSED_BY_KEY


_CLOSED_BY_KEY: dict[str, ClosedForms] = {}


def closed_forms(mech: Mechanism) -> ClosedForms | None:
    """The closed forms of ``mech``: its own, else those of the built-in with its equations.

    A mechanism read from a file that writes the Orthoglide's equations (at any ``l``) gets
    the Orthoglide's closed forms: the built-ins are compared by
    :attr:`~orthoglide_cas.mechanism.Mechanism.structure_key` (the equations with the
    parameters symbolic), a static table.

    Parameters
    ----------
    mech : Mechanism
        Any mechanism.

    Returns
    -------
    ClosedForms or None
        :attr:`Mechanism.closed_forms` when set, else the closed forms of the built-in with
        the same structure key, else None (the generic solvers only).

    Raises
    ------
    InputError
        If ``mech`` is not a Mechanism.

    Examples
    --------
    >>> closed_forms(ORTHOGLIDE) is ORTHOGLIDE.closed_forms, closed_forms(LINEAR_DELTA)
    (True, None)
    >>> same = Mechanism(name="copy", joints=ORTHOGLIDE.joints, pose=ORTHOGLIDE.pose,
    ...                  constraints=ORTHOGLIDE.constraints, params={"l": 200},
    ...                  home=dict(ORTHOGLIDE.home))
    >>> closed_forms(same) is ORTHOGLIDE.closed_forms
    True
    """
    if not isinstance(mech, Mechanism):
        raise InputError(f"mech must be a Mechanism, got {show(mech)} "
                         f"(a {type(mech).__name__})")
    if mech.closed_forms is not None:
        return mech.closed_forms
    return _by_structure().get(mech.structure_key)
