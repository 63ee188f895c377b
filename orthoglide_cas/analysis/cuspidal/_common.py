"""Small helpers shared by the parts of :mod:`orthoglide_cas.analysis.cuspidal` (private): the
``flint.ctx.prec`` context manager, the mechanism check and a joint's index."""

from __future__ import annotations

import numpy as np

from orthoglide_cas.algebra.balls import working_precision as _precision  # noqa: F401 (the parts' name)
from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.mechanism import Mechanism


def _check_mech(mech) -> Mechanism:
    if not isinstance(mech, Mechanism):
        raise InputError(f"mech must be a Mechanism, got {type(mech).__name__}")
    return mech


def _joint_index(mech: Mechanism, joint) -> int:
    names = [j.name for j in mech.joints]
    if isinstance(joint, str) and joint in names:
        return names.index(joint)
    if isinstance(joint, int | np.integer) and not isinstance(joint, bool) \
            and 0 <= int(joint) < len(names):
        return int(joint)
    raise InputError(f"joint must be one of {', '.join(names)} (or its index), got {joint!r:.40}")
