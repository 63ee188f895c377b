"""Lowering a :class:`~._program.FunctionSpec` to a :class:`~._program.Program`.

:func:`lower` makes every square root and every division an explicit, named step (so that the
printers can check radicands and denominators; a denominator passes through a
:class:`~._program.ZeroIfBelow` guard before its reciprocal), factors the sums that split,
eliminates common subexpressions with :func:`sympy.cse`, and leaves only ``+``, ``-``, ``*``,
integer powers, ``sqrt`` and ``1/d``; :func:`operation_counts` counts the floating-point
operations of the result.
"""

from __future__ import annotations

from fractions import Fraction
from functools import lru_cache

import flint
import sympy as sp

from orthoglide_cas.algebra.factor import factor_mpoly
from orthoglide_cas.codegen._program import (
    NEAR_SINGULAR,
    STATUS_OUTSIDE_WORKSPACE,
    STATUS_SINGULAR,
    FunctionSpec,
    Program,
    Step,
    ZeroIfBelow,
    ZeroIfBelowRoot,
)
from orthoglide_cas.mechanisms.orthoglide import RHO_SYMBOLS, X_SYMBOLS, L

__all__ = ["lower", "operation_counts"]


#: The functions a program may call besides ``sqrt``: a mechanism's angle at the interface
#: (``c = cos(phi)``, ``s = sin(phi)`` at the start, ``phi = atan2(s, c)`` of a Newton DKP).
_ELEMENTARY = (sp.cos, sp.sin, sp.atan2)

#: The symbols that are lengths (degree 1 in :meth:`_Lowerer.degree`).
_LENGTHS = frozenset(s.name for s in (*X_SYMBOLS, *RHO_SYMBOLS, L))


class _Lowerer:
    def __init__(self, length: sp.Expr = L, thresholds=()):
        self.length = length
        self.thresholds: dict[sp.Symbol, sp.Symbol] = dict(thresholds)
        self.defs: list[Step] = []
        self.radicands: dict[sp.Expr, sp.Symbol] = {}
        self.roots: dict[sp.Symbol, sp.Symbol] = {}
        self.dens: dict[sp.Expr, sp.Symbol] = {}
        self.recips: dict[sp.Symbol, sp.Symbol] = {}
        self.checks: list[tuple[sp.Symbol, int]] = []
        self.degrees: dict[sp.Symbol, Fraction] = {}
        self.tolerances: dict[int, sp.Symbol] = {}
        #: lowering a formula part (:attr:`FunctionSpec.formula_parts`): no threshold
        self.formula = False

    def _new(self, prefix: str, count: int) -> sp.Symbol:
        return sp.Symbol(f"{prefix}{count}", real=True)

    def degree(self, e: sp.Expr) -> Fraction:
        """Degree of ``e`` in the lengths: x, y, z, rho_i and l count 1, the roots half their
        radicand's, a reciprocal minus its denominator's; a sum has the largest degree of its
        terms (so that the constant l**2 of ``params="fixed"`` does not lower it)."""
        if e.is_Number:
            return Fraction(0)
        if e.is_Symbol:
            return self.degrees.get(e, Fraction(1 if e.name in _LENGTHS else 0))
        if e.is_Add:
            return max(self.degree(a) for a in e.args)
        if e.is_Mul:
            return sum((self.degree(a) for a in e.args), Fraction(0))
        if e.is_Pow:
            return self.degree(e.base) * Fraction(int(e.exp.p), int(e.exp.q))
        return max((self.degree(a) for a in e.args), default=Fraction(0))

    def tolerance(self, degree: Fraction) -> sp.Symbol:
        """The threshold symbol ``tol<n>`` of a denominator of degree ``n``."""
        if degree.denominator != 1 or degree < 0:
            raise ValueError(f"a denominator of degree {degree} in the lengths")
        n = int(degree)
        if n not in self.tolerances:
            self.tolerances[n] = sp.Symbol(f"tol{n}", real=True)
        return self.tolerances[n]

    def constants(self) -> tuple[tuple[sp.Symbol, sp.Expr], ...]:
        tau = sp.Rational(str(NEAR_SINGULAR))
        return tuple((sym, tau * self.length ** n) for n, sym in sorted(self.tolerances.items()))

    def sqrt_of(self, base: sp.Expr) -> sp.Symbol:
        if base not in self.radicands:
            rad = self._new("rad", len(self.radicands))
            self.radicands[base] = rad
            self.defs.append(Step(rad, base, "radicand"))
            self.degrees[rad] = self.degree(base)
            if not base.is_nonnegative:
                self.checks.append((rad, STATUS_OUTSIDE_WORKSPACE))
            root = self._new("sq", len(self.roots))
            self.roots[rad] = root
            self.defs.append(Step(root, sp.sqrt(rad), "sqrt"))
            self.degrees[root] = self.degrees[rad] / 2
        return self.roots[self.radicands[base]]

    def recip_of(self, base: sp.Expr) -> sp.Expr:
        sign = 1
        if base.could_extract_minus_sign():
            base, sign = -base, -1
        content, primitive = base.as_content_primitive()
        if content != 1 and primitive.free_symbols:  # 8 M and M share one division
            base, sign = primitive, sign / content
        if base.is_Symbol and base in self.recips:
            return sign * self.recips[base]
        if base not in self.dens:
            if base.is_Symbol:
                den = base
            else:
                den = self._new("den", len(self.dens))
                self.defs.append(Step(den, base, "denominator"))
            self.dens[base] = den
            if den in self.thresholds:  # a mechanism's determinant: its own threshold
                guard = self._new("dg", len(self.recips))
                self.defs.append(Step(guard, ZeroIfBelow(den, self.thresholds[den]), "guard"))
            elif self.formula:
                guard = den
            else:  # near zero is zero: |den| < NEAR_SINGULAR l^n gives an infinite reciprocal
                guard = self._new("dg", len(self.recips))
                tol = self.tolerance(self.degree(base))
                kind = ZeroIfBelowRoot if den in self.roots.values() else ZeroIfBelow
                self.defs.append(Step(guard, kind(den, tol), "guard"))
            self.checks.append((guard, STATUS_SINGULAR))
            inv = self._new("inv", len(self.recips))
            self.recips[den] = inv
            self.degrees[inv] = -self.degree(base)
            self.defs.append(Step(inv, 1 / guard, "reciprocal"))
        return sign * self.recips[self.dens[base]]

    def __call__(self, e: sp.Expr) -> sp.Expr:
        if e.is_Atom:
            return e
        if e.is_Pow:
            base, exp = self(e.base), e.exp
            if exp.is_Rational and exp.q == 2:
                root = self.sqrt_of(base)
                return self(root ** exp.p) if exp.p != 1 else root
            if exp.is_Integer and exp < 0:
                return self.recip_of(base) ** (-exp)
            if exp.is_Integer:
                return base ** exp
            raise ValueError(f"cannot lower the power {e}")
        if e.is_Add or e.is_Mul or isinstance(e, _ELEMENTARY):
            return e.func(*(self(a) for a in e.args))
        raise ValueError(f"cannot lower {type(e).__name__}: {e}")


def _free(e) -> set:
    return e.free_symbols if isinstance(e, sp.Basic) else set()


def _factor_pass(e: sp.Expr, under_sqrt: bool = False) -> sp.Expr:
    """Factor the polynomial sums of ``e`` that split into two or more non-constant factors.

    ``dx_drho`` comes out of :func:`sympy.cancel` with expanded numerators such as
    ``-rho1 rho2 rho3 + rho1 rho2 z + ... = (rho1 - x)(rho2 rho3 - rho2 z - rho3 y)`` (a leg
    denominator times a cross-product entry); the factored form shares the leg terms and costs
    fewer operations.  An exact rewrite: the tests compare with the unfactored expressions.
    Sums under a square root are left alone (their terms are still visited).
    """
    if e.is_Atom:
        return e
    if e.is_Pow:
        return _factor_pass(e.base, under_sqrt=e.exp.is_Rational and e.exp.q == 2) ** e.exp
    e = e.func(*(_factor_pass(a) for a in e.args))
    return _factor_sum(e) if e.is_Add and not under_sqrt else e


def _flint_factor(e: sp.Expr) -> sp.Expr | None:
    """:func:`sympy.factor` of a polynomial ``e`` with rational coefficients, computed by
    python-flint's multivariate factorisation; None when ``e`` is not such a polynomial.

    The same expression as sympy's: the generators in sympy's order (``Poly(e).gens``), the
    denominators cleared, the factors primitive with a positive leading coefficient in lex
    order (both libraries' normalisation), the coefficient kept as ``sympy.factor`` keeps
    it.  Deterministic and fast, where sympy's Wang algorithm takes random evaluation points
    and can take minutes on a large sum (a mechanism's Newton step).

    Examples
    --------
    >>> x, y = sp.symbols("x y", real=True)
    >>> _flint_factor(2 * x**2 - 2 * y**2), _flint_factor(x + 1 / y)
    (2*(x - y)*(x + y), None)
    >>> _flint_factor(x**2 + y**2 + 1) == sp.factor(x**2 + y**2 + 1)
    True
    """
    from sympy.core.exprtools import _keep_coeff

    try:
        poly = sp.Poly(e)
    except sp.polys.polyerrors.BasePolynomialError:
        return None
    gens = poly.gens
    names = tuple(str(g) for g in gens)
    if (not gens or not all(g.is_Symbol for g in gens) or len(set(names)) != len(names)
            or poly.domain not in (sp.ZZ, sp.QQ)):
        return None
    denom, integral = poly.clear_denoms(convert=True)
    ctx = flint.fmpz_mpoly_ctx.get(names, "lex")
    content, factors = factor_mpoly(ctx.from_dict({m: int(c) for m, c in integral.terms()}))
    product = sp.Mul(*(sp.Poly.from_dict({tuple(int(v) for v in m): int(c)
                                          for m, c in f.to_dict().items()}, *gens).as_expr()
                       ** int(k) for f, k in factors))
    return _keep_coeff(sp.Rational(int(content)) / sp.Rational(denom), product)


@lru_cache(maxsize=4096)
def _factor_sum(e: sp.Expr) -> sp.Expr:
    """``sympy.factor(e)`` if it splits into two or more non-constant factors, else ``e``
    (:func:`_flint_factor` for a polynomial, sympy's own otherwise)."""
    factored = _flint_factor(e)
    if factored is None:
        factored = sp.factor(e)
    _, factors = factored.as_coeff_mul()
    return factored if sum(1 for f in factors if f.free_symbols) >= 2 else e


def lower(spec: FunctionSpec) -> Program:
    """Lower a spec to a :class:`Program` (explicit roots and reciprocals, then CSE).

    Two forms are lowered, the expressions as given and with :func:`_factor_pass` applied;
    the one with fewer divisions and square roots, then fewer additions and multiplications,
    is kept.

    Parameters
    ----------
    spec : FunctionSpec
        From :func:`function_spec`.

    Returns
    -------
    Program
        Steps (named radicands, roots, guarded denominators, reciprocals, common
        subexpressions), outputs and the checks that set the status flags.

    Examples
    --------
    >>> from orthoglide_cas.codegen import function_spec
    >>> prog = lower(function_spec("ikp"))
    >>> [(s.symbol.name, s.kind) for s in prog.steps][3:6]
    [('rad0', 'radicand'), ('sq0', 'sqrt'), ('t3', 'cse')]
    >>> prog.outputs, prog.checks[0]
    ((sq0 + x, sq1 + y, sq2 + z), (rad0, 1))
    """
    plain = _lower(spec, spec.stages, spec.results)
    factored = _lower(spec, tuple((s, _factor_pass(sp.sympify(e))) for s, e in spec.stages),
                      tuple(_factor_pass(sp.sympify(e)) for e in spec.results))

    def cost(prog):
        c = operation_counts(prog)
        return (c["div"] + c["sqrt"], c["mul"] + c["add"])

    return factored if cost(factored) < cost(plain) else plain


def _lower(spec: FunctionSpec, stages, results) -> Program:
    low = _Lowerer(spec.length, spec.thresholds)
    stage_defs = []
    for sym, expr in stages:
        low.formula = sym.name in spec.formula_parts
        stage_defs.append(Step(sym, low(sp.sympify(expr)), "stage"))
        low.defs.append(stage_defs[-1])
    lowered = []
    for name, e in zip(spec.outputs, results, strict=True):
        low.formula = name in spec.formula_parts
        lowered.append(low(sp.sympify(e)))
    results = lowered
    defs = low.defs
    # CSE over every right-hand side at once; then order by dependencies (stable DFS).
    rhs = [d.expr for d in defs] + results
    temps = sp.numbered_symbols("t", cls=sp.Symbol, real=True)
    replacements, reduced = sp.cse(rhs, symbols=temps, order="canonical")
    items: dict[sp.Symbol, Step] = {}
    for sym, e in replacements:
        items[sym] = Step(sym, e, "cse")
    for d, e in zip(defs, reduced[: len(defs)], strict=True):
        items[d.symbol] = Step(d.symbol, e, d.kind)
    outputs = list(reduced[len(defs):])
    # A named step that CSE reduced to a bare temporary (``den0 = t4``): the step takes the
    # temporary's expression and its name.
    for d in defs:
        alias = items[d.symbol].expr
        if alias in items and items[alias].kind == "cse":
            items[d.symbol] = Step(d.symbol, items.pop(alias).expr, d.kind)
            rename = {alias: d.symbol}
            for sym in list(items):
                items[sym] = Step(sym, items[sym].expr.xreplace(rename), items[sym].kind)
            outputs = [e.xreplace(rename) for e in outputs]
    # A power of a compound base: compute the base once.
    bases: dict[sp.Expr, sp.Symbol] = {}

    def base_of(expr):
        if expr not in bases:
            b = sp.Symbol(f"b{len(bases)}", real=True)
            bases[expr] = b
            items[b] = Step(b, expr, "base")
        return bases[expr]

    def hoist(e):
        if not isinstance(e, sp.Basic) or e.is_Atom:
            return e
        args = [hoist(a) for a in e.args]
        if e.is_Pow and e.exp.is_Integer and e.exp > 1 and not args[0].is_Atom:
            return base_of(args[0]) ** e.exp
        if e.is_Mul:
            # a**2 * b**2 (sympy distributes powers over products) -> (a*b)**2: one squaring
            by_exp: dict = {}
            for a in args:
                if a.is_Pow and a.exp.is_Integer and a.exp > 1:
                    by_exp.setdefault(int(a.exp), []).append(a)
            for n, group in sorted(by_exp.items()):
                if len(group) > 1:
                    prod = base_of(sp.Mul(*(g.base for g in group)))
                    args = [a for a in args if a not in group] + [prod ** n]
        return e.func(*args) if args != list(e.args) else e

    for sym in list(items):
        step = items[sym]
        items[sym] = Step(sym, hoist(step.expr), step.kind)
    outputs = [hoist(e) for e in outputs]
    needed: set = set()

    def mark(sym):
        if sym in needed or sym not in items:
            return
        needed.add(sym)
        for dep in _free(items[sym].expr):
            mark(dep)

    for e in outputs:
        for dep in _free(e):
            mark(dep)
    order: list[Step] = []
    done: set = set()

    def visit(sym):
        if sym in done or sym not in items:
            return
        done.add(sym)
        for dep in sorted(_free(items[sym].expr), key=lambda s: s.name):
            visit(dep)
        order.append(items[sym])

    # Only what the outputs need (a check guards a root or a reciprocal that is used).
    for d in defs:
        if d.symbol in needed:
            visit(d.symbol)
    for e in outputs:
        for dep in sorted(_free(e), key=lambda s: s.name):
            visit(dep)
    checks = tuple((sym, flag) for sym, flag in low.checks if sym in done or sym in spec.inputs)
    used = set().union(*(_free(s.expr) for s in order))
    constants = tuple((sym, e) for sym, e in low.constants() if sym in used)
    known = (set(spec.inputs) | set(spec.params) | {s.symbol for s in order}
             | {sym for sym, _ in constants} | {c.symbol for c in spec.named_constants})
    for e in [s.expr for s in order] + outputs + [e for _, e in constants]:
        missing = _free(e) - known
        if missing:
            raise RuntimeError(f"{spec.name}: undefined symbols {missing} in {e}")
    return Program(spec, tuple(order), tuple(outputs), checks, constants)


def _pow_mults(n: int) -> int:
    """Multiplications of square-and-multiply for ``b**n`` (the printers' scheme)."""
    return n.bit_length() - 1 + bin(n).count("1") - 1


def _count(e, acc: dict) -> None:
    if not isinstance(e, sp.Basic) or e.is_Atom:
        return
    if e.is_Add:
        acc["add"] += len(e.args) - 1
    elif e.is_Mul:
        coeff, factors = e.as_coeff_mul()
        acc["mul"] += len(factors) - 1 + (0 if abs(coeff) == 1 else 1)
    elif e.is_Pow:
        if e.exp == sp.Rational(1, 2):
            acc["sqrt"] += 1
        elif e.exp == -1:
            acc["div"] += 1
        elif e.exp.is_Integer and e.exp > 1:
            acc["mul"] += _pow_mults(int(e.exp))
        else:
            raise ValueError(f"unexpected power {e}")
    for a in e.args:
        _count(a, acc)


def operation_counts(prog: Program) -> dict[str, int]:
    """Floating-point operations per evaluation of a lowered program, from its expression tree.

    Additions include subtractions; constant factors count as multiplications; powers count the
    multiplications of square-and-multiply; every reciprocal is one division.  The guards of
    the denominators (:class:`ZeroIfBelow`: a comparison and a select) are not counted.

    Parameters
    ----------
    prog : Program
        A lowered program.

    Returns
    -------
    dict of str to int
        ``mul``, ``add``, ``div``, ``sqrt``.

    Examples
    --------
    >>> from orthoglide_cas.codegen import program
    >>> operation_counts(program("ikp", "fixed"))
    {'mul': 3, 'add': 8, 'div': 0, 'sqrt': 3}
    """
    acc = {"mul": 0, "add": 0, "div": 0, "sqrt": 0}
    for s in prog.steps:
        _count(s.expr, acc)
    for e in prog.outputs:
        _count(e, acc)
    return acc
