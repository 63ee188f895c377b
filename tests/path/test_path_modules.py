"""The path layer's structure: the geometry stands alone, the feasibility decision imports it
(never :mod:`orthoglide_cas.path.trajectory`), and one meaning per name."""

from __future__ import annotations

import ast
import importlib
from pathlib import Path

import orthoglide_cas.path as path_pkg
from orthoglide_cas.base import numbers
from orthoglide_cas.path import trajectory

PATH_DIR = Path(path_pkg.__file__).parent


def _modules() -> dict[str, Path]:
    return {".".join(("orthoglide_cas", "path", *p.relative_to(PATH_DIR).with_suffix("").parts))
            .removesuffix(".__init__"): p for p in sorted(PATH_DIR.rglob("*.py"))}


def _imported(path: Path) -> set[str]:
    """Every module an import statement names, at the top or inside a function."""
    out = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            out |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module:
            out |= {node.module, *(f"{node.module}.{a.name}" for a in node.names)}
    return out


def test_trajectory_re_exports_the_geometry_itself():
    # a check on the package's layout itself: it reads the geometry's private modules, as
    # the other checks here read every module of the layer
    curves = importlib.import_module("orthoglide_cas.path._curves")
    time_law = importlib.import_module("orthoglide_cas.path._time_law")
    for name in curves.__all__:
        assert getattr(trajectory, name) is getattr(curves, name), name
    assert trajectory.QuinticTimeLaw is time_law.QuinticTimeLaw


def test_the_geometry_and_the_decision_do_not_import_trajectory():
    for name, path in _modules().items():
        if name != "orthoglide_cas.path.trajectory" and "projections" not in name:
            assert "orthoglide_cas.path.trajectory" not in _imported(path), name


def test_exact_fraction_means_one_thing():
    for name in _modules():
        module = importlib.import_module(name)
        if hasattr(module, "exact_fraction"):
            assert module.exact_fraction is numbers.exact_fraction, name


def _resolves_or_branches(path: Path) -> list[str]:
    """The ``resolve(...)``/``choose(...)`` calls and the ``og``/``mech`` ``is (not) None``
    tests of a module."""
    out = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Call) and getattr(node.func, "id", None) in ("resolve", "choose"):
            out.append(f"{node.func.id}() line {node.lineno}")
        elif (isinstance(node, ast.Compare) and getattr(node.left, "id", None) in ("og", "mech")
              and isinstance(node.ops[0], ast.Is | ast.IsNot)):
            out.append(f"{node.left.id} is (not) None line {node.lineno}")
    return out


def test_one_module_of_the_layer_chooses_the_route():
    """Only the dispatch ``_routes`` asks what the robot is; no stage branches on it."""
    found = {name: _resolves_or_branches(path) for name, path in _modules().items()}
    assert found.pop("orthoglide_cas.path._routes")
    assert not {name: hits for name, hits in found.items() if hits}


def test_the_stages_default_to_the_orthoglide_mechanism():
    from orthoglide_cas.mechanisms import ORTHOGLIDE
    from orthoglide_cas.mechanisms.orthoglide import PROTOTYPE
    from orthoglide_cas.path.feasibility import decide_path

    traj = trajectory.paper_trajectory("T3")
    motion = trajectory.joint_motion(traj, samples=3)
    assert motion.robot is ORTHOGLIDE and motion.mode == (1, 1, 1)
    record = trajectory.joint_motion(traj, samples=3, robot=PROTOTYPE)
    assert record.robot is PROTOTYPE and record.rho.tobytes() == motion.rho.tobytes()
    assert trajectory.check_limits(motion) == trajectory.check_limits(record)
    assert decide_path(traj) == decide_path(traj, None, PROTOTYPE)
