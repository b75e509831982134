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

BootstrapPool thin_bootstrap_pool(const BootstrapPool& pool, std::size_t limit) {
  const std::size_t size = pool.values.size();
  if (size <= limit) return pool;
  // Pool positions ordered by (set, movements, value); the pool is sorted by
  // value, so a stable sort on the first three keeps value order within each.
  std::vector<std::size_t> order(size);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
    if (pool.in_a[x] != pool.in_a[y]) return pool.in_a[x] > pool.in_a[y];
    if (pool.movement_a[x] != pool.movement_a[y]) return pool.movement_a[x] < pool.movement_a[y];
    return pool.movement_b[x] < pool.movement_b[y];
  });
  // Systematic sampling: keep the k-th of the order when floor(k * f + 1/2)
  // steps up, f = limit / size. Integer arithmetic, so the choice is the
  // same on every platform.
  std::vector<std::uint8_t> keep(size, 0);
  for (std::size_t k = 0; k < size; ++k) {
    const std::size_t before = (2 * k * limit + size) / (2 * size);
    const std::size_t after = (2 * (k + 1) * limit + size) / (2 * size);
    if (after > before) keep[order[k]] = 1;
  }
  BootstrapPool thinned;
  for (std::size_t k = 0; k < size; ++k) {
    if (!keep[k]) continue;
    thinned.values.push_back(pool.values[k]);
    thinned.in_a.push_back(pool.in_a[k]);
    thinned.movement_a.push_back(pool.movement_a[k]);
    thinned.movement_b.push_back(pool.movement_b[k]);
  }
  return thinned;
}

BootstrapReplicates bootstrap_statistics(const BootstrapPool& pool,
                                         const std::vector<std::vector<int>>& counts,
                                         double pool_map, std::size_t map_pool_limit) {
  BootstrapReplicates result;
  result.overlap.resize(counts.size());
  result.map.resize(counts.size());
  if (counts.empty()) return result;
  const bool thin = pool.values.size() > map_pool_limit;
  const BootstrapPool thinned = thin ? thin_bootstrap_pool(pool, map_pool_limit) : BootstrapPool{};
  const BootstrapPool& map_pool = thin ? thinned : pool;
  result.map_pool_size = map_pool.values.size();
  // The thinned pool's MAP differs a little from the whole pool's: its
  // replicates are moved by the difference (0 without thinning).
  double map_shift = 0.0;
  if (thin) {
    const std::vector<int> ones(map_pool.values.size(), 1);
    map_shift = pool_map - mean_average_precision_sorted(map_pool.values, map_pool.in_a, ones);
  }
  // The pool's walk blocks, once for all replicates: each replicate's MAP is
  // then mean_average_precision_sorted's, bit for bit, in a fraction of its time.
  const detail::MapWalkPlan map_plan(map_pool.values, map_pool.in_a);
  // Each replicate writes only its own slot: the result does not depend on
  // the thread count or scheduling.
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, counts.size()),
      [&](const tbb::blocked_range<std::size_t>& range) {
        std::vector<int> weights, map_weights;
        detail::MapWorkspace workspace;
        for (std::size_t r = range.begin(); r != range.end(); ++r) {
          replicate_weights(pool, counts[r], weights);
          result.overlap[r] = overlap_probability_sorted(pool.values, pool.in_a, weights);
          if (thin) replicate_weights(map_pool, counts[r], map_weights);
          result.map[r] = map_plan.mean_average_precision(thin ? map_weights : weights, workspace);
          if (thin) result.map[r] += map_shift;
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
