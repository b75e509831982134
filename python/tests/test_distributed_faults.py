"""A worker killed in the middle of a run: one of two worker processes of a
LocalCluster (127.0.0.1, no dashboard) is terminated (SIGKILL) while it is
running a task. The result must be the single-process matrix bit for bit,
and the only tasks that ran twice must be ones the killed worker had started
and not delivered. What ran where comes from MOTIONSIM_DISTRIBUTED_TRACE
(every task execution logs "start KEY PID" / "end KEY PID" per process) and
from the run's records of which process delivered each task."""
import collections
import os
import pathlib
import signal
import threading
import time

import pytest

import motionsim
from motionsim import distributed

TIMEOUT = 240  # seconds, for the run and for each wait below


def read_trace(folder):
    """{pid: [(event, key), ...]} in the order each process logged them."""
    events = collections.defaultdict(list)
    for log in pathlib.Path(folder).glob("*.log"):
        for line in log.read_text().splitlines():
            parts = line.split()
            if len(parts) == 3:
                events[int(parts[2])].append((parts[0], parts[1]))
    return events


@pytest.fixture()
def traced_cluster(tmp_path, monkeypatch, request):
    trace = tmp_path / "trace"
    trace.mkdir()
    # The workers inherit the environment when they start.
    monkeypatch.setenv("MOTIONSIM_DISTRIBUTED_TRACE", str(trace))
    cluster, client = distributed.start_local_cluster(2)
    request.addfinalizer(cluster.close)
    request.addfinalizer(client.close)
    return client, trace


def kill_one_worker_mid_task(client, trace, run):
    """Runs run() in a thread and SIGKILLs one of the two worker processes
    while it runs a task, once it has computed two. Returns (the run's
    result, the victim's pid, the key of the task in flight)."""
    pids = client.run(os.getpid)
    victim = sorted(pids.values())[0]
    outcome = {}

    def target():
        try:
            outcome["result"] = run()
        except BaseException as error:  # noqa: BLE001 - reported by the test thread
            outcome["error"] = error

    runner = threading.Thread(target=target, daemon=True)
    runner.start()
    # Wait until the victim has computed work and is running another task.
    deadline = time.monotonic() + TIMEOUT
    while True:
        assert time.monotonic() < deadline, "the victim never started a second task"
        assert runner.is_alive(), f"the run ended before the kill: {outcome}"
        events = read_trace(trace).get(victim, [])
        started = [key for event, key in events if event == "start"]
        ended = {key for event, key in events if event == "end"}
        if len(ended) >= 2 and started and started[-1] not in ended:
            os.kill(victim, signal.SIGKILL)
            in_flight = started[-1]
            break
        time.sleep(0.005)
    runner.join(TIMEOUT)
    assert not runner.is_alive(), "the run did not finish after the kill"
    assert "error" not in outcome, outcome.get("error")
    return outcome["result"], victim, in_flight


def check_only_unfinished_tasks_reran(trace, victim, in_flight, stats):
    """Every task delivered once; a task ran twice only when the victim
    started it and another process delivered it."""
    events = read_trace(trace)
    starts = collections.Counter(key for log in events.values() for event, key in log if event == "start")
    started_on_victim = {key for event, key in events[victim] if event == "start"}
    delivered_by = {record.key: record.pid for record in stats.records}
    assert len(delivered_by) == len(stats.records) == stats.tasks
    assert set(starts) == set(delivered_by)
    reran = {key for key, count in starts.items() if count > 1}
    assert in_flight in reran, "the task in flight on the killed worker was not re-run"
    for key in reran:
        assert key in started_on_victim and delivered_by[key] != victim, key
        assert starts[key] == 2, key
    # What the victim delivered ran once. (It may have delivered nothing: its
    # trace's "end" means computed, and results it held when it was killed
    # are computed again elsewhere, as the reran check above allows.)
    by_victim = {key for key, pid in delivered_by.items() if pid == victim}
    assert all(starts[key] == 1 for key in by_victim)
    # At most the task in flight and results finished but not yet collected
    # at the moment of the kill: a small part of the run.
    assert len(reran) <= 3 < stats.tasks


def test_a_killed_worker_costs_only_its_unfinished_tasks(traced_cluster, tmp_path):
    client, trace = traced_cluster
    summary = motionsim.synth(tmp_path / "library", movements=5, takes=8, frames=150, seed=8)
    library = sorted(str(t["bvh"]) for t in summary["takes"])
    expected = motionsim.pairwise([motionsim.load(p) for p in library], "angular", band=0.5)
    result, victim, in_flight = kill_one_worker_mid_task(
        client, trace, lambda: distributed.pairwise(library, "angular", client=client, band=0.5, batch_size=25,
                                                    timeout=TIMEOUT, progress=False))
    # The same numbers as one process computes.
    assert result.matrix.tobytes() == expected.tobytes()
    assert result.failed == []
    check_only_unfinished_tasks_reran(trace, victim, in_flight, result.stats)


def test_a_killed_worker_mid_search(traced_cluster, tmp_path):
    client, trace = traced_cluster
    motionsim.synth(tmp_path / "clips", movements=3, takes=4, frames=600, seed=8)
    index = tmp_path / "library.msidx"
    motionsim.build_index(tmp_path / "clips", index)
    queries = sorted(str(p) for p in (tmp_path / "clips").glob("*.bvh"))[:3]
    options = dict(k=5, rerank="kendall-displacement", shortlist=12)
    expected = [motionsim.search(q, index, threads=1, **options) for q in queries]
    report = distributed.RunReport()
    # Shards of two 600-frame clips: tasks of tens of milliseconds.
    result, victim, in_flight = kill_one_worker_mid_task(
        client, trace, lambda: distributed.search(queries, index, client=client, shard_size=2, timeout=TIMEOUT,
                                                  progress=False, report=report, **options))
    for got, want in zip(result, expected):
        assert got["results"] == want["results"] and got["excluded"] == want["excluded"]
    assert report.failed == []
    check_only_unfinished_tasks_reran(trace, victim, in_flight, report.stats)
