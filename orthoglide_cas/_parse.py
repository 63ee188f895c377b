"""A strict parser of polynomial text into sympy expressions (private to :mod:`mechanism`).

:func:`orthoglide_cas.elimination._poly.parse_polynomial` reads *expanded* polynomials and
normalises them (primitive, positive leading coefficient), which would change the sign of a
constraint ``F_i`` and so its working-mode label; a mechanism file needs parentheses and the
coefficients exactly as written.  This recursive-descent parser accepts

* integers and decimals (``310``, ``0.5``), kept exact;
* names from a given set (anything else is an error naming the name);
* ``+ - * /`` and parentheses, ``^`` or ``**`` with a non-negative integer exponent;
  ``/`` only by a non-zero constant, so the result is always a polynomial.

Nothing is evaluated: tokens become ``sympy.Integer``/``Rational``/``Symbol`` and are combined
by ``sympy.Add``/``Mul``/``Pow``.  Text length, nesting depth, exponents and the total degree
are bounded, so no input can exhaust memory.

Examples
--------
>>> import sympy as sp
>>> x, l = sp.symbols("x l")
>>> parse("(x - 1/2)^2 - l^2", {"x": x, "l": l})
-l**2 + (x - 1/2)**2
"""

from __future__ import annotations

import re
from fractions import Fraction

import sympy as sp

__all__ = ["parse", "MAX_TEXT", "MAX_DEPTH", "MAX_DEGREE"]

#: Longest accepted text, deepest parenthesis nesting, largest total degree.
MAX_TEXT = 20000
MAX_DEPTH = 64
MAX_DEGREE = 64

_TOKEN = re.compile(r"\s*(?:(\d+(?:\.\d+)?)|([A-Za-z_][A-Za-z_0-9]*)|(\*\*|[-+*/^()]))")


def _tokens(text: str) -> list[tuple[str, str]]:
    out, pos = [], 0
    text = text.rstrip()
    while pos < len(text):
        m = _TOKEN.match(text, pos)
        if not m:
            raise ValueError(f"unexpected character {text[pos:].lstrip()[:1]!r} at position "
                             f"{pos}")
        num, name, op = m.groups()
        if num is not None:
            if len(num) > 400:
                raise ValueError("number longer than 400 digits")
            out.append(("num", num))
        elif name is not None:
            out.append(("name", name))
        else:
            out.append(("op", "^" if op == "**" else op))
        pos = m.end()
    return out


class _Parser:
    def __init__(self, tokens, symbols) -> None:
        self.toks, self.i, self.symbols, self.depth = tokens, 0, symbols, 0

    def peek(self):
        return self.toks[self.i] if self.i < len(self.toks) else ("end", "")

    def take(self):
        tok = self.peek()
        self.i += 1
        return tok

    def expr(self):
        value, deg = self.term()
        while self.peek() in (("op", "+"), ("op", "-")):
            op = self.take()[1]
            rhs, rdeg = self.term()
            value = value + rhs if op == "+" else value - rhs
            deg = max(deg, rdeg)
        return value, deg

    def term(self):
        value, deg = self.unary()
        while self.peek() in (("op", "*"), ("op", "/")):
            op = self.take()[1]
            rhs, rdeg = self.unary()
            if op == "*":
                value, deg = value * rhs, deg + rdeg
            else:
                if rdeg != 0 or not rhs.is_Rational:
                    raise ValueError("division only by a number (the result must be a "
                                     "polynomial)")
                if rhs == 0:
                    raise ValueError("division by zero")
                value = value / rhs
            if deg > MAX_DEGREE:
                raise ValueError(f"total degree above {MAX_DEGREE}")
        return value, deg

    def unary(self):
        if self.peek() in (("op", "+"), ("op", "-")):
            op = self.take()[1]
            value, deg = self.unary()
            return (-value if op == "-" else value), deg
        return self.power()

    def power(self):
        base, deg = self.atom()
        if self.peek() == ("op", "^"):
            self.take()
            kind, text = self.take()
            if kind != "num" or "." in text:
                raise ValueError("an exponent must be a non-negative integer")
            if len(text) > 3 or deg * int(text) > MAX_DEGREE:
                raise ValueError(f"total degree above {MAX_DEGREE}")
            base, deg = sp.Pow(base, sp.Integer(int(text))), deg * int(text)
            if self.peek() == ("op", "^"):
                raise ValueError("chained powers a^b^c are ambiguous: add parentheses")
        return base, deg

    def atom(self):
        kind, text = self.take()
        if kind == "num":
            frac = Fraction(text)
            return sp.Rational(frac.numerator, frac.denominator), 0
        if kind == "name":
            if text not in self.symbols:
                raise ValueError(f"unknown symbol {text!r}")
            return self.symbols[text], 1
        if (kind, text) == ("op", "("):
            self.depth += 1
            if self.depth > MAX_DEPTH:
                raise ValueError(f"parentheses nested deeper than {MAX_DEPTH}")
            value = self.expr()
            if self.take() != ("op", ")"):
                raise ValueError("missing ')'")
            self.depth -= 1
            return value
        if kind == "end":
            raise ValueError("the expression ends too early")
        raise ValueError(f"unexpected {text!r}")


def parse(text: str, symbols: dict[str, sp.Symbol]) -> sp.Expr:
    """Parse polynomial ``text`` over the names of ``symbols``; ``ValueError`` if malformed.

    Examples
    --------
    >>> import sympy as sp
    >>> x = sp.Symbol("x")
    >>> parse("2*x^2 - 0.5", {"x": x})
    2*x**2 - 1/2
    >>> parse("x^2 + y", {"x": x})
    Traceback (most recent call last):
    ...
    ValueError: unknown symbol 'y'
    >>> parse("1/x", {"x": x})
    Traceback (most recent call last):
    ...
    ValueError: division only by a number (the result must be a polynomial)
    """
    if not isinstance(text, str):
        raise ValueError(f"expected text, got a {type(text).__name__}")
    if len(text) > MAX_TEXT:
        raise ValueError(f"text longer than {MAX_TEXT} characters")
    toks = _tokens(text)
    if not toks:
        raise ValueError("empty expression")
    parser = _Parser(toks, symbols)
    value, _deg = parser.expr()
    if parser.i != len(toks):
        raise ValueError(f"unexpected {parser.peek()[1]!r} after a complete expression "
                         "(write * for a product)")
    return value
