"""A linear Delta: three prismatic rails, three legs of length ``l`` to a translating platform.

Carriage ``i`` is at ``b_i + ρ_i u_i`` (rail origin ``b_i``, direction ``u_i``), leg ``i`` joins
it to the platform point ``X + p_i`` (offset ``p_i``), so

.. math::

    F_i = \\lVert X + p_i - b_i - \\rho_i u_i \\rVert^2 - l^2 .

Directions, origins and offsets are exact rationals (a direction need not be a unit vector:
``ρ_i`` is then measured in units of ``|u_i|``).  With ``u_i = e_i`` and zero origins and
offsets this is the Orthoglide, equation for equation.

Examples
--------
>>> from orthoglide_cas.mechanisms import ORTHOGLIDE
>>> make_linear_delta().F == ORTHOGLIDE.F
True
>>> from orthoglide_cas.mechanisms.linear_delta import LINEAR_DELTA
>>> LINEAR_DELTA.home_joints
(200, 200, 200)
"""

from __future__ import annotations

from collections.abc import Sequence

import sympy as sp

from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.base.numbers import exact_rational
from orthoglide_cas.base.paper import LEG_LENGTH
from orthoglide_cas.mechanism import Mechanism
from orthoglide_cas.mechanisms.orthoglide import RHO_SYMBOLS, X_SYMBOLS
from orthoglide_cas.mechanisms.orthoglide import L as LENGTH

__all__ = ["make_linear_delta", "LINEAR_DELTA"]

_AXES = ((1, 0, 0), (0, 1, 0), (0, 0, 1))


def _vectors(value, key: str, *, nonzero: bool = False) -> list[list[sp.Rational]]:
    if value is None:
        return [[sp.Integer(0)] * 3 for _ in range(3)]
    if isinstance(value, str | bytes) or not isinstance(value, Sequence) or len(value) != 3:
        raise InputError(f"{key} must be three 3-vectors, got {value!r:.60}")
    out = []
    for i, vec in enumerate(value):
        if isinstance(vec, str | bytes) or not isinstance(vec, Sequence) or len(vec) != 3:
            raise InputError(f"{key}[{i}] must be a 3-vector, got {vec!r:.60}")
        row = [exact_rational(c, f"{key}[{i}]") for c in vec]
        if nonzero and all(c == 0 for c in row):
            raise InputError(f"{key}[{i}] is the zero vector")
        out.append(row)
    return out


def _home_joint(u, d, l, lval, i: int):
    """The ``+`` root of ``|d − ρ u|² = l²`` (so ``∂F_i/∂ρ_i > 0``), exact; symbolic in
    ``l`` when that stays a polynomial."""
    uu = sum(c * c for c in u)
    ud = sum(a * b for a, b in zip(u, d, strict=True))
    dd = sum(c * c for c in d)
    root = sp.sqrt(sp.factor(ud**2 - uu * (dd - l**2)))
    if not root.has(sp.Pow) or all(p.exp.is_Integer for p in root.atoms(sp.Pow)):
        return sp.expand((ud + root) / uu)
    disc = (ud**2 - uu * (dd - l**2)).xreplace({l: lval})
    if disc < 0:
        raise InputError(f"home: leg {i + 1} cannot reach the home pose (no real rho{i + 1})")
    root = sp.sqrt(disc)
    if not root.is_Rational:
        raise InputError(f"home: rho{i + 1} at the home pose is irrational ({(ud + root) / uu}); "
                         "give home_joints, or a home pose with rational joints")
    return (ud + root) / uu


def make_linear_delta(directions=_AXES, origins=None, offsets=None, l=LEG_LENGTH, *,
                 home_pose=(0, 0, 0), home_joints=None, name: str = "linear_delta") -> Mechanism:
    """A linear Delta with rails ``b_i + ρ_i u_i`` and platform offsets ``p_i``.

    Parameters
    ----------
    directions : three 3-vectors
        Rail directions ``u_i`` (exact rationals; default the orthogonal axes).
    origins, offsets : three 3-vectors or None
        Rail origins ``b_i`` and platform offsets ``p_i`` (default zero).
    l : number
        Leg length, the parameter ``l`` (exact).
    home_pose : 3-vector
        The home pose (exact).
    home_joints : 3-vector or None
        The home joints; by default the ``+`` root of each leg at the home pose, which must
        be rational (then symbolic in ``l`` where possible, so ``with_params(l=...)`` works).
    name : str
        The mechanism's name.

    Returns
    -------
    Mechanism
        Joints ``rho1..3``, pose ``x, y, z``, parameter ``l``.

    Examples
    --------
    >>> tilted = make_linear_delta([(4, 0, 3), (0, 4, 3), (-12, -16, 15)], l=250)
    >>> tilted.home_joints
    (50, 50, 10)
    >>> make_linear_delta([(0, 0, 0), (0, 1, 0), (0, 0, 1)])
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.exceptions.InputError: directions[0] is the zero vector
    """
    U = _vectors(directions, "directions", nonzero=True)
    Bv = _vectors(origins, "origins")
    P = _vectors(offsets, "offsets")
    lval = exact_rational(l, "params.l", positive=True)
    X, rho, L = X_SYMBOLS, RHO_SYMBOLS, LENGTH
    cons = []
    for i in range(3):
        leg = [X[j] + P[i][j] - Bv[i][j] - rho[i] * U[i][j] for j in range(3)]
        cons.append(sum(c * c for c in leg) - L**2)
    hp = [exact_rational(v, "home_pose") for v in home_pose] if not isinstance(
        home_pose, str) and len(home_pose) == 3 else None
    if hp is None:
        raise InputError(f"home_pose must be a 3-vector, got {home_pose!r:.60}")
    if home_joints is None:
        hj = [_home_joint(U[i], [hp[j] + P[i][j] - Bv[i][j] for j in range(3)], L, lval, i)
              for i in range(3)]
    else:
        if isinstance(home_joints, str) or len(home_joints) != 3:
            raise InputError(f"home_joints must be a 3-vector, got {home_joints!r:.60}")
        hj = list(home_joints)
    home = {X[j].name: hp[j] for j in range(3)}
    home.update({rho[i].name: hj[i] for i in range(3)})
    return Mechanism(name=name, joints=rho, pose=X, constraints=cons, params={"l": lval},
                     home=home)


#: A Kossel-like linear Delta: three vertical rails at radius 150 mm (rational points of the
#: circle), legs of 250 mm, home X = 0 with the carriages at 200 mm.  Built on first use.
LINEAR_DELTA: Mechanism


def __getattr__(name: str):
    if name == "LINEAR_DELTA":
        globals()["LINEAR_DELTA"] = mech = make_linear_delta(
            directions=[(0, 0, 1)] * 3, origins=[(150, 0, 0), (-90, 120, 0), (-90, -120, 0)],
            l=250)
        return mech
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
