"""The C target's schedule: batch inversion, phase loops, checks deferred to the outputs.

Each rewrite must leave the mathematics unchanged: the batch inversion is exact (checked at
50 digits against the unscheduled program), the phase loops run every step once with every
value they read stored by an earlier loop (checked by running the phases in Python), and the
batch status with deferred checks equals the OR of the per-sample codes, blocks and partial
blocks included (checked on the compiled C).
"""

from __future__ import annotations

import re

import mpmath
import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from orthoglide_cas import codegen as cg
from orthoglide_cas.codegen import checks_show_in_outputs, hoist_by_level, levels, phases

NAMES = cg.FUNCTION_NAMES
HAVE_CC = cg.c_compiler() is not None
needs_cc = pytest.mark.skipif(not HAVE_CC, reason="no C compiler (cc) on this machine")
BLOCK = int(re.search(r"#define ORTHOGLIDE_BLOCK (\d+)",
                      cg.generate("c", ["ikp"])["orthoglide.h"]).group(1))


def inputs_at(prog, rng):
    """A regular sample for ``prog``: X in the workspace (or its joints), moderate rates."""
    spec = prog.spec
    X = rng.uniform(-120.0, 120.0, 3)
    rho = X + np.sqrt(310.0**2 - (np.sum(X**2) - X**2))
    values = {}
    for sym in spec.inputs:
        name = sym.name
        base = {"x": X[0], "y": X[1], "z": X[2], "rho1": rho[0], "rho2": rho[1], "rho3": rho[2]}
        values[sym] = base.get(name, rng.uniform(-500.0, 500.0))
    values.update({p: {"l": 310.0, "k1": 4e-5, "k2": 5e-7, "k3": 2.4e-7}[p.name]
                   for p in spec.params})
    return values


def _zero_if_below(d, tol):
    return 0 * d if abs(d) < tol else d


def evaluate(prog, values, steps=None, number=float):
    """Run a program's steps in order on ``values`` (sympy evaluation of each right side),
    after its constants (the near-singular thresholds)."""
    env = {k: number(v) for k, v in values.items()}
    for sym, e in prog.constants:
        env[sym] = number(sp.lambdify(sorted(e.free_symbols, key=str), e, "math")(
            *(env[s] for s in sorted(e.free_symbols, key=str))))
    for step in steps if steps is not None else prog.steps:
        f = sp.lambdify(sorted(step.expr.free_symbols, key=lambda s: s.name), step.expr,
                        modules=[{"ZeroIfBelow": _zero_if_below,
                                  "ZeroIfBelowRoot": _zero_if_below},
                                 "mpmath" if number is not float else "math"])
        env[step.symbol] = f(*(env[s] for s in sorted(step.expr.free_symbols,
                                                      key=lambda s: s.name)))
    return env


def c_program(prog):
    """The program the C target evaluates."""
    return hoist_by_level(cg.batch_reciprocals(prog))


@pytest.mark.parametrize("name", NAMES)
@pytest.mark.parametrize("params", ["fixed", "args"])
def test_batch_inversion_and_hoisting_are_exact(name, params):
    """The C program (merged reciprocals, reassociated sums and products) gives the lowered
    program's outputs to 50 digits."""
    prog = cg.program(name, params)
    merged = c_program(prog)
    rng = np.random.default_rng(7)
    mpmath.mp.dps = 60
    try:
        for _ in range(3):
            values = inputs_at(prog, rng)
            a = evaluate(prog, values, number=mpmath.mpf)
            b = evaluate(merged, values, number=mpmath.mpf)
            for e1, e2 in zip(prog.outputs, merged.outputs, strict=True):
                v1 = sp.lambdify(sorted(e1.free_symbols, key=str), e1, "mpmath")(
                    *(a[s] for s in sorted(e1.free_symbols, key=str)))
                v2 = sp.lambdify(sorted(e2.free_symbols, key=str), e2, "mpmath")(
                    *(b[s] for s in sorted(e2.free_symbols, key=str)))
                assert abs(v1 - v2) <= mpmath.mpf(10) ** -50 * max(1, abs(v1))
    finally:
        mpmath.mp.dps = 15


def test_batch_inversion_counts():
    """Eq. 15 from X: the three leg roots and det A at one level -> one division; from the
    joints the DKP's M and det A are at different levels and stay two."""
    merged = cg.batch_reciprocals(cg.program("projection", "fixed"))
    assert cg.operation_counts(merged)["div"] == 1
    lv = levels(merged)
    assert sorted({lv[s.symbol] for s in merged.steps if s.kind == "reciprocal"}) == [2]
    joints = cg.batch_reciprocals(cg.program("projection_joints", "fixed"))
    assert cg.operation_counts(joints)["div"] == 2
    # the checks are untouched: every denominator is still tested
    assert merged.checks == cg.program("projection", "fixed").checks


@pytest.mark.parametrize("name", NAMES)
@pytest.mark.parametrize("params", ["fixed", "args"])
def test_phases_run_every_step_once_in_a_valid_order(name, params):
    """Running the phases with only their own steps, loads and the inputs reproduces the
    straight program bit for bit; every load was stored by an earlier phase."""
    prog = c_program(cg.program(name, params))
    split = phases(prog)
    inputs = set(prog.spec.inputs) | set(prog.spec.params)
    placed = [s.symbol for ph in split for s in ph.steps if s.symbol not in ph.loads]
    again = [s for s in placed if placed.count(s) > 1]
    assert set(placed) == {s.symbol for s in prog.steps}
    by_symbol = {s.symbol: s for s in prog.steps}
    assert all(by_symbol[s].expr.free_symbols <= inputs for s in again)  # recomputed: inputs only
    assert sorted(i for ph in split for i in ph.outputs) == list(range(len(prog.outputs)))
    assert sorted((c for ph in split for c in ph.checks), key=str) == sorted(prog.checks, key=str)
    values = inputs_at(prog, np.random.default_rng(3))
    straight = evaluate(prog, values)
    stored: dict = {}
    outputs = {}
    for ph in split:
        assert all(sym in stored for sym in ph.loads), ph
        env = evaluate(prog, {**values, **{s: stored[s] for s in ph.loads}}, ph.steps)
        for i in ph.outputs:
            e = prog.outputs[i]
            args = sorted(e.free_symbols, key=str)
            outputs[i] = sp.lambdify(args, e, "math")(*(env[s] for s in args))
        for sym in ph.stores:
            stored[sym] = env[sym]
    for i, e in enumerate(prog.outputs):
        args = sorted(e.free_symbols, key=str)
        assert outputs[i] == sp.lambdify(args, e, "math")(*(straight[s] for s in args))


def test_projection_is_cut_at_its_roots_and_division():
    """Eq. 15: the IKP roots end the first loop, the one division the second, the Eq. 15 roots
    the last; long chains in between are cut too."""
    split = phases(c_program(cg.program("projection", "fixed")))
    kinds = [[s.kind for s in ph.steps if s.kind in ("sqrt", "reciprocal")] for ph in split]
    assert kinds[0] == ["sqrt"] * 3 and kinds[1] == ["reciprocal"] and kinds[-1] == ["sqrt"] * 3
    assert len(split) >= 4 and split[-1].outputs == [0, 1, 2]


def test_checks_show_in_outputs():
    """True where no denominator depends on a reciprocal; the DKP route of projection_joints
    divides by det A of a point computed with 1/M, so its loops keep their checks."""
    for name in NAMES:
        prog = c_program(cg.program(name, "fixed"))
        assert checks_show_in_outputs(prog) == (name != "projection_joints")


def test_hoisting_moves_work_to_lower_levels():
    """Every hoisted group is of a lower level than the sum or product it came from, and the
    Eq. 15 rates' input-only terms are summed at level 0."""
    prog = cg.batch_reciprocals(cg.program("projection", "fixed"))
    hoisted = hoist_by_level(prog)
    lv = levels(hoisted)
    groups = [s for s in hoisted.steps if s.symbol.name.startswith("g")]
    assert groups and cg.operation_counts(hoisted) == cg.operation_counts(prog)
    for g in groups:
        users = [s for s in hoisted.steps if g.symbol in s.expr.free_symbols]
        assert users and all(lv[u.symbol] > lv[g.symbol] for u in users)
    assert sum(lv[g.symbol] == 0 for g in groups) >= 3


# ------------------------------------------------------------------------------------------
# The compiled batch functions: status and outputs against the scalar entry point


@pytest.fixture(scope="module")
def lib():
    if not HAVE_CC:
        pytest.skip("no C compiler (cc) on this machine")
    return cg.compile_c(["ikp", "joint_velocities", "projection", "projection_joints"],
                        params="fixed")


def same(a, b):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return bool(np.all((a == b) | (np.isnan(a) & np.isnan(b))))


def check_against_scalar(fn, ins):
    *outs, status = fn(*ins)
    codes = 0
    for j in range(ins.shape[1]):
        *one, code = fn.scalar(*ins[:, j])
        codes |= code
        assert same([o[j] for o in outs], one), j
    assert status == codes
    return status


@needs_cc
def test_deferred_checks_across_blocks(lib):
    """One sample outside the workspace in the third block and a serial singularity in the
    final partial block: the batch ORs exactly their codes, every other output is the scalar
    one (bit for bit), and a batch of regular samples returns 0."""
    rng = np.random.default_rng(11)
    n = 3 * BLOCK + 5
    X = rng.uniform(-100.0, 100.0, (3, n))
    rates = rng.uniform(-500.0, 500.0, (6, n))
    ins = np.vstack([X, rates])
    assert check_against_scalar(lib.projection, ins) == 0
    ins[1:3, 2 * BLOCK + 7] = 300.0  # y^2 + z^2 > l^2
    assert check_against_scalar(lib.projection, ins) == cg.STATUS_OUTSIDE_WORKSPACE
    ins[0:3, n - 2] = (0.0, 310.0, 0.0)  # rho1 = x: leg 1 orthogonal to its axis
    both = cg.STATUS_OUTSIDE_WORKSPACE | cg.STATUS_SINGULAR
    assert check_against_scalar(lib.projection, ins) == both
    assert check_against_scalar(lib.joint_velocities, ins[:6]) == both
    assert check_against_scalar(lib.ikp, ins[:3]) == cg.STATUS_OUTSIDE_WORKSPACE
    assert check_against_scalar(lib.projection, ins[:, :0]) == 0  # n = 0


@needs_cc
@settings(max_examples=40, deadline=None)
@given(st.integers(1, 3 * BLOCK), st.integers(0, 2**32 - 1), st.floats(0.0, 0.3))
def test_batch_status_is_the_or_of_the_samples(lib, n, seed, bad_fraction):
    """Random batches of any length with a fraction of samples outside the workspace (X up to
    400 mm): the batch outputs and status agree with the scalar calls, for the function with
    deferred checks (projection) and the one with checks in its loops (projection_joints)."""
    rng = np.random.default_rng(seed)
    X = rng.uniform(-120.0, 120.0, (3, n))
    far = rng.random(n) < bad_fraction
    X[:, far] = rng.uniform(-400.0, 400.0, (3, int(far.sum())))
    ins = np.vstack([X, rng.uniform(-500.0, 500.0, (6, n))])
    status = check_against_scalar(lib.projection, ins)
    radicands = 310.0**2 - (np.sum(X**2, axis=0) - X**2)  # of the three leg roots
    assert bool(status & cg.STATUS_OUTSIDE_WORKSPACE) == bool(np.any(radicands < 0))
    joints = ins.copy()
    joints[:3] = X + 150.0  # joint values, some without a real assembly
    check_against_scalar(lib.projection_joints, joints)


@needs_cc
def test_other_block_sizes_give_the_same_bits(lib):
    """-DORTHOGLIDE_BLOCK=7: the same outputs and status as the default block, bit for bit."""
    small = cg.compile_c(["projection"], params="fixed",
                         cflags=(*cg.DEFAULT_CFLAGS, "-DORTHOGLIDE_BLOCK=7"))
    rng = np.random.default_rng(5)
    ins = np.vstack([rng.uniform(-250.0, 250.0, (3, 100)), rng.uniform(-500, 500, (6, 100))])
    *a, sa = lib.projection(*ins)
    *b, sb = small.projection(*ins)
    assert sa == sb != 0 and same(a, b)


@pytest.fixture(scope="module")
def lib_all():
    if not HAVE_CC:
        pytest.skip("no C compiler (cc) on this machine")
    return cg.compile_c(params="fixed")


#: Values no robot sees: NaN, infinities, huge and denormal magnitudes.
POOL = np.array([np.nan, np.inf, -np.inf, 1e300, -1e300, 1e154, 5e-324, 0.0])


@needs_cc
@settings(max_examples=60, deadline=None)
@given(st.sampled_from(NAMES), st.integers(1, 2 * BLOCK + 3), st.integers(0, 2**32 - 1),
       st.floats(0.0, 0.2))
def test_batch_codes_and_bits_with_adversarial_samples(lib_all, name, n, seed, fraction):
    """Batches of regular samples with a fraction replaced by NaN, infinities and huge values,
    and one sample at the parallel singularity X = (l/sqrt(6)) (1, 1, 1): the batch returns
    the OR of the scalar codes and writes the scalar outputs bit for bit, for the deferred
    checks (the loops test only the outputs) and the in-loop ones (projection_joints)."""
    fn = getattr(lib_all, name)
    prog = cg.program(name, "fixed")
    rng = np.random.default_rng(seed)
    ins = np.array([[inputs_at(prog, rng)[s] for s in prog.spec.inputs] for _ in range(n)]).T
    bad = rng.random(ins.shape) < fraction
    ins[bad] = rng.choice(POOL, int(bad.sum()))
    if name in ("dx_drho", "projection", "joint_velocities", "joint_accelerations"):
        ins[:3, rng.integers(n)] = 310.0 / np.sqrt(6.0)
    status = check_against_scalar(fn, ins)
    if not np.isfinite(ins).all():
        assert status & cg.STATUS_INVALID_INPUT
