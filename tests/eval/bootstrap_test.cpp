#include "motionsim/eval/bootstrap.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <random>
#include <tuple>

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
  const BootstrapReplicates reps =
      bootstrap_statistics(pool, {{1, 1}}, mean_average_precision(a, b));
  EXPECT_DOUBLE_EQ(reps.overlap[0], overlap_probability(a, b));
  EXPECT_DOUBLE_EQ(reps.map[0], mean_average_precision(a, b));
  // Drawing movement 0 twice doubles its own pairs and drops pairs with
  // movement 1: b is empty (overlap NaN), and MAP is over a's copies alone.
  const BootstrapReplicates only_zero =
      bootstrap_statistics(pool, {{2, 0}}, mean_average_precision(a, b));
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
  const auto r1 =
      bootstrap_statistics(pool, draw_movement_counts(6, 200, 7), mean_average_precision(a, b));
  const auto r2 =
      bootstrap_statistics(pool, draw_movement_counts(6, 200, 7), mean_average_precision(a, b));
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

// A pool shaped like an evaluation's: `movements` movements, each with
// `within` scores of set a and `across` of set b (pairs with other movements).
struct ShapedPool {
  std::vector<double> a, b;
  std::vector<std::pair<int, int>> am, bm;
};
ShapedPool shaped_pool(int movements, int within, int across, double spread, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  ShapedPool pool;
  for (int m = 0; m < movements; ++m) {
    const double difficulty = 0.1 * (m % 4);  // movements differ, as real ones do
    for (int k = 0; k < within; ++k) {
      pool.a.push_back(0.6 - difficulty + spread * noise(rng));
      pool.am.push_back({m, m});
    }
    for (int k = 0; k < across; ++k) {
      const int other = (m + 1 + k % (movements - 1)) % movements;
      pool.b.push_back(0.3 + spread * noise(rng));
      pool.bm.push_back({std::min(m, other), std::max(m, other)});
    }
  }
  return pool;
}

TEST(Bootstrap, ThinningKeepsExactlyTheLimitSortedAndEveryShare) {
  const ShapedPool shaped = shaped_pool(7, 60, 45, 0.2, 5);
  const BootstrapPool pool = make_bootstrap_pool(shaped.a, shaped.am, shaped.b, shaped.bm);
  // At or under the limit: the pool itself.
  const BootstrapPool same = thin_bootstrap_pool(pool, pool.values.size());
  EXPECT_EQ(same.values, pool.values);
  EXPECT_EQ(same.movement_b, pool.movement_b);

  const std::size_t limit = 100;  // of 735
  const BootstrapPool thinned = thin_bootstrap_pool(pool, limit);
  ASSERT_EQ(thinned.values.size(), limit);
  EXPECT_TRUE(std::is_sorted(thinned.values.begin(), thinned.values.end()));
  // Each (set, movements) key keeps its share, within one score, and its
  // kept scores span its quantiles (the lowest kept is in its lower third).
  std::map<std::tuple<int, int, int>, std::vector<double>> full, kept;
  for (std::size_t k = 0; k < pool.values.size(); ++k)
    full[{pool.in_a[k], pool.movement_a[k], pool.movement_b[k]}].push_back(pool.values[k]);
  for (std::size_t k = 0; k < thinned.values.size(); ++k) {
    kept[{thinned.in_a[k], thinned.movement_a[k], thinned.movement_b[k]}].push_back(
        thinned.values[k]);
    // A kept score is one of the pool's, with its set and movements.
    bool found = false;
    for (std::size_t j = 0; j < pool.values.size() && !found; ++j) {
      found = pool.values[j] == thinned.values[k] && pool.in_a[j] == thinned.in_a[k] &&
              pool.movement_a[j] == thinned.movement_a[k] &&
              pool.movement_b[j] == thinned.movement_b[k];
    }
    EXPECT_TRUE(found);
  }
  const double f = static_cast<double>(limit) / static_cast<double>(pool.values.size());
  for (const auto& [key, values] : full) {
    const double share = f * static_cast<double>(values.size());
    const auto it = kept.find(key);
    const double got = it == kept.end() ? 0.0 : static_cast<double>(it->second.size());
    EXPECT_LE(std::abs(got - share), 1.0 + 1e-9);
    if (it != kept.end() && values.size() >= 30) {
      EXPECT_LE(it->second.front(), values[values.size() / 3]);
      EXPECT_GE(it->second.back(), values[2 * values.size() / 3]);
    }
  }
}

TEST(Bootstrap, UnthinnedPoolsGiveTheExactBootstrap) {
  // Under the limit nothing changes: every replicate is the weighted MAP of
  // the whole pool, bit for bit (the paper's 48 takes stay as they were).
  const ShapedPool shaped = shaped_pool(5, 30, 24, 0.25, 9);
  const BootstrapPool pool = make_bootstrap_pool(shaped.a, shaped.am, shaped.b, shaped.bm);
  const auto counts = draw_movement_counts(5, 40, 3);
  const auto reps = bootstrap_statistics(pool, counts, mean_average_precision(shaped.a, shaped.b));
  EXPECT_EQ(reps.map_pool_size, pool.values.size());
  std::vector<int> weights;
  for (std::size_t r = 0; r < counts.size(); ++r) {
    replicate_weights(pool, counts[r], weights);
    EXPECT_EQ(reps.map[r], mean_average_precision_sorted(pool.values, pool.in_a, weights));
  }
}

TEST(Bootstrap, ThinnedIntervalsAgreeWithTheExactOnes) {
  // 12 movements, 1,560 scores: the exact bootstrap against the one on a
  // thinned copy of 400 scores. The all-ones replicate is the whole pool's
  // MAP (the shift), and the 95% interval's ends move by less than a
  // quarter of its width (the percentile of 400 replicates itself moves by
  // about a tenth between seeds).
  const ShapedPool shaped = shaped_pool(12, 70, 60, 0.22, 21);
  const BootstrapPool pool = make_bootstrap_pool(shaped.a, shaped.am, shaped.b, shaped.bm);
  const double pool_map = mean_average_precision(shaped.a, shaped.b);
  std::vector<std::vector<int>> counts = draw_movement_counts(12, 400, 77);
  counts.push_back(std::vector<int>(12, 1));
  const auto exact = bootstrap_statistics(pool, counts, pool_map, pool.values.size());
  const auto thinned = bootstrap_statistics(pool, counts, pool_map, 400);
  EXPECT_EQ(thinned.map_pool_size, 400u);
  EXPECT_NEAR(thinned.map.back(), pool_map, 1e-12);
  EXPECT_EQ(exact.map.back(), pool_map);
  EXPECT_EQ(thinned.overlap, exact.overlap);  // the overlap is never thinned
  counts.pop_back();
  std::vector<double> exact_map(exact.map.begin(), exact.map.end() - 1);
  std::vector<double> thinned_map(thinned.map.begin(), thinned.map.end() - 1);
  const ConfidenceInterval e = percentile_interval(exact_map);
  const ConfidenceInterval t = percentile_interval(thinned_map);
  const double width = e.high - e.low;
  ASSERT_GT(width, 0.02);
  EXPECT_LT(std::abs(t.low - e.low), 0.25 * width);
  EXPECT_LT(std::abs(t.high - e.high), 0.25 * width);
  // Replicate by replicate the two go together.
  double sxy = 0, sxx = 0, syy = 0, mx = 0, my = 0;
  const double n = static_cast<double>(exact_map.size());
  for (std::size_t r = 0; r < exact_map.size(); ++r) {
    mx += exact_map[r] / n;
    my += thinned_map[r] / n;
  }
  for (std::size_t r = 0; r < exact_map.size(); ++r) {
    sxy += (exact_map[r] - mx) * (thinned_map[r] - my);
    sxx += (exact_map[r] - mx) * (exact_map[r] - mx);
    syy += (thinned_map[r] - my) * (thinned_map[r] - my);
  }
  EXPECT_GT(sxy / std::sqrt(sxx * syy), 0.9);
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
