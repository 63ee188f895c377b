"""orthoglide-cas: exact, certified and fast accuracy analysis of the Orthoglide.

Examples
--------
>>> import orthoglide_cas as og
>>> og.ikp([0.0, 0.0, 0.0]).tolist()
[310.0, 310.0, 310.0]
"""

__version__ = "0.1.0"

from .accuracy_map import box_grid, compute_map, plane_grid  # noqa: E402
from .certify import (  # noqa: E402
    certify_dkp,
    certify_extrema,
    certify_ikp,
    certify_path,
    certify_trajectory,
)
from .elimination import ENGINES, Elimination, eliminate  # noqa: E402
from .errors import (  # noqa: E402
    PAPER_MODEL,
    PAPER_SCALE,
    ErrorModel,
    exact_errors,
    joint_errors,
    project_rss,
    project_worst_case,
    trajectory_errors,
)
from .exceptions import InputError, OrthoglideError, SingularityError, WorkspaceError  # noqa: E402
from .fitting import compare_models, fit_error_model, read_measurements  # noqa: E402
from .kinematics import (  # noqa: E402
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
from .mechanism import Mechanism  # noqa: E402
from .model import ORTHOGLIDE, ActuatorLimits, Orthoglide, constraints  # noqa: E402
from .placement import place  # noqa: E402
from .singularity import epsilon, xi  # noqa: E402
from .trajectory import (  # noqa: E402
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
