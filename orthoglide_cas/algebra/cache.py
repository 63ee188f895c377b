"""A disk cache for expensive eliminations: checked JSON files keyed by sha256 of the input.

The key hashes the input system (integer coefficient dicts), the variable order, the number
of eliminated variables, the engine, its method and the versions of the libraries involved.
Values are plain JSON (integers written as decimal strings); nothing is pickled or evaluated.

Every file carries a sha256 checksum over the canonical JSON of its format tag, key and value,
and an elimination value is validated term by term before use (schema, types, ASCII integers,
exponent bounds, no duplicate monomials); :func:`orthoglide_cas.algebra.elimination.eliminate` adds
a
mathematical check.  A file that fails any check is reported in one line (logger
``orthoglide_cas.algebra.cache``, level WARNING), recomputed and overwritten.  What this protects
against, and what not, is in ``docs/cache.md``.

The directory is ``$ORTHOGLIDE_CAS_CACHE`` if set, else ``.orthoglide-cas-cache/`` in the
current working directory.

Examples
--------
>>> import tempfile
>>> with tempfile.TemporaryDirectory() as d:
...     c = Cache(d)
...     k = c.key({"question": 6 * 7})
...     c.get(k) is None, c.put(k, {"answer": 42}), c.get(k)
(True, None, {'answer': 42})
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import logging
import math
import os
import re
from pathlib import Path

from orthoglide_cas.base.limits import UnsafeFile, read_regular

__all__ = ["Cache", "default_directory", "elimination_key", "FORMAT", "BadEntry",
           "MAX_DIGITS", "MAX_DEGREE", "MAX_FILE_BYTES", "MAX_SECONDS"]

#: The format tag written into every cache file (2: files carry a sha256 checksum).
FORMAT = "orthoglide-cas-cache/2"
#: Longest coefficient accepted from a file, in decimal digits.
MAX_DIGITS = 100_000
#: Highest total degree accepted from a file whatever the input's degrees (sympy's dense
#: representations of a degree-10¹² polynomial exhaust memory: the process aborts).
MAX_DEGREE = 10_000
#: Larger files are not read (refused by ``fstat`` size before any byte is read).
MAX_FILE_BYTES = 256 * 2**20
#: Largest recorded compute time accepted from a file (a year; the check's budget is derived
#: from it).
MAX_SECONDS = 3.2e7
_KEY = re.compile(r"[0-9a-f]{64}")
_LOG = logging.getLogger(__name__)


class BadEntry(ValueError):
    """A cache file that exists but fails a check; the message says which."""


def _read_regular(path: Path, limit: int) -> bytes | None:
    """The bytes of a regular file of at most ``limit`` bytes (:func:`read_regular`); None
    when absent; :class:`BadEntry` when it is refused."""
    try:
        return read_regular(path, limit)
    except FileNotFoundError:
        return None
    except UnsafeFile as exc:
        raise BadEntry(str(exc)) from None


def _warn(key: str, reason: str) -> None:
    reason = " ".join(str(reason).split())[:300]
    _LOG.warning("orthoglide-cas cache: discarding entry %s (%s); recomputing", key[:16], reason)


def default_directory() -> Path:
    """``$ORTHOGLIDE_CAS_CACHE`` or ``./.orthoglide-cas-cache``.

    Returns
    -------
    Path
        The cache folder (not created here).

    Examples
    --------
    >>> default_directory().name in (".orthoglide-cas-cache", os.environ.get(
    ...     "ORTHOGLIDE_CAS_CACHE", "").rstrip("/").split("/")[-1])
    True
    """
    env = os.environ.get("ORTHOGLIDE_CAS_CACHE")
    return Path(env) if env else Path.cwd() / ".orthoglide-cas-cache"


def elimination_key(polys, names, n_elim, engine, method, versions) -> str:
    """sha256 of everything that determines an elimination's output.

    Parameters
    ----------
    polys : sequence of dict
        The system as integer polynomials (exponent tuple → coefficient).
    names : sequence of str
        The variables, the eliminated ones first.
    n_elim : int
        How many leading ``names`` are eliminated.
    engine : str
        The engine's name.
    method : str or None
        The engine's method option.
    versions : dict
        :func:`~orthoglide_cas.algebra.elimination.engine_versions` of the engine.

    Returns
    -------
    str
        64 hexadecimal digits.

    Examples
    --------
    >>> k1 = elimination_key([{(1, 0): 1}], ("a", "b"), 1, "flint", None, {"x": "1"})
    >>> k2 = elimination_key([{(1, 0): 1}], ("b", "a"), 1, "flint", None, {"x": "1"})
    >>> len(k1), k1 == k2
    (64, False)
    """
    payload = {
        "kind": "elimination",
        "polys": [sorted([list(m), str(c)] for m, c in p.items()) for p in polys],
        "names": list(names),
        "n_elim": n_elim,
        "engine": engine,
        "method": method,
        "versions": versions,
    }
    return Cache.key(payload)


class Cache:
    """JSON files ``<sha256>.json`` in one directory.

    Parameters
    ----------
    directory : path, optional
        Defaults to :func:`default_directory`.
    """

    def __init__(self, directory: str | Path | None = None) -> None:
        self.directory = Path(directory) if directory is not None else default_directory()

    @staticmethod
    def key(payload) -> str:
        """sha256 hex digest of the canonical JSON of ``payload``.

        Examples
        --------
        >>> Cache.key({"b": 1, "a": 2}) == Cache.key({"a": 2, "b": 1})
        True
        """
        text = json.dumps(payload, sort_keys=True, separators=(",", ":"), ensure_ascii=True)
        return hashlib.sha256(text.encode()).hexdigest()

    def path(self, key: str) -> Path:
        """The file that holds ``key``.

        Examples
        --------
        >>> Cache("/tmp/c").path("0" * 64).name == "0" * 64 + ".json"
        True
        """
        if not _KEY.match(key):
            raise ValueError(f"not a sha256 key: {key!r}")
        return self.directory / f"{key}.json"

    @staticmethod
    def checksum(key: str, value) -> str:
        """sha256 over the canonical JSON of the format tag, the key and the value.

        Examples
        --------
        >>> Cache.checksum("a" * 64, [1]) == Cache.checksum("a" * 64, [1])
        True
        >>> Cache.checksum("a" * 64, [1]) == Cache.checksum("b" * 64, [1])
        False
        """
        return Cache.key({"format": FORMAT, "key": key, "value": value})

    def read(self, key: str):
        """The checked stored value; None when absent; :class:`BadEntry` when present but bad.

        Checks: a regular file (not a symbolic link, FIFO or device), readable UTF-8 JSON of
        at most :data:`MAX_FILE_BYTES` (refused by size before reading), an object with exactly
        the fields ``format``, ``key``, ``value``, ``sha256``, this format tag and key, and the
        checksum of :meth:`checksum`.

        Examples
        --------
        >>> import tempfile
        >>> with tempfile.TemporaryDirectory() as d:
        ...     c = Cache(d)
        ...     _ = c.path("a" * 64).write_text("{not json")
        ...     c.read("a" * 64)
        Traceback (most recent call last):
        ...
        orthoglide_cas.algebra.cache.BadEntry: not JSON
        """
        path = self.path(key)
        raw = _read_regular(path, MAX_FILE_BYTES)
        if raw is None:
            return None
        try:
            data = json.loads(raw.decode("utf-8"))
        except (ValueError, UnicodeDecodeError, RecursionError):
            raise BadEntry("not JSON") from None
        if not isinstance(data, dict) or set(data) != {"format", "key", "value", "sha256"}:
            raise BadEntry("not a cache file of this format (fields)")
        if data["format"] != FORMAT:
            raise BadEntry(f"format tag {str(data['format'])[:40]!r}, expected {FORMAT!r}")
        if data["key"] != key:
            raise BadEntry("the key inside does not match the file name")
        if data["sha256"] != self.checksum(key, data["value"]):
            raise BadEntry("checksum mismatch")
        return data["value"]

    def get(self, key: str):
        """The stored value, or None when absent or bad (a bad file is reported in one line).

        Examples
        --------
        >>> import tempfile
        >>> with tempfile.TemporaryDirectory() as d:
        ...     c = Cache(d)
        ...     _ = c.path("a" * 64).write_text("{not json")
        ...     c.get("a" * 64) is None
        True
        """
        try:
            return self.read(key)
        except BadEntry as exc:
            _warn(key, str(exc))
            return None

    def put(self, key: str, value) -> None:
        """Store a JSON-able ``value`` with its checksum atomically (write then rename).

        Examples
        --------
        >>> import tempfile
        >>> with tempfile.TemporaryDirectory() as d:
        ...     Cache(d).put("b" * 64, [1, 2])
        ...     Cache(d).get("b" * 64)
        [1, 2]
        """
        path = self.path(key)
        data = {"format": FORMAT, "key": key, "value": value, "sha256": self.checksum(key, value)}
        try:
            self.directory.mkdir(parents=True, exist_ok=True)
            tmp = path.with_suffix(f".tmp{os.getpid()}")
            with contextlib.suppress(FileNotFoundError):
                tmp.unlink()  # a leftover (or a planted link) is never written through
            fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_NOFOLLOW, 0o644)
            with os.fdopen(fd, "w", encoding="ascii") as f:
                f.write(json.dumps(data, ensure_ascii=True))
            tmp.replace(path)
        except OSError:
            pass  # a read-only cache directory only costs time

    def discard(self, key: str, reason: str) -> None:
        """Report a bad entry in one line and remove its file (the caller recomputes).

        Examples
        --------
        >>> import tempfile
        >>> with tempfile.TemporaryDirectory() as d:
        ...     c = Cache(d)
        ...     c.put("e" * 64, 1)
        ...     c.discard("e" * 64, "test")
        ...     c.get("e" * 64) is None
        True
        """
        _warn(key, reason)
        try:
            self.path(key).unlink()
        except OSError:
            pass

    def get_elimination(self, key: str, nvars: int, max_degree: int = MAX_DEGREE):
        """``(basis, method, seconds)`` for an elimination key; None if absent or bad.

        On top of :meth:`read`: the value is an object with exactly ``basis``, ``method``,
        ``seconds``; each polynomial a non-empty list of ``[exponents, "coefficient"]`` pairs,
        exponents ``nvars`` plain integers (``bool`` refused) with total degree at most
        ``max_degree`` (capped by :data:`MAX_DEGREE`), coefficients non-zero canonical ASCII
        decimal strings of at most :data:`MAX_DIGITS` digits, no monomial twice; ``method`` a
        short printable ASCII string, ``seconds`` a number in ``[0, MAX_SECONDS]``.  A bad entry
        is reported in one line and None returned.

        Examples
        --------
        >>> import tempfile
        >>> with tempfile.TemporaryDirectory() as d:
        ...     c = Cache(d)
        ...     c.put_elimination("c" * 64, [{(2,): 1, (0,): -9}], "m", 0.5)
        ...     c.get_elimination("c" * 64, 1), c.get_elimination("c" * 64, 1, max_degree=1)
        (([{(2,): 1, (0,): -9}], 'm', 0.5), None)
        """
        try:
            value = self.read(key)
            if value is None:
                return None
            return _elimination_value(value, nvars, min(max_degree, MAX_DEGREE))
        except BadEntry as exc:
            _warn(key, str(exc))
            return None

    def put_elimination(self, key: str, basis, method: str, seconds: float) -> None:
        """Store an elimination result (python-flint style ``to_dict`` terms, integers as text).

        Examples
        --------
        >>> import tempfile
        >>> with tempfile.TemporaryDirectory() as d:
        ...     Cache(d).put_elimination("d" * 64, [{(1,): 3}], "m", 1.0)
        ...     sorted(p.name for p in Path(d).iterdir())[0][:8]
        'dddddddd'
        """
        from orthoglide_cas.base.numbers import to_decimal

        value = {"basis": [[[list(m), to_decimal(c)] for m, c in p.items()] for p in basis],
                 "method": method, "seconds": float(seconds)}
        self.put(key, value)


def _elimination_value(value, nvars: int, max_degree: int):
    """Validate a stored elimination value; raise :class:`BadEntry` naming the first problem."""
    from orthoglide_cas.base.numbers import from_decimal

    if not isinstance(value, dict) or set(value) != {"basis", "method", "seconds"}:
        raise BadEntry("value must have exactly the fields basis, method, seconds")
    method, seconds, polys = value["method"], value["seconds"], value["basis"]
    if not (isinstance(method, str) and method.isascii() and method.isprintable()
            and 0 < len(method) <= 200):
        raise BadEntry("method must be a short printable ASCII string")
    if type(seconds) not in (int, float) or not math.isfinite(seconds) or \
            not 0 <= seconds <= MAX_SECONDS:
        raise BadEntry(f"seconds must be a number in [0, {MAX_SECONDS:g}]")
    if not isinstance(polys, list):
        raise BadEntry("basis must be a list")
    basis = []
    for i, poly in enumerate(polys):
        if not isinstance(poly, list) or not poly:
            raise BadEntry(f"basis[{i}] must be a non-empty list of terms")
        d = {}
        for term in poly:
            if not isinstance(term, list) or len(term) != 2:
                raise BadEntry(f"basis[{i}]: a term must be [exponents, coefficient]")
            mon, coeff = term
            if not isinstance(mon, list) or len(mon) != nvars or \
                    not all(type(e) is int and e >= 0 for e in mon):
                raise BadEntry(f"basis[{i}]: exponents must be {nvars} non-negative integers")
            if sum(mon) > max_degree:
                raise BadEntry(f"basis[{i}]: total degree {sum(mon)} exceeds the bound "
                               f"{max_degree}")
            if not isinstance(coeff, str) or len(coeff) > MAX_DIGITS + 1:
                raise BadEntry(f"basis[{i}]: a coefficient must be a decimal string")
            try:
                c = from_decimal(coeff)
            except ValueError:
                raise BadEntry(f"basis[{i}]: coefficient is not a canonical ASCII "
                               "integer") from None
            if c == 0:
                raise BadEntry(f"basis[{i}]: zero coefficient")
            if tuple(mon) in d:
                raise BadEntry(f"basis[{i}]: monomial {mon} appears twice")
            d[tuple(mon)] = c
        basis.append(d)
    return basis, method, float(seconds)
