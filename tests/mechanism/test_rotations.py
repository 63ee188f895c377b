"""Rotations at the interface (issue 22), against scipy.spatial.transform.Rotation.

SciPy's quaternions are scalar *last* ``(x, y, z, w)``; the package's are scalar first
``(w, i, j, k)`` and coordinate first: ``(4,)`` or ``(4, ...)``, matrices ``(3, 3, ...)``.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest
import sympy as sp

hypothesis = pytest.importorskip("hypothesis")
from hypothesis import given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402
from scipy.spatial.transform import Rotation  # noqa: E402

from orthoglide_cas.base.exceptions import InputError  # noqa: E402
from orthoglide_cas.mechanism import rotations as rot  # noqa: E402

SETTINGS = settings(deadline=None, max_examples=60)
PI = np.pi
TOL = 1e-12
#: π and the rounding of a vector's norm: the angle itself is at most π, |θ n| within 1 ulp.
PI_ROUNDED = PI * (1 + 4e-16)

unit = st.floats(-1.0, 1.0, allow_nan=False)
quaternions = st.tuples(unit, unit, unit, unit).filter(
    lambda q: np.linalg.norm(q) > 1e-3).map(lambda q: np.array(q) / np.linalg.norm(q))
angles = st.floats(-PI, PI, allow_nan=False)
rpys = st.tuples(angles, st.floats(-PI / 2, PI / 2, allow_nan=False), angles).map(np.array)
rotvecs = st.tuples(unit, unit, unit).filter(lambda v: np.linalg.norm(v) > 1e-3).flatmap(
    lambda v: st.floats(0.0, PI * (1 - 1e-9)).map(lambda a: a * np.array(v) / np.linalg.norm(v)))


def scipy_of(q) -> Rotation:
    """SciPy's rotation of the package's quaternions (4, ...) (scalar first)."""
    q = np.asarray(q, dtype=float)
    return Rotation.from_quat(np.moveaxis(np.roll(q, -1, axis=0), 0, -1).reshape(-1, 4))


def same_rotation(q1, q2, tol=TOL) -> bool:
    return abs(abs(float(np.dot(q1, q2))) - 1.0) <= tol


def angles_close(a, b, atol=1e-9) -> bool:
    """Equal angles, rad, modulo 2π (π and −π are the same roll)."""
    return bool(np.allclose((np.asarray(a) - b + PI) % (2 * PI) - PI, 0.0, atol=atol))


def is_canonical(q) -> bool:
    q = np.asarray(q)
    nonzero = q[1:][q[1:] != 0]
    return (abs(np.linalg.norm(q) - 1) < 1e-14 and q[0] >= 0
            and (q[0] > 0 or (nonzero.size and nonzero[0] > 0)))


# ---- against scipy ---------------------------------------------------------------------------

@SETTINGS
@given(quaternions)
def test_quaternion_to_matrix_matches_scipy(q):
    R = rot.quaternion_to_matrix(q)
    assert np.allclose(R, scipy_of(q).as_matrix()[0], atol=TOL)
    assert np.allclose(R.T @ R, np.eye(3), atol=TOL)
    assert np.linalg.det(R) == pytest.approx(1.0, abs=TOL)


@SETTINGS
@given(quaternions)
def test_matrix_quaternion_round_trip(q):
    back = rot.matrix_to_quaternion(rot.quaternion_to_matrix(q))
    assert is_canonical(back) and same_rotation(back, q)
    if abs(q[0]) > 1e-9:   # at w = 0 the canonical sign turns on rounding: q ~ -q there
        assert np.allclose(back, rot.canonical_quaternion(q), atol=1e-12)


@SETTINGS
@given(quaternions)
def test_rotvec_matches_scipy_and_angle_in_0_pi(q):
    v = rot.quaternion_to_rotvec(q)
    theta = np.linalg.norm(v)
    assert 0.0 <= theta <= PI_ROUNDED
    ref = scipy_of(q).as_rotvec()[0]
    if theta < PI - 1e-6:   # at π, v and −v are the same rotation
        assert np.allclose(v, ref, atol=1e-12)
    assert same_rotation(rot.rotvec_to_quaternion(v), q, tol=1e-12)


@SETTINGS
@given(rotvecs)
def test_rotvec_round_trip(v):
    q = rot.rotvec_to_quaternion(v)
    assert is_canonical(q)
    assert np.allclose(rot.quaternion_to_matrix(q), Rotation.from_rotvec(v).as_matrix(),
                       atol=TOL)
    assert np.allclose(rot.quaternion_to_rotvec(q), v, atol=1e-9)


@SETTINGS
@given(rpys)
def test_rpy_is_extrinsic_xyz(rpy):
    ref = Rotation.from_euler("xyz", rpy)   # lower case: extrinsic
    roll, pitch, yaw = rpy
    Rx, Ry, Rz = (Rotation.from_rotvec(a * np.eye(3)[n]).as_matrix()
                  for n, a in enumerate((roll, pitch, yaw)))
    assert np.allclose(rot.rpy_to_matrix(rpy), Rz @ Ry @ Rx, atol=TOL)
    assert np.allclose(rot.rpy_to_matrix(rpy), ref.as_matrix(), atol=TOL)
    assert np.allclose(rot.quaternion_to_matrix(rot.rpy_to_quaternion(rpy)), ref.as_matrix(),
                       atol=TOL)


@SETTINGS
@given(rpys)
def test_rpy_round_trip(rpy):
    R = rot.rpy_to_matrix(rpy)
    back = rot.matrix_to_rpy(R)
    assert -PI < back[0] <= PI and -PI / 2 <= back[1] <= PI / 2 and -PI < back[2] <= PI
    assert np.allclose(rot.rpy_to_matrix(back), R, atol=1e-12)
    via_q = rot.quaternion_to_rpy(rot.rpy_to_quaternion(rpy))
    assert np.allclose(rot.rpy_to_matrix(via_q), R, atol=1e-12)
    if np.cos(rpy[1]) > 1e-3:   # away from gimbal lock the angles themselves come back
        assert angles_close(back, rpy) and angles_close(via_q, rpy)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            ref = Rotation.from_matrix(R).as_euler("xyz")
        assert angles_close(back, ref)


@SETTINGS
@given(angles, angles, st.sampled_from([PI / 2, -PI / 2]),
       st.floats(-1e-13, 1e-13, allow_nan=False))
def test_gimbal_lock(roll, yaw, pitch, nudge):
    """At pitch = ±π/2 only roll ∓ yaw is defined: yaw comes back 0, the matrix exactly."""
    R = rot.rpy_to_matrix([roll, pitch + nudge, yaw])
    back = rot.matrix_to_rpy(R)
    assert np.all(np.isfinite(back))
    assert back[2] == 0.0 and back[1] == pytest.approx(pitch, abs=1e-6)
    assert np.allclose(rot.rpy_to_matrix(back), R, atol=1e-12)
    combined = roll - yaw if pitch > 0 else roll + yaw
    assert angles_close(back[0], combined)
    q = rot.rpy_to_quaternion([roll, pitch, yaw])
    assert np.allclose(rot.quaternion_to_matrix(q), R, atol=1e-12)
    assert np.allclose(rot.rpy_to_matrix(rot.quaternion_to_rpy(q)), R, atol=1e-12)


def test_near_gimbal_lock_reproduces_the_matrix():
    for eps in (1e-4, 1e-7, 1e-10, 1e-12, 1e-14):
        for pitch in (PI / 2 - eps, -PI / 2 + eps):
            R = rot.rpy_to_matrix([0.7, pitch, -2.9])
            assert np.allclose(rot.rpy_to_matrix(rot.matrix_to_rpy(R)), R, atol=1e-13)


@SETTINGS
@given(quaternions, quaternions)
def test_angular_error_matches_scipy_in_the_platform_frame(qa, qb):
    delta = rot.angular_error(qa, qb)
    ref = (scipy_of(qa).inv() * scipy_of(qb)).as_rotvec()[0]
    assert np.linalg.norm(delta) <= PI_ROUNDED
    if np.linalg.norm(ref) < PI - 1e-6:
        assert np.allclose(delta, ref, atol=1e-9)
    # the platform (moving) frame: R_actual = R_nominal exp([δ]×)
    Ra, Rb = rot.quaternion_to_matrix(qa), rot.quaternion_to_matrix(qb)
    assert np.allclose(Ra @ Rotation.from_rotvec(delta).as_matrix(), Rb, atol=1e-12)
    assert np.allclose(rot.angular_error(-qa, qb), delta, atol=1e-12)


def test_angular_error_small_and_frame():
    nominal = rot.rpy_to_quaternion([0.3, -0.4, 1.2])
    R0 = rot.quaternion_to_matrix(nominal)
    body = np.array([2e-9, -1e-9, 3e-9])
    actual = rot.matrix_to_quaternion(R0 @ Rotation.from_rotvec(body).as_matrix())
    assert np.allclose(rot.angular_error(nominal, actual), body, rtol=1e-6, atol=1e-15)
    exact = rot.rotvec_to_quaternion([1e-12, 0.0, 0.0])
    assert rot.angular_error([1.0, 0.0, 0.0, 0.0], exact)[0] == pytest.approx(1e-12, rel=1e-12)
    assert np.array_equal(rot.angular_error(nominal, nominal), np.zeros(3))


# ---- shapes and canonical form ---------------------------------------------------------------

def test_vectorised_coordinate_first():
    rng = np.random.default_rng(22)
    q = rng.normal(size=(4, 2, 5))
    q /= np.linalg.norm(q, axis=0)
    R = rot.quaternion_to_matrix(q)
    assert R.shape == (3, 3, 2, 5)
    ref = scipy_of(q).as_matrix().reshape(2, 5, 3, 3)
    assert np.allclose(np.moveaxis(R, (0, 1), (-2, -1)), ref, atol=TOL)
    assert rot.matrix_to_quaternion(R).shape == (4, 2, 5)
    assert np.allclose(rot.matrix_to_quaternion(R), rot.canonical_quaternion(q), atol=1e-12)
    for value in (rot.quaternion_to_rotvec(q), rot.quaternion_to_rpy(q), rot.matrix_to_rpy(R)):
        assert value.shape == (3, 2, 5)
    assert rot.rotvec_to_quaternion(np.zeros((3, 7))).shape == (4, 7)
    assert rot.rpy_to_matrix(np.zeros((3, 7))).shape == (3, 3, 7)
    # one sample against many: the sample axes broadcast
    assert rot.angular_error([1, 0, 0, 0], q).shape == (3, 2, 5)
    for k in range(5):
        assert np.allclose(rot.quaternion_to_matrix(q[:, 1, k]), R[:, :, 1, k])


def test_canonical_sign():
    assert rot.canonical_quaternion([-0.6, 0.0, 0.8, 0.0]).tolist() == [0.6, 0.0, -0.8, 0.0]
    assert rot.canonical_quaternion([0.0, 0.0, -0.6, -0.8]).tolist() == [0.0, 0.0, 0.6, 0.8]
    assert rot.canonical_quaternion([-0.0, 0.0, 0.0, -1.0]).tolist() == [0.0, 0.0, 0.0, 1.0]
    half_turns = rot.rotvec_to_quaternion(PI * np.array([[-1.0, 0.0], [0.0, 0.0], [0.0, -1.0]]))
    assert all(is_canonical(q) for q in half_turns.T)
    v = rot.quaternion_to_rotvec([0.0, -1.0, 0.0, 0.0])
    assert v.tolist() == [PI, 0.0, 0.0]
    assert rot.quaternion_to_rotvec([1.0, 0.0, 0.0, 0.0]).tolist() == [0.0, 0.0, 0.0]
    assert np.all(np.signbit(rot.rpy_to_quaternion([0.0, 0.0, 0.0])) == 0)


@pytest.mark.parametrize("source", sorted(rot.REPRESENTATIONS))
@pytest.mark.parametrize("target", sorted(rot.REPRESENTATIONS))
def test_convert_every_pair(source, target):
    rpy = np.array([[0.3, -2.0], [0.2, 1.1], [-1.4, 2.9]])
    value = rot.convert(rpy, "rpy", source)
    out = rot.convert(value, source, target)
    back = rot.convert(out, target, "matrix")
    assert np.allclose(back, rot.rpy_to_matrix(rpy), atol=1e-12)


# ---- exact forms -----------------------------------------------------------------------------

W, I, J, K = sp.symbols("w i j k", real=True)


def test_polynomial_matrix_identities():
    norm2 = W**2 + I**2 + J**2 + K**2
    R = rot.rotation_matrix_poly(W, I, J, K)
    assert all(sp.Poly(e, W, I, J, K).is_homogeneous and sp.Poly(e, W, I, J, K).total_degree()
               == 2 for e in R)
    assert (R * R.T - norm2**2 * sp.eye(3)).applyfunc(sp.expand) == sp.zeros(3)
    assert sp.expand(R.det() - norm2**3) == 0
    unit_form = rot.rotation_matrix_poly(W, I, J, K, homogeneous=False)
    relation = rot.unit_relation(W, I, J, K)
    assert relation == sp.expand(norm2 - 1)
    for a, b in zip(R, unit_form, strict=True):   # equal modulo the unit relation
        assert sp.reduced(sp.expand(a - b), [relation], W, I, J, K)[1] == 0


@SETTINGS
@given(quaternions)
def test_polynomial_matrix_equals_numeric(q):
    R = rot.quaternion_to_matrix(q)
    values = dict(zip((W, I, J, K), (float(x) for x in q), strict=True))
    for homogeneous in (True, False):
        poly = rot.rotation_matrix_poly(W, I, J, K, homogeneous=homogeneous)
        assert np.allclose(np.array(poly.subs(values), dtype=float), R, atol=1e-12)


def test_polynomial_matrix_exact_numbers():
    half = sp.Rational(1, 2)
    R = rot.rotation_matrix_poly(half, half, half, half)   # 120° about (1, 1, 1)
    assert R == sp.Matrix([[0, 0, 1], [1, 0, 0], [0, 1, 0]])
    assert rot.unit_relation(0.6, 0.8, 0, 0) != 0    # 0.6, 0.8 as their binary values
    assert rot.unit_relation(sp.Rational(3, 5), sp.Rational(4, 5), 0, 0) == 0


# ---- bad input -------------------------------------------------------------------------------

@pytest.mark.parametrize("bad, words", [
    ([1.0, 0.0, 0.0], "4 rows"),
    ("1 0 0 0", "must be numbers"),
    ([1.0, np.nan, 0.0, 0.0], "non-finite"),
    ([np.inf, 0.0, 0.0, 0.0], "non-finite"),
    ([1j, 0, 0, 0], "complex"),
    ([0.0, 0.0, 0.0, 0.0], "zero quaternion"),
    ([1.01, 0.0, 0.0, 0.0], "within 1e-06 of 1"),
    ([1e-320, 0.0, 0.0, 0.0], "within 1e-06 of 1"),
    ([1e300, 1e300, 0.0, 0.0], "magnitude"),
    (np.ones((4, 2)), "within 1e-06 of 1"),
    (None, "q"),
])
def test_bad_quaternion(bad, words):
    for fn in (rot.canonical_quaternion, rot.quaternion_to_matrix, rot.quaternion_to_rotvec,
               rot.quaternion_to_rpy):
        with pytest.raises(InputError, match="^q ") as err:
            fn(bad)
        assert words in str(err.value)
    with pytest.raises(InputError, match="^q_actual "):
        rot.angular_error([1, 0, 0, 0], bad)
    with pytest.raises(InputError, match="^q_nominal "):
        rot.angular_error(bad, [1, 0, 0, 0])


def test_unit_tolerance_is_accepted_and_normalised():
    q = rot.canonical_quaternion([1 + 0.9e-6, 0.0, 0.0, 0.0])
    assert q.tolist() == [1.0, 0.0, 0.0, 0.0]
    with pytest.raises(InputError, match="got 1.0000011"):
        rot.canonical_quaternion([1 + 1.1e-6, 0.0, 0.0, 0.0])
    assert rot.UNIT_TOLERANCE == 1e-6


@pytest.mark.parametrize("bad, words", [
    (np.eye(3)[:, :2], "shape"),
    (np.zeros(3), "shape"),
    (np.eye(4), "3 rows"),
    (2 * np.eye(3), "magnitude"),
    (np.diag([1.0, 1.0, 1.0 - 1e-5]), "RᵀR"),
    (np.diag([1.0, 1.0, -1.0]), "reflection"),
    (np.full((3, 3), np.nan), "non-finite"),
    (np.full((3, 3), 1e308), "magnitude"),
])
def test_bad_matrix(bad, words):
    for fn in (rot.matrix_to_quaternion, rot.matrix_to_rpy):
        with pytest.raises(InputError, match="^R ") as err:
            fn(bad)
        assert words in str(err.value)


@pytest.mark.parametrize("bad", [[0.0, 0.0], [np.nan, 0, 0], "abc", [[1, 2], [3, 4], [5]],
                                 [1e308, 0, 0]])
def test_bad_vectors(bad):
    for fn, name in ((rot.rotvec_to_quaternion, "rotvec"), (rot.rpy_to_quaternion, "rpy"),
                     (rot.rpy_to_matrix, "rpy")):
        with pytest.raises(InputError, match=f"^{name} "):
            fn(bad)


def test_bad_convert_and_exact_arguments():
    with pytest.raises(InputError, match="^source "):
        rot.convert([0, 0, 0], "axis-angle", "rpy")
    with pytest.raises(InputError, match="^target "):
        rot.convert([0, 0, 0], "rpy", None)
    with pytest.raises(InputError, match="^R "):
        rot.convert(np.eye(2), "matrix", "rotvec")
    with pytest.raises(InputError, match="^j "):
        rot.rotation_matrix_poly(W, I, "x", K)
    with pytest.raises(InputError, match="^w "):
        rot.unit_relation(True, I, J, K)
    with pytest.raises(InputError, match="^k "):
        rot.unit_relation(W, I, J, object())
    with pytest.raises(InputError, match="^k "):
        rot.unit_relation(W, I, J, float("nan"))
    with pytest.raises(InputError, match="^i "):
        rot.rotation_matrix_poly(W, sp.oo, J, K)
    with pytest.raises(InputError, match="^homogeneous "):
        rot.rotation_matrix_poly(W, I, J, K, homogeneous="no")


def test_big_finite_angles_give_finite_results():
    for fn in (rot.rotvec_to_quaternion, rot.rpy_to_quaternion, rot.rpy_to_matrix):
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            assert np.all(np.isfinite(fn([1e100, -1e100, 1e99])))
