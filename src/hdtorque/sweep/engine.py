"""Dask distributed as the sweep's engine.

By default a :class:`distributed.LocalCluster` of worker processes with one
thread each (as many as the machine's cores, or ``workers``); with a
``scheduler`` address, an existing cluster. The cases go in chunks: one task
runs several cases, so a worker loads the compiled kernels and builds each
design once, and each finished chunk is one part file of the store.
"""

from __future__ import annotations

import contextlib
import logging
import math
import os
import time

from ..errors import ConfigError

__all__ = ["connect", "run_chunks", "chunk_size", "default_workers", "CONNECT_TIMEOUT_S"]

#: Seconds to wait for a ``--scheduler`` to answer.
CONNECT_TIMEOUT_S = 10.0


def default_workers() -> int:
    """The number of cores this process may use."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not Linux
        return max(1, os.cpu_count() or 1)


def chunk_size(cases: int, workers: int) -> int:
    """Cases per task: about eight tasks per worker, at most 20 cases each.

    Examples
    --------
    >>> chunk_size(1000, 2), chunk_size(5, 2), chunk_size(0, 2)
    (20, 1, 1)
    """
    return int(min(20, max(1, math.ceil(cases / (8 * max(1, workers))))))


@contextlib.contextmanager
def connect(*, workers: int | None = None, scheduler: str | None = None):
    """A ``distributed.Client``: on a new LocalCluster, or on the cluster at ``scheduler``.

    Raises
    ------
    ConfigError
        ``workers`` < 1, a malformed address, or a scheduler that does not
        answer within :data:`CONNECT_TIMEOUT_S`.
    """
    from distributed import Client, LocalCluster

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
    # ":0": the dashboard on a free port (None does not disable it: dask/distributed#8136,
    # and the default 8787 warns when another cluster on the machine holds it)
    cluster = LocalCluster(n_workers=int(n), threads_per_worker=1, processes=True,
                           dashboard_address=":0", silence_logs=logging.ERROR)
    try:
        client = Client(cluster)
        try:
            yield client
        finally:
            client.close()
    finally:
        cluster.close()


def run_chunks(client, spec, indices, on_rows, *, progress=None) -> int:
    """Run the cases ``indices`` in chunks on ``client``; ``on_rows(rows)`` per finished chunk.

    Returns the number of cases run. ``progress(done, total)`` is called as chunks finish.
    """
    from distributed import as_completed

    from .case import run_chunk

    indices = sorted(indices)
    if not indices:
        return 0
    workers = max(1, len(client.scheduler_info().get("workers", {})))
    size = chunk_size(len(indices), workers)
    chunks = [indices[i:i + size] for i in range(0, len(indices), size)]
    spec_future = client.scatter(spec, broadcast=True)
    futures = [client.submit(run_chunk, spec_future, chunk, pure=False,
                             key=f"hdtorque-sweep-{chunk[0]}-{time.time_ns()}")
               for chunk in chunks]
    done = 0
    try:
        for fut in as_completed(futures):
            rows = fut.result()
            on_rows(rows)
            done += len({r["case"] for r in rows})
            if progress is not None:
                progress(done, len(indices))
            fut.release()
    finally:
        for fut in futures:
            fut.cancel()
    return done
