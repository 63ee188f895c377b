"""orthoglide-cas: exact, certified and fast accuracy analysis of the Orthoglide.

Examples
--------
>>> import orthoglide_cas as og
>>> og.ikp([0.0, 0.0, 0.0]).tolist()
[310.0, 310.0, 310.0]
"""

from orthoglide_cas.algebra.elimination import ENGINES, Elimination, eliminate  # noqa: E402
from orthoglide_cas.base.exceptions import (  # noqa: E402
    InputError,
    OrthoglideError,
    SingularityError,
    WorkspaceError,
)
from orthoglide_cas.base.version import __version__  # noqa: E402
from orthoglide_cas.certify import (  # noqa: E402  # noqa: E402
    certify_dkp,
    certify_extrema,
    certify_ikp,
    certify_path,
    certify_trajectory,
)
from orthoglide_cas.errors import (  # noqa: E402  # noqa: E402
    PAPER_MODEL,
    PAPER_SCALE,
    ErrorModel,
    exact_errors,
    joint_errors,
    project_rss,
    project_worst_case,
    trajectory_errors,
)
from orthoglide_cas.errors.fitting import compare_models, fit_error_model, read_measurements  # noqa: E402
from orthoglide_cas.kinematics import (  # noqa: E402  # noqa: E402
    DEFAULT_ASSEMBLY,
    DEFAULT_MODE,
    WORKING_MODES,
    det_a,
    det_b,
    dkp,
    dkp_all,
    dx_drho,
    ikp,
    ikp_all,
    jacobian_a,
    jacobian_b,
    joint_accelerations,
    joint_velocities,
)
from orthoglide_cas.kinematics.singularity import epsilon, xi  # noqa: E402
from orthoglide_cas.maps.accuracy_map import box_grid, compute_map, plane_grid  # noqa: E402
from orthoglide_cas.maps.placement import place  # noqa: E402
from orthoglide_cas.mechanism import Mechanism  # noqa: E402
from orthoglide_cas.mechanisms._orthoglide_model import (  # noqa: E402
    ORTHOGLIDE,
    ActuatorLimits,
    Orthoglide,
    constraints,
)
from orthoglide_cas.path.trajectory import (  # noqa: E402  # noqa: E402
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
    "ActuatorLimits", "Orthoglide", "ORTHOGLIDE", "constraints", "Mechanism",
    "WORKING_MODES", "DEFAULT_MODE", "DEFAULT_ASSEMBLY",
    "ikp", "ikp_all", "dkp", "dkp_all", "jacobian_a", "jacobian_b", "det_a", "det_b", "dx_drho",
    "joint_velocities", "joint_accelerations",
    "QuinticTimeLaw", "Circle", "Segment", "paper_trajectory", "paper_trajectories",
    "joint_motion", "check_limits",
    "ErrorModel", "PAPER_MODEL", "PAPER_SCALE", "joint_errors", "project_rss",
    "project_worst_case", "exact_errors", "trajectory_errors",
    "OrthoglideError", "InputError", "WorkspaceError", "SingularityError",
    "read_measurements", "fit_error_model", "compare_models",
    "plane_grid", "box_grid", "compute_map", "place",
    "eliminate", "Elimination", "ENGINES", "epsilon", "xi",
    "certify_trajectory", "certify_path", "certify_extrema", "certify_ikp", "certify_dkp",
]
