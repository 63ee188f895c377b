"""C99 target: a header and a source file, scalar and batch (structure-of-arrays) functions."""

from __future__ import annotations

import sympy as sp
from sympy.printing.c import C99CodePrinter
from sympy.printing.precedence import PRECEDENCE

from orthoglide_cas.codegen._common import (
    ORTHOGLIDE_STYLE,
    Style,
    banner_lines,
    check_groups,
    param_checks,
    power,
)
from orthoglide_cas.codegen._program import (
    STATUS_OUTSIDE_WORKSPACE,
    Program,
)
from orthoglide_cas.codegen._schedule import (
    batch_reciprocals,
    checks_show_in_outputs,
    hoist_by_level,
    phases,
)


class CPrinter(C99CodePrinter):
    """C99 printer: integer powers as products, ``sqrt`` kept, ``1.0/d`` for reciprocals.

    ``names`` maps symbols to the C text that reads them (``x[i]`` in a batch loop).

    Examples
    --------
    >>> x, y = sp.symbols("x y", real=True)
    >>> CPrinter().doprint(x**3 * y + sp.sqrt(y) + 1 / y)
    '(x*(x*x))*y + sqrt(y) + 1.0/y'
    """

    def __init__(self, settings=None, names=None):
        super().__init__(settings or {})
        self._names = names or {}

    def _print_Symbol(self, expr):
        if expr in self._names:
            return self._names[expr]
        return super()._print_Symbol(expr)

    def _print_Integer(self, expr):
        return str(expr.p) if abs(expr.p) < 2**31 else f"{expr.p}.0"

    def _print_Pow(self, expr):
        base, exp = expr.base, expr.exp
        if exp == sp.Rational(1, 2):
            return f"sqrt({self._print(base)})"
        if exp == -1:
            return f"1.0/{self.parenthesize(base, PRECEDENCE['Pow'])}"
        if exp.is_Integer and exp > 1:
            return power(self.parenthesize(base, PRECEDENCE["Pow"]), int(exp), "*")
        raise ValueError(f"the C printer does not print the power {expr}")

    def _print_ZeroIfBelow(self, expr):
        d, tol = (self._print(a) for a in expr.args)
        return f"(fabs({d}) < {tol} ? 0.0 : {d})"

    def _print_ZeroIfBelowRoot(self, expr):
        d, tol = (self._print(a) for a in expr.args)
        return f"({d} < {tol} ? 0.0 : {d})"


def _constant_names(prog) -> dict:
    """Symbol -> C name of the spec's named constants (an algebraic parameter's ``B3Y``)."""
    return {c.symbol: c.name for c in prog.spec.named_constants}


def _signature(prog, prefix: str, batch: bool, macro: str = "ORTHOGLIDE") -> str:
    spec = prog.spec
    args = []
    if batch:
        args.append("size_t n")
    args += [f"double {p}" for p in spec.param_names]
    if batch:
        args += [f"const double *{macro}_RESTRICT {v}" for v in spec.input_names]
        args += [f"double *{macro}_RESTRICT out_{o}" for o in spec.outputs]
    else:
        args += [f"double {v}" for v in spec.input_names]
        args += [f"double *out_{o}" for o in spec.outputs]
    name = f"{prefix}_{spec.name}{'_batch' if batch else ''}"
    head = f"int {name}("
    lines, line = [], head
    for i, a in enumerate(args):
        piece = a + ("," if i < len(args) - 1 else ")")
        if len(line) + len(piece) + 1 > 96 and line.strip() != head.strip():
            lines.append(line.rstrip())
            line = " " * len(head)
        line += piece + " "
    lines.append(line.rstrip())
    return "\n".join(lines)


def _finite(values: list[str]) -> str:
    return " & ".join(f"(fabs({v}) <= DBL_MAX)" for v in values)


def _params_valid(prog: Program) -> str:
    """The C condition that the parameters are valid ('' without parameters)."""
    conds = []
    for name, bounds in param_checks(prog.spec):
        conds += [f"({name} >= {bounds[0]!r})", f"({name} <= {bounds[1]!r})"] if bounds else [
            f"(fabs({name}) <= DBL_MAX)"]
    return " & ".join(conds)


def _constants(prog: Program, pr: CPrinter) -> list[str]:
    return [f"    const double {sym.name} = {pr.doprint(e)};" for sym, e in prog.constants]


def _pass_conditions(checks, pr: CPrinter) -> list[str]:
    """Conditions true where the checks passed (NaN radicands fail: a block is run again)."""
    out = []
    for sym, flag in checks:
        if flag == STATUS_OUTSIDE_WORKSPACE:
            out.append(f"({pr.doprint(sym)} >= 0.0)")
        else:
            out.append(f"({pr.doprint(sym)} != 0.0)")
    return out


def _scalar_function(prog: Program, prefix: str, macro: str = "ORTHOGLIDE") -> str:
    """The scalar function: the steps, the outputs, then the code (INVALID_INPUT alone; else
    OUTSIDE_WORKSPACE | SINGULAR; else OVERFLOW if an output is not finite)."""
    spec = prog.spec
    pr = CPrinter(names=_constant_names(prog))
    lines = [_signature(prog, prefix, False, macro), "{", *_constants(prog, pr),
             f"    int status = {macro}_OK;"]
    for step in prog.steps:
        lines.append(f"    const double {step.symbol.name} = {pr.doprint(step.expr)};")
    for o, e in zip(spec.outputs, prog.outputs, strict=True):
        lines.append(f"    const double o_{o} = {pr.doprint(e)};")
        lines.append(f"    *out_{o} = o_{o};")
    valid = " & ".join(filter(None, [_finite(list(spec.input_names)), _params_valid(prog)]))
    lines += [f"    if (!({valid})) {{", f"        return {macro}_INVALID_INPUT;", "    }"]
    outside, singular = check_groups(prog)
    if outside:
        cond = " | ".join(f"({s.name} < 0.0)" for s in outside)
        lines.append(f"    if ({cond}) {{")
        lines.append(f"        status |= {macro}_OUTSIDE_WORKSPACE;")
        lines.append("    }")
    if singular:
        cond = " | ".join(f"({s.name} == 0.0)" for s in singular)
        lines.append(f"    if ({cond}) {{")
        lines.append(f"        status |= {macro}_SINGULAR;")
        lines.append("    }")
    finite = _finite([f"o_{o}" for o in spec.outputs])
    lines += [f"    if (status == {macro}_OK && !({finite})) {{",
              f"        status = {macro}_OVERFLOW;", "    }", "    return status;", "}"]
    return "\n".join(lines)


def _phase_body(ph, prog: Program, pr: CPrinter, ind: str, deferred: bool,
                slots: dict, first: bool = False) -> list[str]:
    """The statements of one phase loop for sample ``j`` of the block (``slots``: the C
    lvalue of each value passed between phases)."""
    spec = prog.spec
    out = [f"{ind}const double {sym.name} = {slots[sym]};" for sym in ph.loads]
    for step in ph.steps:
        out.append(f"{ind}const double {step.symbol.name} = {pr.doprint(step.expr)};")
    for i in ph.outputs:
        o = spec.outputs[i]
        out.append(f"{ind}const double o_{o} = {pr.doprint(prog.outputs[i])};")
        out.append(f"{ind}out_{o}[i0 + j] = o_{o};")
    conds = []
    if not deferred:
        if first:
            conds.append(_finite([pr.doprint(s) for s in spec.inputs]))
        conds += _pass_conditions(ph.checks, pr)
    if ph.outputs:
        conds.append(_finite([f"o_{spec.outputs[i]}" for i in ph.outputs]))
    if conds:
        out.append(f"{ind}bad += ({' & '.join(conds)}) ? 0.0 : 1.0;")
    out += [f"{ind}{slots[sym]} = {sym.name};" for sym in ph.stores]
    return out


def _batch_function(prog: Program, prefix: str, macro: str = "ORTHOGLIDE") -> str:
    """The batch loop: one loop per phase (:func:`._schedule.phases`) over blocks of samples.

    Each block counts its samples that may have a non-zero code in ``bad``; the samples of a
    block with ``bad != 0`` (or of any block, if the parameters are invalid) are run again
    through the scalar function, which returns their codes and writes the same outputs.  Where
    failed checks and non-finite inputs always show in the outputs
    (:func:`._schedule.checks_show_in_outputs`), the loops test only the outputs; otherwise
    they also test the inputs and the checks.
    """
    spec = prog.spec
    split = phases(prog)
    deferred = checks_show_in_outputs(prog)
    pr0 = CPrinter(names=_constant_names(prog))
    lines = [_signature(prog, prefix, True, macro), "{", f"    int status = {macro}_OK;"]
    valid = _params_valid(prog)
    if valid:
        lines.append(f"    const int bad_params = !({valid});")
    lines += _constants(prog, pr0)
    lines.append("    size_t i0, j;")
    passed = [s for ph in split for s in ph.stores]
    slots = {s: f"pass[{k}][j]" for k, s in enumerate(passed)}
    if passed:
        lines.append(f"    /* values passed from one phase loop to a later one, per block: "
                     f"{', '.join(s.name for s in passed)} */")
        lines.append(f"    double pass[{len(passed)}][{macro}_BLOCK];")
    lines.append(f"    for (i0 = 0; i0 < n; i0 += {macro}_BLOCK) {{")
    lines.append(f"        const size_t m = n - i0 < {macro}_BLOCK ? n - i0 : {macro}_BLOCK;")
    lines.append("        double bad = 0.0;")
    pr = CPrinter(names={**_constant_names(prog), **{s: f"{s.name}[i0 + j]" for s in spec.inputs}})
    for k, ph in enumerate(split):
        lines.append("        for (j = 0; j < m; ++j) {")
        lines += _phase_body(ph, prog, pr, " " * 12, deferred, slots, first=k == 0)
        lines.append("        }")
    call = ", ".join([*spec.param_names, *(f"{v}[i0 + j]" for v in spec.input_names),
                      *(f"out_{o} + i0 + j" for o in spec.outputs)])
    cond = "bad != 0.0 || bad_params" if valid else "bad != 0.0"
    lines += [f"        if ({cond}) {{  /* a code may be non-zero: the codes, per sample */",
              "            for (j = 0; j < m; ++j) {",
              f"                status |= {prefix}_{spec.name}({call});",
              "            }",
              "        }",
              "    }",
              "    return status;",
              "}"]
    return "\n".join(lines)


def _fmax(values: list[str]) -> str:
    """``fmax`` of the values, nested (one value: itself)."""
    out = values[0]
    for v in values[1:]:
        out = f"fmax({out}, {v})"
    return out


def _newton_function(prog, prefix: str, macro: str) -> str:
    """The scalar Newton iteration (:class:`._newton.NewtonProgram`): the unknowns' guesses are
    the by-value arguments, updated in place; the body's steps are declared in the loop."""
    spec, body = prog.spec, prog.body
    pr = CPrinter(names=_constant_names(body))
    unknowns = [s.name for s in prog.unknowns]
    lines = [_signature(prog, prefix, False, macro), "{", f"    int status = {macro}_OK;",
             "    int converged = 0;", "    int it;"]
    valid = " & ".join(filter(None, [_finite(list(spec.input_names)), _params_valid(body)]))
    # invalid inputs: the outputs are the guesses (the inputs of the same names)
    lines += [f"    if (!({valid})) {{", *(f"        *out_{o} = {o};" for o in spec.outputs),
              f"        return {macro}_INVALID_INPUT;", "    }"]
    # an interface angle: its cos and sin, once (given values, or the unknowns' first iterate)
    for sym, e in prog.setup:
        const = "" if sym in prog.unknowns else "const "
        lines.append(f"    {const}double {sym.name} = {pr.doprint(e)};")
    lines.append(f"    const double scale0 = {_fmax([f'fabs({g.name})' for g in prog.given])};")
    lines += _constants(body, pr)
    lines.append(f"    for (it = 0; it < {prog.max_iterations}; ++it) {{")
    for step in body.steps:
        lines.append(f"        const double {step.symbol.name} = {pr.doprint(step.expr)};")
    if prog.singular:
        cond = " | ".join(f"({s.name} == 0.0)" for s in prog.singular)
        lines += [f"        if ({cond}) {{", f"            status |= {macro}_SINGULAR;",
                  "            break;", "        }"]
    deltas = [f"delta{i}" for i in range(len(unknowns))]
    for d, e in zip(deltas, body.outputs, strict=True):
        lines.append(f"        const double {d} = {pr.doprint(e)};")
    lines += [f"        if (!({_finite(deltas)})) {{", "            break;", "        }"]
    lines += [f"        {u} -= {d};" for u, d in zip(unknowns, deltas, strict=True)]
    size = _fmax([f"fabs({d})" for d in deltas])
    scale = _fmax(["scale0", *(f"fabs({u})" for u in unknowns)])
    lines += [f"        if ({size} <= {prog.rtol!r} * {scale}) {{", "            converged = 1;",
              "            break;", "        }", "    }"]
    lines += [f"    *out_{o} = {pr.doprint(e)};" for o, e in zip(spec.outputs, prog.results,
                                                            strict=True)]
    lines += [f"    if (!converged && status == {macro}_OK) {{",
              f"        status = {macro}_NOT_CONVERGED;", "    }",
              f"    if (status == {macro}_OK && !({_finite(unknowns)})) {{",
              f"        status = {macro}_OVERFLOW;", "    }", "    return status;", "}"]
    return "\n".join(lines)


def _newton_batch(prog, prefix: str, macro: str) -> str:
    """The batch Newton iteration: the scalar one per sample, the OR of the codes."""
    spec = prog.spec
    call = ", ".join([*spec.param_names, *(f"{v}[i]" for v in spec.input_names),
                      *(f"out_{o} + i" for o in spec.outputs)])
    return "\n".join([_signature(prog, prefix, True, macro), "{",
                      f"    int status = {macro}_OK;", "    size_t i;",
                      "    for (i = 0; i < n; ++i) {",
                      f"        status |= {prefix}_{spec.name}({call});", "    }",
                      "    return status;", "}"])


def _doc(prog, prefix: str) -> str:
    spec = prog.spec
    lines = [f"/* {prefix}_{spec.name}: {spec.summary}."]
    if spec.params:
        lines.append(f" *   parameters: {', '.join(spec.param_names)}")
    lines.append(f" *   inputs:     {', '.join(spec.input_names)}")
    lines.append(f" *   outputs:    {', '.join('out_' + o for o in spec.outputs)}")
    lines.append(f" * {prefix}_{spec.name}_batch: the same over n samples, structure of arrays")
    lines.append(" *   (one array per input and per output); returns the OR of the codes. */")
    return "\n".join(lines)


def _comment(lines: list[str]) -> str:
    return "/*\n" + "\n".join((" * " + ln).rstrip() for ln in lines) + "\n */"


def _wrap(text: str, width: int = 92) -> list[str]:
    import textwrap

    return textwrap.wrap(text, width)


def generate_c(programs: list, prefix: str, version: str, sympy_version: str,
               style: Style = ORTHOGLIDE_STYLE) -> dict[str, str]:
    """``{prefix}.h`` and ``{prefix}.c`` for the lowered programs (:class:`Program`, or a
    mechanism's Newton iterations, :class:`~orthoglide_cas.codegen._mechanism.NewtonProgram`)."""
    m = style.macro
    specs = [p.spec for p in programs]
    banner = banner_lines(version, sympy_version, "C99", specs, style)
    banner += [""] + _wrap(style.status(False))
    banner += ["Compile with e.g. cc -std=c99 -O3 -fno-math-errno (no -ffast-math: NaN and inf",
               "must keep their IEEE meaning; GCC vectorises the batch loops at -O3, not at -O2);",
               "link with -lm."]
    guard = f"{prefix.upper()}_GENERATED_H"
    h = [_comment(banner), f"#ifndef {guard}", f"#define {guard}", "", "#include <stddef.h>", "",
         *(f"#define {m}_{name} {flag}" for flag, name in style.statuses), "",
         "#ifdef __cplusplus", f"#define {m}_RESTRICT __restrict", 'extern "C" {',
         "#else", f"#define {m}_RESTRICT restrict", "#endif", "",
         "/* Samples per block of the batch functions' phase loops (see the source). */",
         f"#ifndef {m}_BLOCK", f"#define {m}_BLOCK 64", "#endif",
         f"#if {m}_BLOCK < 1", f'#error "{m}_BLOCK must be a positive integer"',
         "#endif", ""]
    for prog in programs:
        h.append(_doc(prog, prefix))
        h.append(_signature(prog, prefix, False, m) + ";")
        h.append(_signature(prog, prefix, True, m) + ";")
        h.append("")
    h += ["#ifdef __cplusplus", "}", "#endif", "", f"#endif /* {guard} */", ""]
    c = [_comment(banner), f'#include "{prefix}.h"', "", "#include <float.h>", "#include <math.h>",
         ""]
    named = {}
    for prog in programs:
        spec = prog.spec if isinstance(prog, Program) else prog.body.spec
        named.update({const.name: const for const in spec.named_constants})
    for const in named.values():
        c += [_comment(_wrap(const.comment, 90)), f"static const double {const.name} = "
              f"{const.value!r};", ""]
    for prog in programs:
        if not isinstance(prog, Program):  # a mechanism's Newton iteration
            c += [_newton_function(prog, prefix, m), "", _newton_batch(prog, prefix, m), ""]
            continue
        prog = hoist_by_level(batch_reciprocals(prog))
        c.append(_scalar_function(prog, prefix, m))
        c.append("")
        c.append(_batch_function(prog, prefix, m))
        c.append("")
    return {f"{prefix}.h": "\n".join(h), f"{prefix}.c": "\n".join(c)}
