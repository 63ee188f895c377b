"""Bad values into the public Python API, one argument at a time (issue 20).

Every public callable of :data:`CASES` is called with valid arguments except one, which gets a
bad value: ``None``, text (``"abc"``, ``"1e5"``, Arabic-Indic digits, ``"nan"``), NaN, ±inf,
±1e308, 1e-320, ``10**5000``, negative counts, booleans, complex numbers, dicts, empty, ragged,
3-D and wrongly shaped arrays.  An outcome is acceptable when it is

* a result whose every number (floats, numpy float arrays, dataclass fields, dict values) is
  finite, except the fields a case lists in ``nan_ok`` (documented markers of infeasible
  centres); or
* an :class:`~orthoglide_cas.base.exceptions.InputError` (or another
  :class:`~orthoglide_cas.base.exceptions.OrthoglideError`) whose message names the argument (its
  name or one of the case's aliases), or a
  :class:`~orthoglide_cas.base.exceptions.WorkspaceError` /
  :class:`~orthoglide_cas.base.exceptions.SingularityError` (a valid value outside the workspace
  or on a singularity: the message names the point).

Anything else fails: another exception class (``TypeError``, ``AttributeError``, a numpy
``ValueError``, ``OverflowError``, the integer-string limit), a warning, a NaN, a call that
takes more than :data:`CALL_SECONDS`.

:func:`test_bad_values_fixed` tries every value of :data:`BAD` on every argument;
:func:`test_bad_values_hypothesis` draws further ones (random floats, random-shape arrays,
huge integers, text) with hypothesis.  :func:`test_public_surface_is_covered` keeps
:data:`CASES` in step with the modules' ``__all__``.
"""

from __future__ import annotations

import dataclasses
import importlib
import inspect
import math
import signal
import warnings
from collections.abc import Callable
from contextlib import contextmanager
from functools import cache

import numpy as np
import pytest

hypothesis = pytest.importorskip("hypothesis")
from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402
from hypothesis.extra import numpy as hnp  # noqa: E402

import orthoglide_cas as og  # noqa: E402
from orthoglide_cas import kinematics  # noqa: E402
from orthoglide_cas.base.exceptions import (  # noqa: E402
    OrthoglideError,
    SingularityError,
    WorkspaceError,
)
from orthoglide_cas.errors import (  # noqa: E402
    exact_errors,
    joint_errors,
    project_rss,
    project_worst_case,
)
from orthoglide_cas.errors.fitting import (  # noqa: E402
    compare_models,
    fit_error_model,
    read_measurements,
)
from orthoglide_cas.kinematics.singularity import epsilon, xi  # noqa: E402
from orthoglide_cas.maps.accuracy_map import box_grid, plane_grid  # noqa: E402
from orthoglide_cas.mechanisms import ActuatorLimits, Orthoglide  # noqa: E402
from orthoglide_cas.mechanisms.orthoglide import constraints  # noqa: E402

settings.register_profile(
    "api-fuzz", max_examples=12, deadline=None, database=None, derandomize=True,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
FUZZ = settings.get_profile("api-fuzz")
#: One call's time bound, seconds (a bad value must be refused, not computed on).
CALL_SECONDS = 20.0

#: The fixed bad values, by name.
BAD: dict[str, object] = {
    "None": None,
    "text": "abc",
    "text-1e5": "1e5",
    "text-arabic": "\u0661\u0662",
    "text-nan": "nan",
    "nan": math.nan,
    "inf": math.inf,
    "-inf": -math.inf,
    "1e308": 1e308,
    "-1e308": -1e308,
    "1e-320": 1e-320,
    "huge-int": 10**5000,
    "-huge-int": -(10**5000),
    "-1": -1,
    "0": 0,
    "true": True,
    "complex": 1 + 2j,
    "dict": {"a": 1},
    "empty-list": [],
    "ragged": [[1.0, 2.0], [3.0]],
    "3d": np.zeros((3, 2, 2)),
    "shape-7": np.ones(7),
    "list-1e308": [1e308, 1e308, 1e308],
    "list-nan": [math.nan, 0.0, 0.0],
    "list-huge": [10**5000, 0, 0],
    "list-text": ["1", "2", "3"],
}


# ------------------------------------------------------------------------------- valid inputs

@cache
def _motion():
    return og.joint_motion(og.paper_trajectory("T3"), samples=9)


@cache
def _measurements():
    from orthoglide_cas.errors.fitting import simulate_measurements

    return simulate_measurements(["T1"], samples=41, noise_um=1, seed=0)


@cache
def _csv_file() -> str:
    import tempfile

    from orthoglide_cas.errors.fitting import write_measurements

    folder = tempfile.mkdtemp(prefix="og-fuzz-")
    return str(write_measurements(_measurements(), f"{folder}/meas.csv"))


@cache
def _grid():
    return plane_grid("z=0", (-10, 10), 10)


@cache
def _rpr3():
    from orthoglide_cas.mechanisms import get

    return get("3rpr")


X0 = [10.0, -20.0, 30.0]


def _rho0():
    return kinematics.ikp(X0).tolist()


@dataclasses.dataclass(frozen=True)
class Case:
    """One callable, its valid arguments and the arguments to fuzz."""

    name: str
    func: Callable
    valid: Callable[[], dict]
    fuzz: tuple[str, ...] | None = None  # None: every argument of valid()
    aliases: dict = dataclasses.field(default_factory=dict)
    nan_ok: tuple[str, ...] = ()
    fixed_only: tuple[str, ...] = ()  # arguments where a random valid value is slow

    def params(self) -> tuple[str, ...]:
        return tuple(self.valid()) if self.fuzz is None else self.fuzz


def _kin(name, **extra):
    return Case(f"kinematics.{name}", getattr(kinematics, name),
                lambda: {"X": X0, "rho": _rho0(), **extra})


CASES: list[Case] = [
    # the mechanism
    Case("model.ActuatorLimits", ActuatorLimits,
         lambda: {"max_velocity": 1200.0, "max_acceleration": 13000.0}),
    Case("model.Orthoglide", Orthoglide, lambda: {"l": 310, "joint_range": (-500, 500)},
         aliases={"l": ("leg length",)}),
    Case("model.constraints", constraints, lambda: {"l": 310}, aliases={"l": ("leg length",)}),
    # the Orthoglide's kinematics, X first (orthoglide_cas.kinematics)
    Case("kinematics.ikp", kinematics.ikp, lambda: {"X": X0, "mode": "+++"},
         aliases={"mode": ("working mode",)}),
    Case("kinematics.ikp_all", kinematics.ikp_all, lambda: {"X": X0}),
    Case("kinematics.dkp", kinematics.dkp, lambda: {"rho": _rho0(), "assembly": -1},
         aliases={"assembly": ("assembly mode",)}),
    Case("kinematics.dkp_all", kinematics.dkp_all, lambda: {"rho": _rho0()}),
    _kin("jacobian_a"), _kin("jacobian_b"), _kin("det_a"), _kin("det_b"),
    _kin("dx_drho", check=True),
    Case("kinematics.joint_velocities", kinematics.joint_velocities,
         lambda: {"X": X0, "rho": _rho0(), "Xd": [1.0, 2.0, 3.0]}),
    Case("kinematics.joint_accelerations", kinematics.joint_accelerations,
         lambda: {"X": X0, "rho": _rho0(), "Xd": [1.0, 2.0, 3.0], "rhod": [1.0, 2.0, 3.0],
                  "Xdd": [1.0, 2.0, 3.0]}),
    Case("kinematics.relative_det_a", importlib.import_module("orthoglide_cas.kinematics")
         .relative_det_a, lambda: {"X": X0, "rho": _rho0()}),
    Case("kinematics.radicands", importlib.import_module("orthoglide_cas.kinematics")
         .radicands, lambda: {"X": X0, "l": 310.0}, aliases={"l": ("leg length",)}),
    Case("kinematics.parse_mode", importlib.import_module("orthoglide_cas.kinematics")
         .parse_mode, lambda: {"mode": "+-+"}, aliases={"mode": ("working mode",)}),
    Case("mechanism.as_coords", importlib.import_module("orthoglide_cas.mechanism").as_coords,
         lambda: {"values": [1.0, 2.0, 3.0], "rows": 3, "name": "X"}, fuzz=("values",),
         aliases={"values": ("X",)}),
    # the face: a robot and its kinematics, robot first (orthoglide_cas.kinematics.solvers)
    Case("make_orthoglide", og.make_orthoglide, lambda: {"l": 310},
         aliases={"l": ("leg length",)}),
    Case("make_linear_delta", og.make_linear_delta, lambda: {"l": 310}),
    Case("make_3rpr", og.make_3rpr, lambda: {"sides": None}),
    Case("load", og.load, lambda: {"path_or_name": "orthoglide"},
         aliases={"path_or_name": ("built-in",)}),
    Case("ikp", og.ikp, lambda: {"mech": og.ORTHOGLIDE, "X": X0, "label": "+++"}),
    Case("ikp_all", og.ikp_all, lambda: {"mech": og.ORTHOGLIDE, "X": X0}),
    Case("dkp", og.dkp, lambda: {"mech": og.ORTHOGLIDE, "rho": _rho0(), "label": "-"}),
    Case("dkp_all", og.dkp_all, lambda: {"mech": og.ORTHOGLIDE, "rho": _rho0()}),
    # trajectories
    Case("QuinticTimeLaw", og.QuinticTimeLaw, lambda: {"duration": 1.0}),
    Case("Circle", og.Circle,
         lambda: {"center": (0.0, 0.0, 0.0), "radius": 40.0, "plane": "xy", "duration": 1.0,
                  "name": "c"}, aliases={"center": ("centre",)}),
    Case("Segment", og.Segment,
         lambda: {"start": (0.0, 0.0, 0.0), "end": (10.0, 0.0, 0.0), "duration": 1.0}),
    Case("paper_trajectory", og.paper_trajectory, lambda: {"name": "T1"},
         aliases={"name": ("trajectory",)}),
    Case("joint_motion", og.joint_motion,
         lambda: {"trajectory": og.paper_trajectory("T3"), "samples": 9, "mode": "+++"},
         aliases={"mode": ("working mode",)}),
    Case("check_limits", og.check_limits, lambda: {"motion": _motion()}),
    # errors
    Case("ErrorModel", og.ErrorModel, lambda: {"k1": 4e-5, "k2": 5e-7, "k3": 2.4e-7}),
    Case("PAPER_MODEL", og.PAPER_MODEL,
         lambda: {"rhod": [100.0, 200.0, 300.0], "rhodd": [1000.0, 2000.0, 3000.0]}),
    Case("errors.joint_errors", joint_errors,
         lambda: {"motion": _motion(), "model": og.PAPER_MODEL}),
    Case("errors.project_rss", project_rss,
         lambda: {"jac": np.eye(3), "e": [1.0, 2.0, 3.0]}),
    Case("errors.project_worst_case", project_worst_case,
         lambda: {"jac": np.eye(3), "e": [1.0, 2.0, 3.0]}),
    Case("errors.exact_errors", exact_errors,
         lambda: {"motion": _motion(), "model": og.PAPER_MODEL, "scale": 1000.0}),
    Case("trajectory_errors", og.trajectory_errors,
         lambda: {"motion": _motion(), "model": og.PAPER_MODEL, "scale": 1000.0}),
    # fitting
    Case("fitting.fit_error_model", fit_error_model,
         lambda: {"meas": _measurements(), "model": "paper", "per_joint": False,
                  "k_unit": "m", "level": 0.95},
         aliases={"level": ("confidence level",), "k_unit": ("k unit",)}),
    Case("fitting.compare_models", compare_models, lambda: {"meas": _measurements()}),
    Case("fitting.read_measurements", read_measurements, lambda: {"path": _csv_file()},
         aliases={"path": ("cannot read",)}),
    # design tools
    Case("accuracy_map.plane_grid", plane_grid,
         lambda: {"plane": "z=0", "bounds": (-10, 10), "step": 10},
         aliases={"bounds": ("range",)}),
    Case("accuracy_map.box_grid", box_grid, lambda: {"box": (-10, 10) * 3, "step": 10}),
    Case("compute_map", og.compute_map,
         lambda: {"grid": _grid(), "radius": 40.0, "plane": "xy", "duration": 1.0,
                  "samples": 21, "model": og.PAPER_MODEL, "scale": 1000.0, "mode": "+++",
                  "chunk": 16},
         aliases={"mode": ("working mode",)}, nan_ok=("max_mm", "mean_mm", "peak_velocity",
                                                       "peak_acceleration")),
    Case("place", og.place,
         lambda: {"radius": 20.0, "box": (-20, 20) * 3, "plane": "xy", "duration": 1.0,
                  "samples": 21, "scale": 1000.0, "coarse": 2, "starts": 1, "xtol": 1.0,
                  "check": False, "check_samples": 21, "check_points": 2,
                  "certify_width": None},
         aliases={"coarse": ("coarse grid",), "certify_width": ("certify width",)},
         nan_ok=("worst_max_mm",)),  # inf when no centre is feasible (status "infeasible")
    # eliminations, singularities, certification
    Case("singularity.epsilon", epsilon, lambda: {"l": 310}, aliases={"l": ("leg length",)}),
    Case("singularity.xi", xi, lambda: {"l": 310}, aliases={"l": ("leg length",)}),
    Case("certify_ikp", og.certify_ikp, lambda: {"X": X0, "mode": "+++"},
         aliases={"mode": ("working mode",)}),
    Case("certify_dkp", og.certify_dkp, lambda: {"rho": _rho0(), "assembly": -1},
         aliases={"assembly": ("assembly mode",)}),
    Case("certify_path", og.certify_path,
         lambda: {"traj": og.paper_trajectory("T3"), "mode": "+++"},
         aliases={"traj": ("trajectory", "cannot certify"), "mode": ("working mode",)}),
    Case("certify_trajectory", og.certify_trajectory,
         lambda: {"traj": og.paper_trajectory("T3"), "width": 1e-3, "samples": 5},
         aliases={"traj": ("trajectory", "cannot certify")},
         fixed_only=("width",)),  # a valid width of 1e-11 takes ~25 s
]
CASES_BY_NAME = {c.name: c for c in CASES}

# ------------------------------------------------------------------------------- the contract

@contextmanager
def _time_limit(seconds: float):
    def alarm(signum, frame):
        raise TimeoutError(f"call took more than {seconds} s")

    old = signal.signal(signal.SIGALRM, alarm)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)


def _non_finite(obj, path: str = "result", depth: int = 0, nan_ok=()) -> str | None:
    """Where a promised number is NaN or infinite (None: nowhere)."""
    if depth > 6:
        return None
    if isinstance(obj, bool | np.bool_ | str | bytes | type(None)):
        return None
    if isinstance(obj, float | np.floating):
        return None if math.isfinite(float(obj)) else path
    if isinstance(obj, np.ndarray):
        if obj.dtype.kind in "fc" and not np.all(np.isfinite(obj)):
            return path
        return None
    if isinstance(obj, dict):
        for key, value in obj.items():
            where = _non_finite(value, f"{path}[{key!r}]", depth + 1, nan_ok)
            if where:
                return where
        return None
    if isinstance(obj, list | tuple):
        for i, value in enumerate(obj[:1000]):
            where = _non_finite(value, f"{path}[{i}]", depth + 1, nan_ok)
            if where:
                return where
        return None
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        for field in dataclasses.fields(obj):
            if field.name in nan_ok:
                continue
            where = _non_finite(getattr(obj, field.name), f"{path}.{field.name}", depth + 1,
                                nan_ok)
            if where:
                return where
    return None


def _raised_in(exc: BaseException) -> tuple[str, str] | None:
    """``(file under orthoglide_cas/, function)`` of the innermost package frame of ``exc``."""
    import traceback

    where = None
    for frame in traceback.extract_tb(exc.__traceback__):
        path = frame.filename.replace("\\", "/")
        if "/orthoglide_cas/" in path:
            where = (path.split("/orthoglide_cas/", 1)[1], frame.name)
    return where


def outcome(case: Case, param: str, bad) -> str | None:
    """None if calling ``case`` with ``param=bad`` is acceptable, else what went wrong."""
    problem, _ = classified(case, param, bad)
    return problem


def classified(case: Case, param: str, bad) -> tuple[str | None, tuple[str, str] | None]:
    """(what went wrong or None, where a foreign exception was raised or None)."""
    kwargs = case.valid()
    kwargs[param] = bad
    names = (param, *case.aliases.get(param, ()))
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            with _time_limit(CALL_SECONDS):
                result = case.func(**kwargs)
    except (WorkspaceError, SingularityError):
        return None, None
    except OrthoglideError as exc:
        text = str(exc)
        if any(name in text for name in names):
            return None, None
        return f"{type(exc).__name__} not naming {param!r}: {text[:200]}", None
    except Exception as exc:  # noqa: BLE001 - the point: anything else is a failure
        return (f"foreign {type(exc).__module__}.{type(exc).__name__}: {str(exc)[:200]}",
                _raised_in(exc))
    where = _non_finite(result, nan_ok=case.nan_ok)
    if where:
        return f"non-finite value at {where}", None
    return None, None


#: Known defects outside this file, by (case, argument): each case is xfail until its fix lands.
KNOWN: dict[tuple[str, str], str] = {}


def _ids(case: Case, strict: bool = True) -> list:
    return [pytest.param(case, p, id=f"{case.name}-{p}",
                         marks=[pytest.mark.xfail(reason=KNOWN[case.name, p], strict=strict)]
                         if (case.name, p) in KNOWN else [])
            for p in case.params()]


PAIRS = [pair for case in CASES for pair in _ids(case)]
#: The same, for hypothesis: its draws may miss a known defect, so an xfail may pass.
DRAWN_PAIRS = [pair for case in CASES for pair in _ids(case, strict=False)]


@pytest.mark.parametrize("case, param", PAIRS)
def test_bad_values_fixed(case, param):
    failures = {}
    for key, bad in BAD.items():
        problem, where = classified(case, param, bad)
        if problem:
            failures[key] = problem
    assert not failures, failures


def _random_bad():
    return st.one_of(
        st.floats(allow_nan=True, allow_infinity=True),
        st.integers(min_value=-(10**400), max_value=10**400),
        st.text(max_size=8),
        st.complex_numbers(allow_nan=True, allow_infinity=True),
        hnp.arrays(np.float64, hnp.array_shapes(min_dims=0, max_dims=3, max_side=4),
                   elements=st.floats(allow_nan=True, allow_infinity=True)),
        st.lists(st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.none(),
                           st.text(max_size=3)), max_size=4),
    )


@pytest.mark.parametrize("case, param", DRAWN_PAIRS)
@FUZZ
@given(bad=_random_bad())
def test_bad_values_hypothesis(case, param, bad):
    if param in case.fixed_only:
        return
    problem, where = classified(case, param, bad)
    assert problem is None, (
        f"{case.name}({param}={_show(bad)}): {problem}")


def _show(value) -> str:
    from orthoglide_cas.base.checks import show

    return show(value, 80)


def test_valid_calls_are_acceptable():
    """The valid arguments of each case are valid (else the fuzz tests nothing)."""
    for case in CASES:
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            result = case.func(**case.valid())
        assert _non_finite(result, nan_ok=case.nan_ok) is None, case.name


#: Public callables not fuzzed here, and why (each has its own tests elsewhere).
NOT_FUZZED = {
    "paper_trajectories": "no arguments",
    "Mechanism": ("a file's mechanism: tests/mechanism/test_mechanism.py and the TOML "
                  "parser's tests"),
    "eliminate": "engine inputs: tests/algebra/test_elimination.py",
    "Elimination": "a result record, built by eliminate",
    "certify_extrema": "slow (seconds a call); its inputs are those of certify_trajectory",
    "reproduce": "writes a folder of results (minutes): tests/report and the CLI's tests",
}


def test_public_surface_is_covered():
    """Every callable of ``orthoglide_cas.__all__`` is fuzzed or listed in NOT_FUZZED."""
    covered = {c.name for c in CASES} | set(NOT_FUZZED)
    missing = [n for n in og.__all__
               if callable(getattr(og, n)) and n not in covered
               and not (inspect.isclass(getattr(og, n))
                        and issubclass(getattr(og, n), BaseException))]
    assert not missing, missing
