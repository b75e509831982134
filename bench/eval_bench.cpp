// The bootstrap of `motionsim evaluate` (issue 10): bootstrap_statistics on
// a pool shaped like the evaluation's similarity task on the 48 takes (16
// movements, 576 within-movement scores and 480 across, 1056 in all), 1000
// resamples, and the MAP of one replicate alone.
//
// BM_BootstrapStatistics: the library call (both cores; wall time per run).
// BM_BootstrapStatisticsPlain: the same loop with mean_average_precision_sorted
//   per replicate, i.e. bootstrap_statistics before the MapWalkPlan (the
//   "before" number; the results are equal bit for bit, see map_walk_test).
// BM_ReplicateMapPlain / BM_ReplicateMapPlan: one replicate's MAP, one
//   thread, cycling through the 1000 replicates' weights.
// BM_MapWalkPlanBuild: the once-per-pool preparation.
// Arg: 0 = the sets overlap much (MAP about 0.6), 1 = they are well apart.

#include <benchmark/benchmark.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <random>
#include <utility>
#include <vector>

#include "eval/map_walk.h"
#include "motionsim/eval/bootstrap.h"
#include "motionsim/eval/statistics.h"

namespace motionsim {
namespace {

constexpr int kMovements = 16;
constexpr int kReplicates = 1000;

BootstrapPool evaluation_shaped_pool(bool apart) {
  std::mt19937_64 rng(10);
  std::normal_distribution<double> noise(0.0, 1.0);
  const double spread = apart ? 0.08 : 0.25;
  std::vector<double> a, b;
  std::vector<std::pair<int, int>> am, bm;
  for (int m = 0; m < kMovements; ++m) {
    for (int k = 0; k < 36; ++k) {
      a.push_back(0.6 + spread * noise(rng));
      am.push_back({m, m});
    }
    for (int k = 0; k < 30; ++k) {
      b.push_back(0.3 + spread * noise(rng));
      bm.push_back({m, (m + 1 + k % 15) % kMovements});
    }
  }
  return make_bootstrap_pool(a, am, b, bm);
}

const std::vector<std::vector<int>>& resamples() {
  static const auto counts = draw_movement_counts(kMovements, kReplicates, 2023);
  return counts;
}

void BM_BootstrapStatistics(benchmark::State& state) {
  const BootstrapPool pool = evaluation_shaped_pool(state.range(0) != 0);
  const double pool_map = mean_average_precision_sorted(pool.values, pool.in_a,
                                                        std::vector<int>(pool.values.size(), 1));
  for (auto _ : state) benchmark::DoNotOptimize(bootstrap_statistics(pool, resamples(), pool_map));
}
BENCHMARK(BM_BootstrapStatistics)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_BootstrapStatisticsPlain(benchmark::State& state) {
  const BootstrapPool pool = evaluation_shaped_pool(state.range(0) != 0);
  const auto& counts = resamples();
  for (auto _ : state) {
    BootstrapReplicates result;
    result.overlap.resize(counts.size());
    result.map.resize(counts.size());
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, counts.size()),
        [&](const tbb::blocked_range<std::size_t>& range) {
          std::vector<int> weights;
          for (std::size_t r = range.begin(); r != range.end(); ++r) {
            replicate_weights(pool, counts[r], weights);
            result.overlap[r] = overlap_probability_sorted(pool.values, pool.in_a, weights);
            result.map[r] = mean_average_precision_sorted(pool.values, pool.in_a, weights);
          }
        });
    benchmark::DoNotOptimize(result);
  }
}
BENCHMARK(BM_BootstrapStatisticsPlain)
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

std::vector<std::vector<int>> all_weights(const BootstrapPool& pool) {
  std::vector<std::vector<int>> weights(resamples().size());
  for (std::size_t r = 0; r < weights.size(); ++r)
    replicate_weights(pool, resamples()[r], weights[r]);
  return weights;
}

void BM_ReplicateMapPlain(benchmark::State& state) {
  const BootstrapPool pool = evaluation_shaped_pool(state.range(0) != 0);
  const auto weights = all_weights(pool);
  std::size_t r = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(mean_average_precision_sorted(pool.values, pool.in_a, weights[r]));
    r = (r + 1) % weights.size();
  }
}
BENCHMARK(BM_ReplicateMapPlain)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_ReplicateMapPlan(benchmark::State& state) {
  const BootstrapPool pool = evaluation_shaped_pool(state.range(0) != 0);
  const auto weights = all_weights(pool);
  const detail::MapWalkPlan plan(pool.values, pool.in_a);
  detail::MapWorkspace workspace;
  std::size_t r = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(plan.mean_average_precision(weights[r], workspace));
    r = (r + 1) % weights.size();
  }
  state.counters["boundaries"] = static_cast<double>(plan.boundary_count());
}
BENCHMARK(BM_ReplicateMapPlan)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_MapWalkPlanBuild(benchmark::State& state) {
  const BootstrapPool pool = evaluation_shaped_pool(state.range(0) != 0);
  for (auto _ : state) {
    const detail::MapWalkPlan plan(pool.values, pool.in_a);
    benchmark::DoNotOptimize(plan.boundary_count());
  }
}
BENCHMARK(BM_MapWalkPlanBuild)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace motionsim

BENCHMARK_MAIN();
