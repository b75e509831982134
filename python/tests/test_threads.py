"""compare from a thread pool: the same results as one call at a time."""
from concurrent.futures import ThreadPoolExecutor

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
        return (path.tolist(), aligned.rotations.tolist(), motionsim.kendall(x, y).tolist(),
                a.global_positions().tolist(), motionsim.lockstep_costs(aligned, b).tolist())

    serial = [work(k) for k in range(6)]
    with ThreadPoolExecutor(2) as pool:
        assert list(pool.map(work, range(6))) == serial
