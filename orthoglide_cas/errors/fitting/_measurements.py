"""Measurements (private): the CSV reader and writer, units, synthetic data.

A measurement file gives ``t``, the joints ``rho1..3`` or the tool position ``x, y, z``
(converted by the IKP of the robot's working mode) and the measured joint errors
``drho1..3``, optionally a ``trajectory`` column; units go in the header (``drho1[um]``) or
are given by option.  Inside, everything is in s and mm.

For a mechanism other than the Orthoglide the columns are named after its variables: one per
joint (``rho1, rho2`` for the biglide) or one per pose variable, and ``d<joint>`` for the
measured errors; pose data go through its IKP by Newton continuation along each run
(:func:`orthoglide_cas.kinematics.solvers.follow_ikp`).
"""

from __future__ import annotations

import csv
import io
import math
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from orthoglide_cas import kinematics as kin
from orthoglide_cas.base import limits
from orthoglide_cas.base.checks import check_path, show
from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.base.numbers import bounded_int
from orthoglide_cas.errors import PAPER_MODEL
from orthoglide_cas.errors._routes import ops
from orthoglide_cas.errors.fitting._derivatives import local_polynomial_derivatives
from orthoglide_cas.errors.fitting._models import K_UNITS, _sign
from orthoglide_cas.mechanisms.orthoglide import ORTHOGLIDE, Robot, robot_name

_TIME_UNITS = {"s": 1.0, "ms": 1e-3}
_LENGTH_UNITS = {"m": 1e3, "mm": 1.0, "um": 1e-3, "µm": 1e-3, "μm": 1e-3}
_HEADER = re.compile(r"^\s*([A-Za-z_][A-Za-z0-9_]*)\s*(?:\[\s*([^\]]*?)\s*\])?\s*$")


@dataclass
class Measurements:
    """Measured joint errors along one or more runs, in s, mm, mm (coordinate first).

    ``rho``, ``rhod``, ``rhodd``, ``drho`` are ``(joints, n)`` (3 for the Orthoglide);
    ``run`` gives each sample's run index into ``runs`` (labels); ``source`` says how the
    rates were obtained; ``joints`` names the joints (the error of joint ``j`` is ``d<j>``);
    ``X`` is the pose ``(pose, n)`` where known (pose data, simulated data), else None.
    """

    t: np.ndarray
    rho: np.ndarray
    rhod: np.ndarray
    rhodd: np.ndarray
    drho: np.ndarray
    run: np.ndarray
    runs: list[str]
    source: dict = field(default_factory=dict)
    joints: tuple = ("rho1", "rho2", "rho3")
    X: np.ndarray | None = field(default=None, repr=False)
    pose: tuple = ("x", "y", "z")

    @property
    def n(self) -> int:
        return int(self.t.size)


def _parse_units(units) -> dict[str, str]:
    if units is None:
        return {}
    if isinstance(units, dict):
        return {str(k).lower(): str(v) for k, v in units.items()}
    out = {}
    for part in str(units).split(","):
        if not part.strip():
            continue
        key, sep, value = part.partition("=")
        if not sep:
            raise InputError(f"units must look like 't=s,rho=mm,drho=um', got {show(units)}")
        out[key.strip().lower()] = value.strip()
    return out


def _factor(column: str, unit: str | None, where: str) -> float:
    table = _TIME_UNITS if column == "t" else _LENGTH_UNITS
    if unit is None or unit == "":
        return 1.0
    if unit not in table:
        raise InputError(f"{where}: unknown unit {show(unit)} for column {show(column)}; "
                         f"use one of {', '.join(table)}")
    return table[unit]



def _columns(robot):
    """``(ops, og, mech, joints, pose)``: the errors layer's route for the robot
    (:func:`orthoglide_cas.errors._routes.ops`) and the column names of its joints and pose,
    its variables in lower case (the Orthoglide's rho1..3 and x, y, z).

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import LINEAR_DELTA, make_orthoglide
    >>> _columns(make_orthoglide(250))[1].l, _columns(make_orthoglide(250))[3:]
    (250, (('rho1', 'rho2', 'rho3'), ('x', 'y', 'z')))
    >>> _columns(LINEAR_DELTA)[0].name, _columns(LINEAR_DELTA)[3:]
    ('generic', (('rho1', 'rho2', 'rho3'), ('x', 'y', 'z')))
    """
    o, og, mech = ops(robot)
    joints = tuple(s.name.lower() for s in mech.joints)
    pose = tuple(s.name.lower() for s in mech.pose)
    names = [*joints, *pose, *(f"d{j}" for j in joints)]
    if len(set(names)) != len(names) or {"t", "trajectory"} & set(names):
        raise InputError(f"{robot_name(robot)}'s variables do not give distinct measurement "
                         f"columns (case-insensitive, t and trajectory reserved): "
                         f"{', '.join(names)}")
    return o, og, mech, joints, pose


def _need_text(joints, pose) -> str:
    if joints == ("rho1", "rho2", "rho3") and pose == ("x", "y", "z"):
        return "t, rho1..3 or x,y,z, and drho1..3"
    return f"t, {','.join(joints)} or {','.join(pose)}, and {','.join('d' + j for j in joints)}"


def read_measurements(path, units=None, window: int = 7, degree: int = 3,
                      mode=None, robot: Robot = ORTHOGLIDE) -> Measurements:
    """Read and validate a measurement CSV; compute ρ (IKP if needed), ρ̇ and ρ̈.

    Parameters
    ----------
    path : str or Path
    units : str or dict, optional
        Units of columns without one in the header: ``"t=s,rho=mm,drho=um"`` (``rho`` covers
        the joint columns, ``x``/``xyz`` the pose columns, ``drho`` the error columns).
    window, degree : the local polynomial differentiation (see the module doc).
    mode : working mode of the IKP when the file gives the pose (default ``+++``, or the
        mechanism's home mode).
    robot : Orthoglide or Mechanism
        The robot the data were measured on; the default is the paper's Orthoglide
        (columns ``rho1..3`` or ``x, y, z``, and ``drho1..3``; its leg length for the IKP).
        Any other mechanism: one column per joint or per pose variable, named after it
        (case-insensitive), and ``d<joint>`` per joint; pose data go through its IKP branch
        ``mode``, followed by Newton continuation along each run
        (:func:`orthoglide_cas.kinematics.solvers.follow_ikp`).

    Returns
    -------
    Measurements
        ρ, ρ̇, ρ̈ and the measured Δρ per joint and sample (mm, s), the runs, and the pose
        where the file gives it.

    Raises
    ------
    InputError
        One line naming the row and column of the first problem: a missing column, a cell
        that is not a finite number, an unsorted or duplicate t, a pose with no real IKP on
        the branch.  Also, up front: a path that is not a regular file (``/dev/zero``, a
        FIFO, a folder) or a file larger than
        :data:`~orthoglide_cas.base.limits.MAX_MEASUREMENT_BYTES` (32 MiB).

    Examples
    --------
    >>> import tempfile, os
    >>> d = tempfile.mkdtemp()
    >>> p = os.path.join(d, "bad.csv")
    >>> _ = open(p, "w").write("t,rho1,rho2,rho3,drho1,drho2,drho3\\n0,1,2,3,4,5,x\\n")
    >>> read_measurements(p)
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.exceptions.InputError: bad.csv: row 1 (line 2), column 'drho3': not a
    number: 'x'
    """
    o, og, mech, joint_cols, pose_cols = _columns(robot)
    error_cols = tuple(f"d{j}" for j in joint_cols)
    max_bytes = limits.MAX_MEASUREMENT_BYTES  # read at the call: the limit can be lowered
    path = limits.check_input_file(check_path(path), max_bytes, "measurement file")
    name = path.name
    user_units = _parse_units(units)
    window = bounded_int(window, "window", 1)
    degree = bounded_int(degree, "degree", 1)
    try:
        with open(path, newline="", encoding="utf-8-sig") as fh:
            text = fh.read(max_bytes + 1)  # at most the limit, even if it grows
        if len(text) > max_bytes:
            raise InputError(f"{name}: measurement file larger than the limit of "
                             f"{max_bytes} bytes")
        rows = list(csv.reader(io.StringIO(text, newline="")))
    except csv.Error as exc:
        raise InputError(f"{name}: not a readable CSV file: {exc}") from None
    except OSError as exc:
        raise InputError(f"cannot read {path}: {exc.strerror or exc}") from None
    except UnicodeDecodeError:
        raise InputError(f"{name}: not a text CSV file") from None
    while rows and not any(c.strip() for c in rows[-1]):
        rows.pop()
    if not rows:
        raise InputError(f"{name}: empty file")
    columns, header_units = [], {}
    for j, cell in enumerate(rows[0]):
        m = _HEADER.match(cell)
        if not m:
            raise InputError(f"{name}: header (line 1), column {j + 1}: cannot read {show(cell)} "
                             "(expected a name such as drho1[um])")
        col = m.group(1).lower()
        if col in columns:
            raise InputError(f"{name}: header (line 1): duplicate column {show(col)}")
        columns.append(col)
        header_units[col] = m.group(2)
    has_rho = all(c in columns for c in joint_cols)
    has_xyz = all(c in columns for c in pose_cols)
    use_joints = has_rho or not has_xyz
    need = ["t", *(joint_cols if use_joints else pose_cols), *error_cols]
    for col in need:
        if col not in columns:
            raise InputError(f"{name}: header (line 1): missing column {show(col)} "
                             f"(need {_need_text(joint_cols, pose_cols)})")
    group_col = "trajectory" if "trajectory" in columns else None
    data = {c: np.empty(len(rows) - 1) for c in need}
    labels: list[str] = []
    for r, row in enumerate(rows[1:], start=1):
        if not any(c.strip() for c in row):
            raise InputError(f"{name}: row {r} (line {r + 1}): empty row")
        if len(row) != len(columns):
            raise InputError(f"{name}: row {r} (line {r + 1}): {len(row)} cells, "
                             f"header has {len(columns)}")
        for col in need:
            text = row[columns.index(col)].strip()
            try:
                value = float(text)
            except ValueError:
                raise InputError(f"{name}: row {r} (line {r + 1}), column {show(col)}: "
                                 f"not a number: {show(text)}") from None
            if not math.isfinite(value):
                raise InputError(f"{name}: row {r} (line {r + 1}), column {show(col)}: "
                                 f"not a finite number: {show(text)}")
            data[col][r - 1] = value
        labels.append(row[columns.index(group_col)].strip() if group_col else "")
    if len(rows) < 2:
        raise InputError(f"{name}: no data rows")
    for col in need:
        family = "t" if col == "t" else ("drho" if col in error_cols else
                                         ("rho" if col in joint_cols else "x"))
        unit = header_units.get(col) or user_units.get(col) or user_units.get(family)
        if family == "x" and not unit:
            unit = user_units.get("xyz")
        data[col] = data[col] * _factor(col, unit, name)
    runs: list[str] = []
    run = np.empty(len(labels), dtype=int)
    for i, lab in enumerate(labels):
        if lab not in runs:
            runs.append(lab)
        run[i] = runs.index(lab)
    t = data["t"]
    for k in range(len(runs)):
        rows_k = np.flatnonzero(run == k)
        dt = np.diff(t[rows_k])
        bad = np.flatnonzero(dt <= 0)
        if bad.size:
            i = int(rows_k[bad[0] + 1])
            what = "duplicate" if dt[bad[0]] == 0 else "unsorted"
            raise InputError(f"{name}: row {i + 1} (line {i + 2}), column 't': {what} time "
                             f"{t[i]:g} s after {t[rows_k[bad[0]]]:g} s"
                             + (f" in trajectory {runs[k]!r}" if runs[k] else ""))
    X = None
    if use_joints:
        rho = np.stack([data[c] for c in joint_cols])
        origin = f"{o.joint_span(joint_cols)} columns"
    else:
        X = np.stack([data[c] for c in pose_cols])
        rho, origin = o.pose_joints(og or mech, X, run, len(runs), mode, name, pose_cols)
    rhod = np.empty_like(rho)
    rhodd = np.empty_like(rho)
    for k in range(len(runs)):
        sel = run == k
        try:
            rhod[:, sel], rhodd[:, sel] = local_polynomial_derivatives(t[sel], rho[:, sel],
                                                                       window, degree)
        except InputError as exc:
            label = f"trajectory {runs[k]!r}" if runs[k] else "the data"
            raise InputError(f"{name}: {label}: {exc}") from None
    drho = np.stack([data[c] for c in error_cols])
    source = {"file": str(path), "rho": origin,
              "rates": f"local polynomial fit, degree {degree}, window {window} samples",
              "units_in": "t s, lengths mm (converted)", "robot": o.describe(og or mech)}
    return Measurements(t, rho, rhod, rhodd, drho, run, runs, source, joint_cols,
                        X if o.carries_pose else None, pose_cols)


def write_measurements(meas: Measurements, path, columns: str = "rho",
                       drho_unit: str = "um", mode=kin.DEFAULT_MODE,
                       robot: Robot = ORTHOGLIDE) -> Path:
    """Write measurements as a CSV :func:`read_measurements` reads (units in the header).

    ``columns="rho"`` writes the joints (rho1..3 for the Orthoglide), ``"xyz"`` the tool
    position (the Orthoglide's by its DKP, default assembly; another mechanism's from
    ``meas.X``, which simulated and pose data carry).  A mechanism's joint and pose columns
    are written without a unit (each variable in its own: mm for lengths, rad for angles).

    Parameters
    ----------
    meas : Measurements
    path : str or Path
        The CSV file to write (overwritten).
    columns : {"rho", "xyz"}, optional
        The position columns: the joints or the pose.
    drho_unit : {"m", "mm", "um", "µm"}, optional
        Unit of the error columns (default µm).
    mode : optional
        Not used: the Orthoglide's pose columns come from its DKP in the default assembly.
    robot : Orthoglide or Mechanism, optional
        The robot that names the columns and computes the Orthoglide's pose by its DKP.

    Returns
    -------
    Path
        ``path``.

    Examples
    --------
    >>> import tempfile, os
    >>> m = simulate_measurements(["T3"], samples=21, noise_um=0, seed=0)
    >>> p = write_measurements(m, os.path.join(tempfile.mkdtemp(), "m.csv"))
    >>> open(p).readline().strip()
    'trajectory,t[s],rho1[mm],rho2[mm],rho3[mm],drho1[um],drho2[um],drho3[um]'
    """
    o, og, mech, joint_cols, pose_cols = _columns(robot)
    path = Path(path)
    if drho_unit not in _LENGTH_UNITS:
        raise InputError(f"unknown unit {show(drho_unit)}; use one of {', '.join(_LENGTH_UNITS)}")
    f = 1.0 / _LENGTH_UNITS[drho_unit]
    if meas.rho.shape[0] != len(joint_cols):
        raise InputError(f"the measurements have {meas.rho.shape[0]} joints, "
                         f"{robot_name(robot)} has {len(joint_cols)}")
    if columns == "rho":
        pos, names = meas.rho, [f"{c}{o.position_unit}" for c in joint_cols]
    elif columns == "xyz":
        pos, names = (o.written_pose(og or mech, meas),
                      [f"{c}{o.position_unit}" for c in pose_cols])
    else:
        raise InputError(f"columns must be 'rho' or 'xyz', got {show(columns)}")
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["trajectory", "t[s]", *names,
                    *(f"d{c}[{drho_unit}]" for c in joint_cols)])
        for i in range(meas.n):
            w.writerow([meas.runs[meas.run[i]], repr(float(meas.t[i])),
                        *(repr(float(v)) for v in pos[:, i]),
                        *(repr(float(v * f)) for v in meas.drho[:, i])])
    return path


def simulate_measurements(trajectories=("T1", "T2", "T3", "T4", "T5"), model=PAPER_MODEL,
                          friction_mm: float = 0.0, noise_um: float = 20.0,
                          samples: int = 2001, seed: int = 0, k_unit: str = "m",
                          robot: Robot = ORTHOGLIDE, mode=None) -> Measurements:
    """Synthetic measurements: a known model plus Gaussian noise along the paper's circles.

    ``Δρ_i = model(ρ̇_i, ρ̈_i) / K_UNITS[k_unit] + friction_mm · sign(ρ̇_i) + N(0, noise)``
    (in mm), with exact rates from :func:`~orthoglide_cas.path.trajectory.joint_motion` on
    ``robot`` (the paper's Orthoglide by default, or any mechanism; ``mode`` its working
    mode).  ``trajectories`` are the paper's names (T1…T5, 3-D poses) or path objects in the
    robot's pose space (a :class:`~orthoglide_cas.path.trajectory.Circle`, ...).

    Parameters
    ----------
    trajectories : sequence of str or paths, optional
        The paper's names (``T1`` … ``T5``) or path objects; default all five.
    model : callable, optional
        ``model(rhod, rhodd)`` → Δρ in ``k_unit`` (default Eq. 12 with Eq. 13's constants).
    friction_mm : float, optional
        Amplitude of a Coulomb term ``sign(ρ̇_i)``, mm.
    noise_um : float, optional
        Standard deviation of the Gaussian noise, µm.
    samples : int, optional
        Uniform samples per run.
    seed : int, optional
        Seed of the noise generator.
    k_unit : {"m", "mm", "um"}, optional
        Unit of the model's output (default "m", Eq. 13's convention).
    robot : Orthoglide or Mechanism, optional
        The robot (default the paper's prototype).
    mode : optional
        A mechanism's working mode (None: its home's).

    Returns
    -------
    Measurements
        ``drho`` in mm, the exact rates, one run per trajectory; a mechanism's also carry the
        pose ``X``.

    Examples
    --------
    >>> m = simulate_measurements(["T1"], samples=11, noise_um=0.0)
    >>> m.drho.shape, m.runs
    ((3, 11), ['T1'])
    >>> round(float(m.drho[0, 0]), 6)    # k1 = 4e-5 m at rest
    0.04
    >>> from orthoglide_cas.mechanisms import LINEAR_DELTA
    >>> simulate_measurements(["T3"], samples=11, robot=LINEAR_DELTA).source["robot"]
    'linear_delta'
    """
    from orthoglide_cas.path.trajectory import paper_trajectory

    o, og, mech, joint_cols, pose_cols = _columns(robot)
    if isinstance(trajectories, str) or not hasattr(trajectories, "__iter__"):
        raise InputError(f"trajectories must be a list of names or paths, got "
                         f"{show(trajectories)}")
    trajectories = list(trajectories)
    rng = np.random.default_rng(seed)
    parts = []
    for name in trajectories:
        traj = name if hasattr(name, "position") else paper_trajectory(name)
        parts.append(o.motion(og or mech, traj, samples, mode))
    if not parts:
        raise InputError("no trajectories to simulate")
    t = np.concatenate([p.t for p in parts])
    rho = np.concatenate([p.rho for p in parts], axis=1)
    rhod = np.concatenate([p.rhod for p in parts], axis=1)
    rhodd = np.concatenate([p.rhodd for p in parts], axis=1)
    run = np.concatenate([np.full(p.t.size, i) for i, p in enumerate(parts)])
    drho = np.asarray(model(rhod, rhodd), dtype=float) / K_UNITS[k_unit]
    drho = drho + friction_mm * _sign(rhod) + rng.normal(0.0, noise_um * 1e-3, rhod.shape)
    runs = [getattr(n, "label", n) if not isinstance(n, str) else n for n in trajectories]
    source = {"rates": "exact (simulated)", "noise_um": noise_um,
              "friction_mm": friction_mm, "seed": seed, **o.simulated(og or mech, parts)}
    X = np.concatenate([p.X for p in parts], axis=1) if o.carries_pose else None
    return Measurements(t, rho, rhod, rhodd, drho, run, list(runs), source, joint_cols, X,
                        pose_cols)
