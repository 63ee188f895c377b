"""Paths in pose space: time laws, circles and segments, joint motion, feasibility and the
trajectory projections (Upsilon)."""

#: The layer's public modules (``from orthoglide_cas.path import *``
#: imports them).
__all__ = ["feasibility", "projections", "trajectory"]
