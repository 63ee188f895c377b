"""JSON text of results: numpy arrays and scalars as lists and numbers, NaN and inf as null.

Used by the library's writers (maps, certificates, reports) and by the CLI alike.
"""

from __future__ import annotations

import json
import math
from numbers import Integral, Rational, Real

import numpy as np

__all__ = ["dump_json"]


def dump_json(obj) -> str:
    """Valid JSON text of results that may hold numpy arrays, numpy scalars and NaN/inf.

    Non-finite floats (which JSON cannot represent) become ``null``.

    Parameters
    ----------
    obj : object
        dicts, lists, tuples, numbers, strings, None, numpy arrays and scalars (nested).
        Exact numbers stay exact: an integer (a sympy ``Integer`` too) as a JSON integer, a
        rational (``Fraction``, sympy ``Rational``) as its text ``"p/q"``.

    Returns
    -------
    str
        JSON text, indented by 2.

    Examples
    --------
    >>> dump_json({"a": np.arange(2), "b": np.float64(0.5), "c": [float("nan")]}).split()
    ['{', '"a":', '[', '0,', '1', '],', '"b":', '0.5,', '"c":', '[', 'null', ']', '}']
    >>> import sympy as sp
    >>> dump_json([sp.Integer(310), sp.Rational(621, 2)]).split()
    ['[', '310,', '"621/2"', ']']
    """
    return json.dumps(_jsonable(obj), indent=2, allow_nan=False)


def _jsonable(obj):
    if isinstance(obj, np.ndarray):
        obj = obj.tolist()
    elif isinstance(obj, np.generic):
        obj = obj.item()
    if isinstance(obj, bool) or obj is None or isinstance(obj, str | int):
        return obj
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, Integral):  # a sympy Integer, say: an exact integer
        return int(obj)
    if isinstance(obj, Rational):  # a Fraction or a sympy Rational: its exact text, p/q
        return str(obj)
    if isinstance(obj, Real):  # a sympy Float
        return _jsonable(float(obj))
    if isinstance(obj, dict):
        return {k: _jsonable(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [_jsonable(v) for v in obj]
    return obj
