"""The exported functions, described once for every target language.

Each :class:`FunctionSpec` names its inputs, parameters and outputs and says how its outputs are
computed from :mod:`orthoglide_cas.expressions` -- the same exact sympy expressions the library
evaluates.  :func:`lower` turns a spec into a :class:`Program`: a straight-line sequence of
assignments in which every square root and every division is an explicit, named step (so that
the printers can check radicands and denominators), common subexpressions are eliminated with
:func:`sympy.cse`, and only ``+``, ``-``, ``*``, integer powers, ``sqrt`` and ``1/d`` remain.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction
from functools import lru_cache

import sympy as sp

from .. import expressions as ex
from ..exceptions import InputError
from ..model import RHO_SYMBOLS, X_SYMBOLS, L
from ..paper import K as PAPER_K

__all__ = [
    "FUNCTION_NAMES",
    "FunctionSpec",
    "Step",
    "Program",
    "function_spec",
    "lower",
    "program",
    "operation_counts",
    "STATUS_OK",
    "STATUS_OUTSIDE_WORKSPACE",
    "STATUS_SINGULAR",
]

#: Return codes (bit flags, OR-ed over the checks and, in batch functions, over the samples).
STATUS_OK = 0
#: A square root of a negative number (or of NaN) was needed: the point is outside the
#: workspace (no real inverse or direct kinematics).  The outputs that depend on it are NaN.
STATUS_OUTSIDE_WORKSPACE = 1
#: A denominator was exactly zero (a serial or parallel singularity, or rho1 = 0 / rho2 = 0 in
#: the DKP formula).  The outputs that depend on it are +-inf or NaN.
STATUS_SINGULAR = 2

#: The exported functions, in the order they are generated.
FUNCTION_NAMES: tuple[str, ...] = (
    "ikp",
    "dkp",
    "dx_drho",
    "joint_velocities",
    "joint_accelerations",
    "joint_errors",
    "projection",
    "projection_joints",
)

_XD = ex.XD_SYMBOLS
_XDD = ex.XDD_SYMBOLS
_RHOD = ex.RHOD_SYMBOLS
_RHODD = ex.RHODD_SYMBOLS
_K = ex.K_SYMBOLS


@dataclass(frozen=True)
class FunctionSpec:
    """One exported function: inputs, parameters, named intermediate stages, outputs.

    ``stages`` are assignments ``symbol = expression`` evaluated in order (e.g. ρ from the
    IKP, then ρ̇ from the velocity formula); ``results`` are the output expressions in the
    inputs, the parameters and the stage symbols.
    """

    name: str
    summary: str
    inputs: tuple[sp.Symbol, ...]
    params: tuple[sp.Symbol, ...]
    outputs: tuple[str, ...]
    stages: tuple[tuple[sp.Symbol, sp.Expr], ...]
    results: tuple[sp.Expr, ...]
    sources: tuple[str, ...]
    settings: tuple[tuple[str, str], ...] = ()

    @property
    def input_names(self) -> tuple[str, ...]:
        return tuple(s.name for s in self.inputs)

    @property
    def param_names(self) -> tuple[str, ...]:
        return tuple(s.name for s in self.params)

    def composed(self) -> tuple[sp.Expr, ...]:
        """The outputs as expressions in the inputs and parameters only (stages substituted).

        Examples
        --------
        >>> function_spec("ikp", params="fixed").composed()[0]
        x + sqrt(-y**2 - z**2 + 96100)
        """
        out = list(self.results)
        for sym, expr in reversed(self.stages):
            out = [e.subs(sym, expr) for e in out]
        return tuple(out)


def _exact(value, name: str) -> sp.Rational:
    """An exact rational from an int, Fraction, decimal string, float or sympy number."""
    try:
        if isinstance(value, sp.Basic):
            number = sp.nsimplify(value, rational=True)
        elif isinstance(value, float):
            number = sp.Rational(str(value))  # the decimal the user typed, not the binary
        else:
            number = sp.Rational(Fraction(value))
    except (TypeError, ValueError, ZeroDivisionError) as exc:
        raise InputError(f"{name} must be a finite number, got {value!r}") from exc
    if not number.is_Rational:
        raise InputError(f"{name} must be a rational number, got {value!r}")
    return number


def _normalise(params: str, l, k, mode, assembly):
    if params not in ("args", "fixed"):
        raise InputError(f"params must be 'args' or 'fixed', got {params!r}")
    from ..kinematics import parse_mode

    mode = parse_mode(mode)
    if assembly not in (-1, 1):
        raise InputError(f"assembly mode must be -1 or +1, got {assembly!r}")
    if params == "fixed":
        length = _exact(l, "l")
        if length <= 0:
            raise InputError(f"the leg length l must be positive, got {l!r}")
        if k is None or len(k) != 3:
            raise InputError(f"k must be three numbers, got {k!r}")
        ks = tuple(_exact(v, f"k{i + 1}") for i, v in enumerate(k))
        return params, length, ks, mode, assembly
    return params, None, None, mode, assembly


def function_spec(name: str, params: str = "args", l=310, k=tuple(PAPER_K),
                  mode=(1, 1, 1), assembly: int = -1) -> FunctionSpec:
    """The :class:`FunctionSpec` of one exported function.

    Parameters
    ----------
    name : str
        One of :data:`FUNCTION_NAMES`.
    params : {"args", "fixed"}
        ``"args"``: the leg length ``l`` and the error constants ``k1, k2, k3`` are function
        arguments; ``"fixed"``: they are the exact constants ``l`` and ``k`` given here.
    l, k : numbers
        Used when ``params="fixed"`` (default: the prototype, l = 310 mm, and Eq. 13).
    mode : str or sign tuple
        Working mode of the IKP used wherever ρ is computed from X (default ``+++``).
    assembly : {-1, +1}
        Assembly mode of the DKP (sign of det A; default -1, the home-pose branch).

    Examples
    --------
    >>> spec = function_spec("projection")
    >>> spec.input_names
    ('x', 'y', 'z', 'xd', 'yd', 'zd', 'xdd', 'ydd', 'zdd')
    >>> spec.param_names, spec.outputs
    (('l', 'k1', 'k2', 'k3'), ('dx', 'dy', 'dz'))
    >>> function_spec("joint_errors", params="fixed").results[0]
    rhod1/2000000 + 3*rhodd1/12500000 + 1/25000
    """
    if name not in FUNCTION_NAMES:
        raise InputError(f"unknown function {name!r}; choose from {', '.join(FUNCTION_NAMES)}")
    return _spec(name, *_normalise(params, l, k, mode, assembly))


@lru_cache(maxsize=8)
def _rates(length):
    """Joint velocity and acceleration expressions (cached: ``sympy.solve`` is slow)."""
    return ex.joint_velocity_expressions(length), ex.joint_acceleration_expressions(length)


def _inline_ikp(stages, results):
    """Substitute the IKP stage ρ_i = X_i + s_i into the later stages and the results.

    sympy then simplifies the leg terms exactly, ``x - rho1 -> -sqrt(l^2 - y^2 - z^2)``: no
    cancellation in the denominators of the rates, fewer operations, and a denominator is zero
    exactly when its radicand is.
    """
    rho = {s: e for s, e in stages if s in RHO_SYMBOLS and sp.sympify(e).has(sp.Pow)}
    if not rho:
        return stages, results
    stages = tuple((s, sp.sympify(e).xreplace(rho)) for s, e in stages if s not in rho)
    return stages, tuple(sp.sympify(e).xreplace(rho) for e in results)


@lru_cache(maxsize=64)
def _spec(name, params, length, ks, mode, assembly) -> FunctionSpec:
    settings = [("params", params)]
    if params == "fixed":
        settings += [("l", str(length)), ("k", ", ".join(str(v) for v in ks))]
    ms = "".join("+" if s > 0 else "-" for s in mode)
    rho_stage = tuple(zip(RHO_SYMBOLS, ex.ikp_expressions(mode, length), strict=True))
    if name in ("joint_velocities", "joint_accelerations", "projection"):
        vel, acc = _rates(length)
        vel_stage = tuple(zip(_RHOD, vel, strict=True))
        acc_stage = tuple(zip(_RHODD, acc, strict=True))
    ikp_src = f"expressions.ikp_expressions(mode={ms!r})"

    def pack(summary, inputs, outputs, stages, results, sources, extra=()):
        stages, results = _inline_ikp(stages, results)
        used = set().union(*(sp.sympify(e).free_symbols for _, e in stages),
                           *(sp.sympify(e).free_symbols for e in results))
        par = tuple(s for s in (L, *_K) if s in used) if params == "args" else ()
        return FunctionSpec(name, summary, tuple(inputs), par, tuple(outputs), tuple(stages),
                            tuple(results), tuple(sources), tuple(settings + list(extra)))

    if name == "ikp":
        return pack("inverse kinematics rho = IKP(X)", X_SYMBOLS, ("rho1", "rho2", "rho3"),
                    (), tuple(e for _, e in rho_stage), (ikp_src,), [("mode", ms)])
    if name == "dkp":
        exprs = ex.dkp_expressions(assembly, length)
        return pack("direct kinematics X = DKP(rho)", RHO_SYMBOLS, ("x", "y", "z"), (), exprs,
                    (f"expressions.dkp_expressions(assembly={assembly})",),
                    [("assembly", str(assembly))])
    if name == "dx_drho":
        jac = ex.dx_drho(length)
        outs = tuple(f"j{i + 1}{j + 1}" for i in range(3) for j in range(3))
        return pack("dX/drho = -inv(A) B at X (rho from the IKP), row-major j_ij = dx_i/drho_j",
                    X_SYMBOLS, outs, rho_stage, tuple(jac[i, j] for i in range(3)
                                                      for j in range(3)),
                    (ikp_src, "expressions.dx_drho"), [("mode", ms)])
    if name == "joint_velocities":
        return pack("joint velocities rhod from (X, Xd), rho from the IKP", X_SYMBOLS + _XD,
                    ("rhod1", "rhod2", "rhod3"), rho_stage, vel,
                    (ikp_src, "expressions.joint_velocity_expressions"), [("mode", ms)])
    if name == "joint_accelerations":
        return pack("joint accelerations rhodd from (X, Xd, Xdd), rho from the IKP, rhod from "
                    "the velocity formula", X_SYMBOLS + _XD + _XDD,
                    ("rhodd1", "rhodd2", "rhodd3"), rho_stage + vel_stage, acc,
                    (ikp_src, "expressions.joint_velocity_expressions",
                     "expressions.joint_acceleration_expressions"), [("mode", ms)])
    if name == "joint_errors":
        return pack("joint-error model of Eq. 12, e_i = k1 + k2 rhod_i + k3 rhodd_i",
                    _RHOD + _RHODD, ("e1", "e2", "e3"), (), ex.joint_error_expressions(ks),
                    ("expressions.joint_error_expressions",))
    proj = ex.projection_expressions(length, ks)
    if name == "projection_joints":
        dkp_src = f"expressions.dkp_expressions(assembly={assembly})"
        return pack("Eq. 15 error projection from measured or planned joint data (rho, rhod, "
                    "rhodd): X from the DKP, e from Eq. 12", RHO_SYMBOLS + _RHOD + _RHODD,
                    ("dx", "dy", "dz"), tuple(zip(X_SYMBOLS, ex.dkp_expressions(assembly, length),
                                                  strict=True)), proj,
                    (dkp_src, "expressions.projection_expressions"),
                    [("assembly", str(assembly))])
    assert name == "projection"
    return pack("Eq. 15 error projection dX_i = sqrt(sum_j (dx_i/drho_j)^2 e_j^2) from "
                "(X, Xd, Xdd): rho from the IKP, rhod, rhodd from the rate formulas, e from Eq. 12",
                X_SYMBOLS + _XD + _XDD, ("dx", "dy", "dz"), rho_stage + vel_stage + acc_stage,
                proj, (ikp_src, "expressions.joint_velocity_expressions",
                       "expressions.joint_acceleration_expressions",
                       "expressions.projection_expressions"), [("mode", ms)])


# --------------------------------------------------------------------------------------------
# Lowering to a straight-line program


@dataclass(frozen=True)
class Step:
    """``symbol = expr``; ``kind`` is one of ``cse``, ``stage``, ``radicand``, ``sqrt``,
    ``denominator``, ``reciprocal``, ``base`` (a power's base computed once)."""

    symbol: sp.Symbol
    expr: sp.Expr
    kind: str


@dataclass(frozen=True)
class Program:
    """A lowered function: ``steps`` in order, then ``outputs`` (expressions of the steps)."""

    spec: FunctionSpec
    steps: tuple[Step, ...]
    outputs: tuple[sp.Expr, ...]
    #: (symbol, status flag): radicands that must be >= 0, denominators that must be != 0.
    checks: tuple[tuple[sp.Symbol, int], ...] = field(default=())


class _Lowerer:
    def __init__(self):
        self.defs: list[Step] = []
        self.radicands: dict[sp.Expr, sp.Symbol] = {}
        self.roots: dict[sp.Symbol, sp.Symbol] = {}
        self.dens: dict[sp.Expr, sp.Symbol] = {}
        self.recips: dict[sp.Symbol, sp.Symbol] = {}
        self.checks: list[tuple[sp.Symbol, int]] = []

    def _new(self, prefix: str, count: int) -> sp.Symbol:
        return sp.Symbol(f"{prefix}{count}", real=True)

    def sqrt_of(self, base: sp.Expr) -> sp.Symbol:
        if base not in self.radicands:
            rad = self._new("rad", len(self.radicands))
            self.radicands[base] = rad
            self.defs.append(Step(rad, base, "radicand"))
            if not base.is_nonnegative:
                self.checks.append((rad, STATUS_OUTSIDE_WORKSPACE))
            root = self._new("sq", len(self.roots))
            self.roots[rad] = root
            self.defs.append(Step(root, sp.sqrt(rad), "sqrt"))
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
            self.checks.append((den, STATUS_SINGULAR))
            inv = self._new("inv", len(self.recips))
            self.recips[den] = inv
            self.defs.append(Step(inv, 1 / den, "reciprocal"))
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
        if e.is_Add or e.is_Mul:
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


@lru_cache(maxsize=4096)
def _factor_sum(e: sp.Expr) -> sp.Expr:
    """``sympy.factor(e)`` if it splits into two or more non-constant factors, else ``e``."""
    factored = sp.factor(e)
    _, factors = factored.as_coeff_mul()
    return factored if sum(1 for f in factors if f.free_symbols) >= 2 else e


def lower(spec: FunctionSpec) -> Program:
    """Lower a spec to a :class:`Program` (explicit roots and reciprocals, then CSE).

    Two forms are lowered, the expressions as given and with :func:`_factor_pass` applied;
    the one with fewer divisions and square roots, then fewer additions and multiplications,
    is kept.

    Examples
    --------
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
    low = _Lowerer()
    stage_defs = []
    for sym, expr in stages:
        stage_defs.append(Step(sym, low(sp.sympify(expr)), "stage"))
        low.defs.append(stage_defs[-1])
    results = [low(sp.sympify(e)) for e in results]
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
    known = set(spec.inputs) | set(spec.params) | {s.symbol for s in order}
    for e in [s.expr for s in order] + outputs:
        missing = _free(e) - known
        if missing:
            raise RuntimeError(f"{spec.name}: undefined symbols {missing} in {e}")
    return Program(spec, tuple(order), tuple(outputs), checks)


@lru_cache(maxsize=128)
def program(name: str, params: str = "args", l=310, k=tuple(PAPER_K), mode=(1, 1, 1),
            assembly: int = -1) -> Program:
    """:func:`lower` of :func:`function_spec`, cached.

    Examples
    --------
    >>> len(program("joint_errors", "fixed").steps)
    0
    """
    return lower(function_spec(name, params, l, tuple(k) if k is not None else None,
                               mode, assembly))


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
    multiplications of square-and-multiply; every reciprocal is one division.

    Examples
    --------
    >>> operation_counts(program("ikp", "fixed"))
    {'mul': 3, 'add': 8, 'div': 0, 'sqrt': 3}
    """
    acc = {"mul": 0, "add": 0, "div": 0, "sqrt": 0}
    for s in prog.steps:
        _count(s.expr, acc)
    for e in prog.outputs:
        _count(e, acc)
    return acc
