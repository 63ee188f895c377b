"""A disk cache for expensive eliminations: JSON files keyed by sha256 of the input.

The key hashes the input system (integer coefficient dicts), the variable order, the number
of eliminated variables, the engine, its method and the versions of the libraries involved.
Values are plain JSON (integers written as decimal strings); nothing is pickled or evaluated.
A file that does not parse, carries another format tag, another key, or a malformed value is
ignored, recomputed and overwritten.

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

import hashlib
import json
import os
import re
from pathlib import Path

__all__ = ["Cache", "default_directory", "elimination_key", "FORMAT"]

#: The format tag written into every cache file.
FORMAT = "orthoglide-cas-cache/1"
_KEY = re.compile(r"^[0-9a-f]{64}$")
_INT = re.compile(r"^-?\d+$")


def default_directory() -> Path:
    """``$ORTHOGLIDE_CAS_CACHE`` or ``./.orthoglide-cas-cache``.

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

    def get(self, key: str):
        """The stored value, or None when absent, unreadable or not ours.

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
            data = json.loads(self.path(key).read_text())
        except (OSError, ValueError, UnicodeDecodeError):
            return None
        if not isinstance(data, dict) or data.get("format") != FORMAT or data.get("key") != key:
            return None
        return data.get("value")

    def put(self, key: str, value) -> None:
        """Store a JSON-able ``value`` atomically (write then rename).

        Examples
        --------
        >>> import tempfile
        >>> with tempfile.TemporaryDirectory() as d:
        ...     Cache(d).put("b" * 64, [1, 2])
        ...     Cache(d).get("b" * 64)
        [1, 2]
        """
        path = self.path(key)
        try:
            self.directory.mkdir(parents=True, exist_ok=True)
            tmp = path.with_suffix(f".tmp{os.getpid()}")
            tmp.write_text(json.dumps({"format": FORMAT, "key": key, "value": value}))
            tmp.replace(path)
        except OSError:
            pass  # a read-only cache directory only costs time

    def get_elimination(self, key: str, nvars: int):
        """``(basis, method, seconds)`` for an elimination key, or None if absent or malformed.

        Examples
        --------
        >>> import tempfile
        >>> with tempfile.TemporaryDirectory() as d:
        ...     c = Cache(d)
        ...     c.put_elimination("c" * 64, [{(2,): 1, (0,): -9}], "m", 0.5)
        ...     c.get_elimination("c" * 64, 1), c.get_elimination("c" * 64, 2)
        (([{(2,): 1, (0,): -9}], 'm', 0.5), None)
        """
        value = self.get(key)
        try:
            basis = []
            for poly in value["basis"]:
                d = {}
                for mon, coeff in poly:
                    if (len(mon) != nvars or not all(isinstance(e, int) and e >= 0 for e in mon)
                            or not isinstance(coeff, str) or not _INT.match(coeff)):
                        return None
                    d[tuple(mon)] = int(coeff)
                basis.append(d)
            method, seconds = value["method"], float(value["seconds"])
            if not isinstance(method, str):
                return None
        except (TypeError, KeyError, ValueError):
            return None
        return basis, method, seconds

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
        value = {"basis": [[[list(m), str(c)] for m, c in p.items()] for p in basis],
                 "method": method, "seconds": seconds}
        self.put(key, value)
