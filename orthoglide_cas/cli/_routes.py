"""The CLI's one choice of robot: how the commands show the ``--robot`` selection, as data.

:func:`target` turns what ``--robot``/``--param`` selected
(:func:`orthoglide_cas.cli.robot.selected_mechanism`) into a :class:`Target`: the mechanism
the library is given and the :class:`View` the commands show it in.  Without ``--robot`` (or
with ``--robot orthoglide`` and no ``--param``) that is the built-in Orthoglide
(:data:`orthoglide_cas.mechanisms.ORTHOGLIDE`) in :data:`ORTHOGLIDE_VIEW`, its outputs as they
were before ``--robot`` existed: no robot name, joints numbered, circles in the planes of
cyclic pose names (xy, yz, zx), the eight working modes of its closed forms.  Any other
selection is shown by its own variables in :data:`GENERIC_VIEW`
(:mod:`orthoglide_cas.cli._mechanism`).  This is the only module of the CLI that makes the
choice; the numbers are the library's either way (which routes the Orthoglide through its
closed forms by :func:`orthoglide_cas.mechanisms.orthoglide.resolve`).

Examples
--------
>>> from orthoglide_cas.mechanisms import LINEAR_DELTA
>>> [(t.mech.name, t.view.name) for t in (target(None), target(LINEAR_DELTA))]
[('orthoglide', 'orthoglide'), ('linear_delta', 'generic')]
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.base.jsonio import dump_json
from orthoglide_cas.cli import _mechanism as generic
from orthoglide_cas.mechanism import Mechanism

__all__ = ["View", "Target", "ORTHOGLIDE_VIEW", "GENERIC_VIEW", "target", "cyclic_planes"]


@dataclass(frozen=True)
class View:
    """How the commands show one robot, chosen once by :func:`target`.

    Every callable takes the mechanism first, with the same signature in both views.

    Attributes
    ----------
    name : str
        ``"orthoglide"`` or ``"generic"``.
    title : callable
        ``(mech) → str``: the robot's name where the outputs name it (``""``: the
        Orthoglide's outputs, which predate ``--robot``).
    joint_names : callable
        ``(mech) → tuple of str``: the joints as the text names them.
    circle : callable
        ``(mech, center, radius, plane, duration) → Circle``: the circle of ``--center``,
        ``--radius``, ``--plane`` and ``--duration``, the values checked against the robot.
    circle_plane : callable
        ``(mech, text, option) → plane``: a plane option as the library takes it.
    nargs : callable
        ``(mech) → int or None``: the values ``certify --center`` takes at parse time (the
        Orthoglide's three, as argparse's ``nargs=3`` did), None for a count checked with
        the mechanism's variables.
    errors_json : callable
        ``(mech, motion, res) → dict``: the ``errors --json`` object.
    ikp, dkp : callable
        ``(args, mech) → int``: the ``ikp`` / ``dkp`` subcommands (the exit status).
    engines : tuple of str
        The ``map --engine`` values: the generated C is the Orthoglide's (a stand-in until
        :mod:`orthoglide_cas.maps` tells a robot's engines itself).
    """

    name: str
    title: Callable
    joint_names: Callable
    circle: Callable
    circle_plane: Callable
    nargs: Callable
    errors_json: Callable
    ikp: Callable
    dkp: Callable
    engines: tuple[str, ...]


@dataclass(frozen=True)
class Target:
    """The ``--robot`` selection: the mechanism and its :class:`View`.

    Attributes
    ----------
    mech : Mechanism
        What the library is given (the built-in Orthoglide without ``--robot``).
    view : View
        How the commands show it.
    """

    mech: Mechanism
    view: View


def cyclic_planes(mech) -> tuple[str, ...]:
    """The planes of consecutive pose names, cyclically: ``xy``, ``yz``, ``zx`` for a pose
    ``x, y, z`` (the Orthoglide's ``--plane`` values).

    Parameters
    ----------
    mech : Mechanism

    Returns
    -------
    tuple of str

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import ORTHOGLIDE
    >>> cyclic_planes(ORTHOGLIDE)
    ('xy', 'yz', 'zx')
    """
    pose = generic.symbol_names(mech.pose)
    return tuple(pose[k] + pose[(k + 1) % len(pose)] for k in range(len(pose)))


# ----------------------------------------------------------------------------------------
# the Orthoglide's outputs, as before --robot
# ----------------------------------------------------------------------------------------

def _joint_numbers(mech) -> tuple[str, ...]:
    return tuple(f"joint {k + 1}" for k in range(len(mech.joints)))


def _cyclic_plane(mech, text: str, option: str) -> str:
    planes = cyclic_planes(mech)
    if text not in planes:
        raise InputError(f"{option} must be one of {', '.join(planes)}, got {text!r:.40}")
    return text


def _pose_circle(mech, center, radius, plane: str, duration):
    """The circle in the pose itself (three values, CX CY CZ) and a cyclic plane."""
    from orthoglide_cas.mechanism.angles import interface_names
    from orthoglide_cas.path.trajectory import Circle

    names = interface_names(mech)
    if len(center) != len(names):
        raise InputError(f"--center for {mech.name} takes {len(names)} values "
                         f"({' '.join('C' + n.upper() for n in names)}), got {len(center)}")
    return Circle(tuple(center), radius, _cyclic_plane(mech, plane, "--plane"), duration)


def _closed_ikp(args, mech) -> int:
    """Every working mode of the closed forms (``--mode``: one), the default marked."""
    from orthoglide_cas.errors.modes import mode_label
    from orthoglide_cas.kinematics import WORKING_MODES, ikp, mode_string
    from orthoglide_cas.mechanism.angles import interface_names

    names = interface_names(mech)
    X = np.array(generic.values_of(args, names, "ikp", mech.name, "pose coordinates"))
    modes = [args.mode] if args.mode else [mode_string(m) for m in WORKING_MODES]
    sols = {m: ikp(X, m, robot=mech).tolist() for m in modes}
    default = mode_label(None, mech)
    if args.json:
        print(dump_json({"X": X.tolist(), "solutions": sols, "default_mode": default}))
        return 0
    for m, rho in sols.items():
        mark = "  (default)" if m == default else ""
        print(f"{m}  rho = [{', '.join(f'{v:.9g}' for v in rho)}]{mark}")
    return 0


def _closed_dkp(args, mech) -> int:
    """Both assembly modes of the closed forms, keyed by the sign of det(A)."""
    from orthoglide_cas.kinematics import DEFAULT_ASSEMBLY, dkp_all

    joints = generic.symbol_names(mech.joints)
    rho = np.array(generic.values_of(args, joints, "dkp", mech.name, "joint values"))
    sols = {a: X.tolist() for a, X in dkp_all(rho, robot=mech).items()}
    if args.json:
        print(dump_json({
            "rho": rho.tolist(),
            "solutions": [{"assembly": a, "sign_det_A": a, "X": X,
                           "default": a == DEFAULT_ASSEMBLY} for a, X in sols.items()],
        }))
        return 0
    for a, X in sols.items():
        mark = "  (default)" if a == DEFAULT_ASSEMBLY else ""
        print(f"det(A) {'<' if a < 0 else '>'} 0  X = [{', '.join(f'{v:.9g}' for v in X)}]"
              f"{mark}")
    return 0


#: The built-in Orthoglide without ``--robot``: its outputs as they were before it.
ORTHOGLIDE_VIEW = View(
    "orthoglide", title=lambda mech: "", joint_names=_joint_numbers, circle=_pose_circle,
    circle_plane=_cyclic_plane, nargs=lambda mech: len(mech.pose),
    errors_json=lambda mech, motion, res: res.as_dict(), ikp=_closed_ikp, dkp=_closed_dkp,
    engines=("numpy", "c"))

#: Any other selection, shown by its own variables (:mod:`orthoglide_cas.cli._mechanism`).
GENERIC_VIEW = View(
    "generic", title=lambda mech: mech.name, joint_names=lambda mech: generic.symbol_names(
        mech.joints), circle=generic.interface_circle,
    circle_plane=lambda mech, text, option: generic.plane_of(mech, text),
    nargs=lambda mech: None, errors_json=generic.errors_json, ikp=generic.mechanism_ikp,
    dkp=generic.mechanism_dkp, engines=("numpy",))


def target(mech: Mechanism | None) -> Target:
    """The :class:`Target` of a ``--robot`` selection: the one place the CLI tells the
    Orthoglide's outputs from another robot's.

    Parameters
    ----------
    mech : Mechanism or None
        :func:`orthoglide_cas.cli.robot.selected_mechanism`: None without ``--robot`` (or
        with ``--robot orthoglide`` and no ``--param``).

    Returns
    -------
    Target
        The built-in Orthoglide in :data:`ORTHOGLIDE_VIEW` for None, else ``mech`` in
        :data:`GENERIC_VIEW`.

    Examples
    --------
    >>> t = target(None)
    >>> t.view.title(t.mech), t.view.joint_names(t.mech), cyclic_planes(t.mech)
    ('', ('joint 1', 'joint 2', 'joint 3'), ('xy', 'yz', 'zx'))
    """
    if mech is None:  # no --robot: the built-in Orthoglide, shown as before --robot
        from orthoglide_cas.mechanisms import ORTHOGLIDE

        return Target(ORTHOGLIDE, ORTHOGLIDE_VIEW)
    return Target(mech, GENERIC_VIEW)
