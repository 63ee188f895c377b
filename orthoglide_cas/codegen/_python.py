"""Python target: one standalone module, vectorised with numpy (no sympy at run time)."""

from __future__ import annotations

import sympy as sp
from sympy.printing.numpy import NumPyPrinter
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
)


class PythonPrinter(NumPyPrinter):
    """numpy printer: integer powers as products, ``numpy.sqrt`` kept, ``1.0/d``.

    Examples
    --------
    >>> x, y = sp.symbols("x y", real=True)
    >>> PythonPrinter().doprint(x**3 * y + sp.sqrt(y) + 1 / y)
    '(x*(x*x))*y + numpy.sqrt(y) + 1.0/y'
    """

    def __init__(self, settings=None, names=None):
        super().__init__(settings)
        self._names = names or {}

    def _print_Symbol(self, expr):
        if expr in self._names:
            return self._names[expr]
        return super()._print_Symbol(expr)

    def _print_Pow(self, expr, rational=False):
        base, exp = expr.base, expr.exp
        if exp == sp.Rational(1, 2):
            return f"numpy.sqrt({self._print(base)})"
        if exp == -1:
            return f"1.0/{self.parenthesize(base, PRECEDENCE['Pow'])}"
        if exp.is_Integer and exp > 1:
            return power(self.parenthesize(base, PRECEDENCE["Pow"]), int(exp), "*")
        raise ValueError(f"the Python printer does not print the power {expr}")

    def _print_ZeroIfBelow(self, expr):
        d, tol = (self._print(a) for a in expr.args)
        return f"numpy.where(numpy.abs({d}) < {tol}, 0.0, {d})"

    def _print_ZeroIfBelowRoot(self, expr):
        d, tol = (self._print(a) for a in expr.args)
        return f"numpy.where({d} < {tol}, 0.0, {d})"


def _helpers(statuses) -> str:
    """The module's imports, status constants and helpers."""
    constants = "\n".join(f"{name} = {flag}" for flag, name in statuses)
    return f'''
# ruff: noqa: E501  (generated expressions are long lines)
import numpy

{constants}


def _arrays(*values):
    """Float arrays broadcast to one shape."""
    return numpy.broadcast_arrays(*(numpy.asarray(v, dtype=float) for v in values))


def _full(value, shape):
    return numpy.array(numpy.broadcast_to(value, shape), dtype=float)


def _status(shape, valid, inputs, outputs, outside=(), singular=()):
    """The codes per sample (``valid``: whether the parameters are)."""
    status = numpy.zeros(shape, dtype=numpy.int8)
    for r in outside:
        status |= numpy.where(r < 0, {STATUS_OUTSIDE_WORKSPACE}, 0).astype(numpy.int8)
    for d in singular:
        status |= numpy.where(d == 0, {STATUS_SINGULAR}, 0).astype(numpy.int8)
    finite = numpy.logical_and.reduce([numpy.isfinite(o) for o in outputs])
    status[(status == 0) & ~finite] = {STATUS_OVERFLOW}
    if valid:
        valid = numpy.logical_and.reduce([numpy.isfinite(v) for v in inputs])
    status[~(valid & numpy.ones(shape, dtype=bool))] = {STATUS_INVALID_INPUT}
    return status
'''


def _constant_names(prog) -> dict:
    """Symbol -> name of the spec's named constants (module constants such as ``B3Y``)."""
    return {c.symbol: c.name for c in prog.spec.named_constants}


def _max(values: list[str]) -> str:
    """``numpy.maximum`` of the values, nested (one value: itself)."""
    out = values[0]
    for v in values[1:]:
        out = f"numpy.maximum({out}, {v})"
    return out


def _newton_function(prog) -> str:
    """A Newton iteration (:class:`._newton.NewtonProgram`), vectorised: every sample still
    iterating (``active``) takes its step; a sample stops when converged, singular or failed."""
    spec, body = prog.spec, prog.body
    pr = PythonPrinter(names=_constant_names(body))
    args = list(spec.param_names) + list(spec.input_names)
    ins, unknowns = spec.input_names, [u.name for u in prog.unknowns]
    lines = [f"def {spec.name}({', '.join(args)}):",
             f'    """{spec.summary[0].upper()}{spec.summary[1:]}.', ""]
    if spec.params:
        lines.append(f"    Parameters (scalars): {', '.join(spec.param_names)}.")
    lines += [f"    Inputs (arrays, broadcast together): {', '.join(ins)} (the last "
              f"{len(unknowns)} the initial guess).",
              f"    Returns {', '.join(spec.outputs)}, status (int8 flags per sample).",
              '    """']
    lines += [f"    {p} = float({p})" for p in spec.param_names]
    valid = " and ".join(f"numpy.isfinite({p})" for p in spec.param_names) or "True"
    lines.append(f"    valid = bool({valid})")
    lines.append(f"    {', '.join(ins)} = _arrays({', '.join(ins)})")
    lines += [f"    {u} = numpy.array({u})" for u in unknowns if u in ins]
    lines.append(f"    shape = {ins[0]}.shape")
    finite = " & ".join(f"numpy.isfinite({v})" for v in ins)
    lines.append(f"    valid = valid & {finite}")
    lines += ["    active = valid.copy()", "    singular = numpy.zeros(shape, dtype=bool)",
              "    failed = numpy.zeros(shape, dtype=bool)"]
    lines.append('    with numpy.errstate(invalid="ignore", divide="ignore", over="ignore"):')
    lines += [f"        {sym.name} = {pr.doprint(e)}" for sym, e in prog.setup]
    lines.append(f"        scale0 = {_max([f'numpy.abs({g.name})' for g in prog.given])}")
    for sym, e in body.constants:
        lines.append(f"        {sym.name} = {pr.doprint(e)}")
    lines += [f"        for _ in range({prog.max_iterations}):", "            if not active.any():",
              "                break"]
    for step in body.steps:
        lines.append(f"            {step.symbol.name} = {pr.doprint(step.expr)}")
    if prog.singular:
        cond = " | ".join(f"({s.name} == 0)" for s in prog.singular)
        lines += [f"            bad = active & ({cond})", "            singular |= bad",
                  "            active &= ~bad"]
    deltas = [f"delta{i}" for i in range(len(unknowns))]
    for d, e in zip(deltas, body.outputs, strict=True):
        lines.append(f"            {d} = _full({pr.doprint(e)}, shape)")
    fin = " & ".join(f"numpy.isfinite({d})" for d in deltas)
    lines += [f"            bad = active & ~({fin})", "            failed |= bad",
              "            active &= ~bad"]
    for u, d in zip(unknowns, deltas, strict=True):
        lines.append(f"            {u} = numpy.where(active, {u} - {d}, {u})")
    size = _max([f"numpy.abs({d})" for d in deltas])
    scale = _max(["scale0", *(f"numpy.abs({u})" for u in unknowns)])
    lines += [f"            size = {size}", f"            scale = {scale}",
              f"            active &= ~(size <= {prog.rtol!r} * scale)"]
    lines += ["    status = numpy.zeros(shape, dtype=numpy.int8)",
              f"    status[singular] = {STATUS_SINGULAR}",
              f"    status[failed | active] = {STATUS_NOT_CONVERGED}"]
    fin = " & ".join(f"numpy.isfinite({u})" for u in unknowns)
    lines += [f"    status[(status == 0) & ~({fin})] = {STATUS_OVERFLOW}",
              f"    status[~valid] = {STATUS_INVALID_INPUT}"]
    lines.append(f"    return {', '.join(pr.doprint(e) for e in prog.results)}, status")
    return "\n".join(lines)


def _function(prog: Program) -> str:
    spec = prog.spec
    pr = PythonPrinter(names=_constant_names(prog))
    args = list(spec.param_names) + list(spec.input_names)
    lines = [f"def {spec.name}({', '.join(args)}):"]
    doc = [f'    """{spec.summary[0].upper()}{spec.summary[1:]}.', ""]
    if spec.params:
        doc.append(f"    Parameters (scalars): {', '.join(spec.param_names)}.")
    doc.append(f"    Inputs (arrays, broadcast together): {', '.join(spec.input_names)}.")
    doc.append(f"    Returns {', '.join(spec.outputs)}, status (int8 flags per sample).")
    doc.append('    """')
    lines += doc
    for p in spec.param_names:
        lines.append(f"    {p} = float({p})")
    valid = " and ".join(f"{b[0]!r} <= {p} <= {b[1]!r}" if b else f"numpy.isfinite({p})"
                         for p, b in param_checks(spec)) or "True"
    lines.append(f"    valid = bool({valid})")
    ins = spec.input_names
    lines.append(f"    {', '.join(ins)}{',' if len(ins) == 1 else ''} = _arrays({', '.join(ins)})")
    lines.append(f"    shape = {ins[0]}.shape")
    lines.append('    with numpy.errstate(invalid="ignore", divide="ignore", over="ignore"):')
    for sym, e in prog.constants:
        lines.append(f"        {sym.name} = {pr.doprint(e)}")
    for step in prog.steps:
        lines.append(f"        {step.symbol.name} = {pr.doprint(step.expr)}")
    outs = []
    for o, e in zip(spec.outputs, prog.outputs, strict=True):
        lines.append(f"        out_{o} = _full({pr.doprint(e)}, shape)")
        outs.append(f"out_{o}")
    outside, singular = check_groups(prog)
    lines.append(f"    status = _status(shape, valid, ({''.join(n + ', ' for n in ins)}), "
                 f"({''.join(o + ', ' for o in outs)}), "
                 f"({''.join(s.name + ', ' for s in outside)}), "
                 f"({''.join(s.name + ', ' for s in singular)}))")
    lines.append(f"    return {', '.join(outs)}, status")
    return "\n".join(lines)


def generate_python(programs: list, prefix: str, version: str, sympy_version: str,
                    style: Style = ORTHOGLIDE_STYLE) -> dict[str, str]:
    """``{prefix}.py``: one function per program, all vectorised."""
    import textwrap

    specs = [p.spec for p in programs]
    banner = banner_lines(version, sympy_version, "Python (numpy)", specs, style)
    banner += [""] + textwrap.wrap(style.status(True), 92)
    banner += ["Every function returns its outputs as float arrays of the broadcast input shape,",
               "then the status flags (numpy.int8) per sample."]
    text = ['"""' + banner[0], *banner[1:], '"""', _helpers(style.statuses).rstrip(), ""]
    named = {}
    for prog in programs:
        spec = prog.spec if isinstance(prog, Program) else prog.body.spec
        named.update({const.name: const for const in spec.named_constants})
    for const in named.values():
        text += ["", *("# " + ln for ln in textwrap.wrap(const.comment, 90)),
                 f"{const.name} = {const.value!r}"]
    for prog in programs:
        text += ["", _function(prog) if isinstance(prog, Program) else _newton_function(prog),
                 ""]
    names = ", ".join(repr(p.spec.name) for p in programs)
    codes = ", ".join(repr(n) for _, n in style.statuses)
    text.append(f"\n__all__ = [{names}, {codes}]")
    return {f"{prefix}.py": "\n".join(text) + "\n"}
