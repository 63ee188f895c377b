"""Octave/MATLAB target: one ``.m`` function per exported function, elementwise operators."""

from __future__ import annotations

import textwrap

import sympy as sp
from sympy.printing.octave import OctaveCodePrinter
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
    STATUS_INVALID_INPUT,
    STATUS_NOT_CONVERGED,
    STATUS_OUTSIDE_WORKSPACE,
    STATUS_OVERFLOW,
    STATUS_SINGULAR,
    Program,
    ZeroIfBelowRoot,
)


class OctavePrinter(OctaveCodePrinter):
    """Octave printer: ``.*`` products for integer powers, ``sqrt`` kept, ``1./d``.

    Examples
    --------
    >>> x, y = sp.symbols("x y", real=True)
    >>> OctavePrinter().doprint(x**3 * y + sp.sqrt(y) + 1 / y)
    '(x.*(x.*x)).*y + sqrt(y) + 1./y'
    """

    def __init__(self, settings=None, names=None):
        super().__init__(settings or {})
        self._names = names or {}

    def _print_Symbol(self, expr):
        if expr in self._names:
            return self._names[expr]
        return super()._print_Symbol(expr)

    def _print_Pow(self, expr):
        base, exp = expr.base, expr.exp
        if exp == sp.Rational(1, 2):
            return f"sqrt({self._print(base)})"
        if exp == -1:
            return f"1./{self.parenthesize(base, PRECEDENCE['Pow'])}"
        if exp.is_Integer and exp > 1:
            return power(self.parenthesize(base, PRECEDENCE["Pow"]), int(exp), ".*")
        raise ValueError(f"the Octave printer does not print the power {expr}")


def _step_lines(prog: Program, pr: OctavePrinter, outside, ind: str) -> list[str]:
    """The statements of the steps of ``prog`` (checked square roots through NaN, guards as
    masked assignments)."""
    lines = []
    roots = {s.symbol: s.expr.base for s in prog.steps if s.kind == "sqrt"}
    for step in prog.steps:
        name = step.symbol.name
        if step.kind == "sqrt" and roots[step.symbol] in outside:
            # sqrt of a negative number is complex in Octave/MATLAB: make it NaN, as in C.
            rad = roots[step.symbol].name
            lines.append(f"{ind}{name} = {rad};")
            lines.append(f"{ind}{name}(~({name} >= 0)) = NaN;")
            lines.append(f"{ind}{name} = sqrt({name});")
        elif step.kind == "guard":
            den, tol = (pr.doprint(a) for a in step.expr.args)
            test = name if isinstance(step.expr, ZeroIfBelowRoot) else f"abs({name})"
            lines.append(f"{ind}{name} = {den};")
            lines.append(f"{ind}{name}({test} < {tol}) = 0;")
        else:
            lines.append(f"{ind}{name} = {pr.doprint(step.expr)};")
    return lines


def _named_constant_lines(prog: Program, ind: str = "  ") -> list[str]:
    """The definitions of the spec's named constants (``B3Y = ...;``), each with its comment."""
    out = []
    for const in prog.spec.named_constants:
        out += [f"{ind}% {ln}" for ln in textwrap.wrap(const.comment, 88)]
        out.append(f"{ind}{const.name} = {const.value!r};")
    return out


def _constant_names(prog: Program) -> dict:
    return {c.symbol: c.name for c in prog.spec.named_constants}


def _max(values: list[str]) -> str:
    """Elementwise ``max`` of the values, nested (one value: itself)."""
    out = values[0]
    for v in values[1:]:
        out = f"max({out}, {v})"
    return out


def _newton_function(prog, prefix: str, banner: list[str]) -> str:
    """A Newton iteration (:class:`._newton.NewtonProgram`), vectorised with masks as the
    Python target's: samples still iterating take their step."""
    spec, body = prog.spec, prog.body
    pr = OctavePrinter(names=_constant_names(body))
    fname = f"{prefix}_{spec.name}"
    args = list(spec.param_names) + list(spec.input_names)
    unknowns = [u.name for u in prog.unknowns]
    lines = [f"function [{', '.join([*spec.outputs, 'status'])}] = {fname}({', '.join(args)})",
             f"  % {fname.upper()}  {spec.summary}."]
    if spec.params:
        lines.append(f"  %   Parameters (scalars): {', '.join(spec.param_names)}.")
    lines.append(f"  %   Inputs (arrays of one size, or scalars): {', '.join(spec.input_names)} "
                 f"(the last {len(unknowns)} the initial guess).")
    lines.append(f"  %   Outputs: {', '.join(unknowns)}, and status (uint8 flags per sample).")
    lines.append("  %")
    lines += ["  % " + ln if ln else "  %" for ln in banner]
    lines.append(f"  sz = size({' + '.join(spec.input_names)});")
    lines += [f"  {v} = {v} + zeros(sz);" for v in spec.input_names]
    valid = [f"isfinite({v})" for v in spec.input_names]
    valid += [f"isfinite({p})" for p in spec.param_names]
    lines += [f"  valid = {' & '.join(valid)};", "  active = valid;",
              "  singular = false(sz);", "  failed = false(sz);"]
    lines += _named_constant_lines(body)
    lines += [f"  {sym.name} = {pr.doprint(e)};" for sym, e in prog.setup]
    lines.append(f"  scale0 = {_max([f'abs({g.name})' for g in prog.given])};")
    for sym, e in body.constants:
        lines.append(f"  {sym.name} = {pr.doprint(e)};")
    lines += [f"  for it = 1:{prog.max_iterations}", "    if ~any(active(:))", "      break;",
              "    end"]
    lines += _step_lines(body, pr, [s for s, f in prog.other_checks
                                    if f == STATUS_OUTSIDE_WORKSPACE], "    ")
    if prog.singular:
        cond = " | ".join(f"({s.name} == 0)" for s in prog.singular)
        lines += [f"    bad = active & ({cond});", "    singular = singular | bad;",
                  "    active = active & ~bad;"]
    deltas = [f"delta{i}" for i in range(len(unknowns))]
    for d, e in zip(deltas, body.outputs, strict=True):
        lines.append(f"    {d} = {pr.doprint(e)} + zeros(sz);")
    fin = " & ".join(f"isfinite({d})" for d in deltas)
    lines += [f"    bad = active & ~({fin});", "    failed = failed | bad;",
              "    active = active & ~bad;"]
    for u, d in zip(unknowns, deltas, strict=True):
        lines.append(f"    {u}(active) = {u}(active) - {d}(active);")
    size = _max([f"abs({d})" for d in deltas])
    scale = _max(["scale0", *(f"abs({u})" for u in unknowns)])
    lines += [f"    active = active & ~({size} <= {prog.rtol!r} * {scale});", "  end"]
    lines += [f"  {o} = {pr.doprint(e)};" for o, e in zip(spec.outputs, prog.results, strict=True)
              if pr.doprint(e) != o]
    fin = " & ".join(f"isfinite({u})" for u in unknowns)
    lines += ["  status = zeros(sz, 'uint8');", f"  status(singular) = {STATUS_SINGULAR};",
              f"  status(failed | active) = {STATUS_NOT_CONVERGED};",
              f"  status(status == 0 & ~({fin})) = {STATUS_OVERFLOW};",
              f"  status(~valid) = {STATUS_INVALID_INPUT};", "end"]
    return "\n".join(lines) + "\n"


def _function(prog: Program, prefix: str, banner: list[str]) -> str:
    spec = prog.spec
    pr = OctavePrinter(names=_constant_names(prog))
    fname = f"{prefix}_{spec.name}"
    args = list(spec.param_names) + list(spec.input_names)
    outs = list(spec.outputs) + ["status"]
    lines = [f"function [{', '.join(outs)}] = {fname}({', '.join(args)})"]
    lines.append(f"  % {fname.upper()}  {spec.summary}.")
    if spec.params:
        lines.append(f"  %   Parameters (scalars): {', '.join(spec.param_names)}.")
    lines.append(f"  %   Inputs (arrays of one size, or scalars): {', '.join(spec.input_names)}.")
    lines.append(f"  %   Outputs: {', '.join(spec.outputs)}, and status (uint8 flags per sample).")
    lines.append("  %")
    lines += ["  % " + ln if ln else "  %" for ln in banner]
    sz = " + ".join(spec.input_names)
    lines.append(f"  sz = size({sz});")
    lines += _named_constant_lines(prog)
    for sym, e in prog.constants:
        lines.append(f"  {sym.name} = {pr.doprint(e)};")
    outside, singular = check_groups(prog)
    lines += _step_lines(prog, pr, outside, "  ")
    for o, e in zip(spec.outputs, prog.outputs, strict=True):
        lines.append(f"  {o} = {pr.doprint(e)} + zeros(sz);")
    lines.append("  status = zeros(sz, 'uint8');")
    if outside:
        cond = " | ".join(f"({s.name} < 0)" for s in outside)
        lines.append(f"  status(({cond}) & true(sz)) = {STATUS_OUTSIDE_WORKSPACE};")
    if singular:
        cond = " | ".join(f"({s.name} == 0)" for s in singular)
        lines.append(f"  bad = ({cond}) & true(sz);")
        lines.append(f"  status(bad) = bitor(status(bad), {STATUS_SINGULAR});")
    finite = " & ".join(f"isfinite({o})" for o in spec.outputs)
    lines.append(f"  status(status == 0 & ~({finite})) = {STATUS_OVERFLOW};")
    valid = [f"isfinite({v})" for v in spec.input_names]
    for p, bounds in param_checks(spec):
        valid.append(f"({p} >= {bounds[0]!r}) & ({p} <= {bounds[1]!r})" if bounds
                     else f"isfinite({p})")
    lines.append(f"  status(~({' & '.join(valid)} & true(sz))) = {STATUS_INVALID_INPUT};")
    lines.append("end")
    return "\n".join(lines) + "\n"


def generate_octave(programs: list, prefix: str, version: str, sympy_version: str,
                    style: Style = ORTHOGLIDE_STYLE) -> dict[str, str]:
    """``{prefix}_{name}.m`` per program."""
    files = {}
    for prog in programs:
        banner = banner_lines(version, sympy_version, "Octave/MATLAB", [prog.spec], style)
        banner += [""] + textwrap.wrap(style.status(True), 92)
        make = _function if isinstance(prog, Program) else _newton_function
        files[f"{prefix}_{prog.spec.name}.m"] = make(prog, prefix, banner)
    return files
