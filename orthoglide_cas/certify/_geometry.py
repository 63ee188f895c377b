"""The Orthoglide's legs on balls: ``v_i = X - ρ_i e_i`` and ``det(A) = 8 v_1 · (v_2 × v_3)``.

Shared by the Taylor forms of a path, the DKP point certificates and the ε identity.
"""

from __future__ import annotations


def _cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def _legs(X, rho):
    """The leg vectors v_i = X - rho_i e_i (balls)."""
    return [[(X[j] - rho[i]) if j == i else X[j] for j in range(3)] for i in range(3)]


def _det_a(v):
    """det(A) = 8 v_1 . (v_2 x v_3) from the legs."""
    cr = _cross(v[1], v[2])
    return 8 * (v[0][0] * cr[0] + v[0][1] * cr[1] + v[0][2] * cr[2])
