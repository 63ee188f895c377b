"""What a generated function is, for every target language: the status codes, the guards, a
:class:`FunctionSpec` (inputs, parameters, stages, outputs: exact sympy) and the
:class:`Program` it is lowered to (a straight-line sequence of named :class:`Step`).

The Orthoglide's specs are built in :mod:`._functions`, a mechanism's in :mod:`._mechanism`;
:mod:`._lowering` turns a spec into a program; the printers (:mod:`._c`, :mod:`._python`,
:mod:`._octave`) print programs.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import sympy as sp

from orthoglide_cas.mechanisms.orthoglide import L
from orthoglide_cas.path.trajectory import SINGULAR_TOLERANCE

__all__ = [
    "FunctionSpec",
    "NamedConstant",
    "Step",
    "Program",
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
        >>> from orthoglide_cas.codegen import function_spec
        >>> function_spec("ikp", params="fixed").composed()[0]
        x + sqrt(-y**2 - z**2 + 96100)
        """
        out = list(self.results)
        for sym, expr in reversed(self.stages):
            out = [e.subs(sym, expr) for e in out]
        return tuple(out)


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
