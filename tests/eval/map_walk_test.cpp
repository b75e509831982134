#include "eval/map_walk.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "motionsim/eval/bootstrap.h"
#include "motionsim/eval/statistics.h"

namespace motionsim {
namespace {

using detail::MapWalkPlan;
using detail::MapWorkspace;

// Bit for bit: also tells -0.0 from 0.0, and a NaN equals the same NaN.
std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }

struct Pool {
  std::vector<double> values;
  std::vector<std::uint8_t> in_a;
};

// `levels` > 0 draws values from that many levels (many ties); 0 draws
// continuous values. `share_a` is the probability of a score being in A.
Pool random_pool(std::mt19937_64& rng, int size, int levels, double share_a) {
  std::vector<double> a, b;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int k = 0; k < size; ++k) {
    const double u = unit(rng);
    const double v = levels > 0 ? std::floor(unit(rng) * levels) * 0.25 : unit(rng);
    (u < share_a ? a : b).push_back(v);
  }
  const SortedPool sorted = sort_pool(a, b);
  return {sorted.values, sorted.in_a};
}

// Weights 0..max_weight, each 0 with probability `zero_share`.
std::vector<int> random_weights(std::mt19937_64& rng, std::size_t size, double zero_share,
                                int max_weight) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<int> weights(size);
  for (auto& w : weights)
    w = unit(rng) < zero_share ? 0 : 1 + static_cast<int>(unit(rng) * max_weight);
  return weights;
}

// The plan (default cap, and a tiny cap that sends most walks on the fly)
// against the plain walk on one weighting.
void expect_plan_equals_plain(const Pool& pool, std::span<const int> weights,
                              const MapWalkPlan& plan, const MapWalkPlan& capped,
                              MapWorkspace& workspace) {
  const double plain = mean_average_precision_sorted(pool.values, pool.in_a, weights);
  EXPECT_EQ(bits(plan.mean_average_precision(weights, workspace)), bits(plain)) << plain;
  EXPECT_EQ(bits(capped.mean_average_precision(weights, workspace)), bits(plain)) << plain;
}

TEST(MapWalkPlan, EqualsThePlainWalkOnRandomPools) {
  std::mt19937_64 rng(20261215);
  const int sizes[] = {1, 2, 3, 4, 5, 8, 13, 40, 100, 333, 1000, 2000};
  const int level_choices[] = {0, 1, 2, 3, 8, 40};
  const double shares[] = {0.5, 0.1, 0.9, 0.0, 1.0};
  int checked = 0;
  for (int size : sizes) {
    for (int levels : level_choices) {
      for (double share : shares) {
        if (size >= 1000 && share != 0.5 && levels != 3) continue;  // keep the big pools few
        const Pool pool = random_pool(rng, size, levels, share);
        const MapWalkPlan plan(pool.values, pool.in_a);
        const MapWalkPlan capped(pool.values, pool.in_a, 3 * pool.values.size() / 2 + 1);
        ASSERT_TRUE(plan.planned());
        EXPECT_LE(capped.boundary_count(), 3 * pool.values.size() / 2 + 1);
        MapWorkspace workspace;
        const int rounds = size >= 1000 ? 3 : 12;
        for (int round = 0; round < rounds; ++round) {
          const std::vector<int> ones(pool.values.size(), 1);
          expect_plan_equals_plain(pool, ones, plan, capped, workspace);
          // Many zeros, small multiplicities (the query's own copies too).
          expect_plan_equals_plain(pool, random_weights(rng, pool.values.size(), 0.6, 3), plan,
                                   capped, workspace);
          expect_plan_equals_plain(pool, random_weights(rng, pool.values.size(), 0.2, 9), plan,
                                   capped, workspace);
          expect_plan_equals_plain(pool, random_weights(rng, pool.values.size(), 0.95, 2), plan,
                                   capped, workspace);
          // A whole set removed (the other one, or everything, left).
          for (int removed = 0; removed < 2; ++removed) {
            std::vector<int> weights = random_weights(rng, pool.values.size(), 0.3, 4);
            for (std::size_t k = 0; k < weights.size(); ++k) {
              if (pool.in_a[k] == removed) weights[k] = 0;
            }
            expect_plan_equals_plain(pool, weights, plan, capped, workspace);
          }
          checked += 6;
        }
      }
    }
  }
  EXPECT_GT(checked, 2000);
}

TEST(MapWalkPlan, HandAnswersThroughThePlan) {
  // The hand-derived cases of statistics_test, through the plan.
  MapWorkspace workspace;
  {
    // A = {5, 5}, B = {5}: pool A5, A5, B5; MAP 2/3 (see statistics_test).
    const std::vector<double> values = {5, 5, 5};
    const std::vector<std::uint8_t> in_a = {1, 1, 0};
    const MapWalkPlan plan(values, in_a);
    const std::vector<int> ones = {1, 1, 1};
    EXPECT_DOUBLE_EQ(plan.mean_average_precision(ones, workspace), 2.0 / 3.0);
  }
  {
    // A = {1, 2, 4} with 4 drawn twice, B = {3, 5, 6}: equals the pool
    // with an explicit copy of 4.
    const std::vector<double> values = {1, 2, 3, 4, 5, 6};
    const std::vector<std::uint8_t> in_a = {1, 1, 0, 1, 0, 0};
    const MapWalkPlan plan(values, in_a);
    const std::vector<int> weights = {1, 1, 1, 2, 1, 1};
    EXPECT_NEAR(
        plan.mean_average_precision(weights, workspace),
        mean_average_precision(std::vector<double>{1, 2, 4, 4}, std::vector<double>{3, 5, 6}),
        1e-14);
    // Every weight 0 (or negative, which the plain walk drops too): NaN.
    EXPECT_TRUE(
        std::isnan(plan.mean_average_precision(std::vector<int>{0, 0, 0, 0, 0, 0}, workspace)));
    const std::vector<int> negative = {1, -2, 1, 0, 3, -1};
    EXPECT_EQ(bits(plan.mean_average_precision(negative, workspace)),
              bits(mean_average_precision_sorted(values, in_a, negative)));
  }
  {
    // An empty pool.
    const MapWalkPlan plan(std::vector<double>{}, std::vector<std::uint8_t>{});
    EXPECT_TRUE(std::isnan(plan.mean_average_precision(std::vector<int>{}, workspace)));
  }
}

TEST(MapWalkPlan, NonFiniteScoresAreLeftToThePlainWalk) {
  const std::vector<double> values = {0.0, 1.0, std::nan("")};
  const std::vector<std::uint8_t> in_a = {1, 0, 1};
  EXPECT_FALSE(MapWalkPlan(values, in_a).planned());
}

TEST(MapWalkPlan, PoolsBeyondSixteenBitCursorsArePlannedToo) {
  // 70000 scores (one long run of A, a few B at the top, ties of three):
  // past 16-bit cursors, a library's pool; planned, with and without a cap
  // small enough that every query continues on the fly (from cursor 0 on
  // the left too), and still the plain walk's answer under weights.
  std::vector<double> values(70000);
  std::vector<std::uint8_t> in_a(values.size(), 1);
  for (std::size_t k = 0; k < values.size(); ++k) values[k] = static_cast<double>(k / 3);
  for (std::size_t k = values.size() - 5; k < values.size(); ++k) in_a[k] = 0;
  for (std::size_t k = 0; k < 7; ++k) in_a[k * 9000 + 1] = 0;
  const MapWalkPlan plan(values, in_a);
  const MapWalkPlan capped(values, in_a, values.size());  // one block per query
  EXPECT_TRUE(plan.planned());
  EXPECT_EQ(plan.truncated_queries(), 0u);
  EXPECT_GT(capped.truncated_queries(), 0u);
  MapWorkspace workspace;
  std::vector<int> weights(values.size(), 1);
  for (std::size_t k = 0; k < weights.size(); k += 7) weights[k] = (k / 7) % 3;  // 0, 1 or 2
  for (const std::vector<int>& w : {std::vector<int>(values.size(), 1), weights}) {
    const double plain = mean_average_precision_sorted(values, in_a, w);
    EXPECT_EQ(bits(plan.mean_average_precision(w, workspace)), bits(plain));
    EXPECT_EQ(bits(capped.mean_average_precision(w, workspace)), bits(plain));
  }
}

// The evaluation's shape: 16 movements; a "similar" set of 36 pairs within
// each movement (weight c_i) and a "dissimilar" set of 30 pairs across
// movements per movement (weight c_i c_j), overlapping score ranges.
struct BcuShaped {
  std::vector<double> a, b;
  std::vector<std::pair<int, int>> am, bm;
};
BcuShaped bcu_shaped(std::uint64_t seed, int levels) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  auto quantize = [&](double v) { return levels > 0 ? std::round(v * levels) / levels : v; };
  BcuShaped shaped;
  for (int m = 0; m < 16; ++m) {
    for (int k = 0; k < 36; ++k) {
      shaped.a.push_back(quantize(0.6 + 0.25 * noise(rng)));
      shaped.am.push_back({m, m});
    }
    for (int k = 0; k < 30; ++k) {
      shaped.b.push_back(quantize(0.3 + 0.25 * noise(rng)));
      shaped.bm.push_back({m, (m + 1 + k % 15) % 16});
    }
  }
  return shaped;
}

TEST(MapWalkPlan, EqualsThePlainWalkOnBcuShapedReplicates) {
  for (int levels : {0, 20}) {
    const BcuShaped shaped = bcu_shaped(levels + 5, levels);
    const BootstrapPool pool = make_bootstrap_pool(shaped.a, shaped.am, shaped.b, shaped.bm);
    ASSERT_EQ(pool.values.size(), 1056u);
    const MapWalkPlan plan(pool.values, pool.in_a);
    EXPECT_EQ(plan.truncated_queries(), 0u);
    EXPECT_LT(plan.boundary_count() * 8, 20'000'000u);  // the memory bound of the brief
    MapWorkspace workspace;
    std::vector<int> weights;
    for (const auto& counts : draw_movement_counts(16, 300, 99)) {
      replicate_weights(pool, counts, weights);
      EXPECT_EQ(bits(plan.mean_average_precision(weights, workspace)),
                bits(mean_average_precision_sorted(pool.values, pool.in_a, weights)));
    }
  }
}

TEST(MapWalkPlan, BootstrapStatisticsUnchanged) {
  // bootstrap_statistics (through the plan) against the plain per-replicate
  // computation it replaced, on random pools and counts.
  std::mt19937_64 rng(4242);
  for (int round = 0; round < 12; ++round) {
    const int movements = 2 + round;
    std::uniform_int_distribution<int> movement(0, movements - 1);
    std::uniform_int_distribution<int> level(0, 6 + round);
    std::vector<double> a, b;
    std::vector<std::pair<int, int>> am, bm;
    for (int k = 0; k < 10 * movements; ++k) {
      const int m = movement(rng);
      a.push_back(level(rng) * 0.5);
      am.push_back({m, m});
      b.push_back(level(rng) * 0.5 + 1.0);
      bm.push_back({m, movement(rng)});
    }
    const BootstrapPool pool = make_bootstrap_pool(a, am, b, bm);
    const auto counts = draw_movement_counts(movements, 150, 1000 + round);
    const BootstrapReplicates replicates =
        bootstrap_statistics(pool, counts,
                             mean_average_precision_sorted(
                                 pool.values, pool.in_a, std::vector<int>(pool.values.size(), 1)));
    ASSERT_EQ(replicates.map.size(), counts.size());
    std::vector<int> weights;
    for (std::size_t r = 0; r < counts.size(); ++r) {
      replicate_weights(pool, counts[r], weights);
      EXPECT_EQ(bits(replicates.map[r]),
                bits(mean_average_precision_sorted(pool.values, pool.in_a, weights)));
      EXPECT_EQ(bits(replicates.overlap[r]),
                bits(overlap_probability_sorted(pool.values, pool.in_a, weights)));
    }
  }
  // No replicates: empty results.
  const BootstrapPool pool =
      make_bootstrap_pool(std::vector<double>{1.0}, std::vector<std::pair<int, int>>{{0, 0}},
                          std::vector<double>{}, std::vector<std::pair<int, int>>{});
  const BootstrapReplicates none = bootstrap_statistics(pool, {}, 0.0);
  EXPECT_TRUE(none.map.empty());
  EXPECT_TRUE(none.overlap.empty());
}

}  // namespace
}  // namespace motionsim
