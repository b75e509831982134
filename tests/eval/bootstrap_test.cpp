#include "motionsim/eval/bootstrap.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "motionsim/eval/statistics.h"

namespace motionsim {
namespace {

TEST(Bootstrap, CountsAreDeterministicAndSumToM) {
  const auto first = draw_movement_counts(5, 50, 42);
  const auto again = draw_movement_counts(5, 50, 42);
  const auto other = draw_movement_counts(5, 50, 43);
  EXPECT_EQ(first, again);
  EXPECT_NE(first, other);
  for (const auto& counts : first) {
    ASSERT_EQ(counts.size(), 5u);
    EXPECT_EQ(std::accumulate(counts.begin(), counts.end(), 0), 5);  // m draws out of m
  }
}

TEST(Bootstrap, WeightsFollowMovementMultiplicity) {
  // Within-movement scores weigh c_i; cross-movement ones c_i * c_j.
  const std::vector<double> a = {0.9, 0.8};
  const std::vector<std::pair<int, int>> am = {{0, 0}, {1, 1}};
  const std::vector<double> b = {0.1, 0.2};
  const std::vector<std::pair<int, int>> bm = {{0, 1}, {1, 2}};
  const BootstrapPool pool = make_bootstrap_pool(a, am, b, bm);
  std::vector<int> weights;
  replicate_weights(pool, std::vector<int>{2, 1, 0}, weights);
  // Pool ascending: 0.1 (0,1), 0.2 (1,2), 0.8 (1,1), 0.9 (0,0).
  EXPECT_EQ(weights, (std::vector<int>{2, 0, 1, 2}));
}

TEST(Bootstrap, AllOnesReplicateReproducesThePlainStatistics) {
  const std::vector<double> a = {1, 2, 4, 7};
  const std::vector<std::pair<int, int>> am = {{0, 0}, {0, 0}, {1, 1}, {1, 1}};
  const std::vector<double> b = {3, 5, 6};
  const std::vector<std::pair<int, int>> bm = {{0, 1}, {0, 1}, {0, 1}};
  const BootstrapPool pool = make_bootstrap_pool(a, am, b, bm);
  const BootstrapReplicates reps = bootstrap_statistics(pool, {{1, 1}});
  EXPECT_DOUBLE_EQ(reps.overlap[0], overlap_probability(a, b));
  EXPECT_DOUBLE_EQ(reps.map[0], mean_average_precision(a, b));
  // Drawing movement 0 twice doubles its own pairs and drops pairs with
  // movement 1: b is empty (overlap NaN), and MAP is over a's copies alone.
  const BootstrapReplicates only_zero = bootstrap_statistics(pool, {{2, 0}});
  EXPECT_TRUE(std::isnan(only_zero.overlap[0]));
  EXPECT_DOUBLE_EQ(only_zero.map[0], mean_average_precision(std::vector<double>{1, 1, 2, 2}, {}));
}

TEST(Bootstrap, SameSeedSameIntervals) {
  std::vector<double> a, b;
  std::vector<std::pair<int, int>> am, bm;
  for (int m = 0; m < 6; ++m) {
    for (int k = 0; k < 5; ++k) {
      a.push_back(m * 0.3 + k * 0.1);
      am.push_back({m, m});
      b.push_back(m * 0.2 + k * 0.13 + 0.5);
      bm.push_back({m, (m + 1) % 6});
    }
  }
  const BootstrapPool pool = make_bootstrap_pool(a, am, b, bm);
  const auto r1 = bootstrap_statistics(pool, draw_movement_counts(6, 200, 7));
  const auto r2 = bootstrap_statistics(pool, draw_movement_counts(6, 200, 7));
  // Equal element by element (NaN where a replicate left a set empty).
  ASSERT_EQ(r1.overlap.size(), r2.overlap.size());
  for (std::size_t i = 0; i < r1.overlap.size(); ++i) {
    EXPECT_TRUE(r1.overlap[i] == r2.overlap[i] ||
                (std::isnan(r1.overlap[i]) && std::isnan(r2.overlap[i])));
    EXPECT_EQ(r1.map[i], r2.map[i]);
  }
  const ConfidenceInterval ci = percentile_interval(r1.overlap);
  EXPECT_LE(ci.low, ci.high);
  const double plain = overlap_probability(a, b);
  EXPECT_LE(ci.low, plain + 0.05);
  EXPECT_GE(ci.high, plain - 0.05);
}

TEST(Bootstrap, PercentileIntervalSkipsNaN) {
  // 0..100 plus NaNs: 2.5th / 97.5th percentiles of 101 values are 2.5 and 97.5.
  std::vector<double> values;
  for (int i = 0; i <= 100; ++i) values.push_back(i);
  values.push_back(std::nan(""));
  const ConfidenceInterval ci = percentile_interval(values);
  EXPECT_NEAR(ci.low, 2.5, 1e-12);
  EXPECT_NEAR(ci.high, 97.5, 1e-12);
}

}  // namespace
}  // namespace motionsim
