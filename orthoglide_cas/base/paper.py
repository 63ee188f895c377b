"""The paper's constants and published tables, as data, for comparison.

Source: *Influence of the trajectory planning on the accuracy of the Orthoglide 5-axis*.
Numbers are kept as the strings the paper prints, so the printed precision is known.

How a Table 2 entry is compared
-------------------------------
Table 2 pads every entry to two decimals, but its text quotes the same values with one
("3.0 mm", "1.20 mm", "0.88 mm"): an entry whose second decimal is a **padding zero**
(``1.70``) carries one significant decimal, one with a non-zero second decimal (``0.26``)
carries two (:func:`table2_decimals`).  The rule is then exact: a reproduced value agrees with
an entry when **it rounds to the entry at the entry's significant decimals** — ``1.654``
agrees with ``1.70`` (1.7), ``1.75`` does not (1.8), ``0.2636`` agrees with ``0.26``
(:func:`check_entry`).  A certified bracket agrees when both of its ends round to the entry;
when they round to different values the bracket *straddles* a rounding boundary and the
comparison is undecided at that width.

Rounding is exact (the float's binary value, via :class:`fractions.Fraction`) and **half to
even**: it is what Python's ``round`` and ``format`` do, so the rounded value a table shows
(``f"{x:.1f}"``) is literally the one compared; the paper does not say how it rounded
(MATLAB's ``round`` goes half away from zero), so a value exactly at a half is flagged
(:attr:`EntryCheck.tie`) rather than silently decided.

Examples
--------
>>> TABLE2["T5"]["y"]
('3.20', '1.20')
>>> table2_decimals("1.70"), table2_decimals("0.26")
(1, 2)
>>> check_entry(1.654, "1.70").verdict, check_entry(1.75, "1.70").verdict
('yes', 'no')
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from decimal import Decimal
from fractions import Fraction

__all__ = ["LEG_LENGTH", "K", "TABLE1", "TABLE2", "table2_tolerance", "table2_value",
           "table2_decimals", "round_half_even", "EntryCheck", "check_entry"]

#: Leg length, mm (Eq. 1).
LEG_LENGTH = 310
#: Error-model constants of Eq. 13, exact.
K = (Fraction(4, 100000), Fraction(5, 10000000), Fraction(24, 100000000))

#: Table 2: (max, avg) per trajectory and axis, in mm, as printed.
TABLE2: dict[str, dict[str, tuple[str, str]]] = {
    "T1": {"x": ("1.70", "0.60"), "y": ("1.80", "0.50"), "z": ("1.10", "0.30")},
    "T2": {"x": ("1.50", "0.50"), "y": ("1.60", "0.50"), "z": ("0.90", "0.26")},
    "T3": {"x": ("1.30", "0.40"), "y": ("1.20", "0.40"), "z": ("0.20", "0.08")},
    "T4": {"x": ("1.80", "0.70"), "y": ("1.50", "0.70"), "z": ("1.20", "0.47")},
    "T5": {"x": ("3.00", "1.20"), "y": ("3.20", "1.20"), "z": ("2.50", "0.88")},
}

#: Table 1: measured joint errors (min, max, mean absolute), µm, as printed.
TABLE1: dict[str, dict[str, tuple[str, str, str]]] = {
    "T1": {"rho1": ("-280.6", "584.8", "125.8"), "rho2": ("-639.1", "784.0", "212.1"),
           "rho3": ("-401.4", "558.0", "151.0")},
    "T2": {"rho1": ("-312.7", "626.6", "130.6"), "rho2": ("-665.2", "777.7", "220.2"),
           "rho3": ("-424.5", "529.3", "159.5")},
    "T3": {"rho1": ("-272.4", "663.9", "149.0"), "rho2": ("-615.1", "666.1", "204.2"),
           "rho3": ("-020.2", "020.2", "011.5")},
    "T4": {"rho1": ("-312.6", "685.9", "161.2"), "rho2": ("-636.7", "566.6", "135.8"),
           "rho3": ("-572.9", "410.1", "167.0")},
    "T5": {"rho1": ("-314.5", "697.0", "171.2"), "rho2": ("-630.9", "565.0", "138.6"),
           "rho3": ("-565.5", "427.2", "167.7")},
}


def table2_value(printed: str) -> float:
    """The number a printed entry stands for.

    Parameters
    ----------
    printed : str
        A Table 2 entry as printed (``"1.70"``).

    Returns
    -------
    float
        Its value, mm (Table 2's convention).

    Examples
    --------
    >>> table2_value("0.08")
    0.08
    """
    return float(printed)


def table2_tolerance(printed: str) -> float:
    """A closeness tolerance, not the comparison rule: half a unit of the last significant
    decimal plus 20 %.

    ``"1.70"`` → 0.06 mm, ``"0.26"`` → 0.006 mm.  Cross-checks between two routes of the
    package that should both land on the paper's value use it; it accepts 1.75 against
    ``"1.70"``, which rounds to 1.8, so the report compares by :func:`check_entry` instead.

    Parameters
    ----------
    printed : str
        A Table 2 entry as printed (``"1.70"``).

    Returns
    -------
    float
        The tolerance, mm (Table 2's convention).

    Examples
    --------
    >>> table2_tolerance("3.00")
    0.06
    """
    return round(0.6 * 10.0 ** -table2_decimals(printed), 12)


def table2_decimals(printed: str) -> int:
    """Significant decimals of a printed entry: a padding zero in the second decimal is not.

    Parameters
    ----------
    printed : str
        A Table 2 entry as printed (``"1.70"``).

    Returns
    -------
    int
        The number of significant decimals.

    Examples
    --------
    >>> [table2_decimals(p) for p in ("1.70", "3.00", "0.26", "0.08", "12")]
    [1, 1, 2, 2, 0]
    """
    digits = printed.split(".")[1] if "." in printed else ""
    n = len(digits)
    while n > 1 and digits[n - 1] == "0":
        n -= 1
    return n


def _exact(value) -> Fraction:
    if isinstance(value, float) and not math.isfinite(value):
        raise ValueError(f"cannot round {value}")
    return Fraction(value)  # a float's exact binary value; str and Decimal exactly as written


def round_half_even(value, decimals: int) -> Decimal:
    """``value`` rounded to ``decimals`` decimals, exactly, ties to even.

    ``value`` may be a float (its exact binary value is rounded: ``1.65`` is stored as
    1.6499999999999999…), an int, a :class:`~fractions.Fraction`, a
    :class:`~decimal.Decimal` or a decimal string (``"1.65"``, an exact tie).

    Parameters
    ----------
    value : float, int, Fraction, Decimal or str
        The number, read exactly.
    decimals : int
        Decimals to keep.

    Returns
    -------
    Decimal
        The rounded value, with ``decimals`` decimals.

    Examples
    --------
    >>> round_half_even(0.5495, 1), round_half_even(1.75, 1), round_half_even(1.65, 1)
    (Decimal('0.5'), Decimal('1.8'), Decimal('1.6'))
    >>> round_half_even("1.65", 1), round_half_even("1.55", 1)  # exact ties: to even
    (Decimal('1.6'), Decimal('1.6'))
    """
    q = _exact(value) * 10**decimals
    n = math.floor(q)
    rest = q - n
    if rest > Fraction(1, 2) or (rest == Fraction(1, 2) and n % 2):
        n += 1
    return Decimal(n).scaleb(-decimals)


def _is_tie(value, decimals: int) -> bool:
    q = _exact(value) * 10**decimals
    return q - math.floor(q) == Fraction(1, 2)


@dataclass(frozen=True)
class EntryCheck:
    """A reproduced value (or certified bracket) against one printed entry.

    ``rounded`` holds the value rounded to the entry's ``decimals`` (one element), or both
    ends of a bracket (two); ``verdict`` is ``"yes"`` when every element equals the entry,
    ``"straddles"`` when a bracket's ends round to different values with the entry among
    them (undecided at that width), else ``"no"``; ``tie`` says a value (an end) lies
    exactly at a half, where the rounding convention decides.
    """

    printed: str
    decimals: int
    rounded: tuple
    verdict: str
    tie: bool

    @property
    def agrees(self) -> bool:
        return self.verdict == "yes"

    def rounded_text(self) -> str:
        """The rounded value(s) as text: ``"1.7"``, or ``"0.88…0.89"`` for a bracket that
        straddles.

        Examples
        --------
        >>> check_entry((0.88495, 0.88503), "0.88").rounded_text()
        '0.88…0.89'
        """
        values = sorted(set(self.rounded))
        return "…".join(str(v) for v in values)


def check_entry(value, printed: str) -> EntryCheck:
    """Does ``value`` round to the printed entry at its significant decimals?

    Parameters
    ----------
    value : number or (lower, upper)
        A reproduced value, or a certified bracket (both ends are rounded).
    printed : str
        The entry as printed (``"1.70"``, ``"0.26"``).

    Returns
    -------
    EntryCheck
        The entry's significant ``decimals``, the ``rounded`` value(s), the ``verdict``
        (``yes``, ``no``, ``straddles``) and ``tie``.

    Examples
    --------
    >>> check_entry(1.74, "1.70").verdict, check_entry(1.75, "1.70").verdict
    ('yes', 'no')
    >>> c = check_entry(0.5495, "0.50")  # padded: compared at one decimal
    >>> c.rounded_text(), c.verdict
    ('0.5', 'yes')
    >>> check_entry(0.5495, "0.55").verdict  # two decimals: 0.5495 → 0.55
    'yes'
    >>> check_entry("0.25", "0.20")  # an exact tie: half-even gives 0.2, flagged
    EntryCheck(printed='0.20', decimals=1, rounded=(Decimal('0.2'),), verdict='yes', tie=True)
    >>> check_entry((0.8849887, 0.8849895), "0.88").verdict
    'yes'
    >>> check_entry((0.88495, 0.88503), "0.88").verdict
    'straddles'
    """
    decimals = table2_decimals(printed)
    ends = tuple(value) if isinstance(value, tuple | list) else (value,)
    if len(ends) not in (1, 2):
        raise ValueError(f"a value or a (lower, upper) bracket, got {value!r}")
    if len(ends) == 2 and _exact(ends[0]) > _exact(ends[1]):
        raise ValueError(f"bracket with lower > upper: {value!r}")
    entry = round_half_even(printed, decimals)
    rounded = tuple(round_half_even(v, decimals) for v in ends)
    if all(r == entry for r in rounded):
        verdict = "yes"
    elif rounded[0] <= entry <= rounded[-1] and len(set(rounded)) > 1:
        verdict = "straddles"
    else:
        verdict = "no"
    return EntryCheck(printed, decimals, rounded, verdict,
                      any(_is_tie(v, decimals) for v in ends))
