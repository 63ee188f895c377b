"""The direct kinematics of any mechanism as one polynomial: the pose eliminated but one
coordinate.

For a planar 3-RPR-like mechanism (three joints, a pose ``(x, y, c, s)`` with one angle pair)
it is the classical sextic in ``t = tan(φ/2)`` (:func:`orthoglide_cas.mechanisms.rpr3.
dkp_univariate`), symbolic in the joints or at given ones, with its factors over the
mechanism's field, its norm over ``ℚ`` and its real roots.  For any other mechanism the joints
must be numbers: the constraints and relations at those joints, every pose coordinate but the
last eliminated (:func:`orthoglide_cas.algebra.elimination.eliminate`).

Examples
--------
>>> from fractions import Fraction
>>> from orthoglide_cas.mechanisms import LINEAR_DELTA
>>> res = dkp_projection(LINEAR_DELTA, [Fraction(200)] * 3, cache=False)
>>> res.heading, res.facts, list(res.parts)
('dkp of linear_delta (l = 250)', {'joints': ['200', '200', '200']}, ['dkp'])
"""

from __future__ import annotations

from orthoglide_cas.analysis.robot_projection import RobotProjection, mechanism_params
from orthoglide_cas.base.exceptions import InputError

__all__ = ["dkp_projection", "univariate_facts", "has_univariate"]


def has_univariate(mech) -> bool:
    """Whether the DKP is taken as the 3-RPR's univariate in ``t = tan(φ/2)`` (an angle pair,
    three joints, a pose of four variables).

    Parameters
    ----------
    mech : Mechanism
        Any mechanism.

    Returns
    -------
    bool
        True when ``mech`` has an angle pair
        (:attr:`~orthoglide_cas.mechanism.Mechanism.angle_pairs`), three joints and four pose
        variables, so :func:`dkp_projection` uses the univariate (also for symbolic joints);
        False otherwise.

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import LINEAR_DELTA, RPR3
    >>> has_univariate(RPR3), has_univariate(LINEAR_DELTA)
    (True, False)
    """
    return bool(mech.angle_pairs) and len(mech.joints) == 3 and len(mech.pose) == 4


def dkp_projection(mech, joints=None, *, engine: str = "auto", cache=None,
                   what: str = "joints") -> RobotProjection:
    """The DKP's univariate of a mechanism and its facts (``eliminate dkp --robot``).

    Parameters
    ----------
    mech : Mechanism
        Any mechanism.
    joints : sequence of exact numbers, optional
        One value per joint; None: symbolic (only where :func:`has_univariate`).
    engine : str, optional
        The elimination engine of a mechanism without the univariate (default ``"auto"``).
    cache : bool or None, optional
        Read and write the elimination cache (None: the default).
    what : str, optional
        How the joints are named in an error message (the command line: ``"--joints"``).

    Returns
    -------
    RobotProjection
        ``"dkp"``: the facts of :func:`univariate_facts` (after ``"joints"``), or the
        elimination as the part ``"dkp"``.

    Raises
    ------
    InputError
        Not one value per joint, or symbolic joints for a mechanism without the univariate.

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import LINEAR_DELTA
    >>> dkp_projection(LINEAR_DELTA, [1, 2])
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.exceptions.InputError: joints for linear_delta takes 3 values (rho1
    rho2 rho3), got 2
    """
    rho = joints
    if rho is not None and len(rho) != len(mech.joints):
        raise InputError(f"{what} for {mech.name} takes {len(mech.joints)} values "
                         f"({' '.join(s.name for s in mech.joints)}), got {len(rho)}")
    facts: dict = {"joints": "symbolic" if rho is None else [str(v) for v in rho]}
    parts: dict = {}
    if has_univariate(mech):
        from orthoglide_cas.mechanisms.rpr3 import dkp_univariate

        facts.update(univariate_facts(dkp_univariate(mech, rho), rho is not None))
    else:
        if rho is None:
            raise InputError(f"dkp of {mech.name}: give {what} (the generic univariate is "
                             "computed at numeric joints)")
        from orthoglide_cas.algebra.elimination import eliminate

        values = dict(zip(mech.joints, rho, strict=True))
        polys = [e.xreplace(values) for e in (*mech.F, *mech.R)]
        parts["dkp"] = eliminate(polys, eliminate=mech.pose[:-1], keep=mech.pose[-1:],
                                 engine=engine, cache=cache)
    return RobotProjection("dkp", None, parts, facts, robot=mech.name,
                           params=mechanism_params(mech))


def univariate_facts(uni, numeric: bool) -> dict:
    """The printed facts of a :class:`~orthoglide_cas.mechanisms.rpr3.Univariate`.

    At numeric joints: its factors over the field, the polynomial, its norm over ``ℚ`` (over
    ``ℚ(h)``) and the number of real roots.  Symbolic: the term count and whether it is
    irreducible, decided by its specialisation at the literature's joints.

    Parameters
    ----------
    uni : Univariate
        The DKP univariate (:func:`~orthoglide_cas.mechanisms.rpr3.dkp_univariate`).
    numeric : bool
        Whether the joints are numbers.

    Returns
    -------
    dict
        Fact name → text, number or list (as ``eliminate`` prints them).

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import RPR3
    >>> from orthoglide_cas.mechanisms.rpr3 import LITERATURE_JOINTS, dkp_univariate
    >>> facts = univariate_facts(dkp_univariate(RPR3, LITERATURE_JOINTS), True)
    >>> facts["degree"], facts["real roots"]
    (6, 6)
    """
    import sympy as sp

    out = {"univariate": f"in t = tan(phi/2), over {uni.field}",
           "degree": uni.degree, "terms": uni.terms}
    if numeric:
        facs = uni.factors()
        out["factors over the field"] = [f"degree {sp.Poly(f, uni.t).degree()}"
                                         + (f", multiplicity {m}" if m > 1 else "")
                                         for f, m in facs]
        out["polynomial"] = sp.sstr(uni.poly)
        if uni.algebraic is not None:
            nf = uni.norm_factors()
            out["norm over Q"] = (f"degree {sp.Poly(uni.norm, uni.t).degree()}, factors of "
                                  f"degree {[int(sp.Poly(f, uni.t).degree()) for f, _m in nf]}")
        out["real roots"] = len(uni.real_roots())
    else:
        from orthoglide_cas.mechanisms.rpr3 import LITERATURE_JOINTS, dkp_univariate

        out["polynomial"] = {"terms": uni.terms, "derived": sp.sstr(uni.poly)}
        special = dkp_univariate(uni.mechanism, LITERATURE_JOINTS)
        facs = special.factors()
        if len(facs) == 1 and facs[0][1] == 1 and special.degree == uni.degree:
            out["factors over the field"] = (
                "irreducible in t (its specialisation at rho = "
                f"{tuple(float(v) for v in LITERATURE_JOINTS)} is irreducible of degree "
                f"{uni.degree})")
        else:
            out["factors over the field"] = "not decided symbolically"
    return out
