// compare_motions on two given clips: the C++ side of the Python binding's
// speed check (bench/python_bench.py runs both on the same files).
//
//   motionsim_compare_bench A B [--benchmark_* flags]
//
// BM_CompareMotions: compare_motions(A, B) with every metric and the default
// options (UTW slerp, the paper's joints), the call motionsim.compare(a, b)
// makes after its argument conversion; A and B are loaded once, outside the
// timing. Counter minor_faults: page faults per call.

#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <cstdio>
#include <string>

#include "motionsim/core/error.h"
#include "motionsim/io/load.h"
#include "motionsim/metrics/compare.h"

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s A B [--benchmark_* flags]\n", argv[0]);
    return 1;
  }
  try {
    const std::string path_a = argv[1], path_b = argv[2];
    static const motionsim::Motion a = motionsim::load_motion(path_a);
    static const motionsim::Motion b = motionsim::load_motion(path_b);
    benchmark::RegisterBenchmark("BM_CompareMotions", [path_a, path_b](benchmark::State& state) {
      const motionsim::CompareOptions options;
      rusage before{}, after{};
      getrusage(RUSAGE_SELF, &before);
      for (auto _ : state) {
        motionsim::CompareResult result = motionsim::compare_motions(a, b, options, path_a, path_b);
        benchmark::DoNotOptimize(result.scores.data());
      }
      getrusage(RUSAGE_SELF, &after);
      state.counters["frames"] = b.frame_count();
      // Page faults per call: fresh pages the allocations touch (the same
      // memory behaviour is expected from the Python call).
      state.counters["minor_faults"] =
          benchmark::Counter(static_cast<double>(after.ru_minflt - before.ru_minflt),
                             benchmark::Counter::kAvgIterations);
    })->Unit(benchmark::kMillisecond);
    benchmark::RunSpecifiedBenchmarks();
  } catch (const motionsim::Error& e) {
    std::fprintf(stderr, "motionsim_compare_bench: %s\n", e.what());
    return 2;
  }
  benchmark::Shutdown();
  return 0;
}
