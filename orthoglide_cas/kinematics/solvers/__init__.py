"""Inverse and direct kinematics of any :class:`~orthoglide_cas.mechanism.Mechanism`.

The **generic route** finds *all* real solutions of the square polynomial system, exactly:

1. the float inputs are substituted as the exact rationals they are (a float is a binary
   fraction), so the system has rational coefficients;
2. a separating linear form ``t = Σ c_i u_i`` is added and the reduced lex Gröbner basis of
   the whole ideal in ``u_1 > … > u_n > t`` is computed by
   :func:`orthoglide_cas.algebra.elimination.eliminate` (python-flint by default).  For a radical
   zero-dimensional ideal and a separating ``t`` it has the *shape*
   ``u_i − g_i(t), h(t)`` (the shape lemma); otherwise the ideal is made radical
   (Seidenberg: add the square-free parts of its univariate eliminants) or another form is
   tried.  No univariate ``h`` means infinitely many solutions: ``SingularityError``;
3. the real roots of ``h`` are isolated by python-flint ``fmpz_poly.complex_roots`` (real roots
   come with an exactly zero imaginary part: the count is exact) and the ``u_i = g_i(t)``
   evaluated in ball arithmetic, raising the precision until each is accurate to a float;
4. each point is polished by Newton in floats and **certified** by the Krawczyk operator on
   ``flint.arb_mat`` (any dimension, :func:`orthoglide_cas.algebra.krawczyk.krawczyk`, shared with
   :mod:`orthoglide_cas.certify`): a ``proved`` box contains exactly one solution, and the
   branch label is constant on it.

Each solution carries its **branch label**: for the IKP the signs of ``∂F_i/∂ρ_i`` (the
working mode; for the Orthoglide ``+`` is ``ρ_i > X_i``, as in
:mod:`orthoglide_cas.kinematics`), for the DKP the sign of ``det A_square`` (the assembly
mode).  The defaults are the branches of the home configuration.

The **fast route**: a mechanism may carry closed forms
(:class:`~orthoglide_cas.mechanism.ClosedForms`, ``Mechanism(closed_forms=...)``); the
Orthoglide carries :func:`orthoglide_cas.kinematics.ikp_all` and ``dkp_all``, and a mechanism
with a built-in's equations gets the built-in's (:func:`closed_form`, that is
:func:`orthoglide_cas.mechanisms.closed_forms`).  ``route`` chooses: ``"auto"`` (closed form
when there is one), ``"generic"`` or ``"closed"``.

A system beyond python-flint's lex basis (more than 4 unknowns or a Bézout number above 64:
a Gough–Stewart platform's 7 × 7 DKP) is solved by msolve's certified real isolation, and a
decoupled one (each constraint holding one unknown: a hexapod's IKP) as univariates
(:func:`orthoglide_cas.algebra.real_solving.route_of`); the lists returned carry the complex
count (:class:`Solutions`).  A DKP whose pose has a unit quaternion ``q`` with constraints
even in it (:func:`quaternion_of`) reports each pose once, ``q`` with ``w ≥ 0``.

The exact real solving is :func:`orthoglide_cas.algebra.real_solving.real_solutions` and the
home's labels :func:`orthoglide_cas.mechanism.home_label` (both re-exported here).

Examples
--------
>>> from orthoglide_cas.mechanisms import ORTHOGLIDE
>>> sols = ikp_solutions(ORTHOGLIDE, [10.0, -20.0, 30.0], route="generic")
>>> len(sols), sols[0].label, sols[0].status
(8, '+++', 'proved')
>>> dkp(ORTHOGLIDE, [310.0, 310.0, 310.0], route="generic").round(9) + 0.0
array([0., 0., 0.])
"""


from __future__ import annotations

from orthoglide_cas.algebra.krawczyk import MAX_BOX_RADIUS
from orthoglide_cas.algebra.real_solving import real_solutions
from orthoglide_cas.kinematics.solvers._continuation import (
    Branch,
    Branches,
    Track,
    dkp_near,
    follow_ikp,
    follow_ikp_paths,
    label_determines_solution,
    track,
)
from orthoglide_cas.kinematics.solvers._quaternion import quaternion_of
from orthoglide_cas.kinematics.solvers._solve import (
    MAX_MAGNITUDE,
    MIN_MAGNITUDE,
    ROUTES,
    ClosedForm,
    Solution,
    Solutions,
    certify_solution,
    closed_form,
    dkp,
    dkp_all,
    dkp_solutions,
    ikp,
    ikp_all,
    ikp_solutions,
)
from orthoglide_cas.mechanism import home_label

__all__ = ["Branch", "Branches", "follow_ikp", "follow_ikp_paths", "label_determines_solution",
           "dkp_near", "Solution", "ClosedForm", "Track", "ROUTES", "closed_form",
           "home_label", "real_solutions", "ikp_solutions", "dkp_solutions", "ikp_all",
           "dkp_all", "ikp", "dkp", "certify_solution", "track", "MAX_BOX_RADIUS",
           "MIN_MAGNITUDE", "MAX_MAGNITUDE", "Solutions", "quaternion_of"]
