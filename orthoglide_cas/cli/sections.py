"""The ``sections`` subcommand: a section of the joint-space singular curves and the number of
real assembly modes on a grid (:mod:`orthoglide_cas.analysis.assembly_modes`), with a figure.

``orthoglide-cas sections --robot 3rpr [--joint rho1=14.98] [--range A0 A1 B0 B1]
[--step S] [--check N] [--output FILE.png] [--json]``

Examples
--------
>>> from orthoglide_cas.cli import main
>>> main(["sections", "--range", "15", "16", "11", "12", "--check", "2"])  # doctest: +ELLIPSIS
3rpr: section rho1 = 14.98 mm of the joint-space singular curves
  over Q(b3y), 806560000*b3y**2 - 208982941167 = 0, b3y in [16, 17]
  section polynomial in (rho2, rho3): degree 24, 180 terms, irreducible ...
...
  6 modes:     4 grid points
...
0
"""

from __future__ import annotations

import argparse
import sys

from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.cli._common import count_in, dump_json

__all__ = ["register", "joint_assignment", "DEFAULT_JOINT", "DEFAULT_RANGE", "DEFAULT_STEP"]

#: The literature's section (Innocenti & Parenti-Castelli's joints ρ = (14.98, 15.38, 12)).
DEFAULT_JOINT = "rho1=14.98"
#: The two free joints' default range (mm): the curves of the 3-RPR's section lie inside.
DEFAULT_RANGE = ("0.25", "35", "0.25", "35")
#: Default grid step (mm): 70 x 70 points, ~1.5 ms each.
DEFAULT_STEP = "0.5"
#: Default number of grid points checked against the certified solver (~0.2 s each).
DEFAULT_CHECK = 40


def joint_assignment(text: str) -> tuple[str, str]:
    """``--joint NAME=VALUE``: the joint's name and its value as written (read exactly later).

    Parameters
    ----------
    text : str
        The option's value, ``NAME=VALUE``.

    Returns
    -------
    tuple of (str, str)
        The joint's name and its value, as text with the surrounding spaces stripped (the
        name is checked against the mechanism, and the value read, later).

    Raises
    ------
    argparse.ArgumentTypeError
        If there is no ``=``, or the name or the value is empty.

    Examples
    --------
    >>> joint_assignment("rho1=14.98")
    ('rho1', '14.98')
    >>> joint_assignment("rho1")
    Traceback (most recent call last):
    ...
    argparse.ArgumentTypeError: --joint must be NAME=VALUE, got 'rho1'
    """
    name, sep, value = text.partition("=")
    if not sep or not name.strip() or not value.strip():
        raise argparse.ArgumentTypeError(f"--joint must be NAME=VALUE, got {text!r:.60}")
    return name.strip(), value.strip()


def _check_count(text: str):
    if text.strip().lower() == "all":
        return None
    return count_in(0, 100_000, "--check")(text)


def _exact(text: str, what: str):
    from orthoglide_cas.base.numbers import exact_fraction

    return exact_fraction(text, what)


def _cmd(args) -> int:
    from orthoglide_cas.analysis import assembly_modes as am
    from orthoglide_cas.cli.robot import select

    if args.output and not str(args.output).lower().endswith((".png", ".svg", ".pdf")):
        raise InputError(f"--output must end in .png, .svg or .pdf, got {args.output!r:.60}")
    mech = select(args).mech
    joint, text = args.joint
    if joint not in [s.name for s in mech.joints]:
        raise InputError(f"{mech.name} has no joint {joint!r:.40}; its joints are "
                         f"{', '.join(s.name for s in mech.joints)}")
    value = _exact(text, f"--joint {joint}")
    lo_a, hi_a, lo_b, hi_b = (_exact(v, "--range") for v in args.range)
    step = _exact(args.step, "--step")
    if step <= 0:
        raise InputError(f"--step must be positive, got {args.step!r:.40}")
    grid_a, grid_b = am.grid(lo_a, hi_a, step), am.grid(lo_b, hi_b, step)
    curve_step = _exact(args.curve_step, "--curve-step") if args.curve_step else step / 2
    if curve_step <= 0:
        raise InputError(f"--curve-step must be positive, got {args.curve_step!r:.40}")
    if len(mech.joints) != 3:
        raise InputError(f"{mech.name} has {len(mech.joints)} joints; sections take a "
                         "mechanism with 3")
    if not am.has_dkp_univariate(mech):
        raise InputError(f"{mech.name} has no DKP univariate (the 3-RPR's: a pose (x, y, c, s) "
                         "with c^2 + s^2 - 1 and F1 - Fi linear in (x, y)); the mode count "
                         "needs one")
    section = am.singular_section(mech, joint, value, engine=args.engine,
                                  cache=not args.no_cache)
    count = am.count_real_modes(mech, joint, value, grid_a, grid_b)
    check = count.check(args.check if args.check is not None else None)
    free = count.free
    lines_a, lines_b = am.grid(lo_a, hi_a, curve_step), am.grid(lo_b, hi_b, curve_step)
    curve = None
    if args.output:
        import numpy as np

        from orthoglide_cas.plotting.sections import plot_section, save_section

        curve = np.vstack([section.point_array(free[0], lines_a),
                           section.point_array(free[1], lines_b)])
        point, modes = args.mark, None
        if point is None and mech.name == "3rpr" and joint == "rho1" and \
                value == _exact("14.98", "rho1"):
            point = ("15.38", "12")  # the literature's six assembly modes
        if point is not None:
            rho = {joint: value, free[0]: _exact(point[0], "--mark"),
                   free[1]: _exact(point[1], "--mark")}
            modes = am.real_mode_count(mech, [rho[s.name] for s in mech.joints])
        save_section(plot_section(section, count, curve=curve, point=point, point_modes=modes),
                     args.output, dpi=args.dpi)
    poly = section.polynomial
    if args.json:
        out = {"robot": mech.name, "joint": joint, "value": str(value),
               "free": list(free), "field": poly.field, "section": section.as_dict(),
               "modes": count.as_dict(), "check": check.as_dict(),
               "figure": str(args.output) if args.output else None,
               "curve_points": None if curve is None else int(len(curve))}
        print(dump_json(out))
        return 0 if check.ok else 1
    print(f"{mech.name}: section {joint} = {float(value):g} mm of the joint-space singular "
          "curves")
    print(f"  over {poly.field}")
    print(f"  section polynomial in ({', '.join(free)}): degree {poly.degree}, {poly.terms} "
          f"terms, {poly.describe_factors()}; by {section.route} in {section.seconds:.2f} s")
    if poly.h is not None:
        nf = poly.norm_facts()
        print(f"  its norm over Q (the curves of {poly.h.name} and of its conjugate): degree "
              f"{nf['degree']}, {nf['terms']} terms, {nf['factors over Q']}")
    print(f"  grid: {free[0]} in [{float(lo_a):g}, {float(hi_a):g}] ({len(grid_a)} values), "
          f"{free[1]} in [{float(lo_b):g}, {float(hi_b):g}] ({len(grid_b)} values), step "
          f"{float(step):g} mm: {count.counts.size} points")
    print("  real assembly modes (exact real-root count of the DKP univariate):")
    for k, n in count.table().items():
        print(f"  {k} modes: {n:5d} grid points")
    print(f"  exact count: {count.seconds:.2f} s ({count.seconds_per_point * 1e3:.2f} ms a "
          "point)")
    verdict = "all agree, every solution proved" if check.ok else \
        f"MISMATCH at {len(check.mismatches)} point(s): {check.mismatches[:5]}"
    print(f"  certified solver (Krawczyk) at {len(check.indices)} grid points: {verdict} "
          f"({check.seconds / max(1, len(check.indices)):.3f} s a point)")
    if args.output:
        print(f"  figure: {args.output} ({len(curve)} exact curve points on "
              f"{len(lines_a) + len(lines_b)} lines, step {float(curve_step):g} mm)")
    if not check.ok:
        print(f"orthoglide-cas sections: the certified solver disagrees at "
              f"{len(check.mismatches)} grid point(s)", file=sys.stderr)
        return 1
    return 0


def register(subparsers) -> None:
    """Add the ``sections`` parser.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        The subcommand action of the ``orthoglide-cas`` parser (what
        ``ArgumentParser.add_subparsers`` returned, as in :func:`orthoglide_cas.cli.build_parser`);
        the new parsers are added to it, each with its handler as ``func``.

    Examples
    --------
    >>> from orthoglide_cas.cli import build_parser
    >>> args = build_parser().parse_args(["sections", "--joint", "rho1=15"])
    >>> args.joint, args.robot, args.step
    (('rho1', '15'), '3rpr', '0.5')
    """
    from orthoglide_cas.algebra.elimination import ENGINES
    from orthoglide_cas.cli.robot import param_assignment

    p = subparsers.add_parser(
        "sections", help="a section of the joint-space singular curves and the number of "
                         "real assembly modes on a grid (3-RPR)",
        description="The joint-space singular curves of a 3-joint mechanism at a fixed joint "
                    "(exact, over the mechanism's field), and the number of real assembly "
                    "modes at every point of a grid of the two other joints (the exact "
                    "real-root count of the DKP univariate), checked against the certified "
                    "solver. Lengths in mm.")
    p.add_argument("--robot", default="3rpr", metavar="NAME|FILE.toml",
                   help="a built-in mechanism or a mechanism file (default 3rpr)")
    p.add_argument("--param", action="append", type=param_assignment, default=[],
                   metavar="NAME=VALUE", help="set a parameter, exactly (repeatable)")
    p.add_argument("--joint", type=joint_assignment, default=joint_assignment(DEFAULT_JOINT),
                   metavar="NAME=VALUE",
                   help=f"the fixed joint and its exact value (default {DEFAULT_JOINT})")
    p.add_argument("--range", nargs=4, default=list(DEFAULT_RANGE),
                   metavar=("A0", "A1", "B0", "B1"),
                   help="the two other joints' ranges, in mechanism order (default "
                        f"{' '.join(DEFAULT_RANGE)} mm)")
    p.add_argument("--step", default=DEFAULT_STEP,
                   help=f"the grid step of the counts (default {DEFAULT_STEP} mm)")
    p.add_argument("--curve-step", default=None,
                   help="the step of the lines on which the curve's exact points are computed "
                        "for the figure (default half --step)")
    p.add_argument("--check", type=_check_count, default=DEFAULT_CHECK, metavar="N|all",
                   help=f"grid points compared with the certified solver (default "
                        f"{DEFAULT_CHECK}, half of them next to a change of count; 'all': "
                        "every point, ~0.3 s each)")
    p.add_argument("--output", default=None, metavar="FILE.png",
                   help="draw the figure (.png, .svg or .pdf)")
    p.add_argument("--mark", nargs=2, default=None, metavar=("A", "B"),
                   help="a point of the two other joints to mark on the figure (default for "
                        "the 3-RPR at rho1 = 14.98: the literature's (15.38, 12))")
    p.add_argument("--dpi", type=count_in(20, 1200, "--dpi"), default=130,
                   help="resolution of a PNG (default 130)")
    p.add_argument("--engine", choices=sorted(ENGINES), default="auto",
                   help="elimination engine of the section (default auto)")
    p.add_argument("--no-cache", action="store_true", help="recompute the section's "
                                                           "elimination")
    p.add_argument("--json", action="store_true", help="one JSON document on stdout")
    p.set_defaults(func=_cmd)
