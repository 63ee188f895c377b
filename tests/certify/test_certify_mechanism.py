"""Certificates for any mechanism: the generic route against the Orthoglide's closed forms, the
biglide file through every entry point, and the ``certify --robot`` command line."""

from __future__ import annotations

import json

import numpy as np
import pytest

from orthoglide_cas import kinematics as kin
from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.certify import (
    certify_dkp,
    certify_extrema,
    certify_ikp,
    certify_mechanism_dkp,
    certify_mechanism_ikp,
    certify_mechanism_path,
    certify_path,
    certify_trajectory,
)
from orthoglide_cas.cli import main
from orthoglide_cas.mechanisms import LINEAR_DELTA, load, make_linear_delta, make_orthoglide
from orthoglide_cas.path.trajectory import Circle, Segment, paper_trajectories

BIGLIDE = load("examples/biglide.toml")
ORTHOGONAL_DELTA = make_linear_delta()
XY = (0, 1)
NAMES = ["workspace", "det_A_nonzero", "det_B_nonzero"]


def _statuses(claims) -> list[tuple[str, str]]:
    return [(c.claim, c.status) for c in claims]


# ----------------------------------------------------------------------------------------
# the generic route against the Orthoglide's own certificates
# ----------------------------------------------------------------------------------------

@pytest.mark.parametrize("circle", [*paper_trajectories().values(),
                                    Circle((100, 100, 100), radius=100),
                                    Circle((100.0, 100.0, 160.0), radius=14.321523982855124)],
                         ids=lambda c: c.label)
def test_the_orthogonal_delta_certifies_as_the_orthoglide(circle):
    generic = certify_mechanism_path(circle, "+++", ORTHOGONAL_DELTA)
    assert _statuses(generic) == _statuses(certify_path(circle))
    assert [c.claim for c in generic] == NAMES


def test_a_mechanism_with_the_orthoglide_equations_runs_the_orthoglide_certificates():
    claims = certify_path(paper_trajectories()["T3"], robot=make_orthoglide(310))
    assert claims[0].detail.startswith("certified min radicand")  # the Taylor-model proof
    X = np.array([[0.0, 50.0], [0.0, 20.0], [0.0, -10.0]])
    a = certify_ikp(X, robot=ORTHOGONAL_DELTA)
    b = certify_ikp(X)
    assert np.array_equal(a.lower, b.lower) and np.array_equal(a.upper, b.upper)


@pytest.mark.parametrize("mode", ["+++", "+-+", "--+"])
def test_generic_ikp_boxes_contain_the_closed_form_solutions(mode):
    X = np.array([[0.0, 50.0, -120.0], [0.0, 20.0, 30.0], [0.0, -10.0, 90.0]])
    cert = certify_mechanism_ikp(X, mode=mode, mech=ORTHOGONAL_DELTA)
    assert cert.all_proved
    assert cert.contains(kin.ikp(X, kin.parse_mode(mode))).all()


def test_generic_dkp_boxes_contain_the_closed_form_solutions():
    rho = kin.ikp(np.array([[10.0, -30.0], [20.0, 40.0], [-5.0, 60.0]]))
    for assembly in (-1, 1):
        cert = certify_mechanism_dkp(rho, assembly=assembly, mech=ORTHOGONAL_DELTA)
        assert cert.all_proved
        assert cert.contains(kin.dkp(rho, assembly)).all()


def test_linear_delta_points_through_the_public_entry_points():
    X = np.array([[0.0, 10.0], [0.0, -5.0], [0.0, 3.0]])
    ikp = certify_ikp(X, robot=LINEAR_DELTA)
    assert ikp.all_proved and ikp.lower.shape == (3, 2)
    dkp = certify_dkp(ikp.solution, robot=LINEAR_DELTA)
    assert dkp.all_proved and dkp.contains(X).all()


# ----------------------------------------------------------------------------------------
# the biglide file
# ----------------------------------------------------------------------------------------

def test_biglide_path_claims():
    ok = certify_path(Circle((0, 0), 50, XY), robot=BIGLIDE)
    assert _statuses(ok) == [(n, "proved") for n in NAMES]
    assert "working mode ++" in ok[0].statement
    singular = certify_path(Circle((200, 200), 50, XY), robot=BIGLIDE)
    assert _statuses(singular) == [("workspace", "proved"), ("det_A_nonzero", "disproved"),
                                   ("det_B_nonzero", "proved")]
    assert 0.38 < singular[1].data["t_range"][0] < 0.39
    leaving = certify_path(Circle((250, 0), 80, XY), robot=BIGLIDE)
    assert _statuses(leaving) == [("workspace", "disproved"), ("det_A_nonzero", "undecided"),
                                  ("det_B_nonzero", "disproved")]
    seg = certify_path(Segment((0, 0), (30, 40)), "++", BIGLIDE)
    assert all(c.proved for c in seg)


def test_biglide_point_certificates():
    X = np.array([[10.0, -40.0, 0.0], [-20.0, 25.0, 0.0]])
    l = 310.0
    closed = np.array([X[0] + np.sqrt(l * l - X[1] ** 2), X[1] + np.sqrt(l * l - X[0] ** 2)])
    ikp = certify_ikp(X, robot=BIGLIDE)
    assert ikp.all_proved and ikp.contains(closed).all()
    assert certify_ikp(X, mode="-+", robot=BIGLIDE).all_proved
    dkp = certify_dkp(closed, robot=BIGLIDE)
    assert dkp.all_proved and dkp.contains(X).all()
    wrong = certify_dkp(closed[:, :1], X[:, :1] + 1.0, robot=BIGLIDE)
    assert wrong.status.tolist() == ["disproved"]
    assert certify_ikp([400.0, 0.0], robot=BIGLIDE).status.tolist() == ["disproved"]


def test_biglide_trajectory_certificate_and_extrema():
    cert = certify_trajectory(Circle((0, 0), 50, XY), width=1e-3, robot=BIGLIDE, samples=5)
    assert cert.all_proved and cert.exit_status == 0
    assert [c.claim for c in cert.claims] == [*NAMES, "max_abs_error", "mean_abs_error",
                                              "ikp_point_certificates",
                                              "dkp_point_certificates"]
    assert "not_certified" not in cert.inputs
    claims = certify_extrema(Circle((0, 0), 50, XY), 1e-3, robot=BIGLIDE)
    assert [(c.claim, c.status) for c in claims] == [("max_abs_error", "proved"),
                                                     ("mean_abs_error", "proved")]


def test_bad_input():
    with pytest.raises(InputError, match="2 signs"):
        certify_path(Circle((0, 0), 50, XY), "+++", BIGLIDE)
    with pytest.raises(InputError, match="pose has 2"):
        certify_path(Circle((0, 0, 0), 50), robot=BIGLIDE)
    with pytest.raises(InputError, match="assembly"):
        certify_dkp([310.0, 310.0], assembly=2, robot=BIGLIDE)


# ----------------------------------------------------------------------------------------
# the command line
# ----------------------------------------------------------------------------------------

BIGLIDE_FILE = "examples/biglide.toml"


def test_cli_exit_codes(capsys):
    base = ["certify", "--robot", BIGLIDE_FILE, "--samples", "3", "--width", "1e-3"]
    assert main([*base, "--center", "0", "0", "--radius", "50"]) == 0
    out = capsys.readouterr().out
    assert "all proved" in out and "not certified" not in out
    assert "[proved] max_abs_error" in out
    assert main([*base, "--center", "200", "200", "--radius", "50"]) == 1
    assert "[disproved] det_A_nonzero" in capsys.readouterr().out
    assert main([*base, "--center", "0", "0", "0"]) == 2
    assert "takes 2 values" in capsys.readouterr().err
    assert main([*base, "--center", "0", "0", "--mode", "+++"]) == 2
    assert main([*base, "--trajectory", "T3"]) == 2
    assert main(["certify", "--robot", "no_such_robot", "--center", "0", "0"]) == 2


def test_cli_json_and_parameters(capsys):
    assert main(["certify", "--robot", BIGLIDE_FILE, "--param", "l=300", "--center", "0",
                 "0", "--radius", "20", "--samples", "3", "--width", "1e-3", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["inputs"]["robot"] == "biglide" and data["inputs"]["params"]["l"] == "300"
    assert [c["status"] for c in data["claims"]] == ["proved"] * 7
