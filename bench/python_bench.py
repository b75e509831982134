#!/usr/bin/python3
"""Speed of the Python package against C++, SciPy and a pure-Python reader.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_bench.py [--build build] [--repeat 7]

1. compare of two 1,000-frame clips (all 19 metrics, the paper's joints):
   motionsim.compare from Python against the same compare_motions call in
   C++ (build/bench/motionsim_compare_bench, Google Benchmark) on the same
   two BVH files. Target: Python within 5% of C++.
2. kendall on a 24 x 1,000 array pair (row by row) against a loop over
   scipy.stats.kendalltau(variant="b") in the same run. Target: >= 20x faster.
3. Loading a 1,000-frame BVH into NumPy (motionsim.load + .rotations,
   .translations, .euler) against the pure-Python BVH reader below (hierarchy
   and channel values into a (frames, channels) array). Target: faster.
Also: compare from a ThreadPoolExecutor(2), pairs per second against one
thread (the GIL is released inside).

CPU times (time.process_time, Google Benchmark's cpu_time), median of
--repeat runs; the machine may be shared, so run it several times.
"""
import argparse
import json
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np
from scipy import stats

import motionsim


def median_cpu_seconds(function, repeat, number):
    """Median over `repeat` runs of the CPU time of one call (each run makes `number` calls)."""
    runs = []
    for _ in range(repeat):
        start = time.process_time()
        for _ in range(number):
            function()
        runs.append((time.process_time() - start) / number)
    return statistics.median(runs)


def median_wall_seconds(function, repeat):
    runs = []
    for _ in range(repeat):
        start = time.perf_counter()
        function()
        runs.append(time.perf_counter() - start)
    return statistics.median(runs)


def read_bvh_pure_python(path):
    """A straightforward BVH reader in pure Python: joint names, parents,
    offsets, channel names, and the motion as a (frames, channels) float64
    array. No rotations are computed (less work than motionsim.load)."""
    names, parents, offsets, channels = [], [], [], []
    stack = []
    with open(path) as f:
        lines = iter(f.read().splitlines())
    for line in lines:
        words = line.split()
        if not words:
            continue
        key = words[0]
        if key in ("ROOT", "JOINT"):
            names.append(words[1])
            parents.append(stack[-1] if stack else -1)
            pending = len(names) - 1
        elif key == "End":
            pending = None
        elif key == "{":
            stack.append(pending)
        elif key == "}":
            stack.pop()
        elif key == "OFFSET" and pending is not None:
            offsets.append([float(w) for w in words[1:4]])
        elif key == "CHANNELS":
            channels.extend((names[-1], c) for c in words[2:])
        elif key == "MOTION":
            break
    frames = int(next(lines).split()[1])
    frame_time = float(next(lines).split()[2])
    values = np.array([[float(w) for w in next(lines).split()] for _ in range(frames)])
    return names, parents, np.array(offsets), channels, values, 1.0 / frame_time


def make_clips(folder):
    """Two 1,000-frame takes of the synthetic walk (paper rig, 21 joints)."""
    summary = motionsim.synth(folder, movements=1, takes=2, frames=1000, seed=5)
    paths = []
    for take in summary["takes"]:
        clip = motionsim.resample(motionsim.load(take["bvh"]), 1000)
        path = pathlib.Path(folder) / f"clip{len(paths)}.bvh"
        motionsim.save_bvh(clip, path)
        paths.append(path)
    return paths


def cpp_compare_seconds(build, a, b, repeat):
    program = pathlib.Path(build) / "bench" / "motionsim_compare_bench"
    if not program.exists():
        sys.exit(f"{program} not found: cmake --build {build} --target motionsim_compare_bench")
    out = subprocess.run([str(program), str(a), str(b), f"--benchmark_repetitions={repeat}",
                          "--benchmark_format=json", "--benchmark_min_time=0.5"],
                         check=True, capture_output=True, text=True).stdout
    for run in json.loads(out)["benchmarks"]:
        if run.get("aggregate_name") == "median":
            return run["cpu_time"] / 1e3  # milliseconds
    sys.exit("no median in the Google Benchmark output")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--build", default="build")
    parser.add_argument("--repeat", type=int, default=7)
    args = parser.parse_args()
    print(f"motionsim {motionsim.__version__} from {motionsim.__file__}\nPython {sys.version.split()[0]} "
          f"({sys.executable}), NumPy {np.__version__} ({np.__file__})\n")

    with tempfile.TemporaryDirectory() as folder:
        a_path, b_path = make_clips(folder)
        a, b = motionsim.load(a_path), motionsim.load(b_path)
        assert a.frame_count == b.frame_count == 1000

        # 1. compare from Python against C++.
        python = median_cpu_seconds(lambda: motionsim.compare(a, b), args.repeat, 10)
        cpp = cpp_compare_seconds(args.build, a_path, b_path, args.repeat)
        print(f"1. compare, two 1,000-frame clips, 19 metrics: Python {python * 1e3:.3f} ms, "
              f"C++ {cpp * 1e3:.3f} ms: Python / C++ = {python / cpp:.3f} (target <= 1.05)")

        # Two threads (wall time, the GIL released inside compare).
        pairs = [(a, b), (b, a)] * 4
        serial = median_wall_seconds(lambda: [motionsim.compare(x, y) for x, y in pairs], 3)
        with ThreadPoolExecutor(2) as pool:
            threaded = median_wall_seconds(lambda: list(pool.map(lambda p: motionsim.compare(*p), pairs)), 3)
        print(f"   8 compares: one thread {serial:.3f} s, ThreadPoolExecutor(2) {threaded:.3f} s "
              f"({serial / threaded:.2f}x)")

        # 2. kendall, 24 x 1,000, against scipy.stats.kendalltau in a loop.
        rng = np.random.default_rng(1)
        x = rng.standard_normal((24, 1000))
        y = 0.5 * x + rng.standard_normal((24, 1000))
        ours = median_cpu_seconds(lambda: motionsim.kendall(x, y), args.repeat, 50)
        scipy = median_cpu_seconds(lambda: [stats.kendalltau(x[r], y[r], variant="b") for r in range(24)],
                                   args.repeat, 3)
        np.testing.assert_allclose(motionsim.kendall(x, y),
                                   [stats.kendalltau(x[r], y[r], variant="b")[0] for r in range(24)], atol=1e-12)
        print(f"2. kendall, 24 x 1,000: motionsim {ours * 1e3:.3f} ms, loop over scipy.stats.kendalltau "
              f"{scipy * 1e3:.3f} ms: {scipy / ours:.1f}x faster (target >= 20x)")

        # 3. BVH into NumPy.
        def load_into_numpy():
            m = motionsim.load(a_path)
            return m.rotations, m.translations, m.euler

        ours = median_cpu_seconds(load_into_numpy, args.repeat, 3)
        pure = median_cpu_seconds(lambda: read_bvh_pure_python(a_path), args.repeat, 1)
        values = read_bvh_pure_python(a_path)[4]
        assert values.shape == (1000, 6 + 3 * (a.joint_count - 1))
        print(f"3. load a 1,000-frame, {a.joint_count}-joint BVH into NumPy: motionsim {ours * 1e3:.2f} ms "
              f"(load + rotations + translations + euler), pure-Python reader {pure * 1e3:.2f} ms: "
              f"{pure / ours:.1f}x faster (target > 1x)")


if __name__ == "__main__":
    main()
