#pragma once
// Bootstrap confidence intervals for the overlap and MAP tests, resampling
// MOVEMENTS with replacement (the unit the takes were recorded in), not
// pairs: pairs of one movement are not independent.
//
// A replicate draws m movements out of m with replacement; movement i drawn
// c_i times contributes each of its pairs c_i times, and a Dissimilar pair
// between movements i != j contributes c_i * c_j times. Scores are never
// recomputed: each replicate only changes the weights of a pre-sorted pool.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace motionsim {

// counts[r][i]: how often replicate r drew movement i. Deterministic for a
// seed on every platform (mt19937_64 and rejection sampling, no
// implementation-defined distributions).
std::vector<std::vector<int>> draw_movement_counts(int movement_count, int replicates,
                                                   std::uint64_t seed);

// The pooled scores of the two sets of one comparison, sorted once.
struct BootstrapPool {
  std::vector<double> values;      // ascending
  std::vector<std::uint8_t> in_a;  // 1 for the first set
  std::vector<int> movement_a;     // movements of each score's pair
  std::vector<int> movement_b;     // (equal for within-movement pairs)
};
// `a_movements[i]` / `b_movements[i]` give the two movements of score i of
// each set (the same twice for pairs within one movement).
BootstrapPool make_bootstrap_pool(std::span<const double> a,
                                  std::span<const std::pair<int, int>> a_movements,
                                  std::span<const double> b,
                                  std::span<const std::pair<int, int>> b_movements);

// Weight of each pooled score under one replicate's movement counts.
void replicate_weights(const BootstrapPool& pool, std::span<const int> counts,
                       std::vector<int>& out_weights);

// The bootstrap MAP of a pool larger than this many scores is computed on a
// thinned copy of it (thin_bootstrap_pool). The MAP walks each query's
// neighbours (O(Q^2) per replicate when the two sets overlap), so 1000
// replicates of a 22,000-score pool would take an hour; on this many scores
// they take about 10 ms of CPU per replicate and pool. The paper's 48 takes
// (pools of 240 and 1,056 scores) are far below it: their intervals are the
// exact bootstrap's.
inline constexpr std::size_t kBootstrapMapPoolLimit = 2000;

// A copy of `pool` with about `limit` of its scores, chosen by systematic
// sampling over the scores ordered by (set, movements, value): every set and
// movement pair keeps its share of the scores, spread over its quantiles.
// Returns the pool itself when it has at most `limit` scores. Deterministic.
BootstrapPool thin_bootstrap_pool(const BootstrapPool& pool, std::size_t limit);

struct BootstrapReplicates {
  std::vector<double> overlap;  // one value per replicate (NaN when a set came out empty)
  std::vector<double> map;
  std::size_t map_pool_size = 0;  // scores the MAP replicates were computed on
};
// Overlap replicates on the whole pool (linear per replicate). MAP
// replicates on the pool, or on its thinned copy when it has more than
// `map_pool_limit` scores: each is then moved by pool_map - MAP(thinned), so
// that the replicates lie around the whole pool's value as they would
// without thinning. `pool_map` is the MAP of the whole pool (the point
// value, mean_average_precision on the same scores).
BootstrapReplicates bootstrap_statistics(const BootstrapPool& pool,
                                         const std::vector<std::vector<int>>& counts,
                                         double pool_map,
                                         std::size_t map_pool_limit = kBootstrapMapPoolLimit);

struct ConfidenceInterval {
  double low = 0.0;
  double high = 0.0;
};
// The 2.5th and 97.5th percentiles (linear interpolation) of the finite
// replicate values; NaN bounds when there are none.
ConfidenceInterval percentile_interval(std::span<const double> replicates, double level = 0.95);

}  // namespace motionsim
