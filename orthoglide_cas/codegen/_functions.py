"""The Orthoglide's exported functions, described once for every target language.

Each :class:`~._program.FunctionSpec` (:func:`function_spec`) names its inputs, parameters and
outputs and says how its outputs are computed from
:mod:`orthoglide_cas.mechanisms.orthoglide.symbolic` -- the same exact sympy expressions the
library evaluates.  :func:`~._lowering.lower` turns a spec into a :class:`~._program.Program`:
a straight-line sequence of assignments in which every square root and every division is an
explicit, named step (so that the printers can check radicands and denominators), common
subexpressions are eliminated with :func:`sympy.cse`, and only ``+``, ``-``, ``*``, integer
powers, ``sqrt`` and ``1/d`` remain; :func:`program` is both, cached.

The status codes, the guards, the spec and the program are :mod:`._program`'s, the lowering
:mod:`._lowering`'s; both are re-exported here.
"""

from __future__ import annotations

from fractions import Fraction
from functools import lru_cache

import sympy as sp

from orthoglide_cas.algebra.factor import factor_mpoly  # noqa: F401 - re-exported
from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.base.paper import LEG_LENGTH
from orthoglide_cas.base.paper import K as PAPER_K
from orthoglide_cas.codegen._lowering import (  # noqa: F401 - the private ones: re-exported
    _ELEMENTARY,
    _LENGTHS,
    _count,
    _factor_pass,
    _factor_sum,
    _flint_factor,
    _free,
    _lower,
    _Lowerer,
    _pow_mults,
    lower,
    operation_counts,
)
from orthoglide_cas.codegen._program import (
    L_RANGE,
    NEAR_SINGULAR,
    ORTHOGLIDE_STATUS_NAMES,
    STATUS_INVALID_INPUT,
    STATUS_NAMES,
    STATUS_NOT_CONVERGED,
    STATUS_OK,
    STATUS_OUTSIDE_WORKSPACE,
    STATUS_OVERFLOW,
    STATUS_SINGULAR,
    FunctionSpec,
    NamedConstant,
    Program,
    Step,
    ZeroIfBelow,
    ZeroIfBelowRoot,
)
from orthoglide_cas.mechanisms.orthoglide import RHO_SYMBOLS, X_SYMBOLS, L
from orthoglide_cas.mechanisms.orthoglide import symbolic as ex
from orthoglide_cas.path.trajectory import SINGULAR_TOLERANCE  # noqa: F401 - re-exported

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
