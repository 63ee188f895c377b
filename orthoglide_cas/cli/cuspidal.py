"""The ``cusp`` subcommand: the cusps of a 3-RPR's joint-space section and a certified
non-singular change of assembly mode around one (:mod:`orthoglide_cas.analysis.cuspidal`).

``orthoglide-cas cusp --robot 3rpr [--joint rho1=14.98] [--cusp K] [--radius R]
[--samples N] [--start-mode K] [--output FILE.png] [--json]``

Prints the cusps (exact elimination, each Krawczyk-certified), the loop, every claim of the
certificate (proved/undecided) and the start and end assembly modes with φ.  Exit status 0
iff the change of assembly mode is proved, 1 when it is not (undecided, or every certified
loop returned to its start mode), 2 on bad input (one line on stderr).

Examples
--------
>>> from orthoglide_cas.cli import main
>>> main(["cusp", "--robot", "orthoglide"])     # one line on stderr: not a 3-RPR
2
"""

from __future__ import annotations

import argparse

from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.cli._common import count_in, dump_json, number

__all__ = ["register", "DEFAULT_JOINT", "DEFAULT_SAMPLES", "joint_value"]

#: The literature's section (Zein, Wenger & Chablat 2008: ρ1 = 14.98 mm).
DEFAULT_JOINT = "rho1=14.98"
#: Joint samples on the loop.
DEFAULT_SAMPLES = 100


def joint_value(text: str) -> tuple[str, str]:
    """``--joint NAME=VALUE``: the fixed joint and its value as written (read exactly later).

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
    >>> joint_value("rho1=14.98")
    ('rho1', '14.98')
    >>> joint_value("14.98")
    Traceback (most recent call last):
    ...
    argparse.ArgumentTypeError: --joint must be NAME=VALUE, got '14.98'
    """
    name, sep, value = text.partition("=")
    if not sep or not name.strip() or not value.strip():
        raise argparse.ArgumentTypeError(f"--joint must be NAME=VALUE, got {text!r:.60}")
    return name.strip(), value.strip()


def _radius(text: str) -> float:
    value = number(text)
    if not value > 0:
        raise argparse.ArgumentTypeError(f"--radius must be positive (mm), got {text!r:.40}")
    return value


def _mechanism(args):
    from orthoglide_cas.cli.robot import select

    if args.robot is None:
        args.robot = "3rpr"
    return select(args).mech


def _fmt(values, digits: int = 6) -> str:
    return "(" + ", ".join(f"{float(v):.{digits}g}" for v in values) + ")"


def _cmd(args) -> int:
    from orthoglide_cas.analysis import cuspidal
    from orthoglide_cas.analysis.nearest_cusp import nearest_cusp

    mech = _mechanism(args)
    joint, text = args.joint
    names = [s.name for s in mech.joints]
    if joint not in names:
        raise InputError(f"{mech.name} has no joint {joint!r:.40}; its joints are "
                         f"{', '.join(names)}")
    cusps = cuspidal.cusp_points(mech, joint, text, engine=args.engine,
                                 cache=not args.no_cache)
    if not cusps.cusps:
        raise InputError(f"{mech.name}: no cusp on the section {joint} = {text} "
                         "(the loop needs one)")
    if args.cusp is not None and not 1 <= args.cusp <= len(cusps):
        raise InputError(f"--cusp must be in 1..{len(cusps)}, got {args.cusp}")
    k = args.cusp - 1 if args.cusp is not None else nearest_cusp(mech, cusps)
    cusp = cusps[k]
    options = {"start": args.start_mode, "exhaustive": args.all_modes}
    if args.radius is None:
        change, rows = cuspidal.choose_radius(mech, cusp, samples=args.samples, **options)
    else:
        change = cuspidal.assembly_mode_change(mech, cusp, args.radius, args.samples,
                                               **options)
        rows = None
    if args.output:
        from orthoglide_cas.plotting.cuspidal import plot_cusp_loop, save_figure

        save_figure(plot_cusp_loop(change, cusps, cusp=k + 1), args.output)
    status = 0 if change.proved else 1
    if args.json:
        print(dump_json({"cusps": cusps.as_dict(), "cusp": k + 1, "radii_tried": rows,
                         "change": change.as_dict(), "proved": change.proved,
                         "figure": args.output}))
        return status
    _print(mech, cusps, k, change, rows, args.output)
    return status


def _print(mech, cusps, k, change, rows, output) -> None:
    free = [mech.joints[j].name for j in cusps[0].plane]
    sec = f"{cusps.joint} = {float(cusps.value):g} mm (exactly {cusps.value})"
    print(f"{mech.name}: cusps of the joint-space section {sec}: {len(cusps)} "
          f"(S = S_t = S_tt = 0, D(t) != 0; exact eliminants, {cusps.method}; each "
          f"Krawczyk-certified)")
    for i, c in enumerate(cusps):
        mark = "  <- loop" if i == k else ""
        print(f"  {i + 1}. ({', '.join(free)}) = {_fmt(c.joints[list(c.plane)], 8)} mm, "
              f"phi = {c.phi:.6f} rad, pose (x, y) = {_fmt(c.pose[:2])} mm{mark}")
    print(f"  rejected (D(t) = 0, not cusps): {len(cusps.rejected)}; undecided: "
          f"{len(cusps.undecided)}; phi = pi: {cusps.at_infinity}; "
          f"{cusps.seconds['total']:.1f} s")
    if rows:
        tried = ", ".join(f"{r['radius']:g} mm {r['status']}" for r in rows)
        print(f"radius: the smallest proved of {list(_radii())} mm: {tried}")
    turn = "clockwise" if change.clockwise else "counter-clockwise"
    print(f"loop: circle of radius {change.radius:g} mm around cusp {k + 1} in "
          f"({', '.join(free)}), {change.samples} samples, {turn}, from "
          f"{_fmt(change.rho[:, 0], 8)} mm (into the cusp's horn)")
    print(f"  {len(change.modes)} assembly modes there (by phi):")
    for i, m in enumerate(change.modes):
        tag = ""
        if i + 1 == change.start_mode:
            tag += "  <- start"
        if i + 1 == change.end_mode:
            tag += "  <- end"
        print(f"    mode {i + 1}: phi = {change.mode_phi(i + 1):+.6f} rad, sign det A "
              f"{m.label}, {m.status}{tag}")
    print("certificate:")
    for c in change.claims:
        print(f"  {c.line()}")
    for a in change.attempts:
        end = f" -> mode {a.end_mode}" if a.end_mode is not None else ""
        print(f"  start mode {a.start_mode} (phi {a.phi:+.4f}): {a.outcome}{end}"
              + (f" ({a.detail})" if a.detail and a.outcome != "changed" else ""))
    if change.proved:
        print(f"PROVED: mode {change.start_mode} (phi {change.mode_phi(change.start_mode):+.6f}) "
              f"-> mode {change.end_mode} (phi {change.mode_phi(change.end_mode):+.6f}) "
              f"without det A = 0, sign det A {change.start.label} at both ends "
              f"({change.seconds:.1f} s)")
    else:
        print(f"NOT PROVED: status {change.status} ({change.seconds:.1f} s)")
    if output:
        print(f"figure: {output}")


def _radii():
    from orthoglide_cas.analysis.cuspidal import DEFAULT_RADII

    return DEFAULT_RADII


def register(subparsers) -> None:
    """Add the ``cusp`` parser.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        The subcommand action of the ``orthoglide-cas`` parser (what
        ``ArgumentParser.add_subparsers`` returned, as in :func:`orthoglide_cas.cli.build_parser`);
        the new parsers are added to it, each with its handler as ``func``.

    Examples
    --------
    >>> from orthoglide_cas.cli import build_parser
    >>> args = build_parser().parse_args(["cusp", "--robot", "3rpr", "--radius", "0.25"])
    >>> args.joint, args.radius, args.samples
    (('rho1', '14.98'), 0.25, 100)
    """
    from orthoglide_cas.algebra.elimination import ENGINES
    from orthoglide_cas.cli.robot import add_robot_arguments

    p = subparsers.add_parser(
        "cusp", help="cusps of a 3-RPR's joint section, certified non-singular mode change",
        description="The cusps of the joint-space section JOINT = VALUE (triple roots of the "
                    "DKP sextic, exact eliminants, Krawczyk-certified) and a circle around "
                    "one whose lift changes assembly mode without meeting det A = 0, every "
                    "segment certified. Exit 0 iff the change is proved, 1 if not, 2 on bad "
                    "input.")
    add_robot_arguments(p)
    p.add_argument("--joint", type=joint_value, default=joint_value(DEFAULT_JOINT),
                   metavar="NAME=VALUE", help=f"the fixed joint, exact (default {DEFAULT_JOINT})")
    p.add_argument("--cusp", type=count_in(1, 1000, "--cusp"), default=None, metavar="K",
                   help="loop around cusp K of the list (default: the one nearest the "
                        "robot's home joints)")
    p.add_argument("--radius", type=_radius, default=None, metavar="R",
                   help="the loop's radius (mm); default: the smallest of "
                        f"{', '.join(str(r) for r in _radii())} that proves a change")
    p.add_argument("--samples", type=count_in(8, 100_000, "--samples"),
                   default=DEFAULT_SAMPLES, metavar="N",
                   help=f"joint samples on the loop (default {DEFAULT_SAMPLES})")
    p.add_argument("--start-mode", type=count_in(1, 64, "--start-mode"), default=None,
                   metavar="K", help="follow this assembly mode (by phi at the loop's start; "
                                     "default: each in turn)")
    p.add_argument("--all-modes", action="store_true",
                   help="certify every mode's loop, not only until a change is proved")
    p.add_argument("--engine", default="auto", choices=sorted(ENGINES),
                   help="elimination engine for the cusps (default auto: msolve when "
                        "installed)")
    p.add_argument("--no-cache", action="store_true",
                   help="do not read or write the elimination cache (docs/cache.md)")
    p.add_argument("--output", default=None, metavar="FILE.png",
                   help="draw the section, the loop and the lifted path")
    p.add_argument("--json", action="store_true", help="one JSON object on stdout")
    p.set_defaults(func=_cmd)
