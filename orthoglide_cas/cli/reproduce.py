"""The ``reproduce`` subcommand: the paper's results recomputed into a folder
(:func:`orthoglide_cas.report.reproduce`)."""

from __future__ import annotations

import sys

from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.cli._common import PAPER_CONVENTION_HELP, os_reason, sample_count

__all__ = ["register"]


def _cmd_reproduce(args) -> int:
    from orthoglide_cas.report import reproduce

    try:
        reproduce(args.out, samples=args.samples, argv=["orthoglide-cas", *sys.argv[1:]],
                  options={"figure_format": args.figure_format})
    except OSError as exc:
        raise InputError(f"cannot write into {args.out!r}: {os_reason(exc)}") from None
    return 0


def register(subparsers) -> None:
    """Add the ``reproduce`` parser.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        The subcommand action of the ``orthoglide-cas`` parser (what
        ``ArgumentParser.add_subparsers`` returned, as in :func:`orthoglide_cas.cli.build_parser`);
        the new parsers are added to it, each with its handler as ``func``.

    Examples
    --------
    >>> from orthoglide_cas.cli import build_parser
    >>> build_parser().parse_args(["reproduce", "--figure-format", "svg"]).out
    'results'
    """
    p = subparsers.add_parser("reproduce", help="recompute the paper's results into a folder",
                              description="Table 2 for T1..T5 (and whatever later stages add). "
                              + PAPER_CONVENTION_HELP)
    p.add_argument("--out", default="results", help="output folder (default: results/)")
    p.add_argument("--samples", type=sample_count, default=2001,
                   help="uniform samples per trajectory (default 2001, converged)")
    p.add_argument("--figure-format", choices=("png", "svg", "pdf"), default="png",
                   help="file format of the figures in OUT/figures/ (default png)")
    p.set_defaults(func=_cmd_reproduce)
