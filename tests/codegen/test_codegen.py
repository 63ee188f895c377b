"""Generated code: golden files, compile-and-run against the library, Python, Octave, balls.

Layers
------
1. Golden files (``tests/golden/<lang>-<params>/``), compared as text with a unified diff;
   ``python3 -m pytest tests/codegen/test_codegen.py --regen-golden`` rewrites them.
2. The C (compiled with ``cc``), the Python module and the Octave files (``octave-cli``) are
   run at seeded random workspace points and compared with the library's numpy path
   (normwise relative error <= 1e-12 per output vector).
3. The C outputs lie in ``arb`` balls of the *library's* sympy expressions evaluated exactly at
   the same double inputs (widened by a few ulps of the output's magnitude for the C's own
   rounding), and inside the certified enclosures of :func:`orthoglide_cas.certify.enclose_at`
   along a paper trajectory.
"""

from __future__ import annotations

import ast
import difflib
import importlib.util
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import sympy as sp
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from orthoglide_cas import codegen as cg
from orthoglide_cas import kinematics as kin
from orthoglide_cas.base.paper import TABLE2, table2_tolerance, table2_value
from orthoglide_cas.base.paper import K as PAPER_K
from orthoglide_cas.cli import main
from orthoglide_cas.errors import PAPER_SCALE, ErrorModel, axis_statistics, project_rss
from orthoglide_cas.mechanisms import Orthoglide
from orthoglide_cas.path.trajectory import joint_motion, paper_trajectories

GOLDEN = Path(__file__).resolve().parents[1] / "golden"
HAVE_CC = cg.c_compiler() is not None
OCTAVE = shutil.which("octave-cli")
needs_cc = pytest.mark.skipif(not HAVE_CC, reason="no C compiler (cc) on this machine")
needs_octave = pytest.mark.skipif(OCTAVE is None, reason="octave-cli not installed "
                                  "(Debian package 'octave')")
K_FLOAT = tuple(float(v) for v in PAPER_K)
RTOL = 1e-12
COMBOS = [(lang, params) for lang in cg.LANGUAGES for params in ("args", "fixed")]


# ------------------------------------------------------------------------------------------
# Reference values from the library's numpy path


def well_conditioned(X, rho):
    """|det V| >= 0.2 |v1||v2||v3| for the legs v_i = X - rho_i e_i (det A = 8 det V)."""
    norms = np.prod(np.linalg.norm(kin.leg_vectors(X, rho), axis=1), axis=0)
    return np.abs(kin.det_a(X, rho)) / 8 >= 0.2 * norms


def workspace_points(n: int, seed: int, l: float = 310.0):
    """Seeded random (X, Xd, Xdd) in the workspace, kept away from singularities.

    X is uniform in the cube |X_i| <= 0.48 l, kept where the legs are far from coplanar
    (|det V| >= 0.2 |v1||v2||v3|) and from orthogonal to their axes; rates up to
    1 m/s and 10 m/s^2 (the actuators' range).
    """
    rng = np.random.default_rng(seed)
    X = rng.uniform(-0.48 * l, 0.48 * l, (3, 4 * n))
    robot = Orthoglide(l=sp.Rational(str(l)))
    rho = kin.ikp(X, robot=robot)
    keep = np.flatnonzero(well_conditioned(X, rho))[:n]
    assert keep.size == n
    X = X[:, keep]
    Xd = rng.uniform(-1000.0, 1000.0, (3, n))
    Xdd = rng.uniform(-10000.0, 10000.0, (3, n))
    return X, Xd, Xdd


def reference(name: str, X, Xd, Xdd, l: float = 310.0, k=K_FLOAT):
    """(inputs as rows, outputs as rows) of one exported function, from the numpy library."""
    robot = Orthoglide(l=sp.Rational(str(l)))
    rho = kin.ikp(X, robot=robot)
    rhod = kin.joint_velocities(X, rho, Xd)
    rhodd = kin.joint_accelerations(X, rho, Xd, rhod, Xdd)
    if name == "ikp":
        return X, rho
    if name == "dkp":
        return rho, kin.dkp(rho, robot=robot)
    if name == "dx_drho":
        return X, kin.dx_drho(X, rho).reshape(9, -1)
    if name == "joint_velocities":
        return np.vstack([X, Xd]), rhod
    if name == "joint_accelerations":
        return np.vstack([X, Xd, Xdd]), rhodd
    e = ErrorModel(*k)(rhod, rhodd)
    if name == "joint_errors":
        return np.vstack([rhod, rhodd]), e
    if name == "projection_joints":
        Xb = kin.dkp(rho, robot=robot)
        return np.vstack([rho, rhod, rhodd]), project_rss(kin.dx_drho(Xb, rho), e)
    assert name == "projection"
    return np.vstack([X, Xd, Xdd]), project_rss(kin.dx_drho(X, rho), e)


def param_values(spec, l=310.0, k=K_FLOAT):
    values = {"l": l, "k1": k[0], "k2": k[1], "k3": k[2]}
    return [values[p] for p in spec.param_names]


def normwise_error(got, ref):
    got, ref = np.asarray(got, dtype=float), np.asarray(ref, dtype=float)
    scale = np.max(np.abs(ref), axis=0)
    return float(np.max(np.max(np.abs(got - ref), axis=0) / scale))


@pytest.fixture(scope="module")
def points():
    return workspace_points(300, seed=20261213)


@pytest.fixture(scope="module")
def clib():
    if not HAVE_CC:
        pytest.skip("no C compiler (cc) on this machine")
    return cg.compile_c(params="args")


@pytest.fixture(scope="module")
def clib_fixed():
    if not HAVE_CC:
        pytest.skip("no C compiler (cc) on this machine")
    return cg.compile_c(params="fixed")


def load_python(tmp_path: Path, params: str):
    path = cg.write("python", tmp_path / params, params=params)[0]
    spec = importlib.util.spec_from_file_location(f"og_generated_{params}", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


# ------------------------------------------------------------------------------------------
# Layer 1: golden files


@pytest.mark.parametrize(("lang", "params"), COMBOS)
def test_golden(lang, params, request):
    files = cg.generate(lang, params=params)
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
    # sympy's cse and printers shape the text: golden files belong to one sympy version
    recorded = re.search(r"sympy (\S+?)\)", (folder / expected[0]).read_text()).group(1)
    if recorded != sp.__version__:
        pytest.skip(f"golden files were generated with sympy {recorded}, this is "
                    f"{sp.__version__}: check the diff and rerun with --regen-golden")
    for name, text in files.items():
        want = (folder / name).read_text()
        if text != want:
            diff = "".join(difflib.unified_diff(
                want.splitlines(True), text.splitlines(True),
                fromfile=f"golden/{lang}-{params}/{name}", tofile=f"generated/{name}", n=2))
            pytest.fail(f"{name} differs from its golden file "
                        f"(pytest tests/codegen/test_codegen.py --regen-golden):\n{diff[:6000]}")


def test_generation_is_deterministic_across_hash_seeds():
    code = ("from orthoglide_cas import codegen as cg; import sys; "
            "sys.stdout.write(cg.generate('c', ['dkp', 'projection'])['orthoglide.c'])")
    env = {**os.environ, "PYTHONHASHSEED": "987654"}
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         env=env, check=True, cwd=Path(__file__).resolve().parents[2]).stdout
    assert out == cg.generate("c", ["dkp", "projection"])["orthoglide.c"]


@pytest.mark.parametrize(("lang", "params"), COMBOS)
def test_banner_and_printing_rules(lang, params):
    files = cg.generate(lang, params=params)
    for text in files.values():
        head = "\n".join(text.splitlines()[:12])
        assert "Generated by orthoglide_cas.codegen" in head
        assert f"params = {params}" in head
        # deterministic banner: no dates, times or absolute paths
        assert "/work" not in text and "/tmp" not in text
        assert not any(w in text for w in ("2025-", "2026-", "2027-"))
        assert "pow(" not in text and "**" not in text and ".^" not in text
    if lang == "c":
        assert "sqrt(" in files["orthoglide.c"]
        assert "ORTHOGLIDE_OUTSIDE_WORKSPACE 1" in files["orthoglide.h"]


def test_fixed_constants_are_exact():
    src = cg.generate("c", ["joint_errors"], params="fixed", k=("4e-5", "5e-7", "2.4e-7"))
    assert "1.0/25000.0" in src["orthoglide.c"]  # 4e-5 exactly, rounded once by the compiler
    spec = cg.function_spec("ikp", params="fixed", l="310.5")
    assert sp.Rational(621, 2) ** 2 in spec.results[0].atoms(sp.Rational)  # l^2, exact


def test_operation_counts_match_the_tree():
    counts = cg.operation_counts(cg.program("projection", "fixed"))
    # 3 IKP roots + 3 Eq. 15 roots; 3 leg denominators (shared by rhod and rhodd) + det(A)
    assert counts["sqrt"] == 6 and counts["div"] == 4
    assert counts["mul"] > 0 and counts["add"] > 0
    # from joints: the DKP's one root and its one division (by M, after factoring); det(A) for
    # dX/drho; the 3 Eq. 15 roots
    counts = cg.operation_counts(cg.program("projection_joints", "fixed"))
    assert counts["sqrt"] == 4 and counts["div"] == 2


# ------------------------------------------------------------------------------------------
# Layer 2: compile and run


@needs_cc
@pytest.mark.parametrize("params", ["args", "fixed"])
def test_c_compiles_warning_free(params, tmp_path):
    files = cg.generate("c", params=params)
    for name, text in files.items():
        (tmp_path / name).write_text(text)
    cmd = [cg.c_compiler(), *cg.STRICT_CFLAGS, "-pedantic", "-c", str(tmp_path / "orthoglide.c"),
           "-o", str(tmp_path / "o.o")]
    proc = subprocess.run(cmd, capture_output=True, text=True, check=False)
    assert proc.returncode == 0 and proc.stderr == "", proc.stderr


@needs_cc
@pytest.mark.skipif(shutil.which("c++") is None, reason="no C++ compiler")
def test_c_header_links_from_cpp(tmp_path):
    """The header is usable from C++ (extern "C", __restrict) and links with the C object."""
    for name, text in cg.generate("c", ["ikp"], params="fixed").items():
        (tmp_path / name).write_text(text)
    (tmp_path / "main.cpp").write_text(
        '#include "orthoglide.h"\n#include <cstdio>\nint main() { double r[3];\n'
        "  int s = orthoglide_ikp(0.0, 0.0, 0.0, r, r + 1, r + 2);\n"
        '  std::printf("%d %.1f\\n", s, r[0]); return 0; }\n')
    cc, cxx = cg.c_compiler(), shutil.which("c++")
    subprocess.run([cc, *cg.STRICT_CFLAGS, "-c", "orthoglide.c", "-o", "o.o"], cwd=tmp_path,
                   check=True)
    subprocess.run([cxx, "-Wall", "-Wextra", "-Werror", "main.cpp", "o.o", "-lm", "-o", "m"],
                   cwd=tmp_path, check=True)
    out = subprocess.run([str(tmp_path / "m")], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["0", "310.0"]


@needs_cc
@pytest.mark.parametrize("name", cg.FUNCTION_NAMES)
def test_c_batch_matches_library(clib, clib_fixed, points, name):
    ins, ref = reference(name, *points)
    fn = getattr(clib, name)
    *outs, status = fn(*param_values(cg.function_spec(name)), *ins)
    assert status == cg.STATUS_OK
    assert normwise_error(outs, ref) <= RTOL
    *outs_fixed, status = getattr(clib_fixed, name)(*ins)
    assert status == cg.STATUS_OK
    assert normwise_error(outs_fixed, ref) <= RTOL


@needs_cc
def test_c_scalar_equals_batch(clib, points):
    ins, _ = reference("projection", *points)
    par = param_values(cg.function_spec("projection"))
    *batch, _ = clib.projection(*par, *ins[:, :20])
    for j in range(20):
        *one, status = clib.projection.scalar(*par, *ins[:, j])
        assert status == 0
        assert one == [float(b[j]) for b in batch]


@needs_cc
def test_c_parameter_l_is_used(clib):
    X, Xd, Xdd = workspace_points(50, seed=5, l=400.0)
    for name in ("ikp", "projection", "joint_accelerations"):
        ins, ref = reference(name, X, Xd, Xdd, l=400.0, k=(1e-3, 2e-4, 3e-5))
        spec = cg.function_spec(name)
        *outs, status = getattr(clib, name)(*param_values(spec, 400.0, (1e-3, 2e-4, 3e-5)), *ins)
        assert status == 0 and normwise_error(outs, ref) <= RTOL


@needs_cc
def test_c_other_modes(points):
    """Another working mode and the other assembly mode, through the Python and C targets."""
    X = points[0][:, :50]
    lib = cg.compile_c(["ikp", "dkp", "joint_velocities"], params="fixed", mode="-+-",
                       assembly=+1)
    rho = kin.ikp(X, mode="-+-")
    *got, status = lib.ikp(*X)
    assert status == 0 and normwise_error(got, rho) <= RTOL
    rho_p = kin.ikp(X)  # dkp(+1) of the default-mode joints: the other assembly
    ref = kin.dkp(rho_p, assembly=+1)
    *got, status = lib.dkp(*rho_p)
    assert status == 0 and normwise_error(got, ref) <= RTOL
    Xd = points[1][:, :50]
    *got, status = lib.joint_velocities(*X, *Xd)
    assert status == 0 and normwise_error(got, kin.joint_velocities(X, rho, Xd)) <= RTOL


@needs_cc
def test_c_return_codes(clib):
    l = 310.0
    # outside: y^2 + z^2 > l^2 only hurts rho1
    r1, r2, r3, status = clib.ikp.scalar(l, 0.0, 300.0, 300.0)
    assert status == cg.STATUS_OUTSIDE_WORKSPACE and np.isnan(r1) and r2 == r3 == 300.0 + np.sqrt(
        l * l - 300.0**2)
    # a batch ORs: one bad sample among good ones
    *_, status = clib.ikp(l, [0.0, 0.0, 10.0], [0.0, 300.0, 0.0], [0.0, 300.0, 0.0])
    assert status == cg.STATUS_OUTSIDE_WORKSPACE
    # serial singularity: x = z = 0, y = l gives rho1 = x, a zero denominator
    *_, status = clib.joint_velocities.scalar(l, 0.0, l, 0.0, 1.0, 1.0, 1.0)
    assert status == cg.STATUS_SINGULAR
    # the (factored) DKP divides by M = rho1^2 rho2^2 + rho1^2 rho3^2 + rho2^2 rho3^2 only:
    # rho1 = 0 is a regular point, two zero joints are singular
    x, y, z, status = clib.dkp.scalar(l, 0.0, 310.0, 310.0)
    assert status == 0 and np.allclose(clib.ikp.scalar(l, x, y, z)[:3], [0.0, l, l], atol=1e-9)
    assert clib.dkp.scalar(l, 0.0, 0.0, 310.0)[-1] & cg.STATUS_SINGULAR
    # no real assembly for a negative radicand
    out = clib.dkp.scalar(l, 1000.0, 1000.0, 1000.0)
    assert out[-1] == cg.STATUS_OUTSIDE_WORKSPACE and all(np.isnan(out[:3]))
    *_, status = clib.projection(l, *K_FLOAT, *np.zeros((9, 5)))
    assert status == cg.STATUS_OK


@needs_cc
def test_c_reproduces_table2(clib_fixed):
    """The compiled projection along T1..T5 gives the paper's Table 2 within its rounding."""
    for name, traj in paper_trajectories().items():
        m = joint_motion(traj, samples=2001)
        dx, dy, dz, status = clib_fixed.projection(*m.X, *m.Xd, *m.Xdd)
        assert status == 0
        stats = axis_statistics(PAPER_SCALE * np.vstack([dx, dy, dz]))
        for i, axis in enumerate("xyz"):
            pmax, pmean = TABLE2[name][axis]
            assert abs(stats.max_abs[i] - table2_value(pmax)) <= table2_tolerance(pmax)
            assert abs(stats.mean_abs[i] - table2_value(pmean)) <= table2_tolerance(pmean)


@needs_cc
@settings(max_examples=60, deadline=None)
@given(st.lists(st.floats(-140.0, 140.0), min_size=3, max_size=3),
       st.lists(st.floats(-1000.0, 1000.0), min_size=6, max_size=6))
def test_c_projection_property(clib_fixed, X, rates):
    """Any regular point of the cube |X_i| <= 140: C projection = library path.

    The cube reaches a parallel singularity near (125, 130, 125), where any two evaluations
    differ by the conditioning; "regular" is :func:`well_conditioned`.
    """
    X = np.array(X)[:, None]
    assume(well_conditioned(X, kin.ikp(X))[0])
    Xd, Xdd = np.array(rates[:3])[:, None], 10.0 * np.array(rates[3:])[:, None]
    ins, ref = reference("projection", X, Xd, Xdd)
    *outs, status = clib_fixed.projection(*ins)
    assert status == 0
    scale = max(float(np.max(ref)), 1e-300)
    assert float(np.max(np.abs(np.vstack(outs) - ref))) <= RTOL * scale


def test_python_module_needs_only_numpy():
    tree = ast.parse(cg.generate("python")["orthoglide.py"])
    imported = {a.name for node in ast.walk(tree) if isinstance(node, ast.Import)
                for a in node.names}
    imported |= {node.module for node in ast.walk(tree) if isinstance(node, ast.ImportFrom)}
    assert imported == {"numpy"}


@pytest.mark.parametrize("params", ["args", "fixed"])
def test_python_module_matches_library(tmp_path, points, params):
    module = load_python(tmp_path, params)
    for name in cg.FUNCTION_NAMES:
        ins, ref = reference(name, *points)
        spec = cg.function_spec(name)
        par = param_values(spec) if params == "args" else []
        *outs, status = getattr(module, name)(*par, *ins)
        assert status.shape == ins[0].shape and not status.any()
        assert normwise_error(outs, ref) <= RTOL, name


def test_python_module_status_per_sample(tmp_path):
    module = load_python(tmp_path, "args")
    r1, r2, r3, status = module.ikp(310.0, [0.0, 0.0], [0.0, 300.0], [0.0, 300.0])
    assert status.tolist() == [0, module.OUTSIDE_WORKSPACE] and np.isnan(r1[1])
    *_, status = module.joint_velocities(310.0, 0.0, [0.0, 310.0], 0.0, 1.0, 1.0, 1.0)
    assert status.tolist() == [0, module.SINGULAR]


# ------------------------------------------------------------------------------------------
# Octave


@needs_octave
@pytest.mark.parametrize("params", ["args", "fixed"])
def test_octave_matches_library(tmp_path, points, params):
    cg.write("octave", tmp_path, params=params)
    script = [f"addpath('{tmp_path}');"]
    refs = {}
    for name in cg.FUNCTION_NAMES:
        ins, ref = reference(name, *points)
        refs[name] = ref
        spec = cg.function_spec(name)
        np.savetxt(tmp_path / f"{name}_in.csv", ins.T, delimiter=",", fmt="%.17g")
        par = [repr(v) for v in param_values(spec)] if params == "args" else []
        args = par + [f"A(:,{j + 1})" for j in range(ins.shape[0])]
        outs = ", ".join(f"o{j}" for j in range(len(spec.outputs)))
        script += [
            f"A = dlmread('{tmp_path / (name + '_in.csv')}');",
            f"[{outs}, s] = orthoglide_{name}({', '.join(args)});",
            f"M = [{outs.replace(',', '')} double(s)];",
            f"dlmwrite('{tmp_path / (name + '_out.csv')}', M, 'precision', '%.17g');",
        ]
    (tmp_path / "run_all.m").write_text("\n".join(script) + "\n")
    proc = subprocess.run([OCTAVE, "--no-gui", "--quiet", "--no-window-system",
                           str(tmp_path / "run_all.m")], capture_output=True, text=True,
                          timeout=120, check=False)
    assert proc.returncode == 0, proc.stderr
    for name, ref in refs.items():
        got = np.loadtxt(tmp_path / f"{name}_out.csv", delimiter=",", ndmin=2).T
        assert not got[-1].any(), f"{name}: nonzero status"
        assert normwise_error(got[:-1], ref) <= RTOL, name


@needs_octave
def test_octave_status(tmp_path):
    cg.write("octave", tmp_path, functions=["ikp", "joint_velocities"], params="fixed")
    script = (f"addpath('{tmp_path}');\n"
              "[a, b, c, s] = orthoglide_ikp([0 0], [0 300], [0 300]);\n"
              "[d, e, f, t] = orthoglide_joint_velocities(0, [0 310], 0, 1, 1, 1);\n"
              "printf('%d %d %d %d %d\\n', s, t, isnan(a(2)));\n")
    (tmp_path / "s.m").write_text(script)
    proc = subprocess.run([OCTAVE, "--no-gui", "--quiet", "--no-window-system",
                           str(tmp_path / "s.m")], capture_output=True, text=True, timeout=60,
                          check=False)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.split() == ["0", "1", "0", "2", "1"]


# ------------------------------------------------------------------------------------------
# Layer 3: balls


def _arb_eval(expr, values, cache):
    from flint import arb, fmpq

    if expr in cache:
        return cache[expr]
    if expr.is_Symbol:
        out = values[expr]
    elif expr.is_Rational:
        out = arb(fmpq(int(expr.p), int(expr.q)))
    elif expr.is_Add:
        out = arb(0)
        for a in expr.args:
            out = out + _arb_eval(a, values, cache)
    elif expr.is_Mul:
        out = arb(1)
        for a in expr.args:
            out = out * _arb_eval(a, values, cache)
    elif expr.is_Pow:
        base = _arb_eval(expr.base, values, cache)
        p, q = int(expr.exp.p), int(expr.exp.q)
        if q == 2:
            base = base.sqrt()
        elif q != 1:
            raise ValueError(expr)
        out = arb(1)
        for _ in range(abs(p)):  # arb ** n is nan on balls containing 0 (python-flint 0.9)
            out = out * base
        if p < 0:
            out = 1 / out
    else:
        raise ValueError(f"unexpected node {expr}")
    cache[expr] = out
    return out


@needs_cc
@pytest.mark.parametrize("name", cg.FUNCTION_NAMES)
def test_c_inside_arb_balls(clib_fixed, name):
    """C doubles lie in balls of the library's exact expressions at the same double inputs."""
    from flint import arb, ctx

    X, Xd, Xdd = workspace_points(12, seed=7)
    ins, _ = reference(name, X, Xd, Xdd)
    *outs, status = getattr(clib_fixed, name)(*ins)
    assert status == 0
    spec = cg.function_spec(name, params="fixed")
    composed = spec.composed()
    old = ctx.prec
    ctx.prec = 200
    try:
        for j in range(ins.shape[1]):
            values = {s: arb(float(v)) for s, v in zip(spec.inputs, ins[:, j], strict=True)}
            cache: dict = {}
            balls = [_arb_eval(e, values, cache) for e in composed]
            got = [float(o[j]) for o in outs]
            size = max(abs(v) for v in got)
            slack = arb(0, 64 * np.spacing(size))  # 64 ulps of the vector's magnitude
            for g, b in zip(got, balls, strict=True):
                assert b.rad() < 1e-40 * max(size, 1e-300)
                assert (b + slack).contains(arb(g)), (name, j, g, b)
    finally:
        ctx.prec = old


@needs_cc
def test_c_inside_certified_enclosures(clib_fixed):
    from orthoglide_cas.certify import enclose_at

    traj = paper_trajectories()["T5"]
    for t in (0.125, 0.5, 0.8125):  # exact binary times
        enc = enclose_at(traj, t)
        assert "dX" in enc  # T5 is certified regular: Eq. 15 is defined all along it
        X, Xd, Xdd = traj.position(t), traj.velocity(t), traj.acceleration(t)
        *outs, status = clib_fixed.projection(*X, *Xd, *Xdd)
        assert status == 0
        for (lo, hi), v in zip(enc["dX"], outs, strict=True):
            value = PAPER_SCALE * float(v)
            slack = 64 * np.spacing(value)  # the float X(t) is the exact one rounded
            assert lo - slack <= value <= hi + slack


# ------------------------------------------------------------------------------------------
# Status codes: 0 exactly when every output is finite, and each code says why it is not


NAN, INF = float("nan"), float("inf")
#: The reported cases: a non-finite parameter or input gave status 0 with non-finite outputs.
INVALID_CASES = {
    "ikp l = inf": ("ikp", (INF, 0.0, 0.0, 0.0)),
    "joint_errors k1 = NaN": ("joint_errors", (NAN, 5e-7, 2.4e-7, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0)),
    "joint_velocities xd = NaN": ("joint_velocities", (310.0, 0.0, 0.0, 0.0, NAN, 0.0, 0.0)),
    "ikp l = 0": ("ikp", (0.0, 0.0, 0.0, 0.0)),
    "ikp l = -310": ("ikp", (-310.0, 0.0, 0.0, 0.0)),
    "joint_velocities l = 1e150": ("joint_velocities", (1e150, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0)),
    "projection x = -inf": ("projection", (310.0, *K_FLOAT, -INF, 0.0, 0.0, 1.0, 1.0, 1.0, 0.0,
                                           0.0, 0.0)),
}
#: Finite inputs whose outputs exceed the double range: rates of 1e200 mm/s.
OVERFLOW_CASE = ("projection", (310.0, *K_FLOAT, 0.0, 0.0, 0.0, 1e200, 0.0, 0.0, 0.0, 0.0, 0.0))
#: Found by scanning the doubles within 30 ulps of :func:`near_singular_point` per coordinate:
#: there the old code's projection computed det A = 0 exactly and returned 3 (OUTSIDE_WORKSPACE
#: | SINGULAR, the NaN of 1/0 failing the Eq. 15 radicand test) with NaN outputs, while its
#: dx_drho computed det A = 4e-8 (relative 1e-16, all rounding) and returned 0 with
#: j11 = -3.26e15.  The reported case.
ISSUE_POINT = (126.5569700437974, 126.55697004379776, 126.55697004379745)
RATES = (100.0, 0.0, 0.0, 0.0, 0.0, 1000.0)


def near_singular_point() -> float:
    """``s`` such that X = (s, s, s) is on the parallel singularity det A = 0 of the working
    mode +++, inside the workspace: det A (the library's, in floating point) bisected along the
    diagonal from the isotropic pose (s = 0, det A = -8 l^3) to s = 200 (det A > 0), down to
    adjacent doubles.  The exact root is s = l / sqrt(6): on the diagonal det V =
    (2 s - q)(q + s)^2 with q = sqrt(l^2 - 2 s^2)."""
    def det(s):
        X = np.full((3, 1), s)
        return float(kin.det_a(X, kin.ikp(X))[0])

    lo, hi = 0.0, 200.0
    assert det(lo) < 0.0 < det(hi)
    while True:
        mid = 0.5 * (lo + hi)
        if mid in (lo, hi):
            return lo
        lo, hi = (mid, hi) if det(mid) < 0.0 else (lo, mid)


def relative_det(X, l: float = 310.0) -> float:
    """|det V| / l^3 at X (the legs have length l), in exact arithmetic (mpmath, 50 digits)."""
    import mpmath

    with mpmath.workdps(50):
        x, y, z = (mpmath.mpf(float(v)) for v in X)
        q = [mpmath.sqrt(l * l - (y * y + z * z)), mpmath.sqrt(l * l - (x * x + z * z)),
             mpmath.sqrt(l * l - (x * x + y * y))]
        det = (-q[0] * q[1] * q[2] + y * z * q[0] + x * z * q[1] + x * y * q[2] + 2 * x * y * z)
        return float(abs(det) / mpmath.mpf(l) ** 3)


def diagonal_point(rel: float) -> tuple[float, float, float]:
    """(s, s, s) beyond the singularity with |det V| / l^3 close to ``rel``."""
    s0 = near_singular_point()
    slope = relative_det([s0 + 1e-3] * 3) / 1e-3  # det V is linear in s near its root
    s = s0 + rel / slope
    return (s, s, s)


@pytest.fixture(scope="module")
def singular_points():
    """Interior points of det A = 0 (the bisected one, the reported one), far from the
    workspace boundary: every leg radicand is above l^2 / 3."""
    s = near_singular_point()
    assert abs(s - 310.0 / np.sqrt(6.0)) < 1e-12
    pts = [(s, s, s), ISSUE_POINT]
    for X in pts:
        assert relative_det(X) < 1e-15 < cg.NEAR_SINGULAR
        assert min(310.0**2 - (sum(v * v for v in X) - v * v) for v in X) > 310.0**2 / 3
    return pts


def all_finite(values) -> bool:
    return bool(np.all(np.isfinite(np.asarray(values, dtype=float))))


@needs_cc
@pytest.mark.parametrize("case", sorted(INVALID_CASES))
def test_c_invalid_input_is_flagged(clib, case):
    """The reported cases: status INVALID_INPUT (alone), scalar and batch, not 0."""
    name, args = INVALID_CASES[case]
    fn = getattr(clib, name)
    assert fn.scalar(*args)[-1] == cg.STATUS_INVALID_INPUT
    npar = len(fn.params)
    batch = [*args[:npar], *([v, 0.0] for v in args[npar:])]  # with a regular second sample
    assert fn(*batch)[-1] & cg.STATUS_INVALID_INPUT


@pytest.mark.parametrize("case", sorted(INVALID_CASES))
def test_python_invalid_input_is_flagged(tmp_path, case):
    module = load_python(tmp_path, "args")
    name, args = INVALID_CASES[case]
    assert getattr(module, name)(*args)[-1] == module.INVALID_INPUT == cg.STATUS_INVALID_INPUT


@needs_cc
def test_c_overflow_is_flagged(clib):
    """Rates of 1e200 mm/s: finite inputs, every check passes, the outputs are infinite."""
    name, args = OVERFLOW_CASE
    *out, status = getattr(clib, name).scalar(*args)
    assert status == cg.STATUS_OVERFLOW and not all_finite(out)
    assert getattr(clib, name)(*args)[-1] == cg.STATUS_OVERFLOW


def test_python_overflow_is_flagged(tmp_path):
    module = load_python(tmp_path, "args")
    name, args = OVERFLOW_CASE
    assert getattr(module, name)(*args)[-1] == module.OVERFLOW == cg.STATUS_OVERFLOW


@needs_cc
def test_c_near_singular_point(clib, singular_points):
    """At interior points of det A = 0, projection and dx_drho (which share det A) both say
    SINGULAR -- never OUTSIDE_WORKSPACE -- scalar and batch, with non-finite outputs; just past
    the threshold (|det V| >= 1e-9 l^3) both are 0 with finite outputs."""
    for X in singular_points:
        *jac, sj = clib.dx_drho.scalar(310.0, *X)
        *dx, sp_ = clib.projection.scalar(310.0, *K_FLOAT, *X, *RATES)
        assert sj == sp_ == cg.STATUS_SINGULAR, (X, sj, sp_)
        assert not np.isfinite(jac).any() and not np.isfinite(dx).any()
        assert clib.dx_drho(310.0, *X)[-1] == clib.projection(310.0, *K_FLOAT, *X, *RATES)[-1]
    for rel, code in ((1e-10, cg.STATUS_SINGULAR), (1e-8, cg.STATUS_OK), (1e-6, cg.STATUS_OK)):
        X = diagonal_point(rel)
        assert 0.5 * rel < relative_det(X) < 2 * rel
        *jac, sj = clib.dx_drho.scalar(310.0, *X)
        *dx, sp_ = clib.projection.scalar(310.0, *K_FLOAT, *X, *RATES)
        assert sj == sp_ == code, (rel, sj, sp_)
        assert all_finite(jac + dx) == (code == cg.STATUS_OK)


@needs_cc
def test_c_is_accurate_over_the_accepted_leg_lengths(clib):
    """Scaling l and the inputs by 10**k, |k| <= 30 (:data:`codegen.L_RANGE`), scales the
    outputs (dX/drho not at all): every function stays accurate with status 0; beyond, the
    products of the batch inversion leave the double range and l is refused."""
    X, Xd, Xdd = (v / 310.0 for v in workspace_points(20, seed=3))
    ref = {n: reference(n, X, Xd, Xdd, l=1.0, k=(0.0, 1e-3, 0.0)) for n in
           ("ikp", "dx_drho", "joint_velocities", "joint_accelerations", "projection")}
    for k in (-30, -12, 12, 30):
        l = 10.0**k
        for name, (ins, out) in ref.items():
            spec = cg.function_spec(name)
            *got, status = getattr(clib, name)(*param_values(spec, l, (0.0, 1e-3, 0.0)),
                                               *(l * ins))
            assert status == 0, (name, k)
            assert normwise_error(got, out * (1.0 if name == "dx_drho" else l)) <= 1e-13
    for l in (0.1 * cg.L_RANGE[0], 10.0 * cg.L_RANGE[1]):
        assert clib.ikp(l, 0.0, 0.0, 0.0)[-1] == cg.STATUS_INVALID_INPUT


@needs_cc
def test_c_dkp_near_two_zero_joints_is_regular(clib_fixed):
    """The DKP's denominator M (zero when two joints are) is a formula's, not a singularity:
    no relative threshold, and the DKP is accurate beside it."""
    for rho in ((1e-3, 1e-3, 310.0), (1e-6, 1e-6, 300.0), (1e-9, 2e-9, 290.0)):
        *X, status = clib_fixed.dkp.scalar(*rho)
        assert status == cg.STATUS_OK
        back = clib_fixed.ikp.scalar(*X)
        assert back[-1] == 0 and np.allclose(back[:3], rho, rtol=0, atol=1e-10)


def test_python_near_singular_point(tmp_path, singular_points):
    module = load_python(tmp_path, "args")
    for X in singular_points:
        *jac, sj = module.dx_drho(310.0, *X)
        *dx, sp_ = module.projection(310.0, *K_FLOAT, *X, *RATES)
        assert int(sj) == int(sp_) == module.SINGULAR
        assert not np.isfinite(jac).any() and not np.isfinite(dx).any()
    X = diagonal_point(1e-6)
    assert module.dx_drho(310.0, *X)[-1] == module.projection(310.0, *K_FLOAT, *X, *RATES)[-1] == 0


def run_octave(tmp_path, lines: list[str]) -> list[str]:
    cg.write("octave", tmp_path, params="args")
    (tmp_path / "s.m").write_text("\n".join([f"addpath('{tmp_path}');", *lines]) + "\n")
    proc = subprocess.run([OCTAVE, "--no-gui", "--quiet", "--no-window-system",
                           str(tmp_path / "s.m")], capture_output=True, text=True, timeout=120,
                          check=False)
    assert proc.returncode == 0, proc.stderr
    return proc.stdout.split()


def _octave_number(v: float) -> str:
    if np.isnan(v):
        return "NaN"
    return {INF: "Inf", -INF: "-Inf"}.get(v, repr(float(v)))


def _octave_args(args) -> str:
    return ", ".join(map(_octave_number, args))


@needs_octave
def test_octave_status_codes(tmp_path, singular_points):
    """The reported cases, the overflow and the near-singular points in Octave."""
    cases = [INVALID_CASES[c] for c in sorted(INVALID_CASES)] + [OVERFLOW_CASE]
    cases += [("dx_drho", (310.0, *X)) for X in singular_points]
    cases += [("projection", (310.0, *K_FLOAT, *X, *RATES)) for X in singular_points]
    X = diagonal_point(1e-6)
    cases += [("dx_drho", (310.0, *X)), ("projection", (310.0, *K_FLOAT, *X, *RATES))]
    lines = []
    for name, args in cases:
        outs = ", ".join(f"o{j}" for j in range(len(cg.function_spec(name).outputs)))
        lines.append(f"[{outs}, s] = orthoglide_{name}({_octave_args(args)});")
        lines.append("printf('%d\\n', s);")
    got = [int(v) for v in run_octave(tmp_path, lines)]
    want = ([cg.STATUS_INVALID_INPUT] * len(INVALID_CASES) + [cg.STATUS_OVERFLOW]
            + [cg.STATUS_SINGULAR] * (2 * len(singular_points)) + [0, 0])
    assert got == want


#: Adversarial values: NaN, infinities, huge and tiny magnitudes, zero, the leg length, and
#: ordinary values of the robot's range.
ADVERSARIAL = st.one_of(
    st.sampled_from([NAN, INF, -INF, 0.0, -0.0, 310.0, -310.0, 1e300, -1e300, 1e154, 1e-300,
                     5e-324, 1.7976931348623157e308]),
    st.floats(allow_nan=True, allow_infinity=True),
    st.floats(-400.0, 400.0),
)
PARAMETER = st.one_of(st.sampled_from([310.0, 400.0, 1e-30, 1e30, 1e31, 1e-31]), ADVERSARIAL)


def check_code(spec, params, inputs, outputs, status) -> None:
    """The contract of a status, for one sample: 0 only with finite outputs; INVALID_INPUT
    (alone) exactly when an input or a parameter is not finite or l is outside L_RANGE."""
    values = {**dict(zip(spec.param_names, params, strict=True)),
              **dict(zip(spec.input_names, inputs, strict=True))}
    lo, hi = cg.L_RANGE
    valid = all(np.isfinite(v) for v in values.values()) and lo <= values.get("l", 1.0) <= hi
    if not valid:
        assert status == cg.STATUS_INVALID_INPUT
    else:
        assert status != cg.STATUS_INVALID_INPUT
        assert status in (0, 1, 2, 3, cg.STATUS_OVERFLOW)
    if status == cg.STATUS_OK:
        assert all_finite(outputs)


@needs_cc
@settings(max_examples=300, deadline=None)
@given(st.sampled_from(cg.FUNCTION_NAMES), st.data())
def test_c_status_property(clib, name, data):
    """Any inputs, NaN, inf and huge values included: status 0 with all-finite outputs, or a
    non-zero code (INVALID_INPUT exactly when an input or parameter is not finite or l is
    outside L_RANGE);
    the batch function returns the same code and the same bits."""
    fn = getattr(clib, name)
    spec = cg.function_spec(name)
    params = [data.draw(PARAMETER) for _ in spec.params]
    inputs = [data.draw(ADVERSARIAL) for _ in spec.inputs]
    *outs, status = fn.scalar(*params, *inputs)
    check_code(spec, params, inputs, outs, status)
    *batch, code = fn(*params, *([v] for v in inputs))
    assert code == status
    assert np.array_equal(np.array(batch)[:, 0], np.array(outs), equal_nan=True)


@settings(max_examples=100, deadline=None)
@given(st.sampled_from(cg.FUNCTION_NAMES), st.data())
def test_python_status_property(python_args, name, data):
    """The same contract for the generated Python, per sample of a batch of 5."""
    spec = cg.function_spec(name)
    params = [data.draw(PARAMETER) for _ in spec.params]
    inputs = np.array([[data.draw(ADVERSARIAL) for _ in range(5)] for _ in spec.inputs])
    *outs, status = getattr(python_args, name)(*params, *inputs)
    for j in range(5):
        check_code(spec, params, inputs[:, j], [o[j] for o in outs], int(status[j]))


@pytest.fixture(scope="module")
def python_args(tmp_path_factory):
    return load_python(tmp_path_factory.mktemp("py"), "args")


@needs_octave
def test_octave_status_property(tmp_path):
    """The same contract in Octave on seeded adversarial samples of every function."""
    rng = np.random.default_rng(11)
    pool = np.array([NAN, INF, -INF, 0.0, 310.0, -310.0, 1e300, -1e300, 1e154, 1e-300])
    lines, shapes = [], {}
    for name in cg.FUNCTION_NAMES:
        spec = cg.function_spec(name)
        ins = rng.uniform(-400.0, 400.0, (len(spec.inputs), 60))
        mask = rng.random(ins.shape) < 0.15
        ins[mask] = rng.choice(pool, int(mask.sum()))
        params = [310.0 if p == "l" else K_FLOAT[int(p[1]) - 1] for p in spec.param_names]
        outs = ", ".join(f"o{j}" for j in range(len(spec.outputs)))
        rows = "; ".join(_octave_args(row) for row in ins)
        lines += [f"A = [{rows}];",
                  f"[{outs}, s] = orthoglide_{name}({_octave_args(params)}"
                  f"{', ' if params else ''}"
                  f"{', '.join(f'A({j + 1},:)' for j in range(ins.shape[0]))});",
                  f"M = [{outs.replace(',', ';')}; double(s)];",
                  "printf([repmat('%.17g ', 1, columns(M)) '\\n'], M');"]
        shapes[name] = (spec, params, ins)
    words = run_octave(tmp_path, lines)
    at = 0
    for spec, params, ins in shapes.values():
        n_rows = len(spec.outputs) + 1
        got = np.array([float(v) for v in words[at:at + n_rows * ins.shape[1]]])
        got = got.reshape(n_rows, ins.shape[1])
        at += got.size
        for j in range(ins.shape[1]):
            check_code(spec, params, ins[:, j], got[:-1, j], int(got[-1, j]))
    assert at == len(words)


# ------------------------------------------------------------------------------------------
# API and CLI


def test_unknown_names_are_input_errors():
    from orthoglide_cas.base.exceptions import InputError

    with pytest.raises(InputError, match="unknown function"):
        cg.generate("c", ["ikp", "fk"])
    with pytest.raises(InputError, match="unknown language"):
        cg.generate("rust")
    with pytest.raises(InputError, match="params"):
        cg.generate("c", params="maybe")
    with pytest.raises(InputError, match="three numbers"):
        cg.generate("c", ["ikp"], params="fixed", k=5)
    with pytest.raises(InputError, match="must be a number"):
        cg.generate("c", ["ikp"], params="fixed", l=[310])


def test_cli_export_writes_files(tmp_path, capsys):
    out = tmp_path / "c"
    assert main(["export", "--lang", "c", "--functions", "ikp,projection", "--out", str(out),
                 "--params", "fixed"]) == 0
    assert sorted(p.name for p in out.iterdir()) == ["orthoglide.c", "orthoglide.h"]
    text = (out / "orthoglide.c").read_text()
    assert "orthoglide_projection_batch" in text and "orthoglide_dkp" not in text
    assert "orthoglide.c" in capsys.readouterr().out


def test_cli_export_octave_with_parameters(tmp_path, capsys):
    assert main(["export", "--lang", "octave", "--out", str(tmp_path), "--params", "fixed",
                 "--l", "250", "--k", "1e-4", "0", "0", "--functions", "projection"]) == 0
    text = (tmp_path / "orthoglide_projection.m").read_text()
    assert "62500" in text and "l = 250" in text  # l^2 = 62500, fixed
    assert "function [dx, dy, dz, status] = orthoglide_projection(x, y, z," in text
    capsys.readouterr()


def test_cli_export_defaults_are_the_library_ones():
    """The parser hard-codes them (no sympy import at start-up): they must match the library."""
    from fractions import Fraction

    from orthoglide_cas.cli import build_parser
    from orthoglide_cas.cli import export as _cli_export

    args = build_parser().parse_args(["export", "--lang", "c"])
    assert tuple(Fraction(v) for v in args.k) == tuple(PAPER_K) and Fraction(args.l) == 310
    assert args.mode == "+++" and args.assembly == -1
    names = re.sub(r" \([^)]*\)", "", _cli_export._EPILOG.split("Functions: ")[1].split(".  ")[0])
    assert names.split(", ") == list(cg.FUNCTION_NAMES)
    assert (f"{cg.STATUS_OK} ok, {cg.STATUS_OUTSIDE_WORKSPACE} outside the workspace"
            in _cli_export._EPILOG and f"{cg.STATUS_SINGULAR} singular" in _cli_export._EPILOG)


def test_cli_export_bad_input(tmp_path, capsys):
    assert main(["export", "--lang", "c", "--functions", "nope", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "unknown function" in err[0]
    assert main(["export", "--lang", "c", "--params", "fixed", "--l", "-3",
                 "--out", str(tmp_path)]) == 2
    assert len(capsys.readouterr().err.strip().splitlines()) == 1
    assert main(["export", "--lang", "c", "--mode", "+x+", "--out", str(tmp_path)]) == 2
    assert "working mode" in capsys.readouterr().err
    blocker = tmp_path / "file"
    blocker.write_text("")
    assert main(["export", "--lang", "python", "--out", str(blocker)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "cannot write" in err[0]


def test_reproduce_stage(tmp_path):
    from orthoglide_cas.report.codegen_stage import stage_codegen

    context = {"summary": [], "samples": 201}
    files = stage_codegen(tmp_path, context)
    assert "code/c/orthoglide.c" in files and "code/python/orthoglide.py" in files
    assert "code/octave/orthoglide_projection.m" in files
    assert all((tmp_path / f).is_file() for f in files)
    info = context["codegen"]
    assert info["params"] == "fixed" and info["operation_counts"]["projection"]["sqrt"] == 6
    if HAVE_CC:
        assert info["c_check"]["max_relative_error"] <= RTOL
