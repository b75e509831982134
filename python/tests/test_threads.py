"""compare from a thread pool: the same results as one call at a time."""
from concurrent.futures import ThreadPoolExecutor

import numpy as np

import motionsim


def test_thread_pool_of_two_gives_the_same_results(synth_takes):
    motions = [motionsim.load(p) for p in synth_takes]
    jobs = [(i, j, warp) for i in range(len(motions)) for j in range(len(motions)) if i != j
            for warp in ("utw", "dtw")]
    serial = [motionsim.compare(motions[i], motions[j], warp=warp) for i, j, warp in jobs]
    with ThreadPoolExecutor(2) as pool:
        parallel = list(pool.map(lambda job: motionsim.compare(motions[job[0]], motions[job[1]], warp=job[2]), jobs))
        again = list(pool.map(lambda job: motionsim.compare(motions[job[0]], motions[job[1]], warp=job[2]), jobs))
    assert parallel == serial
    assert again == serial


def test_thread_pool_over_the_other_long_calls(synth_takes):
    motions = [motionsim.load(p) for p in synth_takes[:3]]

    def work(k):
        a, b = motions[k % 3], motions[(k + 1) % 3]
        aligned, path = motionsim.align(a, b)
        x = a.rotations.reshape(a.frame_count, -1).T
        y = motionsim.resample(b, a.frame_count).rotations.reshape(a.frame_count, -1).T
        # Kendall's tau of a row that is constant in both (a hinge's locked
        # quaternion component) is NaN: compared with equal_nan, bit for bit.
        return (path, aligned.rotations, motionsim.kendall(x, y), a.global_positions(),
                motionsim.lockstep_costs(aligned, b))

    serial = [work(k) for k in range(6)]
    with ThreadPoolExecutor(2) as pool:
        parallel = list(pool.map(work, range(6)))
    for one, other in zip(serial, parallel):
        for a, b in zip(one, other):
            np.testing.assert_array_equal(a, b)


def releases_the_gil(call):
    """Whether another thread runs Python while `call` runs in a worker.

    With the switch interval set very long, a thread keeps the GIL until it
    gives it up itself. The main thread waits (in Thread.start) while the
    worker runs `call` and then sets `finished`: if `call` gives up the GIL,
    the main thread gets it back while the call is still running and sees
    finished unset; if it holds the GIL throughout, the main thread only
    runs again after `finished` was set. The check is deterministic in the
    second case; in the first it needs the main thread to be scheduled within
    the call's duration, so it is tried three times."""
    import sys
    import threading

    for _ in range(3):
        finished = []
        worker = threading.Thread(target=lambda: (call(), finished.append(True)))
        interval = sys.getswitchinterval()
        sys.setswitchinterval(1000.0)
        try:
            worker.start()
            seen_running = not finished
        finally:
            sys.setswitchinterval(interval)
            worker.join()
        if seen_running:
            return True
    return False


def test_long_calls_release_the_gil(synth_takes, tmp_path):
    import numpy as np

    long_a = motionsim.resample(motionsim.load(synth_takes[0]), 3000)
    long_b = motionsim.resample(motionsim.load(synth_takes[1]), 2800)
    rng = np.random.default_rng(5)
    x, y = rng.standard_normal((50, 20000)), rng.standard_normal((50, 20000))
    cost = rng.random((2500, 2500))
    calls = {
        "compare": lambda: motionsim.compare(long_a, long_b, warp="dtw"),
        "align": lambda: motionsim.align(long_a, long_b),
        "dtw": lambda: motionsim.dtw(cost),
        "kendall": lambda: motionsim.kendall(x, y),
        "evaluate": lambda: motionsim.evaluate(synth_takes, bootstrap=200, timing=False),
        "global_positions": lambda: [long_a.global_positions() for _ in range(5)],
    }
    for name, call in calls.items():
        assert releases_the_gil(call), name
    # The control: a long call that keeps the GIL (a C loop inside Python).
    assert not releases_the_gil(lambda: sorted(range(3_000_000), reverse=True))
