"""Benchmark of the 3-RPR's generated C (``export --robot 3rpr``) against the library.

One run measures, on the same machine and in the same process, per function and ``n``
samples (interface poses near the home, rates up to 100 mm/s, 1 rad/s and 1000 mm/s², 10
rad/s²):

* the generated C batch function (``params="fixed"``, compiled by ``codegen.compile_c`` with
  its default ``cc -std=c99 -O3 -fno-math-errno``; no ``-ffast-math``), called through ctypes
  on numpy arrays -- the interface pose ``(x, y, phi)`` in, ``c = cos(phi)``, ``s = sin(phi)``
  computed once per sample;
* the library's numpy path for the same outputs: ``angles.to_pose`` (the cos and sin),
  ``solvers.ikp`` (the 3-RPR's registered closed form), ``RPR3.joint_velocities``,
  ``RPR3.joint_accelerations``, ``RPR3.dx_drho`` and ``angles.interface_jacobian``, Eq. 15 as
  ``errors.project_rss`` of the interface rows;
* an ablation of the schedule of the C batch loops: ``c = cos(phi)``, ``s = sin(phi)`` in a
  phase loop of their own and stored for the later loops (as generated), against computed
  again in every phase loop that uses them (a one-operation value is, by
  ``codegen._schedule.REMATERIALISE``, when nothing marks a call as costly).

Medians of several repetitions; the table goes to stdout (ratios = library / C).

Run: ``python3 benchmarks/bench_codegen_rpr3.py [--samples 10000 100000]``
"""

from __future__ import annotations

import argparse
import platform
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import _common  # noqa: E402

from orthoglide_cas import codegen as cg  # noqa: E402
from orthoglide_cas.codegen import _schedule  # noqa: E402
from orthoglide_cas.errors import PAPER_MODEL, project_rss  # noqa: E402
from orthoglide_cas.kinematics import solvers  # noqa: E402
from orthoglide_cas.mechanism import angles  # noqa: E402
from orthoglide_cas.mechanisms import RPR3  # noqa: E402

FUNCTIONS = ("ikp", "joint_velocities", "joint_accelerations", "dx_drho", "projection")


def samples(n: int, seed: int = 14):
    """Interface poses within 1 mm and 0.1 rad of the home, and rates."""
    rng = np.random.default_rng(seed)
    home = angles.from_pose(RPR3, [float(v) for v in RPR3.home_pose])
    XI = home[:, None] + np.array([1.0, 1.0, 0.1])[:, None] * rng.uniform(-1, 1, (3, n))
    XdI = np.array([100.0, 100.0, 1.0])[:, None] * rng.uniform(-1, 1, (3, n))
    XddI = np.array([1000.0, 1000.0, 10.0])[:, None] * rng.uniform(-1, 1, (3, n))
    return XI, XdI, XddI


def pose_rates(X, XdI, XddI):
    """The pose rates ``(x, y, c, s)`` of interface rates."""
    c, s = X[2], X[3]
    w, a = XdI[2], XddI[2]
    Xd = np.array([XdI[0], XdI[1], -s * w, c * w])
    Xdd = np.array([XddI[0], XddI[1], -c * w * w - s * a, -s * w * w + c * a])
    return Xd, Xdd


def library(name: str, XI, XdI, XddI, rho, rhod):
    """The library's outputs of one function (a fresh computation, as a caller would)."""
    X = angles.to_pose(RPR3, XI)
    if name == "ikp":
        return solvers.ikp(RPR3, X)
    Xd, Xdd = pose_rates(X, XdI, XddI)
    if name == "joint_velocities":
        return RPR3.joint_velocities(X, rho, Xd)
    if name == "joint_accelerations":
        return RPR3.joint_accelerations(X, rho, Xd, rhod, Xdd)
    if name == "dx_drho":
        return angles.interface_jacobian(RPR3, X, RPR3.dx_drho(X, rho))
    vel = RPR3.joint_velocities(X, rho, Xd)
    acc = RPR3.joint_accelerations(X, rho, Xd, vel, Xdd)
    jac = angles.interface_jacobian(RPR3, X, RPR3.dx_drho(X, rho))
    return project_rss(jac, PAPER_MODEL(vel, acc))


def c_inputs(name: str, XI, XdI, XddI, rho, rhod):
    return {"ikp": (*XI,), "joint_velocities": (*XI, *rho, *XdI),
            "joint_accelerations": (*XI, *rho, *XdI, *rhod, *XddI),
            "dx_drho": (*XI, *rho), "projection": (*XI, *rho, *XdI, *XddI)}[name]


def compiled(rematerialise_trig: bool = False):
    """The compiled library; with ``rematerialise_trig``, the schedule before the cos/sin
    phase (the ablation)."""
    if not rematerialise_trig:
        return cg.compile_c(FUNCTIONS, robot=RPR3, params="fixed")
    saved = _schedule._costly
    _schedule._costly = lambda step: step.kind in _schedule._COSTLY
    try:
        return cg.compile_c(FUNCTIONS, robot=RPR3, params="fixed")
    finally:
        _schedule._costly = saved


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, nargs="+", default=[10_000, 100_000])
    parser.add_argument("--repeat", type=int, default=7)
    args = parser.parse_args(argv)
    if cg.c_compiler() is None:
        print("no C compiler: nothing to measure")
        return 1
    lib, ablation = compiled(), compiled(rematerialise_trig=True)
    print(f"3-RPR generated C vs the library -- {platform.processor() or platform.machine()}, "
          f"Python {platform.python_version()}, numpy {np.__version__}; medians of "
          f"{args.repeat}; ns per sample")
    print()
    print("| function | n | C batch | C, cos/sin recomputed per loop | library (numpy) "
          "| library / C | max rel. diff |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    for n in args.samples:
        XI, XdI, XddI = samples(n)
        X = angles.to_pose(RPR3, XI)
        rho = solvers.ikp(RPR3, X)
        Xd, _ = pose_rates(X, XdI, XddI)
        rhod = RPR3.joint_velocities(X, rho, Xd)
        for name in FUNCTIONS:
            ins = c_inputs(name, XI, XdI, XddI, rho, rhod)
            t_c, out = _common.timed(lambda name=name, ins=ins: lib.functions[name](*ins),
                                     args.repeat)
            t_a = _common.median_time(
                lambda name=name, ins=ins: ablation.functions[name](*ins), args.repeat)
            data = (XI, XdI, XddI, rho, rhod)
            t_l, ref = _common.timed(lambda name=name, data=data: library(name, *data),
                                     max(3, args.repeat // 2))
            *got, status = out
            got = np.array(got).reshape(np.shape(ref))
            diff = float(np.max(np.abs(got - ref)) / np.max(np.abs(ref)))
            assert status == 0, (name, status)
            print(f"| {name} | {n} | {1e9 * t_c / n:.1f} | {1e9 * t_a / n:.1f} | "
                  f"{1e9 * t_l / n:.0f} | {t_l / t_c:.0f} | {diff:.1e} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
