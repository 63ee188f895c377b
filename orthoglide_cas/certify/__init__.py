"""Certified evaluation with ball arithmetic: proofs about what the numeric stages computed.

Everything here is computed with python-flint's ``arb`` balls (rigorous error bounds on every
operation) and ``arb_series`` (truncated Taylor series with ball coefficients), so a
``proved`` status is a proof, up to the correctness of the libraries, about the *exact*
mathematical objects: the float inputs are taken as exact binary numbers, ``l``, the circle
data and the paper's constants ``k1, k2, k3`` as exact rationals.

Four kinds of certificate:

* **Point certificates** (:func:`certify_ikp`, :func:`certify_dkp`): a Krawczyk box around
  each numeric IKP or DKP solution, proven to contain exactly one solution of ``F(ρ, X) = 0``
  of the requested working / assembly mode, with the float solution inside it.
* **Projection certificates** (:func:`projection_certificates`): along a circle, the
  Gröbner-derived joint-space equations Υ(ρ, c, s) enclose 0 on the certified IKP boxes (the
  paper's two projection methods agree), ε(ρ) and ξ(X) exclude 0 there (regular), and
  (:func:`locate_parallel_singularity`) they enclose 0 on a certified singular configuration.
* **Whole-trajectory certificates** (:func:`certify_path`): for *all* t in [0, T], the path
  stays in the workspace of the working mode, det(A) ≠ 0 and det(B) ≠ 0.  Proofs by
  subdivision of [0, T] with degree-6 Taylor forms in t (``arb_series`` evaluated at the
  midpoint, Lagrange remainder from the series evaluated on the whole subinterval);
  disproofs by a certified point value or by a certified sign change (intermediate values).
* **Certified extrema** (:func:`certify_extrema`): lower and upper bounds on
  ``max_t |ΔX_i(t)|`` (Eq. 15, the paper's ×10³ convention) to a relative width, by branch and
  bound over t, and an enclosure of each time average (rigorous quadrature of the Taylor
  forms).

:func:`certify_trajectory` runs them all and returns a :class:`TrajectoryCertificate`.

The parts, each importing only parts named before it (lazy imports too): ``_claims`` (claims
and results), ``_geometry`` (the legs on balls), ``_taylor`` (the path as Taylor series in t
and the shared subdivision), ``_search`` (the branch and bound for a max and the rigorous
quadrature on that subdivision), ``_point_certificates`` (:class:`PointCertificates`, what
every point certificate returns), ``_mechanism`` (any other mechanism: the path claims from
:func:`orthoglide_cas.path.feasibility.decide_path`, point boxes from
:mod:`orthoglide_cas.kinematics.solvers`), ``_mechanism_extrema`` (any other mechanism's
certified max and mean, on ``_search``), ``_route`` (the one place the ``robot`` argument is
read: the Orthoglide, or the generic certificate of a name for any other mechanism),
``_path`` (workspace, det A, det B for all t), ``_points`` (Krawczyk point certificates, on
:mod:`orthoglide_cas.algebra.krawczyk`), ``_projections`` (Υ, ε, ξ), ``_extrema`` (the
certified max and mean, on ``_search``), ``_trajectory`` (everything about one trajectory);
the last four but ``_projections`` ask ``_route`` which certificate a robot gets.

Any mechanism: ``certify_path``, ``certify_ikp``, ``certify_dkp`` and ``certify_trajectory``
take ``robot=`` any :class:`~orthoglide_cas.mechanism.Mechanism`; one with the Orthoglide's
equations runs the Orthoglide's certificates unchanged, any other the generic ones
(:func:`certify_mechanism_path`, :func:`certify_mechanism_ikp`, :func:`certify_mechanism_dkp`).
:func:`certify_extrema` and :func:`certify_trajectory` certify the extrema and means of any
mechanism without relations (:func:`certify_mechanism_extrema`: Taylor models of the IKP
branch, its coefficients from F(ρ(t), X(t)) ≡ 0 order by order, along a chained tube of
Krawczyk boxes in t; default width :data:`GENERIC_WIDTH` = 1e-3 when called directly).

Examples
--------
>>> from orthoglide_cas.path.trajectory import paper_trajectory
>>> cert = certify_path(paper_trajectory("T3"))
>>> [c.status for c in cert]
['proved', 'proved', 'proved']
"""

from __future__ import annotations

from orthoglide_cas import kinematics as kin  # noqa: F401 - ``certify.kin``, used by the docs
from orthoglide_cas.algebra.krawczyk import MAX_BOX_RADIUS  # noqa: F401
from orthoglide_cas.certify import _claims
from orthoglide_cas.certify._claims import STATUSES, Claim, TrajectoryCertificate  # noqa: F401
from orthoglide_cas.certify._extrema import certify_extrema
from orthoglide_cas.certify._mechanism import (
    certify_mechanism_dkp,
    certify_mechanism_ikp,
    certify_mechanism_path,
)
from orthoglide_cas.certify._mechanism_extrema import GENERIC_WIDTH, certify_mechanism_extrema
from orthoglide_cas.certify._path import (  # noqa: F401
    _claim_workspace_subdivision,
    certify_path,
    circle_workspace_exact,
)
from orthoglide_cas.certify._points import PointCertificates, certify_dkp, certify_ikp
from orthoglide_cas.certify._projections import (  # noqa: F401
    _xi_terms,
    epsilon_polynomial,
    locate_parallel_singularity,
    projection_certificates,
    upsilon_polynomials,
    xi_polynomial,
)
from orthoglide_cas.certify._taylor import _Path, _Tree  # noqa: F401 - used by the tests and the benchmark
from orthoglide_cas.certify._trajectory import certify_trajectory, enclose_at

#: Default relative width of the certified extrema and means.
DEFAULT_WIDTH = _claims.DEFAULT_WIDTH

__all__ = [
    "DEFAULT_WIDTH",
    "GENERIC_WIDTH",
    "Claim",
    "TrajectoryCertificate",
    "PointCertificates",
    "certify_ikp",
    "certify_dkp",
    "enclose_at",
    "certify_path",
    "certify_mechanism_path",
    "certify_mechanism_ikp",
    "certify_mechanism_dkp",
    "certify_mechanism_extrema",
    "circle_workspace_exact",
    "certify_extrema",
    "projection_certificates",
    "locate_parallel_singularity",
    "certify_trajectory",
    "upsilon_polynomials",
    "epsilon_polynomial",
    "xi_polynomial",
]
