"""Dask distributed as the sweep's engine.

By default a :class:`distributed.LocalCluster` of worker processes with one
thread each (as many as the machine's cores, or ``workers``); with a
``scheduler`` address, an existing cluster. The cases go in chunks: one task
runs several cases, so a worker loads the compiled kernels and builds each
design once, and each finished chunk is one part file of the store. The
chunks shrink as the sweep goes (:func:`chunk_sizes`), so that the workers
finish together.

A local cluster runs with :data:`LOCAL_CONFIG`: Dask's background work for
the dashboard and diagnostics (the workers' statistical profiler every 10 ms,
the event-loop tick every 20 ms, the system and memory monitors), about 5 % of
a core per process on this project's 2-core machine, is made rare. On a
machine whose every core runs a worker, that time is taken from the cases.
"""

from __future__ import annotations

import contextlib
import logging
import math
import os
import pickle
import time

from ..errors import ConfigError

__all__ = ["connect", "local_cluster", "run_chunks", "chunk_sizes", "default_workers",
           "CONNECT_TIMEOUT_S", "LOCAL_CONFIG", "MAX_CHUNK"]

#: Seconds to wait for a ``--scheduler`` to answer.
CONNECT_TIMEOUT_S = 10.0
#: Largest number of cases in one task (and one part file).
MAX_CHUNK = 25
#: Dask settings of a local cluster (an existing ``--scheduler`` keeps its own).
LOCAL_CONFIG = {
    "distributed.worker.profile.enabled": False,
    "distributed.admin.tick.interval": "1s",
    "distributed.admin.system-monitor.interval": "5s",
    "distributed.worker.memory.monitor-interval": "1s",
}


def default_workers() -> int:
    """The number of cores this process may use."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not Linux
        return max(1, os.cpu_count() or 1)


def chunk_sizes(cases: int, workers: int) -> list[int]:
    """Cases per task, in the order the tasks run: each a share of what is left.

    A chunk holds 1/(2 ``workers``) of the cases not yet in a chunk (at most
    :data:`MAX_CHUNK`, at least 1): few tasks while much is left, single
    cases at the end, so that no worker idles long while another finishes
    (guided self-scheduling).

    Examples
    --------
    >>> chunk_sizes(120, 2)
    [25, 24, 18, 14, 10, 8, 6, 4, 3, 2, 2, 1, 1, 1, 1]
    >>> chunk_sizes(5, 2), chunk_sizes(0, 2)
    ([2, 1, 1, 1], [])
    """
    share = 2 * max(1, workers)
    sizes = []
    left = cases
    while left > 0:
        size = min(MAX_CHUNK, max(1, math.ceil(left / share)))
        sizes.append(size)
        left -= size
    return sizes


@contextlib.contextmanager
def connect(*, workers: int | None = None, scheduler: str | None = None):
    """A ``distributed.Client``: on a new LocalCluster, or on the cluster at ``scheduler``.

    Raises
    ------
    ConfigError
        ``workers`` < 1, a malformed address, or a scheduler that does not
        answer within :data:`CONNECT_TIMEOUT_S`.
    """
    from distributed import Client

    if scheduler is not None:
        if workers is not None:
            raise ConfigError("--workers applies to the local cluster; with --scheduler the "
                              "cluster's own workers run the cases")
        if "://" not in scheduler and ":" not in scheduler:
            raise ConfigError(f"--scheduler must be an address tcp://HOST:PORT, got {scheduler!r}")
        try:
            client = Client(scheduler, timeout=f"{CONNECT_TIMEOUT_S}s")
        except (OSError, TimeoutError, ValueError) as exc:
            reason = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
            raise ConfigError(f"cannot reach the scheduler at {scheduler!r} within "
                              f"{CONNECT_TIMEOUT_S:g} s ({reason})") from None
        try:
            yield client
        finally:
            client.close()
        return
    n = default_workers() if workers is None else workers
    if isinstance(n, bool) or int(n) != n or n < 1:
        raise ConfigError(f"--workers must be an integer >= 1, got {workers!r}")
    with local_cluster(int(n)) as cluster:
        client = Client(cluster)
        try:
            yield client
        finally:
            client.close()


@contextlib.contextmanager
def local_cluster(workers: int):
    """A ``LocalCluster`` of ``workers`` processes, one thread each, under :data:`LOCAL_CONFIG`.

    The settings hold while the cluster runs (the scheduler and nannies live
    in this process; each worker process gets a copy at its start).
    """
    import dask
    from distributed import LocalCluster

    with dask.config.set(LOCAL_CONFIG):
        # ":0": the dashboard on a free port (None does not disable it: dask/distributed#8136,
        # and the default 8787 warns when another cluster on the machine holds it)
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                               dashboard_address=":0", silence_logs=logging.ERROR)
        try:
            yield cluster
        finally:
            cluster.close()


def run_chunks(client, spec, indices, on_rows, *, progress=None) -> int:
    """Run the cases ``indices`` in chunks on ``client``; ``on_rows(rows)`` per finished chunk.

    Returns the number of cases run. ``progress(done, total)`` is called as chunks finish.
    """
    from distributed import as_completed

    from .case import run_chunk_packed

    indices = sorted(indices)
    if not indices:
        return 0
    workers = max(1, len(client.scheduler_info().get("workers", {})))
    chunks, start = [], 0
    for size in chunk_sizes(len(indices), workers):
        chunks.append(indices[start:start + size])
        start += size
    spec_future = client.scatter(spec, broadcast=True)
    stamp = time.time_ns()
    # one graph, the tasks in this order (the large chunks first)
    futures = client.map(run_chunk_packed, [spec_future] * len(chunks), chunks, pure=False,
                         key=[f"hdtorque-sweep-{chunk[0]}-{stamp}" for chunk in chunks])
    done = 0
    try:
        for fut in as_completed(futures):
            rows = pickle.loads(fut.result())
            on_rows(rows)
            done += len({r["case"] for r in rows})
            if progress is not None:
                progress(done, len(indices))
            fut.release()
    finally:
        for fut in futures:
            fut.cancel()
    return done
