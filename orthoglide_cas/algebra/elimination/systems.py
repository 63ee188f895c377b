"""General polynomial systems shared by the engine tests and the elimination benchmark.

Each function returns a :class:`System`: polynomials over ℚ, the variables to eliminate and
the variables kept (lex order), so that ``eliminate(s.polys, s.eliminate, s.keep)`` runs it.

* :func:`katsura` and :func:`cyclic`: the standard benchmarks (Katsura's magnetism model,
  Björck–Fröberg's cyclic n-roots), projected onto the last variable.
* :func:`rpr3`: a planar 3-RPR parallel robot with a rational platform, F ∪ {det A} with the
  joints symbolic, projected into joint space (the parallel singularities in ρ).
* :func:`inclined_delta`: a linear Delta whose rails are inclined (not orthogonal), the
  ρᵢ² coefficients 5, 5 and 325: F ∪ {det A} projected into the workspace (``"pose"``) or into
  joint space (``"joint"``, the analogue of the Orthoglide's ε).

Examples
--------
>>> k = katsura(3)
>>> len(k.polys), [str(v) for v in k.keep]
(4, ['u3'])
>>> sorted(SYSTEMS)[:3]
['3-RPR', 'cyclic-5', 'delta-joint']
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from orthoglide_cas.base.paper import LEG_LENGTH

__all__ = ["System", "katsura", "cyclic", "rpr3", "inclined_delta", "SYSTEMS",
           "RPR3_BASE", "RPR3_PLATFORM", "DELTA_RAILS", "DELTA_LENGTH"]


@dataclass(frozen=True)
class System:
    """A named elimination problem: ``(polys) ∩ ℚ[keep]``, ``eliminate`` removed."""

    name: str
    polys: tuple
    eliminate: tuple
    keep: tuple
    note: str = ""


def katsura(n: int) -> System:
    """Katsura-n in ``u0 … un`` (n + 1 equations), projected onto ``un``.

    ``Σ_{i=-n}^{n} u_i = 1`` and ``Σ_{i=-n}^{n} u_i u_{m-i} = u_m`` for ``m < n``, with
    ``u_{-i} = u_i`` and ``u_i = 0`` for ``|i| > n``.

    Parameters
    ----------
    n : int
        At least 1.

    Returns
    -------
    System
        Eliminate ``u0 … u(n-1)``, keep ``un``.

    Raises
    ------
    ValueError
        ``n`` not an integer of at least 1.

    Examples
    --------
    >>> katsura(2).polys
    (u0 + 2*u1 + 2*u2 - 1, u0**2 - u0 + 2*u1**2 + 2*u2**2, 2*u0*u1 + 2*u1*u2 - u1)
    """
    if not isinstance(n, int) or n < 1:
        raise ValueError(f"katsura needs an integer n >= 1, got {n!r}")
    u = sp.symbols(f"u0:{n + 1}")

    def U(i):
        i = abs(i)
        return u[i] if i <= n else 0

    polys = [sp.expand(sum(U(i) for i in range(-n, n + 1)) - 1)]
    for m in range(n):
        polys.append(sp.expand(sum(U(i) * U(m - i) for i in range(-n, n + 1)) - U(m)))
    return System(f"katsura-{n}", tuple(polys), tuple(u[:-1]), (u[-1],),
                  f"katsura-{n} → u{n}")


def cyclic(n: int) -> System:
    """Cyclic n-roots in ``z1 … zn``, projected onto ``zn``.

    Parameters
    ----------
    n : int
        At least 2.

    Returns
    -------
    System
        Eliminate ``z1 … z(n-1)``, keep ``zn``.

    Raises
    ------
    ValueError
        ``n`` not an integer of at least 2.

    Examples
    --------
    >>> cyclic(3).polys[-1]
    z1*z2*z3 - 1
    """
    if not isinstance(n, int) or n < 2:
        raise ValueError(f"cyclic needs an integer n >= 2, got {n!r}")
    z = sp.symbols(f"z1:{n + 1}")
    polys = []
    for k in range(1, n):
        polys.append(sp.expand(sum(sp.prod(z[(i + j) % n] for j in range(k))
                                   for i in range(n))))
    polys.append(sp.prod(z) - 1)
    return System(f"cyclic-{n}", tuple(polys), tuple(z[:-1]), (z[-1],), f"cyclic-{n} → z{n}")


#: Base joints A1, A2, A3 of the planar 3-RPR (the literature's 15.91 and 10, as rationals).
RPR3_BASE = ((0, 0), (sp.Rational("15.91"), 0), (0, 10))
#: Platform points B1, B2, B3 in the platform frame: B1B2 = 17.04 along its x axis, B3 rational
#: with B2B3 ≈ 16.543 and B3B1 ≈ 20.845 (the literature's 16.54 and 20.84).
RPR3_PLATFORM = ((0, 0), (sp.Rational("17.04"), 0), (sp.Rational("13.24"), sp.Rational("16.1")))


def _det_bordered(polys, pose):
    return sp.expand(sp.Matrix([[sp.diff(f, v) for v in pose] for f in polys]).det())


def rpr3() -> System:
    """Planar 3-RPR: F ∪ {det A} with the joints ρ symbolic, projected onto ``(ρ1, ρ2, ρ3)``.

    The pose is ``(x, y, c, s)`` with ``c = cos θ``, ``s = sin θ`` and ``c² + s² − 1``;
    platform point ``Pᵢ = (x, y) + R(c, s) Bᵢ``, leg i ``Fᵢ = |Pᵢ − Aᵢ|² − ρᵢ²``.  det A is the
    determinant of the Jacobian of ``(F1, F2, F3, c² + s² − 1)`` with respect to
    ``(x, y, c, s)``: on the circle it equals ``−2`` times the determinant of
    ``∂F/∂(x, y, θ)`` (expand along the last row), so it vanishes exactly at the parallel
    singularities.  The generator has degree 24 and 455 terms.

    Returns
    -------
    System
        Eliminate ``(x, y, c, s)``, keep ``(rho1, rho2, rho3)``.

    Examples
    --------
    >>> s = rpr3()
    >>> [str(v) for v in s.eliminate], [str(v) for v in s.keep]
    (['x', 'y', 'c', 's'], ['rho1', 'rho2', 'rho3'])
    """
    x, y, c, s = sp.symbols("x y c s")
    rho = sp.symbols("rho1:4")
    legs = []
    for (ax, ay), (bx, by), r in zip(RPR3_BASE, RPR3_PLATFORM, rho, strict=True):
        px, py = x + c * bx - s * by, y + s * bx + c * by
        legs.append(sp.expand((px - ax) ** 2 + (py - ay) ** 2 - r**2))
    circle = c**2 + s**2 - 1
    det = _det_bordered([*legs, circle], (x, y, c, s))
    return System("3-RPR joint space", (*legs, circle, det), (x, y, c, s), rho,
                  "3-RPR F + det A, ρ symbolic → ρ")


#: The inclined-rail linear Delta: rail i passes through the origin with integer direction
#: uᵢ (|u|² = 5, 5, 325), slider at ρᵢ uᵢ; legs of length l = DELTA_LENGTH to the point X
#: (the Orthoglide prototype's :data:`orthoglide_cas.base.paper.LEG_LENGTH`).
DELTA_RAILS = ((2, 1, 0), (0, 2, 1), (1, 0, 18))
DELTA_LENGTH = LEG_LENGTH


def inclined_delta(target: str = "pose") -> System:
    """Linear Delta with inclined rails: F ∪ {det A}, A = ∂F/∂X, projected onto X or ρ.

    ``Fᵢ = |X − ρᵢ uᵢ|² − l²`` with the rails of :data:`DELTA_RAILS` (through the origin, so two
    sliders at ρ = 0 coincide and the sphere ``|X| = l`` is singular, as for the Orthoglide).
    ``ρᵢ²`` has coefficient ``|uᵢ|²`` = 5, 5, 325: not ±1, so before this module's version the
    flint norm route refused it.

    Parameters
    ----------
    target : {"pose", "joint"}
        ``"pose"``: eliminate ρ, keep ``(x, y, z)`` (degree 18); ``"joint"``: eliminate X,
        keep ρ (degree 6, the analogue of ε).

    Returns
    -------
    System
        ``F1, F2, F3`` and ``det A``, the target's variables kept, the others eliminated.

    Raises
    ------
    ValueError
        Another ``target``.

    Examples
    --------
    >>> d = inclined_delta("joint")
    >>> [str(v) for v in d.keep]
    ['rho1', 'rho2', 'rho3']
    """
    if target not in ("pose", "joint"):
        raise ValueError(f"target must be 'pose' or 'joint', got {target!r}")
    X = sp.symbols("x y z")
    rho = sp.symbols("rho1:4")
    legs = [sp.expand(sum((X[k] - r * u[k]) ** 2 for k in range(3)) - DELTA_LENGTH**2)
            for u, r in zip(DELTA_RAILS, rho, strict=True)]
    det = _det_bordered(legs, X)
    if target == "pose":
        return System("inclined Delta pose space", (*legs, det), rho, X,
                      "inclined-rail Delta F + det A → X")
    return System("inclined Delta joint space", (*legs, det), X, rho,
                  "inclined-rail Delta F + det A → ρ")


#: Name → constructor of every system above (benchmarks and tests iterate over it).
SYSTEMS = {
    "katsura-5": lambda: katsura(5),
    "katsura-6": lambda: katsura(6),
    "cyclic-5": lambda: cyclic(5),
    "3-RPR": rpr3,
    "delta-pose": lambda: inclined_delta("pose"),
    "delta-joint": lambda: inclined_delta("joint"),
}
