"""The paper's constants and published tables, as data, for comparison.

Source: *Influence of the trajectory planning on the accuracy of the Orthoglide 5-axis*.
Numbers are kept as the strings the paper prints, so the printed precision is known.

Table 2's printed precision
---------------------------
Table 2 pads every entry to two decimals, but its text quotes the same values with one
("3.0 mm", "1.20 mm", "0.88 mm"): an entry whose second decimal is a padding zero
(``1.70``) carries one decimal of information, one with a non-zero second decimal (``0.26``)
carries two.  :func:`table2_tolerance` turns that into the ±0.06 mm / ±0.006 mm rule.

Examples
--------
>>> TABLE2["T5"]["y"]
('3.20', '1.20')
>>> table2_tolerance("0.26"), table2_tolerance("1.70")
(0.006, 0.06)
"""

from __future__ import annotations

from fractions import Fraction

__all__ = ["LEG_LENGTH", "K", "TABLE1", "TABLE2", "table2_tolerance", "table2_value"]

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

    Examples
    --------
    >>> table2_value("0.08")
    0.08
    """
    return float(printed)


def table2_tolerance(printed: str) -> float:
    """Half a unit of the last informative decimal, plus 20 % for the paper's own rounding.

    ``"1.70"`` → 0.06 mm (one informative decimal), ``"0.26"`` → 0.006 mm (two).

    Examples
    --------
    >>> table2_tolerance("3.00")
    0.06
    """
    decimals = len(printed.split(".")[1]) if "." in printed else 0
    while decimals > 1 and printed.endswith("0"):
        printed = printed[:-1]
        decimals -= 1
    return round(0.6 * 10.0**-decimals, 12)
