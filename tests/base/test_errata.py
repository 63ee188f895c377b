"""Each erratum claimed in docs/errata.md, checked against the derived mathematics."""

from __future__ import annotations

import numpy as np
import sympy as sp

from orthoglide_cas import kinematics as kin
from orthoglide_cas.mechanisms.orthoglide import RHO_SYMBOLS, X_SYMBOLS
from orthoglide_cas.mechanisms.orthoglide import symbolic as ex

r1, r2, r3 = RHO_SYMBOLS
x, y, z = X_SYMBOLS

# Eq. 2 exactly as printed (with 384400 = 4 l^2 for l = 310).
M = r1**2 * r2**2 + r1**2 * r3**2 + r2**2 * r3**2
N = (-r1**6 * r2**4 - r1**6 * r2**2 * r3**2 - r1**4 * r2**6 - 2 * r1**4 * r2**4 * r3**2
     - r1**4 * r2**2 * r3**4 - r1**2 * r2**6 * r3**2 - r1**2 * r2**4 * r3**4
     + 384400 * (r1**4 * r2**4 + r1**4 * r2**2 * r3**2 + r1**2 * r2**4 * r3**2))
EQ2_PRINTED = (
    (r1**4 * r2**2 + r1**4 * r3**2 - sp.sqrt(N) * r3) / (2 * r1 * M),
    (r1**4 * r2**2 + r2**4 * r3**2 - sp.sqrt(N) * r3) / (2 * r2 * M),
    (r1**4 * r3**2 + r2**4 * r3**2 - sp.sqrt(N) * r3) / (2 * r3 * M),
)
# Eq. 5 as printed.
EPS_PRINTED = (r1**4 * r2**2 + r1**4 * r3**2 + r1**2 * r2**4 + 2 * r1**2 * r2**2 * r3**2
               + r1**2 * r3**4 + r2**4 * r3**2 + r2**2 * r3**4
               - 16 * r1**2 * r2**2 - 16 * r1**2 * r3**2 - 16 * r2**2 * r3**2)

RHO = np.array([287.0, 305.5, 331.25])


def _at(expr, rho=RHO):
    return float(expr.subs(dict(zip(RHO_SYMBOLS, rho, strict=True))))


def test_eq2_radicand_N_is_correct():
    """N = rho1^2 rho2^2 E(rho): the printed N is right."""
    assert sp.expand(N - r1**2 * r2**2 * ex.dkp_radicand(310)) == 0


def test_eq2_x_line_is_right_and_y_z_lines_are_misprinted():
    X = kin.dkp(RHO)  # default assembly mode: the paper's -sqrt(N) branch
    printed = [_at(e) for e in EQ2_PRINTED]
    assert abs(printed[0] - X[0]) < 1e-9
    assert abs(printed[1] - X[1]) > 1.0 and abs(printed[2] - X[2]) > 1.0
    # the corrected lines: swap the exponents of the first terms
    y_fixed = (r1**2 * r2**4 + r2**4 * r3**2 - sp.sqrt(N) * r3) / (2 * r2 * M)
    z_fixed = (r1**2 * r3**4 + r2**2 * r3**4 - sp.sqrt(N) * r3) / (2 * r3 * M)
    assert abs(_at(y_fixed) - X[1]) < 1e-9 and abs(_at(z_fixed) - X[2]) < 1e-9


def test_det_a_printed_in_eq5_is_right():
    printed = -8 * r1 * r2 * r3 + 8 * r1 * r2 * z + 8 * r1 * r3 * y + 8 * r2 * r3 * x
    assert sp.expand(ex.jacobian_a().det() - printed) == 0


def test_eq5_epsilon_misprints_4_l_squared_as_16():
    """On a parallel singularity the true eps vanishes; the printed one does not."""
    # a singular pose: X = (a, a, a) with rho = 3a in mode +++ gives sum X_i/rho_i = 1
    a = sp.Integer(310) / sp.sqrt(6)
    rho_sing = [3 * a] * 3
    eps_true = -ex.dkp_radicand(310)
    subs = dict(zip(RHO_SYMBOLS, rho_sing, strict=True))
    assert sp.simplify(eps_true.subs(subs)) == 0
    assert sp.simplify(EPS_PRINTED.subs(subs)) != 0
    fixed = EPS_PRINTED.subs(16, 4 * 310**2)
    assert sp.expand(fixed - eps_true) == 0
    # with l = 2 the printed form is exactly right: the paper evaluated l^2 = 4
    assert sp.expand(EPS_PRINTED + ex.dkp_radicand(2)) == 0


def test_eq14_second_line_lost_rho2_ddot():
    """Eq. 14 line 2 reads k3 * rho2 (a dropped double dot): the model is k3 * rho2_ddot."""
    e2 = ex.joint_error_expressions()[1]
    assert ex.RHODD_SYMBOLS[1] in e2.free_symbols and RHO_SYMBOLS[1] not in e2.free_symbols


def test_symmetric_form_of_the_derived_dkp():
    X = kin.dkp(RHO)
    E = _at(ex.dkp_radicand(310))
    m = float(M.subs(dict(zip(RHO_SYMBOLS, RHO, strict=True))))
    for i in range(3):
        j, k = [n for n in range(3) if n != i]
        sym = (RHO[i] ** 4 * (RHO[j] ** 2 + RHO[k] ** 2) - np.prod(RHO) * np.sqrt(E)) / (
            2 * RHO[i] * m)
        assert abs(sym - X[i]) < 1e-9
