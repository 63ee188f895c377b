"""Any mechanism on the command line: ``robots``, and ``--robot``/``--param`` for ``ikp``,
``dkp`` and ``eliminate``.

``--robot NAME|FILE.toml`` picks a built-in (:data:`orthoglide_cas.mechanisms.BUILTINS`) or a
mechanism file; ``--param NAME=VALUE`` (repeatable) changes a parameter, the value read
exactly (:func:`orthoglide_cas.base.numbers.exact_rational`, never evaluated).  Without
``--robot`` (or with ``--robot orthoglide`` and no ``--param``) the commands run the
Orthoglide's closed forms exactly as before; any other mechanism goes through
:mod:`orthoglide_cas.kinematics.solvers` (every real solution, labelled and Krawczyk-certified) and
:func:`orthoglide_cas.algebra.elimination.eliminate`.

Examples
--------
>>> from orthoglide_cas.cli import main
>>> main(["ikp", "0", "0", "0", "--robot", "linear_delta", "--mode", "+++"])
linear_delta: IKP at (x, y, z) = [0, 0, 0]: 1 real solution(s), label = signs of dF_i/drho_i
+++  (rho1, rho2, rho3) = [200, 200, 200]  proved  (default)
0
"""

from __future__ import annotations

import argparse
import math

from orthoglide_cas.base.exceptions import InputError, SingularityError, WorkspaceError
from orthoglide_cas.cli._common import DEFAULT_LENGTH, dump_json, library_robot, number

__all__ = ["register", "add_robot_arguments", "add_coordinates", "param_assignment",
           "add_circle_arguments", "plane_of", "robot_circle",
           "selected_mechanism", "robot_command", "robot_projections", "ROBOT_PROJECTIONS",
           "CoordsFormatter", "describe", "angles", "ROBOT_ONLY_PROJECTIONS", "errors_json"]

DEFAULT_ROBOT = "orthoglide"

#: The mechanism-generic projections of ``eliminate``: what is eliminated, onto what.
ROBOT_PROJECTIONS = {
    "joint-singularity": "constraints, relations and det A, the pose eliminated (onto the "
                         "joints; the Orthoglide's epsilon)",
    "pose-singularity": "constraints, relations and det A, the joints eliminated (onto the "
                        "pose; the Orthoglide's xi)",
    "serial-singularity": "constraints, relations and det B, the joints eliminated (onto the "
                          "pose; the Orthoglide's serial workspace projection)",
}

#: Projections that exist for any ``--robot`` under a name the Orthoglide also uses; without
#: ``--robot`` the name keeps its Orthoglide meaning.
ROBOT_ONLY_PROJECTIONS = {
    "dkp": "the direct kinematics' univariate: the pose eliminated but one orientation "
           "parameter t = tan(phi/2) (the 3-RPR's sextic), symbolic in the joints or at "
           "--joints",
}


# ----------------------------------------------------------------------------------------
# shared arguments
# ----------------------------------------------------------------------------------------

class CoordsFormatter(argparse.HelpFormatter):
    """Shows an ``nargs="+"`` positional with a metavar such as ``"x y z"`` as written."""

    def _format_args(self, action, default_metavar):
        if action.nargs == "+" and isinstance(action.metavar, str) and " " in action.metavar:
            return action.metavar
        return super()._format_args(action, default_metavar)


def param_assignment(text: str) -> tuple[str, object]:
    """``--param NAME=VALUE``: the name and the exact value (never evaluated).

    Parameters
    ----------
    text : str
        ``NAME=VALUE``, VALUE read by :func:`~orthoglide_cas.base.numbers.exact_rational`.

    Returns
    -------
    tuple of (str, sympy.Rational)
        The name (checked against the mechanism later) and the exact value.

    Examples
    --------
    >>> param_assignment("l=621/2")
    ('l', 621/2)
    >>> param_assignment("l")
    Traceback (most recent call last):
    ...
    argparse.ArgumentTypeError: --param must be NAME=VALUE, got 'l'
    """
    from orthoglide_cas.base.numbers import exact_rational

    name, sep, value = text.partition("=")
    name = name.strip()
    if not sep or not name:
        raise argparse.ArgumentTypeError(f"--param must be NAME=VALUE, got {text!r:.60}")
    try:
        return name, exact_rational(value, f"--param {name}")
    except InputError as exc:
        raise argparse.ArgumentTypeError(" ".join(str(exc).split())) from None


def add_robot_arguments(parser, *, joints: bool | None = None) -> None:
    """Add ``--robot`` and ``--param`` to a subcommand's parser (and ``--joints``, for
    ``eliminate dkp``, when ``joints`` is true; None: for the ``eliminate`` parser).

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The subcommand's parser, changed in place.
    joints : bool or None, optional
        Add ``--joints`` (exact values); None: if ``parser.prog`` ends with ``eliminate``.
    """
    parser.add_argument("--robot", default=None, metavar="NAME|FILE.toml",
                        help="a built-in mechanism (see 'orthoglide-cas robots') or a "
                             "mechanism file (default orthoglide)")
    parser.add_argument("--param", action="append", type=param_assignment, default=[],
                        metavar="NAME=VALUE",
                        help="set a parameter of the mechanism, exactly (repeatable), "
                             "e.g. --param l=250")
    if joints is None:
        joints = parser.prog.split()[-1:] == ["eliminate"]
    if joints:
        from orthoglide_cas.base.numbers import exact_rational

        def exact(text):
            try:
                return exact_rational(text, "--joints")
            except InputError as exc:
                raise argparse.ArgumentTypeError(" ".join(str(exc).split())) from None

        parser.add_argument("--joints", nargs="+", type=exact, default=None, metavar="R",
                            help="dkp with --robot: the joint values (exact), one per joint; "
                                 "default symbolic")


def add_coordinates(parser, names: tuple[str, ...], what: str) -> None:
    """The positional values of ``ikp``/``dkp``: the Orthoglide's ``names``, or one value per
    pose coordinate / joint of ``--robot`` (checked by :func:`robot_command`).

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The subcommand's parser; given the positional ``values`` (one or more numbers).
    names : tuple of str
        The Orthoglide's coordinates, shown as the metavar (``("x", "y", "z")``).
    what : str
        What one value is for another mechanism, for the help (``"pose coordinate"``).
    """
    parser.add_argument("values", nargs="+", type=number, metavar=" ".join(names),
                        help=f"{', '.join(names)} (mm); with --robot, one value per {what} "
                             "of the mechanism, in its order (a length in mm, an angle phi "
                             "in rad)")


def add_circle_arguments(parser) -> None:
    """``--center`` (one value per pose coordinate), ``--radius``, ``--duration``, ``--plane``.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The subcommand's parser, changed in place (defaults: radius 40, 1 s, ``"xy"``).
    """
    parser.add_argument("--center", nargs="+", type=number, required=True, metavar="C",
                        help="the circle's centre: CX CY CZ for the Orthoglide; with --robot, "
                             "one value per pose coordinate, in the mechanism's order")
    parser.add_argument("--radius", type=number, default=40.0,
                        help="mm (default 40); with --robot, in the unit of the two pose "
                             "coordinates moved")
    parser.add_argument("--duration", type=number, default=1.0, help="s (default 1)")
    parser.add_argument("--plane", default="xy",
                        help="the two coordinates the circle moves: xy, yz or zx (default xy); "
                             "with --robot, two pose variables, 'xy' or 'x,y'")


def plane_of(mech, text: str) -> tuple[int, int]:
    """The pose indices of ``--plane`` for a mechanism: two pose names, ``"x,y"`` or, when
    both are one letter, ``"xy"``.

    Parameters
    ----------
    mech : Mechanism
        The ``--robot`` mechanism.
    text : str
        The option's value.

    Returns
    -------
    tuple of (int, int)
        The indices in ``mech.pose`` of the two variables, in the order given.

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import LINEAR_DELTA
    >>> plane_of(LINEAR_DELTA, "zx"), plane_of(LINEAR_DELTA, "y, z")
    ((2, 0), (1, 2))
    >>> plane_of(LINEAR_DELTA, "xw")
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.exceptions.InputError: --plane 'xw': linear_delta's pose variables are x,
    y, z; give two of them, as 'xy' or 'x,y'
    """
    pose = _names(mech.pose)
    parts = [p.strip() for p in text.split(",")] if "," in text else list(text)
    if len(parts) != 2 or parts[0] == parts[1] or any(p not in pose for p in parts):
        raise InputError(f"--plane {text!r:.40}: {mech.name}'s pose variables are "
                         f"{', '.join(pose)}; give two of them, as 'xy' or 'x,y'")
    return pose.index(parts[0]), pose.index(parts[1])


def robot_circle(args, mech):
    """``(circle, robot, mode)`` for ``--center/--radius/--duration/--plane/--mode``.

    ``mech`` None is the Orthoglide: three centre values and a plane xy, yz or zx, as
    before.  Otherwise one centre value per pose coordinate and the plane by pose names.
    :class:`~orthoglide_cas.base.exceptions.InputError` for values that do not fit.

    Parameters
    ----------
    args : argparse.Namespace
        ``center``, ``radius``, ``duration``, ``plane`` (:func:`add_circle_arguments`), ``mode``.
    mech : Mechanism or None
        The ``--robot`` mechanism (:func:`selected_mechanism`); None: the Orthoglide.

    Returns
    -------
    tuple
        The ``Circle``, the robot (:func:`~orthoglide_cas.cli._common.library_robot`), the
        mode (or ``"+++"``).
    """
    from orthoglide_cas.path.trajectory import Circle

    if mech is None:
        if len(args.center) != 3:
            raise InputError(f"--center for orthoglide takes 3 values (CX CY CZ), got "
                             f"{len(args.center)}")
        if args.plane not in ("xy", "yz", "zx"):
            raise InputError(f"--plane must be one of xy, yz, zx, got {args.plane!r:.40}")
        return (Circle(tuple(args.center), args.radius, args.plane, args.duration),
                library_robot(mech), args.mode or "+++")
    if args.mode is not None and len(args.mode) != len(mech.joints):
        raise InputError(f"--mode for {mech.name} needs {len(mech.joints)} signs, got "
                         f"{args.mode!r}")
    return interface_circle(mech, args.center, args.radius, args.plane, args.duration), \
        library_robot(mech), args.mode


def interface_circle(mech, center, radius, plane: str, duration):
    """The circle of ``--center`` (interface values, φ in rad), ``--radius``, ``--plane``
    (pose names) and ``--duration``, labelled with the values as given.

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import RPR3
    >>> interface_circle(RPR3, [14.92, -1.34, 0.5], 1, "xy", 1).label
    'circle r=1 at [14.92, -1.34, 0.5] (x,y)'
    """
    from orthoglide_cas.path.trajectory import Circle

    pose_values = pose_center(mech, center)
    i, j = plane_of(mech, plane)
    pose = _names(mech.pose)
    shown = ", ".join(f"{v:g}" for v in center)
    label = f"circle r={radius:g} at [{shown}] ({pose[i]},{pose[j]})"
    return Circle(pose_values, radius, (i, j), duration, name=label)


def pose_center(mech, values, option: str = "--center") -> tuple[float, ...]:
    """The pose of ``--center``: one value per interface coordinate (φ in rad for an angle
    pair, :mod:`orthoglide_cas.mechanism.angles`), as the mechanism's pose.

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import RPR3
    >>> [round(v, 4) for v in pose_center(RPR3, [14.92, -1.34, 0.0])]
    [14.92, -1.34, 1.0, 0.0]
    >>> pose_center(RPR3, [1, 2, 3, 4])
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.exceptions.InputError: --center for 3rpr takes 3 values (x y phi), got 4
    """
    from orthoglide_cas.mechanism.angles import interface_names, to_pose

    names = interface_names(mech)
    if len(values) != len(names):
        raise InputError(f"{option} for {mech.name} takes {len(names)} values "
                         f"({' '.join(names)}), got {len(values)}")
    return tuple(float(v) for v in to_pose(mech, list(values)))


def selected_mechanism(args):
    """The mechanism of ``--robot``/``--param``, or None for the Orthoglide's own path.

    Parameters
    ----------
    args : argparse.Namespace
        ``robot`` (a name, a TOML file or None) and ``param`` (:func:`param_assignment` pairs).

    Returns
    -------
    Mechanism or None
        :func:`orthoglide_cas.mechanisms.load` with the ``--param`` set; None: the Orthoglide.

    Raises
    ------
    InputError
        An unknown robot, a malformed file, a parameter it does not have, a parameter twice.

    Examples
    --------
    >>> selected_mechanism(argparse.Namespace(robot="linear_delta", param=[])).name
    'linear_delta'
    """
    from orthoglide_cas import mechanisms

    name = DEFAULT_ROBOT if args.robot is None else args.robot
    params = dict(args.param)
    if len(params) != len(args.param):
        names = [n for n, _ in args.param]
        dup = next(n for n in names if names.count(n) > 1)
        raise InputError(f"--param {dup} is given twice")
    if name == DEFAULT_ROBOT and not params:
        return None
    mech = mechanisms.load(name)
    return _with_params(mech, params) if params else mech


def _with_params(mech, params: dict):
    """``mech.with_params(**params)``, re-solving a numeric home where it has to move."""
    return mech.with_params(rehome=True, **params)


def _names(symbols) -> tuple[str, ...]:
    return tuple(s.name for s in symbols)


def _values(args, names: tuple[str, ...], command: str, robot: str, what: str) -> list:
    if len(args.values) != len(names):
        raise InputError(f"{command} for {robot} takes {len(names)} {what} "
                         f"({' '.join(names)}), got {len(args.values)}")
    return list(args.values)


def robot_command(args, kind: str) -> int | None:
    """Run ``ikp``/``dkp`` for ``--robot``; None (after checking the count and setting the
    Orthoglide's attributes ``x, y, z`` / ``rho1, rho2, rho3``) for today's path.

    Parameters
    ----------
    args : argparse.Namespace
        The ``ikp`` or ``dkp`` arguments (``values``, ``robot``, ``param``, ``mode``, ``json``).
    kind : {"ikp", "dkp"}
        The command.

    Returns
    -------
    int or None
        0 once a mechanism's solutions are printed on stdout; None for the Orthoglide.

    Raises
    ------
    InputError, WorkspaceError, SingularityError
        A wrong number of values or signs; no real solution; infinitely many.
    """
    mech = selected_mechanism(args)
    if mech is None:
        names = ("x", "y", "z") if kind == "ikp" else ("rho1", "rho2", "rho3")
        what = "pose coordinates" if kind == "ikp" else "joint values"
        for n, v in zip(names, _values(args, names, kind, DEFAULT_ROBOT, what), strict=True):
            setattr(args, n, v)
        return None
    return _ikp(args, mech) if kind == "ikp" else _dkp(args, mech)


def _fmt(values) -> str:
    return "[" + ", ".join(f"{float(v):.9g}" for v in values) + "]"


def _keyed(solutions) -> dict:
    """label → solution, a second solution with the same label keyed ``label#2``."""
    out: dict = {}
    for s in solutions:
        key, k = s.label, 1
        while key in out:
            k += 1
            key = f"{s.label}#{k}"
        out[key] = s
    return out


def _solve(solve, mech, values, what: str):
    """``solve(mech, values)``, a singular case (infinitely many solutions) named with the
    mechanism and the input."""
    try:
        return solve(mech, values)
    except SingularityError as exc:
        raise SingularityError(f"{mech.name}: {what}: {exc}") from None


def _ikp(args, mech) -> int:
    import numpy as np

    from orthoglide_cas.kinematics import solvers
    from orthoglide_cas.mechanism.angles import interface_names, to_pose

    pose, joints = interface_names(mech), _names(mech.joints)
    given = np.array(_values(args, pose, "ikp", mech.name, "pose coordinates"))
    X = to_pose(mech, given)
    sols = _solve(solvers.ikp_solutions, mech, X, f"IKP at ({', '.join(pose)}) = {_fmt(given)}")
    if args.mode is not None:
        if len(args.mode) != len(joints):
            raise InputError(f"--mode for {mech.name} needs {len(joints)} signs, got "
                             f"{args.mode!r}")
        sols = [s for s in sols if s.label == args.mode]
    if not sols:
        where = f" on branch {args.mode!r}" if args.mode else ""
        raise WorkspaceError(f"no real inverse kinematics of {mech.name}{where} at "
                             f"({', '.join(pose)}) = {_fmt(given)}")
    default = solvers.home_label(mech, "ikp")
    keyed = _keyed(sols)
    if args.json:
        print(dump_json({"X": X.tolist(), **({"interface": dict(zip(pose, given.tolist(),
                                                                      strict=True))}
                                              if mech.angle_pairs else {}),
                         "solutions": {k: s.value.tolist()
                                                         for k, s in keyed.items()},
                         "default_mode": default,
                         "certified": {k: s.status for k, s in keyed.items()}}))
        return 0
    print(f"{mech.name}: IKP at ({', '.join(pose)}) = {_fmt(given)}: {len(sols)} real "
          "solution(s), label = signs of dF_i/drho_i")
    for k, s in keyed.items():
        mark = "  (default)" if s.label == default else ""
        print(f"{k}  ({', '.join(joints)}) = {_fmt(s.value)}  {s.status}{mark}")
    return 0


def _dkp(args, mech) -> int:
    import numpy as np

    from orthoglide_cas.kinematics import solvers

    pose, joints = _names(mech.pose), _names(mech.joints)
    rho = np.array(_values(args, joints, "dkp", mech.name, "joint values"))
    sols = _solve(solvers.dkp_solutions, mech, rho, f"DKP at ({', '.join(joints)}) = "
                  f"{_fmt(rho)}")
    if not sols:
        raise WorkspaceError(f"no real direct kinematics of {mech.name} at "
                             f"({', '.join(joints)}) = {_fmt(rho)}")
    default = solvers.home_label(mech, "dkp")
    pairs = mech.angle_pairs
    labels = [s.label for s in sols]
    # a cuspidal robot: the sign of det A does not tell its assembly modes apart, so no
    # solution is "the default", and the modes are numbered (by φ, then the pose)
    cuspidal = len(set(labels)) < len(labels)
    if cuspidal:
        sols = sorted(sols, key=lambda s: (angles(pairs, s.value), tuple(s.value)))
    if args.json:
        print(dump_json({"rho": rho.tolist(), "solutions": [
            {**({"mode": k + 1} if cuspidal else {}), "assembly": s.label,
             "X": s.value.tolist(), **({"phi": angles(pairs, s.value)} if pairs else {}),
             "default": s.label == default and not cuspidal, "certified": s.status}
            for k, s in enumerate(sols)]}))
        return 0
    order = "phi, then the pose" if pairs else "the pose"
    print(f"{mech.name}: DKP at ({', '.join(joints)}) = {_fmt(rho)}: {len(sols)} real "
          "solution(s), label = sign of det A"
          + (f" (the same label for several modes: the modes are numbered by {order})"
             if cuspidal else "")
          + ("; 0: det A rounds to 0 in floats, its sign not decided" if "0" in labels
             else ""))
    for k, s in enumerate(sols):
        mark = "  (default)" if s.label == default and not cuspidal else ""
        shown = "".join(f"  phi({pose[i]},{pose[j]}) = {a:.9g} rad" for (i, j), a in
                        zip(pairs, angles(pairs, s.value), strict=True))
        key = f"{k + 1} ({s.label})" if cuspidal else s.label
        print(f"{key}  ({', '.join(pose)}) = {_fmt(s.value)}{shown}  {s.status}{mark}")
    return 0


#: ``errors --json`` keys that name mm, and their unit-neutral names for a mechanism.
_UNIT_FREE_KEYS = {"max_mm": "max", "mean_mm": "mean", "worst_case_max_mm": "worst_case_max",
                   "worst_case_mean_mm": "worst_case_mean", "joint_errors_mm": "joint_errors",
                   "joint_positions_mm": "joint_positions",
                   "joint_velocities_mm_s": "joint_velocities",
                   "joint_accelerations_mm_s2": "joint_accelerations"}


def errors_json(mech, motion, res) -> dict:
    """``errors --json`` for a mechanism: unit-neutral keys, and ``units`` from its variables
    (:mod:`orthoglide_cas.mechanism.actuators`: an angle in rad, a length in mm).

    Parameters
    ----------
    mech : Mechanism
    motion : JointMotion
    res : TrajectoryErrors

    Returns
    -------
    dict

    Examples
    --------
    >>> from orthoglide_cas.errors import trajectory_errors
    >>> from orthoglide_cas.mechanisms import RPR3
    >>> from orthoglide_cas.path.trajectory import joint_motion
    >>> circle = interface_circle(RPR3, [14.92, -1.34, 0.5], 0.2, "xy", 1)
    >>> m = joint_motion(circle, samples=21, robot=RPR3)
    >>> out = errors_json(RPR3, m, trajectory_errors(m))
    >>> out["units"]["axes"], "max_mm" in out, out["actuator_limits"]["note"]
    ({'x': 'mm', 'y': 'mm', 'phi': 'rad'}, False, 'no actuator limits declared')
    """
    from orthoglide_cas.mechanism.actuators import joint_units, pose_units

    axes, joints = list(res.axes), list(_names(mech.joints))
    ju = joint_units(mech)
    out = {"robot": mech.name, "pose": list(_names(mech.pose)), "axes": axes,
           "joints": joints, "mode": motion.mode, "feasibility": motion.feasibility}
    for key, value in res.as_dict().items():
        out[_UNIT_FREE_KEYS.get(key, key)] = value
    out["convention"] = ("value = scale * Eq.15 output (k's as printed, joint rates in the "
                         "joints' units per s and per s^2), each axis in its unit (units.axes)")
    out["units"] = {"axes": dict(zip(axes, pose_units(mech), strict=True)),
                    "joints": dict(zip(joints, ju, strict=True)),
                    "joint_velocities": {j: f"{u}/s" for j, u in zip(joints, ju, strict=True)},
                    "joint_accelerations": {j: f"{u}/s^2"
                                            for j, u in zip(joints, ju, strict=True)}}
    return out


def angles(pairs, X) -> list[float]:
    """φ = atan2(sin, cos) in (−π, π] for each (cosine, sine) pose pair of ``X``.

    Parameters
    ----------
    pairs : sequence of (int, int)
        The (cosine, sine) indices (:attr:`~orthoglide_cas.mechanism.Mechanism.angle_pairs`).
    X : sequence of float
        A pose.

    Returns
    -------
    list of float
        One angle (rad) per pair.

    Examples
    --------
    >>> angles(((0, 1),), [-1.0, -0.0])
    [3.141592653589793]
    """
    out = []
    for i, j in pairs:
        a = math.atan2(float(X[j]), float(X[i]))
        out.append(a + 2 * math.pi if a <= -math.pi else a)
    return out


# ----------------------------------------------------------------------------------------
# eliminate
# ----------------------------------------------------------------------------------------

def robot_projections(args) -> list:
    """The ``eliminate`` projections of ``--robot``: one of :data:`ROBOT_PROJECTIONS`,
    ``trajectory`` or ``dkp`` (:mod:`orthoglide_cas.analysis.robot_projection`,
    :mod:`orthoglide_cas.analysis.dkp_projection`).

    Parameters
    ----------
    args : argparse.Namespace
        The ``eliminate`` arguments.

    Returns
    -------
    list of RobotProjection
        One projection, labelled with the robot.

    Raises
    ------
    InputError
        ``--robot``/``--param`` with one of the Orthoglide's own projections, or options
        that do not apply.
    """
    from orthoglide_cas import mechanisms
    from orthoglide_cas.analysis.robot_projection import robot_projection

    if args.name in ROBOT_ONLY_PROJECTIONS:
        return [_dkp_projection(args)]
    if getattr(args, "joints", None) is not None:
        raise InputError("--joints only applies to 'dkp' with --robot")
    if args.name not in ROBOT_PROJECTIONS and args.name != "trajectory":
        raise InputError(f"--robot/--param apply to {', '.join(ROBOT_PROJECTIONS)}, dkp and "
                         f"trajectory; '{args.name}' is the Orthoglide's (use --l)")
    if args.name != "trajectory" and (args.center is not None or args.trajectory):
        raise InputError("--center/--trajectory only apply to 'trajectory'")
    if args.l != DEFAULT_LENGTH:
        raise InputError(f"--l applies to the Orthoglide's projections; with {args.name} use "
                         "--param l=VALUE")
    mech = selected_mechanism(args) or mechanisms.get(DEFAULT_ROBOT)
    options = {"engine": args.engine, "cache": not args.no_cache}
    if args.name == "trajectory":
        return [robot_projection(mech, "trajectory", circle=_robot_circle(args, mech),
                                 **options)]
    if mech.algebraic_params and (getattr(args, "verify", False) or
                                  getattr(args, "latex", False)):
        names = ", ".join(s.name for s in mech.algebraic_params)
        raise InputError(f"--verify and --latex apply to projections over Q; {mech.name}'s is "
                         f"over Q({names}) (use the text or --json output)")
    return [robot_projection(mech, args.name, **options)]


def _robot_circle(args, mech):
    """The circle of ``--center/--radius/--plane/--duration`` for a mechanism's trajectory."""
    if args.center is None or args.trajectory:
        raise InputError(f"the trajectory projection of {mech.name} takes --center (one value "
                         f"per pose coordinate: {' '.join(_names(mech.pose))}); --trajectory "
                         "names the Orthoglide's circles")
    return interface_circle(mech, args.center, args.radius, args.plane, args.duration)


def _dkp_projection(args):
    """``eliminate dkp --robot R [--joints ...]``: the DKP's univariate and its factors."""
    from orthoglide_cas import mechanisms
    from orthoglide_cas.analysis.dkp_projection import dkp_projection

    if args.center is not None or args.trajectory:
        raise InputError("--center/--trajectory only apply to 'trajectory'")
    mech = selected_mechanism(args) or mechanisms.get(DEFAULT_ROBOT)
    return dkp_projection(mech, getattr(args, "joints", None), engine=args.engine,
                          cache=not args.no_cache, what="--joints")


# ----------------------------------------------------------------------------------------
# robots
# ----------------------------------------------------------------------------------------

def describe(mech) -> dict:
    """A mechanism as JSON-able text: names, and exact values as strings.

    Parameters
    ----------
    mech : Mechanism
        Any mechanism.

    Returns
    -------
    dict
        ``name``, ``joints``, ``pose``, ``params``, ``home``, ``constraints``, ``relations``.

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import ORTHOGLIDE
    >>> d = describe(ORTHOGLIDE)
    >>> d["joints"], d["params"], d["home"]["rho1"]
    (['rho1', 'rho2', 'rho3'], {'l': '310'}, '310')
    """
    point = mech.home_point
    return {"name": mech.name, "joints": list(_names(mech.joints)),
            "pose": list(_names(mech.pose)),
            "params": {k: str(v) for k, v in mech.params.items()},
            "home": {s.name: str(point[s]) for s in (*mech.pose, *mech.joints)},
            "constraints": [str(e) for e in mech.constraints],
            "relations": [str(e) for e in mech.relations]}


def _cmd_robots(args) -> int:
    from orthoglide_cas import mechanisms

    robots = [describe(mechanisms.BUILTINS[n]) for n in sorted(mechanisms.BUILTINS)]
    if args.json:
        print(dump_json(robots))
        return 0
    for r in robots:
        params = ", ".join(f"{k} = {v}" for k, v in r["params"].items())
        home = ", ".join(f"{k} = {v}" for k, v in r["home"].items())
        print(f"{r['name']}: joints {', '.join(r['joints'])}; pose {', '.join(r['pose'])}; "
              f"params {params or '-'}")
        print(f"  home {home}")
    return 0


def register(subparsers) -> None:
    """Add the ``robots`` parser.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        What ``ArgumentParser.add_subparsers`` returned (:func:`orthoglide_cas.cli.build_parser`).

    Examples
    --------
    >>> from orthoglide_cas.cli import build_parser
    >>> build_parser().parse_args(["robots", "--json"]).json
    True
    """
    p = subparsers.add_parser("robots", help="the built-in mechanisms (for --robot)",
                              description="The built-in mechanisms: joints, pose, parameters "
                                          "and home, exact. --robot also takes a TOML "
                                          "mechanism file (docs/mechanisms.md).")
    p.add_argument("--json", action="store_true", help="one JSON list on stdout")
    p.set_defaults(func=_cmd_robots)
