"""Sphinx configuration: MyST Markdown pages, numpydoc docstrings, autodoc; built with ``-W``.

Two things are generated at build time so that pages written later appear without editing
this file, and pages not written yet never break the build:

* the table of contents of ``index.md`` (the ``<!-- toctree -->`` marker): every page that
  exists, in :data:`PAGE_ORDER` first, then any other page alphabetically;
* the module list of ``api.md`` (the ``<!-- api-modules -->`` marker): every public module of
  ``orthoglide_cas`` that imports, in :data:`MODULE_ORDER` first, then the others.

The figures shown in ``reproducing.md`` are drawn by :func:`orthoglide_cas.plotting.save_figures`
into ``_generated/figures/`` when the build starts (a few seconds).
"""

from __future__ import annotations

import importlib
import pkgutil
import re
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

import orthoglide_cas  # noqa: E402

project = "orthoglide-cas"
author = "the orthoglide-cas developers"
copyright = "2026, the orthoglide-cas developers"  # noqa: A001
release = version = orthoglide_cas.__version__

extensions = [
    "myst_parser",
    "sphinx.ext.autodoc",
    "sphinx.ext.mathjax",
    "numpydoc",
]
source_suffix = {".md": "markdown", ".rst": "restructuredtext"}  # .rst: autosummary asks
root_doc = "index"
exclude_patterns = ["_build", "_generated/*.md", "Thumbs.db", ".DS_Store"]
myst_enable_extensions = ["dollarmath", "amsmath", "colon_fence", "deflist"]
myst_heading_anchors = 3
html_theme = "alabaster"
html_title = f"orthoglide-cas {release}"
pygments_style = "sphinx"

autodoc_default_options = {"members": True, "member-order": "bysource"}
autodoc_typehints = "none"
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False

#: Pages in reading order; pages that do not exist (yet) are left out, others are appended.
PAGE_ORDER = [
    "getting-started", "model", "reproducing", "eliminations", "certification", "codegen",
    "design-tools", "mechanisms", "guarantees", "errata", "api", "benchmarks",
]
#: Modules in reading order (the data flow of DESIGN.md); others are appended.
MODULE_ORDER = [
    "orthoglide_cas.model", "orthoglide_cas.expressions", "orthoglide_cas.kinematics",
    "orthoglide_cas.trajectory", "orthoglide_cas.feasibility", "orthoglide_cas.errors", "orthoglide_cas.elimination",
    "orthoglide_cas.singularity", "orthoglide_cas.projections", "orthoglide_cas.certify",
    "orthoglide_cas.codegen", "orthoglide_cas.fitting", "orthoglide_cas.accuracy_map",
    "orthoglide_cas.placement", "orthoglide_cas.distributed", "orthoglide_cas.plotting",
    "orthoglide_cas.paper", "orthoglide_cas.report", "orthoglide_cas.cache",
    "orthoglide_cas.cli", "orthoglide_cas.exceptions",
]


def existing_pages() -> list[str]:
    """Page names (no suffix) of the Markdown pages in this folder, reading order first."""
    found = {p.stem for p in HERE.glob("*.md") if p.stem != "index"}
    ordered = [p for p in PAGE_ORDER if p in found]
    return ordered + sorted(found - set(ordered))


def public_modules() -> tuple[list[str], list[str]]:
    """(importable public modules, public modules that failed to import)."""
    names = []
    for info in pkgutil.walk_packages(orthoglide_cas.__path__, "orthoglide_cas."):
        parts = info.name.split(".")
        if any(p.startswith("_") for p in parts[1:]):
            continue
        names.append(info.name)
    ordered = [m for m in MODULE_ORDER if m in names]
    names = ordered + sorted(set(names) - set(ordered))
    ok, failed = [], []
    for name in names:
        try:
            importlib.import_module(name)
        except Exception:  # noqa: BLE001 - a module mid-edit must not break the docs
            failed.append(name)
        else:
            ok.append(name)
    return ok, failed


def _toctree() -> str:
    return "\n".join(["```{toctree}", ":maxdepth: 2", ":caption: Contents", "",
                      *existing_pages(), "```"])


def _api_modules() -> str:
    ok, failed = public_modules()
    lines = []
    for name in ok:
        lines += [f"## `{name}`", "", "```{eval-rst}", f".. automodule:: {name}",
                  "   :members:", "```", ""]
    if failed:
        lines += ["```{note}", "Not importable when these pages were built: "
                  + ", ".join(f"`{m}`" for m in failed) + ".", "```", ""]
    return "\n".join(lines)


_UNDERLINE = re.compile(r"^(-{3,}|={3,}|~{3,})\s*$")
_BARS = re.compile(r"(?<![\\|])\|([^|\s][^|]*?)\|(?!\|)")


def _plain_docstring(app, what, name, obj, options, lines):
    """Make numpydoc-style text safe for docutils inside one page.

    * Section titles of *module* docstrings (numpydoc only rewrites those of functions and
      classes) become rubrics: several modules on one page would otherwise repeat the section
      id ``examples`` and nest sections inside directives.
    * ``|x|`` written for an absolute value is not a substitution reference: escape the bars
      (outside doctest blocks and literal blocks).
    """
    out: list[str] = []
    i = 0
    in_doctest = in_literal = False
    while i < len(lines):
        line = lines[i]
        stripped = line.strip()
        if not stripped:
            in_doctest = False
            out.append(line)
            i += 1
            continue
        if in_literal and line[:1] in (" ", "\t"):
            out.append(line)
            i += 1
            continue
        in_literal = False
        if stripped.startswith(">>>"):
            in_doctest = True
        nxt = lines[i + 1] if i + 1 < len(lines) else ""
        if (what == "module" and not in_doctest and _UNDERLINE.match(nxt.strip())
                and len(nxt.strip()) >= len(stripped) and not _UNDERLINE.match(stripped)):
            if out and out[-1].strip():
                out.append("")
            out += [f".. rubric:: {stripped}", ""]
            i += 2
            continue
        if not in_doctest:
            line = _BARS.sub(r"\\|\1\\|", line)
            if stripped.endswith("::"):
                in_literal = True
        out.append(line)
        i += 1
    lines[:] = out


def _source_read(app, docname, source):
    if docname == "index":
        source[0] = source[0].replace("<!-- toctree -->", _toctree())
    elif docname == "api":
        source[0] = source[0].replace("<!-- api-modules -->", _api_modules())


def _draw_figures(app):
    from orthoglide_cas.plotting import save_figures, xi_polynomial

    # as `reproduce` draws them: Fig. 3 with the eliminated xi(X) behind the det(A) sheets
    save_figures(HERE / "_generated" / "figures", "png", dpi=90, progress=False,
                 polynomial=xi_polynomial())


def setup(app):
    app.connect("builder-inited", _draw_figures)
    app.connect("source-read", _source_read)
    app.connect("autodoc-process-docstring", _plain_docstring, priority=600)
    return {"parallel_read_safe": True}
