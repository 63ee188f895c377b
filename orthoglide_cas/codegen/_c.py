"""C99 target: a header and a source file, scalar and batch (structure-of-arrays) functions."""

from __future__ import annotations

import sympy as sp
from sympy.printing.c import C99CodePrinter
from sympy.printing.precedence import PRECEDENCE

from ._common import banner_lines, check_groups, power, status_text
from ._functions import (
    STATUS_OK,
    STATUS_OUTSIDE_WORKSPACE,
    STATUS_SINGULAR,
    Program,
)
from ._schedule import batch_reciprocals, checks_show_in_outputs, hoist_by_level, phases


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


def _signature(prog: Program, prefix: str, batch: bool) -> str:
    spec = prog.spec
    args = []
    if batch:
        args.append("size_t n")
    args += [f"double {p}" for p in spec.param_names]
    if batch:
        args += [f"const double *ORTHOGLIDE_RESTRICT {v}" for v in spec.input_names]
        args += [f"double *ORTHOGLIDE_RESTRICT out_{o}" for o in spec.outputs]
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


def _flag_counters(prog: Program) -> list[str]:
    """The declaration of the failed-check counters, if the program has checks."""
    outside, singular = check_groups(prog)
    flags = (["outside"] if outside else []) + (["singular"] if singular else [])
    return ["    double " + ", ".join(f"{f} = 0.0" for f in flags) + ";"] if flags else []


def _return(prog: Program) -> str:
    outside, singular = check_groups(prog)
    ret = []
    if outside:
        ret.append("(outside != 0.0 ? ORTHOGLIDE_OUTSIDE_WORKSPACE : 0)")
    if singular:
        ret.append("(singular != 0.0 ? ORTHOGLIDE_SINGULAR : 0)")
    return f"    return {' | '.join(ret) if ret else 'ORTHOGLIDE_OK'};"


def _checks(checks, pr: CPrinter, indent: str) -> list[str]:
    """Branch-free counters in double: the form GCC vectorises (an int |= is not)."""
    out = []
    for flag, test, name in ((STATUS_OUTSIDE_WORKSPACE, ">= 0.0", "outside"),
                             (STATUS_SINGULAR, "!= 0.0", "singular")):
        group = [s for s, f in checks if f == flag]
        if group:
            cond = " & ".join(f"({pr.doprint(s)} {test})" for s in group)
            out.append(f"{indent}{name} += ({cond}) ? 0.0 : 1.0;")
    return out


def _scalar_function(prog: Program, prefix: str) -> str:
    pr = CPrinter()
    lines = [_signature(prog, prefix, False), "{", *_flag_counters(prog)]
    for step in prog.steps:
        lines.append(f"    const double {step.symbol.name} = {pr.doprint(step.expr)};")
    for o, e in zip(prog.spec.outputs, prog.outputs, strict=True):
        lines.append(f"    *out_{o} = {pr.doprint(e)};")
    lines += _checks(prog.checks, pr, "    ")
    lines.append(_return(prog))
    lines.append("}")
    return "\n".join(lines)


def _phase_body(ph, prog: Program, pr: CPrinter, ind: str, deferred: bool,
                slots: dict) -> list[str]:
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
    if deferred and ph.outputs:
        finite = " & ".join(f"(fabs(o_{spec.outputs[i]}) <= DBL_MAX)" for i in ph.outputs)
        out.append(f"{ind}bad += ({finite}) ? 0.0 : 1.0;")
    if not deferred:
        out += _checks(ph.checks, pr, ind)
    out += [f"{ind}{slots[sym]} = {sym.name};" for sym in ph.stores]
    return out


def _batch_function(prog: Program, prefix: str) -> str:
    """The batch loop: one loop per phase (:func:`._schedule.phases`) over blocks of samples.

    Where failed checks always show in the outputs (:func:`._schedule.checks_show_in_outputs`),
    the loops carry no checks: a block whose outputs are all finite passed them all, and the
    samples of any other block are run again through the scalar function, which returns their
    codes (and writes the same outputs).  Otherwise each loop counts its own failed checks.
    """
    spec = prog.spec
    split = phases(prog)
    deferred = bool(prog.checks) and checks_show_in_outputs(prog)
    lines = [_signature(prog, prefix, True), "{"]
    lines += ["    int status = ORTHOGLIDE_OK;"] if deferred else _flag_counters(prog)
    lines.append("    size_t i0, j;")
    passed = [s for ph in split for s in ph.stores]
    slots = {s: f"pass[{k}][j]" for k, s in enumerate(passed)}
    if passed:
        lines.append(f"    /* values passed from one phase loop to a later one, per block: "
                     f"{', '.join(s.name for s in passed)} */")
        lines.append(f"    double pass[{len(passed)}][ORTHOGLIDE_BLOCK];")
    lines.append("    for (i0 = 0; i0 < n; i0 += ORTHOGLIDE_BLOCK) {")
    lines.append("        const size_t m = n - i0 < ORTHOGLIDE_BLOCK ? n - i0 : ORTHOGLIDE_BLOCK;")
    if deferred:
        lines.append("        double bad = 0.0;")
    pr = CPrinter(names={s: f"{s.name}[i0 + j]" for s in spec.inputs})
    for ph in split:
        lines.append("        for (j = 0; j < m; ++j) {")
        lines += _phase_body(ph, prog, pr, " " * 12, deferred, slots)
        lines.append("        }")
    if deferred:
        call = ", ".join([*spec.param_names, *(f"{v}[i0 + j]" for v in spec.input_names),
                          *(f"out_{o} + i0 + j" for o in spec.outputs)])
        lines += ["        if (bad != 0.0) {  /* NaN or inf somewhere: the codes, per sample */",
                  "            for (j = 0; j < m; ++j) {",
                  f"                status |= {prefix}_{spec.name}({call});",
                  "            }",
                  "        }"]
    lines.append("    }")
    lines.append("    return status;" if deferred else _return(prog))
    lines.append("}")
    return "\n".join(lines)


def _doc(prog: Program, prefix: str) -> str:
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


def generate_c(programs: list[Program], prefix: str, version: str,
               sympy_version: str) -> dict[str, str]:
    """``{prefix}.h`` and ``{prefix}.c`` for the lowered programs."""
    specs = [p.spec for p in programs]
    banner = banner_lines(version, sympy_version, "C99", specs)
    banner += [""] + _wrap(status_text(False))
    banner += ["Compile with e.g. cc -std=c99 -O3 -fno-math-errno (no -ffast-math: NaN and inf",
               "must keep their IEEE meaning; GCC vectorises the batch loops at -O3, not at -O2);",
               "link with -lm."]
    guard = f"{prefix.upper()}_GENERATED_H"
    h = [_comment(banner), f"#ifndef {guard}", f"#define {guard}", "", "#include <stddef.h>", "",
         f"#define ORTHOGLIDE_OK {STATUS_OK}",
         f"#define ORTHOGLIDE_OUTSIDE_WORKSPACE {STATUS_OUTSIDE_WORKSPACE}",
         f"#define ORTHOGLIDE_SINGULAR {STATUS_SINGULAR}", "",
         "#ifdef __cplusplus", "#define ORTHOGLIDE_RESTRICT __restrict", 'extern "C" {',
         "#else", "#define ORTHOGLIDE_RESTRICT restrict", "#endif", "",
         "/* Samples per block of the batch functions' phase loops (see the source). */",
         "#ifndef ORTHOGLIDE_BLOCK", "#define ORTHOGLIDE_BLOCK 64", "#endif",
         "#if ORTHOGLIDE_BLOCK < 1", '#error "ORTHOGLIDE_BLOCK must be a positive integer"',
         "#endif", ""]
    for prog in programs:
        h.append(_doc(prog, prefix))
        h.append(_signature(prog, prefix, False) + ";")
        h.append(_signature(prog, prefix, True) + ";")
        h.append("")
    h += ["#ifdef __cplusplus", "}", "#endif", "", f"#endif /* {guard} */", ""]
    c = [_comment(banner), f'#include "{prefix}.h"', "", "#include <float.h>", "#include <math.h>",
         ""]
    for prog in programs:
        prog = hoist_by_level(batch_reciprocals(prog))
        c.append(_scalar_function(prog, prefix))
        c.append("")
        c.append(_batch_function(prog, prefix))
        c.append("")
    return {f"{prefix}.h": "\n".join(h), f"{prefix}.c": "\n".join(c)}
