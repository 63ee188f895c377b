"""Adversarial inputs (issue 11): random and extreme values into the CLI and the public API.

The contract checked here:

* CLI: exit 0 with finite numeric output (every number of the ``--json`` output is finite,
  or ``null`` where the output documents it), or exit 2 with exactly one line on stderr and no
  ``Traceback`` (``certify`` and ``place`` may also exit 1: claims not all proved / nothing
  feasible).  No warning reaches stderr.
* API: a finite result, or an exception that is an :class:`OrthoglideError`, a
  ``TypeError`` or a ``ValueError`` raised by this package (never ``AttributeError``,
  ``ZeroDivisionError``, ``OverflowError``, ``MemoryError``, a sympy or numpy error class).

"""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
import warnings
from fractions import Fraction

import numpy as np
import pytest

hypothesis = pytest.importorskip("hypothesis")
from hypothesis import HealthCheck, assume, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

import orthoglide_cas as og  # noqa: E402
from orthoglide_cas import kinematics as kin  # noqa: E402 - the Orthoglide's, X first
from orthoglide_cas.base.exceptions import OrthoglideError  # noqa: E402
from orthoglide_cas.cli import main  # noqa: E402
from orthoglide_cas.errors import exact_errors, joint_errors  # noqa: E402
from orthoglide_cas.errors.fitting import (  # noqa: E402
    compare_models,
    fit_error_model,
    read_measurements,
)
from orthoglide_cas.kinematics.singularity import epsilon  # noqa: E402
from orthoglide_cas.maps.accuracy_map import box_grid, plane_grid  # noqa: E402
from orthoglide_cas.mechanisms import ActuatorLimits, Orthoglide  # noqa: E402
from orthoglide_cas.mechanisms.orthoglide import PROTOTYPE, constraints  # noqa: E402

#: PROTOTYPE is the Orthoglide record; og.ORTHOGLIDE is the Mechanism (both are robots).

#: Examples per property; ``OG_FUZZ_SCALE=10`` runs ten times as many (a deeper search).
_SCALE = int(os.environ.get("OG_FUZZ_SCALE", "1"))
FAST = settings(max_examples=60 * _SCALE, deadline=None, database=None,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much,
                                       HealthCheck.function_scoped_fixture])
FEW = settings(max_examples=8 * _SCALE, deadline=None, database=None,
               suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much,
                                      HealthCheck.function_scoped_fixture])

#: Inputs that still fail the contract because of code other engineers own (reported to them).
#: Each runs as a strict xfail below; remove an entry when its fix lands.
#: An entry is ``{"argv": [...]}`` (a CLI run) or ``{"api": name, "args": ..., "kwargs": ...}``
#: and a ``"why"``; ``"seconds"`` bounds its run time (run in a subprocess, killed past it).
#: (kinematics.dkp with ``robot="x"`` was one; fixed by its owner.)

EXTREME_FLOATS = [0.0, -0.0, 1e308, -1e308, 1e-308, -1e-308, 5e-324, math.inf, -math.inf,
                  math.nan, 1.7976931348623157e308, 310.0, -310.0, 1e-100, 1e100]
EXTREME_INTS = [0, 1, -1, 2, 10**11, 10**400, -(10**400), 2**63, -(2**63) - 1]


def numbers_any():
    """Numbers and not-numbers of every kind a caller might pass."""
    return st.one_of(
        st.floats(allow_nan=True, allow_infinity=True),
        st.sampled_from(EXTREME_FLOATS),
        st.integers(min_value=-(10**6), max_value=10**6),
        st.sampled_from(EXTREME_INTS),
        st.booleans(),
        st.text(max_size=6),
        st.none(),
        st.fractions(max_denominator=1000),
    )


def number_text():
    """Command-line number texts, including the ones argparse mistakes for options."""
    return st.one_of(
        # inside the workspace often enough to get answers
        st.floats(-200, 200).map(repr),
        st.integers(-150, 150).map(str),
        st.floats(allow_nan=True, allow_infinity=True).map(repr),
        st.sampled_from(EXTREME_FLOATS).map(repr),
        st.integers(min_value=-(10**6), max_value=10**6).map(str),
        st.sampled_from(["nan", "-nan", "inf", "-inf", "1e400", "-1e400", "1e-400", "-1e1",
                         "-8e1", "-1.4e2", "-.5", "-1.", "0x10", "1_000", "", " ", "--",
                         "-", "1e", "abc", "10" * 30, "-1e-5", "+3", "1/2"]),
        st.text(alphabet="0123456789.-+eE", min_size=1, max_size=6),
    )


def count_text():
    return st.one_of(
        st.integers(min_value=-3, max_value=40).map(str),
        st.sampled_from(["100000000000", "400000000", str(10**400), "1e3", "2.5", "-0", "x",
                         "", "1000001", "99999999999999999999"]),
    )


def _no_nonfinite(text: str):
    def refuse(name):
        raise AssertionError(f"non-finite constant {name} in JSON output")
    return json.loads(text, parse_constant=refuse)


def _numbers_in(obj, path=""):
    if isinstance(obj, dict):
        for k, v in obj.items():
            yield from _numbers_in(v, f"{path}.{k}")
    elif isinstance(obj, list):
        for i, v in enumerate(obj):
            yield from _numbers_in(v, f"{path}[{i}]")
    elif isinstance(obj, int | float) and not isinstance(obj, bool):
        yield path, obj


def run_cli(capsys, argv, *, nulls_allowed=True, statuses=(0, 2)):
    """Run the CLI in-process and check the contract; returns (status, stdout, stderr)."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            status = main(list(argv))
        except SystemExit as exc:  # argparse
            status = exc.code
    out = capsys.readouterr()
    shown = [w for w in caught if not issubclass(w.category, DeprecationWarning
                                                  | PendingDeprecationWarning)]
    assert not shown, f"{argv}: warnings would reach stderr: {[str(w.message) for w in shown]}"
    assert "Traceback" not in out.err, (argv, out.err)
    assert status in statuses, (argv, status, out.err)
    if status == 2:
        lines = out.err.strip().splitlines()
        assert len(lines) == 1, (argv, out.err)
        assert ": error: " in lines[0], (argv, out.err)
    elif "--json" in argv:
        data = _no_nonfinite(out.out)
        for where, value in _numbers_in(data):
            assert math.isfinite(value), (argv, where, value)
        if not nulls_allowed:
            assert "null" not in out.out, (argv, out.out[:500])
    return status, out.out, out.err


# ------------------------------------------------------------------------------ the CLI


@FAST
@given(x=number_text(), y=number_text(), z=number_text(),
       mode=st.one_of(st.none(), st.sampled_from(["+++", "+-+", "++", "+-x", "---", "1.5"])))
def test_cli_ikp_random(capsys, x, y, z, mode):
    argv = ["ikp", x, y, z, "--json"] + ([] if mode is None else ["--mode", mode])
    status, out, _ = run_cli(capsys, argv, nulls_allowed=False)
    if status == 0:
        sols = json.loads(out)["solutions"]
        assert all(len(v) == 3 for v in sols.values())


@FAST
@given(r=st.lists(number_text(), min_size=3, max_size=3))
def test_cli_dkp_random(capsys, r):
    # null is what dump_json makes of NaN: the DKP never prints one (issue 11: it did at 1e-100)
    run_cli(capsys, ["dkp", *r, "--json"], nulls_allowed=False)


@FAST
@given(center=st.lists(number_text(), min_size=3, max_size=3),
       radius=st.one_of(st.none(), number_text()),
       duration=st.one_of(st.none(), number_text()),
       k=st.one_of(st.none(), st.lists(number_text(), min_size=3, max_size=3)),
       samples=st.one_of(st.just("11"), count_text()),
       plane=st.sampled_from(["xy", "yz", "zx", "xx"]))
def test_cli_errors_random(capsys, center, radius, duration, k, samples, plane):
    argv = ["errors", "--center", *center, "--samples", samples, "--plane", plane, "--json"]
    if radius is not None:
        argv += ["--radius", radius]
    if duration is not None:
        argv += ["--duration", duration]
    if k is not None:
        argv += ["--k", *k]
    status, out, _ = run_cli(capsys, argv, nulls_allowed=False)
    if status == 0:
        data = json.loads(out)
        assert len(data["max_mm"]) == 3 and data["samples"] == int(samples)


@FEW
@given(center=st.lists(st.sampled_from(["0", "-8e1", "80", "1e300", "-0.0", "nan", "5e-324"]),
                       min_size=3, max_size=3),
       samples=st.sampled_from(["3", "1", "100000000000", "100001", "x"]),
       model_zero=st.booleans())
def test_cli_certify_random(capsys, center, samples, model_zero):
    argv = ["certify", "--center", *center, "--samples", samples, "--width", "1e-2", "--json"]
    # certify prints NaN bounds (null) for claims it cannot decide: documented
    run_cli(capsys, argv, statuses=(0, 1, 2))


@FEW
@given(lo=number_text(), hi=number_text(), step=number_text(), samples=count_text(),
       chunk=count_text())
def test_cli_map_random(capsys, tmp_path_factory, lo, hi, step, samples, chunk):
    out = tmp_path_factory.mktemp("map")
    argv = ["map", "--range", lo, hi, "--step", step, "--samples", samples, "--chunk", chunk,
            "--serial", "--no-plot", "--out", str(out), "--json", "--max-centres", "400"]
    run_cli(capsys, argv)  # null: the best centre when none is feasible (documented)


@FEW
@given(box=st.lists(st.sampled_from(["-20", "20", "0", "-2e1", "1e308", "nan", "-inf"]),
                    min_size=6, max_size=6),
       coarse=st.sampled_from(["3", "100000", "1", "2", "x", "1001"]),
       samples=st.sampled_from(["11", "100000000000", "1"]))
def test_cli_place_random(capsys, box, coarse, samples):
    argv = ["place", "--box", *box, "--coarse", coarse, "--samples", samples, "--starts", "1",
            "--serial", "--no-check", "--no-certify", "--json"]
    run_cli(capsys, argv, statuses=(0, 1, 2))


@FAST
@given(cells=st.lists(st.lists(st.one_of(number_text(), st.text(max_size=4)), min_size=7,
                               max_size=8), min_size=0, max_size=12),
       header=st.sampled_from(["t,rho1,rho2,rho3,drho1,drho2,drho3",
                               "t[s],x,y,z,drho1[um],drho2[um],drho3[um]",
                               "t,rho1,rho2", "", "\x00\x01", "t,rho1,rho2,rho3,drho1,drho2,d\""]),
       window=st.sampled_from(["7", "3", "100000", "0", "101"]),
       degree=st.sampled_from(["3", "2", "99999", "10"]))
def test_cli_fit_random_files(capsys, tmp_path_factory, cells, header, window, degree):
    path = tmp_path_factory.mktemp("fit") / "m.csv"
    path.write_text("\n".join([header] + [",".join(row) for row in cells]) + "\n")
    run_cli(capsys, ["fit", str(path), "--window", window, "--degree", degree, "--json"])


@pytest.mark.parametrize("argv", [
    ["fit", "/dev/zero"],
    ["fit", "/proc"],
    ["fit", "/nonexistent/file.csv"],
    ["map", "--fit", "/dev/zero", "--serial", "--no-plot"],
    ["reproduce", "--out", "/proc/version/x"],
    ["reproduce", "--out", "/proc/x"],
    ["reproduce", "--samples", "100000000000"],
    ["errors", "--center", "0", "0", "0", "--samples", "400000000"],
    ["errors", "--center", "0", "0", "0", "--samples", "100000000000"],
    ["errors", "--center", "0", "0", "0", "--duration", "1e300"],
    ["errors", "--center", "0", "0", "0", "--duration", "1e-300"],
    ["errors", "--center", "0", "0", "0", "--k", "1e308", "1e308", "1e308"],
    ["errors", "--center", "0", "0", "0", "--radius", "1e308"],
    ["certify", "--trajectory", "T3", "--samples", "100000000000"],
    ["map", "--samples", "100000000000", "--serial"],
    ["map", "--step", "5e-324", "--serial"],
    ["map", "--range", "-1e308", "1e308", "--serial"],
    ["place", "--box", "-20", "20", "-20", "20", "-20", "20", "--coarse", "100000", "--serial"],
    ["place", "--box", "-20", "20", "-20", "20", "-20", "20", "--samples", "100000000000",
     "--serial"],
    ["fit", "x.csv", "--window", "100000"],
    ["map", "--workers", "100000000", "--serial"],
])
def test_cli_refusals_are_one_line(capsys, argv):
    run_cli(capsys, argv, statuses=(2,))


def test_reproduce_out_is_an_existing_file(capsys, tmp_path):
    target = tmp_path / "a_file"
    target.write_text("x")
    run_cli(capsys, ["reproduce", "--out", str(target)], statuses=(2,))
    assert target.read_text() == "x"


def test_fit_refuses_a_file_over_the_limit(capsys, tmp_path, monkeypatch):
    from orthoglide_cas.base import limits

    monkeypatch.setattr(limits, "MAX_MEASUREMENT_BYTES", 100)
    path = tmp_path / "big.csv"
    path.write_text("t,rho1,rho2,rho3,drho1,drho2,drho3\n" + "0,1,2,3,4,5,6\n" * 20)
    _, _, err = run_cli(capsys, ["fit", str(path)], statuses=(2,))
    assert "exceeds the limit of 100 bytes" in err


@pytest.mark.parametrize("argv, values", [
    (["ikp", "-1e1", "0", "0", "--json"], {"X": [-10.0, 0.0, 0.0]}),
    (["ikp", "-1.5E+1", "-2e-1", "-.5", "--json"], {"X": [-15.0, -0.2, -0.5]}),
    (["dkp", "3.1e2", "3.1e2", "3.1e2", "--json"], {"rho": [310.0, 310.0, 310.0]}),
    (["errors", "--center", "-8e1", "-8e1", "-1.4e2", "--samples", "11", "--json"], {}),
    (["certify", "--center", "-8e1", "-8e1", "-1.4e2", "--samples", "3", "--width", "1e-2",
      "--json"], {}),
    (["map", "--range", "-4e1", "4e1", "--step", "4e1", "--samples", "11", "--serial",
      "--no-plot", "--json"], {}),
    (["place", "--box", "-2e1", "2e1", "0", "0", "0", "0", "--coarse", "3", "--samples", "11",
      "--starts", "1", "--serial", "--no-check", "--no-certify", "--json"], {}),
])
def test_negative_numbers_in_scientific_notation_parse(capsys, tmp_path, monkeypatch, argv,
                                                       values):
    monkeypatch.chdir(tmp_path)
    _, out, _ = run_cli(capsys, argv, statuses=(0, 1))
    data = json.loads(out)
    for key, expected in values.items():
        assert data[key] == expected


@pytest.mark.parametrize("mode", ["-+-", "---", "--+", "-++"])
def test_working_modes_starting_with_a_minus_parse(capsys, mode):
    _, out, _ = run_cli(capsys, ["ikp", "0", "0", "0", "--mode", mode, "--json"], statuses=(0,))
    assert list(json.loads(out)["solutions"]) == [mode]
    run_cli(capsys, ["errors", "--center", "0", "0", "0", "--samples", "11", "--mode", mode],
            statuses=(0, 2))


@pytest.mark.parametrize("text", ["-inf", "-nan", "-1e400"])
def test_negative_non_finite_is_named_not_taken_for_an_option(capsys, text):
    _, _, err = run_cli(capsys, ["ikp", text, "0", "0"], statuses=(2,))
    # the message names the value, it does not complain about a missing argument
    assert "finite" in err and "required" not in err


@pytest.mark.parametrize("argv", [
    ["ikp", "-1e1", "0", "0"],
    ["errors", "--center", "-8e1", "-8e1", "-1.4e2", "--samples", "100000000000"],
    ["fit", "/dev/zero"],
    ["reproduce", "--out", "/proc/version/x"],
])
def test_real_process_prints_no_traceback(argv):
    proc = subprocess.run([sys.executable, "-m", "orthoglide_cas", *argv], capture_output=True,
                          text=True, timeout=120)
    assert "Traceback" not in proc.stderr
    if proc.returncode == 2:
        assert len(proc.stderr.strip().splitlines()) == 1, proc.stderr
    else:
        assert proc.returncode == 0 and proc.stderr == "", proc.stderr


# ------------------------------------------------------------------------------ the API


def check_api(func, *args, **kwargs):
    """Call ``func``; return its result, or None after an acceptable exception."""
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error", RuntimeWarning)
            return func(*args, **kwargs)
    except OrthoglideError as exc:
        assert str(exc), f"{func.__name__}: an error without a message"
        return None
    except (TypeError, ValueError) as exc:
        module = type(exc).__module__
        assert not module.startswith(("sympy", "numpy", "flint")), (
            f"{func.__name__}{args!r:.200} raised {type(exc).__module__}.{type(exc).__name__}: "
            f"{exc}")
        return None


def _finite_array(a) -> bool:
    return bool(np.all(np.isfinite(np.asarray(a, dtype=float))))


@FAST
@given(l=numbers_any())
def test_api_leg_length(l):
    robot = check_api(Orthoglide, l=l)
    if robot is not None:
        assert robot.l.is_Rational and 1e-3 <= robot.l <= 1e6
        assert math.isfinite(robot.l_float)
        if isinstance(l, float):
            assert Fraction(int(robot.l.p), int(robot.l.q)) == Fraction(repr(l))


def test_leg_length_is_exact_and_never_evaluated():
    assert Orthoglide(l=141.4213562373095).l == Fraction("141.4213562373095")
    assert str(Orthoglide(l=310.5).l) == "621/2"
    assert str(Orthoglide(l="1241/4").l) == "1241/4"
    for bad in ("__import__('os').getpid()", "310*2", "sqrt(2)", "1e999999999", True, False,
                math.nan, math.inf, -310, 0, 10**400, "0x10", "", None, [310]):
        with pytest.raises(og.InputError, match="leg length l"):
            Orthoglide(l=bad)


@FAST
@given(center=st.one_of(st.lists(numbers_any(), min_size=0, max_size=4), numbers_any()),
       radius=numbers_any(), duration=numbers_any(),
       plane=st.sampled_from(["xy", "yz", "zx", "xz", 3, None]))
def test_api_circle(center, radius, duration, plane):
    circle = check_api(og.Circle, center, radius, plane, duration)
    if circle is not None:
        assert len(circle.center) == 3 and all(math.isfinite(c) for c in circle.center)
        assert 0 < circle.radius <= 1e6 and 1e-6 <= circle.duration <= 1e6
        check_api(lambda: circle.symbolic())


def test_circle_and_mode_refuse_strings_and_non_integers():
    with pytest.raises(og.InputError, match="centre"):
        og.Circle("123")
    with pytest.raises(og.InputError, match="centre"):
        og.Circle((True, 0, 0))
    with pytest.raises(og.InputError, match="centre"):
        og.Circle((0,))
    with pytest.raises(og.InputError, match="2 coordinates, but orthoglide's pose has 3"):
        og.joint_motion(og.Circle((0, 0)), samples=3)
    with pytest.raises(og.InputError, match="working mode"):
        og.joint_motion(og.paper_trajectory("T3"), samples=3, mode=(1.5, 1, 1))
    with pytest.raises(og.InputError, match="working mode"):
        kin.ikp([0.0, 0.0, 0.0], mode=(True, 1, 1))
    with pytest.raises(og.InputError, match="start"):
        og.Segment((0, 0, math.nan), (1, 0, 0))
    with pytest.raises(og.InputError, match="segment length"):
        og.Segment((-1e308, 0, 0), (1e308, 0, 0))


def test_symbolic_circle_is_exact_decimal():
    import sympy as sp

    from orthoglide_cas.mechanisms.orthoglide import T

    x, _, _ = og.Circle((141.4213562373095, 0, 0), radius=0.1).symbolic()
    assert "sqrt" not in str(x)
    assert x.subs(T, 0) == sp.Rational(1414213562373095, 10**13)
    assert og.QuinticTimeLaw(0.1).symbolic().subs(T, sp.Rational(1, 10)) == 1


@FAST
@given(start=st.lists(numbers_any(), min_size=2, max_size=4),
       end=st.lists(st.sampled_from(EXTREME_FLOATS + [10.0]), min_size=3, max_size=3),
       duration=numbers_any())
def test_api_segment(start, end, duration):
    seg = check_api(og.Segment, start, end, duration)
    if seg is not None:
        t = np.linspace(0, seg.duration, 5)
        with warnings.catch_warnings():
            warnings.simplefilter("error", RuntimeWarning)
            for f in (seg.position, seg.velocity, seg.acceleration):
                assert _finite_array(f(t))


@FAST
@given(k=st.lists(numbers_any(), min_size=3, max_size=3))
def test_api_error_model(k):
    model = check_api(og.ErrorModel, *k)
    if model is not None:
        assert all(math.isfinite(v) for v in model.k)


@FAST
@given(X=st.one_of(st.lists(numbers_any(), min_size=0, max_size=4),
                   st.lists(st.lists(st.sampled_from(EXTREME_FLOATS), min_size=2, max_size=2),
                            min_size=3, max_size=3),
                   numbers_any()),
       mode=st.one_of(st.sampled_from(["+++", "-+-", "++", (1, -1, 1), (1.5, 1, 1), (True,) * 3,
                                       None, 7, "abc"])))
def test_api_kinematics(X, mode):
    rho = check_api(kin.ikp, X, mode)
    if rho is not None:
        assert _finite_array(rho)
        check_api(kin.jacobian_a, X, rho)
        check_api(kin.jacobian_b, X, rho)
        check_api(kin.det_a, X, rho)
        check_api(kin.det_b, X, rho)
        check_api(kin.dx_drho, X, rho)
        check_api(kin.joint_velocities, X, rho, X)
        check_api(kin.joint_accelerations, X, rho, X, X, X)
    check_api(kin.ikp_all, X)
    check_api(kin.ikp, [0.0, 0.0, 0.0], robot=X)


ROBOTS = st.sampled_from([og.ORTHOGLIDE, og.LINEAR_DELTA, PROTOTYPE, "orthoglide", None, 3])


@FAST
@given(X=st.one_of(st.lists(numbers_any(), min_size=0, max_size=4),
                   st.lists(st.lists(st.sampled_from(EXTREME_FLOATS), min_size=2, max_size=2),
                            min_size=3, max_size=3),
                   numbers_any()),
       label=st.sampled_from(["+++", "-+-", "++", "+", "-", (1, -1, 1), None, 7, -1, "abc"]),
       robot=ROBOTS)
def test_api_robot_first_kinematics(X, label, robot):
    """The face's ikp/dkp (robot first): an answer that is finite, or a named refusal."""
    rho = check_api(og.ikp, og.ORTHOGLIDE, X, label)
    if rho is not None:
        assert _finite_array(rho)
        np.testing.assert_array_equal(rho, kin.ikp(X, label))  # the closed form, bit for bit
        X2 = check_api(og.dkp, og.ORTHOGLIDE, rho)
        assert X2 is None or _finite_array(X2)
    check_api(og.ikp_all, og.ORTHOGLIDE, X)
    check_api(og.dkp, og.ORTHOGLIDE, X, label)
    check_api(og.dkp_all, og.ORTHOGLIDE, X)
    check_api(og.ikp, robot, [0.0, 0.0, 0.0])
    check_api(og.dkp, robot, [310.0, 310.0, 310.0])


@FEW
@given(l=numbers_any())
def test_api_builtin_families(l):
    mech = check_api(og.make_orthoglide, l)
    if mech is not None:
        assert isinstance(mech, og.Mechanism)
    check_api(og.make_linear_delta, l=l)
    check_api(og.load, l)


@FAST
@given(center=st.lists(st.floats(-200, 200), min_size=3, max_size=3),
       radius=st.one_of(st.floats(1e-3, 300), st.sampled_from([5e-324, 1e-300, 1e6])),
       duration=st.one_of(st.floats(1e-6, 1e6), st.sampled_from([1e-6, 1e6])),
       plane=st.sampled_from(["xy", "yz", "zx"]),
       mode=st.sampled_from(["+++", "-++", "+-+", "---"]),
       samples=st.integers(2, 60))
def test_api_circles_give_finite_errors_or_a_named_refusal(center, radius, duration, plane, mode,
                                                           samples):
    circle = og.Circle(center, radius, plane, duration)
    motion = check_api(og.joint_motion, circle, samples=samples, mode=mode)
    if motion is None:
        return
    for name in ("X", "Xd", "Xdd", "rho", "rhod", "rhodd"):
        assert _finite_array(getattr(motion, name)), name
    res = check_api(og.trajectory_errors, motion)
    if res is not None:
        assert all(math.isfinite(v) for v in res.max_mm + res.mean_mm)
        assert all(math.isfinite(v) for v in res.worst_case.max_abs)


def _small_motion():
    return og.joint_motion(og.paper_trajectory("T3"), samples=5)


GARBAGE = st.one_of(numbers_any(), st.sampled_from(["x", "T3", (0, 0, 0), [1, 2, 3], {}, object(),
                                                    og.ORTHOGLIDE, PROTOTYPE,
                                                    og.PAPER_MODEL]))


@FAST
@given(motion=GARBAGE, model=GARBAGE, scale=numbers_any(), robot=GARBAGE)
def test_api_trajectory_errors_garbage(motion, model, scale, robot):
    check_api(og.trajectory_errors, motion)
    check_api(og.trajectory_errors, _small_motion(), model)
    res = check_api(og.trajectory_errors, _small_motion(), og.PAPER_MODEL, scale)
    if res is not None:
        assert all(math.isfinite(v) for v in res.max_mm + res.mean_mm)
    check_api(og.trajectory_errors, _small_motion(), robot=robot)
    check_api(joint_errors, motion)
    check_api(og.check_limits, motion)
    check_api(og.check_limits, _small_motion(), robot)
    check_api(exact_errors, _small_motion(), robot=robot)


@FAST
@given(k=st.lists(st.sampled_from(EXTREME_FLOATS[:7] + [1e-5, 0.0]), min_size=3, max_size=3),
       scale=st.sampled_from([1e3, 1e308, 1.0, 0.0, -1.0, 1e-308]))
def test_api_trajectory_errors_extreme_model(k, scale):
    model = check_api(og.ErrorModel, *k)
    if model is None:
        return
    res = check_api(og.trajectory_errors, _small_motion(), model, scale)
    if res is not None:
        assert all(math.isfinite(v) for v in res.max_mm + res.mean_mm)


@FAST
@given(traj=GARBAGE, samples=st.one_of(numbers_any(), st.sampled_from([2, 3, 10**11, 4 * 10**8])),
       robot=GARBAGE)
def test_api_joint_motion_garbage(traj, samples, robot):
    check_api(og.joint_motion, traj)
    motion = check_api(og.joint_motion, og.paper_trajectory("T2"), samples=samples)
    if motion is not None:
        assert _finite_array(motion.rho) and _finite_array(motion.rhodd)
    check_api(og.joint_motion, og.paper_trajectory("T2"), samples=3, robot=robot)
    check_api(og.paper_trajectory, traj)


@FEW
@given(model=st.one_of(GARBAGE, st.sampled_from([(0, 0, 0), (0.0, 0.0, 0.0), ("4e-5", "0", "0"),
                                                 (10**400, 0, 0), (1e308, 1e308, 1e308)])),
       scale=st.sampled_from([1e3, 0, -1, math.nan, 10**400, "1e3"]),
       robot=st.sampled_from([og.ORTHOGLIDE, PROTOTYPE, "x", None]),
       samples=st.sampled_from([3, 1, 10**11, 2.5]))
def test_api_certify_garbage(model, scale, robot, samples):
    cert = check_api(og.certify_trajectory, "T3", width=1e-2, samples=3, model=model)
    if cert is not None:
        assert cert.all_proved or all(c.status in ("proved", "disproved", "undecided")
                                      for c in cert.claims)
    check_api(og.certify_trajectory, "T3", width=1e-2, samples=3, scale=scale)
    check_api(og.certify_trajectory, "T3", width=1e-2, samples=3, robot=robot)
    check_api(og.certify_trajectory, "T3", width=1e-2, samples=samples)
    check_api(og.certify_ikp, [0.0, 0.0, 0.0], robot=robot)
    check_api(og.certify_dkp, [310.0, 310.0, 310.0], robot=robot)


def test_certify_with_an_all_zero_model_proves_zero_errors():
    cert = og.certify_trajectory("T3", width=1e-3, samples=3, model=(0, 0, 0))
    mx, mean = cert.claim("max_abs_error"), cert.claim("mean_abs_error")
    assert mx.proved and mean.proved
    assert mx.data["upper_mm"] == [0.0, 0.0, 0.0] == mean.data["upper_mm"]


@FEW
@given(plane=st.sampled_from(["z=0", "w=1", 5, "z=nan", "x=1e308"]),
       bounds=st.lists(st.sampled_from([-40.0, 40.0, 0.0, 1e308, -1e308, math.nan, "1"]),
                       min_size=1, max_size=5),
       step=st.sampled_from([40.0, 5e-324, 0.0, -1.0, math.inf, 1e-3, "5"]),
       samples=st.sampled_from([11, 1, 10**11, 10**6]),
       chunk=st.sampled_from([128, 0, 10**9, -1]))
def test_api_maps(plane, bounds, step, samples, chunk):
    grid = check_api(plane_grid, plane, bounds, step)
    check_api(box_grid, bounds, step)
    if grid is not None and grid.size <= 100:
        amap = check_api(og.compute_map, grid, samples=samples, chunk=chunk, progress=False)
        if amap is not None:
            ok = amap.status == 0
            assert _finite_array(amap.max_mm[:, ok])


@FEW
@given(box=st.lists(st.sampled_from([-20.0, 20.0, 0.0, 1e308, math.nan, "1"]), min_size=5,
                    max_size=7),
       coarse=st.sampled_from([3, 1, 10**5, 2.5, True]),
       samples=st.sampled_from([11, 1, 10**11]))
def test_api_place(box, coarse, samples):
    assume(len(box) != 6 or coarse != 3 or samples != 11 or any(
        not isinstance(b, float) or not math.isfinite(b) or abs(b) > 100 for b in box))
    check_api(og.place, box=box, coarse=coarse, samples=samples, starts=1, check=False,
              certify_width=None)


def test_place_refuses_a_huge_coarse_grid_up_front():
    with pytest.raises(og.InputError, match="coarse grid"):
        og.place(box=(-20, 20, -20, 20, -20, 20), coarse=100000)


@FEW
@given(l=numbers_any())
def test_api_polynomials_never_evaluate_text(l):
    assume(not (isinstance(l, int) and not isinstance(l, bool) and 0 < l < 10**6))
    check_api(constraints, l)
    if not isinstance(l, float | Fraction):  # a valid float would run an elimination
        check_api(epsilon, l)


@FAST
@given(meas=GARBAGE, model=st.sampled_from(["paper", "x", None, 3]),
       level=numbers_any())
def test_api_fitting_garbage(meas, model, level):
    check_api(fit_error_model, meas)
    check_api(compare_models, meas)
    check_api(read_measurements, meas)
    sim = _simulated()
    check_api(fit_error_model, sim, model)
    fit = check_api(fit_error_model, sim, level=level)
    if fit is not None:
        assert all(math.isfinite(v) for v in np.ravel(fit.k))


_SIM = []


def _simulated():
    if not _SIM:
        from orthoglide_cas.errors.fitting import simulate_measurements

        _SIM.append(simulate_measurements(["T1"], samples=41, noise_um=1, seed=0))
    return _SIM[0]


# ------------------------------------------------------------------------------ named refusals


def _motion():
    return og.joint_motion(og.paper_trajectory("T3"), samples=5)


@pytest.mark.parametrize("call, fragment", [
    (lambda: Orthoglide(l="__import__('os').getpid()"), "leg length l"),
    (lambda: Orthoglide(l=10**400), "at most 1e+06"),
    (lambda: Orthoglide(joint_range=(0, "1")), "joint_range"),
    (lambda: Orthoglide(limits="fast"), "limits"),
    (lambda: ActuatorLimits(max_velocity=-1), "max_velocity"),
    (lambda: ActuatorLimits(max_acceleration=math.inf), "max_acceleration"),
    (lambda: constraints("l**2"), "leg length l"),
    (lambda: epsilon("__import__('os')"), "leg length l"),
    (lambda: og.ErrorModel(10**400, 0, 0), "k1"),
    (lambda: og.ErrorModel(0, "1e-5", 0), "k2"),
    (lambda: og.ErrorModel(0, 0, True), "k3"),
    (lambda: og.QuinticTimeLaw(1e300), "duration"),
    (lambda: og.QuinticTimeLaw(1e-300), "duration"),
    (lambda: og.Circle((0, 0, 0), radius=1e308), "radius"),
    (lambda: og.Circle((0, 0, 0), plane=["xy"]), "plane"),
    (lambda: og.Circle((0, 0, 0), name=5), "name"),
    (lambda: og.paper_trajectory(5), "unknown trajectory"),
    (lambda: kin.ikp([10**400, 0, 0]), "X"),
    (lambda: kin.ikp(["1", "2", "3"]), "X"),
    (lambda: kin.ikp([0.0, 0.0, 0.0], robot="x"), "robot"),
    (lambda: kin.ikp_all([0.0, 0.0, 0.0], robot=None), "robot"),
    (lambda: og.ikp("x", [0.0, 0.0, 0.0]), "mech"),
    (lambda: og.ikp(og.ORTHOGLIDE, [0.0, 0.0, 0.0], 5), "label"),
    (lambda: og.dkp_all(None, [310.0, 310.0, 310.0]), "mech"),
    (lambda: og.load("hexapod"), "no built-in mechanism 'hexapod'"),
    (lambda: og.make_orthoglide("__import__('os')"), "params.l"),
    (lambda: og.joint_motion("T3"), "trajectory"),
    (lambda: og.joint_motion(og.paper_trajectory("T3"), samples=10**11), "samples"),
    (lambda: og.joint_motion(og.paper_trajectory("T3"), samples=4 * 10**8), "samples"),
    (lambda: og.joint_motion(og.paper_trajectory("T3"), samples=True), "samples"),
    (lambda: og.joint_motion(og.paper_trajectory("T3"), robot="x"), "robot"),
    (lambda: og.check_limits("x"), "motion"),
    (lambda: og.check_limits(_motion(), robot=1), "robot"),
    (lambda: joint_errors(None), "motion"),
    (lambda: og.trajectory_errors("x"), "motion"),
    (lambda: og.trajectory_errors(_motion(), robot="x"), "robot"),
    (lambda: og.trajectory_errors(_motion(), model=(0, 0, 0)), "model"),
    (lambda: og.trajectory_errors(_motion(), scale=math.nan), "scale"),
    (lambda: og.trajectory_errors(_motion(), og.ErrorModel(1e300, 1e300, 1e300), 1e300),
     "overflow"),
    (lambda: exact_errors(_motion(), robot="x"), "robot"),
    (lambda: og.certify_trajectory("T3", robot="x"), "robot"),
    (lambda: og.certify_trajectory("T3", model=("__import__('os')", 0, 0)), "k1"),
    (lambda: og.certify_trajectory("T3", model=(10**400, 0, 0)), "k1"),
    (lambda: og.certify_trajectory("T3", model="abc"), "error model"),
    (lambda: og.certify_trajectory("T3", scale=0), "scale"),
    (lambda: og.certify_trajectory("T3", samples=10**11), "samples"),
    (lambda: og.certify_trajectory(5), "cannot certify"),
    (lambda: og.certify_path("T3"), "cannot certify"),
    (lambda: og.certify_ikp([0.0, 0.0, 0.0], robot="x"), "robot"),
    (lambda: og.certify_dkp([310.0, 310.0, 310.0], robot="x"), "robot"),
    (lambda: plane_grid(5, (0, 1), 1), "plane"),
    (lambda: plane_grid("z=0", (0, 10**400), 1), "range"),
    (lambda: plane_grid("z=0", (-120, 120), 5e-324), "step"),
    (lambda: box_grid("123456", 1), "box"),
    (lambda: box_grid((-5e3, 5e3) * 3, 1.0), "grid of"),
    (lambda: og.compute_map("grid"), "grid"),
    (lambda: og.compute_map(plane_grid("z=0", (0, 0), 1), samples=10**11), "samples"),
    (lambda: og.compute_map(plane_grid("z=0", (0, 0), 1), model=(0, 0, 0)), "model"),
    (lambda: og.place(box="abcdef"), "box"),
    (lambda: og.place(box=(-20, 20) * 3, coarse=100000), "coarse grid"),
    (lambda: og.place(box=(-20, 20) * 3, coarse=2.5), "coarse"),
    (lambda: og.place(box=(-20, 20) * 3, samples=10**11), "samples"),
    (lambda: og.place(box=(-20, 20) * 3, check_samples=10**11), "check_samples"),
    (lambda: read_measurements("/dev/zero"), "not a regular file"),
    (lambda: fit_error_model("x"), "meas"),
    (lambda: compare_models(None), "meas"),
    (lambda: fit_error_model(_simulated(), level=None), "confidence level"),
])
def test_api_refusals_name_the_argument(call, fragment):
    with pytest.raises(OrthoglideError, match=fragment.replace("+", r"\+")):
        call()


def test_evaluate_centers_refuses_a_block_too_large():
    from orthoglide_cas.maps.accuracy_map import evaluate_centers

    with pytest.raises(OrthoglideError, match="points in one block"):
        evaluate_centers(np.zeros((3, 10**4)), samples=10**4)


def test_compute_map_lowers_the_chunk_to_fit_the_budget():
    amap = og.compute_map(plane_grid("z=0", (0, 0), 1), samples=10**6 // 2, chunk=128,
                          progress=False)
    assert amap.params["chunk"] == 2 and amap.status_names().tolist() == ["ok"]


def test_singular_function_never_sympifies_text():
    from orthoglide_cas.plotting import singular_function

    with pytest.raises(OrthoglideError, match="polynomial"):
        singular_function("__import__('os').getpid()")


def test_joint_error_expressions_are_exact_and_never_evaluate_text():
    import sympy as sp

    from orthoglide_cas.mechanisms.orthoglide.symbolic import joint_error_expressions

    e1 = joint_error_expressions((0.1, "1/3", 2))[0]
    assert e1.coeff(sp.Symbol("rhod1", real=True)) == sp.Rational(1, 3)
    assert e1.subs({s: 0 for s in e1.free_symbols}) == sp.Rational(1, 10)
    with pytest.raises(OrthoglideError, match="k1"):
        joint_error_expressions(("__import__('os')", 0, 0))


@pytest.mark.parametrize("text, expected", [
    ("310", Fraction(310)), (" -3/4 ", Fraction(-3, 4)), ("1e-3", Fraction(1, 1000)),
    ("2.5E+2", Fraction(250)), (".5", Fraction(1, 2)), ("+7.", Fraction(7)),
])
def test_exact_rational_parses_plain_numbers(text, expected):
    from orthoglide_cas.base.numbers import exact_fraction

    assert exact_fraction(text, "v") == expected


@pytest.mark.parametrize("text", ["1e999999999", "1/0", "1/2/3", "0x10", "1_000", "nan", "inf",
                                  "sqrt(2)", "2**3", "", "1e", "--1", "1" * 500])
def test_exact_rational_refuses_everything_else_quickly(text):
    from orthoglide_cas.base.numbers import exact_fraction

    with pytest.raises(OrthoglideError, match="^v"):
        exact_fraction(text, "v")
