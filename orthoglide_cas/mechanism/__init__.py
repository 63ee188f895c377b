"""Any mechanism as exact polynomials: variables, parameters, constraints, relations, home.

A :class:`Mechanism` is the input of every stage (see ``DESIGN.md``): joint variables ρ, pose
variables X, exact rational parameters p, polynomial constraints ``F(ρ, X, p) = 0`` (as many as
joints), optional *relations* ``R(X, p) = 0`` among the pose variables (``c² + s² − 1`` for an
angle written as a cosine and a sine), and a *home* configuration that satisfies all of them
exactly.  From these it derives, once and exactly,

* ``A = ∂F/∂X`` and ``B = ∂F/∂ρ`` (sympy matrices, parameters substituted; the
  ``*_symbolic`` variants keep the parameters), and with relations the square
  ``A_square = ∂(F, R)/∂X``;
* ``det_A = det(A_square)`` and ``det_B = det(B)``, expanded polynomials: parallel and serial
  singularities;
* the rate maps ``ρ̇ = −B⁻¹AẊ``, ``ρ̈ = −B⁻¹(AẌ + q̇ᵀ∇²F q̇)`` (``q = (X, ρ)``, from
  differentiating ``F = 0`` twice) and ``dX/dρ = −A_square⁻¹ [B; 0]``, as sympy expressions and
  as numeric evaluators vectorised over samples.

Numeric arrays are *coordinate first*, as in :mod:`orthoglide_cas.kinematics`: a pose is
``(m,)`` or ``(m, n)`` for ``n`` samples, a Jacobian ``(rows, cols)`` or ``(rows, cols, n)``.

The numeric evaluators are :func:`sympy.lambdify` of the derived expressions (which the
package computed itself from checked polynomials) with ``dummify=True``: no user text ever
reaches ``eval``, ``exec`` or :func:`sympy.sympify`.  Text (constraints, relations, home
values, parameter values) is read by a strict parser: integers, decimals and ``p/q``,
the declared names, ``+ - * / ^ **`` and parentheses, division by numbers only.

Examples
--------
>>> mech = Mechanism(name="biglide", joints=["rho1", "rho2"], pose=["x", "y"],
...                  constraints=["(x - rho1)^2 + y^2 - l^2", "x^2 + (y - rho2)^2 - l^2"],
...                  params={"l": "310"}, home={"x": 0, "y": 0, "rho1": "l", "rho2": "l"})
>>> mech.B
Matrix([
[2*rho1 - 2*x,            0],
[           0, 2*rho2 - 2*y]])
>>> mech.det_A
4*rho1*rho2 - 4*rho1*y - 4*rho2*x
>>> mech.with_params(l=200).home_joints
(200, 200)
"""

from __future__ import annotations

import hashlib
import keyword
import re
import types
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from functools import cached_property

import flint
import numpy as np
import sympy as sp

from orthoglide_cas.base import parse as _parse
from orthoglide_cas.base.checks import as_coords
from orthoglide_cas.base.exceptions import InputError, SingularityError
from orthoglide_cas.base.limits import check_printable
from orthoglide_cas.base.numbers import exact_rational

__all__ = ["Mechanism", "RealAlgebraic", "as_coords", "parse_polynomial", "exactly_zero", "NAME"]

#: A variable or parameter name: a letter, then letters, digits or ``_``; not a keyword.
NAME = re.compile(r"[A-Za-z][A-Za-z0-9_]*")
_RESERVED = {"home"}


def parse_polynomial(text: str, symbols: Mapping[str, sp.Symbol], key: str = "text") -> sp.Expr:
    """Parse polynomial text over the names of ``symbols``, strictly (never evaluated).

    Parameters
    ----------
    text : str
        A polynomial such as ``"(x - rho1)^2 + y^2 - l^2"``: numbers (integers, decimals),
        the names of ``symbols``, ``+ - * / ^ **`` and parentheses; ``/`` by a number only.
    symbols : mapping of str to sympy.Symbol
        The names allowed.
    key : str
        The name of the input, for the error message.

    Returns
    -------
    sympy.Expr
        The polynomial, exact (rational coefficients).

    Raises
    ------
    InputError
        Naming ``key``: an unknown symbol, a non-polynomial, a syntax error.

    Examples
    --------
    >>> x, l = sp.symbols("x l")
    >>> parse_polynomial("x^2 - l^2/4", {"x": x, "l": l})
    -l**2/4 + x**2
    >>> parse_polynomial("sqrt(x)", {"x": x}, key="constraints[0]")
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.exceptions.InputError: constraints[0]: unknown symbol 'sqrt' in 'sqrt(x)'
    """
    try:
        return _parse.parse(text, dict(symbols))
    except ValueError as exc:
        raise InputError(f"{key}: {exc} in {_show(text)}") from None


def _show(value) -> str:
    text = repr(value)
    return text if len(text) <= 70 else text[:50] + "..." + text[-12:]


def _where(arr: np.ndarray, mask) -> str:
    if arr.ndim == 1:
        return f"at {np.array2string(arr, precision=6)}"
    idx = int(np.flatnonzero(np.asarray(mask).ravel())[0])
    return f"at sample {idx} {np.array2string(arr[:, idx], precision=6)}"


def _names(value, key: str, given: dict[str, sp.Symbol]) -> tuple[str, ...]:
    if isinstance(value, str | bytes) or not isinstance(value, Sequence | tuple | list):
        raise InputError(f"{key} must be a list of names, got {_show(value)}")
    out = []
    for i, item in enumerate(value):
        if isinstance(item, sp.Symbol):
            name = item.name
            given.setdefault(name, item)
        elif isinstance(item, str):
            name = item
        else:
            raise InputError(f"{key}[{i}] must be a name or a sympy Symbol, got {_show(item)}")
        if not NAME.fullmatch(name) or keyword.iskeyword(name) or name in _RESERVED:
            raise InputError(f"{key}[{i}] is not a valid name: {_show(name)} (a letter, then "
                             "letters, digits or _)")
        out.append(name)
    if not out:
        raise InputError(f"{key} must name at least one variable")
    if len(set(out)) != len(out):
        raise InputError(f"{key} lists a name twice: {out}")
    return tuple(out)


def _expr_list(value, key: str) -> list:
    if value is None:
        return []
    if isinstance(value, str | bytes) or not isinstance(value, Sequence | tuple | list):
        raise InputError(f"{key} must be a list of polynomials, got {_show(value)}")
    return list(value)


@dataclass(frozen=True)
class RealAlgebraic:
    """An exact real algebraic number: the one root of an integer polynomial in ``[lo, hi]``.

    A parameter of a :class:`Mechanism` may be one (a platform coordinate ``h = √q``): the
    ``*_symbolic`` expressions keep its symbol, the substituted ones (:attr:`Mechanism.F`,
    ``A``, ``det_A``...) carry its exact sympy value (a radical when sympy has one, else a
    ``CRootOf``), eliminations add its minimal polynomial, float evaluators use its float
    and ball evaluators its ``arb`` enclosure (:meth:`ball`).

    Parameters
    ----------
    coeffs : sequence of int
        Integer coefficients, *ascending* (``[-2, 0, 1]`` is ``u² − 2``); the irreducible
        factor holding the root is kept, so :attr:`coeffs` is the minimal polynomial.
    lo, hi : rational
        An isolating interval: exactly one real root of the polynomial in ``[lo, hi]``.

    Raises
    ------
    InputError
        Non-integer coefficients, a constant polynomial, ``lo > hi``, or not exactly one
        root in the interval.

    Examples
    --------
    >>> r = RealAlgebraic.sqrt(2, 1, 2)
    >>> r.coeffs, r.value, r.ball().overlaps(flint.arb(2).sqrt())
    ((-2, 0, 1), sqrt(2), True)
    >>> RealAlgebraic((-2, 0, 1), 2, 3)
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.exceptions.InputError: algebraic number: u**2 - 2 has 0 real roots in [2,
    3],
    not exactly one
    """

    coeffs: tuple
    lo: object
    hi: object

    def __post_init__(self) -> None:
        raw = self.coeffs
        if isinstance(raw, str | bytes) or not isinstance(raw, Sequence) or not raw:
            raise InputError(f"algebraic number: coefficients must be a list of integers, got "
                             f"{_show(raw)}")
        if any(isinstance(c, bool) or not isinstance(c, int | sp.Integer) for c in raw):
            raise InputError(f"algebraic number: coefficients must be integers, got {_show(raw)}")
        lo = exact_rational(self.lo, "algebraic number interval")
        hi = exact_rational(self.hi, "algebraic number interval")
        if lo > hi:
            raise InputError(f"algebraic number: empty interval [{lo}, {hi}]")
        poly = flint.fmpz_poly([int(c) for c in raw])
        if poly.degree() < 1:
            raise InputError(f"algebraic number: {_show(raw)} is a constant polynomial")
        u = sp.Symbol("u")
        whole = sp.Poly(list(reversed([int(c) for c in poly.coeffs()])), u)
        count = whole.count_roots(lo, hi)
        if count != 1:
            raise InputError(f"algebraic number: {whole.as_expr()} has {count} real roots in "
                             f"[{lo}, {hi}], not exactly one")
        factor = next(f for f, _m in poly.factor()[1]
                      if sp.Poly(list(reversed([int(c) for c in f.coeffs()])), u)
                      .count_roots(lo, hi) == 1)
        coeffs = [int(c) for c in factor.coeffs()]
        if coeffs[-1] < 0:
            coeffs = [-c for c in coeffs]
        object.__setattr__(self, "coeffs", tuple(coeffs))
        object.__setattr__(self, "lo", lo)
        object.__setattr__(self, "hi", hi)

    @classmethod
    def sqrt(cls, q, lo=None, hi=None) -> RealAlgebraic:
        """√q for a positive rational ``q``, isolated in ``[lo, hi]`` (default ``[0, q + 1]``).

        Examples
        --------
        >>> RealAlgebraic.sqrt("9/4").value
        3/2
        """
        value = exact_rational(q, "algebraic number: q", positive=True)
        coeffs = (-int(value.p), 0, int(value.q))
        return cls(coeffs, 0 if lo is None else lo, value + 1 if hi is None else hi)

    def minpoly(self, var: sp.Symbol) -> sp.Expr:
        """The minimal polynomial in ``var`` (integer coefficients, positive leading one).

        Examples
        --------
        >>> RealAlgebraic.sqrt(2, 1, 2).minpoly(sp.Symbol("h"))
        h**2 - 2
        """
        return sum(int(c) * var**k for k, c in enumerate(self.coeffs))

    @cached_property
    def value(self) -> sp.Expr:
        """The exact sympy value: a rational, a radical, or a ``CRootOf``.

        Examples
        --------
        >>> RealAlgebraic((-3, 0, 1), 1, 2).value
        sqrt(3)
        """
        u = sp.Symbol("u")
        poly = sp.Poly(self.minpoly(u), u)
        index = poly.count_roots(None, self.lo) - (1 if poly.eval(self.lo) == 0 else 0)
        return sp.rootof(poly, int(index), radicals=True)

    def ball(self, prec: int | None = None) -> flint.arb:
        """An ``arb`` ball containing the number, at ``prec`` bits (default: the context's).

        python-flint's ``fmpz_poly.complex_roots`` isolates every root in disjoint balls;
        the one real ball meeting ``[lo, hi]`` holds the number (the precision is doubled
        while a neighbour's ball meets the interval too).

        Examples
        --------
        >>> ball = RealAlgebraic.sqrt(2, 1, 2).ball(200)
        >>> (ball * ball).contains(2), float(ball.rad()) < 1e-55
        (True, True)
        """
        saved = flint.ctx.prec
        bits = prec or saved
        try:
            if len(self.coeffs) == 2:
                flint.ctx.prec = bits
                return flint.arb(flint.fmpq(-self.coeffs[0], self.coeffs[1]))
            for _ in range(8):
                flint.ctx.prec = bits
                box = flint.arb(flint.fmpq(int(self.lo.p), int(self.lo.q))).union(
                    flint.arb(flint.fmpq(int(self.hi.p), int(self.hi.q))))
                hits = [r.real for r, _m in flint.fmpz_poly(list(self.coeffs)).complex_roots()
                        if r.imag.is_zero() and r.real.overlaps(box)]
                if len(hits) == 1:
                    return hits[0]
                bits *= 2
            raise InputError(f"algebraic number: cannot isolate {self}")  # pragma: no cover
        finally:
            flint.ctx.prec = saved

    def field(self, var: sp.Symbol) -> str:
        """The field ``ℚ(var)`` it generates, named by its minimal polynomial and interval.

        Examples
        --------
        >>> RealAlgebraic.sqrt(2, 1, 2).field(sp.Symbol("h"))
        'Q(h), h**2 - 2 = 0, h in [1, 2]'
        """
        name = var.name
        return f"Q({name}), {sp.sstr(self.minpoly(var))} = 0, {name} in [{self.lo}, {self.hi}]"

    def __float__(self) -> float:
        return float(sp.N(self.value, 30))

    def __str__(self) -> str:
        u = sp.Symbol("u")
        return f"root of {sp.sstr(self.minpoly(u))} in [{self.lo}, {self.hi}]"


def exactly_zero(value) -> bool:
    """Whether an exact number (rational or real algebraic sympy expression) is 0, decided
    exactly: by its minimal polynomial when it is not a rational.

    Parameters
    ----------
    value : sympy.Expr or number
        A rational or a real algebraic number.

    Returns
    -------
    bool
        True iff ``value`` is exactly 0.

    Examples
    --------
    >>> exactly_zero(sp.sqrt(2) * sp.sqrt(8) - 4), exactly_zero(sp.sqrt(2) - sp.Rational(7, 5))
    (True, False)
    """
    value = sp.expand(value)
    if value == 0:
        return True
    if value.is_Rational:
        return False
    from orthoglide_cas.algebra.balls import algebraic_ball

    try:
        saved = flint.ctx.prec
        flint.ctx.prec = 128
        try:
            if not algebraic_ball(value).contains(0):
                return False  # a ball that excludes 0: certainly not zero
        finally:
            flint.ctx.prec = saved
    except TypeError:
        pass
    u = sp.Dummy("u")
    return sp.minimal_polynomial(value, u) == u


def _algebraic_number(v: sp.Expr) -> bool:
    """A real constant built from rationals by ``+ *`` and rational powers, or a ``CRootOf``."""
    if v.free_symbols or not v.is_number or v.atoms(sp.Float):
        return False
    for node in sp.preorder_traversal(v):
        if isinstance(node, sp.CRootOf):
            continue
        if isinstance(node, sp.Pow) and not node.exp.is_Rational:
            return False
        if not isinstance(node, sp.Rational | sp.Add | sp.Mul | sp.Pow):
            if any(isinstance(a, sp.CRootOf) for a in sp.preorder_traversal(v)):
                continue  # the polynomial and index inside a CRootOf
            return False
    return v.is_real is not False


def _exact_number(v) -> sp.Expr:
    v = sp.expand(v)
    return sp.Rational(v) if v.is_Rational else v


def _jacobian(exprs, variables) -> sp.Matrix:
    """The expanded Jacobian, a derivative taken only where the variable occurs (a sparse
    system of n variables costs its nonzero entries, not n² differentiations)."""
    rows = []
    for e in exprs:
        present = e.free_symbols
        rows.append([sp.expand(sp.diff(e, v)) if v in present else sp.S.Zero
                     for v in variables])
    return sp.Matrix(len(rows), len(variables), [c for row in rows for c in row])


def _floated(e):
    """``e`` with each ``CRootOf`` (no radical form) replaced by its float, for lambdify."""
    if not isinstance(e, sp.Basic):
        return e
    roots = e.atoms(sp.CRootOf)
    return e.xreplace({r: sp.Float(r.evalf(20), 17) for r in roots}) if roots else e


@dataclass(frozen=True, eq=False)
class Mechanism:
    """A mechanism: joints ρ, pose X, parameters p, constraints F(ρ, X, p) = 0, relations, home.

    Parameters
    ----------
    name : str
        A short name (``"orthoglide"``).
    joints, pose : sequence of str or sympy.Symbol
        Joint and pose variables, in order.  A name is a letter followed by letters, digits
        or ``_``.  Symbols given here are used as they are (their assumptions kept); names
        become real symbols.
    constraints : sequence of sympy expressions or str
        One polynomial per joint, in joints, pose and parameters, with rational coefficients.
        Strings are parsed strictly (:func:`parse_polynomial`), never evaluated.
    params : mapping of str to number
        Parameter values, kept exact (:func:`orthoglide_cas.base.numbers.exact_rational`: int,
        Fraction, sympy Rational, a float as its shortest decimal, or a string ``"310"``,
        ``"0.5"``, ``"621/2"``).
    home : mapping of str to number or expression
        A value for every joint and pose variable, exact; a value may be a polynomial in the
        parameters (``"l"``, ``"2*l/3"``), so that :meth:`with_params` keeps it valid.  It must
        satisfy every constraint and relation exactly and must not be singular
        (``det_A ≠ 0``, ``det_B ≠ 0``): its branches are the defaults.
    relations : sequence of sympy expressions or str, optional
        Polynomials in pose variables and parameters only; the pose dimension must equal the
        number of joints plus the number of relations.
    limits : mapping of str to (low, high), optional
        Ranges of joint or pose variables (exact); the home must lie within them.  A joint's
        *actuator limits* are ranges of its rates, keyed ``<joint>_dot`` (velocity, in the
        joint's unit per s) and ``<joint>_ddot`` (acceleration, per s²): ``rho1_dot =
        [-1200, 1200]``.  Only declared actuator limits are checked
        (:attr:`actuator_limits`, :func:`orthoglide_cas.path.trajectory.check_limits`); they are
        kept apart, :attr:`limits` holds the variables' ranges only.

    Raises
    ------
    InputError
        Naming the key: ``constraints[1]`` (unknown symbol, not a polynomial, floats),
        ``home.rho2`` (missing or not on the constraints), ``params.l``, a non-square system.

    Examples
    --------
    >>> crank = Mechanism(name="slider-crank", joints=["rho"], pose=["c", "s"],
    ...                   constraints=["(rho - r*c)^2 + (r*s)^2 - L^2"],
    ...                   relations=["c^2 + s^2 - 1"], params={"r": 5, "L": 5},
    ...                   home={"c": "3/5", "s": "4/5", "rho": 6})
    >>> crank.A_square
    Matrix([
    [50*c - 10*rho, 50*s],
    [          2*c,  2*s]])
    >>> Mechanism(name="bad", joints=["r"], pose=["x"], constraints=["x - r - q"],
    ...           home={"x": 0, "r": 0})
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.exceptions.InputError: constraints[0]: unknown symbol 'q' in 'x - r - q'
    """

    name: str
    joints: tuple
    pose: tuple
    constraints: tuple
    params: Mapping = field(default_factory=dict)
    home: Mapping = field(default_factory=dict)
    relations: tuple = ()
    limits: Mapping | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name.strip():
            raise InputError(f"name must be a non-empty string, got {_show(self.name)}")
        check_printable(self.name.strip(), "name")
        given: dict[str, sp.Symbol] = {}
        joints = _names(self.joints, "joints", given)
        pose = _names(self.pose, "pose", given)
        if not isinstance(self.params, Mapping):
            raise InputError(f"params must be a mapping name -> value, got {_show(self.params)}")
        pnames = []
        for k in self.params:
            if not isinstance(k, str) or not NAME.fullmatch(k) or keyword.iskeyword(k) \
                    or k in _RESERVED:
                raise InputError(f"params: {_show(k)} is not a valid parameter name")
            pnames.append(k)
        for a, b, what in ((joints, pose, "pose"), (joints, pnames, "params"),
                           (pose, pnames, "params")):
            both = sorted(set(a) & set(b))
            if both:
                raise InputError(f"{what}: {both} already named as a variable")
        values = {k: v if isinstance(v, RealAlgebraic) else exact_rational(v, f"params.{k}")
                  for k, v in self.params.items()}
        # one symbol per name: a given Symbol, else one found in a sympy input, else real
        raw_cons = _expr_list(self.constraints, "constraints")
        raw_rels = _expr_list(self.relations, "relations")
        for e in [*raw_cons, *raw_rels, *self._home_items()]:
            if isinstance(e, sp.Basic):
                for s in e.free_symbols:
                    if isinstance(s, sp.Symbol):
                        given.setdefault(s.name, s)
        symbols = {n: given.get(n, sp.Symbol(n, real=True)) for n in (*joints, *pose, *pnames)}
        rate_names = [f"{n}_dot" for n in (*joints, *pose)] + [f"{n}_ddot" for n in pose]
        clash = sorted(set(rate_names) & set(symbols))
        if clash:
            raise InputError(f"the names {clash} are reserved for rates")
        set_ = object.__setattr__
        set_(self, "name", self.name.strip())
        set_(self, "joints", tuple(symbols[n] for n in joints))
        set_(self, "pose", tuple(symbols[n] for n in pose))
        set_(self, "params", types.MappingProxyType(values))
        set_(self, "_symbols", types.MappingProxyType(symbols))
        cons = tuple(self._polynomial(e, f"constraints[{i}]", symbols, set(symbols))
                     for i, e in enumerate(raw_cons))
        rel_allowed = set(pose) | set(pnames)
        rels = tuple(self._polynomial(e, f"relations[{i}]", symbols, rel_allowed)
                     for i, e in enumerate(raw_rels))
        if len(cons) != len(joints):
            raise InputError(f"constraints: {len(cons)} constraints for {len(joints)} joints; "
                             "the system must be square (one constraint per joint)")
        if len(pose) != len(joints) + len(rels):
            raise InputError(f"pose: {len(pose)} pose variables, but {len(joints)} joints + "
                             f"{len(rels)} relations = {len(joints) + len(rels)}; the direct "
                             "kinematics must be square")
        set_(self, "constraints", cons)
        set_(self, "relations", rels)
        home_exprs = self._home(symbols, set(pnames))
        set_(self, "home", types.MappingProxyType(home_exprs))
        limits = self._limits(symbols)
        # the rate ranges (actuator limits) apart: ``limits`` keeps the variables' ranges
        set_(self, "_actuator", types.MappingProxyType(
            {k: v for k, v in (limits or {}).items() if k not in symbols}))
        set_(self, "limits", None if limits is None else types.MappingProxyType(
            {k: v for k, v in limits.items() if k in symbols}))
        self._check_home()

    # -- construction helpers ------------------------------------------------------------

    def _home_items(self):
        return list(self.home.values()) if isinstance(self.home, Mapping) else []

    @staticmethod
    def _polynomial(e, key: str, symbols: dict, allowed: set) -> sp.Expr:
        if isinstance(e, str):
            sub = {n: symbols[n] for n in allowed}
            return parse_polynomial(e, sub, key)
        if isinstance(e, bytes) or not isinstance(e, sp.Basic | int):
            raise InputError(f"{key} must be a sympy expression or a string, got "
                             f"{_show(e)} (a {type(e).__name__})")
        e = sp.sympify(e, strict=True)  # a sympy object or an int: no parsing happens
        if isinstance(e, sp.Poly):
            e = e.as_expr()
        if not isinstance(e, sp.Expr):
            raise InputError(f"{key} must be a polynomial expression, got {type(e).__name__}")
        if e.atoms(sp.Float):
            raise InputError(f"{key} has a float coefficient ({e.atoms(sp.Float).pop()}); "
                             "use exact rationals (sympy.Rational or a string)")
        names = {s.name for s in e.free_symbols}
        unknown = sorted(names - allowed)
        if unknown:
            raise InputError(f"{key}: unknown symbol {unknown[0]!r} in {_show(str(e))}"
                             + (f" (allowed here: {sorted(allowed)})" if allowed else ""))
        e = e.xreplace({s: symbols[s.name] for s in e.free_symbols})
        gens = [symbols[n] for n in sorted(allowed)]
        try:
            sp.Poly(e, *gens, domain=sp.QQ) if gens else sp.Rational(e)
        except (sp.PolynomialError, sp.CoercionFailed, sp.GeneratorsNeeded, TypeError) as exc:
            raise InputError(f"{key} is not a polynomial with rational coefficients: "
                             f"{_show(str(e))}") from exc
        return e

    def _home(self, symbols: dict, pnames: set) -> dict:
        if not isinstance(self.home, Mapping):
            raise InputError(f"home must be a mapping name -> value, got {_show(self.home)}")
        variables = [s.name for s in (*self.joints, *self.pose)]
        extra = sorted(set(map(str, self.home)) - set(variables))
        if extra:
            raise InputError(f"home.{extra[0]}: not a joint or pose variable")
        out = {}
        for n in variables:
            if n not in self.home:
                raise InputError(f"home.{n} is missing: the home needs every joint and pose "
                                 "variable")
            v = self.home[n]
            key = f"home.{n}"
            if isinstance(v, str):
                try:
                    out[n] = exact_rational(v, key)
                except InputError:
                    out[n] = self._polynomial(v, key, symbols, pnames)
            elif isinstance(v, sp.Expr) and _algebraic_number(v):
                out[n] = sp.expand(v)  # an exact real algebraic number (a radical, a root)
            elif isinstance(v, sp.Basic) and not isinstance(v, sp.Number):
                out[n] = self._polynomial(v, key, symbols, pnames)
            else:
                out[n] = exact_rational(v, key)
        return out

    def _limits(self, symbols: dict):
        if self.limits is None:
            return None
        if not isinstance(self.limits, Mapping):
            raise InputError(f"limits must be a mapping name -> (low, high), got "
                             f"{_show(self.limits)}")
        variables = {s.name for s in (*self.joints, *self.pose)}
        rates = {f"{s.name}_{k}" for s in self.joints for k in ("dot", "ddot")}
        out = {}
        for n, pair in self.limits.items():
            key = f"limits.{n}"
            if n not in variables | rates:
                raise InputError(f"{key}: not a joint or pose variable, nor a joint's rate "
                                 "(<joint>_dot, <joint>_ddot: an actuator limit)")
            if isinstance(pair, str | bytes) or not isinstance(pair, Sequence) or len(pair) != 2:
                raise InputError(f"{key} must be two numbers [low, high], got {_show(pair)}")
            lo, hi = (exact_rational(v, key) for v in pair)
            if not lo < hi:
                raise InputError(f"{key} must have low < high, got {_show(pair)}")
            out[n] = (lo, hi)
        return types.MappingProxyType(out)

    def _check_home(self) -> None:
        point = self.home_point
        for what, exprs in (("constraints", self.constraints), ("relations", self.relations)):
            for i, e in enumerate(exprs):
                value = e.xreplace(point)
                if not exactly_zero(value):
                    raise InputError(f"home is not on {what}[{i}]: it evaluates to {value} "
                                     "(must be exactly 0)")
        if self.limits:
            for n, (lo, hi) in self.limits.items():
                v = point[self._symbols[n]]
                if not lo <= v <= hi:
                    raise InputError(f"home.{n} = {v} is outside limits.{n} = [{lo}, {hi}]")
        if exactly_zero(self.A_square_symbolic.xreplace(point).det(method="berkowitz")):
            raise InputError("home is a parallel singularity (det A = 0): choose a regular "
                             "home, its branches are the defaults")
        if exactly_zero(self.B_symbolic.xreplace(point).det(method="berkowitz")):
            raise InputError("home is a serial singularity (det B = 0): choose a regular home, "
                             "its branches are the defaults")

    # -- variables and parameters --------------------------------------------------------

    @property
    def symbols(self) -> Mapping[str, sp.Symbol]:
        """Name → symbol for every joint, pose variable and parameter.

        Examples
        --------
        >>> from orthoglide_cas.mechanisms import ORTHOGLIDE
        >>> sorted(ORTHOGLIDE.symbols)
        ['l', 'rho1', 'rho2', 'rho3', 'x', 'y', 'z']
        """
        return self._symbols

    @property
    def param_symbols(self) -> tuple[sp.Symbol, ...]:
        """The parameter symbols, in the order of :attr:`params`.

        Examples
        --------
        >>> from orthoglide_cas.mechanisms import ORTHOGLIDE
        >>> ORTHOGLIDE.param_symbols
        (l,)
        """
        return tuple(self._symbols[n] for n in self.params)

    @cached_property
    def param_values(self) -> dict:
        """Parameter symbol → exact value (for ``xreplace``).

        Examples
        --------
        >>> from orthoglide_cas.mechanisms import ORTHOGLIDE
        >>> ORTHOGLIDE.param_values
        {l: 310}
        """
        return {self._symbols[n]: v.value if isinstance(v, RealAlgebraic) else v
                for n, v in self.params.items()}

    @property
    def algebraic_params(self) -> dict:
        """Symbol → :class:`RealAlgebraic` for the parameters that are algebraic numbers.

        Examples
        --------
        >>> from orthoglide_cas.mechanisms import ORTHOGLIDE
        >>> ORTHOGLIDE.algebraic_params
        {}
        """
        return {self._symbols[n]: v for n, v in self.params.items()
                if isinstance(v, RealAlgebraic)}

    @cached_property
    def minimal_polynomials(self) -> tuple[sp.Expr, ...]:
        """The minimal polynomials of the algebraic parameters, in their symbols.

        With them, :meth:`over_q` turns every exact computation over ``ℚ(h)`` into one over
        ℚ: the symbol ``h`` a variable, ``minpoly(h)`` one more polynomial (kept, it gives
        the result over ``ℚ(h)``; eliminated, its norm over ℚ).

        Examples
        --------
        >>> from orthoglide_cas.mechanisms import RPR3
        >>> RPR3.minimal_polynomials
        (806560000*b3y**2 - 208982941167,)
        """
        return tuple(alg.minpoly(sym) for sym, alg in self.algebraic_params.items())

    def over_q(self, expr) -> sp.Expr:
        """``expr`` with the rational parameters substituted and the algebraic ones kept as
        symbols (:attr:`algebraic_params`), expanded: a polynomial over ℚ.

        Examples
        --------
        >>> from orthoglide_cas.mechanisms import ORTHOGLIDE, RPR3
        >>> ORTHOGLIDE.over_q(ORTHOGLIDE.constraints[0]) == ORTHOGLIDE.F[0]
        True
        >>> sorted(s.name for s in RPR3.over_q(RPR3.constraints[2]).free_symbols)
        ['b3y', 'c', 'rho3', 's', 'x', 'y']
        """
        return sp.expand(sp.sympify(expr).xreplace(self._rational_values))

    @cached_property
    def _rational_values(self) -> dict:
        alg = self.algebraic_params
        return {k: v for k, v in self.param_values.items() if k not in alg}

    @cached_property
    def angle_pairs(self) -> tuple[tuple[int, int], ...]:
        """Pose index pairs ``(i, j)`` with a relation ``k (X_i² + X_j² − 1)`` (``k`` a non-zero
        number: ``2*c^2 + 2*s^2 - 2`` is the unit circle too): a cosine and a sine (the first
        in pose order is the cosine), so ``φ = atan2(X_j, X_i)``.

        Examples
        --------
        >>> crank = Mechanism(name="crank", joints=["rho"], pose=["c", "s"],
        ...                   constraints=["(rho - 5*c)^2 + (5*s)^2 - 25"],
        ...                   relations=["c^2 + s^2 - 1"], home={"c": "3/5", "s": "4/5", "rho": 6})
        >>> crank.angle_pairs
        ((0, 1),)
        """
        out = []
        for r in self.R:
            r = sp.expand(r)
            for i, a in enumerate(self.pose):
                k = r.coeff(a, 2)
                if k == 0 or not k.is_number:
                    continue
                for j in range(i + 1, len(self.pose)):
                    if sp.expand(r - k * (a**2 + self.pose[j] ** 2 - 1)) == 0:
                        out.append((i, j))
        return tuple(out)

    def with_params(self, home: Mapping | None = None, rehome: bool = False,
                    **values) -> Mechanism:
        """A copy with some parameters changed (and, optionally, a new home).

        Parameters
        ----------
        home : mapping, optional
            A new home; by default the old one, which must still satisfy the constraints
            (write home values in terms of the parameters, ``"l"``, to keep them valid).
        rehome : bool
            When the old (numeric) home leaves the constraints: keep the home pose and take
            the joints of the home's working mode there, if they are rational (each checked
            exactly); otherwise an :class:`InputError` says to write the home in terms of
            the parameters.
        **values
            New parameter values (exact: see :class:`Mechanism`).

        Examples
        --------
        >>> from orthoglide_cas.mechanisms import ORTHOGLIDE
        >>> small = ORTHOGLIDE.with_params(l="621/2")
        >>> small.params["l"], small.home_joints
        (621/2, (621/2, 621/2, 621/2))
        >>> ORTHOGLIDE.with_params(k=1)
        Traceback (most recent call last):
        ...
        orthoglide_cas.base.exceptions.InputError: params.k: orthoglide has no parameter 'k'
        (it has ['l'])
        """
        for k in values:
            if k not in self.params:
                raise InputError(f"params.{k}: {self.name} has no parameter {k!r} (it has "
                                 f"{list(self.params)})")
        params = {**dict(self.params), **values}
        if rehome and home is None:
            try:
                return self.with_params(**values)
            except InputError as exc:
                if "home is not on constraints" not in str(exc):
                    raise
            home = _home_joints(self, values)
        return Mechanism(name=self.name, joints=self.joints, pose=self.pose,
                         constraints=self.constraints, params=params,
                         home=dict(self.home) if home is None else home,
                         relations=self.relations,
                         limits=None if self.limits is None else {**self.limits,
                                                                  **self._actuator})

    @property
    def actuator_limits(self) -> dict[str, dict[str, tuple | None]]:
        """Joint name → ``{"velocity": (low, high) or None, "acceleration": ...}`` for the
        joints with a declared rate range (:attr:`limits` keys ``<joint>_dot``,
        ``<joint>_ddot``); empty when none is declared (then none is checked).

        Examples
        --------
        >>> from orthoglide_cas.mechanisms import LINEAR_DELTA
        >>> LINEAR_DELTA.actuator_limits
        {}
        >>> slider = Mechanism(name="slider", joints=["r"], pose=["x"], constraints=["x - r"],
        ...                    home={"x": 0, "r": 0}, limits={"r_dot": [-2, 2]})
        >>> slider.actuator_limits
        {'r': {'velocity': (-2, 2), 'acceleration': None}}
        """
        out = {}
        for s in self.joints:
            pair = {k: self._actuator.get(f"{s.name}_{suffix}")
                    for k, suffix in (("velocity", "dot"), ("acceleration", "ddot"))}
            if any(v is not None for v in pair.values()):
                out[s.name] = pair
        return out

    @cached_property
    def home_point(self) -> dict:
        """Symbol → exact value at home, parameters included (for ``xreplace``).

        Examples
        --------
        >>> from orthoglide_cas.mechanisms import ORTHOGLIDE
        >>> sorted(ORTHOGLIDE.home_point.values())
        [0, 0, 0, 310, 310, 310, 310]
        """
        out = dict(self.param_values)
        for n, v in self.home.items():
            out[self._symbols[n]] = _exact_number(v.xreplace(self.param_values)) \
                if isinstance(v, sp.Basic) else v
        return out

    @property
    def home_pose(self) -> tuple:
        """The home pose, exact, in the order of :attr:`pose`.

        Examples
        --------
        >>> from orthoglide_cas.mechanisms import ORTHOGLIDE
        >>> ORTHOGLIDE.home_pose
        (0, 0, 0)
        """
        return tuple(self.home_point[s] for s in self.pose)

    @property
    def home_joints(self) -> tuple:
        """The home joints, exact, in the order of :attr:`joints`.

        Examples
        --------
        >>> from orthoglide_cas.mechanisms import ORTHOGLIDE
        >>> ORTHOGLIDE.home_joints
        (310, 310, 310)
        """
        return tuple(self.home_point[s] for s in self.joints)

    @cached_property
    def structure_key(self) -> str:
        """sha256 of the equations with the parameters kept symbolic (not their values).

        Two mechanisms with the same key have the same equations in the same variables, so
        a closed form registered for one
        (:func:`orthoglide_cas.kinematics.solvers.register_closed_form`)
        is valid for the other at any parameter values.

        Examples
        --------
        >>> from orthoglide_cas.mechanisms import ORTHOGLIDE
        >>> ORTHOGLIDE.structure_key == ORTHOGLIDE.with_params(l=200).structure_key
        True
        """
        gens = [*self.joints, *self.pose, *self.param_symbols]
        parts = [repr([s.name for s in self.joints]), repr([s.name for s in self.pose]),
                 repr(list(self.params))]
        for what, exprs in (("F", self.constraints), ("R", self.relations)):
            for e in exprs:
                poly = sp.Poly(e, *gens, domain=sp.QQ)
                parts.append(what + repr(sorted((m, str(c)) for m, c in poly.terms())))
        for s, alg in self.algebraic_params.items():
            parts.append(f"algebraic {s.name}: {alg.coeffs}")
        return hashlib.sha256("\n".join(parts).encode()).hexdigest()

    # -- exact derived objects -----------------------------------------------------------

    @cached_property
    def F(self) -> tuple[sp.Expr, ...]:
        """The constraints with the parameter values substituted, expanded.

        Examples
        --------
        >>> from orthoglide_cas.mechanisms import ORTHOGLIDE
        >>> ORTHOGLIDE.F[0]
        rho1**2 - 2*rho1*x + x**2 + y**2 + z**2 - 96100
        """
        return tuple(sp.expand(e.xreplace(self.param_values)) for e in self.constraints)

    @cached_property
    def R(self) -> tuple[sp.Expr, ...]:
        """The relations with the parameter values substituted, expanded.

        Examples
        --------
        >>> from orthoglide_cas.mechanisms import ORTHOGLIDE
        >>> ORTHOGLIDE.R
        ()
        """
        return tuple(sp.expand(e.xreplace(self.param_values)) for e in self.relations)

    @cached_property
    def A_symbolic(self) -> sp.Matrix:
        """∂F/∂X with the parameters kept as symbols, ``(joints, pose)``.

        Examples
        --------
        >>> from orthoglide_cas.mechanisms import ORTHOGLIDE
        >>> ORTHOGLIDE.A_symbolic[0, :]
        Matrix([[-2*rho1 + 2*x, 2*y, 2*z]])
        """
        return _jacobian(self.constraints, self.pose)

    @cached_property
    def B_symbolic(self) -> sp.Matrix:
        """∂F/∂ρ with the parameters kept as symbols, ``(joints, joints)``.

        Examples
        --------
        >>> from orthoglide_cas.mechanisms import ORTHOGLIDE
        >>> ORTHOGLIDE.B_symbolic[0, 0]
        2*rho1 - 2*x
        """
        return _jacobian(self.constraints, self.joints)

    @cached_property
    def A_square_symbolic(self) -> sp.Matrix:
        """∂(F, R)/∂X with the parameters kept as symbols (square).

        Examples
        --------
        >>> from orthoglide_cas.mechanisms import ORTHOGLIDE
        >>> ORTHOGLIDE.A_square_symbolic == ORTHOGLIDE.A_symbolic
        True
        """
        return _jacobian((*self.constraints, *self.relations), self.pose)

    @cached_property
    def A(self) -> sp.Matrix:
        """A = ∂F/∂X, parameters substituted, ``(joints, pose)``.

        Examples
        --------
        >>> from orthoglide_cas.mechanisms import ORTHOGLIDE
        >>> ORTHOGLIDE.A.shape
        (3, 3)
        """
        return self.A_symbolic.xreplace(self.param_values)

    @cached_property
    def B(self) -> sp.Matrix:
        """B = ∂F/∂ρ, parameters substituted, ``(joints, joints)``.

        Examples
        --------
        >>> from orthoglide_cas.mechanisms import ORTHOGLIDE
        >>> ORTHOGLIDE.B.is_diagonal()
        True
        """
        return self.B_symbolic.xreplace(self.param_values)

    @cached_property
    def A_square(self) -> sp.Matrix:
        """∂(F, R)/∂X, parameters substituted: ``A`` stacked on the relations' gradients.

        Examples
        --------
        >>> from orthoglide_cas.mechanisms import ORTHOGLIDE
        >>> ORTHOGLIDE.A_square == ORTHOGLIDE.A
        True
        """
        return self.A_square_symbolic.xreplace(self.param_values)

    @cached_property
    def det_A_symbolic(self) -> sp.Expr:
        """det(A_square) expanded, parameters symbolic.

        Examples
        --------
        >>> from orthoglide_cas.mechanisms import ORTHOGLIDE
        >>> ORTHOGLIDE.det_A_symbolic.xreplace(ORTHOGLIDE.home_point)
        -238328000
        """
        return sp.expand(self.A_square_symbolic.det(method="berkowitz"))

    @cached_property
    def det_B_symbolic(self) -> sp.Expr:
        """det(B) expanded, parameters symbolic.

        Examples
        --------
        >>> from orthoglide_cas.mechanisms import ORTHOGLIDE
        >>> sp.factor(ORTHOGLIDE.det_B_symbolic)
        -8*(-rho1 + x)*(-rho2 + y)*(-rho3 + z)
        """
        return sp.expand(self.B_symbolic.det(method="berkowitz"))

    @cached_property
    def det_A(self) -> sp.Expr:
        """det(A_square), parameters substituted: zero on parallel singularities.

        Examples
        --------
        >>> from orthoglide_cas.mechanisms import ORTHOGLIDE
        >>> ORTHOGLIDE.det_A.xreplace(ORTHOGLIDE.home_point) == -8 * 310**3
        True
        """
        return sp.expand(self.det_A_symbolic.xreplace(self.param_values))

    @cached_property
    def det_B(self) -> sp.Expr:
        """det(B), parameters substituted: zero on serial singularities.

        Examples
        --------
        >>> from orthoglide_cas.mechanisms import ORTHOGLIDE
        >>> ORTHOGLIDE.det_B.xreplace(ORTHOGLIDE.home_point) == 8 * 310**3
        True
        """
        return sp.expand(self.det_B_symbolic.xreplace(self.param_values))

    @cached_property
    def rate_symbols(self) -> dict[str, tuple[sp.Symbol, ...]]:
        """Symbols of the rates: ``"pose_dot"`` (Ẋ), ``"pose_ddot"`` (Ẍ), ``"joints_dot"`` (ρ̇).

        Examples
        --------
        >>> from orthoglide_cas.mechanisms import ORTHOGLIDE
        >>> ORTHOGLIDE.rate_symbols["pose_dot"]
        (x_dot, y_dot, z_dot)
        """
        def make(suffix, syms):
            return tuple(sp.Symbol(f"{s.name}_{suffix}", real=True) for s in syms)
        return {"pose_dot": make("dot", self.pose), "pose_ddot": make("ddot", self.pose),
                "joints_dot": make("dot", self.joints)}

    @cached_property
    def dx_drho_expr(self) -> sp.Matrix:
        """dX/dρ = −A_square⁻¹ [B; 0] as rational functions (numerator / det_A).

        Examples
        --------
        >>> from orthoglide_cas.mechanisms import ORTHOGLIDE
        >>> ORTHOGLIDE.dx_drho_expr.xreplace(ORTHOGLIDE.home_point)
        Matrix([
        [1, 0, 0],
        [0, 1, 0],
        [0, 0, 1]])
        """
        b_full = self.B.col_join(sp.zeros(len(self.relations), len(self.joints)))
        num = (-self.A_square.adjugate(method="berkowitz") * b_full).applyfunc(sp.expand)
        return num / self.det_A

    @cached_property
    def joint_velocity_expr(self) -> sp.Matrix:
        """ρ̇ = −B⁻¹AẊ in the symbols X, ρ, Ẋ (:attr:`rate_symbols`), cancelled.

        Examples
        --------
        >>> from orthoglide_cas.mechanisms import ORTHOGLIDE
        >>> ORTHOGLIDE.joint_velocity_expr[0]
        (-rho1*x_dot + x*x_dot + y*y_dot + z*z_dot)/(-rho1 + x)
        """
        xd = sp.Matrix(self.rate_symbols["pose_dot"])
        num = -self.B.adjugate(method="berkowitz") * (self.A * xd)
        return num.applyfunc(lambda e: sp.cancel(sp.expand(e) / self.det_B))

    @cached_property
    def _second_order(self) -> tuple[sp.Expr, ...]:
        """``q̇ᵀ ∇²F_i q̇`` with ``q = (X, ρ)``: the velocity terms of ``d²F_i/dt²``."""
        q = sp.Matrix([*self.pose, *self.joints])
        qd = sp.Matrix([*self.rate_symbols["pose_dot"], *self.rate_symbols["joints_dot"]])
        out = []
        for f in self.F:
            hess = sp.hessian(f, q)
            out.append(sp.expand((qd.T * hess * qd)[0, 0]))
        return tuple(out)

    @cached_property
    def joint_acceleration_expr(self) -> sp.Matrix:
        """ρ̈ = −B⁻¹(AẌ + q̇ᵀ∇²F q̇) in X, ρ, Ẋ, ρ̇, Ẍ (:attr:`rate_symbols`), cancelled.

        Examples
        --------
        >>> from orthoglide_cas.mechanisms import ORTHOGLIDE
        >>> e = ORTHOGLIDE.joint_acceleration_expr[2]
        >>> sorted(map(str, e.free_symbols))[:4]
        ['rho3', 'rho3_dot', 'x', 'x_ddot']
        """
        xdd = sp.Matrix(self.rate_symbols["pose_ddot"])
        rhs = self.A * xdd + sp.Matrix(self._second_order)
        num = -self.B.adjugate(method="berkowitz") * rhs
        return num.applyfunc(lambda e: sp.cancel(sp.expand(e) / self.det_B))

    # -- numeric evaluators --------------------------------------------------------------

    def _lambdify(self, exprs, args) -> Callable:
        """A vectorised evaluator of the (trusted, derived) ``exprs``: each value broadcast
        to the samples' shape and stacked (``dummify``: no name reaches the generated code)."""
        flat = [_floated(e) for e in exprs]
        fn = sp.lambdify(list(args), flat, modules="numpy", dummify=True, cse=True)

        def evaluate(*values):
            out = fn(*values)
            shape = np.broadcast_shapes(*(np.shape(v) for v in values))
            return np.stack([np.broadcast_to(np.asarray(v, dtype=float), shape) for v in out])
        return evaluate

    @cached_property
    def _numeric(self) -> dict:
        args = [*self.pose, *self.joints]
        m, k = len(self.pose), len(self.joints)
        rs = self.rate_symbols
        return {
            "F": self._lambdify(self.F, args),
            "R": self._lambdify(self.R, self.pose) if self.R else None,
            "A": self._lambdify(list(self.A), args),
            "A_square": self._lambdify(list(self.A_square), args),
            "B": self._lambdify(list(self.B), args),
            "det_A": self._lambdify([self.det_A], args),
            "det_B": self._lambdify([self.det_B], args),
            "Q": self._lambdify(self._second_order, [*args, *rs["pose_dot"],
                                                     *rs["joints_dot"]]),
            "shape": (m, k),
        }

    def _points(self, X, rho):
        m, k = len(self.pose), len(self.joints)
        X, rho = as_coords(X, m, "X"), as_coords(rho, k, "rho")
        try:
            shape = np.broadcast_shapes(X.shape[1:], rho.shape[1:])
        except ValueError:
            raise InputError(f"X and rho have different numbers of samples: {X.shape} and "
                             f"{rho.shape}") from None
        return X, rho, shape

    def _call(self, key, X, rho, rows, cols=None):
        X, rho, shape = self._points(X, rho)
        out = self._numeric[key](*X, *rho)
        out = np.broadcast_to(out, (out.shape[0], *shape))
        return out.reshape((rows,) + ((cols,) if cols else ()) + shape).copy()

    def constraint_values(self, X, rho) -> np.ndarray:
        """F(ρ, X) at samples, shape ``(joints,)`` or ``(joints, n)``.

        Examples
        --------
        >>> from orthoglide_cas.mechanisms import ORTHOGLIDE
        >>> ORTHOGLIDE.constraint_values([0, 0, 0], [310, 310, 310])
        array([0., 0., 0.])
        """
        return self._call("F", X, rho, len(self.joints))

    def relation_values(self, X) -> np.ndarray:
        """The relations R(X) at samples, shape ``(relations,)`` or ``(relations, n)``.

        Examples
        --------
        >>> crank = Mechanism(name="crank", joints=["rho"], pose=["c", "s"],
        ...                   constraints=["(rho - 5*c)^2 + (5*s)^2 - 25"],
        ...                   relations=["c^2 + s^2 - 1"], home={"c": "3/5", "s": "4/5", "rho": 6})
        >>> crank.relation_values([[0.6, 1.0], [0.8, 0.0]])
        array([[0., 0.]])
        """
        X = as_coords(X, len(self.pose), "X")
        if not self.R:
            return np.zeros((0,) + X.shape[1:])
        out = np.asarray(self._numeric["R"](*X), dtype=float)
        return np.broadcast_to(out, (len(self.R),) + X.shape[1:]).copy()

    def jacobian_a(self, X, rho) -> np.ndarray:
        """A = ∂F/∂X at samples, shape ``(joints, pose)`` or ``(joints, pose, n)``.

        Examples
        --------
        >>> from orthoglide_cas.mechanisms import ORTHOGLIDE
        >>> ORTHOGLIDE.jacobian_a([0.0, 0.0, 0.0], [310.0, 310.0, 310.0])[0]
        array([-620.,    0.,    0.])
        """
        return self._call("A", X, rho, len(self.joints), len(self.pose))

    def jacobian_a_square(self, X, rho) -> np.ndarray:
        """∂(F, R)/∂X at samples, shape ``(pose, pose)`` or ``(pose, pose, n)``.

        Examples
        --------
        >>> from orthoglide_cas.mechanisms import ORTHOGLIDE
        >>> ORTHOGLIDE.jacobian_a_square([0.0, 0.0, 0.0], [310.0, 310.0, 310.0]).shape
        (3, 3)
        """
        return self._call("A_square", X, rho, len(self.pose), len(self.pose))

    def jacobian_b(self, X, rho) -> np.ndarray:
        """B = ∂F/∂ρ at samples, shape ``(joints, joints)`` or ``(joints, joints, n)``.

        Examples
        --------
        >>> from orthoglide_cas.mechanisms import ORTHOGLIDE
        >>> ORTHOGLIDE.jacobian_b([0.0, 0.0, 0.0], [310.0, 310.0, 310.0]).diagonal().tolist()
        [620.0, 620.0, 620.0]
        """
        return self._call("B", X, rho, len(self.joints), len(self.joints))

    def det_a(self, X, rho) -> np.ndarray:
        """det(A_square) at samples (the exact polynomial :attr:`det_A`, evaluated).

        Examples
        --------
        >>> from orthoglide_cas.mechanisms import ORTHOGLIDE
        >>> float(ORTHOGLIDE.det_a([0.0, 0.0, 0.0], [310.0, 310.0, 310.0]))
        -238328000.0
        """
        return self._call("det_A", X, rho, 1)[0]

    def det_b(self, X, rho) -> np.ndarray:
        """det(B) at samples (the exact polynomial :attr:`det_B`, evaluated).

        Examples
        --------
        >>> from orthoglide_cas.mechanisms import ORTHOGLIDE
        >>> float(ORTHOGLIDE.det_b([0.0, 0.0, 0.0], [310.0, 310.0, 310.0]))
        238328000.0
        """
        return self._call("det_B", X, rho, 1)[0]

    @staticmethod
    def _solve(M: np.ndarray, rhs: np.ndarray, det: np.ndarray, what: str, X) -> np.ndarray:
        """Solve ``M sol = rhs`` per sample (matrices ``(r, r, ...)``, right sides ``(r, c,
        ...)``); SingularityError where ``det`` is exactly 0."""
        if np.any(det == 0):
            raise SingularityError(f"{what} {_where(X, det == 0)}")
        if M.ndim == 2:
            return np.linalg.solve(M, rhs)
        Mm = np.moveaxis(M, (0, 1), (-2, -1))
        rm = np.moveaxis(rhs, (0, 1), (-2, -1))
        try:
            sol = np.linalg.solve(Mm, rm)
        except np.linalg.LinAlgError:
            raise SingularityError(f"{what} at a sample") from None
        return np.moveaxis(sol, (-2, -1), (0, 1))

    def dx_drho(self, X, rho) -> np.ndarray:
        """dX/dρ = −A_square⁻¹ [B; 0] at samples, shape ``(pose, joints[, n])``.

        Raises
        ------
        SingularityError
            Where det(A_square) = 0.

        Examples
        --------
        >>> from orthoglide_cas.mechanisms import ORTHOGLIDE
        >>> ORTHOGLIDE.dx_drho([0.0, 0.0, 0.0], [310.0, 310.0, 310.0]).round(12) + 0.0
        array([[1., 0., 0.],
               [0., 1., 0.],
               [0., 0., 1.]])
        """
        X, rho, _shape = self._points(X, rho)
        A = self.jacobian_a_square(X, rho)
        B = self.jacobian_b(X, rho)
        r = len(self.relations)
        if r:
            B = np.concatenate([B, np.zeros((r,) + B.shape[1:])], axis=0)
        return self._solve(A, -B, self.det_a(X, rho), "parallel singularity, det(A) = 0", X)

    def joint_velocities(self, X, rho, Xd) -> np.ndarray:
        """ρ̇ = −B⁻¹AẊ at samples, shape ``(joints[, n])``.

        Raises
        ------
        SingularityError
            Where det(B) = 0.

        Examples
        --------
        >>> from orthoglide_cas.mechanisms import ORTHOGLIDE
        >>> ORTHOGLIDE.joint_velocities([0.0, 0.0, 0.0], [310.0, 310.0, 310.0], [1, 2, 3])
        array([1., 2., 3.])
        """
        X, rho, _shape = self._points(X, rho)
        Xd = as_coords(Xd, len(self.pose), "Xd")
        A, B = self.jacobian_a(X, rho), self.jacobian_b(X, rho)
        rhs = -np.einsum("ij...,j...->i...", A, Xd)[:, None]
        sol = self._solve(B, rhs, self.det_b(X, rho), "serial singularity, det(B) = 0", X)
        return sol[:, 0]

    def joint_accelerations(self, X, rho, Xd, rhod, Xdd) -> np.ndarray:
        """ρ̈ = −B⁻¹(AẌ + q̇ᵀ∇²F q̇) at samples (``q = (X, ρ)``), shape ``(joints[, n])``.

        Exact implicit differentiation of ``F(ρ(t), X(t)) = 0``, no finite differences.

        Examples
        --------
        >>> from orthoglide_cas.mechanisms import ORTHOGLIDE
        >>> ORTHOGLIDE.joint_accelerations([0.0, 0.0, 0.0], [310.0, 310.0, 310.0],
        ...                                [0, 0, 0], [0, 0, 0], [1.0, 2.0, 3.0])
        array([1., 2., 3.])
        """
        X, rho, _shape = self._points(X, rho)
        m, k = len(self.pose), len(self.joints)
        Xd, Xdd = as_coords(Xd, m, "Xd"), as_coords(Xdd, m, "Xdd")
        rhod = as_coords(rhod, k, "rhod")
        A, B = self.jacobian_a(X, rho), self.jacobian_b(X, rho)
        Q = self._numeric["Q"](*X, *rho, *Xd, *rhod)
        rhs = -(np.einsum("ij...,j...->i...", A, Xdd) + Q)[:, None]
        sol = self._solve(B, rhs, self.det_b(X, rho), "serial singularity, det(B) = 0", X)
        return sol[:, 0]

    def __repr__(self) -> str:
        params = ", ".join(f"{k}={v}" for k, v in self.params.items())
        return (f"Mechanism({self.name!r}, joints={[s.name for s in self.joints]}, "
                f"pose={[s.name for s in self.pose]}, params={{{params}}})")


def _home_joints(mech, params: dict) -> dict:
    """A home for ``params``: the home pose, and rational joints on the home's IKP label
    found among the real IKP solutions there (each checked exactly)."""
    from fractions import Fraction

    import sympy as sp

    from orthoglide_cas.kinematics import solvers

    values = {**mech.param_values, **{mech.symbols[k]: sp.Rational(v)
                                      for k, v in params.items()}}
    pose = {s: mech.home_point[s] for s in mech.pose}
    point = {**values, **pose}
    label = solvers.home_label(mech, "ikp")
    shown = ", ".join(f"{k}={v}" for k, v in params.items())
    hint = (f"with {shown} the home of {mech.name} is not on its constraints, and its joints "
            f"at the home pose on the working mode {label!r} are not rational: write the home "
            "joints in terms of the parameters (e.g. rho1 = \"l\")")
    if any(r.xreplace(point) != 0 for r in mech.relations):
        raise InputError(hint)
    polys = [sp.expand(f.xreplace(point)) for f in mech.constraints]
    squared = _squared_form_joints(mech, polys, label) if mech.algebraic_params else None
    if squared is not None:
        home = {s.name: v for s, v in pose.items()}
        home.update({s.name: v for s, v in zip(mech.joints, squared, strict=True)})
        return home
    B = mech.B_symbolic.xreplace(point)
    for sol in solvers.real_solutions(polys, mech.joints):
        joints = {s: sp.Rational(Fraction(float(v)).limit_denominator(10**12))
                  for s, v in zip(mech.joints, sol, strict=True)}
        if any(f.xreplace(joints) != 0 for f in polys):
            continue
        diag = [B[i, i].xreplace(joints) for i in range(len(mech.joints))]
        if "".join("+" if d > 0 else "-" if d < 0 else "0" for d in diag) == label:
            home = {s.name: v for s, v in pose.items()}
            home.update({s.name: v for s, v in joints.items()})
            return home
    raise InputError(hint)


def _squared_form_joints(mech, polys, label: str):
    """Exact joints ``±√g_i`` when each constraint is ``a ρ_i² − g_i`` (no other ρ), the
    signs those of ``label``; None when the constraints are not of that form.  Used for
    mechanisms with algebraic parameters only (rational ones keep their rational-home rule)."""
    joints = []
    for rho, f, sign in zip(mech.joints, polys, label, strict=True):
        p = sp.Poly(f, rho)
        if p.degree() != 2 or p.coeff_monomial(rho) != 0 or any(
                q.has(*mech.joints) for q in p.coeffs()):
            return None
        a, g = p.coeff_monomial(rho**2), -p.coeff_monomial(1)
        value = sp.expand(g / a)
        if bool(value < 0):
            return None
        root = sp.sqrt(value)
        joints.append(root if sign == "+" else -root)
    return joints
