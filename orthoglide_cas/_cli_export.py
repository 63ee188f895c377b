"""``orthoglide-cas export``: write generated C, Python or Octave code into a folder."""

from __future__ import annotations

__all__ = ["register"]

_EPILOG = (
    "Functions: ikp, dkp, dx_drho, joint_velocities, joint_accelerations, joint_errors, "
    "projection (Eq. 15 from X, Xd, Xdd), projection_joints (Eq. 15 from rho, rhod, rhodd).  "
    "Every generated function returns a status: "
    "0 ok, 1 outside the workspace (NaN outputs), 2 singular (zero denominator, or a leg "
    "term or det V below 1e-9 l^n), 4 invalid input (NaN/inf, l outside [1e-30, 1e30]), "
    "8 overflow."
)


def _exact_text(text: str) -> str:
    """A finite number, kept as its text so that it can be converted exactly."""
    from .cli import number

    number(text)
    return text


def _cmd_export(args) -> int:
    from . import codegen
    from .exceptions import InputError

    try:
        paths = codegen.write(args.lang, args.out, functions=args.functions,
                              params=args.params, l=args.l, k=tuple(args.k), mode=args.mode,
                              assembly=args.assembly, prefix=args.prefix)
    except OSError as exc:
        raise InputError(f"cannot write into {args.out!r}: {exc.strerror or exc}") from None
    for p in paths:
        print(p)
    return 0


def register(subparsers) -> None:
    """Add the ``export`` subcommand.

    Examples
    --------
    >>> from orthoglide_cas.cli import build_parser
    >>> args = build_parser().parse_args(["export", "--lang", "c", "--params", "fixed"])
    >>> args.lang, args.params, args.l, args.functions
    ('c', 'fixed', '310', None)
    """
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
    p.add_argument("--l", type=_exact_text, default="310",
                   help="leg length in mm for --params fixed (default 310, kept exact)")
    p.add_argument("--k", nargs=3, type=_exact_text, default=("4e-5", "5e-7", "2.4e-7"),
                   metavar=("K1", "K2", "K3"),
                   help="error-model constants for --params fixed (default Eq. 13, exact)")
    p.add_argument("--mode", default="+++", help="IKP working mode (default +++)")
    p.add_argument("--assembly", type=int, choices=(-1, 1), default=-1,
                   help="DKP assembly mode, the sign of det(A) (default -1, the home pose)")
    p.add_argument("--prefix", default="orthoglide",
                   help="prefix of C symbols and file names (default orthoglide)")
    p.set_defaults(func=_cmd_export)
