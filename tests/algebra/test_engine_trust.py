"""A wrong, broken or hanging engine never becomes a proof, a cached entry or a traceback.

msolve is replaced by small executable scripts written into ``tmp_path`` and selected through
``$ORTHOGLIDE_CAS_MSOLVE``: one that calls the real msolve and changes one constant of its
answer, ones that print malformed output, crash or hang.  The references are independent of
msolve: python-flint's and sympy's exact Buchberger runs.
"""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from orthoglide_cas.algebra.cache import Cache
from orthoglide_cas.algebra.elimination import EngineError, _flint, check_result, eliminate, msolve
from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.cli import main

ROOT = Path(__file__).resolve().parents[2]
BIGLIDE = str(ROOT / "examples" / "biglide.toml")
REAL = msolve._from_wheel() or shutil.which("msolve")
needs_msolve = pytest.mark.skipif(REAL is None, reason="no msolve binary")

a, b, t = sp.symbols("a b t")
#: Not triangular (no norm criterion), two kept variables, a principal elimination ideal.
SYSTEM = [t**2 * a - b, t**3 + t - a]

#: Calls the real msolve, then adds 1 to the last generator's constant term.
PERTURB = f"""
import subprocess, sys
args = sys.argv[1:]
r = subprocess.run([{REAL!r}, *args])
if r.returncode == 0 and "-o" in args:
    out = args[args.index("-o") + 1]
    text = open(out).read()
    i = text.rfind("]:")
    open(out, "w").write(text[:i] + "+1" + text[i:])
sys.exit(r.returncode)
"""


def _fake(tmp_path, monkeypatch, body: str, shell: bool = False) -> Path:
    exe = tmp_path / "fake-msolve"
    exe.write_text(("#!/bin/sh\n" if shell else f"#!{sys.executable}\n") + body)
    exe.chmod(0o755)
    monkeypatch.setenv("ORTHOGLIDE_CAS_MSOLVE", str(exe))
    msolve._version_of.cache_clear()
    return exe


@pytest.fixture(autouse=True)
def _fresh_structures(monkeypatch):
    """Each test derives the mechanisms' projections afresh (not from an earlier test)."""
    from orthoglide_cas.algebra import branch_boxes

    monkeypatch.setattr(branch_boxes, "_SYSTEMS", {})


def _route_to_msolve(monkeypatch):
    """Make ``auto`` hand every elimination to msolve (as it does for large systems)."""
    monkeypatch.setattr(_flint, "norm_route", lambda *a, **k: None)
    monkeypatch.setattr(_flint, "bounded_run", lambda *a, **k: None)


def _json_files(directory: Path) -> list[Path]:
    return sorted(directory.glob("*.json")) if directory.exists() else []


def _one_line(err: str) -> str:
    lines = err.strip().splitlines()
    # (an engine's own stderr may be quoted in the message, on the same line)
    assert len(lines) == 1 and lines[0].startswith("orthoglide-cas "), err
    return lines[0]


# --- a lying msolve -------------------------------------------------------------------------

@needs_msolve
def test_a_lying_msolve_is_refused_and_nothing_is_cached(tmp_path, monkeypatch):
    truth = eliminate(SYSTEM, [t], [a, b], engine="sympy")
    _fake(tmp_path, monkeypatch, PERTURB)
    cache = Cache(tmp_path / "cache")
    with pytest.raises(EngineError, match="exact check"):
        eliminate(SYSTEM, [t], [a, b], engine="msolve", cache=cache)
    assert _json_files(tmp_path / "cache") == []
    # auto recomputes with flint, says so, and caches only the true generator
    _route_to_msolve(monkeypatch)
    res = eliminate(SYSTEM, [t], [a, b], cache=cache)
    assert "failed the exact check" in res.method and res.engine == "flint"
    assert res.int_polys == truth.int_polys and res.checked == "exact"
    again = eliminate(SYSTEM, [t], [a, b], cache=cache)
    assert again.cached and again.int_polys == truth.int_polys


@needs_msolve
def test_an_honest_msolve_answer_is_checked_before_use(monkeypatch):
    _route_to_msolve(monkeypatch)
    res = eliminate(SYSTEM, [t], [a, b])
    assert res.engine == "msolve" and res.checked in ("members", "proven")
    assert "checked" in res.method
    assert res.int_polys == eliminate(SYSTEM, [t], [a, b], engine="sympy").int_polys


@needs_msolve
def test_cli_eliminate_with_a_lying_msolve_exits_2_and_caches_nothing(tmp_path, monkeypatch,
                                                                     capsys):
    _fake(tmp_path, monkeypatch, PERTURB)
    monkeypatch.setenv("ORTHOGLIDE_CAS_CACHE", str(tmp_path / "cache"))
    assert main(["eliminate", "serial-singularity", "--robot", BIGLIDE,
                 "--engine", "msolve"]) == 2
    assert "exact check" in _one_line(capsys.readouterr().err)
    assert _json_files(tmp_path / "cache") == []


@needs_msolve
def test_the_decision_path_never_uses_a_lying_msolve(tmp_path, monkeypatch, capsys):
    from orthoglide_cas.kinematics.singularity import mechanism_projection
    from orthoglide_cas.mechanisms import load

    def singularity_projection(mech, which):  # the decision's projections, over Q
        return mechanism_projection(mech, f"{which}-singularity", over="Q")

    args = ["certify", "--robot", BIGLIDE, "--center", "0", "0", "--radius", "50",
            "--samples", "3", "--width", "1e-3", "--json"]
    mech = load(BIGLIDE)
    honest = {w: singularity_projection(mech, w).int_polys for w in ("pose", "serial")}
    assert main(args) == 0
    claims = _claims(capsys.readouterr().out)
    _route_to_msolve(monkeypatch)
    _fake(tmp_path, monkeypatch, PERTURB)
    for which in ("pose", "serial"):
        el = singularity_projection(mech, which)
        assert el.int_polys == honest[which] and "failed the exact check" in el.method
        # independent reference: sympy's lex Gröbner basis of the same system
        ref = eliminate(_system_exprs(el), el.eliminated, el.variables, engine="sympy")
        assert ref.int_polys == el.int_polys
    assert main(args) == 0
    again = _claims(capsys.readouterr().out)
    assert again == claims


def _claims(out: str) -> dict:
    return {c["claim"]: (c["status"], c.get("method"), c.get("statement"))
            for c in json.loads(out)["claims"]}


def _system_exprs(el):
    gens = (*el.eliminated, *el.variables)
    return [sp.Poly.from_dict(dict(p), *gens, domain=sp.ZZ).as_expr() for p in el.system]


@needs_msolve
@settings(max_examples=15, deadline=None)
@given(shift=st.integers(-10**6, 10**6).filter(bool), which=st.integers(0, 3))
def test_any_changed_coefficient_fails_the_exact_check(shift, which):
    truth = eliminate(SYSTEM, [t], [a, b], engine="flint")
    g = dict(truth.int_polys[0])
    mono = sorted(g)[which % len(g)]
    g[mono] += shift
    if g[mono] == 0:
        del g[mono]
    names = ("v0", "v1", "v2")  # the system's variables, as the engines name them
    problem, _ = check_result([g], list(truth.system), names, 1)
    assert problem is not None


# --- broken msolve output: one line, exit 2 -------------------------------------------------

def _writes(text: str) -> str:
    return f"""
import sys
args = sys.argv[1:]
if "-V" in args:
    print("0.9.0"); sys.exit(0)
open(args[args.index("-o") + 1], "w").write({text!r})
"""


HEADER = "#field characteristic: 0\n#variable order: v2, v3\n#length of basis: 1 element\n"
BROKEN = {
    "one line": _writes("[-1]:"),
    "empty": _writes(""),
    "4300+ digits": _writes(HEADER + "[v2^2+" + "7" * 5000 + "]:\n"),
    "dropped lines": _writes("#field characteristic: 0\n[v2-v3]:\n"),
    "garbage": _writes("\x00\xff" * 1000),
    "crash": "import os, signal\nos.kill(os.getpid(), signal.SIGSEGV)\n",
    "3 GB on stdout": "import sys\nfor _ in range(3 * 1024):\n    sys.stdout.write('x' * 2**20)\n",
    "huge output file": ("import sys\nargs = sys.argv[1:]\nf = open(args[args.index('-o') + 1],"
                         " 'w')\nfor _ in range(200):\n    f.write('[' * 2**20)\n"),
}


@pytest.mark.parametrize("kind", sorted(BROKEN))
def test_broken_msolve_output_is_one_line_and_exit_2(tmp_path, monkeypatch, capsys, kind):
    _fake(tmp_path, monkeypatch, BROKEN[kind])
    assert main(["eliminate", "serial-singularity", "--robot", BIGLIDE, "--engine", "msolve",
                 "--no-cache"]) == 2
    assert "msolve" in _one_line(capsys.readouterr().err)


#: Circles whose decision needs the singularity projections (at radius 250 the Krawczyk tube
#: alone does not prove the biglide's path regular, so the exact route, and msolve, run).
@pytest.mark.parametrize("command", [
    ["errors", "--robot", BIGLIDE, "--center", "0", "0", "--radius", "250", "--samples", "20"],
    ["certify", "--robot", BIGLIDE, "--center", "0", "0", "--radius", "250", "--samples", "3"],
])
def test_errors_and_certify_with_a_crashing_msolve_exit_2(tmp_path, monkeypatch, capsys,
                                                          command):
    _route_to_msolve(monkeypatch)
    _fake(tmp_path, monkeypatch, BROKEN["crash"])
    assert main(command) == 2
    assert "engine error" in _one_line(capsys.readouterr().err)


# --- time limits: one line naming the limit, exit 3 -----------------------------------------

#: Circles whose decision needs the singularity projections (at radius 250 the Krawczyk tube
#: alone does not prove the biglide's path regular, so the exact route, and msolve, run).
@pytest.mark.parametrize("command", [
    ["errors", "--robot", BIGLIDE, "--center", "0", "0", "--radius", "250", "--samples", "20"],
    ["certify", "--robot", BIGLIDE, "--center", "0", "0", "--radius", "250", "--samples", "3"],
    ["eliminate", "pose-singularity", "--robot", BIGLIDE, "--no-cache"],
])
def test_a_hanging_msolve_stops_at_the_timeout(tmp_path, monkeypatch, capsys, command):
    _route_to_msolve(monkeypatch)
    _fake(tmp_path, monkeypatch, "exec sleep 600\n", shell=True)
    assert main([*command, "--timeout", "1.5"]) == 3
    line = _one_line(capsys.readouterr().err)
    assert "time limit of 1.5 s" in line


def test_every_engine_command_has_a_timeout():
    from orthoglide_cas.cli import build_parser
    from orthoglide_cas.cli.eliminate import DEFAULT_TIMEOUT, ENGINE_COMMANDS

    parser = build_parser()
    sub = next(a for a in parser._actions if a.dest == "command")
    for name in ENGINE_COMMANDS:
        (opt,) = [a for a in sub.choices[name]._actions if "--timeout" in a.option_strings]
        assert opt.default == DEFAULT_TIMEOUT
    with pytest.raises(SystemExit):
        parser.parse_args(["errors", "--timeout", "-1"])


AGILE_EYE = """
name = "agile_eye"
joints = ["t1", "t2", "t3"]
pose = ["q0", "q1", "q2", "q3"]
constraints = [
  "(1 - t1^2)*(q0^2-q1^2+q2^2-q3^2) + 4*t1*(q2*q3+q0*q1)",
  "(1 - t2^2)*(q0^2-q1^2-q2^2+q3^2) + 4*t2*(q1*q3+q0*q2)",
  "(1 - t3^2)*(q0^2+q1^2-q2^2-q3^2) + 4*t3*(q1*q2+q0*q3)",
]
relations = ["q0^2 + q1^2 + q2^2 + q3^2 - 1"]
[home]
q0 = "1"
q1 = "0"
q2 = "0"
q3 = "0"
t1 = "1"
t2 = "1"
t3 = "1"
"""


@needs_msolve
def test_agile_eye_serial_singularity_honours_the_timeout(tmp_path):
    # A 3-RRR spherical wrist (quaternion pose, tan(θ/2) joints): msolve's grevlex answer
    # went to flint's lex conversion in this process, outside any time limit (> 300 s).
    path = tmp_path / "agile_eye.toml"
    path.write_text(AGILE_EYE)
    proc = subprocess.run([sys.executable, "-m", "orthoglide_cas", "eliminate",
                           "serial-singularity", "--robot", str(path), "--no-cache",
                           "--timeout", "3"], capture_output=True, text=True, timeout=150,
                          cwd=tmp_path)
    assert proc.returncode in (0, 3), proc.stderr
    if proc.returncode == 3:
        assert "time limit of 3 s" in _one_line(proc.stderr)


# --- which msolve ------------------------------------------------------------------------------

def test_a_bad_msolve_variable_is_an_error_naming_it(tmp_path, monkeypatch, capsys):
    monkeypatch.setenv("ORTHOGLIDE_CAS_MSOLVE", str(tmp_path / "missing"))
    with pytest.raises(InputError, match="ORTHOGLIDE_CAS_MSOLVE"):
        msolve.executable()
    assert main(["eliminate", "epsilon", "--engine", "msolve", "--no-cache"]) == 2
    assert "ORTHOGLIDE_CAS_MSOLVE" in _one_line(capsys.readouterr().err)
    plain = tmp_path / "plain"
    plain.write_text("not executable")
    monkeypatch.setenv("ORTHOGLIDE_CAS_MSOLVE", str(plain))
    with pytest.raises(InputError, match="not an executable"):
        msolve.executable()


def test_an_explicit_msolve_variable_wins_over_the_wheel(tmp_path, monkeypatch):
    exe = _fake(tmp_path, monkeypatch, "exit 0\n", shell=True)
    assert msolve.executable() == str(exe)
    monkeypatch.delenv("ORTHOGLIDE_CAS_MSOLVE")
    assert msolve.executable() == (msolve._from_wheel() or shutil.which("msolve"))



def test_the_timeout_also_stops_python_steps_between_engine_runs(monkeypatch, capsys):
    # a slow pure-Python step (a sympy determinant, an expansion) is interrupted too
    import time

    from orthoglide_cas.cli import robot as _cli_robot

    def slow(args):
        time.sleep(60)

    monkeypatch.setattr(_cli_robot, "selected_mechanism", slow)
    assert main(["errors", "--robot", BIGLIDE, "--center", "0", "0", "--radius", "50",
                 "--timeout", "1"]) == 3
    assert "time limit of 1 s" in _one_line(capsys.readouterr().err)


def test_a_timed_out_wrapper_script_leaves_no_engine_behind(tmp_path, monkeypatch, capsys):
    import os
    import time

    pidfile = tmp_path / "child.pid"
    _fake(tmp_path, monkeypatch, f"sleep 600 &\necho $! > {pidfile}\nwait\n", shell=True)
    assert main(["eliminate", "serial-singularity", "--robot", BIGLIDE, "--engine", "msolve",
                 "--no-cache", "--timeout", "1"]) == 3
    _one_line(capsys.readouterr().err)
    pid = int(pidfile.read_text())
    for _ in range(50):  # the whole process group was killed: the grandchild too
        try:
            os.kill(pid, 0)
            with open(f"/proc/{pid}/stat") as f:
                if f.read().split()[2] == "Z":  # killed, not yet reaped
                    break
        except (ProcessLookupError, FileNotFoundError):
            break
        time.sleep(0.1)
    else:
        os.kill(pid, 9)
        raise AssertionError("the engine's child process survived the time limit")


def _clavel_delta() -> str:
    """Clavel's Delta (base radius 100, platform 25, arms 100, forearms 625) with tan(θ/2)
    joints: each leg ``|(P_i - B_i)(1 + t²)|² - 625²(1 + t²)²``; legs at the rational
    directions (1, 0), (-3/5, ±4/5)."""
    cons = []
    for i, (c, s) in enumerate([("1", "0"), ("-3/5", "4/5"), ("-3/5", "-4/5")], start=1):
        d = f"(1 + t{i}^2)"
        arm = f"(100*{d} + 100*(1 - t{i}^2))"
        cons.append(f"((x + 25*({c}))*{d} - {arm}*({c}))^2 + ((y + 25*({s}))*{d} - "
                    f"{arm}*({s}))^2 + (z*{d} + 200*t{i})^2 - 390625*{d}^2")
    body = "".join(f'  "{c}",\n' for c in cons)
    return (f'name = "clavel_delta"\njoints = ["t1", "t2", "t3"]\npose = ["x", "y", "z"]\n'
            f'constraints = [\n{body}]\n[home]\nx = "0"\ny = "0"\nz = "-600"\nt1 = "0"\n'
            't2 = "0"\nt3 = "0"\n')


@needs_msolve
def test_clavel_delta_pose_singularity_stops_at_its_limit(tmp_path):
    # ran > 600 s with no message (no default limit); now it stops at --timeout, one line
    path = tmp_path / "clavel_delta.toml"
    path.write_text(_clavel_delta())
    proc = subprocess.run([sys.executable, "-m", "orthoglide_cas", "eliminate",
                           "pose-singularity", "--robot", str(path), "--no-cache",
                           "--timeout", "3"], capture_output=True, text=True, timeout=150,
                          cwd=tmp_path)
    assert proc.returncode in (0, 3), proc.stderr
    if proc.returncode == 3:
        assert "time limit of 3 s" in _one_line(proc.stderr)


@needs_msolve
def test_an_uncheckable_msolve_answer_is_probabilistic_and_never_cached(tmp_path,
                                                                      monkeypatch):
    from orthoglide_cas.algebra.elimination import _verify

    monkeypatch.setattr(_verify, "GREVLEX_LIMITS", (1, 1, 1))  # the check cannot finish
    _verify._grevlex_basis.cache_clear()
    try:
        cache = Cache(tmp_path / "cache")
        res = eliminate(SYSTEM, [t], [a, b], engine="msolve", cache=cache)
        assert res.checked == "probabilistic" and "probabilistic" in res.method
        assert _json_files(tmp_path / "cache") == []
        _route_to_msolve(monkeypatch)
        auto = eliminate(SYSTEM, [t], [a, b], cache=cache)
        assert auto.engine == "msolve" and auto.checked == "probabilistic"
        assert "probabilistic" in auto.method
        assert _json_files(tmp_path / "cache") == []
    finally:
        _verify._grevlex_basis.cache_clear()
