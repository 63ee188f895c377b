"""The singular set of a 3-RPR section, sampled in floats for figures (private part of
:mod:`orthoglide_cas.analysis.cuspidal`): :class:`SingularTrace` and :func:`singular_trace`; not a
proof."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from orthoglide_cas.analysis.cuspidal._common import _check_mech, _joint_index
from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.base.numbers import exact_rational
from orthoglide_cas.mechanism import Mechanism


@dataclass(frozen=True, eq=False)
class SingularTrace:
    """Points of the pose-space singular set ``det A = 0`` with one 3-RPR joint fixed, and
    their image in joint space (floats, for drawing: not certified).

    With ``ρ_i`` fixed the platform point ``B_i`` lies on the circle of radius ``ρ_i``
    around ``A_i``: a pose is ``(θ, φ)``, ``θ`` the polar angle of ``A_iB_i``.

    Attributes
    ----------
    index : int
        The fixed joint.
    value : float
        Its value (mm).
    theta, phi : numpy.ndarray
        rad, one entry per point.
    poses : numpy.ndarray, shape (4, n)
    joints : numpy.ndarray, shape (3, n)
        The joints of each singular pose (mm): the section's singular curve.
    """

    index: int
    value: float
    theta: np.ndarray
    phi: np.ndarray
    poses: np.ndarray
    joints: np.ndarray
    base: np.ndarray = field(default_factory=lambda: np.zeros(2))
    platform: np.ndarray = field(default_factory=lambda: np.zeros(2))

    def leg_angle(self, poses) -> np.ndarray:
        """θ of the fixed leg ``A_iB_i`` (rad, in [0, 2π)) at poses ``(x, y, c, s)``.

        Examples
        --------
        >>> from orthoglide_cas.mechanisms import RPR3
        >>> tr = singular_trace(RPR3, phis=[0.0])
        >>> bool(np.allclose(tr.leg_angle(tr.poses), tr.theta))
        True
        """
        x, y, c, s = np.asarray(poses, dtype=float)
        b = self.platform
        bx = x + c * b[0] - s * b[1]
        by = y + s * b[0] + c * b[1]
        return np.mod(np.arctan2(by - self.base[1], bx - self.base[0]), 2 * np.pi)


def _leg_geometry(mech: Mechanism, i: int) -> tuple[np.ndarray, np.ndarray]:
    """``A_i`` and ``b_i`` (platform point in the platform frame) of a 3-RPR, as floats."""
    vals = {k.name: float(v) for k, v in mech.param_values.items()}
    try:
        a = np.array([vals[f"a{i + 1}x"], vals[f"a{i + 1}y"]])
        b = np.zeros(2) if i == 0 else np.array([vals[f"b{i + 1}x"], vals[f"b{i + 1}y"]])
    except KeyError:
        raise InputError(f"{mech.name}: the singular trace needs a 3-RPR of "
                         "mechanisms.make_3rpr (parameters a1x ... b3y)") from None
    return a, b


def singular_trace(mech: Mechanism, joint="rho1", value="14.98", *,
                   phis=None) -> SingularTrace:
    """The singular set of a section ``joint = value`` of a 3-RPR, sampled in floats.

    At fixed φ the leg's platform point runs over its circle (``B_i = A_i + ρ_i (cos θ,
    sin θ)``), and det A_square, a polynomial of degree at most 3 in ``(x, y)``, is a
    trigonometric polynomial of degree at most 3 in θ: its coefficients come from 16 samples
    (FFT; the higher ones vanish to rounding, checked), its zeros from the roots on the unit
    circle of ``z³ det(z)`` (``z = e^{iθ}``), polished by Newton.  Each singular pose is mapped
    to its joints (``ρ_j = |B_j − A_j|``).  For a figure, not a proof.

    Parameters
    ----------
    mech : Mechanism
        A 3-RPR (:func:`~orthoglide_cas.mechanisms.make_3rpr`).
    joint, value
        The fixed joint and its value (mm).
    phis : array_like, optional
        rad (default 4000 values over (−π, π]).

    Returns
    -------
    SingularTrace
        The singular poses and their joints, in floats.

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import RPR3
    >>> tr = singular_trace(RPR3, "rho1", 14.98, phis=[0.0, 0.5])
    >>> tr.joints.shape[0], bool(np.allclose(tr.joints[0], 14.98))
    (3, True)
    >>> bool(np.all(np.abs(RPR3.det_a(tr.poses, tr.joints)) < 1e-6 * 14.98**3))
    True
    """
    _check_mech(mech)
    if len(mech.joints) != 3 or len(mech.pose) != 4 or (2, 3) not in mech.angle_pairs:
        raise InputError(f"{mech.name}: the singular trace needs a 3-RPR (pose x, y, c, s)")
    i = _joint_index(mech, joint)
    rho_i = float(exact_rational(value, "value", positive=True))
    a, b = _leg_geometry(mech, i)
    phi = np.linspace(-np.pi, np.pi, 4001)[1:] if phis is None else \
        np.asarray(phis, dtype=float).ravel()

    def poses(ph, th):
        c, s = np.cos(ph), np.sin(ph)
        x = a[0] + rho_i * np.cos(th) - (c * b[0] - s * b[1])
        y = a[1] + rho_i * np.sin(th) - (s * b[0] + c * b[1])
        return np.stack([x, y, c, s])

    def det(ph, th):
        X = poses(ph, th).reshape(4, -1)
        rho = np.sqrt(np.maximum(-mech.constraint_values(X, np.zeros((3, X.shape[1]))), 0.0))
        return mech.det_a(X, rho).reshape(np.shape(th))

    m = 16
    th = 2 * np.pi * np.arange(m) / m
    P, T = np.meshgrid(phi, th, indexing="ij")
    coef = np.fft.fft(det(P, T), axis=1) / m  # det(θ) = Σ_k coef_k e^{ikθ}
    size = np.max(np.abs(coef), axis=1, keepdims=True)
    if np.any(np.abs(coef[:, 4:m - 3]) > 1e-9 * np.maximum(size, 1e-300)):
        raise InputError(f"{mech.name}: det A is not of degree <= 3 on the leg's circle")
    out_phi, out_theta = [], []
    for row, ph in zip(coef, phi, strict=True):
        poly = np.concatenate([row[m - 3:], row[:4]])  # z^3 det: coefficients of z^0..z^6
        roots = np.roots(poly[::-1]) if np.any(poly) else np.array([])
        on = roots[np.abs(np.abs(roots) - 1) < 1e-6]
        out_theta += list(np.angle(on))
        out_phi += [ph] * on.size
    phi_a, theta = np.array(out_phi), np.array(out_theta)
    for _ in range(3):  # Newton on det(θ), derivative by the trigonometric polynomial
        d = det(phi_a, theta)
        h = 1e-7
        dd = (det(phi_a, theta + h) - det(phi_a, theta - h)) / (2 * h)
        ok = np.abs(dd) > 0
        theta = np.where(ok, theta - np.where(ok, d / np.where(ok, dd, 1.0), 0.0), theta)
    X = poses(phi_a, theta)
    rho = np.sqrt(np.maximum(-mech.constraint_values(X, np.zeros((3, X.shape[1]))), 0.0))
    rho[i] = rho_i
    return SingularTrace(i, rho_i, np.mod(theta, 2 * np.pi), phi_a, X, rho, a, b)
