"""Error model and projection: Table 2, the worst-case bound, first order vs exact."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from orthoglide_cas import kinematics as kin
from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.base.paper import TABLE2, table2_tolerance
from orthoglide_cas.errors import (
    PAPER_MODEL,
    ErrorModel,
    exact_errors,
    joint_errors,
    project_linear,
    project_rss,
    project_worst_case,
    trajectory_errors,
)
from orthoglide_cas.path.trajectory import Circle, joint_motion, paper_trajectory
from orthoglide_cas.report import table2_rows


@pytest.fixture(scope="module")
def rows():
    return table2_rows()


@pytest.mark.parametrize("name", list(TABLE2))
@pytest.mark.parametrize("axis", "xyz")
def test_table2_reproduced_within_the_papers_rounding(rows, name, axis):
    row = next(r for r in rows if r["trajectory"] == name and r["axis"] == axis)
    pmax, pmean = TABLE2[name][axis]
    assert abs(row["max_mm"] - float(pmax)) <= table2_tolerance(pmax)
    assert abs(row["mean_mm"] - float(pmean)) <= table2_tolerance(pmean)


def test_table2_converged_at_default_samples(rows):
    fine = table2_rows(samples=8001)
    for a, b in zip(rows, fine, strict=True):
        assert abs(a["max_mm"] - b["max_mm"]) < 1e-4
        assert abs(a["mean_mm"] - b["mean_mm"]) < 1e-5


def test_paper_conclusion_t5_worst_t3_best(rows):
    worst = {n: max(r["max_mm"] for r in rows if r["trajectory"] == n) for n in TABLE2}
    assert max(worst, key=worst.get) == "T5"
    assert min(worst, key=worst.get) == "T3"


def test_eq15_matches_symbolic_projection():
    from orthoglide_cas.mechanisms.orthoglide import RHO_SYMBOLS, X_SYMBOLS
    from orthoglide_cas.mechanisms.orthoglide import symbolic as ex

    m = joint_motion(paper_trajectory("T1"), samples=5)
    i = 2
    subs = {**dict(zip(X_SYMBOLS, m.X[:, i], strict=True)),
            **dict(zip(RHO_SYMBOLS, m.rho[:, i], strict=True)),
            **dict(zip(ex.RHOD_SYMBOLS, m.rhod[:, i], strict=True)),
            **dict(zip(ex.RHODD_SYMBOLS, m.rhodd[:, i], strict=True))}
    sym = [float(e.subs(subs)) for e in ex.projection_expressions(310, PAPER_MODEL.k)]
    num = project_rss(kin.dx_drho(m.X, m.rho), joint_errors(m))[:, i]
    np.testing.assert_allclose(num, sym, rtol=1e-12)


vec = st.tuples(*[st.floats(-1e3, 1e3)] * 3).map(np.array)
mat = st.tuples(*[st.floats(-10, 10)] * 9).map(lambda v: np.array(v).reshape(3, 3))


@settings(max_examples=200, deadline=None)
@given(mat, vec)
def test_rss_between_linear_and_worst_case(J, e):
    rss, worst, lin = project_rss(J, e), project_worst_case(J, e), project_linear(J, e)
    assert np.all(rss <= worst * (1 + 1e-12) + 1e-12)
    assert np.all(worst <= np.sqrt(3) * rss * (1 + 1e-12) + 1e-12)  # Cauchy-Schwarz
    assert np.all(np.abs(lin) <= worst * (1 + 1e-12) + 1e-12)


def test_exact_error_agrees_with_first_order_to_second_order():
    m = joint_motion(paper_trajectory("T5"), samples=101)
    J = kin.dx_drho(m.X, m.rho)
    e = joint_errors(m)
    gaps = []
    for scale in (1e3, 5e2):
        lin = scale * project_linear(J, e)
        gaps.append(np.max(np.abs(exact_errors(m, scale=scale) - lin)))
    ratio = gaps[0] / gaps[1]
    assert 3.5 < ratio < 4.5  # halving the error quarters the nonlinear remainder
    assert gaps[0] < 0.05 * np.max(np.abs(1e3 * project_linear(J, e)))


def test_k_scaling_is_linear():
    m = joint_motion(Circle((10, 20, -30)), samples=201)
    a = trajectory_errors(m, ErrorModel(1e-5, 2e-7, 1e-7))
    b = trajectory_errors(m, ErrorModel(2e-5, 4e-7, 2e-7))
    np.testing.assert_allclose(np.array(b.max_mm), 2 * np.array(a.max_mm), rtol=1e-12)


def test_error_model_rejects_non_numbers():
    with pytest.raises(InputError):
        ErrorModel("a", 0, 0)
    with pytest.raises(InputError):
        ErrorModel(float("nan"), 0, 0)


# ------------------------------------------------------------------ issue 20: bad values

def test_error_model_call_checks_its_rates():
    with pytest.raises(InputError, match="rhod"):
        PAPER_MODEL(None, [1.0, 2.0, 3.0])
    with pytest.raises(InputError, match="rhodd contains a non-finite"):
        PAPER_MODEL([1.0, 2.0, 3.0], [np.nan, 0.0, 0.0])
    with pytest.raises(InputError, match="rhod and rhodd must have the same shape"):
        PAPER_MODEL(np.zeros(3), np.zeros((3, 2, 2)))
    with pytest.raises(InputError, match="overflow"):
        ErrorModel(1e300, 1e300, 1e300)([1e300] * 3, [1e300] * 3)


def test_project_rss_does_not_overflow_where_the_result_is_a_float():
    # jac e ~ 1e160: the squares overflow, the root-sum-square does not; numpy reference
    jac = np.array([[3e80, 4e80], [1.0, 0.0]])
    e = np.array([1e80, 1e80])
    got = project_rss(jac, e)
    assert got[0] == pytest.approx(5e160, rel=1e-15) and got[1] == pytest.approx(1e80)
    small = np.array([[3.0, 4.0], [1.0, 0.0]]), np.array([1.0, 1.0])
    assert np.allclose(project_rss(*small), np.sqrt((small[0] ** 2) @ (small[1] ** 2)))
    with pytest.raises(InputError, match="e contains a non-finite"):
        project_rss(np.eye(2), [np.nan, 0.0])


def test_exact_errors_refuses_a_non_motion():
    with pytest.raises(InputError, match="motion must be a JointMotion"):
        exact_errors("T3")
