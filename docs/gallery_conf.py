"""The sphinx-gallery side of these pages: which examples it runs, and how their files are shown.

``conf.py`` copies the scripts of ``examples/`` that sphinx-gallery can run
(:func:`gallery_problems` finds none to report) into ``_generated/gallery-src/``, with the
gallery's header, and sphinx-gallery runs them from there: its working directory is that
folder, so the ``example-output/`` files the scripts write never land in ``examples/``.

The scripts save their figures with matplotlib's object API (``Figure.savefig``), never with
pyplot, so sphinx-gallery's matplotlib scraper sees none of them. Instead:

* :func:`clean_output` (a ``reset_modules`` hook) empties ``example-output/`` before each
  example runs;
* :class:`FileScraper` (an ``image_scrapers`` entry) shows the images the example wrote
  there, oldest first, as the matplotlib scraper would show a figure;
* :func:`reset_argv` gives an example the arguments of :data:`EXTRA_ARGS`.

``conf.py`` names these by string (``"gallery_conf.reset_argv"``), as sphinx-gallery asks,
so that its configuration stays picklable. Importing this module has no side effects.
"""

from __future__ import annotations

import ast
import re
import shutil
from pathlib import Path

#: The folder, in an example's working directory, that the examples write into.
OUTPUT = "example-output"
#: Image files shown on an example's page.
IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg", ".gif")
#: Extra command-line arguments of an example when the gallery runs it (file name -> args).
EXTRA_ARGS = {
    # the figures at the resolution of the reproducing page (the script's default is 110)
    "paper_figures.py": ["--dpi", "90"],
}
#: The thumbnail of an example that draws no figure of its own (file name -> image, relative to
#: ``docs/``): a figure of the build (``_generated/figures/``, drawn before the gallery runs)
#: that shows what the example computes; without one sphinx-gallery shows a placeholder.
THUMBNAILS = {
    # proves the Table 2 errors (max |ΔX_i| over t) of a paper circle: Fig. 9's quantities
    "certify_trajectory.py": "_generated/figures/fig9_cartesian_errors.png",
    # generates the IKP, the rates and Eq. 15 of the joint motion as C
    "export_c.py": "_generated/figures/fig6_joint_motion.png",
    # Eq. 12's joint errors with other k's: Fig. 8's quantities
    "new_circle_other_k.py": "_generated/figures/fig8_joint_errors.png",
    # how close the circles come to det A = 0: Fig. 3's singular sheets and circles
    "singularity_margin.py": "_generated/figures/fig3_workspace.png",
}
_UNDERLINE = re.compile(r"^([=\-~^\"'`#*+])\1{2,}\s*$")


def gallery_problems(path) -> list[str]:
    """Why sphinx-gallery cannot show and run the script ``path`` as it is (empty: it can).

    * its docstring must open with a reStructuredText title (a line, then ``===`` under it):
      the gallery takes the page title and the thumbnail's text from it;
    * it must not raise ``SystemExit`` (``raise SystemExit(main())``, ``sys.exit``): the
      gallery runs the script as ``__main__`` inside the Sphinx process, and ``SystemExit(0)``
      ends that process with status 0 in the middle of the build;
    * it must not index ``__doc__``: the gallery runs the code with ``__doc__ == ""`` (the
      docstring is shown as text), so ``__doc__.splitlines()[0]`` raises ``IndexError``
      (``__doc__.partition("\\n")[0]`` gives the first line, or ``""``).

    Examples
    --------
    >>> import tempfile
    >>> script = Path(tempfile.mkdtemp()) / "demo.py"
    >>> _ = script.write_text('\"\"\"A title\\n=======\\n\\nText.\"\"\"\\nprint(1)\\n')
    >>> gallery_problems(script)
    []
    >>> _ = script.write_text('\"\"\"No title.\"\"\"\\nraise SystemExit(0)\\n')
    >>> [p.split(":")[0] for p in gallery_problems(script)]
    ['no title', 'raises SystemExit']
    """
    text = Path(path).read_text(encoding="utf-8")
    tree = ast.parse(text)
    problems = []
    doc = ast.get_docstring(tree, clean=False) or ""
    lines = doc.lstrip("\n").splitlines()
    if not (len(lines) >= 2 and lines[0].strip() and _UNDERLINE.match(lines[1])
            and len(lines[1].rstrip()) >= len(lines[0].rstrip())):
        problems.append("no title: the docstring must start with a title line and a "
                        "'=' underline at least as long")
    body = tree.body[1:] if doc else tree.body
    names, indexes_doc = set(), False
    for stmt in body:
        for node in ast.walk(stmt):
            if isinstance(node, ast.Name):
                names.add(node.id)
            elif isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name):
                names.add(f"{node.value.id}.{node.attr}")
            elif isinstance(node, ast.Subscript):
                indexes_doc |= _indexes_doc(node.value)
    if names & {"SystemExit", "sys.exit", "exit"}:
        problems.append("raises SystemExit: end with `main()`, not `raise SystemExit(main())`")
    if indexes_doc:
        problems.append('indexes __doc__: the gallery runs the code with __doc__ == "", '
                        'so use __doc__.partition("\\n")[0], not __doc__.splitlines()[0]')
    return problems


def staged_text(path) -> str:
    """The script ``path`` as the gallery runs it: as written, plus the thumbnail line of
    :data:`THUMBNAILS` (``# sphinx_gallery_thumbnail_path = ...``) if it has one.

    Examples
    --------
    >>> import tempfile
    >>> script = Path(tempfile.mkdtemp()) / "export_c.py"
    >>> _ = script.write_text("print(1)\\n")
    >>> staged_text(script).splitlines()[-1]
    '# sphinx_gallery_thumbnail_path = "_generated/figures/fig6_joint_motion.png"'
    """
    path = Path(path)
    text = path.read_text(encoding="utf-8")
    thumb = THUMBNAILS.get(path.name)
    if thumb and "sphinx_gallery_thumbnail" not in text:
        text = text.rstrip("\n") + f'\n\n# sphinx_gallery_thumbnail_path = "{thumb}"\n'
    return text


def _indexes_doc(value) -> bool:
    """``__doc__[i]`` or ``__doc__.split...()[i]``: an IndexError when ``__doc__ == ""``."""
    if isinstance(value, ast.Name):
        return value.id == "__doc__"
    if (isinstance(value, ast.Call) and isinstance(value.func, ast.Attribute)
            and value.func.attr in ("split", "splitlines", "rsplit")):
        return any(isinstance(n, ast.Name) and n.id == "__doc__" for n in ast.walk(value.func))
    return False


def reset_argv(gallery_conf, script_vars) -> list[str]:
    """``sys.argv[1:]`` for an example run by the gallery: :data:`EXTRA_ARGS`, else none."""
    return list(EXTRA_ARGS.get(Path(script_vars["src_file"]).name, []))


def _output(src_file) -> Path:
    # sphinx-gallery runs an example in the folder of its (copied) source file
    return Path(src_file).resolve().parent / OUTPUT


def clean_output(gallery_conf, fname) -> None:
    """Empty ``example-output/`` before an example runs (``fname`` is None between folders).

    sphinx-gallery passes the example's file name only; its folder is one of the gallery's
    ``examples_dirs`` (relative to the Sphinx source folder).
    """
    if fname is None:
        return
    dirs = gallery_conf["examples_dirs"]
    for folder in [dirs] if isinstance(dirs, str) else dirs:
        script = Path(gallery_conf["src_dir"]) / folder / Path(fname).name
        if script.is_file():
            out = _output(script)
            shutil.rmtree(out, ignore_errors=True)
            FileScraper.shown.pop(str(out), None)


class FileScraper:
    """Show the images an example wrote into ``example-output/`` (each once, oldest first)."""

    #: output folder -> (image, modification time) already shown: an example may have
    #: several code blocks, and a file written again is shown again
    shown: dict[str, set[tuple[str, int]]] = {}

    def __repr__(self) -> str:  # stable: sphinx-gallery hashes its configuration
        return "FileScraper"

    def __call__(self, block, block_vars, gallery_conf) -> str:
        from sphinx_gallery.scrapers import figure_rst

        out = _output(block_vars["src_file"])
        if not out.is_dir():
            return ""
        seen = self.shown.setdefault(str(out), set())
        found = {(str(p), p.stat().st_mtime_ns) for p in out.rglob("*")
                 if p.suffix.lower() in IMAGE_SUFFIXES}
        new = sorted(found - seen, key=lambda item: (item[1], item[0]))  # oldest first
        images = []
        for key in new:
            seen.add(key)
            path = Path(key[0])
            target = Path(block_vars["image_path_iterator"].next()).with_suffix(path.suffix)
            shutil.copyfile(path, target)
            images.append(str(target))
        return figure_rst(images, gallery_conf["src_dir"])


#: The instance ``conf.py`` names (``"gallery_conf.file_scraper"``).
file_scraper = FileScraper()
