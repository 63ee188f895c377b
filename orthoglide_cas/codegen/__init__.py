"""Code export: C99, Python/numpy and Octave from the library's own sympy expressions.

The exported functions (:data:`FUNCTION_NAMES`) are the IKP (default working mode), the DKP
(default assembly mode), dX/dρ, the joint velocities and accelerations from (X, Ẋ, Ẍ), the
joint-error model (Eq. 12) and the Eq. 15 projection, from (X, Ẋ, Ẍ) -- the whole pipeline a
planning script needs -- and from (ρ, ρ̇, ρ̈), what a controller measures.  Each is generated from
:mod:`orthoglide_cas.mechanisms.orthoglide.symbolic`: square roots and divisions become named steps
(so the code
can report points outside the workspace and singular points), common subexpressions are
eliminated with :func:`sympy.cse`, integer powers are printed as products.

Every function returns a status code (:data:`STATUS_NAMES`): 0 when the inputs are valid,
every check passed and every output is finite; otherwise flags that say why --
OUTSIDE_WORKSPACE (a negative radicand), SINGULAR (a denominator below the relative threshold
:data:`NEAR_SINGULAR`), or alone INVALID_INPUT (a NaN or infinite input or parameter, l outside
:data:`L_RANGE`) or OVERFLOW (a value beyond the range of doubles).

Examples
--------
>>> files = generate("c", ["ikp"], params="fixed")
>>> sorted(files)
['orthoglide.c', 'orthoglide.h']
>>> "pow(" in files["orthoglide.c"], "sqrt(" in files["orthoglide.c"]
(False, True)
>>> ns = {}
>>> exec(generate("python", ["ikp"])["orthoglide.py"], ns)
>>> [float(v) for v in ns["ikp"](310, 0.0, 0.0, 0.0)[:3]]
[310.0, 310.0, 310.0]

Any other :class:`~orthoglide_cas.mechanism.Mechanism` (``robot=``) gets the functions of
:data:`MECHANISM_FUNCTION_NAMES` from its own exact polynomials (:mod:`._mechanism`): the
residuals, the determinants, Newton IKP/DKP from a guess, dX/dρ, the joint rates and Eq. 15;
legs in squared form (the 3-RPR's) add a closed ``ikp``, angle pairs make the functions take
and return φ (:mod:`._interface`), and fixed algebraic parameters are named double constants
(:mod:`._constants`).

>>> from orthoglide_cas.mechanisms import LINEAR_DELTA
>>> sorted(generate("c", ["ikp_newton"], robot=LINEAR_DELTA))
['linear_delta.c', 'linear_delta.h']
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import sympy as sp

from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.base.paper import LEG_LENGTH
from orthoglide_cas.base.paper import K as PAPER_K
from orthoglide_cas.base.version import __version__
from orthoglide_cas.codegen._build import (
    DEFAULT_CFLAGS,
    STRICT_CFLAGS,
    CFunction,
    CLibrary,
    CompilerError,
    c_compiler,
)
from orthoglide_cas.codegen._c import generate_c
from orthoglide_cas.codegen._common import ORTHOGLIDE_STYLE, select_functions
from orthoglide_cas.codegen._functions import (
    FUNCTION_NAMES,
    L_RANGE,
    NEAR_SINGULAR,
    STATUS_INVALID_INPUT,
    STATUS_NAMES,
    STATUS_NOT_CONVERGED,
    STATUS_OK,
    STATUS_OUTSIDE_WORKSPACE,
    STATUS_OVERFLOW,
    STATUS_SINGULAR,
    FunctionSpec,
    Program,
    _exact,
    function_spec,
    lower,
    operation_counts,
    program,
)
from orthoglide_cas.codegen._mechanism import (
    MAX_DIMENSION,
    MECHANISM_FUNCTION_NAMES,
    c_identifier,
    mechanism_function_names,
    mechanism_programs,
    mechanism_style,
)
from orthoglide_cas.codegen._newton import NEWTON_MAX_ITERATIONS, NEWTON_RTOL, NewtonProgram
from orthoglide_cas.codegen._octave import generate_octave
from orthoglide_cas.codegen._python import generate_python
from orthoglide_cas.codegen._schedule import (
    batch_reciprocals,
    checks_show_in_outputs,
    hoist_by_level,
    levels,
    phases,
)
from orthoglide_cas.mechanisms.orthoglide import resolve

__all__ = [
    "LANGUAGES",
    "FUNCTION_NAMES",
    "STATUS_OK",
    "STATUS_OUTSIDE_WORKSPACE",
    "STATUS_SINGULAR",
    "STATUS_INVALID_INPUT",
    "STATUS_OVERFLOW",
    "STATUS_NOT_CONVERGED",
    "STATUS_NAMES",
    "NEAR_SINGULAR",
    "L_RANGE",
    "status_names",
    "MECHANISM_FUNCTION_NAMES",
    "mechanism_function_names",
    "MAX_DIMENSION",
    "NEWTON_MAX_ITERATIONS",
    "NEWTON_RTOL",
    "NewtonProgram",
    "c_identifier",
    "FunctionSpec",
    "Program",
    "function_spec",
    "lower",
    "program",
    "programs",
    "operation_counts",
    "batch_reciprocals",
    "levels",
    "phases",
    "hoist_by_level",
    "checks_show_in_outputs",
    "generate",
    "write",
    "compile_c",
    "c_compiler",
    "CLibrary",
    "CFunction",
    "CompilerError",
    "DEFAULT_CFLAGS",
    "STRICT_CFLAGS",
]

#: Target languages of :func:`generate`.
LANGUAGES: tuple[str, ...] = ("c", "python", "octave")

_GENERATORS = {"c": generate_c, "python": generate_python, "octave": generate_octave}


def status_names(code: int) -> list[str]:
    """The names of the flags set in a status code (``["OK"]`` for 0).

    Parameters
    ----------
    code : int
        A status code returned by a generated function: a sum of distinct ``STATUS_*`` flags.

    Returns
    -------
    list of str
        The flags' names (``OUTSIDE_WORKSPACE``, ``SINGULAR``, ...), in flag order.

    Examples
    --------
    >>> status_names(0), status_names(STATUS_OUTSIDE_WORKSPACE | STATUS_SINGULAR)
    (['OK'], ['OUTSIDE_WORKSPACE', 'SINGULAR'])
    >>> status_names(STATUS_NOT_CONVERGED | STATUS_SINGULAR)
    ['SINGULAR', 'NOT_CONVERGED']
    >>> status_names(32)
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.exceptions.InputError: 32 is not a status code of the generated functions
    """
    code = int(code)
    flags = [f for f in STATUS_NAMES if f and code & f]
    if code < 0 or sum(flags) != code:
        raise InputError(f"{code} is not a status code of the generated functions")
    return [STATUS_NAMES[f] for f in flags] or [STATUS_NAMES[STATUS_OK]]


def _names(functions) -> list[str]:
    return select_functions(functions, FUNCTION_NAMES)


@dataclass(frozen=True)
class _Target:
    """What the code export does for one robot, chosen once by :func:`_route`: ``check``
    ``(og, mech, l, assembly)`` gives the target (the Orthoglide's ``l``, or the mechanism),
    ``programs`` ``(target, functions, params, k, mode, assembly)`` its lowered programs,
    ``prefix`` ``(target)`` the default prefix and ``style`` ``(target, prefix)`` the
    :class:`~orthoglide_cas.codegen._common.Style` of the files."""

    kind: str
    check: Callable
    programs: Callable
    prefix: Callable
    style: Callable


def _orthoglide_l(og, mech, l, assembly):
    """The Orthoglide's ``l`` (a given ``l`` must agree with it)."""
    if l is not None and _exact(l, "l") != _exact(og.l, "l"):
        raise InputError(f"l = {l} contradicts the robot's l = {og.l}: give one of them")
    return og.l


def _mechanism(og, mech, l, assembly):
    """The mechanism (``l`` and ``assembly`` are the Orthoglide's options)."""
    if l is not None:
        raise InputError(f"l applies to the Orthoglide; {mech.name}'s parameters are its own "
                         "(robot.with_params(...); --param NAME=VALUE on the command line)")
    if assembly != -1:
        raise InputError(f"mode and assembly apply to the Orthoglide's closed forms; "
                         f"{mech.name}'s Newton functions take an initial guess instead")
    return mech  # a mode: the closed ikp's, checked by mechanism_programs


def _orthoglide_programs(l, functions, params, k, mode, assembly) -> list:
    from orthoglide_cas.kinematics import parse_mode

    signs = parse_mode(mode)
    try:
        kk = tuple(k) if k is not None else None
        hash((l, kk))  # the lowered programs are cached on these
    except TypeError:
        raise InputError(f"l must be a number and k three numbers, got l={l!r}, k={k!r}") from None
    return [program(n, params, l, kk, signs, assembly) for n in _names(functions)]


def _mechanism_programs(mech, functions, params, k, mode, assembly) -> list:
    return mechanism_programs(mech, functions, params, k,
                              None if mode in ("+++", (1, 1, 1)) else mode)


#: The Orthoglide's closed forms (:mod:`._functions`), and any other mechanism's programs
#: (:mod:`._mechanism`).
_ORTHOGLIDE = _Target("orthoglide", _orthoglide_l, _orthoglide_programs,
                      lambda l: "orthoglide", lambda l, prefix: ORTHOGLIDE_STYLE)
_MECHANISM = _Target("mechanism", _mechanism, _mechanism_programs,
                     lambda mech: c_identifier(mech.name), mechanism_style)


def _route(robot, l, mode, assembly) -> tuple[_Target, object]:
    """The code export's one dispatch: ``(target, what)``, the Orthoglide's (``robot`` None:
    ``l`` or the prototype's; an Orthoglide, or a mechanism with its equations,
    :func:`orthoglide_cas.mechanisms.orthoglide.resolve`: its ``l``) or the mechanism's."""
    if robot is None:
        return _ORTHOGLIDE, LEG_LENGTH if l is None else l
    og, mech = resolve(robot)
    target = _ORTHOGLIDE if og is not None else _MECHANISM
    return target, target.check(og, mech, l, assembly)


def programs(functions=None, params: str = "args", l=None, k=tuple(PAPER_K), mode="+++",
             assembly: int = -1, robot=None) -> list:
    """The lowered programs of the requested functions, in :data:`FUNCTION_NAMES` order.

    Parameters
    ----------
    functions : list of str, comma-separated str, or None (all)
        For a mechanism other than the Orthoglide, names of :data:`MECHANISM_FUNCTION_NAMES`.
    params : {"args", "fixed"}
        ``"args"``: ``l`` and ``k1, k2, k3`` (a mechanism's own parameters and ``k1, k2,
        k3``) are arguments of the generated functions; ``"fixed"``: the exact constants
        ``l`` (the mechanism's parameter values) and ``k`` are built in.
    l, k : numbers, kept exact
        Used with ``params="fixed"``; ``l`` None: the robot's, by default the prototype's
        (:data:`orthoglide_cas.base.paper.LEG_LENGTH`, 310 mm); ``k`` Eq. 13 by default.
    mode : str or sign tuple
        IKP working mode wherever ρ is computed from X (default ``+++``; the Orthoglide's),
        or of a mechanism's closed ``ikp`` (one sign per joint).
    assembly : {-1, +1}
        DKP assembly mode, the sign of det(A) (default -1, the home pose's; the Orthoglide's).
    robot : Orthoglide or Mechanism, optional
        None: the Orthoglide.  A mechanism with the Orthoglide's equations (at any ``l``) is
        the Orthoglide (:func:`orthoglide_cas.mechanisms.orthoglide.resolve`); any other gets
        :class:`Program` and :class:`NewtonProgram` objects of :mod:`._mechanism`.

    Returns
    -------
    list of Program or NewtonProgram
        One per requested function, in :data:`FUNCTION_NAMES` order (a mechanism's: in the
        order of :func:`mechanism_function_names`, its Newton functions as
        :class:`NewtonProgram`).

    Examples
    --------
    >>> [p.spec.name for p in programs("projection,ikp")]
    ['ikp', 'projection']
    >>> programs("nope")
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.exceptions.InputError: unknown function(s) nope; choose from ikp, dkp, ...
    """
    target, what = _route(robot, l, mode, assembly)
    return target.programs(what, functions, params, k, mode, assembly)


def _prefix(prefix, robot, l, mode, assembly) -> tuple[str, object]:
    target, what = _route(robot, l, mode, assembly)
    if prefix is None:
        prefix = target.prefix(what)
    if not isinstance(prefix, str) or not prefix.isidentifier() or not prefix.isascii():
        raise InputError(f"prefix must be a C identifier, got {prefix!r}")
    return prefix, target.style(what, prefix)


def generate(lang: str, functions=None, params: str = "args", l=None, k=tuple(PAPER_K),
             mode="+++", assembly: int = -1, prefix: str | None = None,
             robot=None) -> dict[str, str]:
    """Generated source files as ``{file name: text}``.

    Parameters
    ----------
    lang : {"c", "python", "octave"}
        ``c``: ``{prefix}.h`` and ``{prefix}.c``, each function as a scalar and as a
        ``_batch`` structure-of-arrays function; ``python``: ``{prefix}.py`` (numpy only);
        ``octave``: ``{prefix}_{name}.m`` per function.
    functions, params, l, k, mode, assembly, robot
        As in :func:`programs`.
    prefix : str, optional
        Prefix of the C symbols and file names (a C identifier); default ``orthoglide``, or
        a mechanism's name as a C identifier (:func:`c_identifier`).

    Returns
    -------
    dict of str to str
        File name → source text.

    Examples
    --------
    >>> src = generate("octave", ["joint_errors"], params="fixed")["orthoglide_joint_errors.m"]
    >>> src.splitlines()[0][:56]
    'function [e1, e2, e3, status] = orthoglide_joint_errors('
    >>> from orthoglide_cas.mechanisms import ORTHOGLIDE
    >>> generate("c", robot=ORTHOGLIDE) == generate("c")
    True
    """
    if lang not in _GENERATORS:
        raise InputError(f"unknown language {lang!r}; choose from {', '.join(LANGUAGES)}")
    prefix, style = _prefix(prefix, robot, l, mode, assembly)
    progs = programs(functions, params, l, k, mode, assembly, robot)
    return _GENERATORS[lang](progs, prefix, __version__, sp.__version__, style)


def write(lang: str, out, **options) -> list[Path]:
    """Write :func:`generate`'s files into the folder ``out`` (created); returns their paths.

    Parameters
    ----------
    lang : {"c", "python", "octave"}
        As in :func:`generate`.
    out : str or Path
        The folder (created; existing files of the same names are overwritten).
    **options
        The other arguments of :func:`generate` (``functions``, ``params``, ``robot``, ...).

    Returns
    -------
    list of Path
        The files written, in :func:`generate`'s order.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     [p.name for p in write("python", d, functions=["ikp"])]
    ['orthoglide.py']
    """
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for name, text in generate(lang, **options).items():
        path = out / name
        path.write_text(text)
        paths.append(path)
    return paths


def compile_c(functions=None, params: str = "args", l=None, k=tuple(PAPER_K), mode="+++",
              assembly: int = -1, prefix: str | None = None,
              cflags: tuple[str, ...] = DEFAULT_CFLAGS, directory=None, robot=None) -> CLibrary:
    """Generate the C, compile it with ``cc`` into a shared library and load it (ctypes).

    Each function is then an attribute taking ``(*params, *inputs)`` as numpy arrays (broadcast
    together) and returning ``(*outputs, status)``; see :class:`CFunction`.

    Parameters
    ----------
    functions, params, l, k, mode, assembly, robot
        As in :func:`programs`.
    prefix : str, optional
        Prefix of the C symbols (see :func:`generate`).
    cflags : tuple of str, optional
        Compiler flags (default ``-std=c99 -O3 -fno-math-errno``).
    directory : str or Path, optional
        Keep the sources and the shared object there (default a temporary folder, removed
        once loaded).

    Returns
    -------
    CLibrary
        One :class:`CFunction` attribute per generated function.

    Raises
    ------
    CompilerError
        Without a C compiler, or if it fails.

    Examples
    --------
    >>> lib = compile_c(["ikp"], params="fixed")
    >>> rho1, rho2, rho3, status = lib.ikp([0.0, 10.0], 0.0, 0.0)
    >>> rho1.tolist(), status
    ([310.0, 320.0], 0)
    >>> lib.ikp.scalar(0.0, 300.0, 300.0)[-1] == STATUS_OUTSIDE_WORKSPACE
    True
    """
    files = generate("c", functions, params, l, k, mode, assembly, prefix, robot)
    progs = programs(functions, params, l, k, mode, assembly, robot)
    prefix, _ = _prefix(prefix, robot, l, mode, assembly)
    return CLibrary(files, progs, prefix, tuple(cflags), directory)
