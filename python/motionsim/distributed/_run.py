"""Running a run's tasks on a Dask cluster: submission in a sliding window,
results collected as they complete (and released, so a worker lost later
does not take finished work with it), progress on stderr, a time limit, and
a record of which worker process delivered each task.

Fault handling is Dask's: a task running, queued or holding an uncollected
result on a worker that dies is rescheduled on another worker by the
scheduler; a task whose workers died three times (distributed's
``scheduler.allowed-failures``) fails the run. Results already collected by
the client are not recomputed: the client keeps no reference to their keys.

MOTIONSIM_DISTRIBUTED_TRACE=DIR (set where the workers start) makes every
task execution append "start KEY PID" and "end KEY PID" lines to
DIR/PID.log: a record of what ran where, used by the fault tests.
"""
from __future__ import annotations

import dataclasses
import os
import sys
import time
import uuid

TRACE_ENV = "MOTIONSIM_DISTRIBUTED_TRACE"


@dataclasses.dataclass
class Failure:
    """An input that could not be used: its path, the library's error code
    (2: unreadable or invalid, 3: incompatible, e.g. a missing joint) and
    its one-line message."""
    path: str
    code: int
    message: str


@dataclasses.dataclass
class TaskRecord:
    """One task as it was delivered: which worker process computed the result
    the client kept, and how long the task took there."""
    key: str
    worker: str
    pid: int
    seconds: float


@dataclasses.dataclass
class RunStats:
    """What a run did: tasks, wall time, work measured inside the tasks."""
    tasks: int = 0
    units: int = 0                 # pairs scored (or clips, or queries x shards)
    wall_seconds: float = 0.0      # client side, submission to last result
    task_seconds: float = 0.0      # summed over tasks, as measured inside them
    workers: int = 0               # worker threads the scheduler had at the start
    records: list = dataclasses.field(default_factory=list)  # TaskRecord per delivered task

    def merge(self, other):
        self.tasks += other.tasks
        self.units += other.units
        self.wall_seconds += other.wall_seconds
        self.task_seconds += other.task_seconds
        self.workers = max(self.workers, other.workers)
        self.records.extend(other.records)


@dataclasses.dataclass
class RunReport:
    """Filled by evaluate and search (``report=RunReport()``): the inputs that
    could not be used (Failure per file) and what the run did (RunStats)."""
    failed: list = dataclasses.field(default_factory=list)
    stats: RunStats = dataclasses.field(default_factory=RunStats)
    viewer_pages: list = dataclasses.field(default_factory=list)  # evaluate with report_dir: the pages written


def _trace(line):
    folder = os.environ.get(TRACE_ENV)
    if not folder:
        return
    fd = os.open(os.path.join(folder, f"{os.getpid()}.log"), os.O_WRONLY | os.O_CREAT | os.O_APPEND, 0o644)
    try:
        os.write(fd, (line + "\n").encode())
    finally:
        os.close(fd)


# glibc's mallopt parameters (malloc.h).
_M_TRIM_THRESHOLD, _M_MMAP_THRESHOLD = -1, -3
_MALLOC_TUNED = []


def tune_malloc():
    """Once per worker process: undoes what Dask's nanny's
    MALLOC_TRIM_THRESHOLD_=65536 (distributed.nanny.pre-spawn-environ) does
    to the C++ core. Setting that variable turns off glibc's dynamic mmap
    threshold, so every DTW buffer above 128 KiB is mmap'ed, page-faulted
    and unmapped again: a pair (300 frames, band 0.1) cost 3.4 ms of CPU
    time in a worker against 0.4 ms in a plain process. Large blocks are
    kept on the heap (mmap threshold 32 MiB, glibc's maximum) and the heap
    is trimmed only above 64 MiB free, as glibc's dynamic threshold would
    have it. Not glibc (no mallopt): nothing to do."""
    if _MALLOC_TUNED:
        return
    _MALLOC_TUNED.append(True)
    try:
        import ctypes  # noqa: PLC0415

        libc = ctypes.CDLL(None)
        libc.mallopt(_M_MMAP_THRESHOLD, 32 * 2**20)
        libc.mallopt(_M_TRIM_THRESHOLD, 64 * 2**20)
    except (OSError, AttributeError):
        pass


def execute(function, key, *args):
    """Runs one task on a worker: the function's value with where and how long."""
    tune_malloc()
    pid = os.getpid()
    _trace(f"start {key} {pid}")
    start = time.perf_counter()
    value = function(*args)
    seconds = time.perf_counter() - start
    _trace(f"end {key} {pid}")
    try:
        from distributed import get_worker  # noqa: PLC0415

        worker = get_worker().address
    except (ImportError, ValueError):
        worker = ""
    return {"key": key, "value": value, "pid": pid, "worker": worker, "seconds": seconds}


class Progress:
    """A progress line on stderr, drawn only when stderr is a terminal."""

    def __init__(self, label, total, enabled=None):
        self.label = label
        self.total = max(total, 0)
        self.done = 0
        self.enabled = sys.stderr.isatty() if enabled is None else enabled
        self._last = 0.0
        self._draw(force=True)

    def advance(self, units):
        self.done += units
        self._draw()

    def _draw(self, force=False):
        if not self.enabled:
            return
        now = time.monotonic()
        if not force and now - self._last < 0.1 and self.done < self.total:
            return
        self._last = now
        width = 30
        filled = width if self.total == 0 else int(width * min(self.done, self.total) / self.total)
        sys.stderr.write(f"\r{self.label} [{'#' * filled}{' ' * (width - filled)}] {self.done}/{self.total}")
        sys.stderr.flush()

    def close(self):
        if self.enabled:
            sys.stderr.write("\r\033[K")
            sys.stderr.flush()


def run_tasks(client, tasks, on_result, *, label, total_units, progress=None, timeout=None, window=None):
    """Submits `tasks` (an iterable of (key, function, args, units)) and calls
    on_result(value) for each as it completes, in completion order. At most
    `window` tasks are in flight (default: 4 per worker thread, at least
    16). Raises TimeoutError after `timeout` seconds, and what a task raised
    (the other tasks are cancelled). Returns RunStats."""
    from distributed import wait  # noqa: PLC0415

    from ._cluster import total_threads  # noqa: PLC0415

    run = uuid.uuid4().hex[:12]
    stats = RunStats(workers=total_threads(client))
    window = window or max(16, 4 * stats.workers)
    bar = Progress(label, total_units, progress)
    pending = iter(tasks)
    in_flight = {}
    start = time.perf_counter()
    deadline = None if timeout is None else time.monotonic() + timeout

    def submit_next():
        try:
            key, function, args, units = next(pending)
        except StopIteration:
            return False
        future = client.submit(execute, function, key, *args, key=f"motionsim-{run}-{key}", pure=False)
        in_flight[future] = units
        return True

    try:
        while len(in_flight) < window and submit_next():
            pass
        while in_flight:
            remaining = None if deadline is None else deadline - time.monotonic()
            if remaining is not None and remaining <= 0:
                raise TimeoutError(f"{label}: not finished after {timeout} s")
            try:
                done, _ = wait(list(in_flight), timeout=remaining, return_when="FIRST_COMPLETED")
            except TimeoutError:
                raise TimeoutError(f"{label}: not finished after {timeout} s") from None
            for future in done:
                units = in_flight.pop(future)
                delivered = future.result()
                future.release()
                on_result(delivered["value"])
                stats.tasks += 1
                stats.units += units
                stats.task_seconds += delivered["seconds"]
                stats.records.append(TaskRecord(delivered["key"], delivered["worker"], delivered["pid"],
                                                delivered["seconds"]))
                bar.advance(units)
                submit_next()
    except BaseException:
        if in_flight:
            client.cancel(list(in_flight))
        raise
    finally:
        bar.close()
    stats.wall_seconds = time.perf_counter() - start
    return stats
