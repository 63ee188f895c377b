"""Mechanisms written in squared form (``rho_i^2 - |B_i - A_i|^2``) through errors, certify and
map, against an independent numpy reference (issue 20).

Squared-form legs used to crash the exact decision (a sympy ``GeneratorsNeeded`` traceback:
``g_i(X)/a_i`` at an exact pose is a constant, and ``branch_boxes.Polys`` built a sympy
``Poly`` with no generator).  The reference here is plain numpy: the IKP of each leg as a
distance, joint rates by finite differences in t, dX/dρ = −A⁻¹B from the Jacobians written
by hand, Eq. 15 as the root-sum-square of its columns times the joint errors.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest

from orthoglide_cas.cli import main
from orthoglide_cas.path.trajectory import Circle

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
TWO_LEGS = str(EXAMPLES / "two_legs_squared.toml")
RPR3_RATIONAL = str(EXAMPLES / "rpr3_rational.toml")
K = (4e-5, 5e-7, 2.4e-7)  # Eq. 13, the CLI's default model


def run(capsys, *argv):
    try:
        status = main(list(argv))
    except SystemExit as exc:
        status = exc.code
    out = capsys.readouterr()
    return status, out.out, out.err


def _max(res):
    return res["max"] if "max" in res else res["max_mm"]


def _mean(res):
    return res["mean"] if "mean" in res else res["mean_mm"]


def _rates(rho, t):
    rhod = np.gradient(rho, t, axis=1, edge_order=2)
    return rhod, np.gradient(rhod, t, axis=1, edge_order=2)


def _eq15(jac, rho, t):
    """1e3 x Eq. 15 per pose coordinate and sample: jac (m, k, n) = dX/drho."""
    rhod, rhodd = _rates(rho, t)
    e = K[0] + K[1] * rhod + K[2] * rhodd
    return 1e3 * np.sqrt(np.sum((jac * e[None]) ** 2, axis=1))


def two_legs_reference(center, radius, samples=2001):
    """Max and mean of Eq. 15 for the two legs from (0, 0) and (6, 0), mode ++."""
    circle = Circle(tuple(center), radius=radius, plane=(0, 1))
    t = np.linspace(0.0, circle.duration, samples)
    x, y = np.asarray(circle.position(t), dtype=float)
    rho = np.array([np.hypot(x, y), np.hypot(x - 6, y)])
    A = np.array([[-2 * x, -2 * y], [-2 * (x - 6), -2 * y]])      # dF/dX
    B = np.array([[2 * rho[0], 0 * x], [0 * x, 2 * rho[1]]])       # dF/drho
    jac = -np.einsum("ijn,jkn->ikn", np.moveaxis(np.linalg.inv(np.moveaxis(A, -1, 0)), 0, -1),
                     B)
    err = _eq15(jac, rho, t)
    return err.max(axis=1), err.mean(axis=1), A


RPR3_BASE = np.array([[0, 0], [17, 0], [0, 12]], dtype=float)
RPR3_PLATFORM = np.array([[0, 0], [17, 0], [12, 16]], dtype=float)


def rpr3_det_a(center, radius, samples=20001):
    """t and det of the hand-written 3 x 3 Jacobian in (x, y, phi) along the circle."""
    x0, y0, phi = center
    circle = Circle((x0, y0, np.cos(phi), np.sin(phi)), radius=radius, plane=(0, 1))
    t = np.linspace(0.0, circle.duration, samples)
    x, y = np.asarray(circle.position(t), dtype=float)[:2]
    c, s = np.cos(phi), np.sin(phi)
    rows = []
    for (ax, ay), (bx, by) in zip(RPR3_BASE, RPR3_PLATFORM, strict=True):
        dx, dy = x + c * bx - s * by - ax, y + s * bx + c * by - ay
        rows.append([dx, dy, dx * (-s * bx - c * by) + dy * (c * bx - s * by)])
    return t, np.linalg.det(np.moveaxis(np.array(rows), -1, 0))


def rpr3_reference(center, radius, samples=2001):
    """Max and mean of Eq. 15 (x, y, phi) for the rational 3-RPR, mode +++, phi fixed."""
    x0, y0, phi = center
    circle = Circle((x0, y0, np.cos(phi), np.sin(phi)), radius=radius, plane=(0, 1))
    t = np.linspace(0.0, circle.duration, samples)
    x, y = np.asarray(circle.position(t), dtype=float)[:2]
    c, s = np.cos(phi), np.sin(phi)
    rows, rho = [], []
    for (ax, ay), (bx, by) in zip(RPR3_BASE, RPR3_PLATFORM, strict=True):
        dx, dy = x + c * bx - s * by - ax, y + s * bx + c * by - ay
        rho.append(np.hypot(dx, dy))
        dphi = dx * (-s * bx - c * by) + dy * (c * bx - s * by)   # (B - A) . dB/dphi
        rows.append([-2 * dx, -2 * dy, -2 * dphi])
    rho = np.array(rho)
    A = np.array(rows)                                             # (3, 3, n) in (x, y, phi)
    B = np.einsum("ij,jn->ijn", np.eye(3), 2 * rho)
    Ainv = np.moveaxis(np.linalg.inv(np.moveaxis(A, -1, 0)), 0, -1)
    err = _eq15(-np.einsum("ijn,jkn->ikn", Ainv, B), rho, t)
    return err.max(axis=1), err.mean(axis=1)


@pytest.mark.parametrize("center, radius", [((3, 4), 1), ((2, -3), 1.5), ((4, 2.5), 0.5)])
def test_two_legs_errors_match_numpy(capsys, center, radius):
    status, out, err = run(capsys, "errors", "--robot", TWO_LEGS, "--center",
                           *map(str, center), "--radius", str(radius), "--json")
    assert status == 0, err
    res = json.loads(out)
    assert res["feasibility"] in ("exact", "certified")
    ref_max, ref_mean, _ = two_legs_reference(center, radius)
    np.testing.assert_allclose(_max(res), ref_max, rtol=1e-4)
    np.testing.assert_allclose(_mean(res), ref_mean, rtol=1e-3)


def test_two_legs_certify_brackets_the_numpy_maximum(capsys):
    status, out, err = run(capsys, "certify", "--robot", TWO_LEGS, "--center", "3", "4",
                           "--radius", "1", "--json")
    assert status == 0, err
    claims = {c["claim"]: c for c in json.loads(out)["claims"]}
    assert all(c["status"] == "proved" for c in claims.values())
    ref_max, _, _ = two_legs_reference((3, 4), 1, samples=20001)
    lo, hi = (np.array(claims["max_abs_error"][k]) for k in ("lower_mm", "upper_mm"))
    assert np.all(lo <= ref_max * (1 + 1e-6)) and np.all(ref_max <= hi * (1 + 1e-6))


def test_two_legs_certify_and_errors_refuse_the_x_axis(capsys):
    """A circle through y = 0 crosses det A = 0 (the legs aligned): both say so."""
    status, _, err = run(capsys, "errors", "--robot", TWO_LEGS, "--center", "3", "1",
                         "--radius", "2")
    assert status == 2 and "parallel singularity" in err and len(err.strip().splitlines()) == 1
    status, out, _ = run(capsys, "certify", "--robot", TWO_LEGS, "--center", "3", "1",
                         "--radius", "2", "--json")
    claims = {c["claim"]: c["status"] for c in json.loads(out)["claims"]}
    assert status == 1 and claims["det_A_nonzero"] == "disproved"
    _, _, A = two_legs_reference((3, 1), 2)
    det = A[0, 0] * A[1, 1] - A[0, 1] * A[1, 0]
    assert np.any(np.sign(det[1:]) != np.sign(det[:-1]))  # numpy sees the sign change too


def test_two_legs_map_matches_numpy(capsys, tmp_path):
    status, out, err = run(capsys, "map", "--robot", TWO_LEGS, "--range", "1", "5", "2", "4",
                           "--step", "1", "--radius", "0.5", "--samples", "401", "--no-plot",
                           "--serial", "--out", str(tmp_path), "--json")
    assert status == 0, err
    data = np.load(tmp_path / "accuracy_map.npz")
    assert data["max_mm"].shape == (2, 15)
    for i, c in enumerate(data["centers"].T):
        ref_max, ref_mean, _ = two_legs_reference(c, 0.5, samples=401)
        np.testing.assert_allclose(data["max_mm"][:, i], ref_max, rtol=1e-3)
        np.testing.assert_allclose(data["mean_mm"][:, i], ref_mean, rtol=1e-2)


def test_rational_3rpr_errors_match_numpy(capsys):
    status, out, err = run(capsys, "errors", "--robot", RPR3_RATIONAL, "--center", "3", "4",
                           "-0.3", "--radius", "1", "--json")
    assert status == 0, err
    res = json.loads(out)
    assert res["feasibility"] in ("exact", "certified")
    ref_max, ref_mean = rpr3_reference((3, 4, -0.3), 1)
    np.testing.assert_allclose(_max(res), ref_max, rtol=1e-4)
    np.testing.assert_allclose(_mean(res), ref_mean, rtol=1e-3)


def test_rational_3rpr_certify_and_map(capsys, tmp_path):
    status, out, err = run(capsys, "certify", "--robot", RPR3_RATIONAL, "--center", "3", "4",
                           "0", "--radius", "1", "--json")
    assert status == 0, err
    claims = {c["claim"]: c for c in json.loads(out)["claims"]}
    assert all(c["status"] == "proved" for c in claims.values())
    ref_max, _ = rpr3_reference((3, 4, 0.0), 1, samples=20001)
    lo, hi = (np.array(claims["max_abs_error"][k]) for k in ("lower_mm", "upper_mm"))
    assert np.all(lo <= ref_max * (1 + 1e-6)) and np.all(ref_max <= hi * (1 + 1e-6))
    status, out, err = run(capsys, "map", "--robot", RPR3_RATIONAL, "--plane", "phi=0",
                           "--range", "2", "4", "3", "5", "--step", "2", "--radius", "0.5",
                           "--samples", "401", "--no-plot", "--serial", "--out", str(tmp_path),
                           "--json")
    assert status == 0, err
    data = np.load(tmp_path / "accuracy_map.npz")
    for i, c in enumerate(data["centers"].T):
        ref_max, _ = rpr3_reference((c[0], c[1], 0.0), 0.5, samples=401)
        np.testing.assert_allclose(data["max_mm"][:, i], ref_max, rtol=1e-3)


def test_rational_3rpr_errors_refuses_where_numpy_sees_det_a_change_sign(capsys):
    status, _, err = run(capsys, "errors", "--robot", RPR3_RATIONAL, "--center", "3", "4",
                         "0.3", "--radius", "1")
    assert status == 2 and len(err.strip().splitlines()) == 1, err
    assert "parallel singularity" in err
    t, det = rpr3_det_a((3, 4, 0.3), 1)
    first = t[np.flatnonzero(np.sign(det[1:]) != np.sign(det[:-1]))[0]]
    near = re.search(r"near t = ([0-9.e-]+) s", err)
    between = re.search(r"between t = ([0-9.e-]+) s and ([0-9.e-]+) s", err)
    lo, hi = (float(near.group(1)),) * 2 if near else map(float, between.groups())
    assert lo - 1e-3 < first < hi + 1e-3, (err, first)
