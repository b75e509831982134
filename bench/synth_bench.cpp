// The default data set end to end, as `make demo` runs it: `motionsim synth`
// with its defaults (written to a temporary folder), then `motionsim
// evaluate` with its defaults (1000 bootstrap resamples, per-frame timing).
// Target (issue 15): under 5 s on 2 cores, under 15 MB on disk. Counters:
// bytes written, and the share of the time in each of the two steps.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>

#include "motionsim/eval/evaluation.h"
#include "motionsim/synth/synthetic_dataset.h"

namespace motionsim {
namespace {

namespace fs = std::filesystem;

std::uintmax_t folder_bytes(const fs::path& dir) {
  std::uintmax_t total = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.is_regular_file()) total += entry.file_size();
  }
  return total;
}

void BM_DefaultSetWriteAndEvaluate(benchmark::State& state) {
  const fs::path dir =
      fs::temp_directory_path() / ("motionsim_synth_bench_" + std::to_string(::getpid()));
  std::uintmax_t bytes = 0;
  double write_seconds = 0.0, evaluate_seconds = 0.0;
  for (auto _ : state) {
    fs::remove_all(dir);
    const auto t0 = std::chrono::steady_clock::now();
    write_synthetic_dataset(SynthOptions{}, dir.string());
    const auto t1 = std::chrono::steady_clock::now();
    const EvaluationResult result =
        evaluate_takes(group_takes(collect_take_files({dir.string()})), EvaluationOptions{});
    const auto t2 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(result.metrics.data());
    bytes = folder_bytes(dir);
    write_seconds += std::chrono::duration<double>(t1 - t0).count();
    evaluate_seconds += std::chrono::duration<double>(t2 - t1).count();
  }
  fs::remove_all(dir);
  state.counters["bytes_on_disk"] = static_cast<double>(bytes);
  state.counters["write_s"] = benchmark::Counter(write_seconds, benchmark::Counter::kAvgIterations);
  state.counters["evaluate_s"] =
      benchmark::Counter(evaluate_seconds, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_DefaultSetWriteAndEvaluate)->Unit(benchmark::kSecond)->Iterations(3)->UseRealTime();

}  // namespace
}  // namespace motionsim

BENCHMARK_MAIN();
