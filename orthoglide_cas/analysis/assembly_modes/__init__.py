"""Assembly modes in joint space: the singular curves over ℚ(h), their sections, the counts.

A 3-joint mechanism with a finite direct kinematics has, at a joint vector ρ, a finite number
of real assembly modes; the number can only change where two of them meet, on the projection
of the parallel singularities into joint space (the ``joint-singularity`` projection of
:func:`orthoglide_cas.kinematics.singularity.mechanism_projection`).  This module gives that picture
exactly:

* :func:`field_projection` / :func:`joint_singularity`: the projection as polynomials over the
  mechanism's field (ℚ, or ℚ(h) for an algebraic parameter ``h``, :class:`FieldPolynomial`):
  reduced modulo the minimal polynomial (``P = P0 + h P1``), with the norm
  ``N = Res_h(P, minpoly) ∈ ℚ[ρ]`` (the curves of ``h`` and of its conjugates together) and
  the factorisation over ℚ(h) by Trager's criterion (N irreducible over ℚ and P not in ℚ[ρ]:
  P is irreducible over ℚ(h); N square-free: the factors of P are its gcds with N's factors);
* :func:`singular_section`: the plane curve at a fixed joint, with exact points (the real
  roots on grid lines isolated through the norm and attributed to ``h`` in ball arithmetic,
  :func:`orthoglide_cas.mechanisms.rpr3.field_real_roots`), and the exact roots on a segment;
* :func:`count_real_modes`: the number of real assembly modes on a grid of the two other
  joints, by the exact real-root count of the DKP univariate
  (:func:`orthoglide_cas.mechanisms.rpr3.dkp_univariate`), with :meth:`ModeCount.check`
  against the Krawczyk-certified solver :func:`orthoglide_cas.kinematics.solvers.dkp_solutions`.

The section's route.  ``via="elimination"`` (the default) eliminates the pose with the joint
fixed (about 1 s for the 3-RPR); ``via="polynomial"`` substitutes the value into the full
joint-singularity polynomial (its elimination takes ~20–30 s once, then the disk cache).  The
specialised ideal contains the specialised polynomial, so the first divides the second; the
tests check that both are equal at ρ1 = 14.98 (up to a constant).

The parts, each importing only parts named before it: ``_terms`` (term dicts over ℚ(h): the
primitive form, the reduction modulo the minimal polynomial, the text), ``_field``
(:class:`FieldPolynomial`, :class:`FieldProjection`, the per-process memo), ``_section``
(:class:`SingularSection`), ``_count`` (:class:`ModeCount`, :class:`ModeCheck`, the
specialised sextic).

Examples
--------
>>> from orthoglide_cas.mechanisms import RPR3
>>> sec = singular_section(RPR3, "rho1", "14.98")
>>> sec.polynomial.degree, sec.polynomial.terms, sec.polynomial.irreducible
(24, 180, True)
>>> [round(float(r.mid()), 4) for r in sec.roots("rho2", "15.38") if r > 0]
[1.6038, 1.8976, 11.2811, 21.449, 25.3615, 37.9917]
"""

from orthoglide_cas.analysis.assembly_modes._count import (
    ModeCheck,
    ModeCount,
    count_real_modes,
    grid,
    has_dkp_univariate,
    real_mode_count,
)
from orthoglide_cas.analysis.assembly_modes._field import (
    FieldPolynomial,
    FieldProjection,
    field_projection,
    joint_singularity,
)
from orthoglide_cas.analysis.assembly_modes._section import SingularSection, singular_section

__all__ = ["FieldPolynomial", "FieldProjection", "field_projection", "joint_singularity",
           "SingularSection", "singular_section", "has_dkp_univariate", "real_mode_count",
           "ModeCount", "ModeCheck", "count_real_modes", "grid"]
