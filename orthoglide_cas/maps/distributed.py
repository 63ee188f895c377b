"""Run maps and placement searches on Dask (``dask.distributed``), locally or on a cluster.

Dask is optional (``pip install orthoglide-cas[distributed]``) and imported only here, only
when asked for.  The unit of work is a block of centres evaluated by
:func:`orthoglide_cas.maps.accuracy_map.evaluate_centers`; a block's result does not depend on
where it runs, and the blocks are gathered in submission order, so every distributed result
is bit-identical to the serial one (``tests/maps/test_distributed.py`` checks exact equality).

By default :func:`dask_client` starts a ``LocalCluster`` on the loopback interface (scheduler,
workers and the dashboard on 127.0.0.1, random ports) with one single-threaded worker process
per core (numpy holds the GIL for much of this work, so
processes scale and threads do not); with ``scheduler="tcp://host:port"`` it connects to an
existing cluster instead, whose workers must have ``orthoglide_cas`` importable.

Examples
--------
>>> default_workers() >= 1
True
"""

from __future__ import annotations

import contextlib
import logging
import os

from orthoglide_cas.base.exceptions import InputError

__all__ = ["available", "default_workers", "dask_client", "map_blocks"]


def available() -> bool:
    """Whether ``dask.distributed`` can be imported.

    Returns
    -------
    bool
        True when the optional ``distributed`` package is installed.

    Examples
    --------
    >>> isinstance(available(), bool)
    True
    """
    try:
        import distributed  # noqa: F401
    except ImportError:
        return False
    return True


def default_workers() -> int:
    """One worker per core this process may use.

    Returns
    -------
    int
        At least 1: the CPUs of this process's affinity mask (else ``os.cpu_count()``).

    Examples
    --------
    >>> default_workers() <= (os.cpu_count() or 1)
    True
    """
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not Linux
        return max(1, os.cpu_count() or 1)


#: Settings of the local clusters started here.  The workers' statistical profiler samples
#: every thread each 10 ms: overhead on these short numpy tasks, and nobody reads it.  Dask
#: spawns workers with ``MALLOC_TRIM_THRESHOLD_=65536``, which also freezes glibc's mmap
#: threshold at 128 KiB, so every temporary array of a block (a few MB) is mmap-ed and
#: unmapped again: measured 2x slower per block than in this process.  Larger thresholds keep
#: those temporaries on the heap (the threading limits of Dask's default are kept).
_WORKER_CONFIG = {
    "distributed.worker.profile.enabled": False,
    "distributed.nanny.pre-spawn-environ": {
        "MALLOC_TRIM_THRESHOLD_": 2**28,
        "MALLOC_MMAP_THRESHOLD_": 2**27,
        "OMP_NUM_THREADS": 1,
        "MKL_NUM_THREADS": 1,
        "OPENBLAS_NUM_THREADS": 1,
    },
}


def _import_distributed():
    try:
        import distributed
    except ImportError:
        raise InputError(
            "Dask is not installed: pip install 'orthoglide-cas[distributed]' "
            "(or run with --serial)"
        ) from None
    return distributed


@contextlib.contextmanager
def dask_client(scheduler: str | None = None, workers: int | None = None,
                processes: bool = True, timeout: float = 10.0):
    """A ``dask.distributed.Client``: on ``scheduler`` if given, else on a new LocalCluster.

    Parameters
    ----------
    scheduler : str, optional
        Address of a running scheduler (``tcp://10.0.0.5:8786``).
    workers : int, optional
        Workers of the local cluster (default: every core, :func:`default_workers`).
    processes : bool
        Local workers as processes (default) or threads of this process.
    timeout : float
        Seconds to wait for the scheduler.

    Examples
    --------
    >>> with dask_client(workers=1, processes=False) as client:
    ...     client.submit(sum, [1, 2]).result()
    3
    """
    distributed = _import_distributed()
    if workers is not None and workers < 1:
        raise InputError(f"workers must be a positive integer, got {workers}")
    if not timeout > 0:
        raise InputError(f"the scheduler timeout must be positive, got {timeout:g} s")
    if scheduler is not None:
        try:
            client = distributed.Client(scheduler, timeout=timeout)
        except (OSError, TimeoutError, ValueError) as exc:
            reason = " ".join(str(exc).split()) or type(exc).__name__
            raise InputError(f"cannot connect to the Dask scheduler {scheduler!r}: {reason}"
                             ) from None
        try:
            yield client
        finally:
            client.close()
        return
    import dask

    with dask.config.set(_WORKER_CONFIG):
        cluster = distributed.LocalCluster(
            n_workers=workers or default_workers(), threads_per_worker=1, processes=processes,
            host="127.0.0.1", protocol="tcp", scheduler_port=0,
            dashboard_address="127.0.0.1:0",
            silence_logs=logging.ERROR,
        )
    try:
        with distributed.Client(cluster) as client:
            yield client
    finally:
        cluster.close()


def map_blocks(client, func, blocks, kwargs: dict, progress: bool | None = None) -> list:
    """``[func(b, **kwargs) for b in blocks]`` computed on ``client``, in order.

    Parameters
    ----------
    client : distributed.Client
        A running client (:func:`dask_client`).
    func : callable
        ``func(block, **kwargs)``, picklable.
    blocks : sequence
        The work items.
    kwargs : dict
        Keyword arguments shared by every call (sent to the workers once).
    progress : bool or None, optional
        A tqdm bar: ``None`` shows it on a terminal only.

    Returns
    -------
    list
        ``func``'s results, in the order of ``blocks``.

    Examples
    --------
    >>> import numpy as np
    >>> with dask_client(workers=1, processes=False) as c:
    ...     [float(v) for v in map_blocks(c, np.sum, [np.ones(2), np.ones(3)], {})]
    [2.0, 3.0]
    """
    distributed = _import_distributed()
    from tqdm import tqdm

    # one future holding the whole options dict, unique to this call (hash=False): repeated
    # maps with equal options must not share, and then release, the same key
    [shared] = client.scatter([kwargs or {}], broadcast=True, hash=False)
    futures = [client.submit(_call, func, block, shared, pure=False) for block in blocks]
    disable = None if progress is None else not progress
    with tqdm(total=len(futures), desc="map (dask)", unit="chunk", disable=disable) as bar:
        for _ in distributed.as_completed(futures):
            bar.update()
    results = client.gather(futures)
    del futures, shared
    return results


def _call(func, block, kwargs):
    return func(block, **(kwargs or {}))
