"""The cuspidal 3-RPR: certified cusps of the section ρ1 = 14.98 and a certified non-singular
change of assembly mode around one (:mod:`orthoglide_cas.analysis.cuspidal`)."""

from __future__ import annotations

import json

import flint
import numpy as np
import pytest
import sympy as sp
from flint import arb

from orthoglide_cas.algebra.balls import eval_terms, hull, sympy_terms
from orthoglide_cas.analysis import cuspidal
from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.cli import main
from orthoglide_cas.kinematics import solvers
from orthoglide_cas.mechanisms import LINEAR_DELTA, ORTHOGLIDE, RPR3

#: What the docs (and /tmp/h2_docs.md) state about the section ρ1 = 14.98.
CUSPS = [(0.84528, 3.77792), (13.85146, 6.26010), (16.02767, 29.56671),
         (17.98855, 26.44618), (30.44913, 26.61916), (31.27613, 16.17845)]
RADIUS, SAMPLES = 0.25, 100


@pytest.fixture(scope="module")
def cusps():
    return cuspidal.cusp_points(RPR3, "rho1", "14.98")


@pytest.fixture(scope="module")
def change(cusps):
    return cuspidal.assembly_mode_change(RPR3, cusps[1], RADIUS, SAMPLES)


@pytest.fixture(scope="module")
def sextic():
    """The symbolic sextic and its t-derivatives, as term lists in (t, ρ1, ρ2, ρ3, h)."""
    uni = cuspidal._symbolic_sextic(RPR3)  # dkp_univariate(RPR3), built once per process
    assert (uni.degree, uni.terms) == (6, 119)
    h = uni.algebraic[0]
    gens = (uni.t, *RPR3.joints, h)
    exprs = [uni.poly]
    for _ in range(3):
        exprs.append(sp.diff(exprs[-1], uni.t))
    return [sympy_terms(e, gens) for e in exprs], uni.algebraic[1]


# -- the cusps ----------------------------------------------------------------------------

def test_section_has_six_certified_cusps_and_nothing_undecided(cusps):
    assert len(cusps) == 6
    assert cusps.undecided == []
    assert len(cusps.rejected) == 4 and all("D(t) = 0" in r["why"] for r in cusps.rejected)
    assert cusps.at_infinity == "none"
    got = [tuple(c.joints[1:]) for c in cusps]
    assert np.allclose(got, CUSPS, atol=1e-5)
    assert all(c.fixed == (0, sp.Rational(1498, 100)) for c in cusps)


def test_each_cusp_is_a_triple_root_in_ball_arithmetic(cusps, sextic):
    terms, alg = sextic
    with _bits(128):
        hb = alg.ball()
        r1 = arb(flint.fmpq(1498, 100))
        for c in cusps:
            box = [hull(*c.box[k]) for k in ("t", "rho2", "rho3")]
            vals = [eval_terms(te, [box[0], r1, box[1], box[2], hb]) for te in terms]
            assert all(v.contains(0) for v in vals[:3]), c.joints  # S = S_t = S_tt = 0
            assert not vals[3].contains(0), c.joints                # S_ttt != 0: a cusp
            # not vacuous: 1e-6 away in t, S_tt excludes 0
            off = [box[0] + 1e-6, r1, box[1], box[2], hb]
            assert not eval_terms(terms[2], off).contains(0)


def test_cusp_pose_is_singular_and_on_the_constraints(cusps):
    bs = cuspidal._ball_system(RPR3)
    for c in cusps:
        Y = [hull(lo, hi) for lo, hi in c.pose_box]
        G = [arb(flint.fmpq(1498, 100)), hull(*c.box["rho2"]), hull(*c.box["rho3"])]
        assert all(v.contains(0) for v in bs.F(Y, G))
        assert bs.det_a(Y, G, splits=0).contains(0)        # the cusp's pose is singular
        assert abs(float(RPR3.det_a(c.pose, c.joints))) < 1e-3


def test_the_horn_holds_two_more_real_modes(cusps):
    c = cusps[1]
    counts = []
    for sign in (1, -1):
        rho = c.joints.copy()
        rho[list(c.plane)] += sign * 0.3 * c.inside
        counts.append(len(solvers.dkp_solutions(RPR3, rho)))
    assert counts == [6, 4]


def test_cusp_points_refuses_other_mechanisms():
    for mech in (ORTHOGLIDE, LINEAR_DELTA):
        with pytest.raises(InputError, match="3-RPR's DKP sextic"):
            cuspidal.cusp_points(mech)
    with pytest.raises(InputError, match="joint must be one of"):
        cuspidal.cusp_points(RPR3, "rho4", 1)
    with pytest.raises(InputError):
        cuspidal.cusp_points(RPR3, "rho1", "-2")


# -- the certified loop -------------------------------------------------------------------

def test_loop_changes_assembly_mode_with_every_claim_proved(change):
    assert change.status == "proved"
    assert [c.status for c in change.claims] == ["proved"] * 6
    assert (change.start_mode, change.end_mode, len(change.modes)) == (4, 1, 6)
    assert np.array_equal(change.rho[:, 0], change.rho[:, -1])
    assert change.rho.shape == (3, SAMPLES + 1)
    assert np.all(change.rho[0] == change.rho[0, 0])            # rho1 fixed, bitwise
    assert np.allclose(np.hypot(*(change.rho[1:] - change.center[1:, None])), RADIUS)


def test_every_segment_proved_and_det_a_excludes_zero_on_every_box(change):
    assert np.all(change.segment_status == "proved")
    assert change.segment_status.size == SAMPLES
    lo, hi = change.det_bounds.T
    assert np.all(hi < 0)                                       # det A < 0 on every box
    assert set(change.box_segment.tolist()) == set(range(SAMPLES))
    assert np.all(change.box_lower <= change.box_upper)
    # the lifted path's samples lie in the boxes of their segments
    for k in range(SAMPLES):
        rows = np.flatnonzero(change.box_segment == k)
        first, last = rows[0], rows[-1]
        assert np.all(change.box_lower[first] <= change.poses[:, k])
        assert np.all(change.poses[:, k] <= change.box_upper[first])
        assert np.all(change.box_lower[last] <= change.poses[:, k + 1])
        assert np.all(change.poses[:, k + 1] <= change.box_upper[last])


def test_start_and_end_satisfy_f_in_their_boxes_and_are_distinct_modes(change):
    bs = cuspidal._ball_system(RPR3)
    G = [arb(float(v)) for v in change.rho[:, 0]]
    for s in (change.start, change.end):
        assert s.proved
        Y = [hull(lo, hi) for lo, hi in zip(s.lower, s.upper, strict=True)]
        assert all(v.contains(0) for v in bs.F(Y, G))
    # disjoint Krawczyk boxes at the same joints: two different DKP solutions
    assert np.any((change.start.upper < change.end.lower) |
                  (change.end.upper < change.start.lower))
    assert change.start is change.modes[3]
    assert change.end.contains(change.modes[0].value)
    assert change.start.label == change.end.label == "-"        # the cuspidal change
    assert change.mode_phi(4) == pytest.approx(0.0938, abs=1e-4)
    assert change.mode_phi(1) == pytest.approx(-0.1827, abs=1e-4)


def test_loop_away_from_the_singular_curve_returns_to_its_start_mode():
    r = cuspidal.assembly_mode_change(RPR3, [14.98, 15.38, 12.0], 0.05, 16)
    assert r.status == "returned"
    certified = [a for a in r.attempts if a.outcome != "not tried"]
    assert len(certified) == 6 and all(a.outcome == "returned" for a in certified)
    assert all(a.end_mode == a.start_mode for a in certified)
    assert r.claim("distinct modes").status == "disproved"
    assert r.claim("det A != 0").proved and r.claim("segments").proved


def test_uncertifiable_loop_is_undecided_never_proved(cusps):
    dying = cuspidal.assembly_mode_change(RPR3, cusps[1], RADIUS, SAMPLES, start=1)
    assert dying.status == "undecided" and not dying.proved   # mode 1 meets the fold
    assert dying.claim("segments").status == "undecided"
    assert dying.claim("distinct modes").status == "undecided"
    coarse = cuspidal.assembly_mode_change(RPR3, cusps[1], RADIUS, SAMPLES, start=4,
                                           max_depth=2)
    assert coarse.status == "undecided" and coarse.end_mode is None


def test_the_loop_is_generic_over_mechanisms():
    r = cuspidal.assembly_mode_change(LINEAR_DELTA, [float(v) for v in LINEAR_DELTA.home_joints],
                                      1.0, 16)
    assert r.status == "returned" and r.phi is None
    assert [a.outcome for a in r.attempts] == ["returned"] * len(r.modes)


@pytest.mark.parametrize("kwargs, match", [
    ({"radius": 0.0}, "radius must be a positive"),
    ({"radius": -1.0}, "radius must be a positive"),
    ({"radius": float("nan")}, "radius must be a positive"),
    ({"samples": 4}, "samples must be an integer"),
    ({"start": 7}, "start must be a mode number"),
    ({"plane": (1, 1)}, "plane must be two different joints"),
])
def test_assembly_mode_change_refuses_bad_input(kwargs, match):
    args = {"radius": 0.05, "samples": 16, **kwargs}
    with pytest.raises(InputError, match=match):
        cuspidal.assembly_mode_change(RPR3, [14.98, 15.38, 12.0], args.pop("radius"),
                                      args.pop("samples"), **args)


# -- the command line (the change reproduced with another number of samples) -------------

def test_cli_reproduces_the_change_with_other_samples(cusps, change, capsys):
    status = main(["cusp", "--robot", "3rpr", "--radius", str(RADIUS), "--samples", "128",
                   "--json", "--no-cache"])
    out = json.loads(capsys.readouterr().out)
    assert status == 0 and out["proved"] is True
    ch = out["change"]
    assert (ch["start_mode"], ch["end_mode"]) == (change.start_mode, change.end_mode)
    assert ch["samples"] == 128 and ch["segments"]["proved"] == 128
    assert out["cusp"] == 2 and len(out["cusps"]["cusps"]) == 6
    # the same end solution: the two end boxes (same joints) overlap
    lo, hi = np.array(ch["end"]["lower"]), np.array(ch["end"]["upper"])
    assert np.all(lo <= change.end.upper) and np.all(change.end.lower <= hi)


def test_cli_exit_codes(capsys):
    assert main(["cusp", "--robot", "orthoglide"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err and "3-RPR" in err
    assert main(["cusp", "--robot", "3rpr", "--radius", "0.25", "--start-mode", "1",
                 "--no-cache"]) == 1
    assert "NOT PROVED: status undecided" in capsys.readouterr().out
    with pytest.raises(SystemExit) as exc:
        main(["cusp", "--radius", "0"])
    assert exc.value.code == 2


def test_figure_draws_both_panels(change, cusps, tmp_path):
    from orthoglide_cas.plotting.cuspidal import plot_cusp_loop, save_figure

    trace = cuspidal.singular_trace(RPR3, phis=np.linspace(-0.6, 0.6, 400))
    assert trace.phi.size > 400
    fig = plot_cusp_loop(change, cusps, cusp=2, trace=trace)
    left, right = fig.axes[:2]
    assert left.get_xlabel() == "ρ2 (mm)" and left.get_ylabel() == "ρ3 (mm)"
    assert right.get_ylabel() == "φ, platform orientation (rad)"
    labels = right.get_legend_handles_labels()[1]
    assert any(t.startswith("start: mode 4") for t in labels)
    assert any(t.startswith("end: mode 1") for t in labels)
    assert save_figure(fig, tmp_path / "cusp.png").stat().st_size > 10_000


class _bits:
    def __init__(self, bits):
        self.bits = bits

    def __enter__(self):
        self.saved = flint.ctx.prec
        flint.ctx.prec = self.bits

    def __exit__(self, *exc):
        flint.ctx.prec = self.saved
