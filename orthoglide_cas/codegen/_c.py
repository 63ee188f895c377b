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


def _body(prog: Program, batch: bool, indent: str) -> list[str]:
    spec = prog.spec
    names = {s: f"{s.name}[i]" for s in spec.inputs} if batch else {}
    pr = CPrinter(names=names)
    out = []
    for step in prog.steps:
        out.append(f"{indent}const double {step.symbol.name} = {pr.doprint(step.expr)};")
    for o, e in zip(spec.outputs, prog.outputs, strict=True):
        target = f"out_{o}[i]" if batch else f"*out_{o}"
        out.append(f"{indent}{target} = {pr.doprint(e)};")
    outside, singular = check_groups(prog)
    # Branch-free counters in double: the form GCC vectorises (an int |= is not).
    if outside:
        cond = " & ".join(f"({pr.doprint(s)} >= 0.0)" for s in outside)
        out.append(f"{indent}outside += ({cond}) ? 0.0 : 1.0;")
    if singular:
        cond = " & ".join(f"({pr.doprint(s)} != 0.0)" for s in singular)
        out.append(f"{indent}singular += ({cond}) ? 0.0 : 1.0;")
    return out


def _function(prog: Program, prefix: str, batch: bool) -> str:
    outside, singular = check_groups(prog)
    lines = [_signature(prog, prefix, batch), "{"]
    flags = []
    if outside:
        flags.append("outside")
    if singular:
        flags.append("singular")
    if flags:
        lines.append("    double " + ", ".join(f"{f} = 0.0" for f in flags) + ";")
    if batch:
        lines.append("    size_t i;")
        lines.append("    for (i = 0; i < n; ++i) {")
        lines += _body(prog, True, "        ")
        lines.append("    }")
    else:
        lines += _body(prog, False, "    ")
    ret = []
    if outside:
        ret.append("(outside != 0.0 ? ORTHOGLIDE_OUTSIDE_WORKSPACE : 0)")
    if singular:
        ret.append("(singular != 0.0 ? ORTHOGLIDE_SINGULAR : 0)")
    lines.append(f"    return {' | '.join(ret) if ret else 'ORTHOGLIDE_OK'};")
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
               "must keep their IEEE meaning); link with -lm."]
    guard = f"{prefix.upper()}_GENERATED_H"
    h = [_comment(banner), f"#ifndef {guard}", f"#define {guard}", "", "#include <stddef.h>", "",
         f"#define ORTHOGLIDE_OK {STATUS_OK}",
         f"#define ORTHOGLIDE_OUTSIDE_WORKSPACE {STATUS_OUTSIDE_WORKSPACE}",
         f"#define ORTHOGLIDE_SINGULAR {STATUS_SINGULAR}", "",
         "#ifdef __cplusplus", "#define ORTHOGLIDE_RESTRICT __restrict", 'extern "C" {',
         "#else", "#define ORTHOGLIDE_RESTRICT restrict", "#endif", ""]
    for prog in programs:
        h.append(_doc(prog, prefix))
        h.append(_signature(prog, prefix, False) + ";")
        h.append(_signature(prog, prefix, True) + ";")
        h.append("")
    h += ["#ifdef __cplusplus", "}", "#endif", "", f"#endif /* {guard} */", ""]
    c = [_comment(banner), f'#include "{prefix}.h"', "", "#include <math.h>", ""]
    for prog in programs:
        c.append(_function(prog, prefix, False))
        c.append("")
        c.append(_function(prog, prefix, True))
        c.append("")
    return {f"{prefix}.h": "\n".join(h), f"{prefix}.c": "\n".join(c)}
