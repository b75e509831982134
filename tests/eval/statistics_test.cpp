#include "motionsim/eval/statistics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace motionsim {
namespace {

TEST(NormalDistribution, KnownQuantilesAndTails) {
  // Standard normal table values (also scipy.stats.norm.ppf / cdf).
  EXPECT_NEAR(normal_quantile(0.975), 1.959963984540054, 1e-13);
  EXPECT_NEAR(normal_quantile(0.3), -0.5244005127080409, 1e-13);
  EXPECT_NEAR(normal_quantile(1e-10), -6.361340902404056, 1e-10);
  EXPECT_DOUBLE_EQ(normal_quantile(0.5), 0.0);
  EXPECT_NEAR(normal_cdf(-3.0), 0.0013498980316300933, 1e-16);
  EXPECT_NEAR(normal_sf(3.0), 0.0013498980316300933, 1e-16);
  EXPECT_TRUE(std::isnan(normal_quantile(0.0)));
  EXPECT_TRUE(std::isnan(normal_quantile(1.0)));
  EXPECT_TRUE(std::isnan(normal_quantile(std::nan(""))));
  // Round trip across the range.
  for (double p : {1e-300, 1e-8, 0.01, 0.2, 0.5, 0.77, 0.999, 1 - 1e-12}) {
    EXPECT_NEAR(normal_cdf(normal_quantile(p)) / p, 1.0, 1e-12) << p;
  }
}

TEST(Overlap, FullySeparatedSetsGiveZero) {
  const std::vector<double> a = {0.9, 0.95, 0.99};
  const std::vector<double> b = {0.1, 0.2, 0.3};
  EXPECT_DOUBLE_EQ(overlap_probability(a, b), 0.0);
  EXPECT_DOUBLE_EQ(overlap_probability(b, a), 0.0);  // direction does not matter
}

TEST(Overlap, IdenticalSetsGiveOneHalf) {
  // Every comparison is a tie or mirrored by an opposite one: U = na nb / 2.
  const std::vector<double> a = {1.0, 2.0, 3.0, 4.0};
  EXPECT_DOUBLE_EQ(overlap_probability(a, a), 0.5);
  const std::vector<double> constant = {5.0, 5.0, 5.0};
  EXPECT_DOUBLE_EQ(overlap_probability(constant, constant), 0.5);
}

TEST(Overlap, HandWorkedInterleaving) {
  // A = {1, 2, 4}, B = {3, 5, 6}: of the 9 (a, b) pairs only (4, 3) has
  // a > b, so U = 1 and p = 1/9 (B has the higher mean; P(b < a) = 1/9).
  const std::vector<double> a = {1, 2, 4};
  const std::vector<double> b = {3, 5, 6};
  EXPECT_DOUBLE_EQ(overlap_probability(a, b), 1.0 / 9.0);
  // A tie counts half: A = {1, 2, 3}, B = {3, 5, 6} gives U = 0.5.
  const std::vector<double> a_tie = {1, 2, 3};
  EXPECT_DOUBLE_EQ(overlap_probability(a_tie, b), 0.5 / 9.0);
}

TEST(Overlap, WeightsActAsCopies) {
  // Weight 2 on a score equals listing it twice.
  const std::vector<double> a = {1, 2, 4, 4};
  const std::vector<double> b = {3, 5, 6};
  const double copies = overlap_probability(a, b);
  const std::vector<double> values = {1, 2, 3, 4, 5, 6};
  const std::vector<std::uint8_t> in_a = {1, 1, 0, 1, 0, 0};
  const std::vector<int> weights = {1, 1, 1, 2, 1, 1};
  EXPECT_DOUBLE_EQ(overlap_probability_sorted(values, in_a, weights), copies);
  // U = 2 of 12 pairs (both copies of 4 above 3).
  EXPECT_DOUBLE_EQ(copies, 2.0 / 12.0);
}

TEST(Overlap, EmptySetIsNaN) {
  const std::vector<double> a = {1, 2};
  EXPECT_TRUE(std::isnan(overlap_probability(a, {})));
}

TEST(Map, FullySeparatedClustersGiveOne) {
  // Within-set gaps (1) are smaller than the gap between sets (8), so every
  // query's other same-set scores are its nearest neighbours: AP = 1.
  const std::vector<double> a = {0, 1, 2};
  const std::vector<double> b = {10, 11, 12};
  EXPECT_DOUBLE_EQ(mean_average_precision(a, b), 1.0);
}

TEST(Map, HandWorkedInterleaving) {
  // A = {1, 2, 4}, B = {3, 5, 6}; n = 2 for every query (other scores of its
  // set), AP = (sum over the first 2 ranks of P_k rel_k) / 2.
  //  q=1 (A): neighbours 2(A, d1), 3(B, d2): P1 = 1 -> AP = 1/2.
  //  q=2 (A): 1(A, d1) and 3(B, d1) tie, lower position first: 1 then 3:
  //           P1 = 1 -> AP = 1/2.
  //  q=4 (A): 3(B, d1), 5(B, d1) tie -> 3 then 5: no hit -> AP = 0.
  //  q=3 (B): 2(A, d1), 4(A, d1): AP = 0.
  //  q=5 (B): 4(A, d1), 6(B, d1): tie -> 4 then 6: P2 = 1/2 -> AP = 1/4.
  //  q=6 (B): 5(B, d1), 4(A, d2): P1 = 1 -> AP = 1/2.
  // MAP = (1/2 + 1/2 + 0 + 0 + 1/4 + 1/2) / 6 = 1.75 / 6.
  const std::vector<double> a = {1, 2, 4};
  const std::vector<double> b = {3, 5, 6};
  EXPECT_NEAR(mean_average_precision(a, b), 1.75 / 6.0, 1e-14);
  EXPECT_NEAR(mean_average_precision(b, a), 1.75 / 6.0, 1e-14);  // symmetric in the sets
}

TEST(Map, TieBreakByPosition) {
  // A = {0, 2}, B = {1}: query 0 (A) has only 1 (B, d1) then 2 (A, d2):
  // n = 1, rank 1 is B -> AP 0. Query 2 (A): 1 (B, d1) -> AP 0. Query 1 (B):
  // n = 0 -> AP 0. MAP 0.
  EXPECT_DOUBLE_EQ(mean_average_precision(std::vector<double>{0, 2}, std::vector<double>{1}), 0.0);
  // A = {0, 2}, B = {1, 3}: query 2 (A): 1 (B) and 3 (B) both at d1, then 0
  // (A, d2) at rank 3 > n = 1: AP 0. Query 1 (B): 0 (A) and 2 (A) at d1 -> 0.
  // Query 0 (A): 1 (B) first -> 0. Query 3 (B): 2 (A) first -> 0. MAP 0.
  EXPECT_DOUBLE_EQ(mean_average_precision(std::vector<double>{0, 2}, std::vector<double>{1, 3}),
                   0.0);
  // Equal values: A = {5, 5}, B = {5}. Pool order (stable): A5, A5, B5.
  // Query pos 0 (A): neighbours at distance 0: only right side -> pos 1 (A)
  // first: AP 1. Query pos 1 (A): left pos 0 (A) before right pos 2 (B):
  // AP 1. Query B: n = 0: AP 0. MAP = 2/3.
  EXPECT_NEAR(mean_average_precision(std::vector<double>{5, 5}, std::vector<double>{5}), 2.0 / 3.0,
              1e-14);
}

TEST(Map, WeightsActAsCopies) {
  // A = {1, 2, 4} with 4 drawn twice, B = {3, 5, 6}, computed with explicit
  // copies (ties among the copies resolve to the copies first either way:
  // the copy sits next to the query in the stable sort).
  const std::vector<double> values = {1, 2, 3, 4, 5, 6};
  const std::vector<std::uint8_t> in_a = {1, 1, 0, 1, 0, 0};
  const std::vector<int> weights = {1, 1, 1, 2, 1, 1};
  const double weighted = mean_average_precision_sorted(values, in_a, weights);
  const double copies =
      mean_average_precision(std::vector<double>{1, 2, 4, 4}, std::vector<double>{3, 5, 6});
  EXPECT_NEAR(weighted, copies, 1e-14);
  // Weight 0 removes a score.
  const std::vector<int> drop_last = {1, 1, 1, 1, 1, 0};
  EXPECT_NEAR(mean_average_precision_sorted(values, in_a, drop_last),
              mean_average_precision(std::vector<double>{1, 2, 4}, std::vector<double>{3, 5}),
              1e-14);
}

TEST(Map, AgreesWithSortingEveryNeighbourList) {
  // Differential test: the two-pointer walk against a brute-force ranking by
  // (distance, pool position) for a pseudo-random pool with ties.
  std::vector<double> a, b;
  unsigned state = 12345;
  auto next = [&] {
    state = state * 1103515245u + 12345u;
    return static_cast<double>((state >> 16) % 20);
  };
  for (int i = 0; i < 25; ++i) a.push_back(next());
  for (int i = 0; i < 30; ++i) b.push_back(next() + 5);
  const SortedPool pool = sort_pool(a, b);
  const int q_total = static_cast<int>(pool.values.size());
  double ap_sum = 0.0;
  for (int p = 0; p < q_total; ++p) {
    std::vector<int> others;
    for (int k = 0; k < q_total; ++k)
      if (k != p) others.push_back(k);
    // Documented order: distance, then scores below the query's position
    // before those above, then nearer in the pool first.
    std::sort(others.begin(), others.end(), [&](int x, int y) {
      const double dx = std::abs(pool.values[x] - pool.values[p]),
                   dy = std::abs(pool.values[y] - pool.values[p]);
      if (dx != dy) return dx < dy;
      if ((x < p) != (y < p)) return x < p;
      return std::abs(x - p) < std::abs(y - p);
    });
    const int n = (pool.in_a[p] ? 25 : 30) - 1;
    int hits = 0;
    double sum = 0.0;
    for (int k = 1; k <= n; ++k) {
      if (pool.in_a[others[k - 1]] == pool.in_a[p]) sum += static_cast<double>(++hits) / k;
    }
    ap_sum += sum / n;
  }
  EXPECT_NEAR(mean_average_precision(a, b), ap_sum / q_total, 1e-12);
}

TEST(Map, RandomWeightsAgreeWithExplicitCopies) {
  // Differential test of the weighted block walk: weights w against a pool
  // listing each score w times (values with ties, weights 0..3).
  unsigned state = 777;
  auto next = [&] {
    state = state * 1103515245u + 12345u;
    return (state >> 16) % 1000u;
  };
  for (int round = 0; round < 20; ++round) {
    std::vector<double> a, b;
    for (int i = 0; i < 15; ++i) a.push_back(static_cast<double>(2 * (next() % 8)));
    for (int i = 0; i < 18; ++i) b.push_back(static_cast<double>(2 * (next() % 8) + 5));
    const SortedPool pool = sort_pool(a, b);
    std::vector<int> weights(pool.values.size());
    std::vector<double> copies_a, copies_b;
    for (std::size_t k = 0; k < weights.size(); ++k) {
      weights[k] = static_cast<int>(next() % 4);
      for (int c = 0; c < weights[k]; ++c)
        (pool.in_a[k] ? copies_a : copies_b).push_back(pool.values[k]);
    }
    EXPECT_NEAR(mean_average_precision_sorted(pool.values, pool.in_a, weights),
                mean_average_precision(copies_a, copies_b), 1e-12)
        << round;
  }
}

TEST(ShapiroWilk, ExactCaseOfThree) {
  // n = 3: a = 1/sqrt(2), W = (x3 - x1)^2 / 2 / SS. For {1, 2, 4}: SS = 14/3,
  // W = 4.5 / (14/3) = 27/28; p = 6/pi (asin(sqrt(W)) - pi/3).
  const std::vector<double> x = {1, 2, 4};
  const NormalityResult r = shapiro_wilk(x);
  ASSERT_TRUE(r.valid);
  EXPECT_NEAR(r.statistic, 27.0 / 28.0, 1e-12);
  EXPECT_NEAR(r.p_value, 6.0 / M_PI * (std::asin(std::sqrt(27.0 / 28.0)) - M_PI / 3.0), 1e-12);
  EXPECT_NEAR(r.p_value, 0.6368856, 1e-5);  // scipy.stats.shapiro (single precision)
}

TEST(ShapiroWilk, MatchesPublishedImplementation) {
  // Oracles from scipy.stats.shapiro 1.10.1 (the AS R94 Fortran code, single
  // precision, hence the tolerances). Heights sample: the n <= 11 branch.
  const std::vector<double> heights = {148, 154, 158, 160, 161, 162, 166, 170, 182, 195, 236};
  NormalityResult r = shapiro_wilk(heights);
  EXPECT_NEAR(r.statistic, 0.7888147830963135, 2e-6);
  EXPECT_NEAR(r.p_value, 0.006703833118081093, 1e-5);
  // n = 20, the n > 11 branch.
  std::vector<double> ramp;
  for (int i = 1; i <= 20; ++i) ramp.push_back(i);
  r = shapiro_wilk(ramp);
  EXPECT_NEAR(r.statistic, 0.9603754281997681, 2e-6);
  EXPECT_NEAR(r.p_value, 0.55137699842453, 1e-4);
  EXPECT_TRUE(r.passes());
  // A skewed sample of 12 fails at alpha 0.05.
  const std::vector<double> skewed = {0.1, 0.2, 0.2, 0.5,  0.9,  1.4,
                                      2.5, 4.1, 7.7, 12.0, 20.3, 33.1};
  r = shapiro_wilk(skewed);
  EXPECT_NEAR(r.statistic, 0.7226152420043945, 2e-6);
  EXPECT_NEAR(r.p_value, 0.0014039539964869618, 1e-5);
  EXPECT_FALSE(r.passes());
  // n = 5 (the n <= 5 normalisation branch).
  r = shapiro_wilk(std::vector<double>{1, 2, 3, 4, 100});
  EXPECT_NEAR(r.statistic, 0.5773067474365234, 2e-6);
  EXPECT_NEAR(r.p_value, 0.00030538890860043466, 1e-5);
}

TEST(ShapiroWilk, RejectsUnusableSamples) {
  EXPECT_FALSE(shapiro_wilk(std::vector<double>{1, 2}).valid);
  EXPECT_FALSE(shapiro_wilk(std::vector<double>{3, 3, 3, 3}).valid);
  EXPECT_FALSE(shapiro_wilk(std::vector<double>{1, 2, std::nan("")}).valid);
  EXPECT_FALSE(shapiro_wilk(std::vector<double>(5001, 1.0)).valid);
}

TEST(DagostinoSkew, SymmetricSampleHasZeroStatistic) {
  // Third central moment of a symmetric sample is 0, so Z = 0 and p = 1.
  const std::vector<double> x = {-4, -2, -1, 0, 0, 1, 2, 4, -3, 3};
  const NormalityResult r = dagostino_skew(x);
  ASSERT_TRUE(r.valid);
  EXPECT_NEAR(r.statistic, 0.0, 1e-12);
  EXPECT_NEAR(r.p_value, 1.0, 1e-12);
}

TEST(DagostinoSkew, MatchesPublishedImplementation) {
  // scipy.stats.skewtest 1.10.1 (double precision).
  const std::vector<double> heights = {148, 154, 158, 160, 161, 162, 166, 170, 182, 195, 236};
  NormalityResult r = dagostino_skew(heights);
  EXPECT_NEAR(r.statistic, 2.778857976990341, 1e-10);
  EXPECT_NEAR(r.p_value, 0.00545503697474019, 1e-12);
  const std::vector<double> z = {2.1, 3.4, 1.9, 5.6, 4.4, 3.3, 2.8, 4.0, 3.9, 6.1};
  r = dagostino_skew(z);
  EXPECT_NEAR(r.statistic, 0.6356348804895999, 1e-10);
  EXPECT_NEAR(r.p_value, 0.5250144293577912, 1e-10);
  EXPECT_FALSE(dagostino_skew(std::vector<double>{1, 2, 3, 4, 5, 6, 7}).valid);  // n < 8
}

TEST(DagostinoKurtosis, MatchesPublishedImplementation) {
  // scipy.stats.kurtosistest 1.10.1 (double precision).
  const std::vector<double> heights = {148, 154, 158, 160, 161, 162, 166, 170, 182, 195, 236};
  NormalityResult r = dagostino_kurtosis(heights);
  EXPECT_NEAR(r.statistic, 2.304823521424086, 1e-10);
  EXPECT_NEAR(r.p_value, 0.02117645921138688, 1e-12);
  std::vector<double> ramp;
  for (int i = 1; i <= 20; ++i) ramp.push_back(i);
  r = dagostino_kurtosis(ramp);  // flat: negative excess kurtosis
  EXPECT_NEAR(r.statistic, -1.7058104152122042, 1e-10);
  EXPECT_NEAR(r.p_value, 0.0880433833252839, 1e-10);
  r = dagostino_kurtosis(std::vector<double>{1, 2, 3, 4, 100});
  EXPECT_NEAR(r.statistic, 2.2890356945565244, 1e-10);
  EXPECT_FALSE(dagostino_kurtosis(std::vector<double>{1, 2, 3, 4}).valid);  // n < 5
}

TEST(Percentile, LinearInterpolation) {
  // numpy.percentile default: h = q (n - 1).
  const std::vector<double> x = {1, 2, 3, 4};
  EXPECT_DOUBLE_EQ(percentile_sorted(x, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(percentile_sorted(x, 1.0), 4.0);
  EXPECT_DOUBLE_EQ(percentile_sorted(x, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(percentile_sorted(x, 0.025), 1.075);
}

}  // namespace
}  // namespace motionsim
