"""orthoglide-cas: exact, certified and fast accuracy analysis of the Orthoglide.

``import orthoglide_cas as og`` gives one story, in this order:

1. a robot: a ``Mechanism``, a built-in (``ORTHOGLIDE``, ``LINEAR_DELTA``, ``RPR3``), one of
   their families (``make_orthoglide``, ``make_linear_delta``, ``make_3rpr``) or a TOML file
   (``load``);
2. its kinematics, robot first and coordinate first: ``ikp``, ``dkp``, ``ikp_all``,
   ``dkp_all`` (those of :mod:`orthoglide_cas.kinematics.solvers`: for the Orthoglide, its
   closed forms, bit for bit);
3. a trajectory (``QuinticTimeLaw``, ``Circle``, ``Segment``, ``paper_trajectory``,
   ``paper_trajectories``), the joint motion along it (``joint_motion``) and the actuator
   limits (``check_limits``);
4. the joint errors of an ``ErrorModel`` (the paper's ``PAPER_MODEL``) projected onto the tool
   (``trajectory_errors``);
5. the exact eliminations (``eliminate``, ``Elimination``) and the certificates
   (``certify_trajectory``, ``certify_path``, ``certify_extrema``, ``certify_ikp``,
   ``certify_dkp``);
6. the design tools (``compute_map``, ``place``) and the paper's whole pipeline
   (``reproduce``);
7. the errors raised: ``OrthoglideError`` and its ``InputError``, ``WorkspaceError``,
   ``SingularityError``.

Every stage that takes a ``robot`` gives the same numbers for ``ORTHOGLIDE`` as for its
default (``tests/test_face.py``).  Everything else (the Orthoglide's Jacobians and rates,
the ``Orthoglide`` record with its actuator limits, grids, fitting, …) is in the
sub-packages, one per layer (:mod:`orthoglide_cas.kinematics`, :mod:`orthoglide_cas.mechanisms`,
:mod:`orthoglide_cas.errors`, :mod:`orthoglide_cas.maps`, …).

Examples
--------
>>> import orthoglide_cas as og
>>> og.ikp(og.ORTHOGLIDE, [0, 0, 0])
array([310., 310., 310.])
>>> og.dkp(og.ORTHOGLIDE, [310.0, 310.0, 310.0]).round(9) + 0.0
array([0., 0., 0.])
>>> motion = og.joint_motion(og.paper_trajectory("T5"), samples=201, robot=og.ORTHOGLIDE)
>>> og.check_limits(motion, og.ORTHOGLIDE).ok
True
>>> [round(v, 2) for v in og.trajectory_errors(motion, robot=og.ORTHOGLIDE).max_mm]
[2.97, 3.2, 2.53]
"""

from orthoglide_cas.algebra.elimination import Elimination, eliminate
from orthoglide_cas.base.exceptions import (
    InputError,
    OrthoglideError,
    SingularityError,
    WorkspaceError,
)
from orthoglide_cas.base.version import __version__
from orthoglide_cas.certify import (
    certify_dkp,
    certify_extrema,
    certify_ikp,
    certify_path,
    certify_trajectory,
)
from orthoglide_cas.errors import PAPER_MODEL, ErrorModel, trajectory_errors
from orthoglide_cas.kinematics.solvers import dkp, dkp_all, ikp, ikp_all
from orthoglide_cas.maps.accuracy_map import compute_map
from orthoglide_cas.maps.placement import place
from orthoglide_cas.mechanism import Mechanism
from orthoglide_cas.mechanisms import (
    ORTHOGLIDE,
    load,
    make_3rpr,
    make_linear_delta,
    make_orthoglide,
)
from orthoglide_cas.path.trajectory import (
    Circle,
    QuinticTimeLaw,
    Segment,
    check_limits,
    joint_motion,
    paper_trajectories,
    paper_trajectory,
)

__all__ = [
    "__version__",
    # a robot
    "Mechanism", "ORTHOGLIDE", "LINEAR_DELTA", "RPR3",
    "make_orthoglide", "make_linear_delta", "make_3rpr", "load",
    # its kinematics, robot first
    "ikp", "dkp", "ikp_all", "dkp_all",
    # a trajectory and the joint motion along it
    "QuinticTimeLaw", "Circle", "Segment", "paper_trajectory", "paper_trajectories",
    "joint_motion", "check_limits",
    # the errors at the tool
    "ErrorModel", "PAPER_MODEL", "trajectory_errors",
    # exact eliminations and certificates
    "eliminate", "Elimination",
    "certify_trajectory", "certify_path", "certify_extrema", "certify_ikp", "certify_dkp",
    # design tools and the paper's pipeline
    "compute_map", "place", "reproduce",
    # what is raised
    "OrthoglideError", "InputError", "WorkspaceError", "SingularityError",
]


def __getattr__(name: str):
    """``og.reproduce`` is :func:`orthoglide_cas.report.reproduce`, imported when first used;
    ``og.LINEAR_DELTA`` and ``og.RPR3`` are built when first used.

    The report draws figures, and the built-ins derive their exact Jacobians: that is left to
    the first use, so that ``import orthoglide_cas`` stays quick.
    """
    if name == "reproduce":
        from orthoglide_cas.report import reproduce

        globals()["reproduce"] = reproduce
        return reproduce
    if name in ("LINEAR_DELTA", "RPR3"):
        from orthoglide_cas import mechanisms

        globals()[name] = value = getattr(mechanisms, name)
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
