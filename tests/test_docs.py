"""The documentation builds warning-free (``sphinx-build -W -b html docs <tmp>``), loads nothing
from the network, documents each public object once on a page of its own, and shows the
examples' gallery."""

from __future__ import annotations

import importlib.util
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

#: The slow tier (`-m "not slow"` skips it).
pytestmark = pytest.mark.slow

ROOT = Path(__file__).resolve().parent.parent
DOCS = ROOT / "docs"
#: What the build needs (``pip install -e '.[docs]'``); sphinx-mathjax-offline's module name
#: has dashes, as its extension name does.
TOOLCHAIN = ("sphinx", "myst_parser", "numpydoc", "sphinx_gallery", "sphinx-mathjax-offline",
             "sphinx_copybutton")
MISSING = [m for m in TOOLCHAIN if importlib.util.find_spec(m) is None]
needs_toolchain = pytest.mark.skipif(
    bool(MISSING), reason=f"docs toolchain not installed: {', '.join(MISSING)} "
    "(pip install -e '.[docs]')")
#: A script loaded from elsewhere: an absolute or protocol-relative ``src``.
REMOTE_SCRIPT = re.compile(r"""<script[^>]*\ssrc=["']?(?:https?:)?//""", re.IGNORECASE)
#: Anything else a page would fetch from another host (stylesheets, fonts, images, frames).
REMOTE_ASSET = re.compile(r"""<(?:link|img|iframe)[^>]*\s(?:href|src)=["']?(?:https?:)?//""",
                          re.IGNORECASE)


def _gallery_conf():
    sys.path.insert(0, str(DOCS))
    try:
        import gallery_conf
    finally:
        sys.path.remove(str(DOCS))
    return gallery_conf


@pytest.fixture(scope="module")
def html(tmp_path_factory):
    """The docs, built once for the tests of this module."""
    if MISSING:
        pytest.skip(f"docs toolchain not installed: {', '.join(MISSING)}")
    tmp = tmp_path_factory.mktemp("docs")
    # offline: any fetch (an intersphinx inventory, an image) goes to a closed port, fails,
    # and is a warning that -W turns into an error; conf.py sets nitpicky (every reference
    # must resolve, from the local inventories of docs/_inv/)
    closed = "http://127.0.0.1:9"
    env = dict(os.environ, MPLBACKEND="Agg", PYTHONPATH=str(ROOT), http_proxy=closed,
               https_proxy=closed, HTTP_PROXY=closed, HTTPS_PROXY=closed, no_proxy="",
               NO_PROXY="")
    proc = subprocess.run(
        [sys.executable, "-m", "sphinx", "-W", "--keep-going", "-q", "-b", "html",
         "-d", str(tmp / "doctrees"), str(DOCS), str(tmp / "html")],
        cwd=ROOT, env=env, capture_output=True, text=True, timeout=900)
    assert proc.returncode == 0, proc.stderr[-5000:]
    # sphinx-gallery runs the examples in-process: a SystemExit would end the build early
    # with status 0, so check that it got to the end
    assert (tmp / "html" / "genindex.html").is_file() and (tmp / "html" / "objects.inv").is_file()
    return tmp / "html"


@needs_toolchain
def test_docs_build_without_warnings(html):
    for page in ("index", "getting-started", "reproducing", "api", "glossary", "errata"):
        assert (html / f"{page}.html").is_file(), page
    # every Markdown page in docs/ is reachable from the generated table of contents
    index = (html / "index.html").read_text()
    for md in DOCS.glob("*.md"):
        if md.stem != "index":
            assert f'href="{md.stem}.html"' in index, md.name
    assert 'href="_generated/gallery/index.html"' in index
    # the figures of the reproducing page were drawn and copied
    assert (html / "_images" / "fig3_workspace.png").is_file()


@needs_toolchain
def test_cli_reference_copy_buttons_and_source_links(html):
    """cli.md's reference is generated (docs/_ext/cli_reference.py), code blocks get a copy
    button, API pages link to their highlighted source (viewcode) and to Python's and numpy's
    pages (intersphinx, from docs/_inv/)."""
    from orthoglide_cas.cli import build_parser

    cli = (html / "cli.html").read_text(encoding="utf-8")
    assert "<!-- cli-reference -->" not in cli
    for action in build_parser()._actions:
        for name in getattr(action, "choices", None) or ():
            assert f'id="cli-{name}"' in cli or f'id="orthoglide-cas-{name}"' in cli, name
    assert 'id="cmdoption-orthoglide-cas-map-step"' in cli
    assert (html / "_static" / "copybutton.js").is_file()
    assert re.search(r'<script[^>]*src="_static/copybutton\.js', cli)
    # a name re-exported by kinematics is documented once, where it is defined (the
    # Orthoglide's closed-form rates), and its [source] link goes to that module
    from orthoglide_cas.kinematics import dx_drho

    page = (html / "_generated" / "api" / f"{dx_drho.__module__}.dx_drho.html").read_text()

    assert f"_modules/{dx_drho.__module__.replace('.', '/')}.html" in page
    assert 'href="https://numpy.org/doc/stable/reference/generated/numpy.ndarray.html' in page
    assert (html / "_modules" / "orthoglide_cas" / "kinematics.html").is_file()


@needs_toolchain
def test_no_page_loads_anything_from_the_network(html):
    pages = sorted(html.rglob("*.html"))
    assert len(pages) > 50
    for page in pages:
        text = page.read_text(encoding="utf-8")
        assert not REMOTE_SCRIPT.search(text), f"{page.relative_to(html)}: a remote script"
        assert not REMOTE_ASSET.search(text), f"{page.relative_to(html)}: a remote asset"


@needs_toolchain
def test_math_is_rendered_by_the_bundled_mathjax(html):
    page = (html / "errata.html").read_text(encoding="utf-8")
    assert 'class="math' in page  # MyST turned $...$ into math nodes
    assert re.search(r'<script[^>]*src="_static/mathjax/tex-chtml\.js"', page)
    assert (html / "_static" / "mathjax" / "tex-chtml.js").is_file()
    fonts = html / "_static" / "mathjax" / "output" / "chtml" / "fonts" / "woff-v2"
    assert any(fonts.glob("*.woff"))


def test_conf_takes_mathjax_from_the_package_not_a_cdn():
    conf = (DOCS / "conf.py").read_text()
    assert '"sphinx-mathjax-offline"' in conf  # it sets mathjax_path to its bundled copy
    assert not re.search(r"^mathjax_path\s*=", conf, re.MULTILINE)
    assert not re.search(r"""(https?:)?//[^\s"']*(cdn|mathjax)""", conf, re.IGNORECASE)


@needs_toolchain
def test_one_page_per_public_object_each_documented_once(html):
    api = html / "_generated" / "api"
    kinematics = api / "orthoglide_cas.kinematics.html"
    assert kinematics.is_file() and (api / "orthoglide_cas.kinematics.ikp.html").is_file()
    assert (api / "orthoglide_cas.path.trajectory.Circle.html").is_file()
    ids = []
    for page in [html / "api.html", *api.glob("*.html")]:
        ids += re.findall(r'<dt class="sig sig-object py" id="([^"]+)"', page.read_text())
    duplicates = sorted({i for i in ids if ids.count(i) > 1})
    assert not duplicates, duplicates[:10]
    # re-exports are links, not copies: og.ikp is documented as kinematics.solvers.ikp
    assert "orthoglide_cas.ikp" not in ids and "orthoglide_cas.kinematics.solvers.ikp" in ids
    assert "orthoglide_cas.kinematics.ikp" in ids
    index = (html / "api.html").read_text()
    assert "_generated/api/orthoglide_cas.kinematics.solvers.ikp.html" in index
    # no page near the size of the old single API page (740 KB and more)
    assert max(p.stat().st_size for p in api.glob("*.html")) < 300_000


@needs_toolchain
def test_the_gallery_shows_each_runnable_example(html):
    gallery_conf = _gallery_conf()
    gallery = html / "_generated" / "gallery"
    index = (gallery / "index.html").read_text()
    for script in sorted((ROOT / "examples").glob("*.py")):
        page = gallery / f"{script.stem}.html"
        if gallery_conf.gallery_problems(script):
            assert not page.exists(), script.name
            continue
        assert page.is_file(), script.name
        assert f'href="{script.stem}.html' in index, script.name
        text = page.read_text()
        assert 'class="sphx-glr-script-out' in text, f"{script.name}: no output shown"
        if "savefig" in script.read_text():
            assert re.search(rf'<img[^>]*sphx_glr_{script.stem}_001\.png', text), script.name
        thumb = html / "_images" / f"sphx_glr_{script.stem}_thumb.png"
        assert thumb.is_file(), script.name


@needs_toolchain
def test_gallery_hooks_show_each_image_an_example_wrote_once(tmp_path):
    """clean_output empties example-output/ before a run; the scraper shows new images only."""
    from sphinx_gallery.scrapers import ImagePathIterator

    gallery_conf = _gallery_conf()
    src = tmp_path / "src"
    out = src / "example-output"
    out.mkdir(parents=True)
    (src / "demo.py").write_text("print(1)\n")
    (out / "stale.png").write_bytes(b"old run")
    conf = {"src_dir": str(tmp_path), "examples_dirs": ["src"]}
    gallery_conf.clean_output(conf, "demo.py")
    assert not out.exists()  # a previous build's files are not shown as this run's
    out.mkdir()
    (out / "a.png").write_bytes(b"first")
    images = tmp_path / "images"
    images.mkdir()
    block_vars = {"src_file": str(src / "demo.py"),
                  "image_path_iterator": ImagePathIterator(images / "sphx_glr_demo_{0:03}.png")}
    scraper = gallery_conf.FileScraper()
    assert "sphx_glr_demo_001.png" in scraper(None, block_vars, conf)
    assert scraper(None, block_vars, conf) == ""  # shown once
    os.utime(out / "a.png", ns=(1, 10**18))  # written again by a later block
    assert "sphx_glr_demo_002.png" in scraper(None, block_vars, conf)
    assert (images / "sphx_glr_demo_002.png").read_bytes() == b"first"


def test_every_example_is_in_the_gallery():
    gallery_conf = _gallery_conf()
    problems = {p.name: gallery_conf.gallery_problems(p)
                for p in sorted((ROOT / "examples").glob("*.py"))}
    assert not any(problems.values()), {k: v for k, v in problems.items() if v}


def test_generated_pages_are_not_committed():
    """API stubs, the gallery and the figures are rebuilt by every build: git ignores them."""
    assert "docs/_generated/" in (ROOT / ".gitignore").read_text().splitlines()
    try:
        proc = subprocess.run(["git", "ls-files", "docs/_generated"], cwd=ROOT,
                              capture_output=True, text=True, timeout=60)
    except OSError:
        pytest.skip("no git")
    if proc.returncode != 0:
        pytest.skip("not a git checkout")
    assert proc.stdout.strip() == ""


# -- content: what the pages say is true of the package ------------------------------------

#: A `…` cell of the scope matrix.
_CODE = re.compile(r"`([^`]+)`")
_PAGE_LINK = re.compile(r"\]\(([A-Za-z0-9_-]+\.md)(?:#[^)]*)?\)")


def _matrix_rows() -> list[list[str]]:
    """The rows of every table of docs/scope.md whose header has 'command' and 'output'."""
    rows, header = [], None
    for line in (DOCS / "scope.md").read_text().splitlines():
        if not line.startswith("|"):
            header = None
            continue
        cells = [c.strip() for c in re.split(r"(?<!\\)\|", line.strip().strip("|"))]
        if header is None:
            header = cells
        elif not set(line) <= set("|-: "):
            rows.append(dict(zip(header, cells, strict=True)))
    return rows


def _writes_in_reproduce(name: str) -> bool:
    """Whether ``reproduce`` writes ``name`` (a path in its folder), by the stages' own lists."""
    import inspect

    from orthoglide_cas import plotting
    from orthoglide_cas.codegen import generate
    from orthoglide_cas.report import STAGES

    path = Path(name)
    if path.parts[0] == "figures":  # the figures stage draws these stems, PNG by default
        return path.suffix == ".png" and path.stem in {s for s, _ in plotting.FIGURES}
    if path.parts[0] == "code":  # code/<lang>/<file>, the files codegen generates
        return len(path.parts) == 3 and path.parts[2] in generate(path.parts[1])
    if name == "report.json":
        return True  # written by reproduce itself (orthoglide_cas.report.reproduce)
    sources = [inspect.getsource(inspect.getmodule(stage)) for stage in STAGES]
    return any(f'"{name}"' in src for src in sources)


def test_scope_matrix_names_only_what_exists():
    """Every command of the reproduction matrix parses with the CLI's parser, every output
    file is one that reproduce writes, every page exists; and every figure, table and
    equation of the paper has a row."""
    import argparse
    import shlex

    from orthoglide_cas.cli import build_parser

    rows = _matrix_rows()
    items = {r["item"] for r in rows}
    expected = ({f"Fig. {i}" for i in range(1, 10)} | {f"Eq. {i}" for i in range(1, 16)}
                | {"Table 1", "Table 2"})
    assert expected <= items, sorted(expected - items)
    parser = build_parser()
    subcommands = next(a for a in parser._actions
                       if isinstance(a, argparse._SubParsersAction)).choices
    commands = outputs = 0
    for r in rows:
        assert any(v in r["verdict"] for v in ("reproduced", "needs the measurements",
                                               "erratum", "out of scope")), r
        for cmd in _CODE.findall(r["command"]):
            argv = shlex.split(cmd)
            assert argv[0] == "orthoglide-cas", cmd
            assert argv[1] in subcommands, cmd
            if "--help" not in argv:
                parser.parse_args(argv[1:])  # SystemExit (a failure) on a bad option
            commands += 1
        for out in _CODE.findall(r["output"]):
            assert out.startswith("results/"), out
            assert _writes_in_reproduce(out.removeprefix("results/")), out
            outputs += 1
        for page in _PAGE_LINK.findall(r["page"]):
            assert (DOCS / page).is_file(), page
    assert commands >= 25 and outputs >= 20


def test_scope_matrix_figures_are_the_figure_stage_s():
    """Every figure the figures stage draws appears in the matrix (none is left unlisted)."""
    from orthoglide_cas import plotting

    text = (DOCS / "scope.md").read_text()
    for stem, _ in plotting.FIGURES:
        assert f"results/figures/{stem}.png" in text, stem


def test_no_page_or_metadata_points_outside_the_clone():
    """No doc page, README or CITATION.cff names a file beside the repository."""
    for path in [*DOCS.glob("*.md"), ROOT / "README.md", ROOT / "CITATION.cff"]:
        text = path.read_text()
        assert "shared/" not in text, path.name
        for page in _PAGE_LINK.findall(text):
            assert (DOCS / page).is_file() or (path.parent / page).is_file(), (path.name, page)


def test_the_paper_is_cited_with_its_authors():
    authors = ("Jha", "Chablat", "Rouillier", "Moroz")
    for page in ("index.md", "reproducing.md", "citing.md", "errata.md", "references.md"):
        text = (DOCS / page).read_text()
        assert all(a in text for a in authors) and "hal-01309190" in text, page
    import yaml

    cff = yaml.safe_load((ROOT / "CITATION.cff").read_text())
    assert cff["cff-version"] == "1.2.0" and cff["type"] == "software"
    assert {"message", "title", "authors"} <= set(cff)
    [paper] = cff["references"]
    assert [a["family-names"] for a in paper["authors"]] == list(authors)
    assert paper["year"] == 2016 and paper["type"] == "conference-paper"
    assert "Orthoglide 5-axis" in paper["title"]
    # the BibTeX of the citing page: two entries, balanced braces, the paper's authors
    bib = re.findall(r"```bibtex\n(.*?)```", (DOCS / "citing.md").read_text(), re.S)
    assert len(bib) == 2 and all(b.count("{") == b.count("}") for b in bib)
    assert "Jha, Ranjan and Chablat, Damien and Rouillier, Fabrice and Moroz, Guillaume" in bib[0]


def test_every_surname_cited_in_the_3rpr_page_is_in_the_references():
    refs = (DOCS / "references.md").read_text()
    text = (DOCS / "3rpr.md").read_text()
    for name in ("Innocenti", "Parenti-Castelli", "Wenger", "Chablat", "Zein"):
        if name in text:
            assert name in refs, name


def test_mechanisms_page_lists_every_toml_key():
    from orthoglide_cas.mechanism.toml import KEYS, REQUIRED

    page = (DOCS / "mechanisms.md").read_text()
    section = page[page.index("### Every key of a mechanism file"):]
    section = section[:section.index("\n### ", 5)]
    listed = {}
    for line in section.splitlines():
        m = re.match(r"\| `([a-z_]+)` \| [^|]+ \| (yes|no[^|]*) \|", line)
        if m:
            listed[m.group(1)] = m.group(2) == "yes"
    assert set(listed) == set(KEYS)
    assert {k for k, required in listed.items() if required} == set(REQUIRED)
