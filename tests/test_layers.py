"""The package's layers (docs/architecture.md): every import goes down, none closes a cycle.

Imports inside functions count; only those under ``if TYPE_CHECKING:`` do not. The graph is
read from the sources with :mod:`ast`, so the test sees what an import at any time would do.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

import orthoglide_cas

PACKAGE = Path(orthoglide_cas.__file__).parent
#: The layers, lowest first; "" is the face (``orthoglide_cas/__init__.py``).
LAYERS = ("base", "algebra", "mechanism", "mechanisms", "kinematics", "path", "errors", "certify",
          "analysis", "codegen", "maps", "plotting", "report", "cli", "", "__main__")
MAX_LINES = 700


def _modules() -> dict[str, Path]:
    out = {}
    for path in PACKAGE.rglob("*.py"):
        parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts.pop()
        out[".".join(parts)] = path
    return out


MODULES = _modules()


def _type_checking(tree: ast.AST) -> set[int]:
    skip = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.If):
            test = node.test
            name = getattr(test, "id", None) or getattr(test, "attr", None)
            if name == "TYPE_CHECKING":
                skip |= {id(n) for stmt in node.body for n in ast.walk(stmt)}
    return skip


def _owner(name: str) -> str | None:
    while name and name not in MODULES:
        name = name.rpartition(".")[0]
    return name or None


def _imports(module: str, source: str | None = None) -> set[str]:
    """The package's modules that ``module`` imports (anywhere but under TYPE_CHECKING)."""
    path = MODULES[module]
    tree = ast.parse(path.read_text() if source is None else source)
    skip = _type_checking(tree)
    out = set()
    for node in ast.walk(tree):
        if id(node) in skip:
            continue
        if isinstance(node, ast.Import):
            out |= {_owner(a.name) for a in node.names if a.name.split(".")[0] == "orthoglide_cas"}
        elif isinstance(node, ast.ImportFrom):
            base = module.split(".") if path.name == "__init__.py" else module.split(".")[:-1]
            if node.level:
                base = base[: len(base) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            if target.split(".")[0] != "orthoglide_cas":
                continue
            for alias in node.names:
                sub = f"{target}.{alias.name}"
                out.add(sub if sub in MODULES else _owner(target))
    out.discard(None)
    out.discard(module)
    return out


GRAPH = {m: _imports(m) for m in MODULES}


def _layer(module: str) -> int:
    parts = module.split(".")
    return LAYERS.index(parts[1] if len(parts) > 1 else "")


def test_the_graph_is_read():
    """The parser sees the imports it must, and only those (a check on the test itself)."""
    source = "\n".join([
        "from typing import TYPE_CHECKING",
        "from orthoglide_cas.base import numbers",          # a module through its package
        "from . import angles",                              # relative, a sibling module
        "if TYPE_CHECKING:",
        "    from orthoglide_cas.report import reproduce",   # exempt
        "def f():",
        "    from orthoglide_cas.kinematics.solvers import ikp",  # inside a function: counted
        "    import orthoglide_cas.path.trajectory",
    ])
    assert _imports("orthoglide_cas.mechanism.toml", source) == {
        "orthoglide_cas.base.numbers", "orthoglide_cas.mechanism.angles",
        "orthoglide_cas.kinematics.solvers", "orthoglide_cas.path.trajectory"}
    assert "orthoglide_cas.mechanism" in GRAPH["orthoglide_cas.mechanisms.orthoglide"]
    assert len(GRAPH["orthoglide_cas"]) >= 10


@pytest.mark.parametrize("module", sorted(MODULES))
def test_imports_go_down(module):
    up = sorted(t for t in GRAPH[module] if _layer(t) > _layer(module))
    assert not up, f"{module} imports a layer above it: {up}"


def test_no_import_cycle():
    """Tarjan's strongly connected components of the import graph: all of size one."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    cycles = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in sorted(GRAPH[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                cycles.append(sorted(comp))

    for v in sorted(GRAPH):
        if v not in index:
            visit(v)
    assert not cycles, f"import cycles: {cycles}"


def test_no_library_module_imports_the_cli():
    users = sorted(m for m, deps in GRAPH.items()
                   if not m.startswith(("orthoglide_cas.cli", "orthoglide_cas.__main__"))
                   and any(d.startswith("orthoglide_cas.cli") for d in deps))
    assert not users, users


@pytest.mark.parametrize("module", sorted(MODULES))
def test_module_size(module):
    lines = MODULES[module].read_text().count("\n")
    assert lines <= MAX_LINES, f"{module}: {lines} lines (split it into private parts)"


def test_top_level_entries():
    """The folders of the layers, the face and ``__main__`` (and the PEP 561 marker)."""
    entries = sorted(p.name for p in PACKAGE.iterdir() if p.name != "__pycache__")
    python = [e for e in entries if e != "py.typed"]
    assert len(python) <= 16, python
    assert {e for e in entries if not e.endswith(".py") and e != "py.typed"} == \
        {layer for layer in LAYERS if layer not in ("", "__main__")}
