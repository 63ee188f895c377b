"""Whole-path claims: workspace, det(A) ≠ 0 and det(B) ≠ 0 for all t in [0, T].

Sign certificates by subdivision of the shared :class:`~._taylor._Tree` (:func:`_sign_search`,
with disproofs by a certified point value or a certified sign change, :func:`_sign_change`,
:func:`_refine_bracket`), the claims built from them, :func:`certify_path`, and the
independent exact root-counting engine for circles, :func:`circle_workspace_exact`.
"""

from __future__ import annotations

import math
from fractions import Fraction

from flint import arb

from orthoglide_cas import kinematics as kin
from orthoglide_cas.algebra.balls import coef, lower, upper
from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.certify._claims import Claim, _fmt_t, _merge
from orthoglide_cas.certify._route import route
from orthoglide_cas.certify._taylor import _Path, _Tree
from orthoglide_cas.mechanisms.orthoglide import PROTOTYPE, Orthoglide
from orthoglide_cas.path.trajectory import Circle, paper_trajectory  # noqa: F401 - doctests


def _sign_search(tree: _Tree, key: str, min_width: float, max_depth: int = 48):
    """Subdivide until ``key`` is sign-definite on every piece (or give up locally).

    Returns ``(leaves, points)``: leaves ``(a, b, sign, lower, upper)`` with sign +1/-1
    (certified on [a, b]), 0 (undecided, defined) or None (undefined), and certified point
    values ``(t, sign)`` found on the way.
    """
    leaves, points = [], []
    stack = list(reversed(tree.roots))
    while stack:
        node = stack.pop()
        enc = node.enclosure(key)
        if enc is not None and (enc > 0 or enc < 0):
            leaves.append((node.a, node.b, 1 if enc > 0 else -1, lower(enc), upper(enc)))
            continue
        mid = node.value_at_mid(key)
        if mid is not None and (mid > 0 or mid < 0):
            points.append((node.mid, 1 if mid > 0 else -1))
        small = node.b - node.a <= min_width or node.depth >= max_depth
        if enc is None and (node.depth >= 12 or node.outside()):
            small = True
        if small or tree.exhausted:
            leaves.append((node.a, node.b, None if enc is None else 0, math.nan, math.nan))
            continue
        left, right = tree.split(node)
        stack.extend((right, left))
    return leaves, points


def _sign_change(leaves, points):
    """The first t-range [t1, t2] with certified opposite signs at its ends and the function
    defined (continuous) everywhere in between, or None."""
    events = []  # (start, end, sign); sign None marks a barrier (function undefined there)
    barriers = []
    for a, b, sign, _, _ in leaves:
        if sign is None:
            events.append((a, b, None))
            barriers.append((a, b))
        elif sign != 0:
            events.append((a, b, sign))
    # a point value inside an undefined piece says nothing about continuity around it
    events += [(t, t, s) for t, s in points if not any(a <= t <= b for a, b in barriers)]
    events.sort(key=lambda e: (e[0], e[1]))
    last = None
    for a, b, sign in events:
        if sign is None:
            last = None
            continue
        if last is not None and last[2] != sign:
            return last[1], a, last[2], sign
        last = (a, b, sign)
    return None


def _refine_bracket(path: _Path, key: str, t1: float, t2: float, s1: int, steps: int = 60):
    """Shrink [t1, t2] (certified sign s1 at t1, -s1 at t2) by bisection on point values."""
    for _ in range(steps):
        m = 0.5 * (t1 + t2)
        if not t1 < m < t2:
            break
        value = path.chain(arb(m), n=1, rates=False).get(key)
        value = None if value is None else coef(value, 0)
        if value is None or not (value > 0 or value < 0):
            break
        if (value > 0) == (s1 > 0):
            t1 = m
        else:
            t2 = m
    return t1, t2

# --------------------------------------------------------------------------------------
# Whole-trajectory claims
# --------------------------------------------------------------------------------------


def _claim_workspace(tree: _Tree) -> Claim:
    claim = _claim_workspace_subdivision(tree)
    path = tree.path
    if path.kind != "circle":
        return claim
    exact = circle_workspace_exact(path.traj, path.robot)
    claim.data["exact_root_counting"] = exact
    if claim.status == "proved" and not exact["inside"] or (
            claim.status == "disproved" and exact["inside"]):  # pragma: no cover - a bug
        claim.status = "undecided"
        claim.detail = f"the subdivision and root-counting engines disagree: {claim.detail}"
    elif claim.status == "undecided":
        if exact["inside"]:
            claim.status = "proved"
            claim.detail = ("proved by exact root counting (no real zero of any radicand on "
                            f"the circle); subdivision alone was inconclusive: {claim.detail}")
        else:
            bad = [k for k in ("R1", "R2", "R3") if not exact[k]["positive"]]
            claim.status = "disproved"
            claim.detail = (f"{' and '.join(bad)} not positive everywhere on the circle "
                            "(exact root counting: a real zero, e.g. tangent to the workspace "
                            f"boundary); subdivision: {claim.detail}")
    else:
        claim.detail += "; exact root counting agrees"
    return claim


def _claim_workspace_subdivision(tree: _Tree) -> Claim:
    path = tree.path
    statement = (f"the path stays inside the workspace of mode {kin.mode_string(path.mode)}: "
                 "l^2 - X_j^2 - X_k^2 > 0 for all t in [0, T]")
    min_width = path.duration * 2.0**-40
    margins, undecided = [], []
    for i in range(3):
        key = f"R{i + 1}"
        leaves, points = _sign_search(tree, key, min_width)
        negative = [t for t, s in points if s < 0] + [
            0.5 * (a + b) for a, b, s, _, _ in leaves if s == -1]
        if negative:
            t_bad = min(negative)
            pair = ["y^2 + z^2", "x^2 + z^2", "x^2 + y^2"][i]
            data = {"t_range": [t_bad, t_bad], "radicand": key}
            change = _sign_change(leaves, points)
            if change is not None:
                t1, t2 = _refine_bracket(path, key, change[0], change[1], change[2])
                data["boundary_t_range"] = [t1, t2]
            return Claim("workspace", statement, "disproved",
                         f"{pair} > l^2 (certified) at {_fmt_t(t_bad)}", data)
        for a, b, s, lo, _ in leaves:
            if s == 1:
                margins.append(lo)
            else:
                undecided.append((a, b))
    if undecided:
        ranges = _merge(undecided)
        return Claim("workspace", statement, "undecided",
                     f"no sign proof on {_fmt_t(*ranges[0])} (tangent to the boundary?)",
                     {"t_ranges": [list(r) for r in ranges]})
    return Claim("workspace", statement, "proved",
                 f"certified min radicand >= {min(margins):.6g} mm^2 on all of [0, T]",
                 {"min_radicand_lower_mm2": min(margins)})


def _claim_nonzero(tree: _Tree, key: str, name: str, statement: str, what: str,
                   workspace: Claim) -> Claim:
    path = tree.path
    leaves, points = _sign_search(tree, key, path.duration * 2.0**-40)
    signs = {s for _, _, s, _, _ in leaves}
    if signs in ({1}, {-1}):
        sign = signs.pop()
        lows = [lo for *_, lo, _ in leaves]
        highs = [hi for *_, hi in leaves]
        bound = min(lows) if sign > 0 else -max(highs)
        return Claim(name, statement, "proved",
                     f"{what} {'> 0' if sign > 0 else '< 0'} on all of [0, T], "
                     f"|{what}| >= {bound:.6g}", {"sign": sign, "abs_lower": bound})
    change = _sign_change(leaves, points)
    if change is not None:
        t1, t2 = _refine_bracket(path, key, *change[:3])
        return Claim(name, statement, "disproved",
                     f"{what} changes sign (certified values of both signs, continuous in "
                     f"between) on {_fmt_t(t1, t2)}", {"t_range": [t1, t2]})
    exact = workspace.data.get("exact_root_counting")
    if key == "detB" and exact is not None and any(
            exact[k]["real_roots"] != 0 for k in ("R1", "R2", "R3")):
        zero = [k for k in ("R1", "R2", "R3") if exact[k]["real_roots"] != 0]
        where = workspace.data.get("boundary_t_range") or (workspace.data.get("t_ranges")
                                                          or [[0.0, path.duration]])[0]
        return Claim(name, statement, "disproved",
                     f"the radicand {zero[0]} has a real zero on the circle (exact root "
                     f"counting), where a factor X_i - rho_i of det(B) vanishes; near "
                     f"{_fmt_t(*where)}", {"t_range": list(where)})
    if key == "detB" and workspace.status == "disproved" and "boundary_t_range" in workspace.data:
        t1, t2 = workspace.data["boundary_t_range"]
        return Claim(name, statement, "disproved",
                     f"the radicand {workspace.data['radicand']} changes sign on "
                     f"{_fmt_t(t1, t2)}, so a factor X_i - rho_i of det(B) vanishes there",
                     {"t_range": [t1, t2]})
    bad = _merge([(a, b) for a, b, s, _, _ in leaves if s in (0, None)])
    undefined = any(s is None for _, _, s, _, _ in leaves)
    why = "rho(t) undefined (outside the workspace) on" if undefined else "no sign proof on"
    return Claim(name, statement, "undecided", f"{why} {_fmt_t(*bad[0])}",
                 {"t_ranges": [list(r) for r in bad]})


def certify_path(traj, mode=None, robot=PROTOTYPE, *, _tree=None) -> list[Claim]:
    """Prove, for all t in [0, T], workspace membership, det(A) ≠ 0 and det(B) ≠ 0.

    Parameters
    ----------
    traj : Circle or Segment
    mode : working mode (default ``+++``; for another mechanism its IKP label at the start,
        default the home's)
    robot : Orthoglide or Mechanism
        The Orthoglide (or a mechanism with its equations) gets the Taylor-model proofs
        below; any other mechanism the same three claims from its exact decision
        (:func:`~._mechanism.certify_mechanism_path`).

    Returns
    -------
    list of Claim
        ``workspace``, ``det_A_nonzero``, ``det_B_nonzero``.

    Examples
    --------
    >>> claims = certify_path(Circle((100, 100, 100), radius=100))
    >>> [(c.claim, c.status) for c in claims]  # crosses the parallel singular surface
    [('workspace', 'proved'), ('det_A_nonzero', 'disproved'), ('det_B_nonzero', 'proved')]
    >>> claims[1].data["t_range"][0] > 0.37
    True
    """
    if _tree is None:
        og, generic = route(robot, "path")
        if generic is not None:
            return generic(traj, mode)
        robot = og
    tree = _tree or _Tree(_Path(traj, "+++" if mode is None else mode, robot))
    ws = _claim_workspace(tree)
    det_a = _claim_nonzero(tree, "detA", "det_A_nonzero",
                           "det(A) != 0 for all t in [0, T] (no parallel singularity)",
                           "det(A)", ws)
    if det_a.proved:
        det_a.data["assembly_mode"] = det_a.data["sign"]
        det_a.detail += f"; assembly mode {det_a.data['sign']:+d} throughout"
    det_b = _claim_nonzero(tree, "detB", "det_B_nonzero",
                           "det(B) != 0 for all t in [0, T] (no serial singularity)",
                           "det(B)", ws)
    return [ws, det_a, det_b]


def circle_workspace_exact(circle: Circle, robot: Orthoglide = PROTOTYPE) -> dict:
    """Exact root counting: does a circle stay inside the workspace (every radicand > 0)?

    An independent engine for the ``workspace`` claim.  Along a circle (exact rational data)
    each radicand ``R_i = l² - X_j² - X_k²`` is a trigonometric polynomial in θ; with
    ``u = tan(θ/2)``, ``(1 + u²)² R_i`` is an integer polynomial in u whose real roots
    python-flint counts exactly (``fmpz_poly.complex_roots``: real roots have an exactly zero
    imaginary part).  ``R_i > 0`` for all θ iff it has no real root, ``R_i(0) > 0`` and
    ``R_i(π) > 0`` (u = ∞).  The time law maps [0, T] onto θ in [0, 2π], so this is the
    claim for all t.  ``real_roots`` counts multiplicities (-1: R_i vanishes identically).

    Parameters
    ----------
    circle : Circle
        The path (its centre and radius read exactly as the binary fractions they are, mm).
    robot : Orthoglide, optional
        Its leg length ``l`` (mm).

    Returns
    -------
    dict
        ``R1``, ``R2``, ``R3``: ``{"real_roots": int, "positive": bool}`` each, and
        ``inside``: True iff every radicand is positive for all t.

    Examples
    --------
    >>> circle_workspace_exact(paper_trajectory("T5"))["inside"]
    True
    >>> circle_workspace_exact(Circle((280, 0, 100)))["R2"]
    {'real_roots': 2, 'positive': False}
    """
    import sympy as sp
    from flint import fmpz_poly

    if not isinstance(circle, Circle):
        raise InputError("exact root counting is implemented for circles")
    u = sp.Symbol("u")
    cos_u, sin_u = (1 - u**2) / (1 + u**2), 2 * u / (1 + u**2)
    (i, j), (k,) = circle.axes, circle.fixed_axes
    center = [sp.Rational(*Fraction(v).as_integer_ratio()) for v in circle.center]
    r = sp.Rational(*Fraction(circle.radius).as_integer_ratio())
    X, X_pi = [None] * 3, [None] * 3
    X[i], X[j], X[k] = center[i] + r * sin_u, center[j] + r * cos_u, center[k]
    X_pi[i], X_pi[j], X_pi[k] = center[i], center[j] - r, center[k]
    l2 = sp.Rational(robot.l) ** 2
    # |X_n| >= |c_n| - r along the circle (|c_k| for the normal axis k): past l, the radicands
    # with X_n are negative for every theta (and root isolation on the huge coefficients of a
    # far-away circle would take minutes)
    far = [abs(center[n]) - (0 if n == k else r) > sp.Rational(robot.l) for n in range(3)]
    out: dict = {}
    for m in range(3):
        a, b = [n for n in range(3) if n != m]
        if far[a] or far[b]:
            out[f"R{m + 1}"] = {"real_roots": 0, "positive": False}
            continue
        poly = sp.Poly(sp.cancel((l2 - X[a] ** 2 - X[b] ** 2) * (1 + u**2) ** 2), u)
        _, integer = poly.clear_denoms()
        if integer.is_zero:  # R_i vanishes identically along the circle
            out[f"R{m + 1}"] = {"real_roots": -1, "positive": False}
            continue
        coeffs = [int(c) for c in reversed(integer.all_coeffs())]
        real = [mult for root, mult in fmpz_poly(coeffs).complex_roots()
                if root.imag.is_zero()]
        at_zero = poly.eval(0)
        at_pi = l2 - X_pi[a] ** 2 - X_pi[b] ** 2
        out[f"R{m + 1}"] = {"real_roots": int(sum(real)),
                            "positive": bool(not real and at_zero > 0 and at_pi > 0)}
    out["inside"] = all(out[f"R{m + 1}"]["positive"] for m in range(3))
    return out
