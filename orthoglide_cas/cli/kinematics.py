"""The ``ikp`` and ``dkp`` subcommands: the inverse and direct kinematics at one point, the
Orthoglide's closed forms (every working mode, both assembly modes) or, with ``--robot``, every
certified real solution of any mechanism (:func:`orthoglide_cas.cli.robot.robot_command`).

Examples
--------
>>> from orthoglide_cas.cli import main
>>> main(["ikp", "0", "0", "0", "--mode", "+-+"])
+-+  rho = [310, -310, 310]
0
"""

from __future__ import annotations

import numpy as np

import orthoglide_cas.cli.robot as robot
from orthoglide_cas.cli._common import dump_json, working_mode

__all__ = ["register"]


def _cmd_ikp(args) -> int:
    status = robot.robot_command(args, "ikp")  # --robot; None: the Orthoglide's path below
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
    status = robot.robot_command(args, "dkp")  # --robot; None: the Orthoglide's path below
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
