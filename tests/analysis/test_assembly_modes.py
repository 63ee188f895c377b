"""Assembly modes in joint space: the 3-RPR's singular curves over Q(h), their section at
rho1 = 14.98, the exact mode counts against the certified solver, and the CLI.

The joint-singularity elimination (~20-45 s with msolve) runs once, into a disk cache shared by
this module (the CLI tests read it back through ``ORTHOGLIDE_CAS_CACHE``).
"""

from __future__ import annotations

import json
import os
from fractions import Fraction
from pathlib import Path

import flint
import pytest
import sympy as sp
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from orthoglide_cas.algebra.cache import Cache
from orthoglide_cas.analysis.assembly_modes import (
    FieldPolynomial,
    count_real_modes,
    grid,
    joint_singularity,
    real_mode_count,
    singular_section,
)
from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.cli import main
from orthoglide_cas.kinematics import singularity, solvers
from orthoglide_cas.mechanism import RealAlgebraic
from orthoglide_cas.mechanisms import ORTHOGLIDE, RPR3
from orthoglide_cas.mechanisms.rpr3 import dkp_univariate, field_norm, field_real_roots

H = RPR3.symbols["b3y"]
ALG = RPR3.params["b3y"]
A_LEAD, Q_NUM = ALG.coeffs[2], -ALG.coeffs[0]  # minpoly a h^2 - q
H2 = Fraction(Q_NUM, A_LEAD)  # h^2 = q / a, exactly
RHO1 = "14.98"
#: joint vectors and their number of real assembly modes (6, 4, 2 and 0)
COUNTS = [(("14.98", "15.38", "12"), 6), (("15", "15", "15"), 6), (("16", "20", "12"), 4),
          (("14.98", "10", "12"), 4), (("5", "25", "20"), 2), (("14.98", "30", "30"), 2),
          (("2", "20", "10"), 0), (("14.98", "25", "5"), 0)]


@pytest.fixture(scope="module")
def cache_dir(tmp_path_factory):
    """``$ORTHOGLIDE_CAS_CACHE`` when set (a persistent cache makes reruns fast), else a fresh
    directory for this module."""
    env = os.environ.get("ORTHOGLIDE_CAS_CACHE")
    return Path(env) if env else tmp_path_factory.mktemp("elimination-cache")


@pytest.fixture(scope="module")
def js(cache_dir):
    """The joint-singularity projection over Q(b3y): once (engine auto, as the CLI)."""
    return joint_singularity(RPR3, engine="auto", cache=Cache(cache_dir))


@pytest.fixture(scope="module")
def P(js):
    (poly,) = js.polynomials
    return poly


@pytest.fixture(scope="module")
def section():
    return singular_section(RPR3, "rho1", RHO1)


# ----------------------------------------------------------------------------------------
# the polynomial over Q(h)
# ----------------------------------------------------------------------------------------

def test_joint_singularity_over_q_h_degree_terms_irreducible(js, P):
    assert [sp.expand(m - ALG.minpoly(H)) for m in js.minimal_polynomials] == [0]
    assert [v.name for v in P.variables] == ["rho1", "rho2", "rho3"] and P.h == H
    assert (P.degree, P.terms) == (24, 907)
    assert max(m[-1] for m in P.int_poly) == 1  # reduced: P0 + h P1
    assert [len(p) for p in P.parts] == [455, 452]
    assert all(e % 2 == 0 for m in P.int_poly for e in m[:3])  # a polynomial in the rho_i^2
    assert P.irreducible and P.factor_method.startswith("Trager: the norm is irreducible")
    assert (max(sum(m) for m in P.norm), len(P.norm)) == (48, 2925)
    assert len(P.norm_factors) == 1 and P.norm_factors[0][1] == 1
    assert P.field == "Q(b3y), 806560000*b3y**2 - 208982941167 = 0, b3y in [16, 17]"


def _times(f: dict, g: dict) -> dict:
    out: dict = {}
    for m, a in f.items():
        for n, b in g.items():
            k = tuple(i + j for i, j in zip(m, n, strict=True))
            out[k] = out.get(k, 0) + a * b
    return out


def test_trager_norm_is_p_times_its_conjugate(P):
    """N = Res_h(P, minpoly) equals P * P(-h) (reduced by h^2 = q/a) up to a constant."""
    conj = P.conjugate()
    assert conj.int_poly != P.int_poly
    ctx = flint.fmpz_mpoly_ctx.get(("rho1", "rho2", "rho3", "b3y"), "lex")
    prod = ctx.from_dict(P.int_poly) * ctx.from_dict(conj.int_poly)
    product = FieldPolynomial.from_dict(prod.to_dict(), P.variables, P.algebraic)
    assert not product.has_h  # h-free: the conjugate pair multiplies into Q[rho]
    assert {m[:3]: c for m, c in product.int_poly.items()} == P.norm
    # and the closed form of the resultant for a quadratic h: a P0^2 - q P1^2
    ctx3 = flint.fmpz_mpoly_ctx.get(("rho1", "rho2", "rho3"), "lex")
    p0, p1 = (ctx3.from_dict(p) for p in P.parts)
    closed = A_LEAD * p0**2 - Q_NUM * p1**2
    assert FieldPolynomial.from_dict(closed.to_dict(), P.variables).int_poly == P.norm


SQRT2 = (sp.Symbol("h"), RealAlgebraic.sqrt(2, 1, 2))
_coef = st.integers(-3, 3)


def _small(u, v, h, data) -> sp.Expr:
    mons = [1, u, v, u * v, u**2, v**2]
    return sum(data[i] * m for i, m in enumerate(mons)) + h * sum(
        data[6 + i] * m for i, m in enumerate(mons[:3]))


@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(_coef, min_size=9, max_size=9), st.lists(_coef, min_size=9, max_size=9))
def test_trager_factors_a_product_over_q_sqrt2(a, b):
    """P = F G over Q(sqrt 2): the factors found multiply back to P, each irreducible."""
    u, v = sp.symbols("u v")
    h = SQRT2[0]
    F, G = _small(u, v, h, a), _small(u, v, h, b)
    if sp.Poly(F, u, v).total_degree() < 1 or sp.Poly(G, u, v).total_degree() < 1:
        return
    poly = FieldPolynomial.from_expr(sp.expand(F * G), (u, v), SQRT2)
    facs = poly.factors
    assert sum(m for _f, m in facs) >= 2
    back = {(0, 0, 0): 1}
    for f, m in facs:
        for _ in range(m):
            back = _times(back, f)
        assert FieldPolynomial(f, (u, v), SQRT2).irreducible
    assert FieldPolynomial.from_dict(back, (u, v), SQRT2).associated(poly)
    # the norm is the product of the factors' norms (up to a constant)
    norm = {(0, 0): 1}
    for f, m in facs:
        for _ in range(m):
            norm = _times(norm, FieldPolynomial(f, (u, v), SQRT2).norm)
    assert FieldPolynomial.from_dict(norm, (u, v)).int_poly == poly.norm


def test_orthoglide_joint_singularity_is_epsilon():
    js = joint_singularity(ORTHOGLIDE, cache=False)
    assert js.elimination.int_polys == singularity.epsilon(310).int_polys
    (p,) = js.polynomials
    assert p.field == "Q" and sp.expand(p.expr - singularity.epsilon(310).generators[0]) == 0
    assert p.irreducible and not js.minimal_polynomials


# ----------------------------------------------------------------------------------------
# P vanishes at the joints of singular poses: exact arithmetic in Q(h)[x] / (det A(x))
# ----------------------------------------------------------------------------------------

class Qh:
    """c0 + c1 h in Q(h), h^2 = q/a (fmpq coordinates)."""

    __slots__ = ("c0", "c1")

    def __init__(self, c0, c1=0):
        self.c0, self.c1 = flint.fmpq(c0), flint.fmpq(c1)

    def __add__(self, o):
        return Qh(self.c0 + o.c0, self.c1 + o.c1)

    def __sub__(self, o):
        return Qh(self.c0 - o.c0, self.c1 - o.c1)

    def __mul__(self, o):
        h2 = flint.fmpq(H2.numerator, H2.denominator)
        return Qh(self.c0 * o.c0 + self.c1 * o.c1 * h2, self.c0 * o.c1 + self.c1 * o.c0)

    def inverse(self):
        h2 = flint.fmpq(H2.numerator, H2.denominator)
        d = self.c0 * self.c0 - self.c1 * self.c1 * h2
        return Qh(self.c0 / d, -self.c1 / d)

    def is_zero(self):
        return self.c0 == 0 and self.c1 == 0


def _poly_in_x_h(expr, x) -> list[Qh]:
    """A polynomial in (x, h) with rational coefficients as [Qh] coefficients of x^k."""
    poly = sp.Poly(sp.expand(expr), x, H, domain=sp.QQ)
    if poly.is_zero:
        return []
    deg = poly.degree(x)
    out = [Qh(0) for _ in range(deg + 1)]
    for (i, j), c in poly.terms():
        c = flint.fmpq(int(c.p), int(c.q))
        power = Qh(c)
        for _ in range(j):
            power = power * Qh(0, 1)
        out[i] = out[i] + power
    return out


class Ring:
    """Q(h)[x] / (x^2 + p x + r): pairs (u, v) = u + v x."""

    def __init__(self, detA: list[Qh]):
        assert len(detA) == 3 and not detA[2].is_zero()
        inv = detA[2].inverse()
        self.p, self.r = detA[1] * inv, detA[0] * inv

    def mul(self, a, b):
        u = a[0] * b[0]
        w = a[1] * b[1]  # x^2 = -p x - r
        v = a[0] * b[1] + a[1] * b[0]
        return (u - w * self.r, v - w * self.p)

    def from_poly(self, coeffs: list[Qh]):
        out, power = (Qh(0), Qh(0)), (Qh(1), Qh(0))
        for c in coeffs:
            out = (out[0] + c * power[0], out[1] + c * power[1])
            power = self.mul(power, (Qh(0), Qh(1)))
        return out


def _value_at_singular_poses(P, y, t) -> tuple:
    """P(rho(x)) in Q(h)[x]/(det A(x)) at y and (c, s) = the rational point of parameter t."""
    x, yy, c, s = RPR3.pose
    cc, ss = (1 - t * t) / (1 + t * t), 2 * t / (1 + t * t)
    point = {yy: sp.Rational(y), c: sp.Rational(cc), s: sp.Rational(ss)}
    detA = _poly_in_x_h(RPR3.over_q(RPR3.det_A_symbolic).xreplace(point), x)
    ring = Ring(detA)
    squares = [ring.from_poly(_poly_in_x_h(RPR3.over_q(r**2 - f).xreplace(point), x))
               for r, f in zip(RPR3.joints, RPR3.constraints, strict=True)]
    powers = []
    for sq in squares:  # rho_i^(2k), k <= 12
        pw = [(Qh(1), Qh(0))]
        for _ in range(12):
            pw.append(ring.mul(pw[-1], sq))
        powers.append(pw)
    total = (Qh(0), Qh(0))
    for (e1, e2, e3, j), coeff in P.int_poly.items():
        term = ring.mul(ring.mul(powers[0][e1 // 2], powers[1][e2 // 2]), powers[2][e3 // 2])
        k = Qh(coeff, 0) if j == 0 else Qh(0, coeff)
        total = (total[0] + k * term[0], total[1] + k * term[1])
    disc = [complex(float(z.c0) + float(z.c1) * float(ALG.value), 0) for z in detA]
    real = (disc[1] ** 2 - 4 * disc[0] * disc[2]).real >= 0
    return total, real


@pytest.mark.parametrize("y, t", [(Fraction(-134, 100), Fraction(11, 20)),
                                  (Fraction(3), Fraction(1, 3)),
                                  (Fraction(7, 2), Fraction(-2, 5))])
def test_p_vanishes_exactly_at_the_joints_of_singular_poses(P, y, t):
    (u, v), real = _value_at_singular_poses(P, y, t)
    assert u.is_zero() and v.is_zero()  # at both roots x of det A = 0: an identity mod det A
    assert real  # real singular poses (the joints are the real sqrt of the squares)


def test_p_does_not_vanish_at_regular_poses(P):
    # the home pose (regular: the mechanism checks det A != 0 there exactly): P(rho) != 0
    x, y, c, s = RPR3.pose
    point = {x: sp.Rational("14.92"), y: sp.Rational("-1.34"), c: sp.Rational(279, 521),
             s: sp.Rational(440, 521)}
    assert RPR3.over_q(RPR3.det_A_symbolic).xreplace(point) != 0
    # the squared joints are in Q(h): a + b h
    squares = []
    for r, f in zip(RPR3.joints, RPR3.constraints, strict=True):
        poly = sp.Poly(RPR3.over_q(r**2 - f).xreplace(point), H)
        value = Qh(0)
        for (j,), v in poly.terms():
            term = Qh(flint.fmpq(int(v.p), int(v.q)))
            for _ in range(j):
                term = term * Qh(0, 1)  # h^2 = q/a
            value = value + term
        squares.append(value)
    total = Qh(0)
    for (e1, e2, e3, j), coeff in P.int_poly.items():
        term = Qh(coeff) if j == 0 else Qh(0, coeff)
        for sq, e in zip(squares, (e1, e2, e3), strict=True):
            for _ in range(e // 2):
                term = term * sq
        total = total + term
    assert not total.is_zero()


def test_p_vanishes_at_random_singular_poses(P):
    """Hypothesis draws (y, t); P is not an argument of the drawn function (its repr is huge)."""

    @settings(max_examples=4, deadline=None, suppress_health_check=[HealthCheck.too_slow])
    @given(st.fractions(-5, 5, max_denominator=7), st.fractions(-3, 3, max_denominator=5))
    def check(y, t):
        c, s = (1 - t * t) / (1 + t * t), 2 * t / (1 + t * t)
        detA = _poly_in_x_h(RPR3.over_q(RPR3.det_A_symbolic).xreplace(
            {RPR3.pose[1]: sp.Rational(y), RPR3.pose[2]: sp.Rational(c),
             RPR3.pose[3]: sp.Rational(s)}), RPR3.pose[0])
        if len(detA) != 3 or detA[2].is_zero():
            return  # det A not quadratic in x there (identically 0 at y = 0, phi = 0)
        (u, v), _real = _value_at_singular_poses(P, y, t)
        assert u.is_zero() and v.is_zero()

    check()


# ----------------------------------------------------------------------------------------
# the section at rho1 = 14.98
# ----------------------------------------------------------------------------------------

def test_section_routes_agree(P, section):
    by_poly = P.restrict({"rho1": Fraction(RHO1)})
    assert section.route == "elimination" and section.free == ("rho2", "rho3")
    assert section.polynomial.int_poly == by_poly.int_poly  # both primitive: equal
    assert (section.polynomial.degree, section.polynomial.terms) == (24, 180)
    assert section.polynomial.irreducible
    norm = section.polynomial.norm
    assert (max(sum(m) for m in norm), len(norm)) == (48, 325)
    via = singular_section(RPR3, "rho1", RHO1, via="polynomial")  # memoised: no elimination
    assert via.polynomial.int_poly == section.polynomial.int_poly


def test_section_points_lie_on_the_curve_of_h_not_of_its_conjugate(section):
    poly = section.polynomial
    conj = poly.conjugate()
    pts = section.points("rho2", [Fraction(10), Fraction("15.38"), Fraction(25)])
    assert len(pts) > 20 and {a for a, _r in pts} == {10, Fraction("15.38"), 25}
    saved = flint.ctx.prec
    try:
        flint.ctx.prec = 128
        h = ALG.ball()
        for a, r in pts:
            for p, want in ((poly, True), (conj, False)):
                val = flint.arb(0)
                for (e2, e3, j), c in p.int_poly.items():
                    term = flint.arb(c) * flint.arb(flint.fmpq(a.numerator, a.denominator))**e2
                    for _ in range(e3):
                        term *= r
                    for _ in range(j):
                        term *= h
                    val += term
                assert val.contains(0) == want
    finally:
        flint.ctx.prec = saved


def test_section_real_roots_match_the_norm_split(section):
    """The roots of the norm over Q split into those of h and those of -h."""
    line = section.line("rho2", "15.38")
    mine = line.real_roots()
    other = line.conjugate().real_roots()
    terms = {(m[0], 0): c for m, c in line.norm.items()}
    everyone = field_real_roots(terms)
    assert len(mine) + len(other) == len(everyone)
    assert [round(float(r.mid()), 4) for r in mine if r > 0] == \
        [1.6038, 1.8976, 11.2811, 21.449, 25.3615, 37.9917]


# ----------------------------------------------------------------------------------------
# counts: exact univariate, certified solver
# ----------------------------------------------------------------------------------------

@pytest.mark.parametrize("rho, n", COUNTS)
def test_counts_equal_the_univariate_and_the_certified_solver(rho, n):
    assert real_mode_count(RPR3, rho) == n
    assert len(dkp_univariate(RPR3, rho).real_roots()) == n
    sols = solvers.dkp_solutions(RPR3, [float(v) for v in rho])
    assert len(sols) == n and all(s.proved for s in sols)


def test_a_grid_against_the_certified_solver():
    mc = count_real_modes(RPR3, "rho1", RHO1, grid(8, 24, 4), grid(4, 28, 8))
    assert mc.free == ("rho2", "rho3") and mc.counts.shape == (5, 4)
    assert set(mc.table()) == {0, 2, 4, 6} and mc.table()[6] >= 1
    check = mc.check()
    assert check.ok and len(check.indices) == 20 and check.mismatches == []


@pytest.fixture(scope="module")
def coarse():
    return count_real_modes(RPR3, "rho1", RHO1, grid(1, 33, 1), grid(1, 33, 1))


def test_count_changes_only_across_the_singular_curve(section, coarse):
    c = coarse.counts
    changed = 0
    for i in range(c.shape[0]):
        for j in range(c.shape[1]):
            for di, dj in ((1, 0), (0, 1)):
                if i + di >= c.shape[0] or j + dj >= c.shape[1]:
                    continue
                p = (coarse.grid_a[i], coarse.grid_b[j])
                q = (coarse.grid_a[i + di], coarse.grid_b[j + dj])
                if c[i, j] != c[i + di, j + dj]:
                    changed += 1
                    assert section.roots_between(p, q), (p, q)
    assert changed > 50
    assert {int(v) for v in c.ravel()} == {0, 2, 4, 6}


@settings(max_examples=25, deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(st.fractions(1, 33, max_denominator=4), st.fractions(1, 33, max_denominator=4),
       st.fractions(1, 33, max_denominator=4), st.booleans())
def test_no_root_on_a_segment_means_the_same_count(section, a, b, c, horizontal):
    p, q = ((a, b), (c, b)) if horizontal else ((a, b), (a, c))
    if section.roots_between(p, q):
        return
    counts = [real_mode_count(RPR3, (Fraction(RHO1), *pt)) for pt in (p, q)]
    assert counts[0] == counts[1]


def test_the_univariate_count_is_faster_than_the_certified_solver(coarse):
    # measured per point: the exact count ~1.5 ms, the certified solver ~0.1-0.3 s
    assert coarse.seconds_per_point < 0.05


def test_count_errors_are_input_errors():
    with pytest.raises(InputError, match="no DKP univariate"):
        count_real_modes(ORTHOGLIDE, "rho1", 300, [300], [300])
    with pytest.raises(InputError, match="no joint 'rho7'"):
        count_real_modes(RPR3, "rho7", 1, [1], [1])
    with pytest.raises(InputError, match="empty range"):
        grid(3, 1, 1)
    with pytest.raises(InputError):
        singular_section(RPR3, "rho1", "fourteen")


def test_field_real_roots_over_q_counts_like_sympy():
    u = sp.Symbol("u")
    for poly in (u**6 - 7 * u**4 + 3 * u - 1, (u - 1) ** 2 * (u + 2), u**4 + 1):
        p = sp.Poly(poly, u)
        terms = {(int(i), 0): int(c) for (i,), c in p.terms()}
        assert len(field_real_roots(terms)) == len(set(sp.real_roots(p)))
    h = RealAlgebraic.sqrt(2, 1, 2)
    assert str(field_norm({(1, 0): 1, (0, 1): -1}, h)) == "x^2 + (-2)"


# ----------------------------------------------------------------------------------------
# the command line
# ----------------------------------------------------------------------------------------

def run(capsys, *argv):
    try:
        status = main(list(argv))
    except SystemExit as exc:
        status = exc.code
    out = capsys.readouterr()
    return status, out.out, out.err


@pytest.fixture
def shared_cache(cache_dir, js, monkeypatch):
    monkeypatch.setenv("ORTHOGLIDE_CAS_CACHE", str(cache_dir))
    return cache_dir


def test_cli_eliminate_joint_singularity_over_q_h(capsys, shared_cache, P):
    status, out, err = run(capsys, "eliminate", "joint-singularity", "--robot", "3rpr",
                           "--json")
    assert status == 0, err
    doc = json.loads(out)
    facts = doc["facts"]
    assert facts["over"] == P.field and doc["parts"] == {}
    assert facts["polynomial"]["degree"] == 24 and facts["polynomial"]["terms"] == 907
    assert facts["polynomial"]["factors over the field"].startswith("irreducible (Trager")
    assert facts["norm over Q"]["degree"] == 48 and facts["norm over Q"]["terms"] == 2925
    assert facts["norm over Q"]["factors over Q"] == "irreducible"
    assert facts["elimination"]["cached"] is True
    names = {s.name: s for s in (*RPR3.joints, H)}
    full = sp.sympify(facts["polynomial"]["derived"], locals=names)
    assert sp.expand(full - P.expr) == 0
    status, out, err = run(capsys, "eliminate", "joint-singularity", "--robot", "3rpr")
    assert status == 0, err
    assert "over: Q(b3y), 806560000*b3y**2 - 208982941167 = 0, b3y in [16, 17]" in out
    assert "polynomial.degree: 24" in out and "polynomial.terms: 907" in out
    assert "norm over Q.degree: 48" in out
    assert max(len(line) for line in out.splitlines()) < 400  # the 907 terms are not printed


@pytest.mark.parametrize("flag", ["--verify", "--latex"])
def test_cli_eliminate_verify_and_latex_over_q_h_are_refused_before_eliminating(capsys, flag):
    status, _, err = run(capsys, "eliminate", "joint-singularity", "--robot", "3rpr", flag)
    assert status == 2 and "over Q(b3y)" in err and len(err.strip().splitlines()) == 1


@pytest.mark.parametrize("name, n", [("pose-singularity", 2), ("serial-singularity", 2)])
def test_cli_eliminate_pose_and_serial_singularity_of_the_3rpr(capsys, name, n):
    status, out, err = run(capsys, "eliminate", name, "--robot", "3rpr", "--no-cache",
                           "--json")
    assert status == 0, err
    facts = json.loads(out)["facts"]
    keys = [k for k in facts if k.startswith("polynomial")]
    assert len(keys) == n and facts["over"].startswith("Q(b3y)")
    assert facts["polynomial 2"]["form"] == "in Q[x, y, c, s] (no b3y)"  # c^2 + s^2 - 1


def test_cli_sections_counts_check_and_figure(capsys, tmp_path):
    png = tmp_path / "section.png"
    status, out, err = run(capsys, "sections", "--robot", "3rpr", "--range", "10", "20", "8",
                           "16", "--step", "2", "--check", "4", "--output", str(png),
                           "--no-cache")
    assert status == 0, err
    assert "degree 24, 180 terms, irreducible" in out and "6 modes:" in out
    assert "all agree, every solution proved" in out
    assert png.read_bytes()[:4] == b"\x89PNG"
    status, out, err = run(capsys, "sections", "--range", "15", "16", "11", "13", "--step",
                           "1", "--check", "all", "--json", "--no-cache")
    assert status == 0, err
    doc = json.loads(out)
    assert doc["joint"] == "rho1" and doc["value"] == "749/50"
    assert doc["check"]["ok"] and doc["check"]["points"] == 6
    counts = doc["modes"]["counts"]
    assert len(counts) == 2 and len(counts[0]) == 3 and counts[1][1] in (4, 6)
    assert doc["section"]["degree"] == 24 and doc["section"]["irreducible"] is True


@pytest.mark.parametrize("argv, fragment", [
    (["--joint", "rho4=1"], "no joint 'rho4'"),
    (["--joint", "rho1=abc"], "--joint rho1"),
    (["--joint", "rho1"], "--joint must be NAME=VALUE"),
    (["--range", "5", "1", "0", "1"], "empty range"),
    (["--range", "1", "2", "1", "x"], "--range"),
    (["--step", "0"], "--step must be positive"),
    (["--robot", "orthoglide"], "no DKP univariate"),
    (["--robot", "linear_delta"], "no DKP univariate"),
    (["--check", "-1"], "--check"),
    (["--output", "figure.txt"], "--output must end in .png"),
    (["--dpi", "0"], "--dpi"),
])
def test_cli_sections_bad_input_is_one_line_and_status_2(capsys, argv, fragment):
    status, out, err = run(capsys, "sections", *argv)
    assert status == 2 and fragment in err, err
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err


def test_the_docs_figure_exists():
    path = Path(__file__).resolve().parents[2] / "docs" / "_static" / "rpr3_section.png"
    assert path.read_bytes()[:4] == b"\x89PNG"
    assert os.path.getsize(path) > 10_000
