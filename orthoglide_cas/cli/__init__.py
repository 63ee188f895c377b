"""Command line: ``orthoglide-cas SUBCOMMAND ...`` (also ``python -m orthoglide_cas``).

Bad input — a non-number, a point outside the workspace, a trajectory through a singularity —
prints one line on stderr naming the problem and exits with status 2; never a traceback.

Other modules add subcommands by appending ``"module:function"`` to :data:`EXTENSIONS`; the
function receives the ``subparsers`` object and registers its parsers with ``func=`` handlers
that return an exit status.
"""

from __future__ import annotations

import argparse
import importlib
import math
import re
import sys

import numpy as np

from orthoglide_cas.base.exceptions import InputError, OrthoglideError
from orthoglide_cas.base.jsonio import dump_json  # noqa: F401 - the commands import it from here
from orthoglide_cas.base.limits import MAX_SAMPLES
from orthoglide_cas.base.version import __version__

__all__ = ["main", "build_parser", "number", "positive_int", "count_in", "sample_count",
           "dump_json", "working_mode", "EXTENSIONS"]

#: ``"module:function"`` entries that register further subcommands.
EXTENSIONS: list[str] = ["orthoglide_cas.cli.design:register",
                         "orthoglide_cas.cli.export:register",
                         "orthoglide_cas.cli.eliminate:register",
                         "orthoglide_cas.cli.certify:register",
                         "orthoglide_cas.cli.robot:register",
                         "orthoglide_cas.cli.sections:register",
                         "orthoglide_cas.cli.cuspidal:register"]

PAPER_CONVENTION_HELP = (
    "Errors are reported in the paper's Table 2 convention: 1e3 x the output of Eq. 15 with the "
    "k's as printed applied to joint rates in mm/s and mm/s^2, labelled mm."
)


#: What argparse must take for a value rather than an option: its own pattern
#: (``-\d+$|-\d*\.\d+$``) misses exponents (``-1e1``, ``-8e1``), ``-1.`` and ``-inf``/``-nan``
#: (the last two then reach :func:`number`, which names them as not finite), and working modes
#: that start with a minus (``--mode -+-``).
_NEGATIVE_NUMBER = re.compile(r"^-(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?$|^-(?:inf|infinity|nan)$"
                              r"|^-[+-]{2}$", re.IGNORECASE)


class _Parser(argparse.ArgumentParser):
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


def _cmd_reproduce(args) -> int:
    from orthoglide_cas.report import reproduce

    try:
        reproduce(args.out, samples=args.samples, argv=["orthoglide-cas", *sys.argv[1:]],
                  options={"figure_format": args.figure_format})
    except OSError as exc:
        raise InputError(f"cannot write into {args.out!r}: {_os_reason(exc)}") from None
    return 0


def _os_reason(exc: OSError) -> str:
    where = f" ({exc.filename})" if getattr(exc, "filename", None) else ""
    return f"{exc.strerror or exc}{where}"


def _cmd_errors(args) -> int:
    from orthoglide_cas.cli.robot import robot_circle, selected_mechanism
    from orthoglide_cas.errors import ErrorModel, trajectory_errors
    from orthoglide_cas.path.trajectory import joint_motion

    mech = selected_mechanism(args)  # None: the Orthoglide, exactly as before
    circle, robot, mode = robot_circle(args, mech)
    model = ErrorModel(*args.k)
    motion = joint_motion(circle, samples=args.samples, mode=mode, robot=robot)
    res = trajectory_errors(motion, model)
    if args.json:
        out = res.as_dict()
        if mech is not None:  # keys and units from the mechanism's variables
            from orthoglide_cas.cli.robot import errors_json

            out = errors_json(mech, motion, res)
        print(dump_json(out))
        return 0
    axes = "xyz" if mech is None else res.axes
    unit = "mm" if mech is None else "units"
    print(f"{circle.label}, {args.samples} samples, mode {mode if mech is None else motion.mode}"
          + ("" if mech is None else f", {mech.name}"))
    print(PAPER_CONVENTION_HELP)
    width, col = max(4, *(len(a) for a in axes)), 10 if mech is None else 12
    print(f"{'axis':>{width}} {f'max ({unit})':>{col}} {f'mean ({unit})':>{col}} "
          f"{'worst-case max':>15}")
    for i, axis in enumerate(axes):
        print(f"{axis:>{width}} {res.max_mm[i]:{col}.4f} {res.mean_mm[i]:{col}.4f} "
              f"{res.worst_case.max_abs[i]:15.4f}")
    if mech is not None:
        from orthoglide_cas.mechanism.angles import angle_indices

        turned = set(angle_indices(mech))
        units = "; ".join(f"{a} in {'rad' if k in turned else 'mm'}"
                          for k, a in enumerate(axes))
        print(f"(each coordinate in its own unit, 1e3 x Eq. 15: {units})")
    lim = res.limits
    if mech is not None and hasattr(lim, "lines"):  # a mechanism's own declared limits
        print("\n".join(lim.lines()))
        return 0
    names = [f"joint {i + 1}" for i in range(len(lim.peak_velocity))] if mech is None else \
        [s.name for s in mech.joints]
    for i, name in enumerate(names):
        print(f"{name}: peak |rho'| = {lim.peak_velocity[i]:8.2f} mm/s "
              f"(limit {lim.max_velocity:g}), peak |rho''| = {lim.peak_acceleration[i]:9.2f} "
              f"mm/s^2 (limit {lim.max_acceleration:g})")
    # a number compared at the samples, not a proof for all t (docs/guarantees.md)
    print(f"actuator limits respected at all {len(motion.t)} samples" if lim.ok
          else "ACTUATOR LIMITS EXCEEDED")
    return 0


def _cmd_ikp(args) -> int:
    from orthoglide_cas.cli.robot import robot_command

    status = robot_command(args, "ikp")  # --robot; None: the Orthoglide's path below
    if status is not None:
        return status
    from orthoglide_cas.kinematics import WORKING_MODES, ikp, mode_string

    X = np.array([args.x, args.y, args.z])
    modes = [args.mode] if args.mode else [mode_string(m) for m in WORKING_MODES]
    sols = {m: ikp(X, m).tolist() for m in modes}
    if args.json:
        print(dump_json({"X": X.tolist(), "solutions": sols, "default_mode": "+++"}))
        return 0
    for m, rho in sols.items():
        mark = "  (default)" if m == "+++" else ""
        print(f"{m}  rho = [{rho[0]:.9g}, {rho[1]:.9g}, {rho[2]:.9g}]{mark}")
    return 0


def _cmd_dkp(args) -> int:
    from orthoglide_cas.cli.robot import robot_command

    status = robot_command(args, "dkp")  # --robot; None: the Orthoglide's path below
    if status is not None:
        return status
    from orthoglide_cas.kinematics import DEFAULT_ASSEMBLY, dkp_all

    rho = np.array([args.rho1, args.rho2, args.rho3])
    sols = {a: X.tolist() for a, X in dkp_all(rho).items()}
    if args.json:
        print(dump_json({
            "rho": rho.tolist(),
            "solutions": [{"assembly": a, "sign_det_A": a, "X": X,
                           "default": a == DEFAULT_ASSEMBLY} for a, X in sols.items()],
        }))
        return 0
    for a, X in sols.items():
        mark = "  (default)" if a == DEFAULT_ASSEMBLY else ""
        print(f"det(A) {'<' if a < 0 else '>'} 0  X = [{X[0]:.9g}, {X[1]:.9g}, {X[2]:.9g}]{mark}")
    return 0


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


def build_parser() -> argparse.ArgumentParser:
    """The full argument parser, extensions included.

    Returns
    -------
    argparse.ArgumentParser
        ``orthoglide-cas`` with every subcommand.

    Examples
    --------
    >>> build_parser().parse_args(["ikp", "0", "0", "0"]).mode is None
    True
    """
    parser = _Parser(prog="orthoglide-cas",
                     description="Exact, certified and fast accuracy analysis of the Orthoglide.",
                     epilog=PAPER_CONVENTION_HELP)
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    p = sub.add_parser("reproduce", help="recompute the paper's results into a folder",
                       description="Table 2 for T1..T5 (and whatever later stages add). "
                       + PAPER_CONVENTION_HELP)
    p.add_argument("--out", default="results", help="output folder (default: results/)")
    p.add_argument("--samples", type=sample_count, default=2001,
                   help="uniform samples per trajectory (default 2001, converged)")
    p.add_argument("--figure-format", choices=("png", "svg", "pdf"), default="png",
                   help="file format of the figures in OUT/figures/ (default png)")
    p.set_defaults(func=_cmd_reproduce)

    p = sub.add_parser("errors", help="projected error statistics of any circle",
                       description=PAPER_CONVENTION_HELP)
    from orthoglide_cas.cli.robot import (
        CoordsFormatter,
        add_circle_arguments,
        add_coordinates,
        add_robot_arguments,
    )

    add_circle_arguments(p)
    p.add_argument("--k", nargs=3, type=number, default=(4e-5, 5e-7, 2.4e-7),
                   metavar=("K1", "K2", "K3"), help="error-model constants (default Eq. 13)")
    p.add_argument("--samples", type=sample_count, default=2001)
    p.add_argument("--mode", type=working_mode, default=None,
                   help="working mode (default +++, or the mechanism's home mode)")
    add_robot_arguments(p)
    p.add_argument("--json", action="store_true", help="one JSON object on stdout")
    p.set_defaults(func=_cmd_errors)

    p = sub.add_parser("ikp", help="inverse kinematics (all 8 working modes or one)",
                       formatter_class=CoordsFormatter)
    add_coordinates(p, ("x", "y", "z"), "pose coordinate")
    add_robot_arguments(p)
    p.add_argument("--mode", type=working_mode, default=None, help="one working mode, e.g. +-+")
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=_cmd_ikp)

    p = sub.add_parser("dkp", help="direct kinematics (both assembly modes)",
                       formatter_class=CoordsFormatter)
    add_coordinates(p, ("rho1", "rho2", "rho3"), "joint")
    add_robot_arguments(p)
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=_cmd_dkp)

    for entry in EXTENSIONS:
        module, func = entry.split(":")
        getattr(importlib.import_module(module), func)(sub)
    from orthoglide_cas.cli.eliminate import ENGINE_COMMANDS, add_timeout_argument

    for name in ENGINE_COMMANDS:  # every command that can run an engine has a time limit
        if name in sub.choices:
            add_timeout_argument(sub.choices[name])
    return parser


def main(argv: list[str] | None = None) -> int:
    """Entry point; returns the exit status.

    Parameters
    ----------
    argv : list of str, optional
        The arguments after the program name (default :data:`sys.argv`).

    Returns
    -------
    int
        The command's status (0 on success), 2 for bad input, an engine error or an
        unreadable path, 3 when ``--timeout`` is hit.

    Examples
    --------
    >>> main(["ikp", "0", "0", "0", "--mode", "+++"])
    +++  rho = [310, 310, 310]  (default)
    0
    """
    parser = build_parser()
    args = parser.parse_args(argv)
    from orthoglide_cas.algebra.elimination._process import (
        EliminationTimeout,
        EngineError,
        time_limit,
    )

    try:
        with time_limit(getattr(args, "timeout", None), alarm=True):
            return int(args.func(args) or 0)
    except EliminationTimeout as exc:  # --timeout: one line naming the limit, exit 3
        print(f"orthoglide-cas {args.command}: {_one_line(exc)} (--timeout)", file=sys.stderr)
        return 3
    except EngineError as exc:
        print(f"orthoglide-cas {args.command}: engine error: {_one_line(exc)}",
              file=sys.stderr)
        return 2
    except OrthoglideError as exc:
        print(f"orthoglide-cas {args.command}: error: {_one_line(exc)}", file=sys.stderr)
        return 2
    except BrokenPipeError:
        return 0
    except OSError as exc:  # a path the user gave cannot be read or written
        print(f"orthoglide-cas {args.command}: error: {_os_reason(exc)}", file=sys.stderr)
        return 2


def _one_line(exc: Exception) -> str:
    """An error message on one line (numpy prints arrays over several)."""
    return " ".join(str(exc).split())


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
