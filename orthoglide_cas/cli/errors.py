"""The ``errors`` subcommand: the projected error statistics (Eq. 15) of any circle, for the
Orthoglide or any ``--robot`` (:func:`orthoglide_cas.errors.trajectory_errors`).

Examples
--------
>>> from orthoglide_cas.cli import main
>>> main(["errors", "--center", "0", "0", "0", "--samples", "21"])  # doctest: +ELLIPSIS
circle r=40 at [0, 0, 0] (xy), 21 samples, mode +++
...
0
"""

from __future__ import annotations

import orthoglide_cas.cli.robot as robot
from orthoglide_cas.cli._common import (
    PAPER_CONVENTION_HELP,
    dump_json,
    number,
    sample_count,
    working_mode,
)

__all__ = ["register"]


def _cmd_errors(args) -> int:
    from orthoglide_cas.errors import ErrorModel, trajectory_errors
    from orthoglide_cas.path.trajectory import joint_motion

    mech = robot.selected_mechanism(args)  # None: the Orthoglide, exactly as before
    circle, model_robot, mode = robot.robot_circle(args, mech)
    model = ErrorModel(*args.k)
    motion = joint_motion(circle, samples=args.samples, mode=mode, robot=model_robot)
    res = trajectory_errors(motion, model)
    if args.json:
        out = res.as_dict()
        if mech is not None:  # keys and units from the mechanism's variables
            out = robot.errors_json(mech, motion, res)
        print(dump_json(out))
        return 0
    axes = res.axes  # the Orthoglide's: x, y, z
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
    if hasattr(lim, "lines"):  # a mechanism's own declared limits (not the Orthoglide's)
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


def register(subparsers) -> None:
    """Add the ``errors`` parser.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        The subcommand action of the ``orthoglide-cas`` parser (what
        ``ArgumentParser.add_subparsers`` returned, as in :func:`orthoglide_cas.cli.build_parser`);
        the new parsers are added to it, each with its handler as ``func``.

    Examples
    --------
    >>> from orthoglide_cas.cli import build_parser
    >>> build_parser().parse_args(["errors", "--center", "0", "0", "0"]).k
    (4e-05, 5e-07, 2.4e-07)
    """
    p = subparsers.add_parser("errors", help="projected error statistics of any circle",
                              description=PAPER_CONVENTION_HELP)
    robot.add_circle_arguments(p)
    p.add_argument("--k", nargs=3, type=number, default=(4e-5, 5e-7, 2.4e-7),
                   metavar=("K1", "K2", "K3"), help="error-model constants (default Eq. 13)")
    p.add_argument("--samples", type=sample_count, default=2001)
    p.add_argument("--mode", type=working_mode, default=None,
                   help="working mode (default +++, or the mechanism's home mode)")
    robot.add_robot_arguments(p)
    p.add_argument("--json", action="store_true", help="one JSON object on stdout")
    p.set_defaults(func=_cmd_errors)
