"""Claims and results: :class:`Claim`, :class:`TrajectoryCertificate`, and how t-ranges read.

The bottom layer of :mod:`orthoglide_cas.certify`: every other part returns these.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

#: Default relative width of the certified extrema and means.
DEFAULT_WIDTH = 1e-6
#: Smallest relative width accepted: ball arithmetic at double-like working precision reaches
#: it on the paper's circles (T3 at 1e-12: ~30 s), a narrower one would only exhaust the nodes.
MIN_WIDTH = 1e-12
STATUSES = ("proved", "disproved", "undecided")


def check_width(width, name: str = "width") -> float:
    """A relative enclosure width: a finite real number in [:data:`MIN_WIDTH`, 1).

    Examples
    --------
    >>> check_width(1e-6)
    1e-06
    >>> check_width(1e-320)
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.exceptions.InputError: width must be at least 1e-12, got 1e-320
    """
    from orthoglide_cas.base.exceptions import InputError
    from orthoglide_cas.base.numbers import finite_float

    value = finite_float(width, name, minimum=MIN_WIDTH)
    if not value < 1.0:
        raise InputError(f"{name} must be less than 1, got {value:g}")
    return value



@dataclass
class Claim:
    """One statement and its status (``proved``, ``disproved`` or ``undecided``).

    ``detail`` says why, naming the interval or t-range responsible; ``data`` holds
    JSON-able numbers (bounds, t-ranges).

    Examples
    --------
    >>> c = Claim("workspace", "the path stays inside the workspace", "proved", "margin 1")
    >>> c.as_dict()["status"]
    'proved'
    """

    claim: str
    statement: str
    status: str
    detail: str = ""
    data: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        if self.status not in STATUSES:
            raise ValueError(f"status must be one of {STATUSES}, got {self.status!r}")

    @property
    def proved(self) -> bool:
        return self.status == "proved"

    def as_dict(self) -> dict:
        return {"claim": self.claim, "status": self.status, "statement": self.statement,
                "detail": self.detail, **self.data}

    def line(self) -> str:
        """One line of text for the CLI.

        Examples
        --------
        >>> Claim("x", "a statement", "undecided", "why").line()
        '[undecided] x: a statement -- why'
        """
        return f"[{self.status}] {self.claim}: {self.statement}" + (
            f" -- {self.detail}" if self.detail else "")


@dataclass
class TrajectoryCertificate:
    """All claims about one trajectory.

    Examples
    --------
    >>> cert = TrajectoryCertificate("demo", 1e-6, [Claim("a", "s", "proved")], 0.1)
    >>> cert.all_proved, cert.exit_status
    (True, 0)
    """

    label: str
    width: float
    claims: list[Claim]
    elapsed_s: float = 0.0
    inputs: dict = field(default_factory=dict)

    @property
    def all_proved(self) -> bool:
        return all(c.proved for c in self.claims)

    @property
    def exit_status(self) -> int:
        return 0 if self.all_proved else 1

    def claim(self, name: str) -> Claim:
        for c in self.claims:
            if c.claim == name:
                return c
        raise KeyError(name)

    def as_dict(self) -> dict:
        return {"trajectory": self.label, "width": self.width, "inputs": self.inputs,
                "all_proved": self.all_proved, "elapsed_s": round(self.elapsed_s, 4),
                "claims": [c.as_dict() for c in self.claims]}


def _fmt_t(a: float, b: float | None = None) -> str:
    if b is None or a == b:
        return f"t = {a:.9g} s"
    digits = 9 if b - a > 1e-8 * max(1.0, abs(a)) else 16
    return f"t in [{a:.{digits}g}, {b:.{digits}g}] s"


def _merge(ranges: list[tuple[float, float]]) -> list[tuple[float, float]]:
    out: list[list[float]] = []
    for a, b in sorted(ranges):
        if out and a <= out[-1][1]:
            out[-1][1] = max(out[-1][1], b)
        else:
            out.append([a, b])
    return [(a, b) for a, b in out]


def _sample_claim(name: str, statement: str, status, t, extra=None) -> Claim:
    status = np.asarray(status, dtype=str)
    data = {"samples": int(status.size),
            "proved": int(np.sum(status == "proved")),
            "disproved": int(np.sum(status == "disproved")),
            "undecided": int(np.sum(status == "undecided"))}
    data.update(extra or {})
    if data["disproved"]:
        idx = int(np.flatnonzero(status == "disproved")[0])
        return Claim(name, statement, "disproved",
                     f"{data['disproved']} of {data['samples']} samples disproved, first at "
                     f"{_fmt_t(float(t[idx]))}", {**data, "t_range": [float(t[idx])] * 2})
    if data["undecided"]:
        idx = int(np.flatnonzero(status == "undecided")[0])
        return Claim(name, statement, "undecided",
                     f"{data['undecided']} of {data['samples']} samples undecided, first at "
                     f"{_fmt_t(float(t[idx]))}", {**data, "t_range": [float(t[idx])] * 2})
    return Claim(name, statement, "proved", f"all {data['samples']} samples", data)
