"""Generated code for any :class:`~orthoglide_cas.mechanism.Mechanism` (not the Orthoglide).

The functions (:data:`MECHANISM_FUNCTION_NAMES`) are built from the mechanism's exact
polynomials -- constraints ``F(ρ, X, p)``, relations ``R(X, p)``, their Jacobians ``A =
∂F/∂X``, ``B = ∂F/∂ρ`` and ``A_square = ∂(F, R)/∂X`` -- and lowered and printed by the same
machinery as the Orthoglide's (:func:`~orthoglide_cas.codegen.lower`, the printers of
:mod:`._c`, :mod:`._python`, :mod:`._octave`):

* ``constraints``: ``F`` and ``R`` at (X, ρ);
* ``det_a``, ``det_b``: det A_square and det B at (X, ρ) (their value: no threshold);
* ``ikp_newton``: ρ from X and an initial guess ρ0 by Newton on ``F(ρ, X) = 0``;
  ``dkp_newton``: X from ρ and a guess X0 on ``(F, R)(ρ, X) = 0`` (:mod:`._newton`);
* ``dx_drho``: dX/dρ = −A_square⁻¹ [B; 0] at (X, ρ), row-major ``j_ik = ∂X_i/∂ρ_k``;
* ``joint_velocities``: ρ̇ = −B⁻¹ A Ẋ at (X, ρ, Ẋ); ``joint_accelerations``:
  ρ̈ = −B⁻¹ (A Ẍ + q̇ᵀ ∇²F q̇), ``q = (X, ρ)``, at (X, ρ, Ẋ, ρ̇, Ẍ);
* ``projection``: Eq. 15 at (X, ρ, Ẋ, Ẍ), ρ̇ and ρ̈ from the rate formulas, ``e_j = k1 + k2
  ρ̇_j + k3 ρ̈_j``, ``ΔX_i = sqrt(Σ_j (∂X_i/∂ρ_j)² e_j²)`` (as
  :func:`orthoglide_cas.errors.project_rss`).

**Linear solves** are symbolic: ``M⁻¹ v = adj(M) v / det M``, the adjugate and determinant
expanded exactly, then shared by :func:`sympy.cse`.  That is exact and cheap for the small
systems of these robots; above :data:`MAX_DIMENSION` unknowns the expressions grow
factorially and :class:`~orthoglide_cas.exceptions.InputError` refuses the mechanism.

**Singularity**: every determinant the code divides by passes through a guard before its
reciprocal, zero when ``|det M| < NEAR_SINGULAR · Π_i ‖M_i‖`` -- relative to Hadamard's bound
(the product of the rows' Euclidean norms), so scale-free and ``≤ 1`` -- and the status is
SINGULAR, the outputs ±inf or NaN.

**Parameters**: ``params="fixed"`` builds the mechanism's exact parameter values (and the
error constants ``k``) into the code; ``params="args"`` makes them leading arguments, in the
order of :attr:`~orthoglide_cas.mechanism.Mechanism.params` (then ``k1, k2, k3``), each checked
finite.

**Names**: files ``<prefix>.c``/``.h``/``.py`` and ``<prefix>_<function>.m``, C symbols
``<prefix>_<function>``, macros ``<PREFIX>_OK`` ..., where the prefix is the mechanism's name
made a C identifier (:func:`c_identifier`); arguments are the mechanism's variable names and
:attr:`~orthoglide_cas.mechanism.Mechanism.rate_symbols` (``x_dot``, ``x_ddot``,
``rho1_dot``).  A variable named like a temporary of the generated code (``t0``, ``inv1``,
``status``, a C or Octave keyword ...) is refused (:func:`check_names`).

Examples
--------
>>> from orthoglide_cas.mechanisms import LINEAR_DELTA
>>> [p.spec.name for p in mechanism_programs(LINEAR_DELTA, ["det_b", "ikp_newton"])]
['det_b', 'ikp_newton']
>>> c_identifier("slider-crank 2")
'slider_crank_2'
"""

from __future__ import annotations

import keyword
import re
import textwrap
from functools import lru_cache

import sympy as sp

from ..exceptions import InputError
from ..expressions import K_SYMBOLS
from ..mechanism import Mechanism
from ..paper import K as PAPER_K
from ._common import Style, select_functions
from ._functions import (
    NEAR_SINGULAR,
    STATUS_INVALID_INPUT,
    STATUS_NAMES,
    STATUS_NOT_CONVERGED,
    STATUS_OK,
    STATUS_OVERFLOW,
    STATUS_SINGULAR,
    FunctionSpec,
    Program,
    _exact,
    lower,
)
from ._newton import NEWTON_MAX_ITERATIONS, NEWTON_RTOL, NewtonProgram

__all__ = ["MECHANISM_FUNCTION_NAMES", "MAX_DIMENSION", "c_identifier", "check_names",
           "mechanism_names", "mechanism_programs", "mechanism_style", "mechanism_status_text"]

#: The functions generated for a mechanism, in the order they are generated.
MECHANISM_FUNCTION_NAMES: tuple[str, ...] = (
    "constraints",
    "det_a",
    "det_b",
    "ikp_newton",
    "dkp_newton",
    "dx_drho",
    "joint_velocities",
    "joint_accelerations",
    "projection",
)

#: The largest number of joints or pose variables the symbolic (adjugate) solves accept.
MAX_DIMENSION = 4

_C_KEYWORDS = frozenset(
    "auto break case char const continue default do double else enum extern float for goto "
    "if inline int long register restrict return short signed sizeof static struct switch "
    "typedef union unsigned void volatile while _Bool _Complex _Imaginary".split())
#: Names of the generated code (C locals and math functions, Python helpers and builtins
#: used, Octave functions used and keywords) that a mechanism's variable must not take.
_RESERVED = frozenset(
    "n m i j i0 it bad bad_params status converged scale scale0 size pass valid shape sz "
    "active singular failed done numpy float bool range sqrt fabs fmax DBL_MAX NAN "
    "abs max min any zeros true false isfinite bitor uint8 int8 NaN Inf nan inf end function "
    "endfunction endfor endif for while if else elseif break return "
    "deta detb tola tolb hada hadb".split()) | _C_KEYWORDS
#: The generated temporaries: CSE ``t``, roots ``rad``/``sq``, denominators ``den``/``dg``,
#: reciprocals ``inv``/``rinv``/``pr``, bases ``b``, hoisted ``g``, Newton ``delta``,
#: thresholds ``tol``, Eq. 15's sums ``rss``, and the C output locals/arguments ``o_``/``out_``.
_TEMPORARY = re.compile(r"(t|rad|sq|den|dg|inv|rinv|pr|b|g|delta|tol|rss)[0-9]+|o_.*|out_.*|_.*")


def c_identifier(name: str) -> str:
    """``name`` as a C identifier: other characters become ``_``, lower case, a leading digit
    gets ``m_``.

    Examples
    --------
    >>> c_identifier("linear_delta"), c_identifier("3-RPR"), c_identifier("Bi Glide")
    ('linear_delta', 'm_3_rpr', 'bi_glide')
    """
    out = re.sub(r"[^0-9a-z_]+", "_", name.strip().lower()).strip("_") or "mechanism"
    if out[0].isdigit():
        out = "m_" + out
    if out in _C_KEYWORDS:
        out += "_"
    return out


def _output_names(mech: Mechanism) -> set[str]:
    joints = [s.name for s in mech.joints]
    pose = [s.name for s in mech.pose]
    k, m, r = len(joints), len(pose), len(mech.relations)
    names = {f"f{i + 1}" for i in range(k)} | {f"r{i + 1}" for i in range(r)}
    names |= {"det_a", "det_b"} | {f"j{i + 1}{j + 1}" for i in range(m) for j in range(k)}
    names |= {f"{j}_ddot" for j in joints} | {f"d{p}" for p in pose}
    names |= {f"e{i + 1}" for i in range(k)}
    return names


def check_names(mech: Mechanism, params: str = "fixed") -> None:
    """Refuse a mechanism whose variable or parameter names the generated code uses itself.

    Raises
    ------
    InputError
        Naming the variable and why.

    Examples
    --------
    >>> from orthoglide_cas.mechanism import Mechanism
    >>> m = Mechanism(name="m", joints=["t0"], pose=["x"], constraints=["x - t0"],
    ...               home={"x": 0, "t0": 0})
    >>> check_names(m)
    Traceback (most recent call last):
    ...
    orthoglide_cas.exceptions.InputError: codegen: the variable name 't0' of m is a name of
    the generated code (a temporary, a keyword or a function it uses); rename it
    """
    names = [s.name for s in (*mech.joints, *mech.pose)]
    if params == "args":
        names += list(mech.params)
    outputs = _output_names(mech) | {k.name for k in K_SYMBOLS}
    for name in names:
        if name in _RESERVED or _TEMPORARY.fullmatch(name) or keyword.iskeyword(name):
            raise InputError(f"codegen: the variable name {name!r} of {mech.name} is a name of "
                             "the generated code (a temporary, a keyword or a function it "
                             "uses); rename it")
        if name in outputs:
            raise InputError(f"codegen: the variable name {name!r} of {mech.name} is the name "
                             "of an output of the generated code; rename it")
    dims = {"joints": len(mech.joints), "pose variables": len(mech.pose)}
    for what, n in dims.items():
        if n > MAX_DIMENSION:
            raise InputError(f"codegen: {mech.name} has {n} {what}; the generated linear "
                             f"solves are symbolic (adjugate) and accept at most "
                             f"{MAX_DIMENSION}")


_TAU = f"{NEAR_SINGULAR:g}".replace("e-0", "e-")


def mechanism_status_text(per_sample: bool) -> str:
    """The documentation of the status codes of a mechanism's generated code, for a banner.

    Examples
    --------
    >>> mechanism_status_text(True).split(";")[0]
    'Status (bit flags): 0 = OK (every output is finite)'
    """
    tail = ("The status is returned per sample." if per_sample
            else "Batch functions return the OR of the codes of all samples.")
    return (
        f"Status (bit flags): {STATUS_OK} = OK (every output is finite); "
        f"{STATUS_SINGULAR} = SINGULAR (a determinant divided by, det B or det A_square, is "
        f"near zero: |det M| < {_TAU} times the product of the norms of the rows of M, "
        "Hadamard's bound; the outputs that depend on it are +-inf or NaN; in a Newton "
        "iteration, at the iterate returned); "
        f"{STATUS_INVALID_INPUT} = INVALID_INPUT (an input or a parameter is NaN or "
        "infinite; returned alone); "
        f"{STATUS_OVERFLOW} = OVERFLOW (valid inputs and every check passed, but an output is "
        "not finite; returned alone); "
        f"{STATUS_NOT_CONVERGED} = NOT_CONVERGED (a Newton iteration did not reach its "
        f"relative tolerance {NEWTON_RTOL:g} within {NEWTON_MAX_ITERATIONS} iterations, or a "
        f"step was not finite; the outputs are the last iterate).  {tail}"
    )


def mechanism_style(mech: Mechanism, prefix: str) -> Style:
    """The :class:`~._common.Style` of a mechanism's generated code.

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import LINEAR_DELTA
    >>> mechanism_style(LINEAR_DELTA, "linear_delta").macro
    'LINEAR_DELTA'
    """
    shown = ", ".join(f"{k} = {v}" for k, v in mech.params.items()) or "none"
    inputs = textwrap.shorten(
        f"Inputs: the exact polynomials of the mechanism {mech.name!r} (joints "
        f"{', '.join(s.name for s in mech.joints)}; pose {', '.join(s.name for s in mech.pose)};"
        f" parameters {shown}; structure sha256 {mech.structure_key[:16]}), "
        "orthoglide_cas.mechanism.Mechanism;", 2000)
    return Style(macro=prefix.upper(), statuses=tuple(STATUS_NAMES.items()),
                 regenerate="Do not edit: regenerate with `orthoglide-cas export --robot ...`.",
                 inputs=inputs,
                 units="Units: those of the mechanism's variables, time in s (rates per s, "
                       "per s^2); errors in the units of the k's.",
                 status=mechanism_status_text)


# ----------------------------------------------------------------------------------------
# the exact expressions


class _System:
    """The mechanism's polynomials and Jacobians, parameters substituted or symbolic."""

    def __init__(self, mech: Mechanism, fixed: bool):
        sub = mech.param_values if fixed else {}
        self.mech = mech
        self.F = [sp.expand(e.xreplace(sub)) for e in mech.constraints]
        self.R = [sp.expand(e.xreplace(sub)) for e in mech.relations]
        self.joints, self.pose = tuple(mech.joints), tuple(mech.pose)
        self.A = sp.Matrix(self.F).jacobian(self.pose)
        self.B = sp.Matrix(self.F).jacobian(self.joints)
        self.A_square = sp.Matrix([*self.F, *self.R]).jacobian(self.pose)
        self.params = () if fixed else mech.param_symbols
        rs = mech.rate_symbols
        self.Xd, self.Xdd, self.rhod = rs["pose_dot"], rs["pose_ddot"], rs["joints_dot"]
        self.rhodd = tuple(sp.Symbol(f"{s.name}_ddot", real=True) for s in self.joints)

    def second_order(self, rhod) -> list[sp.Expr]:
        """``q̇ᵀ ∇²F_i q̇`` with ``q = (X, ρ)``, ``q̇ = (Ẋ, rhod)``."""
        q = sp.Matrix([*self.pose, *self.joints])
        qd = sp.Matrix([*self.Xd, *rhod])
        return [sp.expand((qd.T * sp.hessian(f, q) * qd)[0, 0]) for f in self.F]


def _factored(det: sp.Expr) -> sp.Expr:
    """``det`` factored when it splits (det B of a mechanism whose legs each move one joint is
    a product of leg terms): then it is exactly zero in floating point where a factor is, and
    a vanishing row of the matrix (which Hadamard's bound does not see, the measure being
    invariant to the rows' scales) still gives SINGULAR."""
    factored = sp.factor(det)
    _, factors = factored.as_coeff_mul()
    return factored if sum(1 for f in factors if f.free_symbols) >= 2 else det


def _guarded_inverse(M: sp.Matrix, tag: str):
    """Stages and threshold of ``M⁻¹ = adj(M) / det M``: ``(stages, thresholds, adj, inv)``,
    ``inv`` the reciprocal of the guarded determinant (``det{tag}**-1``)."""
    det = sp.Symbol(f"det{tag}", real=True)
    tol = sp.Symbol(f"tol{tag}", real=True)
    # the square of Hadamard's bound, a named stage (sympy would make sqrt(e**2) Abs(e)),
    # non-negative: its square root needs no check
    had = sp.Symbol(f"had{tag}", nonnegative=True)
    hadamard = sp.Mul(*(sp.Add(*(e**2 for e in M.row(i))) for i in range(M.rows)))
    stages = ((det, _factored(sp.expand(M.det(method="berkowitz")))), (had, hadamard),
              (tol, sp.Rational(str(NEAR_SINGULAR)) * sp.sqrt(had)))
    adj = M.adjugate(method="berkowitz").applyfunc(sp.expand)
    return stages, ((det, tol),), adj, det**-1


def _k_values(params: str, k):
    if params == "args":
        return K_SYMBOLS
    if k is None or isinstance(k, str) or len(tuple(k)) != 3:
        raise InputError(f"k must be three numbers, got {k!r:.60}")
    return tuple(_exact(v, f"k{i + 1}") for i, v in enumerate(k))


def _spec(sys_: _System, name, summary, inputs, outputs, stages, results, sources, settings,
          thresholds=()) -> FunctionSpec:
    used = set().union(*(sp.sympify(e).free_symbols for _, e in stages),
                       *(sp.sympify(e).free_symbols for e in results))
    params = tuple(p for p in (*sys_.params, *K_SYMBOLS) if p in used
                   and p not in inputs)
    return FunctionSpec(name, summary, tuple(inputs), params, tuple(outputs), tuple(stages),
                        tuple(results), tuple(sources), tuple(settings), sp.Integer(1), (),
                        tuple(thresholds))


def _rates(sys_: _System, accel: bool, rhod_inputs: bool):
    """Stages giving ρ̇ (``rhod`` symbols) and, with ``accel``, ρ̈ (``rhodd``) at (X, ρ, Ẋ[,
    Ẍ]); ρ̇ from the velocity formula unless ``rhod_inputs`` (then ρ̇ is an input)."""
    stages, thr, adj, inv = _guarded_inverse(sys_.B, "b")
    stages = list(stages)
    if not rhod_inputs:
        vel = -(adj * (sys_.A * sp.Matrix(sys_.Xd)))
        stages += [(s, sp.expand(e) * inv) for s, e in zip(sys_.rhod, vel, strict=True)]
    if accel:
        rhs = sys_.A * sp.Matrix(sys_.Xdd) + sp.Matrix(sys_.second_order(sys_.rhod))
        acc = -(adj * rhs)
        stages += [(s, sp.expand(e) * inv) for s, e in zip(sys_.rhodd, acc, strict=True)]
    return stages, thr


def _jacobian(sys_: _System):
    """Stages ``j_ik = (dX/dρ)_ik`` and their names."""
    stages, thr, adj, inv = _guarded_inverse(sys_.A_square, "a")
    b_full = sys_.B.col_join(sp.zeros(len(sys_.R), len(sys_.joints)))
    num = -(adj * b_full)
    m, k = len(sys_.pose), len(sys_.joints)
    names = [sp.Symbol(f"j{i + 1}{j + 1}", real=True) for i in range(m) for j in range(k)]
    stages = list(stages) + [(names[i * k + j], sp.expand(num[i, j]) * inv)
                             for i in range(m) for j in range(k)]
    return stages, thr, names


def _newton(sys_: _System, name: str, settings) -> NewtonProgram:
    if name == "ikp_newton":
        given, unknowns, G, J, tag = sys_.pose, sys_.joints, sys_.F, sys_.B, "b"
        summary = ("inverse kinematics rho from X by Newton on F(rho, X) = 0 from the guess "
                   "rho0 (the joint inputs)")
        src = "Newton on the constraints F, B = dF/drho"
    else:
        given, unknowns, G, J, tag = (sys_.joints, sys_.pose, [*sys_.F, *sys_.R],
                                      sys_.A_square, "a")
        summary = ("direct kinematics X from rho by Newton on (F, R)(rho, X) = 0 from the "
                   "guess X0 (the pose inputs)")
        src = "Newton on the constraints and relations (F, R), A_square = d(F, R)/dX"
    stages, thr, adj, inv = _guarded_inverse(J, tag)
    step = adj * sp.Matrix(G)
    results = [sp.expand(e) * inv for e in step]
    inputs = (*given, *unknowns)
    settings = [*settings, ("newton", f"at most {NEWTON_MAX_ITERATIONS} iterations, "
                            f"relative tolerance {NEWTON_RTOL:g}")]
    body_spec = _spec(sys_, name, summary, inputs, [f"delta{i}" for i in range(len(unknowns))],
                      stages, results, (src,), settings, thr)
    body = lower(body_spec)
    spec = FunctionSpec(name, summary, inputs, body_spec.params,
                        tuple(u.name for u in unknowns), (), (), (src,), tuple(settings),
                        sp.Integer(1))
    return NewtonProgram(spec, body, tuple(given), tuple(unknowns))


def _build(sys_: _System, name: str, params: str, ks) -> FunctionSpec | NewtonProgram:
    mech = sys_.mech
    settings = [("params", params), ("mechanism", mech.name)]
    if params == "fixed":
        settings += [(f"param {k}", str(v)) for k, v in mech.params.items()]
    X, rho = sys_.pose, sys_.joints
    if name in ("ikp_newton", "dkp_newton"):
        return _newton(sys_, name, settings)
    if name == "constraints":
        outs = [f"f{i + 1}" for i in range(len(sys_.F))] + [f"r{i + 1}"
                                                             for i in range(len(sys_.R))]
        return _spec(sys_, name, "constraint and relation residuals F(rho, X), R(X)",
                     (*X, *rho), outs, (), [*sys_.F, *sys_.R],
                     ("Mechanism.constraints", "Mechanism.relations"), settings)
    if name in ("det_a", "det_b"):
        M = sys_.A_square if name == "det_a" else sys_.B
        what = "det A_square = det d(F, R)/dX" if name == "det_a" else "det B = det dF/drho"
        return _spec(sys_, name, f"{what} at (X, rho), its value (no threshold)", (*X, *rho),
                     [name], (), [sp.expand(M.det(method="berkowitz"))],
                     (f"Mechanism.{name[:3]}_{name[4].upper()}",), settings)
    if name == "dx_drho":
        stages, thr, names = _jacobian(sys_)
        return _spec(sys_, name, "dX/drho = -inv(A_square) [B; 0] at (X, rho), row-major "
                     "j_ik = dX_i/drho_k", (*X, *rho), [s.name for s in names], stages[:-len(
                         names)], [e for _, e in stages[-len(names):]],
                     ("Mechanism.A_square, Mechanism.B (adjugate / det)",), settings, thr)
    if name == "joint_velocities":
        stages, thr = _rates(sys_, accel=False, rhod_inputs=False)
        k = len(rho)
        return _spec(sys_, name, "joint velocities rhod = -inv(B) A Xd at (X, rho, Xd)",
                     (*X, *rho, *sys_.Xd), [s.name for s in sys_.rhod], stages[:-k],
                     [e for _, e in stages[-k:]], ("Mechanism.A, Mechanism.B (adjugate / det)",),
                     settings, thr)
    if name == "joint_accelerations":
        stages, thr = _rates(sys_, accel=True, rhod_inputs=True)
        k = len(rho)
        return _spec(sys_, name, "joint accelerations rhodd = -inv(B) (A Xdd + qd' H(F) qd) at "
                     "(X, rho, Xd, rhod, Xdd), q = (X, rho)",
                     (*X, *rho, *sys_.Xd, *sys_.rhod, *sys_.Xdd), [s.name for s in sys_.rhodd],
                     stages[:-k], [e for _, e in stages[-k:]],
                     ("Mechanism.A, Mechanism.B and the Hessians of F (adjugate / det)",),
                     settings, thr)
    assert name == "projection"
    stages, thr = _rates(sys_, accel=True, rhod_inputs=False)
    jstages, jthr, jnames = _jacobian(sys_)
    k1, k2, k3 = ks
    errs = [sp.Symbol(f"e{i + 1}", real=True) for i in range(len(rho))]
    estages = [(e, k1 + k2 * sys_.rhod[i] + k3 * sys_.rhodd[i]) for i, e in enumerate(errs)]
    k = len(rho)
    # the sums of squares as named non-negative stages (sympy would make sqrt(a**2) Abs(a))
    sums = [sp.Symbol(f"rss{i}", nonnegative=True) for i in range(len(X))]
    estages += [(q, sp.Add(*(jnames[i * k + j] ** 2 * errs[j] ** 2 for j in range(k))))
                for i, q in enumerate(sums)]
    results = [sp.sqrt(q) for q in sums]
    if params == "fixed":
        settings = [*settings, ("k", ", ".join(str(v) for v in ks))]
    return _spec(sys_, name, "Eq. 15 error projection dX_i = sqrt(sum_k (dX_i/drho_k)^2 e_k^2) "
                 "at (X, rho, Xd, Xdd): rhod, rhodd from the rate formulas, e_k = k1 + k2 rhod_k "
                 "+ k3 rhodd_k", (*X, *rho, *sys_.Xd, *sys_.Xdd), [f"d{s.name}" for s in X],
                 [*stages, *jstages, *estages], results,
                 ("Mechanism rate formulas", "dX/drho (adjugate / det)", "Eq. 12, Eq. 15"),
                 settings, (*thr, *jthr))


def mechanism_names(functions) -> list[str]:
    """The requested functions of a mechanism, in :data:`MECHANISM_FUNCTION_NAMES` order.

    Examples
    --------
    >>> mechanism_names("projection,det_a")
    ['det_a', 'projection']
    """
    return select_functions(functions, MECHANISM_FUNCTION_NAMES, " for a mechanism")


@lru_cache(maxsize=64)
def _program(mech: Mechanism, name: str, params: str, ks) -> Program | NewtonProgram:
    sys_ = _System(mech, params == "fixed")
    built = _build(sys_, name, params, ks)
    if isinstance(built, NewtonProgram):
        return built
    return lower(built)


def mechanism_programs(mech: Mechanism, functions=None, params: str = "fixed",
                       k=tuple(PAPER_K)) -> list[Program | NewtonProgram]:
    """The lowered programs of a mechanism's requested functions.

    Parameters
    ----------
    mech : Mechanism
    functions : list of str, comma-separated str, or None (all of
        :data:`MECHANISM_FUNCTION_NAMES`)
    params : {"fixed", "args"}
        The mechanism's parameters (and k) built in exactly, or leading arguments.
    k : three numbers
        The error constants of ``projection`` with ``params="fixed"`` (exact; default Eq. 13).

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import LINEAR_DELTA
    >>> prog = mechanism_programs(LINEAR_DELTA, ["ikp_newton"], params="args")[0]
    >>> prog.spec.param_names, prog.spec.input_names, prog.spec.outputs
    (('l',), ('x', 'y', 'z', 'rho1', 'rho2', 'rho3'), ('rho1', 'rho2', 'rho3'))
    """
    if not isinstance(mech, Mechanism):
        raise InputError(f"robot must be a Mechanism, got {mech!r:.60}")
    if mech.algebraic_params:
        names = ", ".join(s.name for s in mech.algebraic_params)
        raise InputError(f"code export for {mech.name} is not implemented: its parameter(s) "
                         f"{names} are algebraic numbers (the expressions carry radicals)")
    if params not in ("args", "fixed"):
        raise InputError(f"params must be 'args' or 'fixed', got {params!r}")
    check_names(mech, params)
    names = mechanism_names(functions)
    ks = _k_values(params, k)
    return [_program(mech, n, params, ks) for n in names]
