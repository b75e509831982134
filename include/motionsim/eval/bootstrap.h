#pragma once
// Bootstrap confidence intervals for the overlap and MAP tests, resampling
// MOVEMENTS with replacement (the unit the takes were recorded in), not
// pairs: pairs of one movement are not independent.
//
// A replicate draws m movements out of m with replacement; movement i drawn
// c_i times contributes each of its pairs c_i times, and a Dissimilar pair
// between movements i != j contributes c_i * c_j times. Scores are never
// recomputed: each replicate only changes the weights of a pre-sorted pool.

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

struct BootstrapReplicates {
  std::vector<double> overlap;  // one value per replicate (NaN when a set came out empty)
  std::vector<double> map;
};
BootstrapReplicates bootstrap_statistics(const BootstrapPool& pool,
                                         const std::vector<std::vector<int>>& counts);

struct ConfidenceInterval {
  double low = 0.0;
  double high = 0.0;
};
// The 2.5th and 97.5th percentiles (linear interpolation) of the finite
// replicate values; NaN bounds when there are none.
ConfidenceInterval percentile_interval(std::span<const double> replicates, double level = 0.95);

}  // namespace motionsim
