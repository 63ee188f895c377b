"""The paper's named projections, each an elimination: ``epsilon``, ``xi``, ``dkp``, ``serial``,
``trajectory`` (Υ of Eq. 11).

Every function returns a :class:`Projection`: named :class:`~orthoglide_cas.elimination.Elimination`
parts plus derived facts (discriminants, solutions, checks), JSON-able through
:meth:`Projection.as_dict`.  :data:`PROJECTIONS` maps the CLI names to the functions.

Examples
--------
>>> p = projection("epsilon", l=310)
>>> p.parts["epsilon"].generators[0].subs({s: 310 for s in RHO_SYMBOLS}) < 0
True
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import sympy as sp

from . import singularity
from .elimination import Elimination, eliminate
from .model import RHO_SYMBOLS, X_SYMBOLS, L, constraints

__all__ = ["Projection", "PROJECTIONS", "projection", "dkp", "serial", "trajectory",
           "C", "S", "circle_system", "upsilon_solutions"]

#: cos θ(t) and sin θ(t) as variables of the trajectory systems.
C, S = sp.symbols("c s", real=True)


@dataclass
class Projection:
    """Named elimination results and derived facts of one projection."""

    name: str
    l: object
    parts: dict[str, Elimination]
    facts: dict = field(default_factory=dict)

    def as_dict(self) -> dict:
        """JSON-able: every part's :meth:`~orthoglide_cas.elimination.Elimination.as_dict`.

        Examples
        --------
        >>> sorted(projection("epsilon", l=310).as_dict())
        ['facts', 'l', 'name', 'parts']
        """
        return {"name": self.name, "l": "symbolic" if self.l is None else str(self.l),
                "parts": {k: v.as_dict() for k, v in self.parts.items()}, "facts": self.facts}

    @property
    def seconds(self) -> float:
        """Total compute time of the parts."""
        return sum(p.seconds for p in self.parts.values())


def _length(l):
    return L if l is None else sp.Rational(l)


def _epsilon(l=None, engine="flint", cache=None, **_) -> Projection:
    res = singularity.epsilon(l, engine, cache)
    return Projection("epsilon", l, {"epsilon": res}, {"eq5": singularity.eq5_misprint(l)})


def _xi(l=None, engine="flint", cache=None, **_) -> Projection:
    res = singularity.xi(l, engine, cache)
    return Projection("xi", l, {"xi": res}, {})


def dkp(l=None, engine: str = "flint", cache=None, **_) -> Projection:
    """The lex Gröbner basis of F (x > y > z > ρ), its z-discriminant and its relation to ε(ρ).

    The basis element quadratic in z, ``a z² + b z + c`` with ``a, b, c ∈ ℚ[ρ]``, gives the two
    assembly modes (``a = 4 M(ρ)``); its discriminant is ``b² - 4ac = -16 ρ1²ρ2² · ε(ρ)``, so
    the two DKP solutions merge exactly on the parallel singularities (away from ρ1ρ2 = 0).

    Examples
    --------
    >>> p = dkp(310)
    >>> p.facts["discriminant_over_epsilon"]
    '-16*rho1**2*rho2**2'
    """
    length = _length(l)
    res = eliminate(constraints(length), eliminate=[], keep=[*X_SYMBOLS, *RHO_SYMBOLS],
                    engine=engine, cache=cache)
    x, y, z = X_SYMBOLS
    quad = None
    for g in res.generators:
        if not g.has(x) and not g.has(y) and sp.degree(g, z) == 2:
            quad = g
            break
    if quad is None:
        raise RuntimeError("no z-quadratic in the lex basis")
    a, b, c = sp.Poly(quad, z).all_coeffs()
    disc = sp.expand(b**2 - 4 * a * c)
    eps = singularity.epsilon(l, "flint", cache).generators[0]
    ratio = sp.cancel(disc / eps)
    return Projection("dkp", l, {"dkp_basis": res}, {
        "z_quadratic": sp.sstr(quad),
        "discriminant": sp.sstr(sp.factor(disc)),
        "discriminant_over_epsilon": sp.sstr(sp.factor(ratio)),
    })


def serial(l=None, engine: str = "flint", cache=None, **_) -> Projection:
    """det(B) and its projections into the workspace and the joint space.

    Examples
    --------
    >>> p = serial(310, parts=("workspace",))
    >>> p.facts["det_B"]
    '-8*(-rho1 + x)*(-rho2 + y)*(-rho3 + z)'
    """
    parts = _.get("parts", ("workspace", "joint"))
    out = {}
    if "workspace" in parts:
        out["det_B_workspace"] = singularity.serial_workspace(l, engine, cache)
    if "joint" in parts:
        out["det_B_joint"] = singularity.serial_joint(l, engine, cache)
    return Projection("serial", l, out, {"det_B": sp.sstr(sp.factor(singularity.det_b(l)))})


def circle_system(circle, l=310) -> list[sp.Expr]:
    """Ψ of Eq. 10 for a :class:`~orthoglide_cas.trajectory.Circle`, with c, s as variables.

    ``X - X(c, s)``, ``F(ρ, X)`` and ``c² + s² - 1`` where ``c = cos θ(t)``, ``s = sin θ(t)``.

    Examples
    --------
    >>> from orthoglide_cas.trajectory import paper_trajectory
    >>> circle_system(paper_trajectory("T3"))[:3]
    [-40*s + x, -40*c + y, z]
    """
    th = sp.Symbol("theta_")
    exprs = [sp.sympify(e).subs(2 * sp.pi * circle.law.symbolic(), th)
             for e in _rational_symbolic(circle)]
    exprs = [e.subs({sp.sin(th): S, sp.cos(th): C}) for e in exprs]
    return [X_SYMBOLS[i] - exprs[i] for i in range(3)] + constraints(_length(l)) + \
        [C**2 + S**2 - 1]


def _rational_symbolic(circle):
    from .trajectory import Circle

    center = tuple(sp.nsimplify(v, rational=True) for v in circle.center)
    radius = sp.nsimplify(circle.radius, rational=True)
    # Circle.symbolic() nsimplifies the floats itself; the explicit rationals keep it exact.
    if any(sp.Float(v) != float(r) for v, r in zip(circle.center, center, strict=True)):
        raise ValueError("circle centre is not representable as a rational")
    return Circle(tuple(float(v) for v in center), float(radius), circle.plane,
                  circle.duration).symbolic()


def upsilon_solutions(upsilon: Elimination):
    """Solve Υ(ρ, c, s) for ρ: the 8 solutions as expressions in (c, s), keyed by working mode.

    Each ρ_i appears in one basis element, quadratic and monic in ρ_i:
    ``ρ_i² - 2 X_i ρ_i + …``, so ``ρ_i = X_i ± sqrt(…)``; the sign is the working-mode sign.

    Examples
    --------
    >>> from orthoglide_cas.trajectory import paper_trajectory
    >>> p = trajectory(paper_trajectory("T3"), parts=("upsilon",))
    >>> sorted(upsilon_solutions(p.parts["upsilon"]))[:2]
    ['+++', '++-']
    """
    roots = []
    for r in RHO_SYMBOLS:
        (g,) = [g for g in upsilon.generators if g.has(r)]
        a, b, c0 = sp.Poly(g, r).all_coeffs()
        centre = sp.expand(-b / (2 * a))
        rad = sp.expand((b**2 - 4 * a * c0) / (4 * a**2))
        roots.append((centre, rad))
    out = {}
    for signs in np.ndindex(2, 2, 2):
        sg = [1 - 2 * k for k in signs]
        mode = "".join("+" if v > 0 else "-" for v in sg)
        out[mode] = tuple(cen + v * sp.sqrt(rad) for (cen, rad), v in zip(roots, sg, strict=True))
    return out


def trajectory(circle, l=310, engine: str = "flint", cache=None, mode: str = "+++",
               samples: int = 2001, parts=("upsilon", "curve"), **_) -> Projection:
    """Ψ → Υ(ρ, c, s) (Eq. 11) and the implicit joint-space curve (c and s eliminated).

    Υ is solved for ρ (8 solutions); the one of working mode ``mode`` is compared with the
    direct IKP substitution (the paper's second method) at ``samples`` instants.

    Examples
    --------
    >>> from orthoglide_cas.trajectory import paper_trajectory
    >>> p = trajectory(paper_trajectory("T1"), samples=11)
    >>> p.facts["max_abs_difference_mm"] < 1e-9, p.facts["solutions"]
    (True, 8)
    """
    from .kinematics import ikp

    system = circle_system(circle, l)
    out = {}
    facts: dict = {"system": [sp.sstr(e) for e in system], "label": circle.label}
    if "upsilon" in parts:
        ups = eliminate(system, eliminate=X_SYMBOLS, keep=[*RHO_SYMBOLS, C, S], engine=engine,
                        cache=cache)
        out["upsilon"] = ups
        sols = upsilon_solutions(ups)
        facts["solutions"] = len(sols)
        facts["solution_expressions"] = {m: [sp.sstr(e) for e in v] for m, v in sols.items()}
        if samples:
            t = np.linspace(0.0, circle.duration, samples)
            th = 2 * np.pi * circle.law.s(t)
            fn = sp.lambdify((C, S), sols[mode], "numpy")
            rho = np.array([np.broadcast_to(v, t.shape) for v in fn(np.cos(th), np.sin(th))])
            from .model import Orthoglide

            direct = ikp(circle.position(t), mode, robot=Orthoglide(l=l))
            facts["mode"] = mode
            facts["samples"] = samples
            facts["max_abs_difference_mm"] = float(np.max(np.abs(rho - direct)))
            at0 = {m: [float(sp.N(e.subs({C: 1, S: 0}))) for e in v] for m, v in sols.items()}
            facts["solutions_at_t0"] = at0
    if "curve" in parts:
        out["curve"] = eliminate(system, eliminate=[*X_SYMBOLS, C, S], keep=RHO_SYMBOLS,
                                 engine=engine, cache=cache)
    return Projection("trajectory", l, out, facts)


#: CLI name → function ``(l, engine, cache, **options) -> Projection``.
PROJECTIONS = {"epsilon": _epsilon, "xi": _xi, "dkp": dkp, "serial": serial,
               "trajectory": trajectory}


def projection(name: str, **kwargs) -> Projection:
    """Run one of :data:`PROJECTIONS` by name.

    Examples
    --------
    >>> projection("xi", l=310).parts["xi"].as_dict()["generators"][0]["degree"]
    18
    """
    if name not in PROJECTIONS:
        raise ValueError(f"unknown projection {name!r}; choose from {sorted(PROJECTIONS)}")
    return PROJECTIONS[name](**kwargs)

