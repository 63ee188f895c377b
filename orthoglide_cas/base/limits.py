"""Size and range limits of the toolkit, and the checks that enforce them up front.

Every array the numeric stages allocate grows with a count the user chooses (samples, grid
centres, coarse points, rows of a measurement file).  The counts are bounded so that one call
stays within :data:`MEMORY_BUDGET` bytes of working memory, and an over-large request is
refused *before* any allocation, with the limit in the message, instead of ending in a
``MemoryError`` (or the operating system killing the process) minutes later.

The limits and where they come from (peak memory measured with :mod:`tracemalloc`):

===============================  =============  ============================================
limit                            value          reason
===============================  =============  ============================================
:data:`MAX_SAMPLES`              1 000 000      ``joint_motion`` + ``trajectory_errors`` peak
                                                at ~0.5 KiB per sample: ~0.5 GiB
:data:`MAX_POINTS`               1 000 000      centres × samples of one
                                                ``evaluate_centers`` call (~0.45 KiB a point);
                                                ``compute_map`` shrinks its chunk to fit
:data:`MAX_CENTRES`              4 000 000      grid centres of a map or a placement grid
                                                (~130 B of results per centre)
:data:`MAX_CERTIFY_SAMPLES`      100 000        point certificates (ball arithmetic, ~1 KiB
                                                and ~0.3 ms a sample)
:data:`MAX_MEASUREMENT_BYTES`    32 MiB         a measurement CSV (parsed as text: up to ~30
                                                bytes of Python objects per byte of file)
:data:`MAX_JSON_BYTES`           16 MiB         a fitted-model JSON file
===============================  =============  ============================================

Sizes of a polynomial written as text (a mechanism file, a ``Mechanism`` given strings), checked
by the parser :mod:`orthoglide_cas.base.parse` from bounds computed *before* anything is built or
expanded, so that no text makes the derived Jacobians, determinants and eliminations
intractable (``(x + y + z - r)^64`` expands to 814 385 terms, ``((10^999)^999)^999`` has a
billion digits):

===============================  =============  ============================================
limit                            value          what
===============================  =============  ============================================
:data:`MAX_TEXT`                 20 000         characters of one polynomial
:data:`MAX_DEPTH`                64             nesting of parentheses
:data:`MAX_DIGITS`               400            digits of one number
:data:`MAX_DEGREE`               16             total degree (parameters count as variables)
:data:`MAX_TERMS`                1 000          monomials after expansion (a bound of the
                                                expanded size of every sub-expression)
:data:`MAX_COEFFICIENT_BITS`     8 192          bits of a coefficient's numerator plus
                                                denominator (a bound; ~2 400 digits)
:data:`MAX_VARIABLES`            64             joint + pose variables of a mechanism
===============================  =============  ============================================

Ranges of physical inputs (finite arithmetic stays finite inside them):

* leg length ``l`` in [:data:`MIN_LENGTH`, :data:`MAX_LENGTH`] mm = [1e-3, 1e6] mm;
* a circle's radius and a segment's length at most :data:`MAX_LENGTH` (1 km; positions may be
  anywhere finite: far away they are simply outside the workspace);
* a duration in [:data:`MIN_DURATION`, :data:`MAX_DURATION`] s = [1e-6, 1e6] s.

Examples
--------
>>> check_samples(2001)
2001
>>> check_samples(10**11)
Traceback (most recent call last):
...
orthoglide_cas.base.exceptions.InputError: samples must be at most 1000000 (memory budget of 1 GiB,
~1 KiB a sample), got 100000000000
"""

from __future__ import annotations

import os
import stat
from pathlib import Path

from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.base.numbers import bounded_int, show

__all__ = [
    "UnsafeFile",
    "read_regular",
    "MAX_NAME",
    "check_printable",
    "MEMORY_BUDGET",
    "MAX_SAMPLES",
    "MAX_POINTS",
    "MAX_CENTRES",
    "MAX_CERTIFY_SAMPLES",
    "MAX_MEASUREMENT_BYTES",
    "MAX_JSON_BYTES",
    "MIN_LENGTH",
    "MAX_LENGTH",
    "MIN_DURATION",
    "MAX_DURATION",
    "MAX_TEXT",
    "MAX_DEPTH",
    "MAX_DIGITS",
    "MAX_DEGREE",
    "MAX_TERMS",
    "MAX_COEFFICIENT_BITS",
    "MAX_VARIABLES",
    "check_samples",
    "check_points",
    "check_centres",
    "check_input_file",
]

#: Working memory one call may take, bytes (1 GiB).
MEMORY_BUDGET = 2**30
#: Samples of one trajectory (``joint_motion``, ``errors``, ``reproduce``, ``map`` per circle).
MAX_SAMPLES = 1_000_000
#: Centres × samples evaluated in one vectorised block (``evaluate_centers``).
MAX_POINTS = 1_000_000
#: Centres of one grid (``map``, the coarse and check grids of ``place``).
MAX_CENTRES = 4_000_000
#: Samples of the point and projection certificates (``certify``).
MAX_CERTIFY_SAMPLES = 100_000
#: Size of a measurement CSV read by ``fit`` / ``read_measurements``, bytes.
MAX_MEASUREMENT_BYTES = 32 * 2**20
#: Size of a fitted-model JSON file, bytes.
MAX_JSON_BYTES = 16 * 2**20
#: Leg length range, mm.
MIN_LENGTH = 1e-3
MAX_LENGTH = 1e6
#: Duration range of a time law, s.
MIN_DURATION = 1e-6
MAX_DURATION = 1e6

#: Polynomial text: characters, parenthesis nesting, digits of a number (``_parse``).
MAX_TEXT = 20000
MAX_DEPTH = 64
MAX_DIGITS = 400
#: Total degree, monomials after expansion, and bits of a coefficient (numerator plus
#: denominator) of a polynomial written as text: bounds computed before it is built.
MAX_DEGREE = 16
MAX_TERMS = 1000
MAX_COEFFICIENT_BITS = 8192
#: Joint plus pose variables of a mechanism.
MAX_VARIABLES = 64

_WHY = {
    MAX_SAMPLES: "memory budget of 1 GiB, ~1 KiB a sample",
    MAX_CERTIFY_SAMPLES: "ball arithmetic at ~1 KiB and ~0.3 ms a sample",
}


def check_samples(value, name: str = "samples", maximum: int = MAX_SAMPLES) -> int:
    """A number of samples: an integer in ``[2, maximum]`` (default :data:`MAX_SAMPLES`).

    Parameters
    ----------
    value : int
        The number of samples (Python or numpy integer, not a bool).
    name : str, optional
        The argument's name, for the error message.
    maximum : int, optional
        The largest number accepted.

    Returns
    -------
    int
        ``value``.

    Examples
    --------
    >>> check_samples(1)
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.exceptions.InputError: samples must be at least 2, got 1
    """
    n = bounded_int(value, name, 2)
    if n > maximum:
        why = _WHY.get(maximum, "memory budget")
        raise InputError(f"{name} must be at most {maximum} ({why}), got {show(n)}")
    return n


def check_points(centres: int, samples: int, what: str = "centres x samples") -> None:
    """Refuse a block of more than :data:`MAX_POINTS` centre-samples.

    Parameters
    ----------
    centres : int
        Centres in the block.
    samples : int
        Samples per centre.
    what : str, optional
        What is counted, for the error message.

    Examples
    --------
    >>> check_points(128, 401)
    >>> check_points(10**4, 10**4)
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.exceptions.InputError: 10000 centres x 10000 samples = 100000000 points in
    one block exceed the limit of 1000000 (memory budget of 1 GiB); evaluate fewer centres at a
    time
    """
    total = int(centres) * int(samples)
    if total > MAX_POINTS:
        raise InputError(f"{centres} centres x {samples} samples = {total} points in one block "
                         f"exceed the limit of {MAX_POINTS} (memory budget of 1 GiB); "
                         "evaluate fewer centres at a time")


def check_centres(count: int, what: str = "grid") -> None:
    """Refuse a grid of more than :data:`MAX_CENTRES` centres.

    Parameters
    ----------
    count : int
        The number of centres.
    what : str, optional
        What the centres are, for the error message.

    Examples
    --------
    >>> check_centres(101**3)
    >>> check_centres(100000**3, "coarse grid")
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.exceptions.InputError: coarse grid of 1000000000000000 centres exceeds the
    limit of 4000000 centres (memory budget)
    """
    if int(count) > MAX_CENTRES:
        raise InputError(f"{what} of {int(count)} centres exceeds the limit of {MAX_CENTRES} "
                         "centres (memory budget)")


def check_input_file(path, max_bytes: int, what: str = "input file") -> Path:
    """A regular file of at most ``max_bytes`` bytes (not a device, a FIFO or a folder).

    Parameters
    ----------
    path : str or Path
        The file.
    max_bytes : int
        The largest size accepted, bytes.
    what : str, optional
        What the file is, for the error message.

    Returns
    -------
    Path
        ``path``.

    Raises
    ------
    InputError
        The file is missing or unreadable, is not a regular file (``/dev/zero``), or is
        larger than ``max_bytes``.

    Examples
    --------
    >>> check_input_file("/dev/zero", 100)
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.exceptions.InputError: cannot read /dev/zero: not a regular file
    """
    if not isinstance(path, str | os.PathLike) or isinstance(path, bytes):
        raise InputError(f"{what} must be a file name, got {show(path)}")
    path = Path(path)
    try:
        info = os.stat(path)
    except (OSError, ValueError) as exc:
        raise InputError(f"cannot read {path}: {getattr(exc, 'strerror', None) or exc}") from None
    if not stat.S_ISREG(info.st_mode):
        raise InputError(f"cannot read {path}: not a regular file")
    if info.st_size > max_bytes:
        raise InputError(f"{path}: {what} of {info.st_size} bytes exceeds the limit of "
                         f"{max_bytes} bytes ({max_bytes // 2**20} MiB)")
    return path


#: Longest mechanism ``name`` or table key (it is printed in every output line).
MAX_NAME = 100


def check_printable(text: str, what: str) -> str:
    r"""A user string the toolkit prints: at most :data:`MAX_NAME` printable characters.

    A newline, an ANSI escape, a bidirectional override or any other control or format
    character would reach the terminal raw: it is refused.

    Parameters
    ----------
    text : str
        The string.
    what : str
        What it is, for the error message.

    Returns
    -------
    str
        ``text``.

    Examples
    --------
    >>> check_printable("biglide", "name")
    'biglide'
    >>> check_printable("a\x1b[31mred", "name")
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.exceptions.InputError: name 'a\x1b[31mred' contains the control character
    ...
    """
    if len(text) > MAX_NAME:
        raise InputError(f"{what} longer than {MAX_NAME} characters")
    if not text.isprintable():
        bad = next(c for c in text if not c.isprintable())
        raise InputError(f"{what} {text[:40]!r} contains the control character "
                         f"{bad!r}: a name must be printable text")
    return text


class UnsafeFile(ValueError):
    """A file :func:`read_regular` refuses; ``str(exc)`` says why."""


def read_regular(path, limit: int, *, tail: bool = False) -> bytes:
    """The bytes of a regular file of at most ``limit`` bytes, read without following a link.

    Opened with ``O_NOFOLLOW | O_NONBLOCK`` (a symlink, a FIFO or a device is refused without
    blocking), checked with ``fstat`` on the opened descriptor (no race with a rename), refused
    by size before reading, and read at most ``limit + 1`` bytes (a file growing meanwhile).

    Parameters
    ----------
    path : str or Path
        The file.
    limit : int
        The most bytes accepted.
    tail : bool, optional
        Return the last ``limit`` bytes of a larger file instead of refusing it.

    Returns
    -------
    bytes
        The content.

    Raises
    ------
    FileNotFoundError
        There is no such file.
    UnsafeFile
        A symbolic link, not a regular file, unreadable, or larger than ``limit`` bytes.

    Examples
    --------
    >>> read_regular("/dev/zero", 100)
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.limits.UnsafeFile: not a regular file
    """
    import errno

    try:
        fd = os.open(path, os.O_RDONLY | os.O_NOFOLLOW | os.O_NONBLOCK)
    except FileNotFoundError:
        raise
    except OSError as exc:
        raise UnsafeFile("a symbolic link" if exc.errno == errno.ELOOP
                         else f"unreadable: {type(exc).__name__}") from None
    info = os.fstat(fd)
    if not stat.S_ISREG(info.st_mode):
        os.close(fd)
        raise UnsafeFile("not a regular file")
    with os.fdopen(fd, "rb") as f:
        if info.st_size > limit:
            if not tail:
                raise UnsafeFile(f"larger than {limit} bytes")
            f.seek(info.st_size - limit)
        try:
            raw = f.read(limit + 1)
        except OSError as exc:
            raise UnsafeFile(f"unreadable: {type(exc).__name__}") from None
    if len(raw) > limit and not tail:
        raise UnsafeFile(f"larger than {limit} bytes")
    return raw[-limit:] if tail else raw
