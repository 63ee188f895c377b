"""The strict polynomial parser and user number text (issue 20): every input it cannot handle
is refused fast, with the limit in the message, before anything large is built."""

from __future__ import annotations

import math
from fractions import Fraction

import flint
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from orthoglide_cas.algebra.factor import factor_mpoly
from orthoglide_cas.base import limits
from orthoglide_cas.base import parse as _parse
from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.base.numbers import exact_rational, is_decimal_text
from orthoglide_cas.cli import number

x, y, z, r = sp.symbols("x y z r")
SYMS = {"x": x, "y": y, "z": z, "r": r}


@pytest.mark.parametrize("signs", [1, 2, 999, 1000, 5000])
def test_many_unary_signs_are_one_sign(signs):
    # 1000 unary minus signs were a RecursionError; now a run of signs is one sign
    value = _parse.parse("x - " + "-" * signs + "r", SYMS)
    assert sp.expand(value - (x - (-1) ** signs * r)) == 0


def test_constant_tower_is_refused_before_it_is_computed():
    # ((10^999)^999)^999 has ~10^9 digits: refused by its bit bound, not computed
    with pytest.raises(ValueError, match=f"above the limit of {limits.MAX_COEFFICIENT_BITS} "):
        _parse.parse("x - r + ((10^999)^999)^999", SYMS)
    with pytest.raises(ValueError, match="bits"):
        _parse.parse("(10^400*x)^10", SYMS)
    assert _parse.parse("10^400", SYMS) == 10**400  # one big number is fine


def test_dense_power_is_refused_by_its_term_bound():
    # the degree-64 file: (x + y + z - r)^64 expands to 47905 terms of degree 64
    with pytest.raises(ValueError, match="total degree 64 above the limit"):
        _parse.parse("(x + y + z - r)^64", SYMS)
    with pytest.raises(ValueError, match=f"terms, above the limit of {limits.MAX_TERMS}"):
        _parse.parse("(x + y + z - r + 1)^16", SYMS)  # 4845 monomials


def test_degree_limit():
    assert _parse.parse(f"x^{limits.MAX_DEGREE}", SYMS) == x**limits.MAX_DEGREE
    with pytest.raises(ValueError, match="total degree"):
        _parse.parse(f"x^{limits.MAX_DEGREE} * y", SYMS)


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(st.integers(-50, 50), st.integers(1, 9), st.sampled_from("xyzr"),
                          st.integers(0, 3)), min_size=1, max_size=4),
       st.integers(0, 4))
def test_size_bounds_hold(terms, power):
    """The bounds computed before building are upper bounds of the expanded polynomial."""
    text = "(" + " + ".join(f"{a}/{b}*{v}^{e}" for a, b, v, e in terms) + f")^{power}"
    parser = _parse._Parser(_parse.tokens(text), SYMS)
    value, size = parser.expr()
    poly = sp.Poly(sp.expand(value), x, y, z, r, domain=sp.QQ)
    assert poly.total_degree() <= size.deg if not poly.is_zero else True
    assert len(poly.terms()) <= size.terms
    den = math.lcm(*(int(sp.Rational(c).q) for c in poly.coeffs())) if poly.terms() else 1
    assert size.den % den == 0
    for c in poly.coeffs():
        assert abs(sp.Rational(c) * size.den) <= size.num


def test_ordinary_polynomials_still_parse():
    value = _parse.parse("-(x - r)^2 + --y/3 - 0.5", SYMS)
    assert sp.expand(value - (-(x - r) ** 2 + y / 3 - sp.Rational(1, 2))) == 0


@pytest.mark.parametrize("text", ["\u0661\u0662", "\uff11\uff12", "1\u0662", "\u0661/2",
                                  "1_000", "0x10", "１.5"])
def test_non_ascii_digits_refused_as_parameters(text):
    # Python's int()/float()/Fraction() take Arabic-Indic and fullwidth digits; the cache does
    # not: one rule, ASCII digits only, for every number a user gives
    assert Fraction(int("12")) == 12
    with pytest.raises(InputError, match="must be an integer, a decimal or a fraction"):
        exact_rational(text, "--param l")
    assert not is_decimal_text(text)


@pytest.mark.parametrize("text", ["\u0661\u0662", "\uff11\uff12"])
def test_non_ascii_digits_refused_on_the_command_line(text):
    import argparse

    with pytest.raises(argparse.ArgumentTypeError, match="not a number"):
        number(text)
    assert number("12") == 12.0


def test_unicode_digits_in_a_polynomial():
    with pytest.raises(ValueError, match="unexpected character"):
        _parse.parse("x - \u0661\u0662", SYMS)


def test_factor_with_big_coefficients():
    # python-flint 0.9's fmpz_mpoly.factor raises OverflowError sorting two factors of the
    # same shape with coefficients beyond 2^31 (a leg length l = 1e10); the helper does not
    ctx = flint.fmpz_mpoly_ctx.get(("x", "y"), "lex")
    gx, gy = ctx.gens()
    big = 10**10
    poly = -3 * (gx**2 - big**2) ** 2 * (gy**2 - big**2)
    content, factors = factor_mpoly(poly)
    product = ctx.from_dict({(0, 0): content})
    for f, m in factors:
        product *= f**m
    assert product == poly
    assert sorted(str(f) for f, _ in factors) == sorted(
        str(f) for f in (gx - big, gx + big, gy - big, gy + big))
