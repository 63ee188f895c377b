"""Zero-dimensional solving routes (issue 22): msolve isolation for big systems, decoupled
univariates, and the Gough-Stewart DKP/IKP of examples/gough_stewart.toml."""

import json
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

from orthoglide_cas.algebra.elimination import available_engines
from orthoglide_cas.algebra.real_solving import real_solutions, route_of
from orthoglide_cas.cli import main
from orthoglide_cas.kinematics import solvers
from orthoglide_cas.mechanism.toml import read
from orthoglide_cas.mechanisms import LINEAR_DELTA, ORTHOGLIDE, RPR3

FILE = Path(__file__).resolve().parents[2] / "examples" / "gough_stewart.toml"
needs_msolve = pytest.mark.skipif("msolve" not in available_engines(), reason="no msolve")


def test_small_systems_keep_the_lex_route():
    for mech in (ORTHOGLIDE, LINEAR_DELTA):
        prob_rho = np.array(mech.home_joints, dtype=float)
        system = [sp.expand(f.xreplace(dict(zip(mech.joints, prob_rho.tolist(), strict=True))))
                  for f in mech.F]
        assert route_of(system, mech.pose) == "flint"
    x, y = sp.symbols("x y")
    assert route_of([x**2 - 2, y - 3], [x, y]) == "univariate"
    assert RPR3 is not None


def test_univariate_route():
    x, y = sp.symbols("x y")
    sols = real_solutions([x**2 - 2, y**2 - 9], [x, y])
    assert sols.route == "univariate" and sols.complex_count == 4
    assert [s.tolist() for s in sols] == [[-2**0.5, -3.0], [-2**0.5, 3.0], [2**0.5, -3.0],
                                          [2**0.5, 3.0]]


@needs_msolve
def test_msolve_forced_matches_flint():
    x, y = sp.symbols("x y")
    a = real_solutions([x * y - 6, x - y - 1], [x, y])
    b = real_solutions([x * y - 6, x - y - 1], [x, y], engine="msolve")
    assert b.route == "msolve" and b.complex_count == 2 and a.complex_count == 2
    assert np.allclose(np.array(a), np.array(b), rtol=1e-15)


@needs_msolve
def test_gough_stewart_dkp_and_ikp():
    from orthoglide_cas.mechanisms.gough_stewart import GOUGH_STEWART, dkp_poses, leg_lengths

    mech = read(FILE)
    sols = solvers.dkp_solutions(mech, [485.0] * 6)
    ref = dkp_poses(GOUGH_STEWART, [485] * 6)
    assert len(sols) == len(ref) == 8 and sols.complex_poses == ref.complex_poses == 36
    assert all(s.proved for s in sols)
    assert all(s.value[3] >= 0 for s in sols)
    assert any(np.allclose(s.value, [0, 0, 360, 1, 0, 0, 0], atol=1e-12) for s in sols)
    for s in sols:
        assert np.max(np.abs(leg_lengths(GOUGH_STEWART, s.value) - 485)) < 1e-9
    ikp = solvers.ikp_solutions(mech, [0.0, 0.0, 360.0, 1.0, 0.0, 0.0, 0.0])
    assert len(ikp) == 64 and ikp.complex_count == 64
    home = [s for s in ikp if s.label == "++++++"]
    assert len(home) == 1 and home[0].proved and home[0].value.tolist() == [485.0] * 6


@needs_msolve
def test_gough_stewart_cli(capsys):
    assert main(["dkp", *["485"] * 6, "--robot", str(FILE), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["complex_poses"] == 36 and len(out["solutions"]) == 8
    for s in out["solutions"]:
        assert s["certified"] == "proved" and s["quaternion"][0] >= 0
        assert np.allclose(np.array(s["rotation_matrix"]) @ np.array(s["rotation_matrix"]).T,
                           np.eye(3), atol=1e-12)
    assert main(["dkp", *["485"] * 6, "--robot", str(FILE)]) == 0
    text = capsys.readouterr().out
    assert "mm" in text and "rotation vector" in text and "rad" in text


@pytest.mark.skipif("msolve" not in available_engines(), reason="msolve not installed")
def test_the_msolve_route_is_never_called_complete():
    """A list from msolve's (probabilistic) isolation is not complete (no yes/no decision may
    rest on it) even when every point is proved; the flint route's exact answer agrees with
    it point for point."""
    x, y = sp.symbols("x y")
    system = [x**2 + y**2 - 25, x * y - 12]
    by_msolve = real_solutions(system, [x, y], engine="msolve")
    by_flint = real_solutions(system, [x, y])
    assert by_msolve.route == "msolve" and by_msolve.certified and not by_msolve.complete
    assert by_flint.complete
    assert by_msolve.complex_count == 4 == len(by_flint)
    key = sorted(tuple(np.round(p, 9)) for p in by_flint)
    assert sorted(tuple(np.round(p, 9)) for p in by_msolve) == key
