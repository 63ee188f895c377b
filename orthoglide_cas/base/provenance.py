"""Provenance of a result: the versions of the toolkit and of the libraries that compute it.

Every file of results that records where it came from (``report.json``, an accuracy map's
sidecar) records :func:`versions`.
"""

from __future__ import annotations

import platform

from orthoglide_cas.base.version import __version__

__all__ = ["versions"]


def versions() -> dict[str, str]:
    """Versions of the toolkit and of the libraries that compute its results.

    Returns
    -------
    dict of str to str
        Package name (``orthoglide-cas``, ``python``, ``sympy``, ``python-flint``, ``numpy``,
        ``matplotlib``) → its version.

    Examples
    --------
    >>> sorted(versions())[:3]
    ['matplotlib', 'numpy', 'orthoglide-cas']
    """
    import flint
    import matplotlib
    import numpy
    import sympy

    return {
        "orthoglide-cas": __version__,
        "python": platform.python_version(),
        "sympy": sympy.__version__,
        "python-flint": flint.__version__,
        "numpy": numpy.__version__,
        "matplotlib": matplotlib.__version__,
    }
