"""Sections of the joint-space singular curves at a fixed joint, with exact points (private
part of :mod:`orthoglide_cas.analysis.assembly_modes`)."""

from __future__ import annotations

import time
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from fractions import Fraction

import flint
import numpy as np
import sympy as sp

from orthoglide_cas.algebra.elimination import eliminate
from orthoglide_cas.analysis.assembly_modes._field import (
    FieldPolynomial,
    FieldProjection,
    joint_singularity,
)
from orthoglide_cas.base.exceptions import InputError, WorkspaceError
from orthoglide_cas.base.numbers import exact_fraction
from orthoglide_cas.mechanism import Mechanism


def _joint_index(mech: Mechanism, joint) -> int:
    names = [s.name for s in mech.joints]
    name = joint if isinstance(joint, str) else getattr(joint, "name", None)
    if name not in names:
        raise InputError(f"{mech.name} has no joint {joint!r:.40}; its joints are "
                         f"{', '.join(names)}")
    return names.index(name)


def _three_joints(mech: Mechanism) -> None:
    if len(mech.joints) != 3:
        raise InputError(f"{mech.name}: sections and mode counts take a mechanism with 3 "
                         f"joints, got {len(mech.joints)}")


@dataclass(frozen=True)
class SingularSection:
    """The joint-space singular curve at ``joint = value``: a plane curve over the field.

    Attributes
    ----------
    mechanism : str
    joint : str
        The fixed joint.
    value : Fraction
    polynomial : FieldPolynomial
        In the two other joints (:attr:`free`, mechanism order).
    route : str
        ``elimination`` (pose eliminated with the joint fixed) or ``polynomial`` (the full
        joint-singularity polynomial, specialised).
    seconds : float
    """

    mechanism: str
    joint: str
    value: Fraction
    polynomial: FieldPolynomial
    route: str
    seconds: float = 0.0

    @property
    def free(self) -> tuple[str, str]:
        """The two free joints' names (mechanism order)."""
        return tuple(v.name for v in self.polynomial.variables)

    def _other(self, joint: str) -> str:
        if joint not in self.free:
            raise InputError(f"no free joint {joint!r:.40} in this section; the free joints "
                             f"are {', '.join(self.free)}")
        return self.free[1 - self.free.index(joint)]

    def line(self, joint: str, value) -> FieldPolynomial:
        """The section's polynomial with the free joint ``joint`` fixed: univariate in the
        other one.

        Examples
        --------
        >>> from orthoglide_cas.mechanisms import RPR3
        >>> singular_section(RPR3, "rho1", "14.98").line("rho2", 10).degree
        24
        """
        self._other(joint)
        return self.polynomial.restrict({joint: value})

    def roots(self, joint: str, value) -> list[flint.arb]:
        """The other joint's values where the line ``joint = value`` meets the curve: exact
        real roots, each an ``arb`` ball attributed to ``h`` (not to its conjugate).

        Examples
        --------
        >>> from orthoglide_cas.mechanisms import RPR3
        >>> sec = singular_section(RPR3, "rho1", "14.98")
        >>> len(sec.roots("rho2", "15.38")), len(sec.roots("rho3", 12))  # ±: even in rho
        (12, 12)
        """
        return self.line(joint, value).real_roots()

    def points(self, joint: str, values: Iterable) -> list[tuple[Fraction, flint.arb]]:
        """Exact points of the curve on the lines ``joint = v`` for each ``v``: ``(v, ball)``.

        Examples
        --------
        >>> from orthoglide_cas.mechanisms import RPR3
        >>> pts = singular_section(RPR3, "rho1", "14.98").points("rho2", [10, 20])
        >>> len(pts), pts[0][0]
        (24, Fraction(10, 1))
        """
        out = []
        for v in values:
            v = exact_fraction(v, joint)
            out += [(v, r) for r in self.roots(joint, v)]
        return out

    def point_array(self, joint: str, values: Iterable) -> np.ndarray:
        """:meth:`points` as floats, shape ``(n, 2)``, columns in :attr:`free` order.

        Examples
        --------
        >>> from orthoglide_cas.mechanisms import RPR3
        >>> singular_section(RPR3, "rho1", "14.98").point_array("rho3", [12]).shape
        (12, 2)
        """
        pts = self.points(joint, values)
        first = self.free.index(joint) == 0
        rows = [(float(v), float(r.mid())) if first else (float(r.mid()), float(v))
                for v, r in pts]
        return np.array(rows, dtype=float).reshape(-1, 2)

    def roots_between(self, p: Sequence, q: Sequence) -> list[flint.arb]:
        """The curve's points on the closed segment from ``p`` to ``q`` (free joints, exact),
        axis-parallel: the roots of the line's polynomial in ``[min, max]``, exactly (a ball
        meeting an endpoint is decided by the exact value there).

        Examples
        --------
        >>> from orthoglide_cas.mechanisms import RPR3
        >>> sec = singular_section(RPR3, "rho1", "14.98")
        >>> [round(float(r.mid()), 4) for r in sec.roots_between(("15.38", 0), ("15.38", 12))]
        [1.6038, 1.8976, 11.2811]
        """
        p = [exact_fraction(v, "segment") for v in p]
        q = [exact_fraction(v, "segment") for v in q]
        if len(p) != 2 or len(q) != 2:
            raise InputError("a segment of the section joins two points (two free joints)")
        same = [i for i in range(2) if p[i] == q[i]]
        if not same:
            raise InputError("roots_between takes an axis-parallel segment")
        i = same[0]
        j = 1 - i
        lo, hi = sorted((p[j], q[j]))
        line = self.line(self.free[i], p[i])
        var = line.variables[0].name
        ends = [(e, flint.arb(flint.fmpq(e.numerator, e.denominator))) for e in (lo, hi)]
        out = []
        for r in line.real_roots():
            touching = [e for e, ball in ends if r.overlaps(ball)]
            if touching:
                if not any(line.value({var: touching[0]})):
                    out.append(r)  # the endpoint is a root, exactly
                    continue
                raise WorkspaceError(f"a root of the section near {var} = {touching[0]} is "
                                     "not separated from the endpoint")  # pragma: no cover
            if r > ends[0][1] and r < ends[1][1]:
                out.append(r)
        return out

    def as_dict(self) -> dict:
        """JSON-able: the fixed joint, the route and the polynomial."""
        return {"mechanism": self.mechanism, "joint": self.joint, "value": str(self.value),
                "free": list(self.free), "route": self.route,
                "seconds": round(self.seconds, 3), **self.polynomial.as_dict()}


def singular_section(mech: Mechanism, joint, value, *, via: str = "elimination",
                     engine: str = "auto", cache=None) -> SingularSection:
    """The section of the joint-space singular curves at ``joint = value`` (exact).

    Parameters
    ----------
    mech : Mechanism
        Three joints.
    joint : str
        The fixed joint's name.
    value : rational
        Exact (a float means its shortest decimal: ``14.98`` is ``1498/100``).
    via : {"elimination", "polynomial"}
        ``elimination``: eliminate the pose from ``(F, R, det A, minpoly)`` with the joint
        fixed (one elimination over ℚ, fast); ``polynomial``: specialise
        :func:`joint_singularity`'s polynomial (the full elimination, cached).
    engine, cache : see :func:`orthoglide_cas.algebra.elimination.eliminate`

    Returns
    -------
    SingularSection
        The curve in the two other joints (mechanism order) and how long it took.

    Raises
    ------
    InputError
        Not three joints, an unknown joint, a non-rational value, an unknown route.
    WorkspaceError
        The section is not one curve (no polynomial, or several generators).

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import RPR3
    >>> sec = singular_section(RPR3, "rho1", 14.98)
    >>> sec.value, sec.free, sec.polynomial.field.split(",")[0]
    (Fraction(749, 50), ('rho2', 'rho3'), 'Q(b3y)')
    >>> singular_section(RPR3, "rho4", 1)
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.exceptions.InputError: 3rpr has no joint 'rho4'; its joints are rho1, rho2,
    rho3
    """
    _three_joints(mech)
    k = _joint_index(mech, joint)
    name = mech.joints[k].name
    val = exact_fraction(value, name)
    if via not in ("elimination", "polynomial"):
        raise InputError(f"via must be 'elimination' or 'polynomial', got {via!r:.40}")
    alg = mech.algebraic_params
    if len(alg) > 1:
        raise InputError(f"{mech.name}: one algebraic parameter is supported, got {len(alg)}")
    free = tuple(s for i, s in enumerate(mech.joints) if i != k)
    start = time.perf_counter()
    if via == "polynomial":
        js = joint_singularity(mech, engine=engine, cache=cache)
        if len(js.polynomials) != 1:
            raise WorkspaceError(f"{mech.name}: the joint-singularity projection has "
                                 f"{len(js.polynomials)} polynomials, not one curve")
        poly = js.polynomials[0].restrict({name: val})
    else:
        fixed = {mech.joints[k]: sp.Rational(val.numerator, val.denominator)}
        polys = [mech.over_q(e).xreplace(fixed)
                 for e in (*mech.constraints, *mech.relations, mech.det_A_symbolic)]
        polys += list(mech.minimal_polynomials)
        keep = (*free, *(alg or ()))
        el = eliminate(polys, eliminate=mech.pose, keep=keep, engine=engine, cache=cache)
        fp = FieldProjection.from_elimination(mech, "joint-singularity", el)
        if len(fp.polynomials) != 1:
            raise WorkspaceError(f"{mech.name}: the section at {name} = {val} has "
                                 f"{len(fp.polynomials)} polynomials, not one curve")
        poly = fp.polynomials[0]
    return SingularSection(mech.name, name, val, poly, via, time.perf_counter() - start)
