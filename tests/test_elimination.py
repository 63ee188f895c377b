"""The elimination engines: agreement, exactness, the generator (not a multiple), the CLI."""

from __future__ import annotations

import json
import shutil

import flint
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from orthoglide_cas import singularity as sg
from orthoglide_cas.cli import main
from orthoglide_cas.elimination import (
    ENGINES,
    available_engines,
    eliminate,
    membership,
    to_int_polys,
    verify_generator,
)
from orthoglide_cas.elimination._poly import format_polynomial, parse_polynomial
from orthoglide_cas.model import RHO_SYMBOLS, X_SYMBOLS, constraints
from orthoglide_cas.projections import C, S, circle_system, projection
from orthoglide_cas.trajectory import Circle, paper_trajectories

HAVE_SINGULAR = shutil.which("Singular") is not None
needs_singular = pytest.mark.skipif(not HAVE_SINGULAR,
                                    reason="Singular not on PATH (Debian package 'singular')")
ENGINES_HERE = available_engines()
a, b, t, u, v = sp.symbols("a b t u v")


@pytest.mark.parametrize("engine", ENGINES_HERE)
def test_twisted_cubic_and_circle(engine):
    # (t², t³) parametrises y² = x³; (c, s) = ((1-t²)/(1+t²), 2t/(1+t²)) the unit circle.
    res = eliminate([a - t**2, b - t**3], [t], [a, b], engine=engine)
    assert res.generators == (a**3 - b**2,)
    circle = eliminate([a * (1 + t**2) - (1 - t**2), b * (1 + t**2) - 2 * t], [t], [a, b],
                       engine=engine)
    # b t² - 2t + b is quadratic in t but not monic: the norm route must not take it.
    assert circle.generators == (a**2 + b**2 - 1,)


def test_unknown_engine_and_bad_input():
    with pytest.raises(ValueError, match="unknown engine"):
        eliminate([a - t], [t], engine="maple")
    with pytest.raises(ValueError, match="not a polynomial"):
        eliminate([a - sp.sin(t)], [t])


@pytest.mark.parametrize("engine", [e for e in ENGINES_HERE if e != "flint"])
@pytest.mark.parametrize("name,l", [("epsilon", 310), ("epsilon", None), ("xi", None),
                                    ("dkp", 310), ("dkp", None)])
def test_engines_agree_on_projections(engine, name, l):
    ref = projection(name, l=l, engine="flint")
    other = projection(name, l=l, engine=engine)
    for part in ref.parts:
        assert ref.parts[part].int_polys == other.parts[part].int_polys, part


def test_sympy_xi_l310_agrees_with_flint():
    # f5b finishes ξ(X) for l = 310 in seconds; sympy's default Buchberger does not.
    assert sg.xi(310, "sympy").int_polys == sg.xi(310, "flint").int_polys


@pytest.mark.parametrize("l", [310, None])
def test_sympy_agrees_on_serial_workspace(l):
    # det(B) → ρ is left to Singular: sympy needs ~30 s there.
    assert sg.serial_workspace(l, "sympy").int_polys == sg.serial_workspace(l).int_polys


@needs_singular
@pytest.mark.parametrize("l", [310, None])
def test_singular_agrees_on_xi_and_serial(l):
    assert sg.xi(l, "singular").int_polys == sg.xi(l).int_polys
    assert sg.serial_workspace(l, "singular").int_polys == sg.serial_workspace(l).int_polys


@needs_singular
def test_singular_agrees_on_serial_joint():
    # sympy needs ~30 s here, so only flint and Singular are compared.
    assert sg.serial_joint(310, "singular").int_polys == sg.serial_joint(310).int_polys


@pytest.mark.parametrize("engine", [e for e in ENGINES_HERE if e != "flint"])
@pytest.mark.parametrize("name", sorted(paper_trajectories()))
def test_engines_agree_on_trajectories(engine, name):
    circle = paper_trajectories()[name]
    ref = projection("trajectory", circle=circle, l=310, engine="flint", samples=0)
    other = projection("trajectory", circle=circle, l=310, engine=engine, samples=0)
    for part in ("upsilon", "curve"):
        assert ref.parts[part].int_polys == other.parts[part].int_polys


@pytest.mark.parametrize("l", [310, None])
@pytest.mark.parametrize("which", ["xi", "serial_workspace"])
def test_flint_norm_route_equals_groebner_route(l, which):
    polys = [*constraints(None if l is None else l),
             sg.det_a() if which == "xi" else sg.det_b()]
    norm = eliminate(polys, RHO_SYMBOLS, X_SYMBOLS, method="norm")
    gb = eliminate(polys, RHO_SYMBOLS, X_SYMBOLS, method="groebner")
    assert norm.method.endswith("norm") and "groebner" in gb.method
    assert norm.int_polys == gb.int_polys


def _resultant_chain(l=310):
    """The fast candidate: resultants of det(A) with F1, F2, F3 (a multiple of ξ)."""
    names = ("rho1", "rho2", "rho3", "x", "y", "z")
    ctx = flint.fmpz_mpoly_ctx.get(names, "lex")
    gens = (*RHO_SYMBOLS, *X_SYMBOLS)
    f = [ctx.from_dict(p) for p in to_int_polys([*constraints(l), sg.det_a()], gens)]
    r = f[3]
    for i in range(3):
        r = r.resultant(f[i], names[i])
    return sp.Poly.from_dict({tuple(int(e) for e in m[3:]): int(c)
                              for m, c in r.to_dict().items()}, *X_SYMBOLS).as_expr()


def test_resultant_chain_is_a_strict_multiple_and_the_checker_rejects_it():
    xi = sg.xi(310)
    g = xi.generators[0]
    chain = _resultant_chain(310)
    q, r = sp.div(sp.Poly(chain, *X_SYMBOLS), sp.Poly(g, *X_SYMBOLS))
    assert r.is_zero and q.total_degree() > 0  # a strict multiple: degree 24 vs 18
    polys = [*constraints(310), sg.det_a()]
    good = verify_generator(g, polys, RHO_SYMBOLS, X_SYMBOLS)
    assert good == {"member": True, "minimal": True, "divisors_in_ideal": [], "criterion": "norm"}
    bad = verify_generator(chain, polys, RHO_SYMBOLS, X_SYMBOLS)
    assert bad["member"] and not bad["minimal"]


def test_checker_rejects_a_multiple_of_epsilon_and_a_non_member():
    polys = [*constraints(310), sg.det_a()]
    eps = sg.epsilon(310).generators[0]
    assert verify_generator(eps, polys, X_SYMBOLS, RHO_SYMBOLS)["minimal"]
    assert not verify_generator(eps * (RHO_SYMBOLS[0] + 1), polys, X_SYMBOLS,
                                RHO_SYMBOLS)["minimal"]
    assert not verify_generator(eps + 1, polys, X_SYMBOLS, RHO_SYMBOLS)["member"]


small = st.integers(min_value=-4, max_value=4)


@settings(max_examples=25, deadline=None)
@given(st.lists(small, min_size=3, max_size=3), st.lists(small, min_size=4, max_size=4),
       st.integers(-5, 5))
def test_random_parametric_curves_flint_equals_sympy(p, q, t0):
    # x = p(t), y = q(t): flint and sympy agree, and the eliminant vanishes on the curve.
    xp = sum(c * t**i for i, c in enumerate(p)) + t**3
    yq = sum(c * t**i for i, c in enumerate(q)) + t**4
    polys = [a - xp, b - yq]
    r1 = eliminate(polys, [t], [a, b], engine="flint")
    r2 = eliminate(polys, [t], [a, b], engine="sympy")
    assert r1.int_polys == r2.int_polys
    for g in r1.generators:
        assert g.subs({a: xp.subs(t, t0), b: yq.subs(t, t0)}) == 0


@settings(max_examples=40, deadline=None)
@given(st.dictionaries(st.tuples(st.integers(0, 3), st.integers(0, 3)),
                       st.integers(-10**30, 10**30).filter(bool), min_size=1, max_size=6))
def test_polynomial_text_round_trip(poly):
    from orthoglide_cas.elimination._poly import normalize

    text = format_polynomial(poly, ("u", "v"))
    assert parse_polynomial(text, ("u", "v")) == normalize(poly)
    assert sp.Poly(sp.sympify(text.replace("^", "**")), u, v).as_dict() == poly


def test_parser_refuses_code():
    for bad in ("__import__('os')", "x;quit", "2**x", "x^y"):
        with pytest.raises(ValueError):
            parse_polynomial(bad, ("x", "y"))


def test_cli_json_round_trips_through_sympy(capsys):
    assert main(["eliminate", "xi", "--json", "--no-cache"]) == 0
    data = json.loads(capsys.readouterr().out)
    part = data["parts"]["xi"]
    assert part["engine"] == "flint" and part["seconds"] >= 0
    gen = part["generators"][0]
    expr = sp.sympify(gen["polynomial"])
    product = gen["content"] * sp.prod(sp.sympify(f["factor"]) ** f["multiplicity"]
                                       for f in gen["factors"])
    assert sp.expand(expr - product) == 0
    plain = sp.symbols("x y z")  # sympify makes symbols without assumptions
    assert sp.Poly(expr, *plain).total_degree() == gen["degree"] == 18
    assert len(sp.Poly(expr, *plain).terms()) == gen["terms"]


def test_cli_text_latex_and_trajectory(capsys):
    assert main(["eliminate", "epsilon", "--l", "symbolic", "--no-cache"]) == 0
    out = capsys.readouterr().out
    assert "-4*l**2" in out and "-16" in out
    assert main(["eliminate", "xi", "--latex", "--no-cache"]) == 0
    assert r"\left(" in capsys.readouterr().out
    assert main(["eliminate", "trajectory", "--center", "0", "0", "-20", "--radius", "30",
                 "--no-cache", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["facts"]["solutions"] == 8 and data["facts"]["max_abs_difference_mm"] < 1e-9


@pytest.mark.parametrize("argv,needle", [
    (["eliminate", "trajectory", "--l", "symbolic"], "numeric leg length"),
    (["eliminate", "trajectory", "--center", "400", "0", "0"], "inverse kinematics"),
    (["eliminate", "xi", "--center", "0", "0", "0"], "only apply"),
])
def test_cli_bad_input_is_one_line(capsys, argv, needle):
    assert main([*argv, "--no-cache"]) == 2
    err = capsys.readouterr().err
    assert needle in err and len(err.strip().splitlines()) == 1


def test_cli_rejects_bad_length_and_missing_singular(capsys, monkeypatch):
    for bad in ("-3", "1e400"):  # 1e400: a 400-digit integer, unprintable coefficients
        with pytest.raises(SystemExit) as exc:
            main(["eliminate", "xi", "--l", bad])
        assert exc.value.code == 2
    monkeypatch.setattr(shutil, "which", lambda name: None)
    assert main(["eliminate", "xi", "--engine", "singular", "--no-cache"]) == 2
    assert "Singular" in capsys.readouterr().err


def test_engine_registry_names_every_engine():
    assert set(ENGINES) == {"flint", "sympy", "singular"}
    assert circle_system(paper_trajectories()["T3"])[-1] == C**2 + S**2 - 1


def test_a_centre_that_looks_like_a_constant_stays_rational():
    # sympy's nsimplify reads 2.718281828 as E; Ψ must stay a system over Q.
    circle = Circle((2.718281828, 10, -20), 30)
    p = projection("trajectory", circle=circle, l=310, samples=101)
    assert p.facts["max_abs_difference_mm"] < 1e-9
    assert circle_system(circle)[0] == X_SYMBOLS[0] - 30 * S - sp.Rational(679570457, 250000000)


def test_norm_criterion_agrees_with_grevlex_membership():
    # The two membership deciders of verify_generator give the same answers on ξ's system.
    polys = [*constraints(310), sg.det_b()]
    gen = sg.serial_workspace(310).generators[0]
    x = X_SYMBOLS[0]
    for cand, expected in ((gen, True), (gen * x, True), (sp.cancel(gen / (96100 - x**2 -
                            X_SYMBOLS[1]**2)), False)):
        assert membership(cand, polys, (*RHO_SYMBOLS, *X_SYMBOLS)) is expected
    assert verify_generator(gen, polys, RHO_SYMBOLS, X_SYMBOLS)["criterion"] == "norm"
