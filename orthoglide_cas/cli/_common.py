"""What every subcommand shares: the parser class, the argument types, the JSON writer and the
one-line error texts.

Bad input — a non-number, a count outside its range — is refused by these argument types with
:class:`argparse.ArgumentTypeError`, which :class:`Parser` prints as one line on stderr with exit
status 2.
"""

from __future__ import annotations

import argparse
import math
import re
from fractions import Fraction

from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.base.jsonio import dump_json
from orthoglide_cas.base.limits import MAX_SAMPLES
from orthoglide_cas.base.paper import LEG_LENGTH

__all__ = ["Parser", "number", "positive_int", "count_in", "sample_count", "dump_json",
           "working_mode", "PAPER_CONVENTION_HELP", "DEFAULT_LENGTH", "os_reason", "one_line",
           "library_robot"]

PAPER_CONVENTION_HELP = (
    "Errors are reported in the paper's Table 2 convention: 1e3 x the output of Eq. 15 with the "
    "k's as printed applied to joint rates in mm/s and mm/s^2, labelled mm."
)

#: ``eliminate --l``'s default: the prototype's leg length
#: (:data:`orthoglide_cas.base.paper.LEG_LENGTH`).
DEFAULT_LENGTH = Fraction(LEG_LENGTH)

#: What argparse must take for a value rather than an option: its own pattern
#: (``-\d+$|-\d*\.\d+$``) misses exponents (``-1e1``, ``-8e1``), ``-1.`` and ``-inf``/``-nan``
#: (the last two then reach :func:`number`, which names them as not finite), and working modes
#: that start with a minus (``--mode -+-``).
_NEGATIVE_NUMBER = re.compile(r"^-(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?$|^-(?:inf|infinity|nan)$"
                              r"|^-[+-]{2}$", re.IGNORECASE)


class Parser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are one line on stderr and exit status 2, and which reads
    ``-1e1`` as a number, not as an unknown option."""

    def __init__(self, *args, **kwargs) -> None:
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = _NEGATIVE_NUMBER

    def error(self, message: str):  # noqa: D401 - argparse API
        self.exit(2, f"{self.prog}: error: {message}\n")


def number(text: str) -> float:
    """A finite float from the command line.

    Parameters
    ----------
    text : str
        The command-line word.

    Returns
    -------
    float
        The value, finite.

    Examples
    --------
    >>> number("1.5")
    1.5
    >>> number("nan")
    Traceback (most recent call last):
    ...
    argparse.ArgumentTypeError: not a finite number: 'nan'
    """
    from orthoglide_cas.base.numbers import is_decimal_text

    if not is_decimal_text(text) and text.strip().lstrip("+-").lower() not in (
            "nan", "inf", "infinity"):  # ASCII digits only, the one rule (numbers.py)
        raise argparse.ArgumentTypeError(f"not a number: {text!r}")
    value = float(text)
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"not a finite number: {text!r}")
    return value


def positive_int(text: str) -> int:
    """A positive integer from the command line.

    Parameters
    ----------
    text : str
        The command-line word.

    Returns
    -------
    int
        The value, at least 1.

    Examples
    --------
    >>> positive_int("3")
    3
    """
    return _integer_at_least(text, 1, "must be a positive integer, got {}")


def sample_count(text: str) -> int:
    """A number of samples (an integer in [2, :data:`~orthoglide_cas.base.limits.MAX_SAMPLES`]).

    Parameters
    ----------
    text : str
        The command-line word.

    Returns
    -------
    int
        The number of samples.

    Examples
    --------
    >>> sample_count("1")
    Traceback (most recent call last):
    ...
    argparse.ArgumentTypeError: need at least 2 samples, got 1
    >>> sample_count("100000000000")
    Traceback (most recent call last):
    ...
    argparse.ArgumentTypeError: at most 1000000 samples (memory budget of 1 GiB, ~1 KiB a
    sample), got 100000000000
    """
    value = _integer_at_least(text, 2, "need at least 2 samples, got {}")
    if value > MAX_SAMPLES:
        raise argparse.ArgumentTypeError(f"at most {MAX_SAMPLES} samples (memory budget of 1 "
                                         f"GiB, ~1 KiB a sample), got {value}")
    return value


def count_in(minimum: int, maximum: int, what: str = "value"):
    """An argparse type: an integer in ``[minimum, maximum]``, the limit named when refused.

    Parameters
    ----------
    minimum, maximum : int
        The inclusive range.
    what : str, optional
        What is counted, for the error message.

    Returns
    -------
    callable
        ``str → int``, raising :class:`argparse.ArgumentTypeError` outside the range.

    Examples
    --------
    >>> count_in(1, 64, "workers")("65")
    Traceback (most recent call last):
    ...
    argparse.ArgumentTypeError: workers must be at most 64, got 65
    """
    def convert(text: str) -> int:
        value = _integer_at_least(text, minimum, f"{what} must be at least {minimum}, got {{}}")
        if value > maximum:
            raise argparse.ArgumentTypeError(f"{what} must be at most {maximum}, got {value}")
        return value

    convert.__name__ = what.replace(" ", "_")
    return convert


def _integer_at_least(text: str, minimum: int, message: str) -> int:
    stripped = text.strip()
    if not re.fullmatch(r"[+-]?[0-9]+", stripped):  # ASCII digits only
        raise argparse.ArgumentTypeError(f"not an integer: {text!r:.40}")
    if len(stripped) > 30:
        raise argparse.ArgumentTypeError(f"an integer of {len(stripped)} digits is too large")
    value = int(stripped)
    if value < minimum:
        raise argparse.ArgumentTypeError(message.format(value))
    return value


def working_mode(text: str) -> str:
    """A working mode such as ``+-+`` from the command line (checked, returned as given).

    Three signs for the Orthoglide; with ``--robot``, one sign per joint (the count is checked
    against the mechanism when it is known).

    Parameters
    ----------
    text : str
        The command-line word.

    Returns
    -------
    str
        ``text``, unchanged.

    Examples
    --------
    >>> working_mode("+-+"), working_mode("+-")
    ('+-+', '+-')
    """
    from orthoglide_cas.kinematics import parse_mode

    if isinstance(text, str) and 1 <= len(text) <= 12 and set(text) <= {"+", "-"}:
        return text
    try:
        parse_mode(text)
    except InputError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None
    return text


def library_robot(mech):
    """What the library is given for a ``--robot`` selection: the mechanism itself, the
    built-in Orthoglide (:data:`orthoglide_cas.mechanisms.ORTHOGLIDE`) without ``--robot``.

    The commands take it, with the view they show it in, from
    :func:`orthoglide_cas.cli.robot.select`; the library routes the Orthoglide through its
    closed forms (:func:`orthoglide_cas.mechanisms.orthoglide.resolve`).

    Parameters
    ----------
    mech : Mechanism or None
        The ``--robot`` mechanism (:func:`orthoglide_cas.cli.robot.selected_mechanism`);
        None without ``--robot``.

    Returns
    -------
    Mechanism
        The ``robot`` argument of the library's functions.

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import LINEAR_DELTA
    >>> library_robot(None).name, library_robot(LINEAR_DELTA).name
    ('orthoglide', 'linear_delta')
    """
    from orthoglide_cas.mechanisms import ORTHOGLIDE

    return mech or ORTHOGLIDE


def os_reason(exc: OSError) -> str:
    """The reason of an :class:`OSError`, with the file it names.

    Parameters
    ----------
    exc : OSError
        The error.

    Returns
    -------
    str
        ``strerror (filename)``.

    Examples
    --------
    >>> os_reason(FileNotFoundError(2, "No such file or directory", "a.csv"))
    'No such file or directory (a.csv)'
    """
    where = f" ({exc.filename})" if getattr(exc, "filename", None) else ""
    return f"{exc.strerror or exc}{where}"


def one_line(exc: Exception) -> str:
    """An error message on one line (numpy prints arrays over several).

    Parameters
    ----------
    exc : Exception
        The error.

    Returns
    -------
    str
        Its text, every run of white space one blank.

    Examples
    --------
    >>> one_line(ValueError("a\\n   b"))
    'a b'
    """
    return " ".join(str(exc).split())
