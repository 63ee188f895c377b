"""Time limits and forked children for the elimination engines.

An in-process engine (flint, sympy) runs in a forked child when a time limit is set, and is
killed past it; results come back as JSON text over a pipe (integers as decimal strings),
never pickled.  The cache's membership check runs the same way under its time budget.
"""

from __future__ import annotations

import contextlib
import contextvars
import json
import signal
import subprocess
import time

from orthoglide_cas.base.exceptions import InputError

__all__ = ["EliminationTimeout", "EngineError", "time_limit", "remaining"]


class EliminationTimeout(TimeoutError):
    """An elimination ran past the time limit (:func:`time_limit` or ``timeout=``); the engine
    process was stopped."""


class EngineError(RuntimeError):
    """An external engine failed or printed something that is not a basis."""


#: ``(monotonic deadline, the limit in seconds as stated)`` of the enclosing :func:`time_limit`.
_DEADLINE: contextvars.ContextVar[tuple[float, float] | None] = contextvars.ContextVar(
    "orthoglide_cas_elimination_deadline", default=None)


def _limit_message(limit: float) -> str:
    return f"stopped at the time limit of {limit:g} s"


def remaining(timeout: float | None = None) -> tuple[float | None, float | None]:
    """``(seconds left, the limit as stated)`` for a step that may take ``timeout`` seconds
    within the enclosing :func:`time_limit`; ``(None, None)`` without any limit.

    Raises :class:`EliminationTimeout` when the enclosing deadline has passed.

    Parameters
    ----------
    timeout : float, optional
        The step's own limit, positive seconds; None: only the enclosing one.

    Returns
    -------
    seconds_left : float or None
        The smaller of ``timeout`` and the time to the enclosing deadline.
    limit : float or None
        The limit that ``seconds_left`` comes from, as stated (for the error message).

    Examples
    --------
    >>> remaining()
    (None, None)
    >>> with time_limit(60):
    ...     left, limit = remaining(5)
    >>> 0 < left <= 5, limit
    (True, 5)
    """
    if timeout is not None and (isinstance(timeout, bool) or not isinstance(
            timeout, (int, float)) or not timeout > 0):
        raise InputError(f"timeout must be a positive number of seconds, got {timeout!r}")
    outer = _DEADLINE.get()
    if outer is None:
        return timeout, timeout
    left = outer[0] - time.monotonic()
    if left <= 0:
        raise EliminationTimeout(_limit_message(outer[1]))
    if timeout is not None and timeout <= left:
        return timeout, timeout
    return left, outer[1]


def _on_alarm(signum, frame):  # pragma: no cover - exercised through the CLI tests
    outer = _DEADLINE.get()
    raise EliminationTimeout(_limit_message(outer[1] if outer else 0))


@contextlib.contextmanager
def time_limit(seconds: float | None, *, alarm: bool = False):
    """One deadline, ``seconds`` from now, for everything in the block: each
    :func:`eliminate` call (and each exact check of an engine's answer) stops with
    :class:`EliminationTimeout` when it is reached (``None``: no new limit; nested limits:
    the earliest deadline wins).

    With ``alarm=True`` (the CLI's), a ``SIGALRM`` timer also interrupts the Python code
    between engine runs (a sympy determinant or expansion) at the deadline, and every second
    after it; only in the main thread, and only when no other timer is set.

    Parameters
    ----------
    seconds : float or None
        The limit, positive and below 1e9; None: no new limit.
    alarm : bool, optional
        Also interrupt Python code with ``SIGALRM`` at the deadline.

    Examples
    --------
    >>> import sympy as sp
    >>> from orthoglide_cas.algebra.elimination import eliminate
    >>> a, b = sp.symbols("a b")
    >>> with time_limit(60):
    ...     eliminate([a**2 - b, a - 3], [a]).generators
    (b - 9,)
    """
    if seconds is not None and (isinstance(seconds, bool) or not isinstance(
            seconds, (int, float)) or not 0 < seconds < 1e9):
        raise InputError(f"time limit must be a positive number of seconds (below 1e9), got "
                         f"{seconds!r}")
    if seconds is None:
        yield
        return
    outer = _DEADLINE.get()
    mine = (time.monotonic() + seconds, seconds)
    token = _DEADLINE.set(mine if outer is None or mine[0] < outer[0] else outer)
    old = _arm(seconds) if alarm else None
    try:
        yield
    finally:
        if old is not None:
            signal.setitimer(signal.ITIMER_REAL, 0)
            signal.signal(signal.SIGALRM, old)
        _DEADLINE.reset(token)


def _arm(seconds: float):
    """Install the SIGALRM handler and timer; the previous handler, or None when not armed."""
    import threading

    if threading.current_thread() is not threading.main_thread() or \
            signal.getitimer(signal.ITIMER_REAL) != (0.0, 0.0):
        return None
    old = signal.signal(signal.SIGALRM, _on_alarm)
    signal.setitimer(signal.ITIMER_REAL, seconds, 1.0)
    return old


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
