"""Generated code for any mechanism: C, Python and Octave against the library.

For LINEAR_DELTA, a tilted linear Delta (``make_linear_delta`` with other rails) and the
biglide of ``examples/biglide.toml``, every generated function is compared with the library
(``Mechanism.constraint_values``, ``det_a``/``det_b``, ``dx_drho``, ``joint_velocities``,
``joint_accelerations``, ``solvers.ikp``/``dkp``, Eq. 15 as ``errors.project_rss`` on
``Mechanism.dx_drho``) at random poses near the home (hypothesis), in both parameter modes;
the status codes at singular poses, NaN inputs and far Newton guesses; and the Orthoglide
given as a mechanism gives the Orthoglide's files byte for byte.
"""

from __future__ import annotations

import shutil
import subprocess
from functools import cache
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from orthoglide_cas import codegen as cg
from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.base.paper import K as PAPER_K
from orthoglide_cas.cli import main
from orthoglide_cas.errors import project_rss
from orthoglide_cas.kinematics import solvers
from orthoglide_cas.mechanism import Mechanism
from orthoglide_cas.mechanisms import LINEAR_DELTA, ORTHOGLIDE, load, make_linear_delta

ROOT = Path(__file__).resolve().parents[2]
HAVE_CC = cg.c_compiler() is not None
OCTAVE = shutil.which("octave-cli") or shutil.which("octave")
needs_cc = pytest.mark.skipif(not HAVE_CC, reason="no C compiler (cc) on this machine")
needs_octave = pytest.mark.skipif(OCTAVE is None, reason="octave not installed")

MECHS = {
    "linear_delta": LINEAR_DELTA,
    "tilted": make_linear_delta([(4, 0, 3), (0, 4, 3), (-12, -16, 15)], l=250, name="tilted"),
    "biglide": load(ROOT / "examples" / "biglide.toml"),
}
K = tuple(float(v) for v in PAPER_K)
RTOL = 1e-9
SETTINGS = settings(max_examples=15, deadline=None,
                    suppress_health_check=[HealthCheck.function_scoped_fixture])


@cache
def clib(name: str, params: str):
    return cg.compile_c(robot=MECHS[name], params=params)


@cache
def pymod(name: str, params: str) -> dict:
    ns: dict = {}
    mech = MECHS[name]
    exec(cg.generate("python", robot=mech, params=params)[f"{cg.c_identifier(mech.name)}.py"],
         ns)
    return ns


def param_values(mech: Mechanism, names) -> list[float]:
    """The leading arguments of a function: the mechanism's parameters, then k1, k2, k3."""
    values = {**{k: float(v) for k, v in mech.params.items()},
              "k1": K[0], "k2": K[1], "k3": K[2]}
    return [values[n] for n in names]


def home(mech: Mechanism) -> tuple[np.ndarray, np.ndarray]:
    return (np.array([float(v) for v in mech.home_pose]),
            np.array([float(v) for v in mech.home_joints]))


def sample(mech: Mechanism, offsets: np.ndarray, rates: np.ndarray):
    """(X, rho, Xd, Xdd): poses home + offsets (mm), rho from the library's IKP (home
    branch), rates up to 1 m/s and 10 m/s^2."""
    X0, _ = home(mech)
    m = len(X0)
    X = X0[:, None] + offsets[:m]
    rho = solvers.ikp(mech, X)
    return X, rho, 1e3 * rates[:m], 1e4 * rates[m:2 * m]


def references(mech: Mechanism, X, rho, Xd, Xdd) -> dict[str, np.ndarray]:
    rhod = mech.joint_velocities(X, rho, Xd)
    rhodd = mech.joint_accelerations(X, rho, Xd, rhod, Xdd)
    jac = mech.dx_drho(X, rho)
    e = K[0] + K[1] * rhod + K[2] * rhodd
    if jac.shape[:2] == (3, 3):
        proj = project_rss(jac, e)
    else:  # errors.project_rss takes the Orthoglide's 3 x 3 only: its formula, any size
        proj = np.sqrt(np.einsum("ij...,j...->i...", jac**2, e**2))
    return {"rhod": rhod, "rhodd": rhodd, "jac": jac, "proj": proj,
            "F": mech.constraint_values(X, rho), "det_a": mech.det_a(X, rho),
            "det_b": mech.det_b(X, rho)}


def close(got, ref, what: str, rtol: float = RTOL, floor: float = 1e-300) -> None:
    """Normwise relative error at most ``rtol`` (relative to ``floor`` at least: a pose at
    the origin is compared relative to the lengths)."""
    got, ref = np.asarray(got, dtype=float), np.asarray(ref, dtype=float)
    scale = max(float(np.max(np.abs(ref))), floor)
    err = float(np.max(np.abs(got - ref))) / scale
    assert err <= rtol, f"{what}: normwise relative error {err:.2e}"


def offsets_strategy(n: int = 5):
    """Pose offsets within 30 mm of the home and rates in [-1, 1], for n samples."""
    floats = st.floats(-30.0, 30.0, allow_nan=False)
    rates = st.floats(-1.0, 1.0, allow_nan=False)
    return (st.lists(st.lists(floats, min_size=n, max_size=n), min_size=3, max_size=3),
            st.lists(st.lists(rates, min_size=n, max_size=n), min_size=6, max_size=6))


def check_all(call, mech: Mechanism, X, rho, Xd, Xdd, guess_shift: float = 3.0) -> None:
    """Every generated function, through ``call(name, *inputs) -> (*outputs, status)``,
    against the library."""
    ref = references(mech, X, rho, Xd, Xdd)
    l2 = float(mech.params["l"]) ** 2
    *F, status = call("constraints", *X, *rho)
    assert np.all(status == 0)
    assert np.max(np.abs(np.array(F) - ref["F"])) <= RTOL * l2, "constraints"
    *F, status = call("constraints", *X, *(rho + 1.0))  # off the constraints
    close(F, mech.constraint_values(X, rho + 1.0), "constraints off")
    for name in ("det_a", "det_b"):
        det, status = call(name, *X, *rho)
        close(det, ref[name], name)
    *jac, status = call("dx_drho", *X, *rho)
    assert np.all(status == 0)
    close(np.array(jac).reshape(ref["jac"].shape), ref["jac"], "dx_drho")
    *rhod, status = call("joint_velocities", *X, *rho, *Xd)
    assert np.all(status == 0)
    close(rhod, ref["rhod"], "joint_velocities")
    *rhodd, status = call("joint_accelerations", *X, *rho, *Xd, *ref["rhod"], *Xdd)
    assert np.all(status == 0)
    close(rhodd, ref["rhodd"], "joint_accelerations")
    *proj, status = call("projection", *X, *rho, *Xd, *Xdd)
    assert np.all(status == 0)
    close(proj, ref["proj"], "projection")
    *r, status = call("ikp_newton", *X, *(rho + guess_shift))
    assert np.all(status == 0)
    close(r, solvers.ikp(mech, X), "ikp_newton")
    *x, status = call("dkp_newton", *rho, *(X + guess_shift))
    assert np.all(status == 0)
    length = float(mech.params["l"])
    close(x, solvers.dkp(mech, rho), "dkp_newton", floor=length)
    close(x, X, "dkp_newton (the pose)", floor=length)


def c_call(name: str, params: str):
    lib, mech = clib(name, params), MECHS[name]

    def call(fn, *inputs):
        f = lib.functions[fn]
        return f(*param_values(mech, f.params), *inputs)
    return call


def py_call(name: str, params: str):
    ns, mech = pymod(name, params), MECHS[name]
    import inspect

    def call(fn, *inputs):
        f = ns[fn]
        names = list(inspect.signature(f).parameters)[: -len(inputs)]
        return f(*param_values(mech, names), *inputs)
    return call


# ------------------------------------------------------------------------------------------
# compiled C


@needs_cc
@pytest.mark.parametrize("name", sorted(MECHS))
@pytest.mark.parametrize("params", ["fixed", "args"])
@SETTINGS
@given(data=st.tuples(*offsets_strategy()))
def test_c_matches_library(name, params, data):
    mech = MECHS[name]
    X, rho, Xd, Xdd = sample(mech, np.array(data[0]), np.array(data[1]))
    check_all(c_call(name, params), mech, X, rho, Xd, Xdd)


@needs_cc
@pytest.mark.parametrize("name", sorted(MECHS))
def test_c_scalar_equals_batch(name):
    lib, mech = clib(name, "fixed"), MECHS[name]
    rng = np.random.default_rng(3)
    X, rho, Xd, Xdd = sample(mech, rng.uniform(-20, 20, (3, 4)), rng.uniform(-1, 1, (6, 4)))
    inputs = {"constraints": (*X, *rho), "det_a": (*X, *rho), "det_b": (*X, *rho),
              "dx_drho": (*X, *rho), "joint_velocities": (*X, *rho, *Xd),
              "joint_accelerations": (*X, *rho, *Xd, *rho, *Xdd),
              "projection": (*X, *rho, *Xd, *Xdd), "ikp_newton": (*X, *(rho + 2)),
              "dkp_newton": (*rho, *(X + 2))}
    for fn, args in inputs.items():
        batch = lib.functions[fn](*args)
        for i in range(X.shape[1]):
            scalar = lib.functions[fn].scalar(*(float(a[i]) for a in args))
            assert [float(b[i]) for b in batch[:-1]] == list(scalar[:-1]), fn
            assert scalar[-1] == 0 and batch[-1] == 0, fn


@needs_cc
@pytest.mark.parametrize("name", sorted(MECHS))
@pytest.mark.parametrize("params", ["fixed", "args"])
def test_c_compiles_warning_free(name, params, tmp_path):
    cg.compile_c(robot=MECHS[name], params=params, directory=tmp_path,
                 cflags=(*cg.STRICT_CFLAGS, "-pedantic"))


# ------------------------------------------------------------------------------------------
# Python


@pytest.mark.parametrize("name", sorted(MECHS))
@pytest.mark.parametrize("params", ["fixed", "args"])
@SETTINGS
@given(data=st.tuples(*offsets_strategy()))
def test_python_matches_library(name, params, data):
    mech = MECHS[name]
    X, rho, Xd, Xdd = sample(mech, np.array(data[0]), np.array(data[1]))
    check_all(py_call(name, params), mech, X, rho, Xd, Xdd)


def test_python_module_needs_only_numpy():
    text = cg.generate("python", robot=LINEAR_DELTA)["linear_delta.py"]
    imports = {ln.split()[1] for ln in text.splitlines() if ln.startswith(("import ", "from "))}
    assert imports == {"numpy"}
    assert "NOT_CONVERGED = 16" in text


# ------------------------------------------------------------------------------------------
# Octave


@needs_octave
@pytest.mark.parametrize("name", ["linear_delta", "biglide"])
def test_octave_matches_library(name, tmp_path):
    mech = MECHS[name]
    cg.write("octave", tmp_path, robot=mech, params="fixed")
    rng = np.random.default_rng(7)
    X, rho, Xd, Xdd = sample(mech, rng.uniform(-20, 20, (3, 6)), rng.uniform(-1, 1, (6, 6)))
    ref = references(mech, X, rho, Xd, Xdd)
    pre = cg.c_identifier(mech.name)

    def mat(rows):
        return "[" + "; ".join(" ".join(repr(float(v)) for v in r) for r in rows) + "]"

    m, k = X.shape[0], rho.shape[0]
    lines = [f"addpath('{tmp_path}');", f"X = {mat(X)};", f"R = {mat(rho)};",
             f"Xd = {mat(Xd)};", f"Xdd = {mat(Xdd)};", f"Rd = {mat(ref['rhod'])};"]
    xs = ", ".join(f"X({i + 1}, :)" for i in range(m))
    rs = ", ".join(f"R({i + 1}, :)" for i in range(k))
    xds = ", ".join(f"Xd({i + 1}, :)" for i in range(m))
    xdds = ", ".join(f"Xdd({i + 1}, :)" for i in range(m))
    rds = ", ".join(f"Rd({i + 1}, :)" for i in range(k))
    rg = ", ".join(f"R({i + 1}, :) + 3" for i in range(k))
    xg = ", ".join(f"X({i + 1}, :) + 3" for i in range(m))
    calls = {"dx_drho": (f"{xs}, {rs}", m * k), "joint_velocities": (f"{xs}, {rs}, {xds}", k),
             "joint_accelerations": (f"{xs}, {rs}, {xds}, {rds}, {xdds}", k),
             "projection": (f"{xs}, {rs}, {xds}, {xdds}", m), "ikp_newton": (f"{xs}, {rg}", k),
             "dkp_newton": (f"{rs}, {xg}", m), "det_a": (f"{xs}, {rs}", 1)}
    for fn, (args, n) in calls.items():
        outs = ", ".join(f"o{i}" for i in range(n))
        lines.append(f"[{outs}, s] = {pre}_{fn}({args});")
        lines.append(f"dlmwrite('{tmp_path / fn}.csv', [{'; '.join(f'o{i}' for i in range(n))}; "
                     "double(s)], 'precision', 17);")
    (tmp_path / "run.m").write_text("\n".join(lines) + "\n")
    proc = subprocess.run([OCTAVE, "--no-gui", "--quiet", "--no-window-system",
                           str(tmp_path / "run.m")], capture_output=True, text=True,
                          timeout=120, check=False)
    assert proc.returncode == 0, proc.stderr
    expect = {"dx_drho": ref["jac"].reshape(m * k, -1), "joint_velocities": ref["rhod"],
              "joint_accelerations": ref["rhodd"], "projection": ref["proj"],
              "ikp_newton": solvers.ikp(mech, X), "dkp_newton": solvers.dkp(mech, rho),
              "det_a": ref["det_a"][None]}
    for fn, want in expect.items():
        got = np.loadtxt(tmp_path / f"{fn}.csv", delimiter=",", ndmin=2)
        assert not got[-1].any(), f"{fn}: nonzero status {got[-1]}"
        close(got[:-1], want, f"octave {fn}", floor=1.0 if fn == "dkp_newton" else 1e-300)


@needs_octave
def test_octave_status(tmp_path):
    mech = MECHS["biglide"]
    cg.write("octave", tmp_path, robot=mech, params="fixed",
             functions=["joint_velocities", "ikp_newton", "dx_drho"])
    s = float(310 / np.sqrt(2))
    script = "\n".join([
        f"addpath('{tmp_path}');",
        "[a, b, s1] = biglide_joint_velocities([0 0 NaN], [0 310 0], [310 0 310], "
        "[310 620 310], 1, 1);",
        f"[a, b, c, d, s2] = biglide_dx_drho({s!r}, {s!r}, {2 * s!r}, {2 * s!r});",
        "[a, b, s3] = biglide_ikp_newton(0, 400, 10, 10);",
        "disp([s1, s2, s3]);"])
    (tmp_path / "s.m").write_text(script + "\n")
    proc = subprocess.run([OCTAVE, "--no-gui", "--quiet", "--no-window-system",
                           str(tmp_path / "s.m")], capture_output=True, text=True, timeout=60,
                          check=False)
    assert proc.returncode == 0, proc.stderr
    codes = [int(v) for v in proc.stdout.split()]
    assert codes[:4] == [cg.STATUS_OK, cg.STATUS_SINGULAR, cg.STATUS_INVALID_INPUT,
                         cg.STATUS_SINGULAR]
    assert codes[4] & (cg.STATUS_NOT_CONVERGED | cg.STATUS_SINGULAR)


# ------------------------------------------------------------------------------------------
# status codes (C and Python)


def _both():
    out = [("python", lambda name: py_call(name, "fixed"))]
    if HAVE_CC:
        out.append(("c", lambda name: c_call(name, "fixed")))
    return out


@pytest.mark.parametrize("target, make", _both(), ids=[t for t, _ in _both()])
def test_singular_poses(target, make):
    # biglide: leg 1 orthogonal to its rail (rho1 = x, det B = 0 exactly): serial
    call = make("biglide")
    *_, status = call("joint_velocities", 0.0, 310.0, 0.0, 620.0, 1.0, 1.0)
    assert status == cg.STATUS_SINGULAR
    *_, status = call("projection", 0.0, 310.0, 0.0, 620.0, 1.0, 1.0, 0.0, 0.0)
    assert status & cg.STATUS_SINGULAR
    # legs antiparallel (det A = 0, computed as rounding noise): parallel
    s = 310 / np.sqrt(2)
    *jac, status = call("dx_drho", s, s, 2 * s, 2 * s)
    assert status == cg.STATUS_SINGULAR
    assert not np.all(np.isfinite(np.array(jac, dtype=float)))
    *_, status = call("dkp_newton", 2 * s, 2 * s, s, s)
    assert status & cg.STATUS_SINGULAR
    # linear delta: leg 1 horizontal (rho1 = z)
    mech = LINEAR_DELTA
    X = np.array([-100.0, 0.0, 0.0])
    rho = np.array([0.0, *(np.sqrt(250.0**2 - np.sum((X[:2] - b) ** 2)) for b in
                           ([-90.0, 120.0], [-90.0, -120.0]))])
    assert np.max(np.abs(mech.constraint_values(X, rho))) < 1e-9
    *_, status = make("linear_delta")("joint_velocities", *X, *rho, 1.0, 2.0, 3.0)
    assert status == cg.STATUS_SINGULAR


@pytest.mark.parametrize("target, make", _both(), ids=[t for t, _ in _both()])
@pytest.mark.parametrize("fn", cg.MECHANISM_FUNCTION_NAMES)
def test_nan_input_is_invalid(target, make, fn):
    call = make("linear_delta")
    X, rho = home(LINEAR_DELTA)
    n = {"constraints": 6, "det_a": 6, "det_b": 6, "dx_drho": 6, "ikp_newton": 6,
         "dkp_newton": 6, "joint_velocities": 9, "joint_accelerations": 15, "projection": 12}[fn]
    for i in range(n):
        args = [*X, *rho, *np.ones(n - 6)][:n] if fn != "dkp_newton" else [*rho, *X]
        args[i] = float("nan")
        assert call(fn, *args)[-1] == cg.STATUS_INVALID_INPUT, (fn, i)
    args = [*X, *rho, *np.ones(n - 6)][:n] if fn != "dkp_newton" else [*rho, *X]
    args[-1] = float("inf")
    assert call(fn, *args)[-1] == cg.STATUS_INVALID_INPUT


@pytest.mark.parametrize("target, make", _both(), ids=[t for t, _ in _both()])
def test_newton_far_guess(target, make):
    for name in ("biglide", "linear_delta", "tilted"):
        mech, call = MECHS[name], make(name)
        X, rho = home(mech)
        X = X + 7.0
        for guess in (rho + 1e4, rho - 1e4, -rho, rho * 1e3, np.full_like(rho, 1e-3)):
            *r, status = call("ikp_newton", *X, *guess)
            if status == 0:  # converged: to a root (not necessarily the home branch)
                assert np.max(np.abs(mech.constraint_values(X, np.array(r)))) \
                    <= 1e-9 * float(mech.params["l"]) ** 2
            else:
                assert status & (cg.STATUS_NOT_CONVERGED | cg.STATUS_SINGULAR), status
    # no real root (|y| > l): Newton cannot converge
    *_, status = make("biglide")("ikp_newton", 0.0, 400.0, 10.0, 10.0)
    assert status & (cg.STATUS_NOT_CONVERGED | cg.STATUS_SINGULAR)
    assert status & cg.STATUS_NOT_CONVERGED or status == cg.STATUS_SINGULAR


def test_overflow_is_flagged():
    call = py_call("biglide", "fixed")
    *_, status = call("joint_accelerations", 0.0, 0.0, 310.0, 310.0, 1e200, 1e200, 1e200,
                      1e200, 0.0, 0.0)
    assert status == cg.STATUS_OVERFLOW


# ------------------------------------------------------------------------------------------
# the Orthoglide as a mechanism, names, API


@pytest.mark.parametrize("lang", cg.LANGUAGES)
@pytest.mark.parametrize("params", ["args", "fixed"])
def test_orthoglide_mechanism_gives_the_orthoglide_files(lang, params):
    assert cg.generate(lang, params=params, robot=ORTHOGLIDE) == cg.generate(lang, params=params)
    from orthoglide_cas.mechanisms import Orthoglide, make_orthoglide

    assert (cg.generate(lang, ["ikp", "projection"], params=params,
                        robot=make_orthoglide("621/2"))
            == cg.generate(lang, ["ikp", "projection"], params=params, l="621/2"))
    assert cg.generate(lang, ["dkp"], params=params, robot=Orthoglide(l=250)) \
        == cg.generate(lang, ["dkp"], params=params, l=250)


def test_orthoglide_l_conflict_and_options():
    from orthoglide_cas.mechanisms import make_orthoglide

    with pytest.raises(InputError, match="contradicts"):
        cg.generate("c", params="fixed", l=300, robot=make_orthoglide(200))
    with pytest.raises(InputError, match="applies to the Orthoglide"):
        cg.generate("c", l=300, robot=LINEAR_DELTA)
    with pytest.raises(InputError, match="mode and assembly"):
        cg.generate("c", mode="-++", robot=LINEAR_DELTA)
    with pytest.raises(InputError, match="unknown function"):
        cg.generate("c", ["ikp"], robot=LINEAR_DELTA)


def test_names_and_files():
    files = cg.generate("c", ["ikp_newton", "projection"], robot=MECHS["tilted"])
    assert sorted(files) == ["tilted.c", "tilted.h"]
    h = files["tilted.h"]
    assert "#define TILTED_NOT_CONVERGED 16" in h and "#define TILTED_SINGULAR 2" in h
    assert ("int tilted_ikp_newton(double l, double x, double y, double z, double rho1, "
            "double rho2," in h)
    assert "ORTHOGLIDE" not in h + files["tilted.c"]
    octave = cg.generate("octave", ["joint_accelerations"], robot=LINEAR_DELTA, params="fixed")
    first = octave["linear_delta_joint_accelerations.m"].splitlines()[0]
    assert first == ("function [rho1_ddot, rho2_ddot, rho3_ddot, status] = "
                     "linear_delta_joint_accelerations(x, y, z, rho1, rho2, rho3, x_dot, y_dot, "
                     "z_dot, rho1_dot, rho2_dot, rho3_dot, x_ddot, y_ddot, z_ddot)")
    crank = Mechanism(name="slider-crank", joints=["rho"], pose=["c", "s"],
                      constraints=["(rho - r*c)^2 + (r*s)^2 - L^2"], relations=["c^2 + s^2 - 1"],
                      params={"r": 5, "L": 5}, home={"c": "3/5", "s": "4/5", "rho": 6})
    assert sorted(cg.generate("python", robot=crank)) == ["slider_crank.py"]
    ns: dict = {}
    exec(cg.generate("python", robot=crank, params="fixed")["slider_crank.py"], ns)
    # an angle pair (c, s): the interface angle phi in and out (c = cos(phi), s = sin(phi))
    phi, status = ns["dkp_newton"](6.0, 1.06)  # Newton on (c, s) with c^2 + s^2 = 1 kept
    assert status == 0 and abs(phi - np.arctan2(0.8, 0.6)) < 1e-12
    *res, status = ns["constraints"](np.arctan2(0.8, 0.6), 6.0)  # F only: R holds
    assert status == 0 and len(res) == 1 and np.max(np.abs(np.array(res, dtype=float))) < 1e-12


def test_status_names_keep_their_values():
    assert {k: v for k, v in cg.STATUS_NAMES.items() if k < 16} == {
        0: "OK", 1: "OUTSIDE_WORKSPACE", 2: "SINGULAR", 4: "INVALID_INPUT", 8: "OVERFLOW"}
    assert cg.STATUS_NAMES[cg.STATUS_NOT_CONVERGED] == "NOT_CONVERGED"
    assert cg.status_names(18) == ["SINGULAR", "NOT_CONVERGED"]


def test_refused_mechanisms():
    clash = Mechanism(name="m", joints=["inv0"], pose=["x"], constraints=["x - inv0"],
                      home={"x": 0, "inv0": 0})
    with pytest.raises(InputError, match="'inv0'"):
        cg.generate("c", robot=clash)
    out = Mechanism(name="m", joints=["dx"], pose=["x"], constraints=["x - dx"],
                    home={"x": 0, "dx": 0})  # projection's output dx (error of x)
    with pytest.raises(InputError, match="output"):
        cg.generate("python", robot=out)
    n = cg.MAX_DIMENSION + 1
    big = Mechanism(name="big", joints=[f"r{i}" for i in range(n)],
                    pose=[f"x{i}" for i in range(n)],
                    constraints=[f"x{i} - r{i}" for i in range(n)],
                    home={**{f"x{i}": 0 for i in range(n)}, **{f"r{i}": 0 for i in range(n)}})
    with pytest.raises(InputError, match="at most"):
        cg.generate("c", robot=big)
    with pytest.raises(InputError, match="robot must be"):
        cg.generate("c", robot="linear_delta")


# ------------------------------------------------------------------------------------------
# command line


def test_cli_export_robot(tmp_path, capsys):
    assert main(["export", "--lang", "c", "--robot", "linear_delta", "--out", str(tmp_path),
                 "--functions", "ikp_newton,projection"]) == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["linear_delta.c", "linear_delta.h"]
    assert "linear_delta_projection_batch" in (tmp_path / "linear_delta.c").read_text()
    capsys.readouterr()
    big = tmp_path / "big"
    assert main(["export", "--lang", "python", "--robot",
                 str(ROOT / "examples" / "biglide.toml"), "--param", "l=200", "--params",
                 "fixed", "--out", str(big)]) == 0
    text = (big / "biglide.py").read_text()
    assert "param l = 200" in text and "40000" in text
    capsys.readouterr()
    og = tmp_path / "og"
    assert main(["export", "--lang", "c", "--robot", "orthoglide", "--param", "l=250",
                 "--params", "fixed", "--out", str(og)]) == 0
    assert (og / "orthoglide.c").read_text() == cg.generate("c", params="fixed",
                                                           l=250)["orthoglide.c"]
    capsys.readouterr()


@pytest.mark.parametrize("argv, message", [
    (["--robot", "nope"], "no built-in mechanism"),
    (["--robot", "linear_delta", "--param", "q=1"], "no parameter"),
    (["--robot", "linear_delta", "--l", "300"], "applies to the Orthoglide"),
    (["--robot", "linear_delta", "--functions", "ikp"], "unknown function"),
    (["--robot", "linear_delta", "--param", "l=1", "--param", "l=2"], "twice"),
])
def test_cli_export_robot_bad_input(tmp_path, capsys, argv, message):
    assert main(["export", "--lang", "c", "--out", str(tmp_path), *argv]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and message in err[0], err


# ------------------------------------------------------------------------------------------
# names of the C headers and of the Python/Octave targets (issue 20)

#: Names the C headers the generated code includes define (macros, types, functions): a
#: parameter so named made ``export --lang c`` exit 0 with C that does not compile.
LIBRARY_NAMES = ["M_PI", "M_E", "NULL", "INFINITY", "HUGE_VAL", "size_t", "DBL_EPSILON",
                 "int32_t", "sqrtf", "FP_NAN", "bool", "EXIT_FAILURE", "np", "pi", "endwhile"]


def _named_biglide(l_name: str) -> Mechanism:
    """examples/biglide.toml with its leg length named ``l_name``."""
    return Mechanism(name="named", joints=["rho1", "rho2"], pose=["x", "y"],
                     constraints=[f"(x - rho1)^2 + y^2 - {l_name}^2",
                                  f"x^2 + (y - rho2)^2 - {l_name}^2"],
                     params={l_name: 310}, home={"x": 0, "y": 0, "rho1": 310, "rho2": 310})


@pytest.mark.parametrize("name", LIBRARY_NAMES)
@pytest.mark.parametrize("lang", ["c", "python", "octave"])
def test_library_names_refused(tmp_path, capsys, name, lang):
    path = tmp_path / "m.toml"
    path.write_text('name = "named"\njoints = ["rho1", "rho2"]\npose = ["x", "y"]\n'
                    f'constraints = ["(x - rho1)^2 + y^2 - {name}^2", '
                    f'"x^2 + (y - rho2)^2 - {name}^2"]\n[params]\n{name} = "310"\n'
                    '[home]\nx = "0"\ny = "0"\nrho1 = "310"\nrho2 = "310"\n')
    assert main(["export", "--lang", lang, "--robot", str(path), "--out",
                 str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and repr(name) in err[0] and "rename it" in err[0], err


@needs_cc
@pytest.mark.parametrize("name", ["MPI", "Null", "Infinity", "huge_val", "sizet", "M"])
def test_near_library_names_compile_and_match(name, tmp_path):
    # names next to the refused ones are kept: the C compiles warning-free and computes what
    # the library computes
    mech = _named_biglide(name)
    cg.compile_c(robot=mech, params="args", directory=tmp_path,
                 cflags=(*cg.STRICT_CFLAGS, "-pedantic"))
    lib = cg.compile_c(robot=mech, params="args")
    X = np.array([[3.0, -20.0], [4.0, 15.0]])
    rho = solvers.ikp(mech, X)
    f = lib.functions["constraints"]
    assert list(f.params) == [name]
    *F, status = f(310.0, *X, *(rho + 1.0))
    assert np.all(status == 0)
    close(F, mech.constraint_values(X, rho + 1.0), "constraints")
    for fn in ("det_a", "det_b"):
        f = lib.functions[fn]
        det, status = f(*[310.0] * len(f.params), *X, *rho)
        close(det, getattr(mech, fn)(X, rho), fn)
