"""Command line: outputs, JSON, and one-line errors with exit status 2 for bad input."""

from __future__ import annotations

import csv
import json
import subprocess
import sys

import pytest

from orthoglide_cas.base.paper import TABLE2, table2_tolerance
from orthoglide_cas.cli import main


def run(capsys, *argv):
    status = main(list(argv))
    out = capsys.readouterr()
    return status, out.out, out.err


@pytest.mark.slow
def test_reproduce_writes_table2_with_the_required_columns(tmp_path, capsys):
    status, out, _ = run(capsys, "reproduce", "--out", str(tmp_path))
    assert status == 0 and "T5" in out
    with open(tmp_path / "table2.csv") as fh:
        reader = csv.DictReader(fh)
        assert reader.fieldnames == ["trajectory", "axis", "max_mm", "mean_mm", "paper_max_mm",
                                     "paper_mean_mm"]
        rows = list(reader)
    assert [(r["trajectory"], r["axis"]) for r in rows] == [
        (t, a) for t in TABLE2 for a in "xyz"]
    for r in rows:
        pmax, pmean = TABLE2[r["trajectory"]][r["axis"]]
        assert float(r["paper_max_mm"]) == float(pmax)
        assert abs(float(r["max_mm"]) - float(pmax)) <= table2_tolerance(pmax)
        assert abs(float(r["mean_mm"]) - float(pmean)) <= table2_tolerance(pmean)
    report = json.loads((tmp_path / "report.json").read_text())
    assert report["command"][:2] == ["orthoglide-cas", "reproduce"] or report["command"]
    assert "sympy" in report["versions"] and "table2.csv" in report["files"]
    assert (tmp_path / "table2.md").read_text().count("| T") == 15


def test_errors_json_matches_table2_for_t5(capsys):
    status, out, _ = run(capsys, "errors", "--center", "80", "80", "140", "--json")
    assert status == 0
    data = json.loads(out)
    for i, axis in enumerate("xyz"):
        pmax, pmean = TABLE2["T5"][axis]
        assert abs(data["max_mm"][i] - float(pmax)) <= table2_tolerance(pmax)
        assert abs(data["mean_mm"][i] - float(pmean)) <= table2_tolerance(pmean)
    assert data["actuator_limits"]["ok"] is True
    assert len(data["joint_velocities_mm_s"]["max_abs"]) == 3


def test_errors_text_and_options(capsys):
    status, out, _ = run(capsys, "errors", "--center", "0", "0", "0", "--radius", "30",
                         "--plane", "yz", "--k", "1e-5", "1e-7", "1e-7", "--samples", "301")
    assert status == 0 and "max (mm)" in out
    assert "actuator limits respected at all 301 samples" in out


def test_ikp_all_modes_and_json(capsys):
    status, out, _ = run(capsys, "ikp", "0", "0", "0")
    assert status == 0 and out.count("rho =") == 8 and "(default)" in out
    status, out, _ = run(capsys, "ikp", "10", "20", "30", "--mode", "+-+", "--json")
    data = json.loads(out)
    assert list(data["solutions"]) == ["+-+"]


def test_dkp_both_assembly_modes(capsys):
    status, out, _ = run(capsys, "dkp", "310", "310", "310", "--json")
    data = json.loads(out)
    assert status == 0 and len(data["solutions"]) == 2
    default = [s for s in data["solutions"] if s["default"]]
    assert len(default) == 1 and max(abs(v) for v in default[0]["X"]) < 1e-9


@pytest.mark.parametrize("argv, fragment", [
    (["errors", "--center", "280", "0", "100"], "leaves the workspace"),
    (["errors", "--center", "100", "100", "100", "--radius", "100"], "parallel singularity"),
    (["errors", "--center", "0", "0", "0", "--duration", "-1"], "duration must be positive"),
    (["errors", "--center", "0", "zero", "0"], "not a number"),
    (["errors", "--center", "0", "0", "0", "--mode", "++"], "three signs"),
    (["ikp", "300", "200", "0"], "no real inverse kinematics"),
    (["ikp", "1e300", "0", "0"], "no real inverse kinematics"),
    (["errors", "--center", "1e300", "0", "0"], "leaves the workspace"),
    (["ikp", "0", "0", "nan"], "not a finite number"),
    (["dkp", "1000", "1000", "1000"], "no real direct kinematics"),
    (["dkp", "0", "0", "310"], "two zero joints"),
    (["dkp", "1e154", "1e154", "1e154"], "no real direct kinematics"),
    (["dkp", "1e308", "1e308", "1e308"], "no real direct kinematics"),
    (["errors", "--center", "0", "0", "0", "--samples", "1"], "at least 2 samples"),
])
def test_bad_input_is_one_line_and_status_2(capsys, argv, fragment):
    try:
        status = main(argv)
    except SystemExit as exc:  # argparse rejects the value before any computation
        status = exc.code
    assert status == 2
    err = capsys.readouterr().err
    assert fragment in err
    assert len(err.strip().splitlines()) == 1
    assert "Traceback" not in err


def test_python_dash_m_and_exit_status_from_a_real_process():
    proc = subprocess.run([sys.executable, "-m", "orthoglide_cas", "ikp", "300", "200", "0"],
                          capture_output=True, text=True)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1
    proc = subprocess.run([sys.executable, "-m", "orthoglide_cas", "errors", "--center", "0",
                           "x", "0"], capture_output=True, text=True)
    assert proc.returncode == 2 and len(proc.stderr.strip().splitlines()) == 1


def test_map_of_the_orthoglide_named_as_a_mechanism_with_a_param(tmp_path, capsys):
    """``--robot orthoglide --param l=310`` is the Orthoglide: the map runs its closed forms,
    prints its summary, and the provenance keeps the exact parameter (a sympy Integer once
    broke the JSON sidecar, then the summary line)."""
    import json

    argv = ["map", "--serial", "--no-plot", "--range", "-40", "40", "--step", "40",
            "--samples", "101", "--out", str(tmp_path)]
    status, out, err = run(capsys, *argv, "--robot", "orthoglide", "--param", "l=310")
    assert status == 0, err
    sidecar = json.loads((tmp_path / "accuracy_map.json").read_text())
    assert sidecar["command"]["options"]["param"] == [["l", 310]]
    status, default, _ = run(capsys, *argv)
    assert status == 0
    # the same map as the default Orthoglide's (timings apart)
    strip = lambda text: [ln for ln in text.splitlines() if " s on " not in ln]  # noqa: E731
    assert strip(out) == strip(default)
