"""What the documentation's build relies on, checked without building it (fast): cross-references
from local inventories only (``nitpicky``), the command-line reference generated from the
parser, the math of the pages written as math, and numpydoc sections on the public functions.

The build itself (``sphinx -W``, nitpicky, with the network unreachable) is
``tests/test_docs.py``'s ``html`` fixture: one build serves all the tests that read its pages.
"""

from __future__ import annotations

import argparse
import importlib.util
import posixpath
import re
import sys
from pathlib import Path

import pytest

#: The slow tier (`-m "not slow"` skips it).
pytestmark = pytest.mark.slow

ROOT = Path(__file__).resolve().parent.parent
DOCS = ROOT / "docs"
MISSING = [m for m in ("sphinx", "numpydoc") if importlib.util.find_spec(m) is None]
needs_sphinx = pytest.mark.skipif(bool(MISSING), reason=f"not installed: {MISSING}")
#: Unicode combining dot above / diaeresis (ρ̇, ρ̈): rendered displaced; the pages use $\dot\rho$.
COMBINING_DOTS = re.compile("[\u0307\u0308]")
MATH_PAGES = ("model.md", "mechanisms.md", "3rpr.md", "reproducing.md", "certification.md",
              "codegen.md", "benchmarks.md")

#: Public functions whose docstrings still lack a Parameters or Returns section (numpydoc's
#: PR01, RT01), listed in tests/docstring_gaps.txt. The list may only shrink: a function
#: documented since must leave it, and a new public function must not need it.
GAPS_FILE = ROOT / "tests" / "docstring_gaps.txt"
KNOWN_GAPS = frozenset(line.strip() for line in GAPS_FILE.read_text(encoding="utf-8").splitlines()
                       if line.strip() and not line.startswith("#"))


def _conf():
    sys.path.insert(0, str(DOCS))
    try:
        spec = importlib.util.spec_from_file_location("docs_conf", DOCS / "conf.py")
        conf = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(conf)
    finally:
        sys.path.remove(str(DOCS))
    return conf


def _cli_reference():
    sys.path.insert(0, str(DOCS / "_ext"))
    try:
        import cli_reference
    finally:
        sys.path.remove(str(DOCS / "_ext"))
    return cli_reference


def _load(path: Path) -> dict:
    from sphinx.util.inventory import InventoryFile

    with open(path, "rb") as fh:
        inventory = InventoryFile.load(fh, "https://example.org", posixpath.join)
    return getattr(inventory, "data", inventory)


@needs_sphinx
def test_cross_references_come_from_local_inventories_only():
    conf = _conf()
    assert conf.nitpicky is True
    assert "sphinx.ext.intersphinx" in conf.extensions and "sphinx.ext.viewcode" in conf.extensions
    assert set(conf.intersphinx_mapping) >= {"python", "numpy", "sympy", "flint", "matplotlib"}
    for name, (url, inventory) in conf.intersphinx_mapping.items():
        assert url.startswith("https://"), name  # where the links point
        path = Path(inventory)  # what is read: a file of this tree, never an address
        assert path.is_absolute() and path.is_file(), (name, inventory)
        assert DOCS in path.parents, (name, inventory)
    expected = {"python": ("py:class", "fractions.Fraction"),
                "numpy": ("py:class", "numpy.ndarray"),
                "sympy": ("py:class", "sympy.core.expr.Expr"),
                "flint": ("py:class", "flint.types.arb.arb"),
                "matplotlib": ("py:class", "matplotlib.figure.Figure")}
    for name, (role, obj) in expected.items():
        data = _load(Path(conf.intersphinx_mapping[name][1]))
        assert obj in data[role], (name, obj)


@needs_sphinx
def test_plain_text_inventories_are_well_formed():
    """Each line of a ``_inv/*.txt`` inventory: name, domain:role, priority, uri, dispname."""
    line = re.compile(r"^\S+ py:(module|class|function|method|attribute|data|exception) -?\d+ "
                      r"\S+ .+$")
    for source in sorted((DOCS / "_inv").glob("*.txt")):
        lines = source.read_text(encoding="utf-8").splitlines()
        assert lines[0] == "# Sphinx inventory version 2", source.name
        body = [x for x in lines[4:] if x.strip()]
        assert body, source.name
        bad = [x for x in body if not line.match(x)]
        assert not bad, (source.name, bad)


def test_cli_reference_shows_every_subcommand_and_option():
    """Checked against each subcommand's own ``--help``, not against the generator's walk."""
    from orthoglide_cas.cli import build_parser

    parser = build_parser()
    text = _cli_reference().cli_reference(parser)
    subs = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    assert len(subs.choices) >= 10
    for name, sub in subs.choices.items():
        assert f"## `orthoglide-cas {name}`" in text, name
        section = text.split(f"## `orthoglide-cas {name}`", 1)[1].split("\n## ", 1)[0]
        assert f".. program:: orthoglide-cas {name}" in section, name
        helptext = sub.format_help()
        # the options --help lists: a line "  --name METAVAR   help" (its invocation part)
        options = {o for line in helptext.splitlines() if re.match(r"^ {2}-", line)
                   for o in re.findall(r"(?<![\w-])(--?[a-z][a-z0-9-]*)",
                                       re.split(r"\s{2,}", line.strip())[0])}
        assert options, name
        for option in options:
            assert re.search(rf"^\.\. option:: (.*, )?{re.escape(option)}\b", section,
                             re.MULTILINE), (name, option)
        usage = " ".join(sub.format_usage().split())
        assert usage in " ".join(section.split()), name


def test_cli_reference_escapes_markup():
    ref = _cli_reference()
    parser = argparse.ArgumentParser(prog="demo")
    sub = parser.add_subparsers(dest="command")
    p = sub.add_parser("go", help="go", description="a *b* `c` d_ |e|")
    p.add_argument("--x", help="see --y and *z*")
    text = ref.cli_reference(parser)
    assert r"a \*b\* \`c\` d\_ \|e\|" in text
    assert r"see ``--y`` and \*z\*" in text


@pytest.mark.parametrize("page", MATH_PAGES)
def test_dotted_symbols_are_written_as_math(page):
    text = (DOCS / page).read_text(encoding="utf-8")
    lines = [f"{i}: {x}" for i, x in enumerate(text.splitlines(), 1) if COMBINING_DOTS.search(x)]
    assert not lines, lines[:5]


def test_dollar_math_is_enabled_for_the_pages():
    text = (DOCS / "conf.py").read_text(encoding="utf-8")
    assert re.search(r"myst_enable_extensions = \[[^\]]*\"dollarmath\"", text)


def test_every_example_has_a_figure_for_its_thumbnail():
    """An example that draws no figure has a thumbnail in gallery_conf.THUMBNAILS, one of the
    figures the build draws (sphinx-gallery would show a placeholder)."""
    sys.path.insert(0, str(DOCS))
    try:
        import gallery_conf
    finally:
        sys.path.remove(str(DOCS))
    from orthoglide_cas.plotting import FIGURES

    drawn = {f"_generated/figures/{stem}.png" for stem, _ in FIGURES}
    for script in sorted((ROOT / "examples").glob("*.py")):
        text = script.read_text(encoding="utf-8")
        if "savefig" in text or "save_figures" in text:
            continue
        thumb = gallery_conf.THUMBNAILS.get(script.name)
        assert thumb in drawn, (script.name, thumb)
        assert f'sphinx_gallery_thumbnail_path = "{thumb}"' in gallery_conf.staged_text(script)
    assert set(gallery_conf.THUMBNAILS) <= {p.name for p in (ROOT / "examples").glob("*.py")}


def _public_functions() -> list[str]:
    conf = _conf()
    return [f"{module}.{name}" for module in conf.API_MODULES
            for name in conf.API[module]["functions"]]


def _gaps(name: str) -> set[str]:
    """numpydoc's GL08 (no docstring), RT01 (no Returns) and PR01 (a parameter not in
    Parameters), private parameters (``_tree``, ``**_``) not counted."""
    from numpydoc.validate import validate

    gaps = set()
    for code, message in validate(name)["errors"]:
        if code == "PR01":
            names = re.findall(r"'([^']+)'", message)
            if all(n.lstrip("*").startswith("_") for n in names):
                continue
        if code in ("GL08", "PR01", "RT01"):
            gaps.add(code)
    return gaps


def test_gap_counting_ignores_private_parameters_only():
    def f(x, _tree=None):
        """Doc.

        Parameters
        ----------
        x : int
            A value.
        """
        return x

    def g(x, y):
        """Doc.

        Parameters
        ----------
        x : int
            A value.

        Returns
        -------
        int
            x.
        """
        return x

    sys.modules[__name__].f_private, sys.modules[__name__].g_missing = f, g
    assert _gaps(f"{__name__}.f_private") == {"RT01"}  # _tree is not asked for
    assert _gaps(f"{__name__}.g_missing") == {"PR01"}  # y is


@needs_sphinx
def test_public_functions_document_parameters_and_returns():
    missing = {name for name in _public_functions() if _gaps(name)}
    new = sorted(missing - KNOWN_GAPS)
    assert not new, f"public functions without Parameters/Returns (numpydoc): {new}"
    documented = sorted(KNOWN_GAPS - missing)
    assert not documented, ("documented now (or gone): remove from tests/docstring_gaps.txt: "
                            f"{documented}")
