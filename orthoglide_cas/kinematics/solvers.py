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

The **fast route**: a mechanism may register closed forms (:func:`register_closed_form`); the
Orthoglide registers :func:`orthoglide_cas.kinematics.ikp_all` and ``dkp_all``.  ``route``
chooses: ``"auto"`` (closed form when registered), ``"generic"`` or ``"closed"``.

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

import weakref
from collections.abc import Callable
from dataclasses import dataclass
from fractions import Fraction

import flint
import numpy as np
import sympy as sp
from flint import arb, arb_mat

from orthoglide_cas.algebra.balls import eval_terms, hull, sympy_terms, working_precision
from orthoglide_cas.algebra.elimination import eliminate
from orthoglide_cas.algebra.krawczyk import MAX_BOX_RADIUS, box_radius, krawczyk, preconditioner
from orthoglide_cas.base.exceptions import InputError, SingularityError, WorkspaceError
from orthoglide_cas.mechanism import Mechanism, _floated, as_coords

__all__ = ["Branch", "Branches", "follow_ikp", "follow_ikp_paths", "label_determines_solution",
           "dkp_near", "Solution", "ClosedForm", "Track", "ROUTES",
           "register_closed_form", "closed_form",
           "home_label", "real_solutions", "ikp_solutions", "dkp_solutions", "ikp_all",
           "dkp_all", "ikp", "dkp", "certify_solution", "track", "MAX_BOX_RADIUS",
           "MIN_MAGNITUDE", "MAX_MAGNITUDE"]

ROUTES = ("auto", "generic", "closed")


# ----------------------------------------------------------------------------------------
# results
# ----------------------------------------------------------------------------------------

@dataclass(frozen=True, eq=False)
class Solution:
    """One real solution: its float value, branch label and Krawczyk certificate.

    Attributes
    ----------
    value : numpy.ndarray
        The solution (joints for the IKP, pose for the DKP), Newton-polished floats.
    label : str
        The branch: signs of ``∂F_i/∂ρ_i`` (IKP) or of ``det A_square`` (DKP); ``0`` where
        the float is exactly zero.
    status : str
        ``proved`` (the box ``[lower, upper]`` contains exactly one solution, and the label
        holds on all of it), ``undecided`` (no proof: e.g. at a singularity), ``disproved``
        (the box contains no solution) or ``unchecked`` (certification not asked for).
    lower, upper : numpy.ndarray
        The box (NaN when unchecked).
    route : str
        ``generic`` or ``closed form``.

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import ORTHOGLIDE
    >>> s = dkp_solutions(ORTHOGLIDE, [310.0, 310.0, 310.0])[-1]
    >>> s.label, s.proved, s.contains(s.value)
    ('-', True, True)
    """

    value: np.ndarray
    label: str
    status: str
    lower: np.ndarray
    upper: np.ndarray
    route: str = "generic"

    @property
    def proved(self) -> bool:
        """True when the Krawczyk test proved the box."""
        return self.status == "proved"

    def contains(self, values) -> bool:
        """Whether ``values`` lies in the box.

        Examples
        --------
        >>> from orthoglide_cas.mechanisms import ORTHOGLIDE
        >>> s = ikp_solutions(ORTHOGLIDE, [0.0, 0.0, 0.0])[0]
        >>> s.label, s.contains([310.0, 310.0, 310.0]), s.contains([310.0, 310.0, 311.0])
        ('+++', True, False)
        """
        v = np.asarray(values, dtype=float)
        return bool(np.all((self.lower <= v) & (v <= self.upper)))


@dataclass(frozen=True)
class ClosedForm:
    """Closed-form solvers of a mechanism family (fast routes).

    Each is a function ``(mech, values) -> {label: array}``: ``values`` coordinate first
    (``(k,)`` or ``(k, n)``), every real branch keyed by the generic label, NaN at samples
    where that branch has no real solution.

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import ORTHOGLIDE
    >>> closed_form(ORTHOGLIDE).ikp is not None
    True
    """

    ikp: Callable | None = None
    dkp: Callable | None = None


_CLOSED: dict[str, ClosedForm] = {}


def register_closed_form(mech: Mechanism, *, ikp: Callable | None = None,
                         dkp: Callable | None = None) -> None:
    """Register closed forms for every mechanism with ``mech``'s equations.

    The key is :attr:`Mechanism.structure_key` (the equations with symbolic parameters), so
    the closed forms must take the parameter values from the ``mech`` they are given.

    Parameters
    ----------
    mech : Mechanism
        Any mechanism of the family (its :attr:`Mechanism.structure_key` is the key).
    ikp, dkp : callable, optional
        ``(mech, values) -> {label: array}`` (see :class:`ClosedForm`); None leaves that
        problem to the generic solvers.

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import ORTHOGLIDE
    >>> register_closed_form(ORTHOGLIDE, ikp=closed_form(ORTHOGLIDE).ikp,
    ...                      dkp=closed_form(ORTHOGLIDE).dkp)
    """
    if not isinstance(mech, Mechanism):
        raise InputError(f"mech must be a Mechanism, got {type(mech).__name__}")
    for name, fn in (("ikp", ikp), ("dkp", dkp)):
        if fn is not None and not callable(fn):
            raise InputError(f"{name} must be callable")
    _CLOSED[mech.structure_key] = ClosedForm(ikp=ikp, dkp=dkp)


def closed_form(mech: Mechanism) -> ClosedForm | None:
    """The closed forms registered for ``mech``'s equations, or None.

    Parameters
    ----------
    mech : Mechanism

    Returns
    -------
    ClosedForm or None
        The registered ``ikp`` and ``dkp`` functions of ``mech``'s structure
        (:func:`register_closed_form`), or None.

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import ORTHOGLIDE, LINEAR_DELTA
    >>> closed_form(ORTHOGLIDE) is not None, closed_form(LINEAR_DELTA)
    (True, None)
    """
    from orthoglide_cas import mechanisms  # noqa: F401 - the built-ins register their closed forms

    return _CLOSED.get(_check_mech(mech).structure_key)


def _check_mech(mech) -> Mechanism:
    if not isinstance(mech, Mechanism):
        raise InputError(f"mech must be a Mechanism, got {mech!r:.60} "
                         f"(a {type(mech).__name__})")
    return mech


# ----------------------------------------------------------------------------------------
# the two problems, prepared once per mechanism
# ----------------------------------------------------------------------------------------

class _Problem:
    """The square system of one problem: unknowns, givens, equations, evaluators, terms."""

    def __init__(self, mech: Mechanism, kind: str) -> None:
        self.kind = kind
        if kind == "ikp":
            self.unknowns, self.givens = mech.joints, mech.pose
            self.exprs = mech.F
            jac = mech.B
        else:
            self.unknowns, self.givens = mech.pose, mech.joints
            self.exprs = (*mech.F, *mech.R)
            jac = mech.A_square
        gens = (*self.unknowns, *self.givens)
        self.jac = jac
        # det A_square as its expanded polynomial: its sign where the float determinant of the
        # matrix cancels to 0 (entries of 1e29 whose products cancel) and on a Krawczyk box
        self.det_num = None if kind == "ikp" else sp.lambdify(
            gens, _floated(mech.det_A), modules="numpy", dummify=True)
        self.det_terms = None if kind == "ikp" else sympy_terms(mech.det_A, gens)
        self.f_num = sp.lambdify(gens, list(self.exprs), modules="numpy", dummify=True)
        self.j_num = sp.lambdify(gens, jac.tolist(), modules="numpy", dummify=True)
        self.f_terms = [sympy_terms(e, gens) for e in self.exprs]
        self.j_terms = [[sympy_terms(e, gens) for e in row] for row in jac.tolist()]
        self.n = len(self.unknowns)

    def F(self, y, g) -> np.ndarray:
        return np.array(self.f_num(*y, *g), dtype=float)

    def J(self, y, g) -> np.ndarray:
        return np.array(self.j_num(*y, *g), dtype=float)

    def label_float(self, y, g) -> str:
        J = self.J(y, g)
        if self.kind == "ikp":
            return "".join(_sign_char(float(J[i, i])) for i in range(self.n))
        d = float(np.linalg.det(J))
        if d == 0 or not np.isfinite(d):  # cancelled: the expanded polynomial instead
            with np.errstate(all="ignore"):
                d = float(self.det_num(*y, *g))
        return _sign_char(d) if np.isfinite(d) else "0"

    def label_box(self, lower, upper, gballs) -> str | None:
        """The DKP label on the box ``[lower, upper]`` from det A's expanded polynomial in
        balls (no cancellation between the matrix entries), or None when not certain."""
        if self.kind == "ikp" or not np.all(np.isfinite(lower)) or \
                not np.all(np.isfinite(upper)):
            return None
        box = [hull(float(a), float(b)) for a, b in zip(lower, upper, strict=True)]
        d = eval_terms(self.det_terms, [*box, *gballs])
        return "+" if d > 0 else "-" if d < 0 else None

    def label_ball(self, JY: arb_mat) -> str | None:
        """The label on a box from the ball Jacobian, or None when a sign is not certain."""
        balls = [JY[i, i] for i in range(self.n)] if self.kind == "ikp" else [JY.det()]
        out = []
        for b in balls:
            if b > 0:
                out.append("+")
            elif b < 0:
                out.append("-")
            else:
                return None
        return "".join(out)

    def exact_system(self, given: np.ndarray, exact=None) -> list[sp.Expr]:
        """The system with the givens substituted exactly: ``exact`` (Fractions) when given,
        else the float givens as the exact rationals they are."""
        if exact is None:
            exact = [Fraction(float(v)) for v in given]
        subs = {s: sp.Rational(v.numerator, v.denominator)
                for s, v in zip(self.givens, exact, strict=True)}
        return [sp.expand(e.xreplace(subs)) for e in self.exprs]


def _sign_char(v: float) -> str:
    return "+" if v > 0 else "-" if v < 0 else "0"


_PROBLEMS: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def _problem(mech: Mechanism, kind: str) -> _Problem:
    per = _PROBLEMS.setdefault(mech, {})
    if kind not in per:
        per[kind] = _Problem(mech, kind)
    return per[kind]


def home_label(mech: Mechanism, problem: str) -> str:
    """The branch label of the home configuration, exactly.

    Parameters
    ----------
    mech : Mechanism
    problem : {"ikp", "dkp"}

    Returns
    -------
    str
        The IKP label (signs of ∂F_i/∂ρ_i) or the DKP label (sign of det A, or a number) of
        the home configuration.

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import ORTHOGLIDE
    >>> home_label(ORTHOGLIDE, "ikp"), home_label(ORTHOGLIDE, "dkp")
    ('+++', '-')
    """
    _check_mech(mech)
    point = mech.home_point
    if problem == "ikp":
        B = mech.B.xreplace(point)
        return "".join("+" if B[i, i] > 0 else "-" if B[i, i] < 0 else "0"
                       for i in range(len(mech.joints)))
    if problem == "dkp":
        d = mech.A_square.xreplace(point).det()
        return "+" if d > 0 else "-"
    raise InputError(f"problem must be 'ikp' or 'dkp', got {problem!r}")


# ----------------------------------------------------------------------------------------
# exact real solutions of a zero-dimensional system
# ----------------------------------------------------------------------------------------

_SEP = sp.Symbol("_t_separating")


def _trials(n: int):
    """Candidate separating forms.  Powers of 3 first: every ``Σ ±3^i`` differs, so the
    mirror-symmetric branches of a mechanism (``ρ_i = X_i ± r_i``) never collide in ``t``."""
    yield tuple(3**i for i in range(n))
    yield tuple((-1) ** i * (2 * i + 1) for i in range(n))
    for k in range(2, 8):
        yield tuple((i + 1) ** k % (7 + 4 * k) + 1 for i in range(n))


def _univariate(poly: dict, index: int) -> list[int] | None:
    """Ascending coefficients if ``poly`` involves only variable ``index``, else None."""
    coeffs: dict[int, int] = {}
    for m, c in poly.items():
        if any(e for j, e in enumerate(m) if j != index):
            return None
        coeffs[m[index]] = c
    return [coeffs.get(d, 0) for d in range(max(coeffs) + 1)]


def _shape(basis: list[dict], n: int):
    """``(h, [(rest_i, c_i)])`` when ``basis`` is ``[c_i u_i + rest_i(t)]_i + [h(t)]``."""
    if len(basis) != n + 1:
        return None
    h = _univariate(basis[-1], n)
    if h is None:
        return None
    gs = []
    for i, p in enumerate(basis[:-1]):
        lead = tuple(1 if j == i else 0 for j in range(n + 1))
        if lead not in p:
            return None
        rest = {m: c for m, c in p.items() if m != lead}
        coeffs = _univariate(rest, n) if rest else [0]
        if coeffs is None:
            return None
        gs.append((coeffs, p[lead]))
    return h, gs


def _squarefree(coeffs: list[int]) -> bool:
    p = flint.fmpz_poly(coeffs)
    return p.gcd(p.derivative()).degree() == 0


def _radical(system, unknowns, engine):
    """Seidenberg: the ideal plus the square-free part of each univariate eliminant."""
    extra = []
    for i, u in enumerate(unknowns):
        others = [v for j, v in enumerate(unknowns) if j != i]
        res = eliminate(system, eliminate=others, keep=[u], engine=engine) if others else None
        gens = res.int_polys if res is not None else None
        if res is None:  # one unknown: the gcd of the (univariate) polynomials
            polys = [sp.Poly(e, u, domain=sp.QQ) for e in system if sp.expand(e) != 0]
            poly = polys[0]
            for q in polys[1:]:
                poly = poly.gcd(q)
            coeffs = [int(c) for c in reversed(poly.clear_denoms()[1].all_coeffs())]
        else:
            if len(gens) != 1:
                raise SingularityError("the solution set is not finite (no univariate "
                                       f"eliminant in {u})")
            coeffs = _univariate(gens[0], 0)
        p = flint.fmpz_poly(coeffs)
        free = p // p.gcd(p.derivative())
        extra.append(sum(int(c) * u**d for d, c in enumerate(free.coeffs())))
    return [*system, *extra]


def real_solutions(polys, unknowns, engine: str = "flint") -> list[np.ndarray]:
    """All real solutions of a square zero-dimensional system with rational coefficients.

    Parameters
    ----------
    polys : sequence of sympy expressions
        Polynomials in ``unknowns`` only, with rational coefficients.
    unknowns : sequence of sympy.Symbol
    engine : str
        The :func:`orthoglide_cas.algebra.elimination.eliminate` engine (default python-flint).

    Returns
    -------
    list of numpy.ndarray
        One float vector per distinct real solution (correctly rounded up to a few ulp),
        ordered by the separating form ``t``.

    Raises
    ------
    SingularityError
        If the system has infinitely many complex solutions.

    Examples
    --------
    >>> x, y = sp.symbols("x y")
    >>> [s.tolist() for s in real_solutions([x**2 + y**2 - 25, x - y - 1], [x, y])]
    [[-3.0, -4.0], [4.0, 3.0]]
    >>> real_solutions([x**2 + 1, y], [x, y])
    []
    >>> real_solutions([(x - 1)**2, y - x], [x, y])     # a double root, found once
    [array([1., 1.])]
    """
    unknowns = list(unknowns)
    n = len(unknowns)
    # a zero polynomial (a constraint that vanishes identically at these givens) says nothing:
    # the engines are not given it (python-flint aborts the process on a zero divisor)
    system = [e for e in (sp.expand(p) for p in polys) if e != 0]
    if not system:
        raise SingularityError(_INFINITE.format(what="every equation vanishes identically"))
    radical = False
    for c in _trials(n):
        lin = _SEP - sum(ci * u for ci, u in zip(c, unknowns, strict=True))
        res = eliminate([*system, lin], eliminate=[], keep=[*unknowns, _SEP], engine=engine)
        if tuple(res.variables) != (*unknowns, _SEP):
            raise InputError("polys involve symbols other than the unknowns: "
                             f"{[str(v) for v in res.variables]}")
        basis = list(res.int_polys)
        if len(basis) == 1 and set(basis[0]) == {(0,) * (n + 1)}:
            return []
        free = _free_variable(basis, n + 1)
        if free is not None:
            name = str(unknowns[free]) if free < n else "the separating form t"
            raise SingularityError(_INFINITE.format(
                what=f"no leading term of its lex Groebner basis is a pure power of {name}"))
        shape = _shape(basis, n)
        if shape is not None and _squarefree(shape[0]):
            return _points(*shape)
        if not radical:
            system, radical = _radical(system, unknowns, engine), True
    raise SingularityError("no separating linear form found among the trials")


_INFINITE = ("the solution set is not finite: infinitely many solutions, a positive-"
             "dimensional set (decided exactly: {what})")


def _free_variable(basis: list[dict], nvars: int) -> int | None:
    """The index of a variable that no leading monomial of the lex Gröbner basis ``basis`` is
    a pure power of, or None: the ideal is zero-dimensional iff every variable has one
    (the finiteness criterion).

    Examples
    --------
    >>> _free_variable([{(1, 0): 1, (0, 1): -1}, {(0, 2): 1, (0, 0): -1}], 2) is None
    True
    >>> _free_variable([{(1, 0): 1, (0, 1): -1}], 2)
    1
    """
    pure = set()
    for p in basis:
        lead = max(p)  # lex: exponent tuples compare as the variable order u_1 > ... > t
        used = [i for i, e in enumerate(lead) if e]
        if len(used) == 1:
            pure.add(used[0])
    return next((i for i in range(nvars) if i not in pure), None)


def _points(h: list[int], gs) -> list[np.ndarray]:
    """The real roots of ``h`` pushed through ``u_i = −rest_i(t)/c_i``, to float accuracy."""
    hp = flint.fmpz_poly(h)
    rests = [(flint.fmpz_poly(r), int(c)) for r, c in gs]
    # evaluating g_i cancels about as many bits as its coefficients have: start there
    start = 64 + max((max(abs(int(v)) for v in r.coeffs()).bit_length() if r.degree() >= 0
                      else 0) for r, _c in rests)
    bits = max(64, 1 << (start - 1).bit_length())
    for _ in range(6):
        with working_precision(bits):
            roots = [r.real for r, _m in hp.complex_roots() if r.imag.is_zero()]
            out, ok = [], True
            for t in roots:
                vals = [-(r(t)) / c for r, c in rests]
                mids = np.array([float(v.mid()) for v in vals])
                size = max(float(np.max(np.abs(mids))) if mids.size else 0.0, 1e-300)
                if not np.all(np.isfinite(mids)) or any(
                        float(v.rad()) > 1e-15 * size for v in vals):
                    ok = False
                    break
                out.append(mids)
            if ok:
                return out
        bits *= 2
    raise SingularityError("root refinement did not reach float accuracy")  # pragma: no cover


# ----------------------------------------------------------------------------------------
# Newton and Krawczyk
# ----------------------------------------------------------------------------------------

def _newton(problem: _Problem, y: np.ndarray, g: np.ndarray, steps: int = 4) -> np.ndarray:
    """Newton in floats from ``y``; a step is kept only if it lowers the residual."""
    best, res = y, float(np.max(np.abs(problem.F(y, g)))) if y.size else 0.0
    for _ in range(steps):
        if res == 0:
            break
        try:
            step = np.linalg.solve(problem.J(best, g), problem.F(best, g))
        except np.linalg.LinAlgError:
            break
        cand = best - step
        if not np.all(np.isfinite(cand)):
            break
        r = float(np.max(np.abs(problem.F(cand, g))))
        if not r < res:
            break
        best, res = cand, r
    return best


def _ball_system(problem: _Problem, gballs: list[arb]):
    """``F`` and ``J`` of the problem as functions of the unknowns' balls, givens fixed."""

    def F(Y):
        return [eval_terms(t, [*Y, *gballs]) for t in problem.f_terms]

    def J(Y):
        vals = [*Y, *gballs]
        return arb_mat([[eval_terms(t, vals) for t in row] for row in problem.j_terms])

    return F, J


def _krawczyk(problem: _Problem, y: np.ndarray, gballs: list[arb], gmid: np.ndarray,
              scale: float):
    """``(status, lower, upper, label or None)`` for the box around ``y``."""
    nan = np.full(problem.n, np.nan)
    C = preconditioner(problem.J(y, gmid))
    if C is None:
        return "undecided", nan, nan, None
    F, J = _ball_system(problem, gballs)
    f0 = F([arb(float(v)) for v in y])
    step = C @ np.array([float(v.mid()) for v in f0])
    r = box_radius(float(np.max(np.abs(step))), scale)
    lo = hi = nan
    for _attempt in range(3):
        test = krawczyk(F, J, y, r, C, f0=f0)
        lo, hi = test.lower, test.upper
        if test.status == "disproved":
            return "disproved", lo, hi, None
        if test.status == "proved":
            label = problem.label_ball(test.jacobian)
            if label is None:
                label = problem.label_box(lo, hi, gballs)
            return ("proved" if label is not None else "undecided"), lo, hi, label
        r *= 16.0
        if r > MAX_BOX_RADIUS * scale:
            break
    return "undecided", lo, hi, None


def _scale(y: np.ndarray, g: np.ndarray) -> float:
    return max(1.0, float(np.max(np.abs(y), initial=0.0)), float(np.max(np.abs(g), initial=0.0)))


def certify_solution(mech: Mechanism, problem: str, given, value) -> Solution:
    """Krawczyk-certify one numeric solution and label its branch.

    Parameters
    ----------
    mech : Mechanism
    problem : {"ikp", "dkp"}
    given : array_like
        The pose (IKP) or the joints (DKP), floats taken as exact binary numbers.
    value : array_like
        The candidate solution.

    Returns
    -------
    Solution
        ``proved``: exactly one solution in the box, label constant on it; ``disproved``: no
        solution in the box; ``undecided`` otherwise (e.g. at a singular configuration).

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import ORTHOGLIDE
    >>> certify_solution(ORTHOGLIDE, "ikp", [0.0, 0.0, 0.0], [310.0, 310.0, 310.0]).status
    'proved'
    >>> certify_solution(ORTHOGLIDE, "ikp", [0.0, 0.0, 0.0], [310.0, 310.0, 311.0]).status
    'disproved'
    >>> certify_solution(ORTHOGLIDE, "ikp", [0.0, 310.0, 0.0], [0.0, 620.0, 0.0]).status
    'undecided'
    """
    prob = _problem(_check_mech(mech), _kind(problem))
    g = as_coords(given, len(prob.givens), "given")
    y = as_coords(value, prob.n, "value")
    if g.ndim != 1 or y.ndim != 1:
        raise InputError("certify_solution takes one point; loop over samples")
    status, lo, hi, label = _krawczyk(prob, y, [arb(float(v)) for v in g], g, _scale(y, g))
    return Solution(y, label if label is not None else prob.label_float(y, g), status, lo, hi)


def _kind(problem) -> str:
    if problem not in ("ikp", "dkp"):
        raise InputError(f"problem must be 'ikp' or 'dkp', got {problem!r}")
    return problem


# ----------------------------------------------------------------------------------------
# the public solvers
# ----------------------------------------------------------------------------------------

def _route(mech: Mechanism, route: str, kind: str) -> Callable | None:
    if route not in ROUTES:
        raise InputError(f"route must be one of {ROUTES}, got {route!r}")
    if route == "generic":
        return None
    fn = getattr(closed_form(mech) or ClosedForm(), kind)
    if fn is None and route == "closed":
        raise InputError(f"no closed-form {kind.upper()} is registered for {mech.name}")
    return fn


#: The magnitudes a given value of :func:`ikp_solutions` / :func:`dkp_solutions` may have:
#: ``|v| <= MAX_MAGNITUDE``, and for the DKP's joints 0 or ``|v| >= MIN_MAGNITUDE``.
#: Beyond ``1e9`` the float Newton polish and the Krawczyk test lose the solutions (the
#: 3-RPR at ``rho = 1e12`` in each joint: all its poses collapse to (0, 0); ``1e15``: boxes
#: disproved; certificates are already undecided from ``1e6``, the values still right).  A
#: DKP joint below ``1e-30``: its exact binary value has a denominator of more than 100
#: bits, and the 3-RPR's exact DKP at ``1e-300`` (1000-bit denominators, near-double roots
#: of its sextic to isolate) ran for minutes.  The IKP keeps tiny values (the Orthoglide's
#: generic IKP at ``x = 5e-324`` takes milliseconds).
MIN_MAGNITUDE = 1e-30
MAX_MAGNITUDE = 1e9


def _check_magnitudes(mech: Mechanism, kind: str, g: np.ndarray) -> None:
    """Refuse a given value outside the documented range (:data:`MAX_MAGNITUDE`)."""
    names = [s.name for s in (mech.pose if kind == "ikp" else mech.joints)]
    low = MIN_MAGNITUDE if kind == "dkp" else 0.0
    for name, v in zip(names, g, strict=True):
        a = abs(float(v))
        if a > MAX_MAGNITUDE or 0 < a < low:
            rule = (f"0 or |value| in [{MIN_MAGNITUDE:g}, {MAX_MAGNITUDE:g}]" if low else
                    f"|value| <= {MAX_MAGNITUDE:g}")
            raise InputError(f"{name} = {float(v):g} is outside the range the solvers accept "
                             f"({rule}: beyond it the float polish and the certificates lose "
                             "precision, or the exact data grow too large)")


def _exact_given(mech: Mechanism, kind: str, g: np.ndarray,
                 checked: bool = False) -> list[Fraction]:
    """The exact givens: each float as the binary fraction it is; for the IKP every relation
    of the mechanism checked exactly at the pose.

    A recognised (cos, sin) pair (:attr:`Mechanism.angle_pairs`) within 1e-9 of the unit
    circle is moved onto it exactly (:func:`orthoglide_cas.mechanism.angles.exact_point`: the
    rational point of its angle), farther away refused.  Any other relation must vanish
    exactly at the exact values of the floats given (decided exactly; no tolerance): a pose
    off it is no configuration of the mechanism, and is refused with an
    :class:`InputError`.  ``checked``: the caller already checked the relations on sampled
    path points (:func:`_check_relations`, to 1e-9 relative: the continuation's own rule),
    so only the angle pairs are moved onto the circle."""
    if kind != "ikp" or not mech.R:
        return [Fraction(float(v)) for v in g]
    from orthoglide_cas.mechanism import exactly_zero
    from orthoglide_cas.mechanism.angles import exact_point

    exact = exact_point(mech, [float(v) for v in g])
    point = {s: sp.Rational(v.numerator, v.denominator)
             for s, v in zip(mech.pose, exact, strict=True)}
    for r in () if checked else mech.R:
        value = sp.expand(r.xreplace(point))
        if not exactly_zero(value):
            shown = ", ".join(f"{s.name} = {float(v):.17g}" for s, v in
                              zip(mech.pose, g, strict=True))
            raise InputError(f"the pose ({shown}) is not on {mech.name}'s relation "
                             f"{sp.sstr(r)} = 0 (it evaluates to {float(value):.3g}, decided "
                             "exactly at the given floats): no configuration of the mechanism")
    return exact


def _solutions(mech, kind, given, route, certify, engine,
               checked: bool = False) -> list[Solution]:
    prob = _problem(_check_mech(mech), kind)
    g = as_coords(given, len(prob.givens), "X" if kind == "ikp" else "rho")
    if g.ndim != 1:
        raise InputError(f"{kind}_solutions takes one point, got shape {g.shape}; use "
                         f"{kind}_all for samples")
    _check_magnitudes(mech, kind, g)
    exact = _exact_given(mech, kind, g, checked)
    fast = _route(mech, route, kind)
    if fast is not None:
        values = [np.asarray(v, dtype=float) for v in fast(mech, g).values()]
        values = [v for v in values if np.all(np.isfinite(v))]
        how = "closed form"
    else:
        # Newton at the floats of the exact givens (an angle pair moved onto the circle)
        gn = np.array([float(v) for v in exact])
        values = [_newton(prob, y, gn) for y in
                  real_solutions(prob.exact_system(g, exact), prob.unknowns, engine)]
        how = "generic"
    out = []
    gballs = [arb(flint.fmpq(v.numerator, v.denominator)) for v in exact]
    for y in values:
        if certify:
            status, lo, hi, label = _krawczyk(prob, y, gballs, g, _scale(y, g))
        else:
            status, lo, hi, label = "unchecked", np.full(prob.n, np.nan), \
                np.full(prob.n, np.nan), None
        out.append(Solution(y, label if label is not None else prob.label_float(y, g),
                            status, lo, hi, how))
    _check_distinct(mech, kind, g, out)
    return sorted(out, key=lambda s: (s.label, tuple(s.value)))


def _check_distinct(mech: Mechanism, kind: str, g: np.ndarray, sols: list[Solution]) -> None:
    """Refuse floats that lost the solutions: a proved solution listed twice (a proved box
    holds exactly one solution, so a second copy is a solution lost to rounding; copies at a
    double root, never proved, are kept)."""
    seen: dict = {}
    for s in sols:
        key = tuple(float(v) for v in s.value)
        if key in seen and "proved" in (s.status, seen[key]):
            what = "joints" if kind == "dkp" else "pose"
            shown = ", ".join(f"{float(v):g}" for v in g)
            raise InputError(f"{mech.name}: the {kind.upper()} at the {what} ({shown}) cannot "
                             "be computed to float accuracy (two solutions round to the same "
                             "floats): the values are too far from the mechanism's scale")
        seen[key] = s.status


def ikp_solutions(mech: Mechanism, X, *, route: str = "auto", certify: bool = True,
                  engine: str = "flint") -> list[Solution]:
    """Every real IKP solution at one pose, labelled by working mode and certified.

    Parameters
    ----------
    mech : Mechanism
    X : array_like, shape (pose,)
        The pose (floats taken as exact binary numbers).
    route : {"auto", "generic", "closed"}
        ``auto``: a registered closed form when there is one, else the generic route.
    certify : bool
        Krawczyk-certify each solution (default True).
    engine : str
        Elimination engine of the generic route.

    Returns
    -------
    list of Solution
        Sorted by label; empty when the pose has no real solution.

    Raises
    ------
    InputError
        A pose off one of the mechanism's relations, decided exactly at the exact values of
        the floats: a recognised (cos, sin) pair within 1e-9 of the unit circle is moved onto
        it exactly (:func:`orthoglide_cas.mechanism.angles.exact_point`) and solved there, farther
        away refused; every other relation (a quaternion's, say) must vanish exactly at the
        given floats, or the pose is refused (no configuration of the mechanism).  A value
        of magnitude above :data:`MAX_MAGNITUDE`.
    SingularityError
        Infinitely many solutions (decided exactly on the Gröbner basis).

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import ORTHOGLIDE
    >>> [s.label for s in ikp_solutions(ORTHOGLIDE, [0.0, 0.0, 0.0])][:3]
    ['+++', '++-', '+-+']
    >>> ikp_solutions(ORTHOGLIDE, [300.0, 200.0, 0.0], route="generic")
    []
    """
    return _solutions(mech, "ikp", X, route, certify, engine)


def dkp_solutions(mech: Mechanism, rho, *, route: str = "auto", certify: bool = True,
                  engine: str = "flint") -> list[Solution]:
    """Every real DKP solution at one joint vector, labelled by sign det A and certified.

    Parameters
    ----------
    mech : Mechanism
        Any mechanism (:mod:`orthoglide_cas.mechanisms`).
    rho : array_like, shape (joints,)
        The joint values (floats taken as exact binary numbers).
    route : {"auto", "generic", "closed"}
        ``auto``: a registered closed form when there is one, else the generic route.
    certify : bool
        Krawczyk-certify each solution (default True).
    engine : str
        Elimination engine of the generic route.

    Returns
    -------
    list of Solution
        One per real solution: its label, the pose, and the certified box around it.

    Raises
    ------
    SingularityError
        When the joints admit infinitely many poses (generic route; decided exactly: a
        variable without a pure power among the leading terms of the lex Gröbner basis).
    InputError
        A joint value outside the documented range (:data:`MAX_MAGNITUDE`,
        :data:`MIN_MAGNITUDE`), or floats that lost the solutions (two proved solutions
        rounding to the same floats).

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import ORTHOGLIDE
    >>> [(s.label, s.value.round(3).tolist()) for s in
    ...  dkp_solutions(ORTHOGLIDE, [310.0, 310.0, 310.0], route="generic")]
    [('+', [206.667, 206.667, 206.667]), ('-', [0.0, 0.0, 0.0])]
    """
    return _solutions(mech, "dkp", rho, route, certify, engine)


def _all(mech, kind, values, route, engine) -> dict[str, np.ndarray]:
    prob = _problem(_check_mech(mech), kind)
    g = as_coords(values, len(prob.givens), "X" if kind == "ikp" else "rho")
    fast = _route(mech, route, kind)
    if fast is not None:
        return {k: np.asarray(v, dtype=float) for k, v in sorted(fast(mech, g).items())
                if np.any(np.isfinite(v))}
    cols = g.reshape(len(prob.givens), -1)
    n = cols.shape[1]
    out: dict[str, np.ndarray] = {}
    for k in range(n):
        sols = _solutions(mech, kind, cols[:, k], "generic", False, engine)
        labels = [s.label for s in sols]
        if len(set(labels)) != len(labels):
            dup = next(lab for lab in labels if labels.count(lab) > 1)
            raise InputError(f"two real solutions share the label {dup!r} at sample {k}: "
                             f"use {kind}_solutions, which lists them all")
        for s in sols:
            out.setdefault(s.label, np.full((prob.n, n), np.nan))[:, k] = s.value
    if g.ndim == 1:
        return {k: v[:, 0] for k, v in sorted(out.items())}
    return dict(sorted(out.items()))


def ikp_all(mech: Mechanism, X, *, route: str = "auto",
            engine: str = "flint") -> dict[str, np.ndarray]:
    """Every real IKP branch over samples: label → joints ``(joints[, n])``, NaN where absent.

    Parameters
    ----------
    mech : Mechanism
        Any mechanism (:mod:`orthoglide_cas.mechanisms`).
    X : array_like, shape (pose,) or (pose, n)
        Pose(s), one row per pose variable.
    route : {"auto", "generic", "closed"}
        ``auto``: a registered closed form when there is one, else the generic route.
    engine : str
        Elimination engine of the generic route.

    Returns
    -------
    dict of str to numpy.ndarray
        IKP label (signs of ∂F_i/∂ρ_i) to the joints, shape (joints,) or (joints, n); NaN at
        the samples where that branch has no real solution.

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import ORTHOGLIDE
    >>> sols = ikp_all(ORTHOGLIDE, [[0.0, 10.0], [0.0, 0.0], [0.0, 0.0]], route="generic")
    >>> len(sols), sols["+++"][0].tolist()
    (8, [310.0, 320.0])
    """
    return _all(mech, "ikp", X, route, engine)


def dkp_all(mech: Mechanism, rho, *, route: str = "auto",
            engine: str = "flint") -> dict[str, np.ndarray]:
    """Every real DKP branch over samples: label → pose ``(pose[, n])``, NaN where absent.

    Parameters
    ----------
    mech : Mechanism
        Any mechanism (:mod:`orthoglide_cas.mechanisms`).
    rho : array_like, shape (joints,) or (joints, n)
        Joint values, one row per joint.
    route : {"auto", "generic", "closed"}
        ``auto``: a registered closed form when there is one, else the generic route.
    engine : str
        Elimination engine of the generic route.

    Returns
    -------
    dict of str to numpy.ndarray
        DKP label (sign of det A, or a number) to the pose, shape (pose,) or (pose, n); NaN at
        the samples where that branch has no real solution.

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import ORTHOGLIDE
    >>> sorted(dkp_all(ORTHOGLIDE, [310.0, 310.0, 310.0], route="generic"))
    ['+', '-']
    """
    return _all(mech, "dkp", rho, route, engine)


def _label(label, kind: str, mech: Mechanism) -> str:
    if label is None:
        return home_label(mech, kind)
    if kind == "dkp" and not isinstance(label, bool) and label in (-1, 1):
        return "+" if label > 0 else "-"
    if isinstance(label, tuple | list):
        return "".join("+" if s > 0 else "-" for s in label)
    if not isinstance(label, str):
        raise InputError(f"label must be a string such as '+-+', got {label!r}")
    return label


def _one(mech, kind, values, label, route, engine) -> np.ndarray:
    want = _label(label, kind, _check_mech(mech))
    sols = _all(mech, kind, values, route, engine)
    if want not in sols and sols and all(k.isdigit() for k in sols):
        # a fast route that numbers its solutions (the 3-RPR's DKP): a sign does not name one
        raise InputError(f"{mech.name}'s {kind.upper()} solutions are numbered "
                         f"{', '.join(sols)}, not labelled by signs (the sign of det A does "
                         f"not tell its assembly modes apart): give a number, or use "
                         f"{kind}_solutions / track")
    if want not in sols or not np.all(np.isfinite(sols[want])):
        what = "inverse" if kind == "ikp" else "direct"
        raise WorkspaceError(f"no real {what} kinematics on branch {want!r} at some sample "
                             f"(branches found: {sorted(sols)})")
    return sols[want]


def ikp(mech: Mechanism, X, label=None, *, route: str = "auto",
        engine: str = "flint") -> np.ndarray:
    """The IKP on one working mode (default: the home's), vectorised over samples.

    Parameters
    ----------
    mech : Mechanism
        Any mechanism (:mod:`orthoglide_cas.mechanisms`).
    X : array_like, shape (pose,) or (pose, n)
        Pose(s), one row per pose variable.
    label : str, optional
        The working mode's IKP label (default: the home's).
    route : {"auto", "generic", "closed"}
        ``auto``: a registered closed form when there is one, else the generic route.
    engine : str
        Elimination engine of the generic route.

    Returns
    -------
    numpy.ndarray
        The joints, shape (joints,) or (joints, n).

    Raises
    ------
    WorkspaceError
        Where the branch has no real solution.

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import ORTHOGLIDE
    >>> ikp(ORTHOGLIDE, [0.0, 0.0, 0.0], "-++", route="generic")
    array([-310.,  310.,  310.])
    """
    return _one(mech, "ikp", X, label, route, engine)


def dkp(mech: Mechanism, rho, label=None, *, route: str = "auto",
        engine: str = "flint") -> np.ndarray:
    """The DKP on one assembly mode (``"+"``/``"-"`` or ±1; default: the home's).

    A mechanism whose fast route numbers its solutions (the 3-RPR: ``"1"``… by φ, since the
    sign of det A does not tell its assembly modes apart) takes the number.

    Parameters
    ----------
    mech : Mechanism
        Any mechanism (:mod:`orthoglide_cas.mechanisms`).
    rho : array_like, shape (joints,) or (joints, n)
        Joint values, one row per joint.
    label : str or int, optional
        The assembly mode: ``"+"``/``"-"`` or ±1 (the sign of det A), or the number of a
        numbered solution (default: the home's).
    route : {"auto", "generic", "closed"}
        ``auto``: a registered closed form when there is one, else the generic route.
    engine : str
        Elimination engine of the generic route.

    Returns
    -------
    numpy.ndarray
        The pose, shape (pose,) or (pose, n).

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import ORTHOGLIDE, RPR3
    >>> dkp(ORTHOGLIDE, [310.0, 310.0, 310.0], +1, route="generic").round(6)
    array([206.666667, 206.666667, 206.666667])
    >>> dkp(RPR3, [14.98, 15.38, 12.0], "5").round(4)
    array([14.9201, -1.3379,  0.5386,  0.8426])
    >>> dkp(RPR3, [14.98, 15.38, 12.0], "+")
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.exceptions.InputError: 3rpr's DKP solutions are numbered 1, 2, 3, 4, 5, 6,
    not labelled by signs (the sign of det A does not tell its assembly modes apart): give a
    number, or use dkp_solutions / track
    """
    return _one(mech, "dkp", rho, label, route, engine)


# ----------------------------------------------------------------------------------------
# continuation along a joint path
# ----------------------------------------------------------------------------------------

@dataclass(frozen=True, eq=False)
class Track:
    """A DKP branch followed along a joint path.

    Attributes
    ----------
    poses : numpy.ndarray, shape (pose, n)
        The pose at each path sample.
    status : numpy.ndarray of str, shape (n - 1,)
        Per segment: ``proved`` when one Krawczyk box contains, for every joint vector in the
        segment's bounding box, exactly one pose (so the branch provably continues; the
        segment may have been subdivided), else ``undecided``.
    labels : list of str
        Sign of det A_square at each sample (from floats).

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import ORTHOGLIDE
    >>> rho = np.array([[310.0, 300.0, 290.0]] * 3)
    >>> tr = track(ORTHOGLIDE, rho, [0.0, 0.0, 0.0])
    >>> tr.all_proved, tr.labels
    (True, ['-', '-', '-'])
    """

    poses: np.ndarray
    status: np.ndarray
    labels: list

    @property
    def all_proved(self) -> bool:
        """True when every segment is proved."""
        return bool(np.all(self.status == "proved"))


def _segment(prob: _Problem, ya, yb, ga, gb, scale: float) -> bool:
    """Krawczyk with the joints in the box hull of the segment: one pose for each."""
    gballs = [arb(float(a)).union(arb(float(b))) for a, b in zip(ga, gb, strict=True)]
    gmid = (ga + gb) / 2
    y0 = (ya + yb) / 2
    C = preconditioner(prob.J(y0, gmid))
    if C is None:
        return False
    Y0 = [arb(float(v)) for v in y0]
    # mean-value form in the joints: F(y0, G) ⊂ F(y0, g_mid) + ∂F/∂ρ(y0, G) (G − g_mid),
    # much tighter than evaluating F on G directly (ρ appears twice in each F_i)
    gm = [arb(float(v)) for v in gmid]
    fm = [eval_terms(t, [*Y0, *gm]) for t in prob.f_terms]
    jg = _given_terms(prob)
    f0 = []
    for i, t in enumerate(fm):
        value = t
        for j, terms in enumerate(jg[i]):
            value = value + eval_terms(terms, [*Y0, *gballs]) * (gballs[j] - gm[j])
        f0.append(value)
    # the poses over the whole joint box spread by |dX/dρ| times its half-widths
    spread = np.abs(C @ _jac_given(prob, y0, gmid)) @ (np.abs(gb - ga) / 2)
    r = 2.0 * np.maximum(spread, np.abs(yb - ya) / 2) + 1e-10 * scale
    F, J = _ball_system(prob, gballs)
    return krawczyk(F, J, y0, r, C, f0=f0, exclude=False).status == "proved"


def track(mech: Mechanism, rho_path, start_pose, *, max_depth: int = 8) -> Track:
    """Follow the DKP branch through ``start_pose`` along the joint samples ``rho_path``.

    Newton continuation (an Euler predictor with dX/dρ, a Newton corrector); each segment is
    certified by a Krawczyk test whose joints range over the segment's bounding box, and
    bisected (up to ``max_depth`` times) when the test fails.  A proved segment cannot jump
    to another branch: this is what distinguishes branches of a cuspidal robot, where the
    sign of det A does not.

    Parameters
    ----------
    mech : Mechanism
    rho_path : array_like, shape (joints, n)
        Joint samples, ``n >= 1``.
    start_pose : array_like, shape (pose,)
        A pose near the solution at the first sample.
    max_depth : int, optional
        Bisections per segment, non-negative.

    Returns
    -------
    Track
        The poses per sample, the status per segment and the label per sample.

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import ORTHOGLIDE
    >>> rho = np.array([[310.0, 320.0], [310.0, 315.0], [310.0, 305.0]])
    >>> track(ORTHOGLIDE, rho, [0.0, 0.0, 0.0]).poses[:, -1].round(6)
    array([10.080684,  5.201012, -4.792397])
    """
    prob = _problem(_check_mech(mech), "dkp")
    path = as_coords(rho_path, len(mech.joints), "rho_path")
    path = path.reshape(len(mech.joints), -1)
    y = as_coords(start_pose, prob.n, "start_pose")
    if y.ndim != 1:
        raise InputError("start_pose must be one pose")
    if isinstance(max_depth, bool) or not isinstance(max_depth, int) or max_depth < 0:
        raise InputError(f"max_depth must be a non-negative integer, got {max_depth!r}")
    y = _newton(prob, y, path[:, 0], steps=20)
    if float(np.max(np.abs(prob.F(y, path[:, 0])))) > 1e-6 * _scale(y, path[:, 0]):
        raise InputError("start_pose is not near a solution at rho_path[:, 0]")
    poses, status = [y], []

    def step(ya, ga, gb):
        try:
            dxdr = np.linalg.solve(prob.J(ya, ga), -_jac_given(prob, ya, ga))
            guess = ya + dxdr @ (gb - ga)
        except np.linalg.LinAlgError:
            guess = ya
        return _newton(prob, guess, gb, steps=20)

    def follow(ya, ga, gb, depth):
        yb = step(ya, ga, gb)
        scale = _scale(yb, gb)
        if _segment(prob, ya, yb, ga, gb, scale):
            return yb, True
        if depth >= max_depth:
            return yb, False
        gm = (ga + gb) / 2
        ym, ok1 = follow(ya, ga, gm, depth + 1)
        yb, ok2 = follow(ym, gm, gb, depth + 1)
        return yb, ok1 and ok2

    for k in range(1, path.shape[1]):
        y, ok = follow(poses[-1], path[:, k - 1], path[:, k], 0)
        poses.append(y)
        status.append("proved" if ok else "undecided")
    labels = [prob.label_float(p, path[:, k]) for k, p in enumerate(poses)]
    return Track(np.array(poses).T, np.array(status, dtype=str), labels)


@dataclass(frozen=True, eq=False)
class Branch:
    """An IKP branch followed along pose samples (:func:`follow_ikp`).

    Attributes
    ----------
    rho : numpy.ndarray, shape (joints, n)
        The joints at each sample; NaN from ``lost`` on.
    label : str
        The working mode at the first sample.
    lost : int
        The first sample where the branch could not be continued (no real solution near the
        prediction: the path left the branch's workspace), or -1.
    """

    rho: np.ndarray
    label: str
    lost: int = -1


def follow_ikp(mech: Mechanism, X_path, label=None, *, start=None, steps: int = 8) -> Branch:
    """Follow one IKP branch along pose samples by Newton continuation.

    The one-path form of :func:`follow_ikp_paths` (the same steps, in scalar numpy: 3.6x
    faster than the batched form on one path of 2001 samples).

    At the first sample the branch is solved exactly (:func:`ikp_solutions`, the working
    mode ``label``; default the home's) unless ``start`` gives its joints; each next sample
    is predicted by dρ/dX (Euler) and corrected by Newton on F(ρ, X) = 0.  A sample where
    Newton does not converge to a relative step of 1e-12 ends the branch (``lost``): the
    path left the branch's workspace, or passed too close to a serial singularity for the
    sampling.  Feasibility is the caller's (:mod:`orthoglide_cas.path.feasibility`).

    Parameters
    ----------
    mech : Mechanism
    X_path : array_like, shape (pose, n)
    label : str, optional
        The working mode at the first sample.
    start : array_like, shape (joints,), optional
        Joints near the solution at the first sample (skips the exact solve).
    steps : int, optional
        The most Newton corrector steps per sample.

    Returns
    -------
    Branch
        The joints per sample (NaN from ``lost`` on), the label and ``lost``.

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import LINEAR_DELTA
    >>> X = np.array([[0.0, 5.0, 10.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]])
    >>> br = follow_ikp(LINEAR_DELTA, X)
    >>> br.label, br.lost, br.rho[:, 0].round(9).tolist()
    ('+++', -1, [200.0, 200.0, 200.0])
    """
    prob = _problem(_check_mech(mech), "ikp")
    X = as_coords(X_path, len(mech.pose), "X_path").reshape(len(mech.pose), -1)
    _check_relations(mech, X)
    n = X.shape[1]
    if start is None:
        want = _label(label, "ikp", mech)
        sols = [s for s in _solutions(mech, "ikp", X[:, 0], "auto", False, "flint", True)
                if s.label == want]
        if not sols:
            return Branch(np.full((prob.n, n), np.nan), want, 0)
        y = sols[0].value
    else:
        y = _newton(prob, as_coords(start, prob.n, "start"), X[:, 0], steps=steps)
        want = prob.label_float(y, X[:, 0])
    out = np.full((prob.n, n), np.nan)
    out[:, 0] = y
    for k in range(1, n):
        g0, g1 = X[:, k - 1], X[:, k]
        try:  # Euler predictor: dρ = -B⁻¹ A dX
            y = y - np.linalg.solve(prob.J(y, g0), _jac_given(prob, y, g0) @ (g1 - g0))
        except np.linalg.LinAlgError:
            return Branch(out, want, k)
        scale = _scale(y, g1)
        for _ in range(steps):
            try:
                step = np.linalg.solve(prob.J(y, g1), prob.F(y, g1))
            except np.linalg.LinAlgError:
                return Branch(out, want, k)
            y = y - step
            if not np.all(np.isfinite(y)):
                return Branch(out, want, k)
            if float(np.max(np.abs(step))) <= 1e-12 * scale:
                break
        else:
            return Branch(out, want, k)
        out[:, k] = y
    return Branch(out, want)


# ----------------------------------------------------------------------------------------
# continuation along many paths at once
# ----------------------------------------------------------------------------------------

@dataclass(frozen=True, eq=False)
class Branches:
    """One IKP branch followed along many pose paths at once (:func:`follow_ikp_paths`).

    Attributes
    ----------
    rho : numpy.ndarray, shape (joints, paths, n)
        The joints at each sample of each path; NaN from the path's ``lost`` sample on.
    label : str
        The working mode at the first sample of every path.
    lost : numpy.ndarray of int, shape (paths,)
        Per path, as :attr:`Branch.lost`: the first sample where the branch could not be
        continued (0: no real solution on the branch at the first sample), or -1.
    start : numpy.ndarray of str, shape (paths,)
        How each path's first sample was solved: ``closed form`` (the root of each leg's
        quadratic, where the label determines the solution, Newton-polished and its label
        checked), ``exact`` (:func:`ikp_solutions`), ``given`` (``start`` joints, Newton) or
        ``none`` (no real solution on the branch).
    """

    rho: np.ndarray
    label: str
    lost: np.ndarray
    start: np.ndarray

    def path(self, p: int) -> Branch:
        """Path ``p`` as the :class:`Branch` :func:`follow_ikp` returns."""
        return Branch(self.rho[:, p], self.label, int(self.lost[p]))


def _flat_evaluator(prob: _Problem, name: str, make: Callable) -> tuple[Callable, int]:
    """A lambdified flat list of (trusted, derived) expressions ``make()``, cached on the
    problem under ``name``."""
    cached = prob.__dict__.setdefault("_flat", {})
    if name not in cached:
        exprs = list(make())
        gens = (*prob.unknowns, *prob.givens)
        cached[name] = (sp.lambdify(gens, exprs, modules="numpy", dummify=True), len(exprs))
    return cached[name]


def _evaluate(prob: _Problem, name: str, make: Callable, y: np.ndarray,
              g: np.ndarray) -> np.ndarray:
    """The expressions ``make()`` at ``m`` points (columns of ``y`` and ``g``): ``(len, m)``."""
    fn, size = _flat_evaluator(prob, name, make)
    out = np.empty((size, y.shape[1]))
    with np.errstate(all="ignore"):
        for i, v in enumerate(fn(*y, *g)):
            out[i] = v
    return out


def _batch_values(prob: _Problem, y: np.ndarray, g: np.ndarray):
    """F ``(k, m)`` and ∂F/∂unknowns ``(k, k, m)`` at ``m`` points (columns)."""
    k = prob.n
    both = _evaluate(prob, "FJ", lambda: [*prob.exprs, *prob.jac], y, g)
    return both[:k], both[k:].reshape(k, k, -1)


def _batch_given(prob: _Problem, y: np.ndarray, g: np.ndarray) -> np.ndarray:
    """∂F/∂givens ``(k, givens, m)`` at ``m`` points."""
    def make():
        return list(sp.Matrix(list(prob.exprs)).jacobian(prob.givens))

    return _evaluate(prob, "G", make, y, g).reshape(prob.n, len(prob.givens), -1)


def _batch_solve(M: np.ndarray, rhs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``M[:, :, p] x_p = rhs[:, p]`` for every column ``p``; ``(x, ok)``, ``ok`` False where
    the matrix is singular or not finite (there ``x`` is NaN)."""
    Mm = np.moveaxis(M, -1, 0)
    bm = np.moveaxis(rhs, -1, 0)[..., None]
    ok = np.isfinite(Mm).all(axis=(1, 2)) & np.isfinite(bm).all(axis=(1, 2))
    out = np.full(bm.shape, np.nan)
    try:
        if ok.all():
            out = np.linalg.solve(Mm, bm)
        elif ok.any():
            out[ok] = np.linalg.solve(Mm[ok], bm[ok])
    except np.linalg.LinAlgError:  # one singular matrix: solve them one by one
        for p in np.flatnonzero(ok):
            try:
                out[p] = np.linalg.solve(Mm[p], bm[p])
            except np.linalg.LinAlgError:
                ok[p] = False
    return np.moveaxis(out[..., 0], 0, -1), ok


def _continue(prob: _Problem, X: np.ndarray, y0: np.ndarray, lost: np.ndarray,
              steps: int) -> tuple[np.ndarray, np.ndarray]:
    """The continuation of :func:`follow_ikp`, all paths at once: ``X`` is ``(pose, P, n)``,
    ``y0`` the joints at the first samples ``(joints, P)``; ``lost`` (-1 for a known start)
    is updated in place.  Per path the same steps as :func:`follow_ikp`."""
    k, P, n = prob.n, X.shape[1], X.shape[2]
    out = np.full((k, P, n), np.nan)
    live = lost < 0
    out[:, live, 0] = y0[:, live]
    y = y0.copy()
    for s in range(1, n):
        idx = np.flatnonzero(live)
        if idx.size == 0:
            break
        g0, g1, ys = X[:, idx, s - 1], X[:, idx, s], y[:, idx]
        _, J = _batch_values(prob, ys, g0)  # Euler predictor: dρ = -B⁻¹ A dX
        rhs = np.einsum("ijp,jp->ip", _batch_given(prob, ys, g0), g1 - g0)
        d, _ = _batch_solve(J, rhs)  # NaN where singular: Newton below marks it failed
        ys, done = _newton_batch(prob, ys - d, g1, steps)
        fail = ~done
        lost[idx[fail]] = s
        live[idx[fail]] = False
        keep = idx[~fail]
        y[:, keep] = ys[:, ~fail]
        out[:, keep, s] = ys[:, ~fail]
    return out, lost


def _labels_match(prob: _Problem, y: np.ndarray, g: np.ndarray, want: str) -> np.ndarray:
    """Per column: the IKP label (signs of ∂F_i/∂ρ_i) at ``(y, g)`` equals ``want``."""
    _, J = _batch_values(prob, y, g)
    ok = np.ones(y.shape[1], dtype=bool)
    for i, c in enumerate(want):
        d = J[i, i]
        ok &= (d > 0) if c == "+" else (d < 0) if c == "-" else (d == 0)
    return ok


def label_determines_solution(mech: Mechanism) -> bool:
    """Whether an IKP label names at most one real solution at every pose, provably.

    True when ``B = ∂F/∂ρ`` is diagonal (``F_i`` involves ``ρ_i`` only) and each ``F_i`` has
    degree at most 2 in ``ρ_i``: the IKP splits into one polynomial per joint, and the two
    roots of a quadratic have derivatives of opposite signs, so the sign of ``∂F_i/∂ρ_i``
    picks one.  Then a converged Newton solution with the wanted label is *the* solution
    of that label (the shortcut :func:`follow_ikp_paths` takes for its first samples: the
    same solution as :func:`follow_ikp`'s exact solve).

    Parameters
    ----------
    mech : Mechanism

    Returns
    -------
    bool
        True under the sufficient condition above (cached per mechanism); False does not
        mean a label names several solutions.

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import LINEAR_DELTA
    >>> label_determines_solution(LINEAR_DELTA)
    True
    """
    cached = _PROBLEMS.setdefault(_check_mech(mech), {})
    if "unique_label" not in cached:
        B = mech.B
        k = len(mech.joints)
        diagonal = all(B[i, j] == 0 for i in range(k) for j in range(k) if i != j)
        cached["unique_label"] = diagonal and all(
            sp.Poly(f, r).degree() <= 2 for f, r in zip(mech.F, mech.joints, strict=True))
    return cached["unique_label"]


def _leg_coefficients(prob: _Problem, mech: Mechanism):
    """``(a_i, b_i, c_i)`` of ``F_i = a_i ρ_i² + b_i ρ_i + c_i`` (polynomials in the pose)."""
    def make():
        out = []
        for f, r in zip(mech.F, mech.joints, strict=True):
            c = sp.Poly(f, r).all_coeffs()
            out.extend([sp.Integer(0)] * (3 - len(c)) + c)
        return out

    return make


#: Relative size of a leg's discriminant below which the closed-form start is not trusted
#: (the exact solve decides instead): far above the rounding of its evaluation.
_DISCRIMINANT_MARGIN = 1e-8


def _start_joints(prob: _Problem, mech: Mechanism, X0: np.ndarray, want: str, steps: int):
    """Joints at the first samples ``X0`` ``(pose, P)`` on the branch ``want``: ``(y, lost,
    how)``; ``lost`` is 0 where the branch has no real solution there.

    Where :func:`label_determines_solution`, each leg is a quadratic in its joint: its root
    of the wanted sign of ``∂F_i/∂ρ_i = 2 a ρ + b = ±√Δ`` is taken, polished by Newton and
    accepted only when it converged with the wanted label; a leg with ``Δ < 0`` by a clear
    margin has no real solution.  Every other path gets the exact solve (as
    :func:`follow_ikp`)."""
    k, P = prob.n, X0.shape[1]
    y = np.full((k, P), np.nan)
    how = np.full(P, "exact", dtype=object)
    lost = np.full(P, -1)
    todo = np.ones(P, dtype=bool)
    if label_determines_solution(mech) and P:
        coef = _evaluate(prob, "legs", _leg_coefficients(prob, mech), np.zeros((k, P)), X0)
        a, b, c = coef[0::3], coef[1::3], coef[2::3]
        sign = np.array([1.0 if ch == "+" else -1.0 for ch in want])[:, None]
        with np.errstate(all="ignore"):
            disc = b * b - 4 * a * c
            size = b * b + 4 * np.abs(a * c)
            root = np.sqrt(np.maximum(disc, 0.0))
            # 2aρ + b = s√Δ, without cancellation: ρ = (s√Δ - b) / 2a = 2c / (-b - s√Δ)
            direct = (sign * root - b) / (2 * a)
            other = 2 * c / (-b - sign * root)
            quad = np.where(a == 0, -c / b, np.where(np.sign(b) == sign, other, direct))
            linear_ok = (a == 0) & (np.sign(b) == sign)
        none = ((a != 0) & (disc < -_DISCRIMINANT_MARGIN * size)).any(axis=0)
        clear = ((a != 0) & (disc > _DISCRIMINANT_MARGIN * size)) | linear_ok
        cand = clear.all(axis=0) & ~none & np.isfinite(quad).all(axis=0)
        lost[none], how[none], todo[none] = 0, "none", False
        if cand.any():
            idx = np.flatnonzero(cand)
            yc, conv = _newton_batch(prob, quad[:, idx], X0[:, idx], steps + 1)
            conv &= _labels_match(prob, yc, X0[:, idx], want)
            y[:, idx[conv]], how[idx[conv]], todo[idx[conv]] = yc[:, conv], "closed form", False
    for p in np.flatnonzero(todo):  # the exact solve, as follow_ikp
        sols = [s for s in _solutions(mech, "ikp", X0[:, p], "auto", False, "flint", True)
                if s.label == want]
        if sols:
            y[:, p] = sols[0].value
        else:
            lost[p], how[p] = 0, "none"
    return y, lost, how


def _newton_batch(prob: _Problem, y: np.ndarray, g: np.ndarray, steps: int):
    """At most ``steps`` Newton steps at ``m`` points at once; ``(y, converged)`` (converged: a
    relative step of 1e-12, from finite values)."""
    y = y.copy()
    scale = np.maximum(1.0, np.maximum(np.abs(y).max(axis=0, initial=0.0),
                                       np.abs(g).max(axis=0, initial=0.0)))
    done = np.zeros(y.shape[1], dtype=bool)
    fail = ~np.isfinite(y).all(axis=0)
    for _ in range(steps):
        act = np.flatnonzero(~done & ~fail)
        if act.size == 0:
            break
        F, J = _batch_values(prob, y[:, act], g[:, act])
        step, ok = _batch_solve(J, F)
        new = y[:, act] - step
        ok &= np.isfinite(new).all(axis=0)
        fail[act[~ok]] = True
        good = act[ok]
        y[:, good] = new[:, ok]
        with np.errstate(invalid="ignore"):
            conv = np.abs(step[:, ok]).max(axis=0, initial=0.0) <= 1e-12 * scale[good]
        done[good[conv]] = True
    return y, done


def _check_relations(mech: Mechanism, X: np.ndarray) -> None:
    """Refuse poses off the mechanism's relations (a path must stay on c² + s² = 1)."""
    if not mech.R or X.size == 0:
        return
    flat = X.reshape(X.shape[0], -1)
    res = np.abs(mech.relation_values(flat))
    size = np.maximum(1.0, np.abs(flat).max(axis=0)) ** max(
        sp.Poly(r, *mech.pose).total_degree() for r in mech.R)
    bad = ~(res <= 1e-9 * size)
    if bad.any():
        i, k = (int(v[0]) for v in np.nonzero(bad))
        raise InputError(f"the pose does not satisfy the relation {mech.R[i]} = 0 at sample {k} "
                         f"(residual {res[i, k]:.3g}): {mech.name}'s poses must stay on their "
                         "relations (move coordinates the relations do not tie)")


def follow_ikp_paths(mech: Mechanism, X_paths, label=None, *, start=None,
                     steps: int = 8) -> Branches:
    """:func:`follow_ikp` on many paths at once: ``X_paths`` of shape ``(pose, paths, n)``.

    The same continuation per path (Euler predictor, Newton corrector to a relative step of
    1e-12, ``lost`` where it fails), each step one batched solve over the paths still alive.
    The first samples: when the label provably names one solution
    (:func:`label_determines_solution`: each leg a quadratic in its own joint), each leg's
    root of the wanted sign of ``∂F_i/∂ρ_i``, vectorised, Newton-polished and accepted only
    where Newton converged and the label is ``label`` (a leg whose discriminant is negative
    by a clear margin: no real solution, ``lost = 0``); every other path, and every path of
    any other mechanism, gets the exact solve of :func:`follow_ikp` (:func:`ikp_solutions`,
    tens of ms).  So no path starts on another branch.

    Parameters
    ----------
    mech : Mechanism
    X_paths : array_like, shape (pose, paths, n)
    label : str, optional
        The working mode (default the home's).
    start : array_like, shape (joints, paths), optional
        Joints near each path's first sample (Newton there; a path whose label is not
        ``label`` is lost at 0).
    steps : int, optional
        The most Newton corrector steps per sample, in [1, 100].

    Returns
    -------
    Branches
        The joints, shape (joints, paths, n), the label, ``lost`` and ``start`` per path.

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import LINEAR_DELTA
    >>> X = np.zeros((3, 2, 3))
    >>> X[0] = [[0.0, 5.0, 10.0], [0.0, 0.0, 400.0]]   # the second path leaves the workspace
    >>> br = follow_ikp_paths(LINEAR_DELTA, X)
    >>> br.label, br.lost.tolist(), br.start.tolist()
    ('+++', [-1, 2], ['closed form', 'closed form'])
    >>> bool(np.allclose(br.rho[:, 0], follow_ikp(LINEAR_DELTA, X[:, 0]).rho, rtol=1e-12))
    True
    """
    prob = _problem(_check_mech(mech), "ikp")
    X = as_coords(X_paths, len(mech.pose), "X_paths", max_ndim=3)
    if X.ndim != 3:
        raise InputError(f"X_paths must have shape (pose, paths, samples), got {X.shape}")
    if isinstance(steps, bool) or not isinstance(steps, int) or not 1 <= steps <= 100:
        raise InputError(f"steps must be an integer in [1, 100], got {steps!r}")
    want = _label(label, "ikp", mech)
    if len(want) != prob.n or set(want) - {"+", "-"}:
        raise InputError(f"label for {mech.name} must be {prob.n} signs + or -, got {want!r}")
    _check_relations(mech, X)
    P = X.shape[1]
    if start is None:
        y0, lost, how = _start_joints(prob, mech, X[:, :, 0], want, steps)
    else:
        y0 = as_coords(start, prob.n, "start").reshape(prob.n, -1)
        if y0.shape[1] != P:
            raise InputError(f"start must have shape ({prob.n}, {P}), got {y0.shape}")
        y0 = np.stack([_newton(prob, y0[:, p], X[:, p, 0], steps=steps) for p in range(P)],
                      axis=1) if P else y0
        ok = _labels_match(prob, y0, X[:, :, 0], want) if P else np.ones(0, dtype=bool)
        lost = np.where(ok, -1, 0)
        how = np.where(ok, "given", "none").astype(object)
    rho, lost = _continue(prob, X, y0, lost, steps)
    return Branches(rho, want, lost, how)


def dkp_near(mech: Mechanism, rho, X_guess, *, steps: int = 20) -> np.ndarray:
    """The DKP solution nearest each guess: Newton on F(ρ, X) = 0 (and the relations) for X.

    For small joint changes from a known configuration (an error Δρ on a motion): the
    assembly mode is the guess's.  Refuses a sample where Newton does not converge.

    Parameters
    ----------
    mech : Mechanism
    rho : array_like, shape (joints[, n])
    X_guess : array_like, shape (pose[, n])
    steps : int, optional
        The most Newton steps per sample.

    Returns
    -------
    numpy.ndarray, shape (pose[, n])
        The poses, the shape of ``X_guess``.

    Raises
    ------
    SingularityError
        At a sample where Newton does not converge (near a parallel singularity).

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import LINEAR_DELTA
    >>> dkp_near(LINEAR_DELTA, [201.0, 200.0, 200.0], [0.0, 0.0, 0.0]).round(6) + 0.0
    array([0.833844, 0.      , 0.377324])
    """
    prob = _problem(_check_mech(mech), "dkp")
    R = as_coords(rho, len(mech.joints), "rho")
    G = as_coords(X_guess, prob.n, "X_guess")
    one = R.ndim == 1 and G.ndim == 1
    R, G = R.reshape(len(mech.joints), -1), G.reshape(prob.n, -1)
    if R.shape[1] != G.shape[1]:
        raise InputError(f"rho and X_guess have different numbers of samples: {R.shape[1]} "
                         f"and {G.shape[1]}")
    out = np.empty_like(G)
    for k in range(G.shape[1]):
        y = _newton(prob, G[:, k], R[:, k], steps=steps)
        if float(np.max(np.abs(prob.F(y, R[:, k])))) > 1e-9 * _scale(y, R[:, k]) ** 2:
            raise SingularityError(f"the DKP does not converge near the pose at sample {k} "
                                   "(a parallel singularity is near)")
        out[:, k] = y
    return out[:, 0] if one else out


def _given_terms(prob: _Problem) -> list:
    """Term lists of ∂(system)/∂(givens), cached on the problem."""
    if not hasattr(prob, "jg_terms"):
        gens = (*prob.unknowns, *prob.givens)
        jg = sp.Matrix(list(prob.exprs)).jacobian(prob.givens)
        prob.jg_terms = [[sympy_terms(e, gens) for e in row] for row in jg.tolist()]
    return prob.jg_terms


def _jac_given(prob: _Problem, y, g) -> np.ndarray:
    """∂(system)/∂(givens) at a point, by the derived expressions (cached on the problem)."""
    if not hasattr(prob, "jg_num"):
        gens = (*prob.unknowns, *prob.givens)
        jg = sp.Matrix(list(prob.exprs)).jacobian(prob.givens)
        prob.jg_num = sp.lambdify(gens, jg.tolist(), modules="numpy", dummify=True)
    return np.array(prob.jg_num(*y, *g), dtype=float)

