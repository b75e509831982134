#include "motionsim/eval/bootstrap.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

#include "eval/map_walk.h"
#include "motionsim/eval/statistics.h"

namespace motionsim {

namespace {

// Uniform integer in [0, bound) from a standard-specified engine, without
// the implementation-defined std::uniform_int_distribution.
int uniform_below(std::mt19937_64& rng, int bound) {
  const std::uint64_t n = static_cast<std::uint64_t>(bound);
  const std::uint64_t limit =
      std::numeric_limits<std::uint64_t>::max() - std::numeric_limits<std::uint64_t>::max() % n;
  std::uint64_t r = rng();
  while (r >= limit) r = rng();
  return static_cast<int>(r % n);
}

}  // namespace

std::vector<std::vector<int>> draw_movement_counts(int movement_count, int replicates,
                                                   std::uint64_t seed) {
  std::vector<std::vector<int>> counts(static_cast<std::size_t>(std::max(replicates, 0)));
  if (movement_count <= 0) return counts;
  std::mt19937_64 rng(seed);
  for (auto& replicate : counts) {
    replicate.assign(static_cast<std::size_t>(movement_count), 0);
    for (int draw = 0; draw < movement_count; ++draw)
      ++replicate[uniform_below(rng, movement_count)];
  }
  return counts;
}

BootstrapPool make_bootstrap_pool(std::span<const double> a,
                                  std::span<const std::pair<int, int>> a_movements,
                                  std::span<const double> b,
                                  std::span<const std::pair<int, int>> b_movements) {
  const SortedPool sorted = sort_pool(a, b);
  BootstrapPool pool;
  pool.values = sorted.values;
  pool.in_a = sorted.in_a;
  pool.movement_a.resize(pool.values.size());
  pool.movement_b.resize(pool.values.size());
  for (std::size_t i = 0; i < a.size() + b.size(); ++i) {
    const auto& m = i < a.size() ? a_movements[i] : b_movements[i - a.size()];
    pool.movement_a[sorted.position_of[i]] = m.first;
    pool.movement_b[sorted.position_of[i]] = m.second;
  }
  return pool;
}

void replicate_weights(const BootstrapPool& pool, std::span<const int> counts,
                       std::vector<int>& out_weights) {
  out_weights.resize(pool.values.size());
  for (std::size_t k = 0; k < pool.values.size(); ++k) {
    const int ma = pool.movement_a[k], mb = pool.movement_b[k];
    out_weights[k] = ma == mb ? counts[ma] : counts[ma] * counts[mb];
  }
}

BootstrapReplicates bootstrap_statistics(const BootstrapPool& pool,
                                         const std::vector<std::vector<int>>& counts) {
  BootstrapReplicates result;
  result.overlap.resize(counts.size());
  result.map.resize(counts.size());
  if (counts.empty()) return result;
  // The pool's walk blocks, once for all replicates: each replicate's MAP is
  // then mean_average_precision_sorted's, bit for bit, in a fraction of its time.
  const detail::MapWalkPlan map_plan(pool.values, pool.in_a);
  // Each replicate writes only its own slot: the result does not depend on
  // the thread count or scheduling.
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, counts.size()),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      std::vector<int> weights;
                      detail::MapWorkspace workspace;
                      for (std::size_t r = range.begin(); r != range.end(); ++r) {
                        replicate_weights(pool, counts[r], weights);
                        result.overlap[r] =
                            overlap_probability_sorted(pool.values, pool.in_a, weights);
                        result.map[r] = map_plan.mean_average_precision(weights, workspace);
                      }
                    });
  return result;
}

ConfidenceInterval percentile_interval(std::span<const double> replicates, double level) {
  std::vector<double> finite;
  finite.reserve(replicates.size());
  for (double v : replicates) {
    if (std::isfinite(v)) finite.push_back(v);
  }
  if (finite.empty()) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return {nan, nan};
  }
  std::sort(finite.begin(), finite.end());
  const double tail = (1.0 - level) / 2.0;
  return {percentile_sorted(finite, tail), percentile_sorted(finite, 1.0 - tail)};
}

}  // namespace motionsim
