"""Time limits and forked children for the elimination engines.

An in-process engine (flint, sympy) runs in a forked child when a time limit is set, and is
killed past it; results come back as JSON text over a pipe (integers as decimal strings),
never pickled.  The cache's membership check runs the same way under its time budget.
"""

from __future__ import annotations

import contextlib
import contextvars
import json
import subprocess

from ..exceptions import InputError

__all__ = ["EliminationTimeout", "EngineError", "time_limit"]


class EliminationTimeout(TimeoutError):
    """An elimination ran past the time limit (:func:`time_limit` or ``timeout=``); the engine
    process was stopped."""


class EngineError(RuntimeError):
    """An external engine failed or printed something that is not a basis."""


_TIME_LIMIT: contextvars.ContextVar[float | None] = contextvars.ContextVar(
    "orthoglide_cas_elimination_time_limit", default=None)


@contextlib.contextmanager
def time_limit(seconds: float | None):
    """Within the block, every :func:`eliminate` call without its own ``timeout`` stops after
    ``seconds`` with :class:`EliminationTimeout` (``None``: no limit).

    Examples
    --------
    >>> import sympy as sp
    >>> from orthoglide_cas.elimination import eliminate
    >>> a, b = sp.symbols("a b")
    >>> with time_limit(60):
    ...     eliminate([a**2 - b, a - 3], [a]).generators
    (b - 9,)
    """
    if seconds is not None and not (isinstance(seconds, (int, float)) and seconds > 0):
        raise InputError(f"time limit must be a positive number of seconds, got {seconds!r}")
    token = _TIME_LIMIT.set(seconds)
    try:
        yield
    finally:
        _TIME_LIMIT.reset(token)


def _child(fn, args, conn):  # pragma: no cover - runs in the forked process
    try:
        basis, meth = fn(*args)[:2]
        conn.send_bytes(json.dumps({"basis": [[[list(m), str(c)] for m, c in p.items()]
                                              for p in basis], "method": meth}).encode())
    except BaseException as exc:  # noqa: BLE001 - reported to the parent
        conn.send_bytes(json.dumps({"error": f"{type(exc).__name__}: {exc}"[:500]}).encode())
    finally:
        conn.close()


def _run_in_process(fn, polys, names, n_elim, method, timeout):
    """Run an in-process engine; with a time limit, in a forked child that is killed past it.

    The result comes back as JSON text over a pipe (integers as decimal strings), not pickled.
    """
    if timeout is None:
        return fn(polys, names, n_elim, method)[:2]
    import multiprocessing as mp

    ctx = mp.get_context("fork")
    parent, child = ctx.Pipe(duplex=False)
    proc = ctx.Process(target=_child, args=(fn, (polys, names, n_elim, method), child),
                       daemon=True)
    proc.start()
    child.close()
    try:
        if not parent.poll(timeout):
            raise subprocess.TimeoutExpired("elimination", timeout)
        data = json.loads(parent.recv_bytes().decode())
    except EOFError:
        raise EngineError("the elimination process died") from None
    finally:
        if proc.is_alive():
            proc.kill()
        proc.join()
        parent.close()
    if "error" in data:
        raise EngineError(data["error"])
    basis = [{tuple(m): int(c) for m, c in p} for p in data["basis"]]
    return basis, data["method"]


_OVER_BUDGET = object()


def _budget_child(fn, args, conn):  # pragma: no cover - runs in the forked process
    try:
        conn.send_bytes(json.dumps({"answer": fn(*args)}).encode())
    finally:
        conn.close()


def _with_budget(fn, args, seconds: float):
    """``fn(*args)`` (a JSON-able answer) in a forked child killed after ``seconds``."""
    import multiprocessing as mp

    ctx = mp.get_context("fork")
    parent, child = ctx.Pipe(duplex=False)
    proc = ctx.Process(target=_budget_child, args=(fn, args, child), daemon=True)
    proc.start()
    child.close()
    try:
        if not parent.poll(seconds):
            return _OVER_BUDGET
        return json.loads(parent.recv_bytes().decode())["answer"]
    except (EOFError, KeyError, ValueError):
        return _OVER_BUDGET
    finally:
        if proc.is_alive():
            proc.kill()
        proc.join()
        parent.close()
