"""``orthoglide-cas export``: write generated C, Python or Octave code into a folder.

``--robot NAME|FILE.toml`` (and ``--param NAME=VALUE``, :mod:`orthoglide_cas.cli.robot`)
exports the functions of any mechanism (:func:`orthoglide_cas.codegen.mechanism_function_names`);
a mechanism with the Orthoglide's equations gets the Orthoglide's code at its ``l``.  The
planar 3-RPR (``--robot 3rpr``) gets a closed ``ikp`` besides the Newton IKP, takes and
returns its orientation as ``phi`` and, with ``--params fixed``, its algebraic parameter as
the constant ``B3Y``.

Examples
--------
>>> import tempfile
>>> from orthoglide_cas.cli import main
>>> with tempfile.TemporaryDirectory() as d:
...     main(["export", "--lang", "python", "--robot", "linear_delta", "--functions",
...           "det_b", "--out", d])  # doctest: +ELLIPSIS
/.../linear_delta.py
0
"""

from __future__ import annotations

from orthoglide_cas.base.paper import LEG_LENGTH
from orthoglide_cas.cli._common import number

__all__ = ["register"]

_EPILOG = (
    "Functions: ikp, dkp, dx_drho, joint_velocities, joint_accelerations, joint_errors, "
    "projection (Eq. 15 from X, Xd, Xdd), projection_joints (Eq. 15 from rho, rhod, rhodd).  "
    "Every generated function returns a status: "
    "0 ok, 1 outside the workspace (NaN outputs), 2 singular (zero denominator, or a leg "
    "term or det V below 1e-9 l^n), 4 invalid input (NaN/inf, l outside [1e-30, 1e30]), "
    "8 overflow.  With --robot NAME|FILE.toml (any other mechanism; --param NAME=VALUE "
    "sets its parameters): constraints, det_a, det_b, ikp_newton, dkp_newton (Newton from "
    "a guess), dx_drho, joint_velocities, joint_accelerations, projection (Eq. 15 from X, rho, "
    "Xd, Xdd); status 16 = not converged (Newton), 2 = |det| below 1e-9 times its Hadamard "
    "bound.  Legs in squared form F_i = rho_i^2 - g_i(X) (--robot 3rpr) add ikp, the closed "
    "form on --mode (the signs of dF_i/drho_i); a pose with an angle pair (c, s) is taken and "
    "returned as phi in rad (c = cos(phi), s = sin(phi) computed once per function; Eq. 15 "
    "gives dphi); an algebraic parameter (the 3-RPR's b3y) is, with --params fixed, a named "
    "constant B3Y, the double nearest to it."
)


class _Default(str):
    """The text of a default value (so that a given ``--l 310`` is told from the default)."""


_DEFAULT_L = _Default(str(LEG_LENGTH))


def _exact_text(text: str) -> str:
    """A finite number, kept as its text so that it can be converted exactly."""
    number(text)
    return text


def _cmd_export(args) -> int:
    from orthoglide_cas import codegen
    from orthoglide_cas.base.exceptions import InputError
    from orthoglide_cas.cli.robot import selected_mechanism

    robot = selected_mechanism(args)
    # with --robot, l is the robot's unless --l is given (then it must agree, or is refused)
    l = None if robot is not None and isinstance(args.l, _Default) else args.l
    try:
        paths = codegen.write(args.lang, args.out, functions=args.functions,
                              params=args.params, l=l, k=tuple(args.k), mode=args.mode,
                              assembly=args.assembly, prefix=args.prefix, robot=robot)
    except OSError as exc:
        raise InputError(f"cannot write into {args.out!r}: {exc.strerror or exc}") from None
    for p in paths:
        print(p)
    return 0


def register(subparsers) -> None:
    """Add the ``export`` subcommand.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        The subcommand action of the ``orthoglide-cas`` parser (what
        ``ArgumentParser.add_subparsers`` returned, as in :func:`orthoglide_cas.cli.build_parser`);
        the new parsers are added to it, each with its handler as ``func``.

    Examples
    --------
    >>> from orthoglide_cas.cli import build_parser
    >>> args = build_parser().parse_args(["export", "--lang", "c", "--params", "fixed"])
    >>> args.lang, args.params, args.l, args.functions, args.robot
    ('c', 'fixed', '310', None, None)
    """
    from orthoglide_cas.cli.robot import add_robot_arguments

    p = subparsers.add_parser(
        "export", help="generate C, Python (numpy) or Octave code of the kinematics and Eq. 15",
        description="Generate code from the library's exact sympy expressions (CSE, integer "
        "powers as products, sqrt kept).", epilog=_EPILOG)
    p.add_argument("--lang", required=True, choices=("c", "python", "octave"))
    p.add_argument("--functions", default=None, metavar="NAMES",
                   help="comma-separated function names (default: all)")
    p.add_argument("--out", default=".", metavar="DIR", help="output folder (default: .)")
    p.add_argument("--params", choices=("args", "fixed"), default="args",
                   help="l, k1, k2, k3 as function arguments (args, default) or as constants "
                   "fixed at generation (fixed, from --l and --k)")
    p.add_argument("--l", type=_exact_text, default=_DEFAULT_L,
                   help=f"the Orthoglide's leg length in mm for --params fixed (default "
                   f"{LEG_LENGTH}, or that of --robot; kept exact)")
    p.add_argument("--k", nargs=3, type=_exact_text, default=("4e-5", "5e-7", "2.4e-7"),
                   metavar=("K1", "K2", "K3"),
                   help="error-model constants for --params fixed (default Eq. 13, exact)")
    p.add_argument("--mode", default="+++", help="IKP working mode (default +++); with "
                   "--robot, that of the closed ikp (one sign per joint)")
    p.add_argument("--assembly", type=int, choices=(-1, 1), default=-1,
                   help="DKP assembly mode, the sign of det(A) (default -1, the home pose)")
    p.add_argument("--prefix", default=None,
                   help="prefix of C symbols and file names (default orthoglide, or the "
                   "--robot mechanism's name as a C identifier)")
    add_robot_arguments(p)
    p.set_defaults(func=_cmd_export)
