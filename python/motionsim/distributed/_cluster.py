"""The Dask client a run uses: the caller's, one connected to a scheduler
address, or a LocalCluster started for the run and shut down after it."""
from __future__ import annotations

import contextlib
import logging
import os


from . import _errors

# How long to wait for a scheduler to answer, or for local workers to start.
CONNECT_TIMEOUT_S = 60


def default_worker_count():
    try:
        return len(os.sched_getaffinity(0))
    except (AttributeError, OSError):  # pragma: no cover - not Linux
        return os.cpu_count() or 1


def start_local_cluster(workers=None, threads_per_worker=1, **kwargs):
    """A LocalCluster of worker processes on the loopback interface only, with
    no dashboard: ``workers`` processes (default: one per core) of
    ``threads_per_worker`` threads. Returns (cluster, client); close both."""
    from distributed import Client, LocalCluster  # noqa: PLC0415 (dask is imported on use)

    workers = default_worker_count() if workers is None else workers
    if workers < 1:
        raise _errors.usage("workers must be 1 or more")
    # No dashboard; the scheduler's small HTTP server (health, metrics)
    # listens on a free port of the loopback interface only.
    options = dict(n_workers=workers, threads_per_worker=threads_per_worker, processes=True, host="127.0.0.1",
                   dashboard_address=None, silence_logs=logging.ERROR,
                   scheduler_kwargs={"dashboard": False, "dashboard_address": "127.0.0.1:0"})
    options.update(kwargs)
    cluster = LocalCluster(**options)
    try:
        client = Client(cluster, timeout=CONNECT_TIMEOUT_S)
    except BaseException:
        cluster.close()
        raise
    return cluster, client


@contextlib.contextmanager
def connected(client=None, scheduler=None, workers=None):
    """Yields the Client to run on: ``client`` itself when given; else a
    Client of the scheduler at ``scheduler`` (closed after); else a
    LocalCluster of ``workers`` processes (shut down after)."""
    if client is not None:
        if scheduler is not None or workers is not None:
            raise _errors.usage("give either a client or a scheduler address / worker count, not both")
        yield client
        return
    if scheduler is not None:
        if workers is not None:
            raise _errors.usage("--workers starts local workers; it cannot be combined with --scheduler")
        from distributed import Client  # noqa: PLC0415

        try:
            remote = Client(scheduler, timeout=CONNECT_TIMEOUT_S)
        except (OSError, TimeoutError, ValueError) as error:
            raise _errors.usage(f"cannot connect to the Dask scheduler at {scheduler}: {error}") from None
        try:
            yield remote
        finally:
            remote.close()
        return
    cluster, local = start_local_cluster(workers)
    try:
        yield local
    finally:
        local.close()
        cluster.close()


def total_threads(client):
    """Threads of all workers the scheduler knows now (at least 1)."""
    try:
        info = client.scheduler_info()
        return max(1, sum(w.get("nthreads", 1) for w in info.get("workers", {}).values()))
    except Exception:  # noqa: BLE001 - a guess for the window size only
        return 1
