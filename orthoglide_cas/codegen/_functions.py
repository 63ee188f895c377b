"""The exported functions, described once for every target language.

Each :class:`FunctionSpec` names its inputs, parameters and outputs and says how its outputs are
computed from :mod:`orthoglide_cas.mechanisms._orthoglide_symbolic` -- the same exact sympy
expressions the library
evaluates.  :func:`lower` turns a spec into a :class:`Program`: a straight-line sequence of
assignments in which every square root and every division is an explicit, named step (so that
the printers can check radicands and denominators), common subexpressions are eliminated with
:func:`sympy.cse`, and only ``+``, ``-``, ``*``, integer powers, ``sqrt`` and ``1/d`` remain.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction
from functools import lru_cache

import flint
import sympy as sp

from orthoglide_cas.algebra.factor import factor_mpoly
from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.base.paper import LEG_LENGTH
from orthoglide_cas.base.paper import K as PAPER_K
from orthoglide_cas.mechanisms import _orthoglide_symbolic as ex
from orthoglide_cas.mechanisms._orthoglide_model import RHO_SYMBOLS, X_SYMBOLS, L
from orthoglide_cas.path.trajectory import SINGULAR_TOLERANCE

__all__ = [
    "FUNCTION_NAMES",
    "FunctionSpec",
    "NamedConstant",
    "Step",
    "Program",
    "function_spec",
    "lower",
    "program",
    "operation_counts",
    "STATUS_OK",
    "STATUS_OUTSIDE_WORKSPACE",
    "STATUS_SINGULAR",
    "STATUS_INVALID_INPUT",
    "STATUS_OVERFLOW",
    "STATUS_NOT_CONVERGED",
    "STATUS_NAMES",
    "ORTHOGLIDE_STATUS_NAMES",
    "NEAR_SINGULAR",
    "L_RANGE",
    "ZeroIfBelow",
    "ZeroIfBelowRoot",
]

#: Return codes: bit flags, OR-ed over the checks and, in batch functions, over the samples.
#: A code of 0 guarantees that every output is finite.
STATUS_OK = 0
#: A square root of a negative number was needed: the point is outside the workspace (no real
#: inverse or direct kinematics).  The outputs that depend on it are NaN.
STATUS_OUTSIDE_WORKSPACE = 1
#: A denominator is zero, or one that measures a singularity is near zero: a serial
#: singularity, ``|x_i - rho_i| < NEAR_SINGULAR * l`` (a leg orthogonal to its axis), or a
#: parallel one, ``|det V| < NEAR_SINGULAR * l**3`` (det A = 8 det V; the legs coplanar).  The
#: DKP's denominator (zero when two joints are) is tested for an exact zero only.  A failed
#: denominator is taken as zero: the outputs that depend on it are +-inf or NaN.
STATUS_SINGULAR = 2
#: An input or a parameter is NaN or infinite, or the leg length ``l`` is outside
#: :data:`L_RANGE` (not positive, or so large or small that l**6 and its reciprocal are not
#: doubles).  This code is returned alone (the other checks mean nothing then); the outputs
#: are what IEEE arithmetic makes of the inputs.
STATUS_INVALID_INPUT = 4
#: The inputs are valid and every check passed, but an output is +-inf or NaN: a value
#: exceeded the range of doubles (inputs far beyond the robot's, e.g. rates of 1e160 mm/s).
#: Returned alone.
STATUS_OVERFLOW = 8
#: A Newton iteration of a mechanism's ``ikp_newton``/``dkp_newton`` (the generated code of any
#: :class:`~orthoglide_cas.mechanism.Mechanism`, :mod:`orthoglide_cas.codegen._mechanism`) did
#: not meet its relative tolerance within its fixed number of iterations, or a step was not
#: finite; the outputs are the last iterate.  The Orthoglide's closed forms never set it.
STATUS_NOT_CONVERGED = 16
#: The flags of the Orthoglide's generated code (its closed forms iterate nothing).
ORTHOGLIDE_STATUS_NAMES: dict[int, str] = {
    STATUS_OK: "OK", STATUS_OUTSIDE_WORKSPACE: "OUTSIDE_WORKSPACE", STATUS_SINGULAR: "SINGULAR",
    STATUS_INVALID_INPUT: "INVALID_INPUT", STATUS_OVERFLOW: "OVERFLOW"}
#: flag -> the name the generated code gives it (``ORTHOGLIDE_<name>`` in C, ``<MECH>_<name>``
#: for another mechanism): the Orthoglide's five and ``NOT_CONVERGED`` (mechanisms' Newton).
STATUS_NAMES: dict[int, str] = {**ORTHOGLIDE_STATUS_NAMES, STATUS_NOT_CONVERGED: "NOT_CONVERGED"}

#: Relative near-singular threshold: a denominator ``d`` that measures a singularity, of degree
#: ``n`` in the lengths (1 for a leg term ``x_i - rho_i``, 3 for ``det V``), is taken as zero
#: when ``|d| < NEAR_SINGULAR * l**n``.  It is the library's
#: :data:`orthoglide_cas.path.trajectory.SINGULAR_TOLERANCE`: the legs have length ``l``, so
#: ``|det V| / l**3`` is the relative det(A) and ``|x_i - rho_i| / l`` the serial measure below
#: which ``joint_motion`` and the accuracy maps refuse a sample; the generated code refuses what
#: the library refuses.  At the threshold, Eq. 15 amplifies the joint errors about 1e9 times.
NEAR_SINGULAR = SINGULAR_TOLERANCE

#: The leg lengths the generated code accepts (in any unit): outside, products of up to six
#: lengths (the batch inversion's) or their reciprocals leave the range of doubles and the
#: outputs lose all accuracy without becoming infinite (measured: every function is accurate
#: to 1e-14 for l = 10**k, |k| <= 50, with inputs scaled by l).  Other l give INVALID_INPUT.
L_RANGE = (1e-30, 1e30)


class ZeroIfBelow(sp.Function):
    """``ZeroIfBelow(d, tol)``: 0 where ``|d| < tol``, else ``d`` (NaN stays NaN).

    The guard a generated denominator passes through before its reciprocal is taken; printed
    as a comparison and a select by every target.

    Examples
    --------
    >>> d, tol = sp.symbols("d tol", real=True)
    >>> ZeroIfBelow(d, tol).pairs()
    (d, ((d, tol),))
    """

    nargs = 2

    def pairs(self):
        """(the value, ((the denominator tested, its threshold),)): here the same ``d``."""
        return self.args[0], (tuple(self.args),)


class ZeroIfBelowRoot(ZeroIfBelow):
    """:class:`ZeroIfBelow` of a square root (``d >= 0``, or NaN): printed without ``abs``.

    Examples
    --------
    >>> d, tol = sp.symbols("d tol", real=True)
    >>> isinstance(ZeroIfBelowRoot(d, tol), ZeroIfBelow)
    True
    """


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
class NamedConstant:
    """A constant of the generated code that is not a rational number: an algebraic
    parameter of a mechanism (:class:`~orthoglide_cas.mechanism.RealAlgebraic`) built in with
    ``params="fixed"``.

    The expressions keep its ``symbol``; the printers print ``name`` for it and define it
    once (a C ``static const double``, a Python module constant, a local of each Octave
    function) as ``value``, the double nearest to the exact number, with ``comment`` (what
    the exact number is) beside it.

    Examples
    --------
    >>> h = sp.Symbol("h", real=True)
    >>> NamedConstant(h, "H", 1.4142135623730951, "the root of u**2 - 2 in [1, 2]").name
    'H'
    """

    symbol: sp.Symbol
    name: str
    value: float
    comment: str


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
    #: The leg length: the symbol ``l`` (``params="args"``) or the exact constant.
    length: sp.Expr = L
    #: Names of the stages and outputs whose denominators belong to a formula (the DKP's
    #: ``M``, zero only when two joints are), not to a singularity: they are tested for an
    #: exact zero, without the :data:`NEAR_SINGULAR` threshold (the DKP is accurate near them).
    formula_parts: tuple[str, ...] = ()
    #: (denominator stage symbol, threshold stage symbol): a reciprocal of such a stage is
    #: guarded by :class:`ZeroIfBelow` with that threshold (a mechanism's relative
    #: ``NEAR_SINGULAR`` times the Hadamard bound of its determinant) instead of the
    #: Orthoglide's ``NEAR_SINGULAR * l**n`` of the denominator's degree in the lengths.
    thresholds: tuple[tuple[sp.Symbol, sp.Symbol], ...] = ()
    #: The :class:`NamedConstant` symbols the stages and results use (a mechanism's algebraic
    #: parameters with ``params="fixed"``): neither inputs nor arguments.
    named_constants: tuple[NamedConstant, ...] = ()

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
    from orthoglide_cas.kinematics import parse_mode

    mode = parse_mode(mode)
    if assembly not in (-1, 1):
        raise InputError(f"assembly mode must be -1 or +1, got {assembly!r}")
    if params == "fixed":
        length = _exact(l, "l")
        if length <= 0:
            raise InputError(f"the leg length l must be positive, got {l!r}")
        if not sp.Rational(str(L_RANGE[0])) <= length <= sp.Rational(str(L_RANGE[1])):
            raise InputError(f"the leg length l must be in [{L_RANGE[0]:g}, {L_RANGE[1]:g}] for "
                             f"the generated code, got {l!r}")
        if k is None or len(k) != 3:
            raise InputError(f"k must be three numbers, got {k!r}")
        ks = tuple(_exact(v, f"k{i + 1}") for i, v in enumerate(k))
        return params, length, ks, mode, assembly
    return params, None, None, mode, assembly


def function_spec(name: str, params: str = "args", l=LEG_LENGTH, k=tuple(PAPER_K),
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

    Returns
    -------
    FunctionSpec
        Its inputs, parameters, stages and result expressions (exact sympy).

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

    def pack(summary, inputs, outputs, stages, results, sources, extra=(), formula=()):
        stages, results = _inline_ikp(stages, results)
        used = set().union(*(sp.sympify(e).free_symbols for _, e in stages),
                           *(sp.sympify(e).free_symbols for e in results))
        par = tuple(s for s in (L, *_K) if s in used) if params == "args" else ()
        return FunctionSpec(name, summary, tuple(inputs), par, tuple(outputs), tuple(stages),
                            tuple(results), tuple(sources), tuple(settings + list(extra)),
                            L if length is None else length, tuple(formula))

    if name == "ikp":
        return pack("inverse kinematics rho = IKP(X)", X_SYMBOLS, ("rho1", "rho2", "rho3"),
                    (), tuple(e for _, e in rho_stage), (ikp_src,), [("mode", ms)])
    if name == "dkp":
        exprs = ex.dkp_expressions(assembly, length)
        return pack("direct kinematics X = DKP(rho)", RHO_SYMBOLS, ("x", "y", "z"), (), exprs,
                    (f"expressions.dkp_expressions(assembly={assembly})",),
                    [("assembly", str(assembly))], formula=("x", "y", "z"))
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
                    [("assembly", str(assembly))], formula=("x", "y", "z"))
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
    ``denominator``, ``guard`` (a denominator through :class:`ZeroIfBelow`), ``reciprocal``,
    ``base`` (a power's base computed once)."""

    symbol: sp.Symbol
    expr: sp.Expr
    kind: str


@dataclass(frozen=True)
class Program:
    """A lowered function: ``steps`` in order, then ``outputs`` (expressions of the steps)."""

    spec: FunctionSpec
    steps: tuple[Step, ...]
    outputs: tuple[sp.Expr, ...]
    #: (symbol, status flag): radicands (``STATUS_OUTSIDE_WORKSPACE`` where negative) and
    #: guarded denominators (``STATUS_SINGULAR`` where the guard made them zero).
    checks: tuple[tuple[sp.Symbol, int], ...] = field(default=())
    #: (symbol, expression in the parameters): the near-singular thresholds ``tol<n>`` =
    #: ``NEAR_SINGULAR * l**n``, computed once per call, before any step.
    constants: tuple[tuple[sp.Symbol, sp.Expr], ...] = field(default=())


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


@lru_cache(maxsize=128)
def program(name: str, params: str = "args", l=LEG_LENGTH, k=tuple(PAPER_K), mode=(1, 1, 1),
            assembly: int = -1) -> Program:
    """:func:`lower` of :func:`function_spec`, cached.

    Parameters
    ----------
    name, params, l, k, mode, assembly
        As in :func:`function_spec` (``k`` a tuple or None, ``mode`` a sign tuple: the cache
        needs hashable arguments).

    Returns
    -------
    Program
        The lowered function.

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
    >>> operation_counts(program("ikp", "fixed"))
    {'mul': 3, 'add': 8, 'div': 0, 'sqrt': 3}
    """
    acc = {"mul": 0, "add": 0, "div": 0, "sqrt": 0}
    for s in prog.steps:
        _count(s.expr, acc)
    for e in prog.outputs:
        _count(e, acc)
    return acc
