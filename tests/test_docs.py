"""The documentation builds warning-free: ``sphinx-build -W -b html docs <tmp>``."""

from __future__ import annotations

import importlib.util
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
MISSING = [m for m in ("sphinx", "myst_parser", "numpydoc") if importlib.util.find_spec(m) is None]


@pytest.mark.skipif(bool(MISSING), reason=f"docs toolchain not installed: {', '.join(MISSING)} "
                    "(pip install -e '.[docs]')")
def test_docs_build_without_warnings(tmp_path):
    env = dict(os.environ, MPLBACKEND="Agg", PYTHONPATH=str(ROOT))
    proc = subprocess.run(
        [sys.executable, "-m", "sphinx", "-W", "--keep-going", "-q", "-b", "html",
         "-d", str(tmp_path / "doctrees"), str(ROOT / "docs"), str(tmp_path / "html")],
        cwd=ROOT, env=env, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr[-5000:]
    html = tmp_path / "html"
    for page in ("index", "getting-started", "reproducing", "api"):
        assert (html / f"{page}.html").is_file(), page
    # every Markdown page in docs/ is reachable from the generated table of contents
    index = (html / "index.html").read_text()
    for md in (ROOT / "docs").glob("*.md"):
        if md.stem != "index":
            assert f'href="{md.stem}.html"' in index, md.name
    # the figures of the reproducing page were drawn and copied
    assert (html / "_images" / "fig3_workspace.png").is_file()
