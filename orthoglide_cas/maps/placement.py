"""Best placement: where in a box to put a path so that its worst-axis max error is smallest.

The objective is ``f(c) = max_{i∈{x,y,z}} max_t |ΔX_i(t; c)|`` (Eq. 15, Table 2 convention) for
the circle centred at ``c``, and ``+∞`` where the circle is not feasible (leaves the workspace,
meets a singularity, or — unless ``allow_limits`` — exceeds an actuator limit).

Method
------
1. **Coarse grid** over the box (``coarse`` points per axis, vectorised over centres, optionally
   on Dask).
2. **Local refinement** from the best coarse local minima (``starts`` of them) by the
   Nelder–Mead simplex of :func:`scipy.optimize.minimize` (``method="Nelder-Mead"`` with
   ``bounds``: every trial point clipped into the box), from a simplex of half a coarse step.
3. **Check**: the optimum is re-evaluated with ``check_samples`` samples per circle (the
   sampled max can only under-estimate the true max), and a dense local grid of
   ``check_points`` per axis within ± one coarse step is evaluated; a better grid point, if
   any, is reported.  Where :mod:`orthoglide_cas.certify` is installed, the path at the optimum
   is proved regular for all t and its worst-axis max is enclosed rigorously (ball
   arithmetic); that certifies the *value* at the reported centre, not that no other centre
   is better.

Any mechanism (``robot=``): ``c`` has one coordinate per pose variable, the box one
``(min, max)`` pair per pose variable, and the max is over its pose coordinates; the
certificate of step 3 is the Orthoglide's only (skipped, said so in the check).

Limits: ``f`` is a min–max of smooth functions — continuous, piecewise smooth, not
differentiable where the maximising axis or sample changes — so Nelder–Mead converges to a
*local* minimum; the coarse grid's spacing bounds which basins can be missed.  Infeasible
regions are walls of ``+∞``; an optimum on the box boundary is reached by clipping.

Examples
--------
>>> res = place(box=(-20, 20, -20, 20, 0, 0), coarse=3, samples=101, starts=1, check=False)
>>> res.feasible, len(res.center)
(True, 3)
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from orthoglide_cas.base import limits
from orthoglide_cas.base.checks import flag, sequence
from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.base.numbers import bounded_int, finite_float
from orthoglide_cas.errors import PAPER_MODEL, PAPER_SCALE
from orthoglide_cas.maps._routes import ops
from orthoglide_cas.maps.accuracy_map import (
    DEFAULT_SAMPLES,
    LIMITS,
    OK,
    STATUS,
    CenterErrors,
    Grid,
    compute_map,
    evaluate_centers,
    mode_label,
    objective_description,
    pose_names,
)
from orthoglide_cas.mechanisms import ORTHOGLIDE
from orthoglide_cas.mechanisms.orthoglide import Robot

__all__ = ["Placement", "objective", "nelder_mead", "place"]


def _objective_values(res: CenterErrors, allow_limits: bool) -> np.ndarray:
    ok = (res.status == OK) | ((res.status == LIMITS) if allow_limits else False)
    worst = res.objective  # the length axes in mm; never a rad value in a mm max
    return np.where(ok, worst, np.inf)


def objective(centers, allow_limits: bool = False, **kwargs) -> np.ndarray:
    """Worst-axis max error per centre, ``inf`` where infeasible.

    The max is over the pose's length axes, in mm (:attr:`CenterErrors.objective
    <orthoglide_cas.maps.accuracy_map.CenterErrors.objective>`): a mechanism's angle axes (rad) are
    not mixed into it (a pose of angles only: the max over its angles, rad).
    ``kwargs`` are those of :func:`~orthoglide_cas.maps.accuracy_map.evaluate_centers`.

    Parameters
    ----------
    centers : array_like, shape (pose, n)
        Circle centres, mm, coordinates first: 3 for the Orthoglide, one per pose variable of
        a mechanism.
    allow_limits : bool, optional
        Count centres whose path leaves the joint limits as feasible.
    **kwargs
        Options of :func:`~orthoglide_cas.maps.accuracy_map.evaluate_centers` (``samples``,
        ``robot``, ...).

    Returns
    -------
    numpy.ndarray, shape (n,)
        The objective per centre, mm (rad for a pose of angles only), ``inf`` where infeasible.

    Examples
    --------
    >>> objective([[0.0, 280.0], [0.0, 0.0], [0.0, 100.0]], samples=101).round(3).tolist()
    [1.261, inf]
    """
    return _objective_values(evaluate_centers(centers, **kwargs), allow_limits)


def nelder_mead(func, x0, step, lower, upper, xtol: float = 1e-3, ftol: float = 1e-9,
                max_iter: int = 400):
    """Minimise ``func`` (vector → float, may be ``inf``) from ``x0`` inside a box.

    :func:`scipy.optimize.minimize` with ``method="Nelder-Mead"`` and ``bounds`` (the standard
    simplex: reflection 1, expansion 2, contraction ½, shrink ½; every trial point clipped
    into ``[lower, upper]``), started from the simplex ``x0``, ``x0 ± step[i] e_i`` (the sign
    that stays in the box).  Stops when the simplex is smaller than ``xtol`` in every
    coordinate and its values agree within ``ftol``, or after ``max_iter`` iterations.

    Parameters
    ----------
    func : callable
        ``func(x)`` → float (``inf`` where infeasible), ``x`` a 1-D array.
    x0 : array_like, shape (n,)
        The start (clipped into the box).
    step : array_like, shape (n,)
        The initial simplex's edge along each coordinate.
    lower, upper : array_like, shape (n,)
        The box.
    xtol, ftol : float, optional
        Convergence tolerances on the simplex size (per coordinate) and its values.
    max_iter : int, optional
        Iteration limit.

    Returns
    -------
    (x, f, iterations, evaluations)

    Examples
    --------
    >>> f = lambda p: float(abs(p[0] - 1) + (p[1] + 2) ** 2)
    >>> x, fx, it, ev = nelder_mead(f, [0.0, 0.0], [1.0, 1.0], [-5, -5], [5, 5], xtol=1e-8)
    >>> np.round(x, 5).tolist(), round(fx, 8)
    ([1.0, -2.0], 0.0)
    >>> nelder_mead(f, [0.0, 0.0], [1.0, 1.0], [-5, 0], [5, 5])[0].round(4).tolist()
    [1.0, 0.0]
    """
    # imported here, not at the top: scipy.optimize would add ~1 s to `import orthoglide_cas`
    from scipy.optimize import Bounds, minimize

    lower, upper = np.asarray(lower, float), np.asarray(upper, float)
    x0 = np.clip(np.asarray(x0, float), lower, upper)
    if x0.size == 0:  # every coordinate fixed: nothing to search
        return x0, float(func(x0)), 0, 1
    step = np.asarray(step, float)
    simplex = np.tile(x0, (x0.size + 1, 1))
    for i in range(x0.size):
        up = x0[i] + step[i] <= upper[i]
        simplex[i + 1, i] = x0[i] + step[i] if up else x0[i] - step[i]
    res = minimize(lambda p: float(func(p)), x0, method="Nelder-Mead",
                   bounds=Bounds(lower, upper),
                   options={"xatol": xtol, "fatol": ftol, "maxiter": max_iter,
                            "initial_simplex": np.clip(simplex, lower, upper)})
    return np.asarray(res.x, float), float(res.fun), int(res.nit), int(res.nfev)


@dataclass
class Placement:
    """The result of :func:`place`; :meth:`as_dict` is JSON-able.

    ``worst_max_mm`` is the minimised objective: the max over the length axes, mm (for a pose
    of angles only, the max over its angles, rad; ``params["objective"]`` says which).  A
    mechanism with angle axes also gets ``worst_max_rad``, their max at the optimum, rad,
    reported beside the objective and not part of it.
    """

    center: list[float]
    worst_max_mm: float
    max_mm: list[float]
    mean_mm: list[float]
    status: str
    feasible: bool
    box: list[float]
    coarse: dict
    refinement: list[dict]
    check: dict = field(default_factory=dict)
    params: dict = field(default_factory=dict)
    elapsed_s: float = 0.0
    worst_max_rad: float | None = None

    def as_dict(self) -> dict:
        """JSON-able (``worst_max_mm`` is ``None`` when nothing is feasible)."""
        out = {k: getattr(self, k) for k in (
            "center", "worst_max_mm", "max_mm", "mean_mm", "status", "feasible", "box",
            "coarse", "refinement", "check", "params", "elapsed_s")}
        if not math.isfinite(out["worst_max_mm"]):
            out["worst_max_mm"] = None
        if self.worst_max_rad is not None:
            out["worst_max_rad"] = (self.worst_max_rad if math.isfinite(self.worst_max_rad)
                                    else None)
        return out


def _local_minima(values: np.ndarray) -> np.ndarray:
    """Flat indices of grid points no larger than any face neighbour, finite, by value."""
    from scipy.ndimage import generate_binary_structure, minimum_filter

    faces = generate_binary_structure(values.ndim, 1)  # the point and its face neighbours
    lowest = minimum_filter(values, footprint=faces, mode="constant", cval=np.inf)
    keep = np.isfinite(values) & (values <= lowest)
    idx = np.flatnonzero(keep.ravel())
    return idx[np.argsort(values.ravel()[idx], kind="stable")]


def _refine(start, free, lower, upper, step, base, kwargs, allow_limits, xtol):
    def func(p):
        c = base.copy()
        c[free] = p
        return objective(c[:, None], allow_limits=allow_limits, **kwargs)[0]

    x, fx, it, ev = nelder_mead(func, start, step, lower, upper, xtol=xtol)
    c = base.copy()
    c[free] = x
    return {"start": start.tolist(), "center": c.tolist(), "worst_max_mm": fx,
            "iterations": it, "evaluations": ev}


def _check_optimum(center, f0, coarse_steps, free, box, kwargs, allow_limits, check_samples,
                   check_points, client, certify_width, names=tuple("xyz"),
                   certified_max: bool = True):
    """``f0`` is the objective at ``center`` with ``kwargs`` (the refinement's value);
    ``certified_max``: the route encloses the max (:attr:`~._routes.Ops.certified_max`)."""
    c = np.asarray(center, float)
    fine = dict(kwargs, samples=check_samples)
    dense = evaluate_centers(c[:, None], **fine)
    axes = {}
    for i, name in enumerate(names):
        if i in free:
            h = coarse_steps[i]
            lo, hi = max(box[2 * i], c[i] - h), min(box[2 * i + 1], c[i] + h)
            axes[name] = np.linspace(lo, hi, check_points)
        else:
            axes[name] = np.array([c[i]])
    grid = Grid(axes, {}, tuple(names))
    local = compute_map(grid, client=client, progress=False, **kwargs)
    vals = _objective_values(local.result, allow_limits)
    j = int(np.argmin(vals))
    out = {
        "dense_samples": int(check_samples),
        "dense_worst_max_mm": float(dense.objective[0]),
        "dense_minus_sampled_mm": float(dense.objective[0] - f0),
        "local_grid_points": int(grid.size),
        "local_grid_half_width_mm": [float(coarse_steps[i]) if i in free else 0.0
                                     for i in range(len(names))],
        "local_grid_min_mm": float(vals[j]),
        "local_grid_argmin": grid.centers[:, j].tolist(),
        "optimum_confirmed": bool(vals[j] >= f0 - 1e-9),
        "method": "dense resampling + dense local grid",
    }
    if certify_width:
        cert = _certify(c, kwargs, certify_width, f0, out["dense_worst_max_mm"],
                        certified_max)
        if cert is not None:
            out["certify"] = cert
            out["method"] += " + certified enclosure (orthoglide_cas.certify)"
    return out


def _certify(center, kwargs, width: float, sampled: float, dense: float,
             certified_max: bool = True):
    """Certified enclosure of the worst-axis max at ``center`` by :mod:`orthoglide_cas.certify`
    (ball arithmetic over all t, not samples), if that module is there; else ``None``.
    Skipped, said so, where the route does not enclose the max (``certified_max`` False)."""
    try:
        from orthoglide_cas import certify
    except ImportError:
        return None
    from orthoglide_cas.errors import ErrorModel
    from orthoglide_cas.path.trajectory import Circle

    model = kwargs["model"]
    if not certified_max:
        return {"status": "skipped", "reason": "the certified enclosure of the max "
                "(certify.certify_extrema) is the Orthoglide's only; the optimum was re-checked "
                "by dense resampling"}
    if not isinstance(model, ErrorModel):
        return {"status": "skipped", "reason": "certify handles the paper's model form only"}
    circle = Circle(tuple(center), kwargs["radius"], kwargs["plane"], kwargs["duration"])
    mode = mode_label(kwargs["mode"], kwargs["robot"])
    try:
        path = certify.certify_path(circle, mode=mode, robot=kwargs["robot"])
        mx, _ = certify.certify_extrema(circle, width=width, mode=mode, robot=kwargs["robot"],
                                        model=model, scale=kwargs["scale"])
        lower, upper = mx.data["lower_mm"], mx.data["upper_mm"]
    except Exception as exc:  # another module's API: report, do not fail the search
        return {"status": "error", "reason": f"{type(exc).__name__}: {exc}"}
    lo, hi = max(lower), max(upper)
    return {
        "status": mx.status,
        "path_claims": {c.claim: c.status for c in path},
        "width": width,
        "max_lower_mm": list(lower), "max_upper_mm": list(upper),
        "worst_max_enclosure_mm": [lo, hi],
        "sampled_below_certified_upper": bool(sampled <= hi),
        "dense_below_certified_upper": bool(dense <= hi),
        "sampling_gap_at_most_mm": hi - sampled,
        "note": "certifies the value at the reported centre for all t, not its optimality",
    }


def place(
    radius: float = 40.0,
    box=(-100, 100, -100, 100, -100, 100),
    plane: str = "xy",
    duration: float = 1.0,
    samples: int = DEFAULT_SAMPLES,
    model=PAPER_MODEL,
    scale: float = PAPER_SCALE,
    mode=None,
    robot: Robot = ORTHOGLIDE,
    coarse: int = 11,
    starts: int = 3,
    xtol: float = 1e-3,
    allow_limits: bool = False,
    check: bool = True,
    check_samples: int = 4001,
    check_points: int = 9,
    certify_width: float | None = 1e-5,
    client=None,
    progress: bool | None = None,
) -> Placement:
    """The centre in ``box`` minimising the worst-axis max error of the circle.

    Parameters
    ----------
    radius : float
        Circle radius, mm (default 40, the paper's).
    plane : str
        Plane of the circle: ``"xy"``, ``"yz"`` or ``"zx"`` (for a mechanism, two pose
        variables).
    duration : float
        Duration of one revolution, s.
    samples : int
        Samples per circle in the search.
    model : ErrorModel
        The constants of Eq. 12 (default Eq. 13's).
    scale : float
        Factor applied to the errors reported (default Table 2's convention).
    box : (xmin, xmax, ymin, ymax, zmin, zmax), mm
        A degenerate interval (``min == max``) fixes that coordinate.  For a mechanism, one
        ``(min, max)`` pair per pose variable, in order.
    mode, robot : the working mode and the robot (an Orthoglide or any mechanism, see
        :func:`~orthoglide_cas.maps.accuracy_map.evaluate_centers`).
    coarse : int
        Coarse-grid points per free axis (at least 2; ``coarse ** free axes`` at most
        :data:`~orthoglide_cas.base.limits.MAX_CENTRES`, and likewise ``check_points``).
    starts : int
        Nelder–Mead runs, from the best coarse local minima.
    xtol : float
        Simplex size at which a run stops, mm.
    allow_limits : bool
        Treat circles that exceed an actuator limit as feasible.
    check, check_samples, check_points : the verification of the optimum (see module doc).
    certify_width : float or None
        Relative width of the certified enclosure of the max at the optimum (needs
        :mod:`orthoglide_cas.certify`; ``None`` skips it).
    client : dask.distributed.Client, optional
        Evaluate the grids and run the starts on Dask; the result equals the serial one.
    progress : bool or None
        tqdm progress bar; ``None`` shows it on a terminal only.

    Returns
    -------
    Placement
        The best centre, its worst-axis max error, the runs, and the verification of the
        optimum (a finer check, and a certified enclosure when ``certify_width`` is set).

    Examples
    --------
    >>> r = place(box=(-20, 20, 0, 0, 0, 0), coarse=5, samples=101, starts=1,
    ...           check_samples=401, check_points=5, certify_width=None)
    >>> r.check["optimum_confirmed"], r.center[1:]
    (True, [0.0, 0.0])

    Any mechanism, here the linear Delta on a line of centres:

    >>> from orthoglide_cas.mechanisms import LINEAR_DELTA
    >>> r = place(radius=20, box=(-20, 20, 0, 0, 0, 0), coarse=3, samples=51, starts=1,
    ...           check=False, robot=LINEAR_DELTA)
    >>> r.feasible, r.params["robot"]
    (True, 'linear_delta')
    """
    start_time = time.perf_counter()
    o, og, mech = ops(robot)
    names = pose_names(mech)
    dim = len(names)
    bounds = " ".join(f"{a.upper()}MIN {a.upper()}MAX" for a in names)
    box = [finite_float(b, "box")
           for b in sequence(box, "box", f"{2 * dim} finite numbers {bounds}")]
    if len(box) != 2 * dim:
        raise InputError(f"box must be {2 * dim} finite numbers {bounds}"
                         + o.box_note.format(name=mech.name, n=len(box)))
    if any(box[2 * i] > box[2 * i + 1] for i in range(dim)):
        raise InputError(f"box must satisfy min <= max on every axis, got {box}")
    allow_limits = flag(allow_limits, "allow_limits")
    check = flag(check, "check")
    if progress is not None:
        progress = flag(progress, "progress")
    coarse = bounded_int(coarse, "coarse", 2, limits.MAX_CENTRES)
    starts = bounded_int(starts, "starts", 1, 100)
    check_points = bounded_int(check_points, "check_points", 2, limits.MAX_CENTRES)
    samples = limits.check_samples(samples)
    check_samples = limits.check_samples(check_samples, "check_samples")
    xtol = finite_float(xtol, "xtol", positive=True)
    n_free = sum(box[2 * i] < box[2 * i + 1] for i in range(dim))
    limits.check_centres(coarse**n_free, f"coarse grid ({coarse} points per free axis)")
    if check:
        limits.check_centres(check_points**n_free, f"check grid ({check_points} points per axis)")
    if certify_width is not None:
        certify_width = finite_float(certify_width, "certify width")
        if not 0.0 < certify_width < 1.0:
            raise InputError(f"certify width must be in (0, 1), got {certify_width:g}")
    kwargs = dict(radius=radius, plane=plane, duration=duration, samples=samples, model=model,
                  scale=scale, mode=mode, robot=robot)
    free = [i for i in range(dim) if box[2 * i] < box[2 * i + 1]]
    axes = {name: (np.linspace(box[2 * i], box[2 * i + 1], coarse) if i in free
                   else np.array([box[2 * i]])) for i, name in enumerate(names)}
    steps = np.array([(box[2 * i + 1] - box[2 * i]) / (coarse - 1) for i in range(dim)])
    grid = Grid(axes, {}, names)
    amap = compute_map(grid, client=client, progress=progress, **kwargs)
    values = _objective_values(amap.result, allow_limits).reshape(grid.shape)
    coarse_info = {"points": int(grid.size), "step_mm": steps.tolist(),
                   "feasible": int(np.isfinite(values).sum()), "counts": amap.counts()}
    params = {"radius_mm": float(radius), "circle_plane": plane, "duration_s": float(duration),
              "samples": int(samples), "scale": float(scale),
              "mode": mode_label(mode, robot), "allow_limits": allow_limits,
              "objective": objective_description(names, amap.result.angle_rows),
              "method": "coarse grid + Nelder-Mead (scipy.optimize, bounded by the box)"}
    params = o.place_params(og or mech, names, params, amap.params)
    if not np.isfinite(values).any():
        return Placement([], math.inf, [], [], "infeasible", False, box, coarse_info, [],
                         params=params, elapsed_s=time.perf_counter() - start_time)
    minima = _local_minima(values)[:starts]
    centers = grid.centers
    lower = np.array([box[2 * i] for i in free])
    upper = np.array([box[2 * i + 1] for i in free])
    step = steps[free] / 2
    base = centers[:, minima[0]].copy()
    jobs = [(centers[free, k].copy(), free, lower, upper, step, base, kwargs, allow_limits,
             xtol) for k in minima]
    if client is None or not free:
        runs = [_refine(*job) for job in jobs]
    else:
        futures = [client.submit(_refine, *job, pure=False) for job in jobs]
        runs = client.gather(futures)
    coarse_best = float(values.ravel()[minima[0]])
    coarse_info["best_mm"] = coarse_best
    coarse_info["best_center"] = centers[:, minima[0]].tolist()
    best = min(runs, key=lambda r: r["worst_max_mm"])
    c = np.array(best["center"])
    final = evaluate_centers(c[:, None], **kwargs)
    code = int(final.status[0])
    result = Placement(
        center=c.tolist(), worst_max_mm=float(best["worst_max_mm"]),
        max_mm=final.max_mm[:, 0].tolist(), mean_mm=final.mean_mm[:, 0].tolist(),
        status=STATUS[code], feasible=bool(code == OK or (allow_limits and code == LIMITS)),
        box=box, coarse=coarse_info, refinement=runs, params=params,
        worst_max_rad=(float(final.worst_max_rad[0]) if final.angle_rows else None),
    )
    if check:
        result.check = _check_optimum(c, result.worst_max_mm, steps, free, box, kwargs,
                                      allow_limits, check_samples, check_points, client,
                                      certify_width, names, o.certified_max)
    result.elapsed_s = time.perf_counter() - start_time
    return result
