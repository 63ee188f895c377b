"""Helpers shared by the benchmark scripts: timing and the sections of docs/benchmarks.md."""

from __future__ import annotations

import statistics
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
BENCHMARKS_MD = ROOT / "docs" / "benchmarks.md"


def timed(fn, repeat: int = 5):
    """(median seconds, the last result) of ``repeat`` calls of ``fn``."""
    times, result = [], None
    for _ in range(repeat):
        start = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - start)
    return statistics.median(times), result


def median_time(fn, repeat: int = 5) -> float:
    """Median seconds of ``repeat`` calls of ``fn``."""
    return timed(fn, repeat)[0]


def write_section(heading: str, body: str, path: Path = BENCHMARKS_MD) -> None:
    """Replace the text under ``heading`` (up to the next ``## ``) by ``body``, or append it."""
    text = path.read_text()
    block = f"{heading}\n\n{body.strip()}\n"
    start = text.find(heading + "\n")
    if start < 0:
        text = text.rstrip("\n") + "\n\n" + block
    else:
        nxt = text.find("\n## ", start + len(heading))
        text = text[:start] + block + ("" if nxt < 0 else "\n" + text[nxt + 1:])
    path.write_text(text)
