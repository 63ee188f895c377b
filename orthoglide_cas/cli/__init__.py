"""Command line: ``orthoglide-cas SUBCOMMAND ...`` (also ``python -m orthoglide_cas``).

Bad input — a non-number, a point outside the workspace, a trajectory through a singularity —
prints one line on stderr naming the problem and exits with status 2; never a traceback.

Each subcommand is a module of this package with a ``register(subparsers)`` function that adds
its parsers with ``func=`` handlers returning an exit status; :data:`EXTENSIONS` lists them in
the order the parsers are added.  The helpers they share (argument types, the parser class,
the JSON writer) are in :mod:`orthoglide_cas.cli._common`; the ``--robot`` options in
:mod:`orthoglide_cas.cli.robot`.  A subcommand module parses arguments, calls the library,
formats and prints.
"""

from __future__ import annotations

import argparse
import sys
from types import ModuleType

from orthoglide_cas.base.exceptions import InputError, OrthoglideError  # noqa: F401 - as before
from orthoglide_cas.base.limits import MAX_SAMPLES  # noqa: F401 - importable from here as before
from orthoglide_cas.base.version import __version__
from orthoglide_cas.cli import (
    certify,
    cuspidal,
    design,
    eliminate,
    errors,
    export,
    kinematics,
    reproduce,
    robot,
    sections,
)
from orthoglide_cas.cli._common import (
    PAPER_CONVENTION_HELP,
    Parser,
    count_in,
    dump_json,
    number,
    one_line,
    os_reason,
    positive_int,
    sample_count,
    working_mode,
)

__all__ = ["main", "build_parser", "number", "positive_int", "count_in", "sample_count",
           "dump_json", "working_mode", "EXTENSIONS", "PAPER_CONVENTION_HELP"]

#: The subcommand modules, in the order their parsers are added (``--help`` lists them so).
EXTENSIONS: tuple[ModuleType, ...] = (reproduce, errors, kinematics, design, export, eliminate,
                                      certify, robot, sections, cuspidal)


def build_parser() -> argparse.ArgumentParser:
    """The full argument parser, every subcommand included.

    Returns
    -------
    argparse.ArgumentParser
        ``orthoglide-cas`` with every subcommand.

    Examples
    --------
    >>> build_parser().parse_args(["ikp", "0", "0", "0"]).mode is None
    True
    """
    parser = Parser(prog="orthoglide-cas",
                    description="Exact, certified and fast accuracy analysis of the Orthoglide.",
                    epilog=PAPER_CONVENTION_HELP)
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=Parser)
    for module in EXTENSIONS:
        module.register(sub)
    for name in eliminate.ENGINE_COMMANDS:  # every command that can run an engine has a limit
        if name in sub.choices:
            eliminate.add_timeout_argument(sub.choices[name])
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
    from orthoglide_cas.algebra.elimination import (
        EliminationTimeout,
        EngineError,
        time_limit,
    )

    try:
        with time_limit(getattr(args, "timeout", None), alarm=True):
            return int(args.func(args) or 0)
    except EliminationTimeout as exc:  # --timeout: one line naming the limit, exit 3
        print(f"orthoglide-cas {args.command}: {one_line(exc)} (--timeout)", file=sys.stderr)
        return 3
    except EngineError as exc:
        print(f"orthoglide-cas {args.command}: engine error: {one_line(exc)}",
              file=sys.stderr)
        return 2
    except OrthoglideError as exc:
        print(f"orthoglide-cas {args.command}: error: {one_line(exc)}", file=sys.stderr)
        return 2
    except BrokenPipeError:
        return 0
    except OSError as exc:  # a path the user gave cannot be read or written
        print(f"orthoglide-cas {args.command}: error: {os_reason(exc)}", file=sys.stderr)
        return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
