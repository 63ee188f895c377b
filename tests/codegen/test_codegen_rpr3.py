"""Generated code of the planar 3-RPR (``export --robot 3rpr``): φ at the interface, ``B3Y``.

The 3-RPR has an angle pair ``(c, s)`` and an algebraic parameter ``b3y = √q``; its
generated functions take the interface pose ``(x, y, phi)`` and the constant ``B3Y``.

1. Golden files (``tests/golden/3rpr/<lang>-<params>/``), compared as text with a unified
   diff; ``python3 -m pytest tests/codegen/test_codegen_rpr3.py --regen-golden`` rewrites them.
2. The C (compiled, skipped without ``cc``), the Python module and the Octave files are run
   at random interface poses near the home (hypothesis; seeded RNG for Octave) and compared
   with the library at the pose ``angles.to_pose``: the closed ``ikp`` with
   ``solvers.ikp(RPR3, X)`` (working mode ``+++``, and ``-++``), the rates with
   ``RPR3.joint_velocities``/``joint_accelerations`` (interface rates turned into pose
   rates), ``dx_drho`` and Eq. 15 with ``angles.interface_jacobian`` of ``RPR3.dx_drho`` and
   ``errors.project_rss`` (Δx, Δy in mm, Δφ in rad), the Newton IKP/DKP with the pose and the
   certified DKP solutions -- normwise relative error at most 1e-12 per output vector.
3. ``B3Y`` is the correctly rounded double of ``7√4264957983/28400`` (checked against a
   60-digit decimal square root), the radical appears nowhere, ``cos(phi)`` once per
   function; a cubic algebraic parameter works the same way; the refusals are one line.
"""

from __future__ import annotations

import decimal
import difflib
import inspect
import re
import shutil
import subprocess
from functools import cache
from pathlib import Path

import numpy as np
import pytest
import sympy as sp
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from orthoglide_cas import codegen as cg
from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.base.paper import K as PAPER_K
from orthoglide_cas.cli import main
from orthoglide_cas.errors import project_rss
from orthoglide_cas.kinematics import solvers
from orthoglide_cas.mechanism import Mechanism, RealAlgebraic, angles
from orthoglide_cas.mechanisms import LINEAR_DELTA, RPR3

GOLDEN = Path(__file__).resolve().parents[1] / "golden" / "3rpr"
PREFIX = "m_3rpr"
HAVE_CC = cg.c_compiler() is not None
OCTAVE = shutil.which("octave-cli") or shutil.which("octave")
needs_cc = pytest.mark.skipif(not HAVE_CC, reason="no C compiler (cc) on this machine")
needs_octave = pytest.mark.skipif(OCTAVE is None, reason="octave not installed")
K = tuple(float(v) for v in PAPER_K)
RTOL = 1e-12
HOME = angles.from_pose(RPR3, [float(v) for v in RPR3.home_pose])  # (14.92, -1.34, 1.0057)
SETTINGS = settings(max_examples=15, deadline=None,
                    suppress_health_check=[HealthCheck.function_scoped_fixture])
COMBOS = [(lang, params) for lang in cg.LANGUAGES for params in ("args", "fixed")]


# ------------------------------------------------------------------------------------------
# references from the library


def pose_rates(X, XdI, XddI):
    """Interface rates (x_dot, y_dot, phi_dot, ...) -> pose rates (x, y, c, s)."""
    c, s = X[2], X[3]
    w, a = XdI[2], XddI[2]
    return (np.array([XdI[0], XdI[1], -s * w, c * w]),
            np.array([XddI[0], XddI[1], -c * w * w - s * a, -s * w * w + c * a]))


def interface_det(X, rho):
    """|det A_phi| over its Hadamard bound (A_phi = dF/d(x, y, phi)): the conditioning."""
    A = RPR3.jacobian_a(X, rho)
    c, s = X[2], X[3]
    Aphi = np.stack([A[:, 0], A[:, 1], c * A[:, 3] - s * A[:, 2]], axis=1)
    Am = np.moveaxis(Aphi, (0, 1), (-2, -1))
    return np.abs(np.linalg.det(Am)) / np.prod(np.linalg.norm(Am, axis=-1), axis=-1)


def sample(offsets, rates):
    """(XI, X, rho, XdI, XddI): interface poses home + offsets (2 mm, 0.2 rad), the pose,
    the library's IKP (+++), interface rates up to 100 mm/s, 1 rad/s, 1000 mm/s^2, 10 rad/s^2."""
    offsets, rates = np.asarray(offsets, dtype=float), np.asarray(rates, dtype=float)
    XI = HOME[:, None] + np.array([2.0, 2.0, 0.2])[:, None] * offsets
    X = angles.to_pose(RPR3, XI)
    rho = solvers.ikp(RPR3, X)
    scale = np.array([100.0, 100.0, 1.0])[:, None]
    return XI, X, rho, scale * rates[:3], 10 * scale * rates[3:]


def references(X, rho, XdI, XddI) -> dict[str, np.ndarray]:
    Xd, Xdd = pose_rates(X, XdI, XddI)
    rhod = RPR3.joint_velocities(X, rho, Xd)
    rhodd = RPR3.joint_accelerations(X, rho, Xd, rhod, Xdd)
    jac = angles.interface_jacobian(RPR3, X, RPR3.dx_drho(X, rho))
    e = K[0] + K[1] * rhod + K[2] * rhodd  # errors.ErrorModel (Eq. 12) at Eq. 13
    return {"rhod": rhod, "rhodd": rhodd, "jac": jac, "proj": project_rss(jac, e),
            "F": RPR3.constraint_values(X, rho), "det_a": RPR3.det_a(X, rho),
            "det_b": RPR3.det_b(X, rho)}


def close(got, ref, what: str, rtol: float = RTOL, floor: float = 1e-300) -> None:
    """Normwise relative error at most ``rtol`` (relative to ``floor`` at least: zero rates)."""
    got, ref = np.asarray(got, dtype=float), np.asarray(ref, dtype=float)
    err = float(np.max(np.abs(got - ref))) / max(float(np.max(np.abs(ref))), floor)
    assert err <= rtol, f"{what}: normwise relative error {err:.2e}"


def param_values(names) -> list[float]:
    """Leading arguments: the 3-RPR's parameters (b3y as its float), then k1, k2, k3."""
    values = {**{k: float(v) for k, v in RPR3.params.items()},
              "k1": K[0], "k2": K[1], "k3": K[2]}
    return [values[n] for n in names]


def check_all(call, XI, X, rho, XdI, XddI) -> None:
    """Every generated function, through ``call(name, *inputs) -> (*outputs, status)``."""
    ref = references(X, rho, XdI, XddI)
    *r, status = call("ikp", *XI)
    assert np.all(status == 0)
    close(r, rho, "ikp")
    *F, status = call("constraints", *XI, *rho)
    assert np.all(status == 0) and len(F) == 3  # the relation c^2 + s^2 - 1 holds
    assert np.max(np.abs(np.array(F) - ref["F"])) <= RTOL * np.max(rho) ** 2, "constraints"
    *F, status = call("constraints", *XI, *(rho + 0.5))  # off the constraints
    close(F, RPR3.constraint_values(X, rho + 0.5), "constraints off")
    for name in ("det_a", "det_b"):
        det, status = call(name, *XI, *rho)
        close(det, ref[name], name)
    *jac, status = call("dx_drho", *XI, *rho)
    assert np.all(status == 0)
    close(np.array(jac).reshape(ref["jac"].shape), ref["jac"], "dx_drho")
    *rhod, status = call("joint_velocities", *XI, *rho, *XdI)
    assert np.all(status == 0)
    close(rhod, ref["rhod"], "joint_velocities")
    *rhodd, status = call("joint_accelerations", *XI, *rho, *XdI, *ref["rhod"], *XddI)
    assert np.all(status == 0)
    close(rhodd, ref["rhodd"], "joint_accelerations")
    *proj, status = call("projection", *XI, *rho, *XdI, *XddI)
    assert np.all(status == 0)
    close(proj, ref["proj"], "projection")
    *r, status = call("ikp_newton", *XI, *(rho + 1.0))
    assert np.all(status == 0)
    close(r, rho, "ikp_newton")
    guess = XI + np.array([0.2, -0.2, 0.03])[:, None]
    *x, status = call("dkp_newton", *rho, *guess)
    assert np.all(status == 0)
    close(x, XI, "dkp_newton (the pose, phi = atan2(s, c))")


@cache
def clib(params: str):
    return cg.compile_c(robot=RPR3, params=params)


def c_call(params: str):
    lib = clib(params)

    def call(fn, *inputs):
        f = lib.functions[fn]
        return f(*param_values(f.params), *inputs)
    return call


@cache
def pymod(params: str) -> dict:
    ns: dict = {}
    exec(cg.generate("python", robot=RPR3, params=params)[f"{PREFIX}.py"], ns)
    return ns


def py_call(params: str):
    ns = pymod(params)

    def call(fn, *inputs):
        f = ns[fn]
        names = list(inspect.signature(f).parameters)[: -len(inputs)]
        return f(*param_values(names), *inputs)
    return call


def data_strategy(n: int = 4):
    unit = st.floats(-1.0, 1.0, allow_nan=False)
    rows = st.lists(unit, min_size=n, max_size=n)
    return st.tuples(st.lists(rows, min_size=3, max_size=3),
                     st.lists(rows, min_size=6, max_size=6))


def well_conditioned(X, rho) -> bool:
    return bool(np.all(interface_det(X, rho) > 1e-2))


# ------------------------------------------------------------------------------------------
# Layer 1: golden files


@pytest.mark.parametrize(("lang", "params"), COMBOS)
def test_golden(lang, params, request):
    files = cg.generate(lang, params=params, robot=RPR3)
    folder = GOLDEN / f"{lang}-{params}"
    if request.config.getoption("--regen-golden"):
        folder.mkdir(parents=True, exist_ok=True)
        for old in folder.iterdir():
            old.unlink()
        for name, text in files.items():
            (folder / name).write_text(text)
        pytest.skip(f"regenerated {folder}")
    expected = sorted(p.name for p in folder.iterdir()) if folder.is_dir() else []
    assert sorted(files) == expected, "file set differs; rerun with --regen-golden if intended"
    recorded = re.search(r"sympy (\S+?)\)", (folder / expected[0]).read_text()).group(1)
    if recorded != sp.__version__:
        pytest.skip(f"golden files were generated with sympy {recorded}, this is "
                    f"{sp.__version__}: check the diff and rerun with --regen-golden")
    for name, text in files.items():
        want = (folder / name).read_text()
        if text != want:
            diff = "".join(difflib.unified_diff(
                want.splitlines(True), text.splitlines(True),
                fromfile=f"golden/3rpr/{lang}-{params}/{name}", tofile=f"generated/{name}", n=2))
            pytest.fail(f"{name} differs from its golden file "
                        "(pytest tests/codegen/test_codegen_rpr3.py --regen-golden):"
                        f"\n{diff[:6000]}")


# ------------------------------------------------------------------------------------------
# Layer 2: compiled C, Python, Octave against the library


@needs_cc
@pytest.mark.parametrize("params", ["fixed", "args"])
@SETTINGS
@given(data=data_strategy())
def test_c_matches_library(params, data):
    XI, X, rho, XdI, XddI = sample(*data)
    assume(well_conditioned(X, rho))
    check_all(c_call(params), XI, X, rho, XdI, XddI)


@pytest.mark.parametrize("params", ["fixed", "args"])
@SETTINGS
@given(data=data_strategy())
def test_python_matches_library(params, data):
    XI, X, rho, XdI, XddI = sample(*data)
    assume(well_conditioned(X, rho))
    check_all(py_call(params), XI, X, rho, XdI, XddI)


@needs_cc
def test_c_scalar_equals_batch():
    lib = clib("fixed")
    rng = np.random.default_rng(5)
    XI, X, rho, XdI, XddI = sample(rng.uniform(-1, 1, (3, 4)), rng.uniform(-1, 1, (6, 4)))
    inputs = {"constraints": (*XI, *rho), "det_a": (*XI, *rho), "det_b": (*XI, *rho),
              "ikp": (*XI,), "dx_drho": (*XI, *rho), "joint_velocities": (*XI, *rho, *XdI),
              "joint_accelerations": (*XI, *rho, *XdI, *rho, *XddI),
              "projection": (*XI, *rho, *XdI, *XddI), "ikp_newton": (*XI, *(rho + 1)),
              "dkp_newton": (*rho, *(XI + 0.05))}
    assert sorted(inputs) == sorted(cg.mechanism_function_names(RPR3))
    for fn, args in inputs.items():
        batch = lib.functions[fn](*args)
        for i in range(XI.shape[1]):
            scalar = lib.functions[fn].scalar(*(float(a[i]) for a in args))
            assert [float(b[i]) for b in batch[:-1]] == list(scalar[:-1]), fn
            assert scalar[-1] == 0 and batch[-1] == 0, fn


@needs_cc
@pytest.mark.parametrize("params", ["fixed", "args"])
def test_c_compiles_warning_free(params, tmp_path):
    cg.compile_c(robot=RPR3, params=params, directory=tmp_path,
                 cflags=(*cg.STRICT_CFLAGS, "-pedantic"))


@needs_cc
def test_dkp_newton_finds_a_certified_assembly_mode():
    """From a guess near each of the six certified modes at the literature's joints,
    dkp_newton returns that mode (phi = atan2(s, c) at the interface)."""
    rho = [14.98, 15.38, 12.0]
    sols = solvers.dkp_solutions(RPR3, rho)
    assert len(sols) == 6 and all(s.proved for s in sols)
    call = c_call("fixed")
    for sol in sols:
        XI = angles.from_pose(RPR3, sol.value)
        *x, status = call("dkp_newton", *rho, *(XI + np.array([0.01, -0.01, 0.002])))
        assert status == 0
        close(x, XI, "dkp_newton")
        assert sol.contains(angles.to_pose(RPR3, np.array(x)))


@needs_cc
def test_ikp_working_mode():
    XI = HOME[:, None] + np.array([[0.5, -0.5], [0.3, 0.1], [0.05, -0.1]])
    X = angles.to_pose(RPR3, XI)
    lib = cg.compile_c(["ikp"], robot=RPR3, params="fixed", mode="-+-")
    *r, status = lib.ikp(*XI)
    assert status == 0
    close(r, solvers.ikp(RPR3, X, "-+-"), "ikp -+-")
    assert np.all(np.array(r)[[0, 2]] < 0)
    with pytest.raises(InputError, match="3 signs"):
        cg.generate("c", ["ikp"], robot=RPR3, mode="+-")
    with pytest.raises(InputError, match="mode and assembly"):
        cg.generate("c", robot=LINEAR_DELTA, mode="-++")


@needs_octave
def test_octave_matches_library(tmp_path):
    cg.write("octave", tmp_path, robot=RPR3, params="fixed")
    rng = np.random.default_rng(11)
    XI, X, rho, XdI, XddI = sample(rng.uniform(-1, 1, (3, 6)), rng.uniform(-1, 1, (6, 6)))
    assert well_conditioned(X, rho)
    ref = references(X, rho, XdI, XddI)

    def mat(rows):
        return "[" + "; ".join(" ".join(repr(float(v)) for v in r) for r in rows) + "]"

    def rows(name, n, shift=""):
        return ", ".join(f"{name}({i + 1}, :){shift}" for i in range(n))

    lines = [f"addpath('{tmp_path}');", f"X = {mat(XI)};", f"R = {mat(rho)};",
             f"Xd = {mat(XdI)};", f"Xdd = {mat(XddI)};", f"Rd = {mat(ref['rhod'])};"]
    xs, rs, xds, xdds, rds = (rows("X", 3), rows("R", 3), rows("Xd", 3), rows("Xdd", 3),
                              rows("Rd", 3))
    calls = {"ikp": (xs, 3), "dx_drho": (f"{xs}, {rs}", 9),
             "joint_velocities": (f"{xs}, {rs}, {xds}", 3),
             "joint_accelerations": (f"{xs}, {rs}, {xds}, {rds}, {xdds}", 3),
             "projection": (f"{xs}, {rs}, {xds}, {xdds}", 3),
             "ikp_newton": (f"{xs}, {rows('R', 3, ' + 1')}", 3),
             "dkp_newton": (f"{rs}, X(1, :) + 0.2, X(2, :) - 0.2, X(3, :) + 0.03", 3),
             "det_a": (f"{xs}, {rs}", 1)}
    for fn, (args, n) in calls.items():
        outs = ", ".join(f"o{i}" for i in range(n))
        lines.append(f"[{outs}, s] = {PREFIX}_{fn}({args});")
        lines.append(f"dlmwrite('{tmp_path / fn}.csv', [{'; '.join(f'o{i}' for i in range(n))}; "
                     "double(s)], 'precision', 17);")
    (tmp_path / "run.m").write_text("\n".join(lines) + "\n")
    proc = subprocess.run([OCTAVE, "--no-gui", "--quiet", "--no-window-system",
                           str(tmp_path / "run.m")], capture_output=True, text=True,
                          timeout=180, check=False)
    assert proc.returncode == 0, proc.stderr
    expect = {"ikp": rho, "dx_drho": ref["jac"].reshape(9, -1), "joint_velocities": ref["rhod"],
              "joint_accelerations": ref["rhodd"], "projection": ref["proj"],
              "ikp_newton": rho, "dkp_newton": XI, "det_a": ref["det_a"][None]}
    for fn, want in expect.items():
        got = np.loadtxt(tmp_path / f"{fn}.csv", delimiter=",", ndmin=2)
        assert not got[-1].any(), f"{fn}: nonzero status {got[-1]}"
        close(got[:-1], want, f"octave {fn}")


# ------------------------------------------------------------------------------------------
# Layer 3: the interface, the constant, status codes, refusals


def test_b3y_is_the_correctly_rounded_double():
    decimal.getcontext().prec = 60
    exact = (decimal.Decimal(208982941167) / decimal.Decimal(806560000)).sqrt()
    nearest = float(exact)  # Decimal -> float rounds correctly
    # within half an ulp (2**-48 in [16, 32)), 60 digits away from the midpoints: decided
    assert abs(decimal.Decimal(nearest) - exact) < decimal.Decimal(2) ** -49 - \
        decimal.Decimal(10) ** -50
    text = {lang: "".join(cg.generate(lang, robot=RPR3, params="fixed").values())
            for lang in cg.LANGUAGES}
    assert f"static const double B3Y = {nearest!r};" in text["c"]
    assert f"\nB3Y = {nearest!r}\n" in text["python"]
    assert f"  B3Y = {nearest!r};" in text["octave"]
    for lang, code in text.items():
        assert "4264957983" in code, lang  # named in the comment, once per definition
        assert "sqrt(4264957983)" not in code.replace("7*sqrt(4264957983)/28400", ""), lang
        assert "B3Y*B3Y" not in code and "b3y" not in re.sub(r"b3y = [^\n]*", "", code), lang
    assert text["c"].count("static const double B3Y") == 1
    # args: b3y is an argument like the others, no constant
    args = cg.generate("c", ["ikp"], robot=RPR3, params="args")[f"{PREFIX}.c"]
    assert "B3Y" not in args and "double b3x, double b3y, double x" in args


def test_interface_signatures_and_one_cos_per_function():
    files = cg.generate("c", robot=RPR3, params="fixed")
    h, c = files[f"{PREFIX}.h"], files[f"{PREFIX}.c"]
    assert "int m_3rpr_ikp(double x, double y, double phi, double *out_rho1," in h
    assert ("int m_3rpr_projection(double x, double y, double phi, double rho1, double rho2, "
            "double rho3," in h) and "double phi_dot, double x_ddot" in h
    assert "double *out_dphi" in h and "double *out_phi" in h  # Eq. 15's dphi, DKP's phi
    bodies = re.split(r"\n(?=int m_3rpr_)", c)[1:]
    for body in bodies:
        uses = body.count("cos(phi")
        assert uses <= 1, body.splitlines()[0]
        assert body.count("sin(phi") == uses
    assert "*out_phi = atan2(s, c);" in c
    py = cg.generate("python", ["dkp_newton"], robot=RPR3)[f"{PREFIX}.py"]
    assert "c = numpy.cos(phi)" in py and "numpy.arctan2(s, c)" in py


@pytest.mark.parametrize("target", ["python", "c"])
def test_status_codes(target):
    if target == "c" and not HAVE_CC:
        pytest.skip("no C compiler")
    call = py_call("fixed") if target == "python" else c_call("fixed")
    XI = HOME
    rho = solvers.ikp(RPR3, angles.to_pose(RPR3, XI))
    args = [*XI, *rho, 1.0, 1.0, 0.1, 10.0, 10.0, 1.0]
    for i in range(len(args)):
        bad = list(args)
        bad[i] = float("nan")
        assert call("projection", *bad)[-1] == cg.STATUS_INVALID_INPUT, i
    assert call("ikp", XI[0], XI[1], float("inf"))[-1] == cg.STATUS_INVALID_INPUT
    # serial singularity: B1 = A1, rho1 = 0, det B = 8 rho1 rho2 rho3 = 0
    X0 = np.array([0.0, 0.0, 0.6, 0.8])
    XI0 = angles.from_pose(RPR3, X0)
    rho0 = solvers.ikp(RPR3, X0)
    assert rho0[0] == 0.0
    *_, status = call("joint_velocities", *XI0, *rho0, 1.0, 2.0, 0.1)
    assert status == cg.STATUS_SINGULAR
    # parallel singularity: det A = 0 (bisection in phi at the home's x, y)
    def det_at(p):
        X = angles.to_pose(RPR3, [XI[0], XI[1], p])
        return float(RPR3.det_a(X, solvers.ikp(RPR3, X)))
    phis = np.linspace(-np.pi, np.pi, 721)
    vals = [det_at(p) for p in phis]
    k = next(i for i in range(len(vals) - 1) if vals[i] * vals[i + 1] < 0)
    lo, hi = phis[k], phis[k + 1]
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if det_at(mid) * det_at(lo) > 0 else (lo, mid)
    Xs = angles.to_pose(RPR3, [XI[0], XI[1], lo])
    *jac, status = call("dx_drho", XI[0], XI[1], lo, *solvers.ikp(RPR3, Xs))
    assert status == cg.STATUS_SINGULAR
    assert not np.all(np.isfinite(np.array(jac, dtype=float)))


def test_cubic_algebraic_parameter():
    """Any degree: h = the real cube root of 2 is the constant H, h**3 reduced to 2."""
    cube = RealAlgebraic((-2, 0, 0, 1), 1, 2)
    mech = Mechanism(name="cubic", joints=["rho"], pose=["x"],
                     constraints=["rho - h^4*x - h^3"], params={"h": cube},
                     home={"x": 0, "rho": 2})  # rho = 2 h x + 2
    decimal.getcontext().prec = 60
    h = float(decimal.Decimal(2) ** (decimal.Decimal(1) / 3))
    text = cg.generate("python", robot=mech, params="fixed")["cubic.py"]
    assert f"\nH = {h!r}\n" in text and "exactly 2**(1/3)" in text  # the comment
    code = "\n".join(ln for ln in text.splitlines() if not ln.startswith("#"))
    assert "2**(1/3)" not in code and "(H*(H*H))" not in code  # h**3, h**4 reduced
    ns: dict = {}
    exec(text, ns)
    x = np.array([0.5, 1.0, 3.0])
    rho = 2 * h * x + 2
    j, status = ns["dx_drho"](x, rho)
    assert not status.any()
    close(j, mech.dx_drho(x[None], rho[None])[0, 0], "dx_drho")
    r, status = ns["ikp_newton"](x, rho + 1)
    assert not status.any()
    close(r, rho, "ikp_newton")


def test_refusals_are_one_line():
    cube = RealAlgebraic((-2, 0, 0, 1), 1, 2)
    clash = Mechanism(name="clash", joints=["H"], pose=["x"], constraints=["H - h*x"],
                      params={"h": cube}, home={"x": 0, "H": 0})
    with pytest.raises(InputError, match="constant H of the algebraic parameter h"):
        cg.generate("c", robot=clash, params="fixed")
    assert cg.generate("c", robot=clash, params="args")  # h an argument: no constant
    phi = Mechanism(name="crank", joints=["phi"], pose=["c", "s"],
                    constraints=["(phi - 5*c)^2 + (5*s)^2 - 25"], relations=["c^2 + s^2 - 1"],
                    home={"c": "3/5", "s": "4/5", "phi": 6})
    with pytest.raises(InputError, match="'phi' names an interface angle"):
        cg.generate("c", robot=phi)
    with pytest.raises(InputError, match="unknown function"):
        cg.generate("c", ["ikp"], robot=LINEAR_DELTA)  # not in squared form: ikp_newton


# ------------------------------------------------------------------------------------------
# command line


@pytest.mark.parametrize("lang", cg.LANGUAGES)
def test_cli_export_3rpr(lang, tmp_path, capsys):
    assert main(["export", "--robot", "3rpr", "--lang", lang, "--params", "fixed",
                 "--functions", "ikp,projection", "--out", str(tmp_path)]) == 0
    printed = capsys.readouterr().out.split()
    want = cg.generate(lang, ["ikp", "projection"], robot=RPR3, params="fixed")
    assert sorted(Path(p).name for p in printed) == sorted(want)
    for name, text in want.items():
        assert (tmp_path / name).read_text() == text


@pytest.mark.parametrize("argv, message", [
    (["--functions", "ikp,nope"], "unknown function"),
    (["--mode", "++"], "3 signs"),
    (["--assembly", "1"], "mode and assembly"),
])
def test_cli_export_3rpr_bad_input(tmp_path, capsys, argv, message):
    assert main(["export", "--lang", "c", "--robot", "3rpr", "--out", str(tmp_path),
                 *argv]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and message in err[0], err
