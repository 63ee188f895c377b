"""The interface pose of a mechanism's generated code: angles in, angles out.

A mechanism with angle pairs (:attr:`~orthoglide_cas.mechanism.Mechanism.angle_pairs`: pose
variables ``(c, s)`` with the relation ``c² + s² − 1``, the 3-RPR's orientation) keeps them
inside its polynomials; a person gives φ.  So its generated functions take the **interface
pose** of :mod:`orthoglide_cas.mechanism.angles` (``x, y, phi``; rates ``phi_dot``, ``phi_ddot`` in
rad/s,
rad/s²) and begin with ``c = cos(phi)``, ``s = sin(phi)`` -- computed once, the common
subexpression of everything after them, which stays polynomial or rational as for any other
mechanism:

* pose rates: ``ċ = −s φ̇``, ``ṡ = c φ̇``, ``c̈ = −c φ̇² − s φ̈``, ``s̈ = −s φ̇² + c φ̈``
  (substituted into the rate formulas, which are then expanded);
* the interface Jacobian ``A_φ = ∂F/∂(x, y, φ)``: the column of φ is ``c ∂F/∂s − s ∂F/∂c``,
  so ``d(x, y, φ)/dρ = −A_φ⁻¹ B`` -- the rows ``∂φ/∂ρ = c ∂s/∂ρ − s ∂c/∂ρ`` of
  :func:`orthoglide_cas.mechanism.angles.interface_jacobian` (on the circle ``det A_square = −2 det
  A_φ``
  for one pair), solved 3 × 3 instead of 4 × 4;
* the angle relations are identities at the interface: ``constraints`` reports the other
  relations only; a Newton DKP iterates on ``(x, y, c, s)`` from ``(cos φ0, sin φ0)`` and
  returns ``phi = atan2(s, c)``.

The polynomials are the mechanism's as they are (not reduced modulo ``c² + s² − 1``: measured
on the 3-RPR, that saves 3 % of the operations of Eq. 15 and costs some in det A), so each
function evaluates what the library evaluates at ``(x, y, cos φ, sin φ)``.

Examples
--------
>>> from orthoglide_cas.mechanisms import RPR3
>>> it = Interface(RPR3)
>>> it.names, it.head
(('x', 'y', 'phi'), ((c, cos(phi)), (s, sin(phi))))
>>> [it.pose_dot[v] for v in RPR3.rate_symbols["pose_dot"]]
[x_dot, y_dot, -phi_dot*s, c*phi_dot]
"""

from __future__ import annotations

import sympy as sp

from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.mechanism import Mechanism
from orthoglide_cas.mechanism.angles import interface_names

__all__ = ["Interface"]


class Interface:
    """The interface coordinates of ``mech`` and the maps between them and its pose.

    Attributes
    ----------
    names : tuple of str
        :func:`orthoglide_cas.mechanism.angles.interface_names`.
    symbols, dot, ddot : tuple of sympy.Symbol
        The interface coordinates and their rates (``phi``, ``phi_dot``, ``phi_ddot``; a
        coordinate that is not an angle keeps its pose symbol and rate symbols).
    head : tuple of (Symbol, Expr)
        The first stages of every function: ``(c, cos(phi)), (s, sin(phi))`` per pair.
    pairs : tuple of (phi, c, s)
    pose_dot, pose_ddot : dict
        Pose rate symbol → its expression in the interface rates and ``c, s``.
    angle_relations : tuple of int
        The indices of the mechanism's relations that are angle pairs.

    Raises
    ------
    InputError
        A pose variable in two angle pairs, or an interface name (``phi``, its rates) that is
        already a name of the mechanism.
    """

    def __init__(self, mech: Mechanism, relations=None):
        pairs = mech.angle_pairs
        used = [k for p in pairs for k in p]
        if len(used) != len(set(used)):
            raise InputError(f"codegen: {mech.name} has a pose variable in two angle pairs; "
                             "the interface angle is not defined")
        self.names = interface_names(mech)
        pose = tuple(mech.pose)
        rs = mech.rate_symbols
        taken = {s.name for s in (*mech.joints, *pose)} | set(mech.params)
        symbols, dot, ddot, trios = [], [], [], []
        pose_dot, pose_ddot = {}, {}
        by_first = {p[0]: p for p in pairs}
        k = 0
        for i in range(len(pose)):
            if any(i == p[1] for p in pairs):
                continue
            name = self.names[k]
            k += 1
            if i not in by_first:
                symbols.append(pose[i])
                dot.append(rs["pose_dot"][i])
                ddot.append(rs["pose_ddot"][i])
                pose_dot[rs["pose_dot"][i]] = rs["pose_dot"][i]
                pose_ddot[rs["pose_ddot"][i]] = rs["pose_ddot"][i]
                continue
            new = [name, f"{name}_dot", f"{name}_ddot"]
            clash = [n for n in new if n in taken]
            if clash:
                raise InputError(f"codegen: {clash[0]!r} names an interface angle of "
                                 f"{mech.name} and is also one of its variables; rename it")
            phi, phid, phidd = (sp.Symbol(n, real=True) for n in new)
            ci, si = by_first[i]
            c, s = pose[ci], pose[si]
            symbols.append(phi)
            dot.append(phid)
            ddot.append(phidd)
            trios.append((phi, c, s))
            pose_dot[rs["pose_dot"][ci]] = -s * phid
            pose_dot[rs["pose_dot"][si]] = c * phid
            pose_ddot[rs["pose_ddot"][ci]] = -c * phid**2 - s * phidd
            pose_ddot[rs["pose_ddot"][si]] = -s * phid**2 + c * phidd
        self.mech = mech
        self.symbols, self.dot, self.ddot = tuple(symbols), tuple(dot), tuple(ddot)
        self.pairs = tuple(trios)
        self.head = tuple(item for phi, c, s in trios
                          for item in ((c, sp.cos(phi)), (s, sp.sin(phi))))
        self.pose_dot, self.pose_ddot = pose_dot, pose_ddot
        rel = mech.R if relations is None else relations
        circle = {sp.expand(pose[i] ** 2 + pose[j] ** 2 - 1) for i, j in pairs}
        self.angle_relations = tuple(n for n, r in enumerate(rel) if sp.expand(r) in circle)

    def columns(self, M: sp.Matrix) -> sp.Matrix:
        """The pose columns of ``M`` (a derivative ``∂G/∂X``) as interface columns
        ``∂G/∂(x, y, φ)``: the column of φ is ``c ∂G/∂s − s ∂G/∂c``.

        Examples
        --------
        >>> from orthoglide_cas.mechanisms import RPR3
        >>> c, s = RPR3.pose[2:]
        >>> Interface(RPR3).columns(sp.Matrix([[1, 2, c, s]]))
        Matrix([[1, 2, 0]])
        """
        pose = list(self.mech.pose)
        cols = []
        for sym in self.symbols:
            trio = next((t for t in self.pairs if t[0] == sym), None)
            if trio is None:
                cols.append(M[:, pose.index(sym)])
            else:
                _, c, s = trio
                cols.append(c * M[:, pose.index(s)] - s * M[:, pose.index(c)])
        return sp.Matrix.hstack(*cols)

    def pose_names(self) -> dict[str, str]:
        """Interface output name → what it is, for documentation (``phi: atan2(s, c)``).

        Examples
        --------
        >>> from orthoglide_cas.mechanisms import RPR3
        >>> Interface(RPR3).pose_names()
        {'phi': 'atan2(s, c)'}
        """
        return {phi.name: f"atan2({s.name}, {c.name})" for phi, c, s in self.pairs}
