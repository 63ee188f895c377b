"""Analyses of a mechanism's solution sets: assembly modes and cuspidal changes."""

#: The layer's public modules (``from orthoglide_cas.analysis import *``
#: imports them).
__all__ = ["assembly_modes", "cuspidal", "dkp_projection", "nearest_cusp", "robot_projection"]
