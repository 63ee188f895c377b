"""Shared input checks of the numeric API: flags, safe value display, coordinate arrays.

Complements :mod:`orthoglide_cas.base.numbers` (scalars) and
:func:`orthoglide_cas.mechanism.as_coords`
(one coordinate array): every check raises :class:`~orthoglide_cas.base.exceptions.InputError`
naming the argument, never a ``TypeError`` from ``bool(array)``, a numpy broadcasting
``ValueError`` or the integer-string limit of ``repr(10**5000)``.

Examples
--------
>>> flag(True, "check")
True
>>> flag("yes", "check")
Traceback (most recent call last):
...
orthoglide_cas.base.exceptions.InputError: check must be True or False, got 'yes' (a str)
>>> show(10**5000)
'an integer of 5001 digits'
"""

from __future__ import annotations

import numpy as np

from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.base.numbers import show as _numbers_show

__all__ = ["MAX_COORDINATE", "show", "as_coords", "flag", "check_path", "sequence",
           "coordinate_arrays"]

#: Largest coordinate magnitude (mm, mm/s, mm/s²) the rate and Jacobian functions take: their
#: formulas are products of up to three coordinates, which stay finite (< 1e301) below it.
MAX_COORDINATE = 1e100


def show(value, limit: int = 60) -> str:
    """``repr(value)`` cut to ``limit`` characters, safe for integers of any size
    (:func:`orthoglide_cas.base.numbers.show`).

    Parameters
    ----------
    value : object
        What the user gave.
    limit : int, optional
        The longest text returned (default 60 characters).

    Returns
    -------
    str
        The value's repr, cut in the middle when longer than ``limit``; "an integer of N
        digits" for an integer too large to print.

    Examples
    --------
    >>> show("abc"), show(-(10**5000))
    ("'abc'", 'an integer of 5001 digits')
    """
    return _numbers_show(value, limit)


def flag(value, name: str) -> bool:
    """A yes/no argument: a bool (Python or numpy), nothing else (no ``"no"``, no array).

    Parameters
    ----------
    value : object
        What the user gave.
    name : str
        The argument's name, for the error message.

    Returns
    -------
    bool
        ``value`` as a Python ``bool``.

    Raises
    ------
    InputError
        If ``value`` is not a ``bool`` or ``numpy.bool_`` (also for ``0``, ``1``, text or an
        array).

    Examples
    --------
    >>> flag(np.bool_(False), "per_joint")
    False
    """
    if isinstance(value, bool | np.bool_):
        return bool(value)
    raise InputError(f"{name} must be True or False, got {show(value)} "
                     f"(a {type(value).__name__})")


def sequence(values, name: str, what: str = "a sequence of numbers",
             max_len: int = 10_000) -> tuple:
    """The items of a list-like argument: not text, a dict, a scalar or a 0-d array.

    Parameters
    ----------
    values : object
        What the user gave; the items themselves are not checked.
    name : str
        The argument's name, for the error message.
    what : str, optional
        What the argument must be, for the error message (default ``"a sequence of
        numbers"``).
    max_len : int, optional
        The most items accepted when ``values`` has a length (default 10 000).

    Returns
    -------
    tuple
        The items of ``values``, in order.

    Raises
    ------
    InputError
        If ``values`` is text (``str`` / ``bytes``), a ``dict``, not iterable, a 0-d array,
        longer than ``max_len``, or iterating it raises ``TypeError``.

    Examples
    --------
    >>> sequence([1, 2], "bounds")
    (1, 2)
    >>> sequence(np.float64(3.0), "bounds")
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.exceptions.InputError: bounds must be a sequence of numbers, got
    np.float64(3.0)
    """
    bad = InputError(f"{name} must be {what}, got {show(values)}")
    if isinstance(values, str | bytes | dict) or not hasattr(values, "__iter__"):
        raise bad
    if isinstance(values, np.ndarray) and values.ndim == 0:
        raise bad
    if hasattr(values, "__len__") and len(values) > max_len:
        raise InputError(f"{name} must have at most {max_len} items, got {len(values)}")
    try:
        return tuple(values)
    except TypeError:
        raise bad from None


def check_path(path, name: str = "path"):
    """A file name: a ``str`` or an :class:`os.PathLike` (not bytes, a number, None).

    Parameters
    ----------
    path : object
        What the user gave.
    name : str, optional
        The argument's name, for the error message (default ``"path"``).

    Returns
    -------
    str or os.PathLike
        ``path`` itself, unchanged.

    Raises
    ------
    InputError
        If ``path`` is neither a ``str`` nor an :class:`os.PathLike` (or is ``bytes``), or a
        ``str`` containing a NUL character.

    Examples
    --------
    >>> check_path(None)
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.exceptions.InputError: path must be a file name (str or Path), got None
    """
    import os

    if isinstance(path, str | os.PathLike) and not isinstance(path, bytes):
        if isinstance(path, str) and "\0" in path:
            raise InputError(f"{name} must not contain a NUL character, got {show(path)}")
        return path
    raise InputError(f"{name} must be a file name (str or Path), got {show(path)}")


def coordinate_arrays(rows: int, max_abs: float = MAX_COORDINATE,
                      **arrays) -> list[np.ndarray]:
    """Check coordinate arrays (``name=value``) and broadcast them to one shape.

    Each is :func:`~orthoglide_cas.mechanism.as_coords` (finite floats, ``rows`` rows first,
    any sample axes), of magnitude at most ``max_abs``; the sample axes must broadcast.

    Parameters
    ----------
    rows : int
        The number of coordinates (the first axis) every array must have.
    max_abs : float, optional
        The largest coordinate magnitude accepted (default :data:`MAX_COORDINATE`, 1e100).
    **arrays : array_like
        The arrays to check, by argument name (the name is used in error messages), each of
        shape ``(rows,)`` or ``(rows, ...)``.

    Returns
    -------
    list of numpy.ndarray
        The float arrays in the order of ``arrays``, each broadcast (a read-only view) to
        ``(rows,) + samples``, ``samples`` being the broadcast of all the sample axes.

    Raises
    ------
    InputError
        Naming the argument: not numbers, a wrong shape, NaN or ±inf, a complex value, a
        magnitude over ``max_abs``, sample axes that do not match.

    Examples
    --------
    >>> [a.shape for a in coordinate_arrays(3, X=[0, 0, 0], rho=np.ones((3, 4)))]
    [(3, 4), (3, 4)]
    >>> coordinate_arrays(3, X=[1e308, 0, 0])
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.exceptions.InputError: X must have coordinates of magnitude at most 1e+100,
    got 1e+308
    >>> coordinate_arrays(3, X=np.zeros((3, 2)), rho=np.zeros((3, 5)))
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.exceptions.InputError: X and rho must have the same samples, got shapes
    (3, 2) and (3, 5)
    """
    out = []
    for name, value in arrays.items():
        raw = value if isinstance(value, np.ndarray) else None
        if raw is None and not isinstance(value, str | bytes):
            try:
                raw = np.asarray(value)
            except (TypeError, ValueError, OverflowError):
                raw = None
        if raw is not None and raw.dtype.kind == "c":
            raise InputError(f"{name} must be real numbers, got complex values "
                             f"{show(value)}")
        arr = as_coords(value, rows, name, max_ndim=None)
        peak = float(np.max(np.abs(arr))) if arr.size else 0.0
        if peak > max_abs:
            raise InputError(f"{name} must have coordinates of magnitude at most {max_abs:g}, "
                             f"got {peak:g}")
        out.append(arr)
    try:
        samples = np.broadcast_shapes(*(a.shape[1:] for a in out))
    except ValueError:
        names = list(arrays)
        raise InputError(f"{' and '.join(names)} must have the same samples, got shapes "
                         f"{' and '.join(str(a.shape) for a in out)}") from None
    pad = len(samples)
    return [np.broadcast_to(a.reshape((rows,) + (1,) * (pad + 1 - a.ndim) + a.shape[1:]),
                            (rows,) + samples) for a in out]


def as_coords(values, rows: int, name: str, max_ndim: int | None = 2) -> np.ndarray:
    """Finite floats of shape ``(rows,)`` or ``(rows, n)`` (coordinates first), checked
    (``max_ndim=None``: any number of sample axes after the first, ``(rows, m, n)``...).

    Parameters
    ----------
    values : array_like
        Numbers, the coordinate first.
    rows : int
        The number of coordinates required.
    name : str
        The argument's name, for the error message.
    max_ndim : int or None, optional
        The most dimensions accepted (None: any).

    Returns
    -------
    numpy.ndarray
        Float array of shape ``(rows, ...)``.

    Raises
    ------
    InputError
        Text, booleans, a wrong number of rows, NaN or infinity, naming ``name``.

    Examples
    --------
    >>> as_coords([1, 2], 2, "X")
    array([1., 2.])
    >>> as_coords([1, 2, 3], 2, "X")
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.exceptions.InputError: X must have 2 rows (coordinates first), got shape
    (3,)
    """
    if isinstance(values, str | bytes):
        raise InputError(f"{name} must be numbers, got a string {show(values, 70)}")
    try:
        raw = np.asarray(values)
        if raw.dtype.kind in "USVb" or (raw.dtype.kind == "O" and any(
                isinstance(v, str | bytes | bool | np.bool_) for v in raw.ravel())):
            raise InputError(f"{name} must be numbers, got {show(values, 70)} (dtype {raw.dtype})")
        if raw.dtype.kind == "c" or (raw.dtype.kind == "O" and any(
                isinstance(v, complex | np.complexfloating) for v in raw.ravel())):
            raise InputError(f"{name} must be real numbers, got a complex value")
        arr = np.asarray(raw, dtype=float)
    except OverflowError:
        raise InputError(f"{name} has a value too large for a float") from None
    except (TypeError, ValueError) as exc:
        if isinstance(exc, InputError):
            raise
        raise InputError(f"{name} must be numbers, got {show(values, 70)}") from exc
    if arr.ndim == 0 or (max_ndim is not None and arr.ndim > max_ndim) or arr.shape[0] != rows:
        raise InputError(f"{name} must have {rows} rows (coordinates first), got shape "
                         f"{arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise InputError(f"{name} contains a non-finite value")
    return arr


def where_sample(arr: np.ndarray, mask, precision: int = 4) -> str:
    """Describe the first sample where ``mask`` holds, for an error message.

    Parameters
    ----------
    arr : numpy.ndarray
        The samples, coordinate first: ``(rows,)`` or ``(rows, n)``.
    mask : array_like
        ``()`` or ``(n,)`` booleans; at least one holds when ``arr`` has samples.
    precision : int
        Digits printed for each coordinate.

    Returns
    -------
    str
        ``"at [...]"`` for one sample, else ``"at sample k [...]"``.

    Examples
    --------
    >>> where_sample(np.array([[1.0, 2.0], [3.0, 4.0]]), np.array([False, True]))
    'at sample 1 [2. 4.]'
    """
    if arr.ndim == 1:
        return f"at {np.array2string(arr, precision=precision)}"
    idx = int(np.flatnonzero(np.asarray(mask).ravel())[0])
    return f"at sample {idx} {np.array2string(arr[:, idx], precision=precision)}"
