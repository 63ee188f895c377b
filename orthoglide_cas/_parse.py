"""Polynomial text: the one tokenizer (:func:`tokens`), and the strict parser of user text.

Two front-ends read polynomial text, and they legitimately differ.  :func:`parse` (here; used by
:mod:`orthoglide_cas.mechanism` for constraints, relations and TOML files) reads what a person
wrote: parentheses, decimals, ``/`` by a constant, every name checked against the mechanism's,
and the result a sympy expression kept as written, because normalising it would change the sign
of a constraint ``F_i`` and so its working-mode label.
:func:`orthoglide_cas.elimination._poly.parse_polynomial` reads what msolve and Singular print,
flat sums of hundreds of monomials with coefficients of thousands of digits, straight into
normalised integer dicts without building a sympy object.  Both read their text through
:func:`tokens`, so a number, a name and an operator mean the same to both.

:func:`parse` accepts

* integers and decimals (``310``, ``0.5``, ASCII digits only), kept exact;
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

__all__ = ["parse", "tokens", "Token", "MAX_TEXT", "MAX_DEPTH", "MAX_DEGREE", "MAX_DIGITS"]

#: Longest accepted text, deepest parenthesis nesting, largest total degree, longest number.
MAX_TEXT = 20000
MAX_DEPTH = 64
MAX_DEGREE = 64
MAX_DIGITS = 400

#: ``(kind, text, position)``: kind ``"num"`` (ASCII digits, optionally ``.digits``), ``"name"``
#: or ``"op"`` (one of ``+ - * / ^ ( )``; ``**`` is given as ``^``).
Token = tuple[str, str, int]

_TOKEN = re.compile(r"\s*(?:([0-9]+(?:\.[0-9]+)?)|([A-Za-z_][A-Za-z_0-9]*)|(\*\*|[-+*/^()]))")


def tokens(text: str) -> list[Token]:
    """Split polynomial text into tokens; ``ValueError`` at the first character that is none.

    Examples
    --------
    >>> [kind + ":" + text for kind, text, _ in tokens("x**2 - 1/2")]
    ['name:x', 'op:^', 'num:2', 'op:-', 'num:1', 'op:/', 'num:2']
    >>> tokens("rho1 + 0.5")
    [('name', 'rho1', 0), ('op', '+', 5), ('num', '0.5', 7)]
    >>> tokens("x; quit")
    Traceback (most recent call last):
    ...
    ValueError: unexpected character ';' at position 1
    """
    out, pos, match = [], 0, _TOKEN.match
    text = text.rstrip()
    end = len(text)
    while pos < end:
        m = match(text, pos)
        if not m:
            rest = text[pos:].lstrip()
            raise ValueError(f"unexpected character {rest[:1]!r} at position {end - len(rest)}")
        num, name, op = m.groups()
        start = m.start(m.lastindex)
        if num is not None:
            out.append(("num", num, start))
        elif name is not None:
            out.append(("name", name, start))
        else:
            out.append(("op", "^" if op == "**" else op, start))
        pos = m.end()
    return out


class _Parser:
    def __init__(self, toks, symbols) -> None:
        self.toks, self.i, self.symbols, self.depth = toks, 0, symbols, 0

    def peek(self):
        return self.toks[self.i][:2] if self.i < len(self.toks) else ("end", "")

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
    toks = tokens(text)
    if not toks:
        raise ValueError("empty expression")
    if any(kind == "num" and len(num) > MAX_DIGITS for kind, num, _ in toks):
        raise ValueError(f"number longer than {MAX_DIGITS} digits")
    parser = _Parser(toks, symbols)
    value, _deg = parser.expr()
    if parser.i != len(toks):
        raise ValueError(f"unexpected {parser.peek()[1]!r} after a complete expression "
                         "(write * for a product)")
    return value
