"""Every script in examples/ runs headless (MPLBACKEND=Agg), exits 0, and writes what it says."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

#: The slow tier (`-m "not slow"` skips it).
pytestmark = pytest.mark.slow

EXAMPLES = sorted((Path(__file__).resolve().parent.parent / "examples").glob("*.py"))
ROOT = Path(__file__).resolve().parent.parent
#: Smaller settings for the slowest defaults, to keep the suite fast; every code path still runs.
FAST_ARGS = {
    "paper_figures.py": ["--dpi", "40", "--samples", "201",
                         "--only", "fig3_workspace", "fig6_joint_motion"],
}


def test_there_are_at_least_five_examples():
    assert len(EXAMPLES) >= 5


@pytest.mark.parametrize("script", EXAMPLES, ids=lambda p: p.name)
def test_example_runs(script, tmp_path):
    env = dict(os.environ, MPLBACKEND="Agg", PYTHONPATH=str(ROOT))
    args = FAST_ARGS.get(script.name, [])
    proc = subprocess.run([sys.executable, str(script), *args], cwd=tmp_path, env=env,
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert "Traceback" not in proc.stderr
    assert proc.stdout.strip()
    # every output file the script names exists and is not empty
    for name in re.findall(r"(example-output/[\w./-]+\.(?:png|svg|pdf|c|h))", proc.stdout):
        path = tmp_path / name
        assert path.is_file() and path.stat().st_size > 0, name


def test_every_example_has_a_docstring_and_a_main():
    for script in EXAMPLES:
        text = script.read_text()
        assert text.startswith('"""'), script.name
        assert 'if __name__ == "__main__":' in text, script.name


def test_custom_trajectory_figures_are_not_titled_as_the_papers(tmp_path, monkeypatch):
    """custom_trajectory.py draws the paper's layouts for its own paths: its titles must not
    claim to be the paper's Fig. 6 or Fig. 9."""
    import importlib.util

    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    titles = []
    monkeypatch.setattr(Figure, "savefig", lambda fig, *a, **k: titles.append(fig.get_suptitle()))
    spec = importlib.util.spec_from_file_location("custom_trajectory",
                                                  ROOT / "examples" / "custom_trajectory.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    assert module.main(["--out", str(tmp_path)]) == 0
    assert len(titles) == 2
    for title in titles:
        assert not re.match(r"Fig\. \d", title), title
        assert "yz circle" in title and "segment" in title
