"""Subcommands of the design tools: ``fit``, ``map``, ``place`` (registered by :mod:`.cli`)."""

from __future__ import annotations

import argparse
import contextlib
import sys
from pathlib import Path

from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.base.limits import MAX_CENTRES
from orthoglide_cas.cli._common import (
    count_in,
    dump_json,
    number,
    sample_count,
    working_mode,
)
from orthoglide_cas.cli._mechanism import common_unit
from orthoglide_cas.cli.robot import CoordsFormatter, add_robot_arguments, select

K_HELP = ("error-model constants k1 k2 k3 (default Eq. 13: 4e-5 5e-7 2.4e-7; paper convention: "
          "delta rho in m from rates in mm/s, mm/s^2)")


def _command(args) -> dict:
    """The command line and the parsed options, for provenance sidecars."""
    # --robot/--param only when given: the Orthoglide's provenance as before they existed
    options = {k: v for k, v in vars(args).items()
               if k != "func" and not (k in ("robot", "param") and not v)}
    return {"argv": ["orthoglide-cas", *sys.argv[1:]], "options": options}


def _figure_file(text: str) -> str:
    if Path(text).suffix.lower() not in (".png", ".svg", ".pdf"):
        raise argparse.ArgumentTypeError(f"a figure file ends in .png, .svg or .pdf, got {text!r}")
    return text


@contextlib.contextmanager
def _writing(what):
    """An output that cannot be written is one line and exit status 2, not a traceback."""
    try:
        yield
    except OSError as exc:
        name = exc.filename or what
        raise InputError(f"cannot write {name}: {exc.strerror or exc}") from None


# --------------------------------------------------------------------------- fit

def _cmd_fit(args) -> int:
    from orthoglide_cas.errors.fitting import (
        compare_models,
        data_statistics,
        fit_error_model,
        read_measurements,
    )

    t = _robot(args)
    meas = read_measurements(args.data, units=args.units, window=args.window,
                             degree=args.degree, mode=args.mode, robot=t.mech)
    fit = fit_error_model(meas, args.model, per_joint=args.per_joint, k_unit=args.k_unit,
                          level=args.level)
    comparison = compare_models(meas)
    stats = data_statistics(meas)
    report = {"data": {"file": str(args.data), "rows": meas.n, "trajectories": meas.runs,
                       **meas.source},
              "table1_um": stats, "fit": fit.as_dict(), "comparison": comparison,
              "command": _command(args)}
    files = []
    if args.plot:
        from orthoglide_cas.plotting.design import plot_fit

        with _writing(args.plot):
            plot_fit(meas, fit, args.plot)
        files.append(str(args.plot))
    if args.save:
        with _writing(args.save):
            Path(args.save).write_text(dump_json(report))
        files.append(str(args.save))
    report["files"] = files
    if args.json:
        print(dump_json(report))
        return 0
    runs = ", ".join(r or "-" for r in meas.runs)
    print(f"{args.data}: {meas.n} samples, trajectories: {runs}")
    print(f"joints from {meas.source['rho']}; rates by {meas.source['rates']}")
    if title := t.view.title(t.mech):
        print(f"robot {title}: joints {', '.join(meas.joints)}")
    print("Table 1 of the data (um): min / max / mean |drho|")
    errors = [f"d{j}" for j in meas.joints]
    for row in stats:
        cells = "  ".join(f"{row[d]['min_um']:8.1f} {row[d]['max_um']:8.1f} "
                          f"{row[d]['mean_abs_um']:7.1f}" for d in errors)
        print(f"  {row['trajectory'] or '-':>10}  {cells}")
    count = len(meas.joints)
    kind = "per joint" if fit.per_joint else (
        "shared by the three joints" if count == 3 else f"shared by the {count} joints")
    print(f"model {fit.model!r} ({kind}): drho = " + " + ".join(
        f"k{j + 1}*{t}" if t != "1" else f"k{j + 1}" for j, t in enumerate(fit.terms)))
    print(f"constants give drho in {fit.k_unit} from rates in mm/s, mm/s^2"
          + (" (the paper's Eq. 13 convention)" if fit.k_unit == "m" else ""))
    rows = [fit.k] if not fit.per_joint else list(fit.k)
    for r, krow in enumerate(rows):
        label = "" if not fit.per_joint else f"joint {r + 1}: "
        for j in range(len(fit.terms)):
            se = fit.se[j] if not fit.per_joint else fit.se[r][j]
            lo = fit.ci_low[j] if not fit.per_joint else fit.ci_low[r][j]
            hi = fit.ci_high[j] if not fit.per_joint else fit.ci_high[r][j]
            print(f"  {label}k{j + 1} = {krow[j]: .6e} +/- {se:.2e}   "
                  f"{100 * fit.level:g}% CI [{lo: .6e}, {hi: .6e}]")
    print(f"R^2 = {fit.r2:.6f}, adjusted {fit.adj_r2:.6f}, residual sigma = "
          f"{fit.sigma_mm * 1e3:.3f} um, n = {fit.n_obs}, AIC = {fit.aic:.1f}, "
          f"BIC = {fit.bic:.1f}")
    for j in fit.joints:
        print(f"  joint {j['joint']}: R^2 {j['r2']:.5f}, rms {j['rms_um']:.2f} um, "
              f"max |res| {j['max_abs_um']:.2f} um, Durbin-Watson {j['durbin_watson']:.3f}")
    print("model comparison (lowest BIC first):")
    for r in comparison:
        pj = "per joint" if r["per_joint"] else "shared"
        print(f"  {r['model']:>9} {pj:>9}  params {r['params']:2d}  sigma "
              f"{r['sigma_um']:9.3f} um  dAIC {r['delta_aic']:10.1f}  dBIC {r['delta_bic']:10.1f}")
    for f in files:
        print(f"wrote {f}")
    return 0


# --------------------------------------------------------------------------- backends

@contextlib.contextmanager
def _client(args):
    """None for the serial path, else a Dask client (scheduler address or local cluster)."""
    from orthoglide_cas.maps import distributed as dist

    if args.serial:
        yield None
        return
    if args.scheduler is None and not dist.available():
        print("note: dask.distributed is not installed; running serially "
              "(pip install 'orthoglide-cas[distributed]')", file=sys.stderr)
        yield None
        return
    with dist.dask_client(args.scheduler, args.workers, processes=not args.threads,
                          timeout=args.scheduler_timeout) as client:
        yield client


def _timeout(text: str) -> float:
    value = number(text)
    if not 0 < value <= 3600:
        raise argparse.ArgumentTypeError(f"timeout must be in (0, 3600] s, got {text!r}")
    return value


def _add_backend(p) -> None:
    g = p.add_argument_group("execution (Dask; default: a local cluster using every core)")
    g.add_argument("--scheduler", metavar="ADDRESS", default=None,
                   help="run on an existing Dask scheduler, e.g. tcp://10.0.0.5:8786")
    g.add_argument("--scheduler-timeout", type=_timeout, default=10.0, metavar="S",
                   help="seconds to wait for the scheduler (default 10, at most 3600)")
    g.add_argument("--workers", type=count_in(1, 1024, "workers"), default=None,
                   help="workers of the local cluster (default: every core)")
    g.add_argument("--threads", action="store_true",
                   help="local workers as threads of this process instead of processes")
    g.add_argument("--serial", action="store_true", help="no Dask: plain numpy in this process")


def _add_path(p) -> None:
    p.add_argument("--radius", type=number, default=40.0, help="circle radius, mm (default 40)")
    p.add_argument("--duration", type=number, default=1.0, help="s (default 1)")
    p.add_argument("--circle-plane", default="xy", metavar="{xy,yz,zx}",
                   help="plane of the circle (default xy); with --robot, two pose variables, "
                   "'xy' or 'x,y'")
    p.add_argument("--k", nargs=3, type=number, default=None, metavar=("K1", "K2", "K3"),
                   help=K_HELP)
    p.add_argument("--fit", default=None, metavar="FIT.json",
                   help="use a model fitted by 'fit --save FIT.json' instead of --k")
    p.add_argument("--samples", type=sample_count, default=None,
                   help="samples per circle (default 401: max within 4e-4 mm of converged)")
    p.add_argument("--mode", type=working_mode, default=None,
                   help="working mode (default +++; with --robot one sign per joint, default "
                   "the mechanism's home mode)")
    add_robot_arguments(p)


def _circle_plane(args, t):
    """``--circle-plane`` as the library takes it: xy, yz or zx for the Orthoglide, pose
    indices for a mechanism (:attr:`orthoglide_cas.cli._routes.View.circle_plane`)."""
    return t.view.circle_plane(t.mech, args.circle_plane, "--circle-plane")


def _robot(args):
    """The ``--robot`` selection (:func:`~orthoglide_cas.cli.robot.select`), its default
    working mode recorded in ``args`` for the provenance."""
    from orthoglide_cas.errors.modes import mode_label

    t = select(args)
    if args.mode is None:
        args.mode = mode_label(None, t.mech)  # the robot's default: +++ or the home's
    return t


def _model(args):
    from orthoglide_cas.errors import PAPER_MODEL, ErrorModel

    if args.fit is not None and args.k is not None:
        raise InputError("give either --k or --fit, not both")
    if args.fit is not None:
        from orthoglide_cas.errors.fitting import load_fitted_model

        return load_fitted_model(args.fit)
    return ErrorModel(*args.k) if args.k is not None else PAPER_MODEL


# --------------------------------------------------------------------------- map

def _map_grid(args, mech):
    """The grid of ``--plane/--range`` or ``--box``, in the robot's pose variables: by
    default the plane z=0 of a pose with a z (recorded in ``args`` for the provenance), or
    the whole pose plane of a 2-D pose."""
    from orthoglide_cas.maps.accuracy_map import box_grid, plane_grid, pose_names

    pose = pose_names(mech)
    if args.plane is None and len(pose) != 2 and "z" in pose:
        args.plane = "z=0"  # the default plane, recorded
    if args.box is not None:
        return box_grid(args.box, args.step, pose=mech)
    if args.plane is not None:
        return plane_grid(args.plane, args.range, args.step, pose=mech)
    if len(pose) == 2:  # the whole pose plane
        bounds = list(args.range) * 2 if len(args.range) == 2 else list(args.range)
        if len(bounds) != 4:
            raise InputError(f"range must be 2 or 4 numbers, got {len(args.range)}")
        return box_grid(bounds, args.step, pose=mech)
    raise InputError(f"give --plane NAME=VALUE (one of {', '.join(pose)}) or --box for "
                     f"{mech.name}")


def _cmd_map(args) -> int:
    from orthoglide_cas.maps.accuracy_map import DEFAULT_SAMPLES, compute_map, pose_names

    t = _robot(args)
    mech = t.mech
    grid = _map_grid(args, mech)
    plane = _circle_plane(args, t)
    if grid.size > args.max_centres:
        raise InputError(f"{grid.size} centres exceed --max-centres {args.max_centres}; "
                         "use a larger --step or raise the limit")
    if args.engine not in t.view.engines:
        raise InputError(f"--engine {args.engine} is generated for the Orthoglide only; use "
                         f"--engine numpy for {mech.name}")
    model = _model(args)
    with _client(args) as client:
        amap = compute_map(grid, radius=args.radius, plane=plane,
                           duration=args.duration, samples=args.samples or DEFAULT_SAMPLES,
                           model=model, mode=args.mode, robot=mech, chunk=args.chunk,
                           client=client, engine=args.engine)
        if client is not None:
            amap.params["scheduler"] = args.scheduler or "local cluster"
            amap.params["workers"] = len(client.scheduler_info().get("workers", {}))
    with _writing(args.out):
        from orthoglide_cas.plotting.design import plot_map

        files = amap.save(args.out, args.name, command=_command(args),
                          plot=None if args.no_plot else plot_map)
    summary = amap.summary()
    summary["files"] = [str(Path(args.out) / f) for f in files]
    if args.json:
        print(dump_json(summary))
        return 0
    counts = ", ".join(f"{v} {k}" for k, v in summary["counts"].items() if v)
    print(f"{grid.size} centres ({' x '.join(map(str, grid.shape))}) in "
          f"{amap.elapsed_s:.2f} s on {amap.params['backend']}: {counts}")
    best = summary["best"]
    names = ", ".join(pose_names(mech))
    unit = common_unit(mech)  # mm when every pose coordinate is a length
    unit = f" {unit}" if unit else ""
    if "feasibility" in amap.params:  # the generic route's decisions (the closed forms have none)
        print(f"{mech.name}, mode {amap.params['mode']}; paths the samples accept, decided "
              "for all t: "
              + ", ".join(f"{v} {k}" for k, v in amap.params["feasibility"].items())
              + "; each pose coordinate in its own unit (mm for lengths, rad for angles)")
        if "feasibility_note" in amap.params:
            print(f"note: {amap.params['feasibility_note']}")
    if best:
        c = ", ".join(f"{v:g}" for v in best["center"])
        worst = best["worst_max_mm"]
        if worst is None:  # a pose of angles only: the objective is in rad
            worst, unit = best["worst_max_rad"], " rad"
        print(f"best grid centre [{c}]: worst-axis max error {worst:.4f}{unit} "
              f"({names} max {', '.join(f'{v:.4f}' for v in best['max_mm'])})")
        if "objective" in best:
            print(f"objective: {best['objective']}; worst_max_rad = "
                  f"{best['worst_max_rad']:.4g} rad")
    else:
        print("no feasible centre in the grid")
    for f in summary["files"]:
        print(f"wrote {f}")
    return 0


# --------------------------------------------------------------------------- place

def _cmd_place(args) -> int:
    from orthoglide_cas.maps.accuracy_map import DEFAULT_SAMPLES, pose_names
    from orthoglide_cas.maps.placement import place

    t = _robot(args)
    plane = _circle_plane(args, t)
    model = _model(args)
    with _client(args) as client:
        res = place(radius=args.radius, box=args.box, plane=plane,
                    duration=args.duration, samples=args.samples or DEFAULT_SAMPLES,
                    model=model, mode=args.mode, robot=t.mech, coarse=args.coarse,
                    starts=args.starts,
                    allow_limits=args.allow_limits, check=not args.no_check,
                    certify_width=None if args.no_certify else args.certify_width,
                    client=client)
        backend = "serial" if client is None else (args.scheduler or "dask local")
    out = res.as_dict()
    out["params"]["backend"] = backend
    if args.json:
        print(dump_json(out))
        return 0 if res.feasible else 1
    if not res.feasible:
        print("no feasible centre in the box (every coarse centre leaves the workspace, "
              "meets a singularity or exceeds an actuator limit)")
        return 1
    c = ", ".join(f"{v:.4f}" for v in res.center)
    unit = common_unit(t.mech)  # mm when every pose coordinate is a length
    unit = f" {unit}" if unit else ""
    names = ", ".join(pose_names(t.mech))
    if title := t.view.title(t.mech):
        print(f"{title}, mode {res.params['mode']}; each pose coordinate in its own unit "
              "(mm for lengths, rad for angles)")
    print(f"best centre [{c}]{unit}: worst-axis max error {res.worst_max_mm:.5f}{unit} "
          f"({res.params['samples']} samples), status {res.status}")
    if res.worst_max_rad is not None:
        print(f"  objective: {res.params['objective']}; worst_max_rad = "
              f"{res.worst_max_rad:.5g} rad")
    print(f"  max {names}: " + ", ".join(f"{v:.5f}" for v in res.max_mm) + f"{unit};  mean: "
          + ", ".join(f"{v:.5f}" for v in res.mean_mm) + unit)
    print(f"  coarse grid: {res.coarse['points']} centres, best {res.coarse['best_mm']:.5f}{unit} "
          f"at [{', '.join(f'{v:g}' for v in res.coarse['best_center'])}]; "
          f"{len(res.refinement)} Nelder-Mead runs")
    if res.check:
        ch = res.check
        print(f"  check: {ch['dense_samples']} samples give {ch['dense_worst_max_mm']:.5f}{unit}; "
              f"dense local grid of {ch['local_grid_points']} centres: min "
              f"{ch['local_grid_min_mm']:.5f}{unit} -> "
              + ("optimum confirmed" if ch["optimum_confirmed"] else "BETTER POINT FOUND at "
                 + str(ch["local_grid_argmin"])))
        cert = ch.get("certify")
        if cert and "worst_max_enclosure_mm" in cert:
            lo, hi = cert["worst_max_enclosure_mm"]
            claims = ", ".join(f"{k} {v}" for k, v in cert["path_claims"].items())
            print(f"  certify ({cert['status']}): for all t the worst-axis max is in "
                  f"[{lo:.7f}, {hi:.7f}] mm; {claims}")
        elif cert:
            print(f"  certify {cert['status']}: {cert.get('reason', '')}")
        else:
            print("  certify: orthoglide_cas.certify not available or skipped; "
                  "the optimum was re-checked by dense resampling only")
    return 0


def register(sub) -> None:
    """Add ``fit``, ``map`` and ``place`` to the ``orthoglide-cas`` parser.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The subcommand action of the ``orthoglide-cas`` parser (what
        ``ArgumentParser.add_subparsers`` returned, as in :func:`orthoglide_cas.cli.build_parser`);
        the new parsers are added to it, each with its handler as ``func``.

    Examples
    --------
    >>> from orthoglide_cas.cli import build_parser
    >>> args = build_parser().parse_args(["fit", "data.csv"])
    >>> args.data, args.model
    ('data.csv', 'paper')
    """
    from orthoglide_cas.errors.fitting import K_UNITS, MODELS
    from orthoglide_cas.maps.accuracy_map import DEFAULT_CHUNK

    p = sub.add_parser(
        "fit", help="fit the joint-error model to measured data (CSV)",
        description="Least-squares fit of drho_i = k1 + k2 rho'_i + k3 rho''_i (or richer "
        "models) to a CSV with t, rho1..3 or x,y,z, and drho1..3 (with --robot: a column per "
        "joint or per pose variable, named after it, and d<joint>); units in the header "
        "(drho1[um]) or by --units.")
    p.add_argument("data", help="CSV file")
    p.add_argument("--model", choices=list(MODELS), default="paper",
                   help="paper = k1 + k2 rho' + k3 rho'' (Eq. 12); friction adds k4 sign(rho')")
    p.add_argument("--per-joint", action="store_true", help="one set of k's per joint")
    p.add_argument("--units", default=None,
                   help="units of columns without one in the header, e.g. t=s,rho=mm,drho=um "
                   "(default: s and mm)")
    p.add_argument("--k-unit", choices=list(K_UNITS), default="m",
                   help="unit of drho the fitted k's produce (default m: the paper's Eq. 13 "
                   "convention, usable by map --k)")
    p.add_argument("--window", type=count_in(1, 101, "window"), default=7,
                   help="samples per local polynomial fit for the rates (odd, default 7, "
                   "at most 101)")
    p.add_argument("--degree", type=count_in(1, 10, "degree"), default=3,
                   help="degree of the local polynomial (default 3, at most 10)")
    p.add_argument("--mode", type=working_mode, default=None,
                   help="working mode for pose data (default +++; with --robot one sign per "
                   "joint, default the mechanism's home mode)")
    add_robot_arguments(p)
    p.add_argument("--level", type=number, default=0.95, help="confidence level (0.95)")
    p.add_argument("--json", action="store_true", help="one JSON object on stdout")
    p.add_argument("--plot", type=_figure_file, default=None, metavar="FILE",
                   help="measured vs modeled error per joint (the paper's Fig. 8), PNG/SVG/PDF")
    p.add_argument("--save", default=None, metavar="FILE.json",
                   help="write the JSON report (usable by map/place --fit)")
    p.set_defaults(func=_cmd_fit)

    p = sub.add_parser(
        "map", help="workspace accuracy map of a circle over a grid of centres",
        formatter_class=CoordsFormatter,
        description="Max and mean Eq. 15 error (Table 2 convention, mm) of the circle placed "
        "at every centre of a plane or box grid; writes NPZ, CSV, JSON sidecar and PNG.")
    p.add_argument("--plane", default=None,
                   help="plane of centres, e.g. z=0 (default; with --robot a pose variable "
                   "NAME=VALUE, by default z=0, or the whole pose plane of a 2-D pose)")
    p.add_argument("--range", nargs="+", type=number, default=[-120.0, 120.0],
                   metavar="V", help="MIN MAX for both plane axes, or MIN1 MAX1 MIN2 MAX2 "
                   "(default -120 120)")
    p.add_argument("--box", nargs="+", type=number, default=None,
                   metavar="MIN MAX",
                   help="a box of centres instead of a plane: XMIN XMAX YMIN YMAX ZMIN ZMAX "
                   "(with --robot, MIN MAX per pose variable, in order)")
    p.add_argument("--step", type=number, default=5.0, help="grid step, mm (default 5)")
    _add_path(p)
    p.add_argument("--out", default="accuracy_map", help="output folder (default accuracy_map/)")
    p.add_argument("--name", default="accuracy_map", help="file stem (default accuracy_map)")
    p.add_argument("--chunk", type=count_in(1, MAX_CENTRES, "chunk"), default=DEFAULT_CHUNK,
                   help=f"centres per vectorised block / Dask task (default {DEFAULT_CHUNK}; "
                   "lowered so that chunk x samples stays within 1e6 points)")
    p.add_argument("--max-centres", type=count_in(1, MAX_CENTRES, "--max-centres"),
                   default=2_000_000,
                   help=f"refuse larger grids (default 2e6, at most {MAX_CENTRES:.0e})")
    p.add_argument("--engine", choices=("numpy", "c"), default="numpy",
                   help="rates and Eq. 15 by numpy (default) or by the generated C "
                   "(needs a C compiler; --k models only)")
    p.add_argument("--no-plot", action="store_true", help="skip the PNG heat map")
    p.add_argument("--json", action="store_true", help="summary as JSON on stdout")
    _add_backend(p)
    p.set_defaults(func=_cmd_map)

    p = sub.add_parser(
        "place", help="best placement of a circle inside a box (min worst-axis max error)",
        formatter_class=CoordsFormatter,
        description="Coarse grid + Nelder-Mead over the circle centre, checked by dense "
        "resampling and a dense local grid.")
    p.add_argument("--box", nargs="+", type=number, required=True, metavar="MIN MAX",
                   help="XMIN XMAX YMIN YMAX ZMIN ZMAX, mm (with --robot, MIN MAX per pose "
                   "variable, in order); MIN = MAX fixes a coordinate")
    _add_path(p)
    p.add_argument("--coarse", type=count_in(2, MAX_CENTRES, "coarse"), default=11,
                   help="coarse grid points per free axis (default 11; the grid has at most "
                   f"{MAX_CENTRES:.0e} centres)")
    p.add_argument("--starts", type=count_in(1, 100, "starts"), default=3,
                   help="Nelder-Mead runs from the best coarse local minima (default 3, at "
                   "most 100)")
    p.add_argument("--allow-limits", action="store_true",
                   help="accept circles that exceed an actuator limit")
    p.add_argument("--no-check", action="store_true", help="skip the verification")
    p.add_argument("--certify-width", type=number, default=1e-5, metavar="W",
                   help="relative width of the certified max at the optimum (default 1e-5)")
    p.add_argument("--no-certify", action="store_true",
                   help="skip the ball-arithmetic certificate (orthoglide_cas.certify)")
    p.add_argument("--json", action="store_true")
    _add_backend(p)
    p.set_defaults(func=_cmd_place)
