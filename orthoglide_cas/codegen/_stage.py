"""The ``reproduce`` stage: generated code in ``results/code/{c,python,octave}/``."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from orthoglide_cas.base.paper import LEG_LENGTH
from orthoglide_cas.base.paper import K as PAPER_K
from orthoglide_cas.codegen import (
    FUNCTION_NAMES,
    LANGUAGES,
    c_compiler,
    compile_c,
    operation_counts,
    programs,
    write,
)

__all__ = ["stage_codegen"]


def stage_codegen(out: Path, context: dict) -> list[str]:
    """Write the code of every function for the prototype (l = 310, Eq. 13 constants fixed).

    Where a C compiler exists, the C is also compiled and its Eq. 15 projection run along the
    trajectories of the Table 2 stage (if it ran), recording the largest normwise relative
    difference from the library's numpy path in ``context["codegen"]``.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     files = stage_codegen(Path(d), {"summary": []})
    >>> files[:2]
    ['code/c/orthoglide.h', 'code/c/orthoglide.c']
    """
    out = Path(out)
    files: list[str] = []
    for lang in LANGUAGES:
        for path in write(lang, out / "code" / lang, params="fixed"):
            files.append(path.relative_to(out).as_posix())
    counts = {p.spec.name: operation_counts(p) for p in programs(params="fixed")}
    # the defaults of write/programs: the prototype's l and Eq. 13, exact
    info: dict = {"params": "fixed", "l": LEG_LENGTH, "k": [str(v) for v in PAPER_K],
                  "functions": list(FUNCTION_NAMES), "files": files,
                  "operation_counts": counts}
    results = context.get("trajectory_results") or {}
    if c_compiler() is not None:
        info["c_check"] = _check_c(results)
        context["summary"].append(
            f"Generated code: {len(files)} files in code/ (C, Python, Octave); compiled C "
            f"Eq. 15 vs the library: max relative difference "
            f"{info['c_check']['max_relative_error']:.1e} over "
            f"{info['c_check']['samples']} samples.")
    else:
        context["summary"].append(f"Generated code: {len(files)} files in code/ (no C compiler "
                                  "here, the C was not compiled).")
    context["codegen"] = info
    return files


def _check_c(results: dict) -> dict:
    from orthoglide_cas.errors import trajectory_errors
    from orthoglide_cas.path.trajectory import joint_motion, paper_trajectory

    lib = compile_c(["projection"], params="fixed")
    worst, samples = 0.0, 0
    names = sorted(results) if results else ["T3"]
    for name in names:
        res = results.get(name)
        motion = joint_motion(paper_trajectory(name), samples=res.samples if res else 201)
        res = res or trajectory_errors(motion)
        *dx, status = lib.projection(*motion.X, *motion.Xd, *motion.Xdd)
        samples += motion.t.size
        if status:
            return {"status": int(status), "max_relative_error": float("nan"),
                    "samples": samples}
        ref = res.series["dX"] / res.scale
        err = np.max(np.abs(np.vstack(dx) - ref), axis=0) / np.max(np.abs(ref), axis=0)
        worst = max(worst, float(np.max(err)))
    return {"status": 0, "max_relative_error": worst, "samples": samples,
            "trajectories": names}
