"""The Gough–Stewart platform: the built-in recipe and its certified direct kinematics.

For random rational geometries and random rational poses: the exact inverse kinematics gives
the leg lengths (square roots of rationals), the DKP at those lengths must find the starting
pose among its certified poses (inside a proved box, exactly), every certified pose must give
back the lengths, a generic 6-6 has 80 complex solutions in ``(p, q)``, and the real count must
agree with the exact count of the parametrization.
"""

from __future__ import annotations

import random
from fractions import Fraction

import numpy as np
import pytest
import sympy as sp

from orthoglide_cas.algebra.elimination import available_engines
from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.mechanism import home_label
from orthoglide_cas.mechanisms.gough_stewart import (
    DEFAULT_BASE,
    DEFAULT_HEIGHT,
    DEFAULT_PLATFORM,
    GOUGH_STEWART,
    dkp_poses,
    leg_lengths,
    make_gough_stewart,
    rotation_matrix,
)

msolve = pytest.mark.skipif("msolve" not in available_engines(), reason="msolve is not installed")


def _rational(rng: random.Random, lo: int, hi: int) -> sp.Rational:
    return sp.Rational(rng.randint(lo * 8, hi * 8), 8)


def _geometry(rng: random.Random):
    base = [(_rational(rng, -500, 500), _rational(rng, -500, 500), _rational(rng, -40, 40))
            for _ in range(6)]
    platform = [(_rational(rng, -300, 300), _rational(rng, -300, 300), _rational(rng, -30, 30))
                for _ in range(6)]
    return base, platform


def _pose(rng: random.Random) -> list[sp.Rational]:
    """A rational pose: a rational unit quaternion (Cayley-like map of a rational 3-vector)."""
    u = [sp.Rational(rng.randint(-6, 6), 10) for _ in range(3)]
    s = 1 + sum(t**2 for t in u)
    q = [(2 - s) / s, *(2 * t / s for t in u)]
    if q[0] < 0:
        q = [-v for v in q]
    p = [_rational(rng, -80, 80), _rational(rng, -80, 80), _rational(rng, 300, 500)]
    return p + q


def _inside(pose, box) -> bool:
    lo, hi = box
    return all(Fraction(float(a)) <= Fraction(int(v.p), int(v.q)) <= Fraction(float(b))
               for v, a, b in zip(pose, lo, hi, strict=True))


def _round_trip(seed: int):
    rng = random.Random(seed)
    base, platform = _geometry(rng)
    mech = make_gough_stewart(base, platform, name=f"gs{seed}")
    pose = _pose(rng)
    lengths = leg_lengths(mech, pose, exact=True)
    assert all(sp.Rational(v**2) == v**2 for v in lengths)  # exact: √(rational)
    poses = dkp_poses(mech, lengths)
    sols = poses.solutions
    # a generic 6-6: 80 complex solutions in (p, q), 40 poses
    assert sols.complex_count == 80 and sols.distinct_complex == 80
    assert poses.complex_poses == 40
    # every reported solution proved, and the count checked exactly (flint on w)
    assert sols.all_certified and poses.complete
    assert len(sols) == sols.checks["real_roots"] == 2 * len(poses)
    # the starting pose is one of them: inside a certified box, exactly
    owners = [p for p in poses if _inside(pose, p.box)]
    assert len(owners) == 1
    assert np.allclose(owners[0].position, [float(v) for v in pose[:3]], atol=1e-9)
    assert np.allclose(owners[0].quaternion, [float(v) for v in pose[3:]], atol=1e-12)
    # IKP(DKP(L)) = L at every certified pose
    target = np.array([float(v) for v in lengths])
    for p in poses:
        assert p.quaternion[0] >= 0 and abs(np.linalg.norm(p.quaternion) - 1) < 1e-14
        assert np.allclose(p.rotation @ p.rotation.T, np.eye(3), atol=1e-14)
        back = leg_lengths(mech, [*p.position, *p.quaternion])
        assert np.max(np.abs(back - target)) < 1e-9
    return poses


@msolve
@pytest.mark.parametrize("seed", [1, 2])
def test_ikp_then_dkp_recovers_the_pose(seed):
    _round_trip(seed)


@msolve
@pytest.mark.slow
@pytest.mark.parametrize("seed", range(3, 9))
def test_ikp_then_dkp_recovers_the_pose_more_geometries(seed):
    _round_trip(seed)


def test_the_constraint_is_the_leg_length_modulo_the_relation():
    """F_i = L_i² − |p + R(q) b_i − a_i|² on the unit quaternions (exactly, symbolically)."""
    x, y, z, w, i, j, k = GOUGH_STEWART.pose
    R = sp.Matrix([[1 - 2 * (j**2 + k**2), 2 * (i * j - w * k), 2 * (i * k + w * j)],
                   [2 * (i * j + w * k), 1 - 2 * (i**2 + k**2), 2 * (j * k - w * i)],
                   [2 * (i * k - w * j), 2 * (j * k + w * i), 1 - 2 * (i**2 + j**2)]])
    rel = GOUGH_STEWART.relations[0]
    for n, f in enumerate(GOUGH_STEWART.constraints):
        a = sp.Matrix([sp.Symbol(f"a{n + 1}{c}", real=True) for c in "xyz"])
        b = sp.Matrix([sp.Symbol(f"b{n + 1}{c}", real=True) for c in "xyz"])
        leg = sp.Matrix([x, y, z]) + R * b - a
        literal = GOUGH_STEWART.joints[n] ** 2 - (leg.T * leg)[0]
        assert sp.rem(sp.expand(f - literal), rel, w) == 0
        assert sp.Poly(f, x, y, z, w, i, j, k).total_degree() == 3


def test_default_geometry_and_home():
    gs = GOUGH_STEWART
    assert gs.home_joints == (485,) * 6  # rational: 325² + 360² = 485²
    assert gs.home_pose == (0, 0, DEFAULT_HEIGHT, 1, 0, 0, 0)
    assert [s.name for s in gs.pose] == list("xyzwijk")
    assert [s.name for s in gs.joints] == [f"L{n}" for n in range(1, 7)]
    assert home_label(gs, "ikp") == "++++++"
    for a, b in zip(DEFAULT_BASE, DEFAULT_PLATFORM, strict=True):
        assert (b[0] - a[0]) ** 2 + (b[1] - a[1]) ** 2 == 325**2
        assert abs(np.hypot(a[0], a[1]) - 500) < 5 and abs(np.hypot(b[0], b[1]) - 300) < 1
    assert leg_lengths(gs, [0, 0, 360, 1, 0, 0, 0]).tolist() == [485.0] * 6
    # the IKP is |p + R(q) b − a| at a tilted pose
    q = np.array([0.9, 0.1, -0.3, 0.2])
    q /= np.linalg.norm(q)
    X = np.array([10.0, -20.0, 400.0, *q])
    L = leg_lengths(gs, X)
    legs = X[:3] + np.array(DEFAULT_PLATFORM, float) @ rotation_matrix(q).T \
        - np.array(DEFAULT_BASE, float)
    assert np.allclose(L, np.linalg.norm(legs, axis=1), rtol=1e-15)


@msolve
def test_default_dkp_at_home_finds_home_and_its_mirror():
    poses = dkp_poses(GOUGH_STEWART, [485] * 6)
    assert poses.complete and poses.solutions.all_certified
    assert poses.complex_poses == 36  # the exact mirror symmetry: not generic (documented)
    z = sorted(round(float(p.position[2]), 9) for p in poses)
    assert z == sorted(-v for v in z)  # planar base and platform: mirror poses z ↔ −z
    home = [p for p in poses if abs(p.position[2] - 360) < 1e-9]
    assert len(home) == 1 and np.allclose(home[0].quaternion, [1, 0, 0, 0], atol=1e-12)
    assert np.allclose(home[0].rotation, np.eye(3), atol=1e-12)


def test_bad_input_is_refused():
    with pytest.raises(InputError, match="base must be six points"):
        make_gough_stewart(base=DEFAULT_BASE[:5])
    with pytest.raises(InputError, match=r"platform\[2\] must be a point"):
        make_gough_stewart(platform=[(0, 0, 0)] * 2 + [(1, 2)] + [(0, 0, 0)] * 3)
    with pytest.raises(InputError, match="two of the six points coincide"):
        make_gough_stewart(base=[DEFAULT_BASE[0]] * 2 + list(DEFAULT_BASE[2:]))
    with pytest.raises(InputError, match="home_pose: w\\^2 \\+ i\\^2 \\+ j\\^2 \\+ k\\^2 must"):
        make_gough_stewart(home_pose=(0, 0, 360, 1, 1, 0, 0))
    with pytest.raises(InputError, match="home is not on constraints"):
        make_gough_stewart(lengths=[485] * 5 + [486])
    with pytest.raises(InputError, match="lengths must be six"):
        dkp_poses(GOUGH_STEWART, [485] * 5)
    with pytest.raises(InputError, match=r"lengths\[0\]"):
        dkp_poses(GOUGH_STEWART, [-485] + [485] * 5)
    with pytest.raises(InputError, match=r"lengths\[1\]"):
        dkp_poses(GOUGH_STEWART, [485, sp.Symbol("L")] + [485] * 4)
    with pytest.raises(InputError, match="not a polynomial over Q"):  # L² irrational
        dkp_poses(GOUGH_STEWART, [485, sp.cbrt(2) * 300] + [485] * 4)
    with pytest.raises(InputError, match="not a Gough-Stewart platform"):
        from orthoglide_cas.mechanisms import ORTHOGLIDE

        dkp_poses(ORTHOGLIDE, [485] * 6)
    with pytest.raises(InputError, match="unit quaternion"):
        leg_lengths(GOUGH_STEWART, [0, 0, 360, 1, 1, 0, 0])
    with pytest.raises(InputError, match="non-zero quaternion"):
        rotation_matrix([0, 0, 0, 0])


def test_custom_home_with_algebraic_lengths():
    gs = make_gough_stewart(home_pose=(0, 0, 300, 1, 0, 0, 0))
    assert gs.home_joints == (sp.sqrt(325**2 + 300**2),) * 6  # exact radicals: 25 √313
    assert home_label(gs, "ikp") == "++++++"
