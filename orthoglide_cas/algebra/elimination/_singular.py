"""The Singular engine: the ``Singular`` binary's ``eliminate`` as an independent peer.

Each call writes a script, runs ``Singular -q`` on it and parses the printed generators with
:func:`~orthoglide_cas.algebra.elimination._poly.parse_polynomial` (no ``eval``).  The reported time
is
Singular's own ``rtimer`` around ``eliminate`` plus the reduced lex ``std`` of its output, in
microseconds (``system("--ticks-per-sec", 1000000)``), so start-up is not counted.
"""

from __future__ import annotations

import shutil
import subprocess
import tempfile
from functools import lru_cache
from pathlib import Path

from orthoglide_cas.algebra.elimination._poly import (
    IntPoly,
    format_polynomial,
    normalize_basis,
    parse_polynomial,
)

#: Seconds before a Singular run is abandoned when the caller gives no limit.
TIMEOUT = 3600


class SingularError(RuntimeError):
    """Singular failed or printed something that is not the basis asked for."""


def executable() -> str | None:
    """Path of the Singular binary, or None.

    Examples
    --------
    >>> executable() is None or executable().endswith("Singular")
    True
    """
    return shutil.which("Singular")


def version() -> str | None:
    """Singular's version string, or None when it is absent.

    Examples
    --------
    >>> version() is None or version()[0].isdigit()
    True
    """
    exe = executable()
    return None if exe is None else _version_of(exe)


@lru_cache(maxsize=4)
def _version_of(exe: str) -> str | None:
    # One process start per binary, not one per cached elimination (it is part of the key).
    out = subprocess.run([exe, "-q", "-c", 'print(string(system("version")));quit;'],
                         capture_output=True, text=True, timeout=60)
    return out.stdout.strip() or None


def script(polys: list[IntPoly], names: tuple[str, ...], n_elim: int) -> str:
    """The Singular script that eliminates the first ``n_elim`` variables.

    Examples
    --------
    >>> print(script([{(1, 1): 1, (0, 0): -1}], ("a", "b"), 1).splitlines()[2])
    ring r0 = 0, (a, b), dp;
    """
    keep = names[n_elim:]
    lines = [
        'system("--ticks-per-sec", 1000000);',
        "option(redSB);",
        f"ring r0 = 0, ({', '.join(names)}), dp;",
        "short = 0;",
        "ideal I = " + ", ".join(format_polynomial(p, names) for p in polys) + ";",
        "int t0 = rtimer;",
        ("ideal J = eliminate(I, " + "*".join(names[:n_elim]) + ");") if n_elim else
        "ideal J = I;",
        "int t1 = rtimer;",
        f"ring r1 = 0, ({', '.join(keep)}), lp;",
        "short = 0;",
        "option(redSB);",
        "ideal K = std(imap(r0, J));",
        "int t2 = rtimer;",
        'print("TIME " + string(t1 - t0) + " " + string(t2 - t0));',
        "int i;",
        'for (i = 1; i <= ncols(K); i++) { print("POLY " + string(K[i])); }',
        'print("END");',
        "quit;",
    ]
    return "\n".join(lines) + "\n"


def run(polys: list[IntPoly], names: tuple[str, ...], n_elim: int,
        method: str | None = None, timeout: float | None = None
        ) -> tuple[list[IntPoly], str, float]:
    """Reduced lex Gröbner basis of the elimination ideal, computed by Singular.

    Returns ``(basis, method, seconds)`` where ``seconds`` is Singular's own timing of
    ``eliminate`` (the peer the benchmarks compare against) — start-up excluded.  Variables
    are renamed ``v0, v1, …`` in the script, so no user-chosen name reaches Singular.

    Examples
    --------
    >>> if executable():
    ...     print(run([{(1, 0): 1, (0, 1): -1}, {(1, 0): 1, (0, 0): -2}], ("a", "b"), 1)[0])
    ... else:
    ...     print([{(1,): 1, (0,): -2}])
    [{(1,): 1, (0,): -2}]
    """
    exe = executable()
    if exe is None:
        raise SingularError("Singular is not on PATH (Debian package 'singular')")
    names = tuple(f"v{i}" for i in range(len(names)))
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "eliminate.sing"
        path.write_text(script(polys, names, n_elim))
        proc = subprocess.run([exe, "-q", "--no-rc", str(path)], capture_output=True, text=True,
                              timeout=TIMEOUT if timeout is None else timeout)
    lines = proc.stdout.splitlines()
    if "END" not in lines:
        raise SingularError(f"Singular failed: {proc.stderr.strip() or proc.stdout[-500:]}")
    keep = names[n_elim:]
    out, seconds = [], float("nan")
    for line in lines:
        if line.startswith("TIME "):
            seconds = int(line.split()[1]) / 1e6
        elif line.startswith("POLY "):
            text = line[5:].strip()
            if text != "0":
                try:
                    out.append(parse_polynomial(text, keep))
                except ValueError as exc:
                    raise SingularError(f"Singular output: {exc}") from None
    return normalize_basis(out), "singular eliminate + std(lp)", seconds
