"""Projection certificates: the Gröbner-derived Υ, ε and ξ checked on certified boxes.

The polynomials (:func:`upsilon_polynomials`, :func:`epsilon_polynomial`,
:func:`xi_polynomial`, from the shared elimination engine) as term lists on balls;
:func:`projection_certificates` at samples of a trajectory (IKP and DKP boxes, Υ ∋ 0,
ε ∌ 0, ξ ∌ 0); :func:`locate_parallel_singularity`, where both enclose 0.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
from flint import arb

from orthoglide_cas import kinematics as kin
from orthoglide_cas.algebra.balls import bounds, coef, eval_terms, hull, sympy_terms, to_arb
from orthoglide_cas.base.exceptions import InputError, OrthoglideError
from orthoglide_cas.base.limits import MAX_CERTIFY_SAMPLES, check_samples
from orthoglide_cas.base.paper import LEG_LENGTH
from orthoglide_cas.certify._claims import Claim, _sample_claim
from orthoglide_cas.certify._geometry import _det_a, _legs
from orthoglide_cas.certify._path import _refine_bracket, _sign_change, _sign_search
from orthoglide_cas.certify._points import certify_dkp, certify_ikp
from orthoglide_cas.certify._taylor import _Path, _Tree
from orthoglide_cas.mechanisms.orthoglide import PROTOTYPE, RHO_SYMBOLS, Orthoglide
from orthoglide_cas.path.trajectory import Circle, paper_trajectory  # noqa: F401 - doctests


def _cs_symbols():
    from orthoglide_cas.path.projections import C as cos_symbol
    from orthoglide_cas.path.projections import S as sin_symbol

    return cos_symbol, sin_symbol


@lru_cache(maxsize=32)
def _upsilon(center: tuple, radius, plane: str, duration, l):
    from orthoglide_cas.path.projections import trajectory

    circle = Circle(center, radius, plane, duration)
    return trajectory(circle, l=l, parts=("upsilon",), samples=0).parts["upsilon"]


def upsilon_polynomials(circle: Circle, robot: Orthoglide = PROTOTYPE):
    """Υ: generators of the joint-space image of a circle, by Gröbner elimination.

    The system Ψ = [X - τ(c, s), F(ρ, X), c² + s² - 1] (the paper's Eq. 10 with
    ``c = cos θ, s = sin θ``) is reduced by the shared elimination engine
    (:func:`orthoglide_cas.path.projections.trajectory`), x, y, z eliminated (Eq. 11).

    Parameters
    ----------
    circle : Circle
        The path (exact circle data, mm).
    robot : Orthoglide, optional
        Its leg length ``l`` (mm).

    Returns
    -------
    tuple of sympy.Expr
        The elimination's generators in ``rho1, rho2, rho3, c, s``.

    Examples
    --------
    >>> polys = upsilon_polynomials(paper_trajectory("T3"))
    >>> len(polys), sorted(str(v) for v in polys[-1].free_symbols)
    (4, ['c', 's'])
    """
    if not isinstance(circle, Circle):
        raise InputError("Υ is derived for circles only")
    el = _upsilon(tuple(circle.center), circle.radius, circle.plane, circle.duration, robot.l)
    return el.generators


def _upsilon_terms(circle: Circle, robot: Orthoglide):
    el = _upsilon(tuple(circle.center), circle.radius, circle.plane, circle.duration, robot.l)
    c, s = _cs_symbols()
    order = [el.variables.index(v) for v in (*RHO_SYMBOLS, c, s)]
    return [[(tuple(exps[k] for k in order), to_arb(int(coeff))) for exps, coeff in p.items()]
            for p in el.int_polys]


@lru_cache(maxsize=8)
def epsilon_polynomial(l=LEG_LENGTH):
    """ε(ρ) = Q - 4 l² M, the joint-space image of the parallel singularities.

    The generator of ``⟨F, det A⟩ ∩ ℚ[ρ]`` from the shared elimination engine
    (:func:`orthoglide_cas.kinematics.singularity.epsilon`).  It is ``-E(ρ)`` with E the radicand of
    the derived direct kinematics, so ``det(A)² = -16 ε`` on the variety, and ε < 0 at
    regular configurations.  The paper's Eq. 5 prints ``-16 M`` where ``-4 l² M = -384400 M``
    belongs.

    Parameters
    ----------
    l : int, Fraction or sympy.Rational, optional
        The leg length, mm (default the prototype's 310).

    Returns
    -------
    sympy.Expr
        ε in ``rho1, rho2, rho3``, normalised so that the coefficient of ``rho1⁴ rho2²``
        is 1.

    Examples
    --------
    >>> import sympy as sp
    >>> r1, r2, r3 = RHO_SYMBOLS
    >>> sp.Poly(epsilon_polynomial(310), r1, r2, r3).coeff_monomial(r1**2 * r2**2)
    -384400
    """
    import sympy as sp

    from orthoglide_cas.kinematics.singularity import epsilon

    (g,) = epsilon(l).generators
    r1, r2, _ = RHO_SYMBOLS
    lead = sp.Poly(g, *RHO_SYMBOLS).coeff_monomial(r1**4 * r2**2)
    return sp.expand(g / lead)


@lru_cache(maxsize=8)
def _epsilon_terms(l):
    return sympy_terms(epsilon_polynomial(l), RHO_SYMBOLS)


@lru_cache(maxsize=1)
def _xi_elimination():
    from orthoglide_cas.kinematics.singularity import xi

    return xi(None)


def xi_polynomial():
    """ξ(X, l): the Cartesian image of the parallel singularities of all 8 working modes.

    The generator of ``⟨F, det A⟩ ∩ ℚ[X, l]`` from the shared elimination engine
    (:func:`orthoglide_cas.kinematics.singularity.xi`): degree 18 (the paper's degree), a degree-14
    surface times the square of the sphere ``x² + y² + z² = l²`` (on which the working mode
    whose ρ vanish has three equal legs).  Variables ``x, y, z, l``.

    Returns
    -------
    sympy.Expr
        ξ in ``x, y, z, l``.

    Examples
    --------
    >>> import sympy as sp
    >>> sp.Poly(xi_polynomial()).total_degree()
    18
    """
    (g,) = _xi_elimination().generators
    return g


@lru_cache(maxsize=1)
def _xi_terms():
    el = _xi_elimination()
    names = [str(v) for v in el.variables]
    order = [names.index(v) for v in ("x", "y", "z", "l")]
    (poly,) = el.int_polys
    return [(tuple(exps[k] for k in order), to_arb(int(coeff))) for exps, coeff in poly.items()]


def _epsilon_at(rho_balls, l):
    return eval_terms(_epsilon_terms(l), rho_balls)


def _xi_at(X_balls, l):
    return eval_terms(_xi_terms(), list(X_balls) + [to_arb(l)])


# --------------------------------------------------------------------------------------
# Projection certificates along a trajectory
# --------------------------------------------------------------------------------------


def projection_certificates(traj, samples: int = 101, mode="+++",
                            robot: Orthoglide = PROTOTYPE) -> list[Claim]:
    """Certificates at uniform samples t_k: IKP and DKP boxes, Υ ∋ 0, ε ∌ 0, ξ ∌ 0.

    At each t_k the pose X(t_k) is a ball (exact circle data, arb sin/cos); the numeric IKP
    solution gets a Krawczyk box valid for every X in that ball; on the box Υ(ρ, cos θ, sin θ)
    must enclose 0 (Gröbner projection = substitution into the IKP), ``-16 ε(ρ) - det(A)²``
    must enclose 0 and ε must exclude it (regular), and ξ(X) must exclude 0 (no working mode
    singular).  The numeric DKP of the float ρ(t_k) gets a Krawczyk box too.

    Parameters
    ----------
    traj : Circle or Segment
        The path (mm, s).
    samples : int, optional
        Uniform samples on [0, T] (at most ``MAX_CERTIFY_SAMPLES``).
    mode : str, optional
        The working mode (three signs).
    robot : Orthoglide, optional

    Returns
    -------
    list of Claim
        ``ikp_point_certificates``, ``dkp_point_certificates``, ``upsilon_encloses_zero``,
        ``epsilon_regular``, ``xi_regular``, each about the samples only.

    Examples
    --------
    >>> claims = projection_certificates(paper_trajectory("T1"), samples=11)
    >>> [(c.claim, c.status) for c in claims]  # doctest: +NORMALIZE_WHITESPACE
    [('ikp_point_certificates', 'proved'), ('dkp_point_certificates', 'proved'),
     ('upsilon_encloses_zero', 'proved'), ('epsilon_regular', 'proved'),
     ('xi_regular', 'proved')]
    """
    samples = check_samples(samples, maximum=MAX_CERTIFY_SAMPLES)
    path = _Path(traj, mode, robot)
    t = np.linspace(0.0, path.duration, samples)
    Xb = [path.position(arb(float(tk))) for tk in t]
    try:
        rho = kin.ikp(traj.position(t), path.mode, robot)
    except OrthoglideError as exc:  # outside the workspace: nothing to certify at the samples
        why = f"numeric IKP failed: {exc}"
        names = ("ikp_point_certificates", "dkp_point_certificates", "upsilon_encloses_zero",
                 "epsilon_regular", "xi_regular")
        return [Claim(n, "at the samples", "undecided", why) for n in names]
    ikp_cert = certify_ikp(Xb, rho, path.mode, robot)
    claims = [_sample_claim("ikp_point_certificates",
                            f"a Krawczyk box around each numeric IKP solution at {samples} "
                            "samples holds exactly one solution of the working mode",
                            ikp_cert.status, t,
                            extra={"max_box_radius_mm": ikp_cert.max_radius})]
    try:
        assembly = int(np.sign(kin.det_a(traj.position(t), rho)[0])) or -1
        X_float = kin.dkp(rho, assembly, robot)
        dkp_cert = certify_dkp(rho, X_float, assembly, robot)
        claims.append(_sample_claim(
            "dkp_point_certificates",
            f"a Krawczyk box around each numeric DKP solution (assembly {assembly:+d}) of the "
            f"float rho(t_k) holds exactly one solution", dkp_cert.status, t,
            extra={"max_box_radius_mm": dkp_cert.max_radius}))
    except OrthoglideError as exc:  # no real DKP, or rho1 = 0 / rho2 = 0 in its formula
        claims.append(Claim("dkp_point_certificates", "at the samples", "undecided",
                            f"numeric DKP failed: {exc}"))
    boxes = []
    for n in range(samples):
        if ikp_cert.status[n] == "proved":
            boxes.append([hull(ikp_cert.lower[i, n], ikp_cert.upper[i, n]) for i in range(3)])
        else:
            boxes.append(None)
    # Υ
    if isinstance(traj, Circle):
        terms = _upsilon_terms(traj, robot)
        status = []
        for n in range(samples):
            if boxes[n] is None:
                status.append("undecided")
                continue
            cs, sn = path.angle(arb(float(t[n])))
            values = [eval_terms(tm, boxes[n] + [cs, sn]) for tm in terms]
            status.append("proved" if all(v.contains(0) for v in values) else "disproved")
        claims.append(_sample_claim(
            "upsilon_encloses_zero",
            f"the {len(terms)} Groebner-derived Upsilon_i(rho, cos theta, sin theta) enclose 0 "
            "on the certified IKP boxes (elimination and IKP substitution agree)",
            np.array(status), t))
    # ε and det(A)^2 = -16 ε
    status = []
    for n in range(samples):
        if boxes[n] is None:
            status.append("undecided")
            continue
        eps = _epsilon_at(boxes[n], robot.l)
        det = _det_a(_legs(Xb[n], boxes[n]))
        identity = (det * det + 16 * eps).contains(0)
        if not identity or eps > 0:
            status.append("disproved")
        else:
            status.append("proved" if eps < 0 else "undecided")
    claims.append(_sample_claim(
        "epsilon_regular",
        "eps(rho) < 0 on the certified IKP boxes (regular), with det(A)^2 + 16 eps "
        "enclosing 0", np.array(status), t))
    status = []
    for n in range(samples):
        xi = _xi_at(Xb[n], robot.l)
        status.append("proved" if (xi > 0 or xi < 0) else "undecided")
    claims.append(_sample_claim(
        "xi_regular", "xi(X) != 0 at the samples (no working mode singular there)",
        np.array(status), t))
    return claims


def locate_parallel_singularity(traj, mode="+++", robot: Orthoglide = PROTOTYPE, *,
                                _tree=None) -> dict | None:
    """A certified singular configuration on a path that crosses det(A) = 0.

    Finds a t-interval on which det(A(t)) certifiably changes sign (so it contains a
    singular configuration), shrinks it, and evaluates ε(ρ) and ξ(X) on the balls of ρ and
    X over that interval: both must enclose 0.  Returns None if no crossing is certified.

    Parameters
    ----------
    traj : Circle or Segment
        The path (mm, s).
    mode : str, optional
        The working mode (three signs).
    robot : Orthoglide, optional

    Returns
    -------
    dict or None
        ``t_range`` (s), the balls ``X`` and ``rho`` (mm) over it as ``[lower, upper]`` per
        coordinate, ``epsilon`` and ``xi`` enclosures, and ``epsilon_encloses_zero``,
        ``xi_encloses_zero`` (bool); None without a certified crossing.

    Examples
    --------
    >>> sing = locate_parallel_singularity(Circle((100, 100, 100), radius=100))
    >>> sing["epsilon_encloses_zero"], sing["xi_encloses_zero"]
    (True, True)
    >>> locate_parallel_singularity(paper_trajectory("T3")) is None
    True
    """
    tree = _tree or _Tree(_Path(traj, mode, robot))
    path = tree.path
    leaves, points = _sign_search(tree, "detA", path.duration * 2.0**-40)
    change = _sign_change(leaves, points)
    if change is None:
        return None
    t1, t2 = _refine_bracket(path, "detA", *change[:3])
    ball = hull(t1, t2)
    out = path.chain(ball, n=1, rates=False)
    X = [coef(v, 0) for v in out["X"]]
    rho = [coef(v, 0) for v in out["rho"]]
    eps = _epsilon_at(rho, robot.l)
    xi = _xi_at(X, robot.l)
    return {"t_range": [t1, t2], "X": [list(bounds(v)) for v in X],
            "rho": [list(bounds(v)) for v in rho],
            "epsilon": list(bounds(eps)), "xi": list(bounds(xi)),
            "epsilon_encloses_zero": bool(eps.contains(0)),
            "xi_encloses_zero": bool(xi.contains(0))}
