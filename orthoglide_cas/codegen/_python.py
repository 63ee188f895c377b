"""Python target: one standalone module, vectorised with numpy (no sympy at run time)."""

from __future__ import annotations

import sympy as sp
from sympy.printing.numpy import NumPyPrinter
from sympy.printing.precedence import PRECEDENCE

from ._common import banner_lines, check_groups, power, status_text
from ._functions import STATUS_OK, STATUS_OUTSIDE_WORKSPACE, STATUS_SINGULAR, Program


class PythonPrinter(NumPyPrinter):
    """numpy printer: integer powers as products, ``numpy.sqrt`` kept, ``1.0/d``.

    Examples
    --------
    >>> x, y = sp.symbols("x y", real=True)
    >>> PythonPrinter().doprint(x**3 * y + sp.sqrt(y) + 1 / y)
    '(x*(x*x))*y + numpy.sqrt(y) + 1.0/y'
    """

    def _print_Pow(self, expr, rational=False):
        base, exp = expr.base, expr.exp
        if exp == sp.Rational(1, 2):
            return f"numpy.sqrt({self._print(base)})"
        if exp == -1:
            return f"1.0/{self.parenthesize(base, PRECEDENCE['Pow'])}"
        if exp.is_Integer and exp > 1:
            return power(self.parenthesize(base, PRECEDENCE["Pow"]), int(exp), "*")
        raise ValueError(f"the Python printer does not print the power {expr}")


_HELPERS = f'''
# ruff: noqa: E501  (generated expressions are long lines)
import numpy

OK = {STATUS_OK}
OUTSIDE_WORKSPACE = {STATUS_OUTSIDE_WORKSPACE}
SINGULAR = {STATUS_SINGULAR}


def _arrays(*values):
    """Float arrays broadcast to one shape."""
    return numpy.broadcast_arrays(*(numpy.asarray(v, dtype=float) for v in values))


def _full(value, shape):
    return numpy.array(numpy.broadcast_to(value, shape), dtype=float)


def _status(shape, outside=(), singular=()):
    status = numpy.zeros(shape, dtype=numpy.int8)
    for r in outside:
        status |= numpy.where(r >= 0, 0, OUTSIDE_WORKSPACE).astype(numpy.int8)
    for d in singular:
        status |= numpy.where(d != 0, 0, SINGULAR).astype(numpy.int8)
    return status
'''


def _function(prog: Program) -> str:
    spec = prog.spec
    pr = PythonPrinter()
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
    ins = spec.input_names
    lines.append(f"    {', '.join(ins)}{',' if len(ins) == 1 else ''} = _arrays({', '.join(ins)})")
    lines.append(f"    shape = {ins[0]}.shape")
    lines.append('    with numpy.errstate(invalid="ignore", divide="ignore", over="ignore"):')
    for step in prog.steps:
        lines.append(f"        {step.symbol.name} = {pr.doprint(step.expr)}")
    outs = []
    for o, e in zip(spec.outputs, prog.outputs, strict=True):
        lines.append(f"        out_{o} = _full({pr.doprint(e)}, shape)")
        outs.append(f"out_{o}")
    outside, singular = check_groups(prog)
    lines.append(f"    status = _status(shape, ({''.join(s.name + ', ' for s in outside)}), "
                 f"({''.join(s.name + ', ' for s in singular)}))")
    lines.append(f"    return {', '.join(outs)}, status")
    return "\n".join(lines)


def generate_python(programs: list[Program], prefix: str, version: str,
                    sympy_version: str) -> dict[str, str]:
    """``{prefix}.py``: one function per program, all vectorised."""
    import textwrap

    specs = [p.spec for p in programs]
    banner = banner_lines(version, sympy_version, "Python (numpy)", specs)
    banner += [""] + textwrap.wrap(status_text(True), 92)
    banner += ["Every function returns its outputs as float arrays of the broadcast input shape,",
               "then the status flags (numpy.int8) per sample."]
    text = ['"""' + banner[0], *banner[1:], '"""', _HELPERS.rstrip(), ""]
    for prog in programs:
        text += ["", _function(prog), ""]
    names = ", ".join(repr(p.spec.name) for p in programs)
    text.append(f"\n__all__ = [{names}, 'OK', 'OUTSIDE_WORKSPACE', 'SINGULAR']")
    return {f"{prefix}.py": "\n".join(text) + "\n"}
