"""Paths in pose space: time laws, circles and segments, joint motion, feasibility and the
trajectory projections (Upsilon)."""
