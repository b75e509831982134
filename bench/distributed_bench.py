#!/usr/bin/env python3
"""Scale of motionsim.distributed on this machine (docs/distributed.md):

- the single-process cost of one pair (DTW + angular, band 0.1), CPU time;
- the scheduler's cost per task: no-op tasks through the same task runner,
  on LocalClusters of 1 and 2 worker processes (wall time per task);
- pairwise throughput on a 1,000-clip synthetic library (all pairs, each
  unordered pair once: 500,500 pairs, DTW + angular, band 0.1) with 1 and 2
  workers: wall time, pairs per second, the workers' CPU time, and the part
  of the wall time the tasks did not account for (overhead per task);
- repeats of a block of rows (default 50 x 1,000 pairs) for medians.

    PYTHONPATH=build/python /usr/bin/python3 bench/distributed_bench.py --out build/bench-distributed.json
        [--data DIR] [--repeats 3] [--skip-full]

The machine may be shared: the load average is recorded with every
measurement; CPU times are less disturbed by other load than wall times.
"""
import argparse
import json
import math
import os
import pathlib
import resource
import statistics
import sys
import time

import numpy as np

import motionsim
from motionsim import distributed
from motionsim.distributed import _run

METRIC, BAND = "angular", 0.1


def load_average():
    return os.getloadavg()[0]


def cpu_seconds():
    usage = resource.getrusage(resource.RUSAGE_SELF)
    return usage.ru_utime + usage.ru_stime


def library(folder):
    folder = pathlib.Path(folder)
    files = sorted(folder.glob("*.bvh"))
    if len(files) != 1000:
        motionsim.synth(folder, movements=20, takes=50, frames=300, seed=3)
        files = sorted(folder.glob("*.bvh"))
    return [str(f) for f in files]


def single_process_pair_cost(paths, pairs=2000):
    motions = [motionsim.load(p) for p in paths]
    rng = np.random.default_rng(1)
    chosen = rng.integers(0, len(paths), (pairs, 2))
    start, wall = cpu_seconds(), time.perf_counter()
    motionsim.score_pairs(motions, chosen, metrics=[METRIC], band=BAND, threads=1)
    return {"pairs": pairs, "cpu_ms_per_pair": (cpu_seconds() - start) / pairs * 1e3,
            "wall_ms_per_pair": (time.perf_counter() - wall) / pairs * 1e3, "load": load_average()}


def _nothing():
    return None


def scheduler_overhead(client, tasks=2000):
    tasks_list = [(f"noop-{i}", _nothing, (), 1) for i in range(tasks)]
    start = time.perf_counter()
    stats = _run.run_tasks(client, tasks_list, lambda value: None, label="noop", total_units=tasks, progress=False)
    wall = time.perf_counter() - start
    return {"tasks": tasks, "wall_ms_per_task": wall / tasks * 1e3, "threads": stats.workers, "load": load_average()}


def _worker_cpu():
    usage = resource.getrusage(resource.RUSAGE_SELF)
    return usage.ru_utime + usage.ru_stime


def pairwise_run(client, paths, queries=None, batch_size=1024):
    before = client.run(_worker_cpu)
    load_before = load_average()
    result = distributed.pairwise(paths, METRIC, client=client, band=BAND, queries=queries, batch_size=batch_size,
                                  progress=False)
    after = client.run(_worker_cpu)
    stats = result.stats
    worker_cpu = sum(after[w] - before.get(w, 0.0) for w in after)
    return {"pairs": stats.units, "tasks": stats.tasks, "wall_s": stats.wall_seconds,
            "pairs_per_s": stats.units / stats.wall_seconds, "task_s": stats.task_seconds,
            "worker_cpu_s": worker_cpu, "pairs_per_cpu_s": stats.units / worker_cpu,
            "overhead_ms_per_task": (stats.wall_seconds * stats.workers - stats.task_seconds) / stats.tasks * 1e3,
            "threads": stats.workers, "load": [load_before, load_average()], "failed": len(result.failed)}


def projection(summary, batch_pairs=1024):
    """Projected wall time of all pairs (each unordered pair once) of 2,500
    and 11,000 clips on 8, 64 and 512 workers, from the measured single-thread
    CPU time per pair and the measured scheduler cost per task:

        wall = max(pairs * cpu_per_pair / workers, tasks * scheduler_per_task)
               + one task's time (the last wave)

    assuming clips like the benchmark's (300 frames; a pair's DTW cost grows
    with the product of the two lengths), one single-threaded worker per
    core, the data read once per worker (the clip cache), and a scheduler
    whose cost per task does not grow with the worker count."""
    cpu_s = summary["pair_cpu_ms_median"] / 1e3
    per_task_s = max(summary[k]["noop_ms_per_task_median"] for k in ("1_workers", "2_workers")) / 1e3
    out = {"cpu_ms_per_pair": cpu_s * 1e3, "scheduler_ms_per_task": per_task_s * 1e3}
    for batch in (batch_pairs, 16 * batch_pairs):
        for clips in (2500, 11000):
            pairs = clips * (clips + 1) // 2
            tasks = math.ceil(pairs / batch)
            for workers in (8, 64, 512):
                compute = pairs * cpu_s / workers
                scheduling = tasks * per_task_s
                wall = max(compute, scheduling) + batch * cpu_s
                out[f"batch_{batch}_{clips}_clips_{workers}_workers"] = {
                    "pairs": pairs, "tasks": tasks, "compute_s": compute, "scheduler_s": scheduling, "wall_s": wall,
                    "bound": "compute" if compute >= scheduling else "scheduler"}
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", default="build/bench-data/library-1000")
    parser.add_argument("--out", default="build/bench-distributed.json")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--skip-full", action="store_true", help="only the blocks of rows")
    parser.add_argument("--block-rows", type=int, default=50, help="rows of the block runs [50]")
    parser.add_argument("--noop-tasks", type=int, default=2000, help="no-op tasks per overhead run [2000]")
    parser.add_argument("--project", metavar="RESULTS.json", help="only print the projection of earlier results")
    args = parser.parse_args()
    if args.project:
        print(json.dumps(projection(json.loads(pathlib.Path(args.project).read_text())["summary"]), indent=2))
        return
    paths = library(args.data)
    out = {"machine": {"cores": os.cpu_count(), "load_at_start": load_average()},
           "pair_cost": [single_process_pair_cost(paths) for _ in range(args.repeats)]}
    print(json.dumps(out["pair_cost"]), file=sys.stderr)
    for workers in (1, 2):
        cluster, client = distributed.start_local_cluster(workers)
        try:
            # Warm the workers' clip caches, so that loading (measured apart) is not in the block times.
            start = time.perf_counter()
            distributed.pairwise(paths, METRIC, client=client, band=BAND, queries=paths[:1], progress=False)
            warm = time.perf_counter() - start
            key = f"{workers}_workers"
            out[key] = {"warm_up_s": warm,
                        "noop": [scheduler_overhead(client, args.noop_tasks) for _ in range(args.repeats)],
                        "block_rows": args.block_rows,
                        "blocks": [pairwise_run(client, paths, queries=paths[:args.block_rows])
                                   for _ in range(args.repeats)]}
            if not args.skip_full:
                out[key]["all_pairs"] = pairwise_run(client, paths)
            print(json.dumps({key: out[key]}), file=sys.stderr)
        finally:
            client.close()
            cluster.close()
    summary = {}
    for key in ("1_workers", "2_workers"):
        blocks = out[key]["blocks"]
        summary[key] = {
            "block_pairs_per_s_median": statistics.median(b["pairs_per_s"] for b in blocks),
            "block_pairs_per_cpu_s_median": statistics.median(b["pairs_per_cpu_s"] for b in blocks),
            "noop_ms_per_task_median": statistics.median(n["wall_ms_per_task"] for n in out[key]["noop"]),
            "overhead_ms_per_task_median": statistics.median(b["overhead_ms_per_task"] for b in blocks),
        }
        if "all_pairs" in out[key]:
            summary[key]["all_pairs_per_s"] = out[key]["all_pairs"]["pairs_per_s"]
            summary[key]["all_pairs_wall_s"] = out[key]["all_pairs"]["wall_s"]
    summary["pair_cpu_ms_median"] = statistics.median(p["cpu_ms_per_pair"] for p in out["pair_cost"])
    out["summary"] = summary
    out["projection"] = projection(summary)
    out["machine"]["load_at_end"] = load_average()
    pathlib.Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    pathlib.Path(args.out).write_text(json.dumps(out, indent=2) + "\n")
    print(json.dumps(summary, indent=2))


if __name__ == "__main__":
    main()
