"""Error-model identification: recovery of known models, statistics, the CSV reader, the CLI."""

from __future__ import annotations

import json
import math
import statistics
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.cli import main
from orthoglide_cas.errors import PAPER_MODEL, ErrorModel, axis_statistics
from orthoglide_cas.errors.fitting import (
    K_UNITS,
    FittedModel,
    Measurements,
    compare_models,
    data_statistics,
    fit_error_model,
    load_fitted_model,
    local_polynomial_derivatives,
    read_measurements,
    simulate_measurements,
    student_t_cdf,
    student_t_ppf,
    write_measurements,
)
from orthoglide_cas.path.trajectory import joint_motion, paper_trajectory

TRUE_K = np.array(PAPER_MODEL.k)


@pytest.fixture(scope="module")
def paper_data():
    """All five circles, the paper's model, 20 µm noise (like Table 1's scale)."""
    return simulate_measurements(noise_um=20.0, samples=2001, seed=7)


@pytest.fixture(scope="module")
def paper_csv(tmp_path_factory, paper_data):
    return write_measurements(paper_data, tmp_path_factory.mktemp("fit") / "data.csv")


def test_shared_fit_recovers_k_within_its_confidence_intervals(paper_data):
    fit = fit_error_model(paper_data)
    assert np.all(fit.ci_low <= TRUE_K) and np.all(TRUE_K <= fit.ci_high)
    assert np.all(np.abs(fit.k - TRUE_K) < 3 * fit.se)
    # the noise level is recovered: sigma within 3 % of 20 µm
    assert fit.sigma_mm * 1e3 == pytest.approx(20.0, rel=0.03)


def test_fit_from_csv_with_numeric_rates_recovers_k(paper_csv):
    """Through the file: rho columns, rates by local polynomial differentiation."""
    meas = read_measurements(paper_csv)
    fit = fit_error_model(meas)
    assert np.all(fit.ci_low <= TRUE_K) and np.all(TRUE_K <= fit.ci_high)


def test_numeric_rates_match_exact_rates(paper_data, paper_csv):
    meas = read_measurements(paper_csv)
    scale_v = np.abs(paper_data.rhod).max()
    scale_a = np.abs(paper_data.rhodd).max()
    assert np.abs(meas.rhod - paper_data.rhod).max() < 1e-6 * scale_v
    assert np.abs(meas.rhodd - paper_data.rhodd).max() < 1e-4 * scale_a
    assert np.allclose(meas.drho, paper_data.drho, rtol=1e-14, atol=0)  # um -> mm only


def test_xyz_columns_give_the_same_joints(tmp_path, paper_data):
    p = write_measurements(paper_data, tmp_path / "xyz.csv", columns="xyz")
    meas = read_measurements(p)
    assert np.abs(meas.rho - paper_data.rho).max() < 1e-9
    a = fit_error_model(meas)
    b = fit_error_model(read_measurements(write_measurements(paper_data, tmp_path / "r.csv")))
    assert np.allclose(a.k, b.k, rtol=1e-6)


def test_robot_is_a_parameter_of_the_data(tmp_path):
    """The leg length of the robot the data were measured on is the one the IKP uses; an
    Orthoglide given as a Mechanism reads the same; another mechanism uses its own IKP."""
    from orthoglide_cas.mechanisms import LINEAR_DELTA, make_orthoglide
    from orthoglide_cas.mechanisms.orthoglide import PROTOTYPE, Orthoglide

    short = Orthoglide(l=250)
    sim = simulate_measurements(["T3"], samples=101, noise_um=0.0, robot=short)
    assert np.allclose(sim.rho[:, 0], joint_motion(paper_trajectory("T3"), samples=101,
                                                   robot=short).rho[:, 0])
    p = write_measurements(sim, tmp_path / "short.csv", columns="xyz", robot=short)
    meas = read_measurements(p, robot=make_orthoglide(250))
    assert np.abs(meas.rho - sim.rho).max() < 1e-9
    assert meas.source["robot"] == "orthoglide, l = 250 mm"
    default = read_measurements(p)  # the paper's l = 310 by default: other joints
    assert np.abs(default.rho - sim.rho).min() > 1.0
    assert read_measurements(p, robot=PROTOTYPE).rho.tobytes() == default.rho.tobytes()
    # another mechanism reads the same x, y, z columns through its own IKP (its own joints)
    delta = read_measurements(p, robot=LINEAR_DELTA)
    assert delta.source["robot"] == "linear_delta (l = 250)" and delta.joints == sim.joints
    assert np.allclose(LINEAR_DELTA.constraint_values(delta.X, delta.rho), 0, atol=1e-6)
    with pytest.raises(InputError, match="carry no pose of linear_delta"):
        write_measurements(default, tmp_path / "x.csv", columns="xyz", robot=LINEAR_DELTA)
    with pytest.raises(InputError, match="must be an Orthoglide or a Mechanism"):
        read_measurements(p, robot="delta")


def test_confidence_interval_coverage():
    """Over many independent data sets the 90 % intervals cover the truth ~90 % of the time."""
    hits, total = 0, 0
    for seed in range(60):
        m = simulate_measurements(["T3", "T5"], samples=201, noise_um=30.0, seed=100 + seed)
        f = fit_error_model(m, level=0.90)
        hits += int(np.sum((f.ci_low <= TRUE_K) & (TRUE_K <= f.ci_high)))
        total += TRUE_K.size
    assert 0.82 <= hits / total <= 0.97


def test_per_joint_fit_recovers_different_constants():
    k_mm = ((0.03, 4e-4, 2.0e-4), (0.05, 6e-4, 2.6e-4), (0.04, 5e-4, 3.0e-4))
    truth = FittedModel("paper", ("1", "rhod", "rhodd"), k_mm)
    m = simulate_measurements(model=truth, noise_um=15.0, samples=1001, seed=11)
    fit = fit_error_model(m, per_joint=True, k_unit="mm")
    assert fit.k.shape == (3, 3)
    assert np.all(np.abs(fit.k - np.array(k_mm)) < 4 * fit.se)
    shared = fit_error_model(m, k_unit="mm")
    assert fit.sigma_mm < shared.sigma_mm  # a shared model cannot fit joint-specific data


def test_least_squares_cross_checks(paper_data):
    """Against the normal equations solved independently, with residuals orthogonal to A."""
    fit = fit_error_model(paper_data, k_unit="mm")
    rhod, rhodd = paper_data.rhod.ravel(), paper_data.rhodd.ravel()
    A = np.stack([np.ones_like(rhod), rhod, rhodd], axis=1)
    y = paper_data.drho.ravel()
    coef = np.linalg.solve(A.T @ A, A.T @ y)
    assert np.allclose(fit.k, coef, rtol=1e-9)
    r = y - A @ coef
    assert np.abs(A.T @ r).max() < 1e-8 * np.abs(A.T @ y).max()
    s2 = r @ r / (y.size - 3)
    se = np.sqrt(np.diag(np.linalg.inv(A.T @ A)) * s2)
    assert np.allclose(fit.se, se, rtol=1e-6)
    assert fit.r2 == pytest.approx(1 - (r @ r) / ((y - y.mean()) ** 2).sum(), rel=1e-12)


def test_k_units_are_consistent(paper_data):
    m = fit_error_model(paper_data, k_unit="m")
    for unit in ("mm", "um"):
        other = fit_error_model(paper_data, k_unit=unit)
        assert np.allclose(other.k, m.k * K_UNITS[unit] / K_UNITS["m"], rtol=1e-12)
        assert np.allclose(other.se, m.se * K_UNITS[unit] / K_UNITS["m"], rtol=1e-12)
    # the paper's convention: k's as in Eq. 13 and directly usable as an ErrorModel
    assert np.allclose(m.k, [float(Fraction(k)) for k in (Fraction(4, 10**5),
                                                         Fraction(5, 10**7),
                                                         Fraction(24, 10**8))], rtol=0.02)


def test_r2_behaves():
    exact = simulate_measurements(["T1", "T4"], samples=401, noise_um=0.0, seed=0)
    fit = fit_error_model(exact)
    assert fit.r2 == pytest.approx(1.0, abs=1e-12)
    assert np.allclose(fit.k, TRUE_K, rtol=1e-9)
    r2 = [fit_error_model(simulate_measurements(["T1", "T4"], samples=401, noise_um=s,
                                                seed=1)).r2 for s in (10, 100, 400)]
    assert r2[0] > r2[1] > r2[2] > 0
    const = fit_error_model(exact, model="constant")
    assert const.r2 == pytest.approx(0.0, abs=1e-12)  # the mean explains nothing


def test_information_criterion_finds_friction():
    with_friction = simulate_measurements(friction_mm=0.02, noise_um=20.0, samples=1001,
                                          seed=5)
    rows = compare_models(with_friction, per_joint=(False,))
    assert rows[0]["model"] == "friction"
    assert min(rows, key=lambda r: r["aic"])["model"] == "friction"
    fit = fit_error_model(with_friction, model="friction", k_unit="mm")
    assert abs(fit.k[3] - 0.02) < 4 * fit.se[3]


def test_information_criterion_keeps_the_plain_model():
    plain = simulate_measurements(noise_um=20.0, samples=1001, seed=6)
    rows = compare_models(plain, per_joint=(False, True))
    assert rows[0]["model"] == "paper" and rows[0]["per_joint"] is False
    fit = fit_error_model(plain, model="friction", k_unit="mm")
    assert abs(fit.k[3]) < 4 * fit.se[3]  # the friction term is not significant


def test_fitted_model_equals_error_model():
    rng = np.random.default_rng(0)
    v, a = rng.normal(0, 500, (3, 50)), rng.normal(0, 5000, (3, 50))
    k = (3e-5, 6e-7, 2e-7)
    fm = FittedModel("paper", ("1", "rhod", "rhodd"), (tuple(1e3 * np.array(k)),) * 3)
    assert np.allclose(fm(v, a), ErrorModel(*k)(v, a), rtol=1e-12)
    assert FittedModel.from_dict(fm.as_dict()) == fm


def test_table1_statistics_match_axis_statistics():
    m = simulate_measurements(["T2", "T3"], samples=501, noise_um=20.0, seed=2)
    stats = data_statistics(m)
    for k, row in enumerate(stats):
        ref = axis_statistics(m.drho[:, m.run == k] * 1e3)
        for i in range(3):
            d = row[f"drho{i + 1}"]
            assert d["min_um"] == ref.minimum[i] and d["max_um"] == ref.maximum[i]
            assert d["mean_abs_um"] == pytest.approx(ref.mean_abs[i], rel=1e-12)


def test_paper_model_predicts_more_than_table1_measured():
    """docs/design-tools.md: Eq. 13 applied to T1, T3, T5 predicts a joint-1 error range 2.2 to
    2.8 times Table 1's, and on T3 (rho3 constant) exactly k1 = 40 µm for joint 3."""
    from orthoglide_cas.base.paper import TABLE1

    m = simulate_measurements(["T1", "T3", "T5"], noise_um=0.0)
    for row in data_statistics(m):
        s = row["drho1"]
        lo, hi, _ = (float(v) for v in TABLE1[row["trajectory"]]["rho1"])
        ratio = (s["max_um"] - s["min_um"]) / (hi - lo)
        assert 2.15 < ratio < 2.85, (row["trajectory"], ratio)
    t3 = data_statistics(m)[1]["drho3"]
    assert t3["min_um"] == pytest.approx(40.0) and t3["max_um"] == pytest.approx(40.0)
    assert 40.0 > float(TABLE1["T3"]["rho3"][1])  # outside the measured -20.2 ... 20.2 µm


@settings(max_examples=30, deadline=None)
@given(coef=st.lists(st.floats(-5, 5), min_size=4, max_size=4),
       gaps=st.lists(st.floats(0.2, 1.0), min_size=12, max_size=30))
def test_local_polynomial_is_exact_on_cubics(coef, gaps):
    t = np.concatenate([[0.0], np.cumsum(gaps)])
    c0, c1, c2, c3 = coef
    y = c0 + c1 * t + c2 * t**2 + c3 * t**3
    d1, d2 = local_polynomial_derivatives(t, y[None, :], window=7, degree=3)
    scale = 1 + np.abs(coef).sum() * (1 + t[-1]) ** 3
    assert np.allclose(d1[0], c1 + 2 * c2 * t + 3 * c3 * t**2, atol=1e-8 * scale)
    assert np.allclose(d2[0], 2 * c2 + 6 * c3 * t, atol=1e-8 * scale)


def test_student_t_closed_forms():
    for x in (-3.0, -0.5, 0.0, 0.7, 2.5, 40.0):
        assert student_t_cdf(x, 1) == pytest.approx(0.5 + math.atan(x) / math.pi, abs=1e-12)
        assert student_t_cdf(x, 2) == pytest.approx(0.5 + x / (2 * math.sqrt(2 + x * x)),
                                                    abs=1e-12)
    # df = 2 quantile in closed form: t = (2p - 1) sqrt(2 / (4 p (1 - p)))
    for p in (0.6, 0.9, 0.975, 0.999):
        assert student_t_ppf(p, 2) == pytest.approx((2 * p - 1) * math.sqrt(2 / (4 * p * (1 - p))),
                                                    rel=1e-10)
    z = statistics.NormalDist().inv_cdf(0.975)
    assert student_t_ppf(0.975, 1e7) == pytest.approx(z, rel=1e-6)


def test_student_t_is_scipys():
    from scipy import stats

    for df in (3, 7.5, 30, 1000):
        for p in (0.55, 0.9, 0.975, 0.995):
            assert student_t_ppf(p, df) == pytest.approx(stats.t.ppf(p, df), rel=1e-12)
            assert student_t_cdf(-p, df) == pytest.approx(stats.t.cdf(-p, df), rel=1e-12)
    for bad in (0, -1.0, math.nan):
        with pytest.raises(InputError, match="degrees of freedom"):
            student_t_ppf(0.9, bad)


@settings(max_examples=40, deadline=None)
@given(p=st.floats(0.01, 0.99), df=st.floats(1.0, 500.0))
def test_student_t_ppf_inverts_cdf(p, df):
    assert student_t_cdf(student_t_ppf(p, df), df) == pytest.approx(p, abs=1e-10)


def test_units_in_header_and_by_option(tmp_path, paper_data):
    um = write_measurements(paper_data, tmp_path / "um.csv", drho_unit="um")
    mm_text = (tmp_path / "um.csv").read_text().splitlines()
    # the same data with drho written in mm and no unit in the header
    rows = [mm_text[0].replace("[um]", "")]
    for line in mm_text[1:]:
        cells = line.split(",")
        cells[-3:] = [repr(float(c) / 1000) for c in cells[-3:]]
        rows.append(",".join(cells))
    plain = tmp_path / "plain.csv"
    plain.write_text("\n".join(rows) + "\n")
    a = fit_error_model(read_measurements(um))
    b = fit_error_model(read_measurements(plain, units="drho=mm"))
    c = fit_error_model(read_measurements(plain, units="drho=um"))
    assert np.allclose(a.k, b.k, rtol=1e-9)
    assert np.allclose(c.k, b.k / 1e3, rtol=1e-9)  # mm values read as µm
    with pytest.raises(InputError, match="unknown unit 'furlong'"):
        read_measurements(plain, units="drho=furlong")


GOOD_HEADER = "t,rho1,rho2,rho3,drho1,drho2,drho3"


def _rows(n=12):
    return [f"{0.01 * i},{300 + i},{301 + i * i * 0.1},{302 - i},0.1,0.2,0.3" for i in range(n)]


@pytest.mark.parametrize(
    ("edit", "expected"),
    [
        (lambda h, r: ("t,rho1,rho2,rho3,drho1,drho3", [x.rsplit(",", 1)[0] for x in r]),
         "missing column 'drho2'"),
        (lambda h, r: (h, r[:4] + [r[4].replace("0.2", "abc")] + r[5:]),
         "row 5 (line 6), column 'drho2': not a number: 'abc'"),
        (lambda h, r: (h, r[:2] + [r[2].replace("0.3", "nan")] + r[3:]),
         "row 3 (line 4), column 'drho3': not a finite number: 'nan'"),
        (lambda h, r: (h, r[:6] + [r[5]] + r[7:]),
         "row 7 (line 8), column 't': duplicate time"),
        (lambda h, r: (h, r[:3] + [r[8]] + r[4:]),
         "row 5 (line 6), column 't': unsorted time"),
        (lambda h, r: (h, r[:2] + [r[2] + ",7"] + r[3:]), "row 3 (line 4): 8 cells"),
        (lambda h, r: (h, []), "no data rows"),
    ],
)
def test_malformed_files_one_line_exit_2(tmp_path, capsys, edit, expected):
    header, rows = edit(GOOD_HEADER, _rows())
    p = tmp_path / "bad.csv"
    p.write_text("\n".join([header, *rows]) + "\n")
    with pytest.raises(InputError) as info:
        read_measurements(p)
    assert expected in str(info.value)
    capsys.readouterr()
    assert main(["fit", str(p)]) == 2
    err = capsys.readouterr().err
    assert expected in err and err.count("\n") == 1 and "Traceback" not in err


def test_xyz_outside_the_workspace_names_the_row(tmp_path):
    p = tmp_path / "xyz.csv"
    rows = [f"{0.01 * i},{10 * i},0,{0 if i != 9 else 300},1,1,1" for i in range(12)]
    p.write_text("\n".join(["t,x,y,z,drho1,drho2,drho3", *rows]) + "\n")
    with pytest.raises(InputError, match=r"row 10 \(line 11\), columns 'x', 'y', 'z': no real"):
        read_measurements(p)


def test_cli_fit_outputs_it_cannot_write_are_one_line_exit_2(tmp_path, capsys):
    p = tmp_path / "ok.csv"
    p.write_text("\n".join([GOOD_HEADER, *_rows()]) + "\n")
    for extra in (["--plot", str(tmp_path / "fig8.gif")],
                  ["--save", str(tmp_path / "missing" / "fit.json")]):
        try:
            status = main(["fit", str(p), *extra])
        except SystemExit as exc:  # argparse's own errors
            status = exc.code
        err = capsys.readouterr().err
        assert status == 2 and err.count("\n") == 1 and "Traceback" not in err, extra


def test_good_minimal_file_fits(tmp_path):
    p = tmp_path / "ok.csv"
    p.write_text("\n".join([GOOD_HEADER, *_rows()]) + "\n")
    meas = read_measurements(p)
    assert isinstance(meas, Measurements) and meas.n == 12


def test_cli_fit_json_plot_and_map_uses_the_fit(tmp_path, capsys, paper_csv):
    fig = tmp_path / "fig8.png"
    saved = tmp_path / "fit.json"
    assert main(["fit", str(paper_csv), "--json", "--plot", str(fig), "--save",
                 str(saved)]) == 0
    out = json.loads(capsys.readouterr().out)
    k = np.array(out["fit"]["k"])
    lo, hi = np.array(out["fit"]["ci"]["low"]), np.array(out["fit"]["ci"]["high"])
    assert np.all((lo <= TRUE_K) & (TRUE_K <= hi))
    assert [r["trajectory"] for r in out["table1_um"]] == ["T1", "T2", "T3", "T4", "T5"]
    assert fig.stat().st_size > 10_000
    model = load_fitted_model(saved)
    assert np.allclose(np.array(model.k_mm)[0] * 1e-3, k)
    # the text report
    assert main(["fit", str(paper_csv), "--model", "friction", "--per-joint"]) == 0
    text = capsys.readouterr().out
    assert "model comparison" in text and "joint 3: k4" in text
    # a map with the fitted model equals a map with its k's
    outs = []
    for extra in (["--fit", str(saved)], ["--k", *(repr(float(v)) for v in k)]):
        d = tmp_path / extra[0].strip("-")
        assert main(["map", "--range", "-40", "40", "--step", "40", "--serial", "--no-plot",
                     "--samples", "51", "--out", str(d), *extra]) == 0
        outs.append(np.load(d / "accuracy_map.npz")["max_mm"])
    capsys.readouterr()
    assert np.allclose(outs[0], outs[1], rtol=1e-12)


def test_rates_need_enough_samples(tmp_path):
    p = tmp_path / "short.csv"
    p.write_text("\n".join([GOOD_HEADER, *_rows(5)]) + "\n")
    with pytest.raises(InputError, match="needs at least 7"):
        read_measurements(p)


def test_exact_motion_rates_used_by_simulation_are_joint_motion_rates():
    m = simulate_measurements(["T4"], samples=101, noise_um=0.0)
    ref = joint_motion(paper_trajectory("T4"), samples=101)
    assert np.array_equal(m.rhod, ref.rhod) and np.array_equal(m.rhodd, ref.rhodd)


@settings(max_examples=10, deadline=None)
@given(c=st.floats(0.1, 50.0), shift=st.floats(-1.0, 1.0))
def test_fit_is_equivariant(c, shift):
    """Scaling Δρ by c scales every k by c; adding a constant moves only k1."""
    m = simulate_measurements(["T4"], samples=201, noise_um=10.0, seed=9)
    base = fit_error_model(m, k_unit="mm")
    scaled = Measurements(m.t, m.rho, m.rhod, m.rhodd, c * m.drho + shift, m.run, m.runs)
    f = fit_error_model(scaled, k_unit="mm")
    expected = c * base.k + np.array([shift, 0.0, 0.0])
    assert np.allclose(f.k, expected, rtol=1e-7, atol=1e-9 * (1 + abs(shift)))
    assert np.allclose(f.se, c * base.se, rtol=1e-6)
    assert f.r2 == pytest.approx(base.r2, abs=1e-9)


def test_a_joint_at_rest_stops_a_per_joint_fit(tmp_path, capsys):
    """On T3 alone, ρ3 = sqrt(l² - x² - y²) never moves (ρ̇3 ~ 1e-15 mm/s of rounding): its
    k2, k3 cannot be fitted per joint, and the fit says so instead of returning noise; the
    shared fit and per-joint fits on data where every joint moves still work."""
    t3 = simulate_measurements(["T3"], samples=401, noise_um=1.0, seed=1)
    with pytest.raises(InputError, match=r"joint 3 does not move on these data \(RMS of rhod"):
        fit_error_model(t3, per_joint=True)
    shared = fit_error_model(t3)
    assert np.all(np.abs(shared.k - np.array([4e-5, 5e-7, 2.4e-7])) < 5 * shared.se)
    assert fit_error_model(t3, model="constant", per_joint=True).k.shape == (3, 1)
    both = simulate_measurements(["T3", "T5"], samples=401, noise_um=1.0, seed=1)
    assert np.all(np.isfinite(fit_error_model(both, per_joint=True).se))
    assert all(not r["per_joint"] or r["model"] == "constant"
               for r in compare_models(t3, models=["paper", "constant"]))
    path = tmp_path / "t3.csv"
    write_measurements(t3, path)
    assert main(["fit", str(path), "--per-joint"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "joint 3 does not move" in err and "Traceback" not in err


def test_data_where_nothing_moves_stop_a_rate_fit():
    """All rates zero (a machine at rest): the shared fit of a rate term stops with a message;
    the constant model still fits the offset."""
    m = simulate_measurements(["T3"], samples=101, noise_um=1.0, seed=2)
    still = Measurements(**{**m.__dict__, "rhod": np.zeros_like(m.rhod),
                            "rhodd": np.zeros_like(m.rhodd)})
    with pytest.raises(InputError, match="no joint moves on these data"):
        fit_error_model(still)
    assert fit_error_model(still, model="constant").k.shape == (1,)


@pytest.mark.parametrize("p", [0.6, 0.9, 0.975, 0.995])
def test_student_t_quantiles_against_closed_forms(p):
    # df = 1 (Cauchy) and df = 2 have closed-form quantiles
    from orthoglide_cas.errors.fitting import student_t_cdf, student_t_ppf

    assert student_t_ppf(p, 1) == pytest.approx(math.tan(math.pi * (p - 0.5)), rel=1e-10)
    assert student_t_ppf(p, 2) == pytest.approx((2 * p - 1) / math.sqrt(2 * p * (1 - p)),
                                                rel=1e-10)
    assert student_t_cdf(student_t_ppf(p, 7), 7) == pytest.approx(p, abs=1e-12)


def test_fit_and_read_refuse_bad_flags_and_paths():
    # issue 20: per_joint=array raised numpy's ValueError, per_joint=nan fitted (truthy);
    # a path of None / 3 raised os.stat's TypeError
    meas = simulate_measurements(["T1"], samples=41, noise_um=1, seed=0)
    for bad in (np.ones(3), math.nan, "yes"):
        with pytest.raises(InputError, match="per_joint must be True or False"):
            fit_error_model(meas, per_joint=bad)
    for bad in (None, 3, ["a.csv"]):
        with pytest.raises(InputError, match="path must be a file name"):
            read_measurements(bad)
