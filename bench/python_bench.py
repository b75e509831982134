#!/usr/bin/python3
"""Speed of the Python package against C++, SciPy and a pure-Python reader.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_bench.py [--build build] [--repeat 15] [--callgrind]

1. compare of two 1,000-frame clips (all 19 metrics, the paper's joints):
   motionsim.compare from Python against the same compare_motions call in
   C++ (build/bench/motionsim_compare_bench, Google Benchmark) on the same
   two BVH files. Target: Python within 5% of C++. --callgrind also counts
   the instructions of both calls, which, unlike times, do not depend on
   what else the machine is running.
2. kendall on a 24 x 1,000 array pair (row by row) against a loop over
   scipy.stats.kendalltau(variant="b") in the same run. Target: >= 20x faster.
3. Loading a 1,000-frame BVH into NumPy (motionsim.load + .rotations,
   .translations, .euler) against the pure-Python BVH reader below (hierarchy
   and channel values into a (frames, channels) array). Target: faster.
Also: compare from a ThreadPoolExecutor(2), pairs per second against one
thread (the GIL is released inside).

CPU times (time.process_time, Google Benchmark's cpu_time), median (and
fastest) of --repeat rounds in which the two sides of a comparison alternate (so other
load hits both alike); the machine may be shared, so run it several times.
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


def cpu_seconds(function, number):
    """CPU time of one call, averaged over `number` calls."""
    start = time.process_time()
    for _ in range(number):
        function()
    return (time.process_time() - start) / number


def interleaved(repeat, *measures):
    """Runs the measures in turn, `repeat` rounds, so that load from other
    processes hits all of them alike: (median, min) of each."""
    runs = [[] for _ in measures]
    for _ in range(repeat):
        for i, measure in enumerate(measures):
            runs[i].append(measure())
    return [(statistics.median(r), min(r)) for r in runs]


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


def cpp_compare_seconds(build, a, b):
    """CPU time of one compare_motions call: Google Benchmark's cpu_time (ms)."""
    program = pathlib.Path(build) / "bench" / "motionsim_compare_bench"
    if not program.exists():
        sys.exit(f"{program} not found: cmake --build {build} --target motionsim_compare_bench")
    out = subprocess.run([str(program), str(a), str(b), "--benchmark_format=json", "--benchmark_min_time=0.5"],
                         check=True, capture_output=True, text=True).stdout
    (run,) = json.loads(out)["benchmarks"]
    assert run["time_unit"] == "ms"
    return run["cpu_time"] / 1e3


def callgrind_instructions(command, function, env=None):
    """Instructions executed inside `function` (and what it calls), counted by callgrind."""
    result = subprocess.run(["valgrind", "--tool=callgrind", "--callgrind-out-file=/dev/null",
                             f"--toggle-collect={function}", *map(str, command)],
                            capture_output=True, text=True, env=env)
    for line in result.stderr.splitlines():
        if "Collected :" in line:
            return int(line.split(":")[-1])
    sys.exit(f"callgrind failed: {result.stderr[-2000:]}")


def compare_instructions(build, a_path, b_path, calls=3):
    """Instructions per compare: motionsim.compare from Python, counted over
    pybind11's dispatcher (argument conversion, the call, the result dict),
    minus the same script without the compares (its two loads), against
    compare_motions in the C++ benchmark program (one iteration)."""
    script = ("import sys, motionsim\n"
              "a, b = motionsim.load(sys.argv[1]), motionsim.load(sys.argv[2])\n"
              "for _ in range(int(sys.argv[3])): motionsim.compare(a, b)\n")
    dispatcher = "pybind11::cpp_function::dispatcher*"
    python = [sys.executable, "-c", script, a_path, b_path]
    with_calls = callgrind_instructions(python + [calls], dispatcher)
    without = callgrind_instructions(python + [0], dispatcher)
    program = pathlib.Path(build) / "bench" / "motionsim_compare_bench"
    cpp = callgrind_instructions([program, a_path, b_path, "--benchmark_min_time=0.000001"],
                                 "motionsim::compare_motions*")
    return (with_calls - without) / calls, cpp


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--build", default="build")
    parser.add_argument("--repeat", type=int, default=15)
    parser.add_argument("--callgrind", action="store_true",
                        help="also count compare's instructions under valgrind (repeatable on a busy machine; slow)")
    args = parser.parse_args()
    print(f"motionsim {motionsim.__version__} from {motionsim.__file__}\nPython {sys.version.split()[0]} "
          f"({sys.executable}), NumPy {np.__version__} ({np.__file__})\n")

    with tempfile.TemporaryDirectory() as folder:
        a_path, b_path = make_clips(folder)
        a, b = motionsim.load(a_path), motionsim.load(b_path)
        assert a.frame_count == b.frame_count == 1000

        # 1. compare from Python against C++.
        (python, python_min), (cpp, cpp_min) = interleaved(
            args.repeat, lambda: cpu_seconds(lambda: motionsim.compare(a, b), 10),
            lambda: cpp_compare_seconds(args.build, a_path, b_path))
        print(f"1. compare, two 1,000-frame clips, 19 metrics: Python {python * 1e3:.3f} ms, "
              f"C++ {cpp * 1e3:.3f} ms: Python / C++ = {python / cpp:.3f} (target <= 1.05); fastest rounds "
              f"{python_min * 1e3:.3f} and {cpp_min * 1e3:.3f} ms: {python_min / cpp_min:.3f}")

        if args.callgrind:
            python_ir, cpp_ir = compare_instructions(args.build, a_path, b_path)
            print(f"   instructions per compare (callgrind): Python {python_ir:,.0f}, C++ {cpp_ir:,.0f}: "
                  f"Python / C++ = {python_ir / cpp_ir:.4f}")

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
        (ours, ours_min), (scipy, scipy_min) = interleaved(
            args.repeat, lambda: cpu_seconds(lambda: motionsim.kendall(x, y), 100),
            lambda: cpu_seconds(lambda: [stats.kendalltau(x[r], y[r], variant="b") for r in range(24)], 5))
        np.testing.assert_allclose(motionsim.kendall(x, y),
                                   [stats.kendalltau(x[r], y[r], variant="b")[0] for r in range(24)], atol=1e-12)
        print(f"2. kendall, 24 x 1,000: motionsim {ours * 1e3:.3f} ms, loop over scipy.stats.kendalltau "
              f"{scipy * 1e3:.3f} ms: {scipy / ours:.1f}x faster (target >= 20x); fastest rounds "
              f"{scipy_min / ours_min:.1f}x")

        # 3. BVH into NumPy.
        def load_into_numpy():
            m = motionsim.load(a_path)
            return m.rotations, m.translations, m.euler

        (ours, _), (pure, _) = interleaved(args.repeat, lambda: cpu_seconds(load_into_numpy, 5),
                                           lambda: cpu_seconds(lambda: read_bvh_pure_python(a_path), 2))
        values = read_bvh_pure_python(a_path)[4]
        assert values.shape == (1000, 6 + 3 * (a.joint_count - 1))
        print(f"3. load a 1,000-frame, {a.joint_count}-joint BVH into NumPy: motionsim {ours * 1e3:.2f} ms "
              f"(load + rotations + translations + euler), pure-Python reader {pure * 1e3:.2f} ms: "
              f"{pure / ours:.1f}x faster (target > 1x)")


if __name__ == "__main__":
    main()
