"""The ``ikp`` and ``dkp`` subcommands: the inverse and direct kinematics at one point, the
Orthoglide's closed forms (every working mode, both assembly modes) or, with ``--robot``, every
certified real solution of any mechanism (:func:`orthoglide_cas.cli.robot.robot_command`, the
choice made by :mod:`orthoglide_cas.cli._routes`).

Examples
--------
>>> from orthoglide_cas.cli import main
>>> main(["ikp", "0", "0", "0", "--mode", "+-+"])
+-+  rho = [310, -310, 310]
0
"""

from __future__ import annotations

import orthoglide_cas.cli.robot as robot
from orthoglide_cas.cli._common import working_mode

__all__ = ["register"]


def _cmd_ikp(args) -> int:
    return robot.robot_command(args, "ikp")


def _cmd_dkp(args) -> int:
    return robot.robot_command(args, "dkp")


def register(subparsers) -> None:
    """Add the ``ikp`` and ``dkp`` parsers.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        The subcommand action of the ``orthoglide-cas`` parser (what
        ``ArgumentParser.add_subparsers`` returned, as in :func:`orthoglide_cas.cli.build_parser`);
        the new parsers are added to it, each with its handler as ``func``.

    Examples
    --------
    >>> from orthoglide_cas.cli import build_parser
    >>> build_parser().parse_args(["dkp", "1", "2", "3"]).values
    [1.0, 2.0, 3.0]
    """
    p = subparsers.add_parser("ikp", help="inverse kinematics (all 8 working modes or one)",
                              formatter_class=robot.CoordsFormatter)
    robot.add_coordinates(p, ("x", "y", "z"), "pose coordinate")
    robot.add_robot_arguments(p)
    p.add_argument("--mode", type=working_mode, default=None, help="one working mode, e.g. +-+")
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=_cmd_ikp)

    p = subparsers.add_parser("dkp", help="direct kinematics (both assembly modes)",
                              formatter_class=robot.CoordsFormatter)
    robot.add_coordinates(p, ("rho1", "rho2", "rho3"), "joint")
    robot.add_robot_arguments(p)
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=_cmd_dkp)
