#include "motionsim/correlation/correlation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "motionsim/core/error.h"

namespace motionsim {
namespace {

using Series = std::vector<double>;

double rho_s(const Series& a, const Series& b) {
  CorrelationWorkspace workspace;
  return spearman(a, b, workspace);
}

double tau_b(const Series& a, const Series& b) {
  CorrelationWorkspace workspace;
  return kendall_tau_b(a, b, workspace);
}

double score(CorrelationMethod method, const Series& a, const Series& b) {
  CorrelationWorkspace workspace;
  return series_score(method, a, b, workspace);
}

// A wiggly, non-monotone signal standing in for the paper's Figure 1 curve.
Series wiggle(int n) {
  Series x(n);
  for (int i = 0; i < n; ++i) x[i] = std::sin(0.05 * i) + 0.3 * std::sin(0.31 * i) + 0.001 * i;
  return x;
}

TEST(CorrelationTest, MethodNames) {
  EXPECT_EQ(correlation_method_name(CorrelationMethod::kPearson), "pearson");
  EXPECT_EQ(correlation_method_name(CorrelationMethod::kSpearman), "spearman");
  EXPECT_EQ(correlation_method_name(CorrelationMethod::kKendall), "kendall");
}

TEST(CorrelationTest, FiveNumbersByHand) {
  const Series x = {1, 2, 3, 4, 5};
  const Series y = {2, 1, 4, 3, 5};
  // Both means are 3; deviations (-2,-1,0,1,2) and (-1,-2,1,0,2):
  // sum dx dy = 2 + 2 + 0 + 0 + 4 = 8, sum dx^2 = sum dy^2 = 10, r = 0.8.
  EXPECT_NEAR(pearson(x, y), 0.8, 1e-15);
  // The values are their own ranks, so Spearman = Pearson = 0.8.
  EXPECT_NEAR(rho_s(x, y), 0.8, 1e-15);
  // Of the 10 pairs only (1,2) and (3,4) in y are out of order: (8 - 2) / 10.
  EXPECT_NEAR(tau_b(x, y), 0.6, 1e-15);
  EXPECT_NEAR(kendall_tau_b_naive(x, y), 0.6, 1e-15);
}

TEST(CorrelationTest, TiesByHand) {
  const Series x = {1, 2, 2, 3};
  const Series y = {1, 3, 2, 2};
  // Pairs: (0,1) (0,2) (0,3) concordant; (1,3) discordant; (1,2) tied in x,
  // (2,3) tied in y. n0 = 6, n1 = n2 = 1: tau_b = (3 - 1) / sqrt(5 * 5) = 0.4.
  EXPECT_NEAR(tau_b(x, y), 0.4, 1e-15);
  EXPECT_NEAR(kendall_tau_b_naive(x, y), 0.4, 1e-15);
  // Average ranks x (1, 2.5, 2.5, 4), y (1, 4, 2.5, 2.5); deviations from 2.5
  // (-1.5, 0, 0, 1.5) and (-1.5, 1.5, 0, 0): 2.25 / sqrt(4.5 * 4.5) = 0.5.
  EXPECT_NEAR(rho_s(x, y), 0.5, 1e-15);
}

TEST(CorrelationTest, ScipyDocumentationExamples) {
  // scipy.stats.kendalltau docs: x1 = [12, 2, 1, 12, 2], x2 = [1, 4, 7, 1, 0]
  // gives -0.47140452079103173. By hand: C = 2 ((0,4), (3,4)), D = 6, x1 ties
  // (0,3), (1,4), x2 tie (0,3): (2 - 6) / sqrt((10 - 2)(10 - 1)) = -4 / sqrt(72).
  const Series x1 = {12, 2, 1, 12, 2};
  const Series x2 = {1, 4, 7, 1, 0};
  EXPECT_NEAR(tau_b(x1, x2), -4.0 / std::sqrt(72.0), 1e-15);
  EXPECT_NEAR(tau_b(x1, x2), -0.47140452079103173, 1e-15);
  EXPECT_NEAR(kendall_tau_b_naive(x1, x2), -4.0 / std::sqrt(72.0), 1e-15);

  // scipy.stats.spearmanr docs: [1..5] vs [5, 6, 7, 8, 7] gives 0.8207826816681233.
  // By hand: y ranks (1, 2, 3.5, 5, 3.5), deviations (-2, -1, .5, 2, .5):
  // sum dx dy = 8, sum dy^2 = 9.5, rho = 8 / sqrt(10 * 9.5).
  EXPECT_NEAR(rho_s({1, 2, 3, 4, 5}, {5, 6, 7, 8, 7}), 8.0 / std::sqrt(95.0), 1e-15);
  EXPECT_NEAR(rho_s({1, 2, 3, 4, 5}, {5, 6, 7, 8, 7}), 0.8207826816681233, 1e-15);

  // scipy.stats.pearsonr docs: [1..5] vs [10, 9, 2.5, 6, 4] gives -0.7426106572325057.
  // By hand: mean y 6.3, dy (3.7, 2.7, -3.8, -0.3, -2.3): sum dx dy = -15,
  // sum dy^2 = 40.8, r = -15 / sqrt(408).
  EXPECT_NEAR(pearson(Series{1, 2, 3, 4, 5}, Series{10, 9, 2.5, 6, 4}), -15.0 / std::sqrt(408.0),
              1e-15);
  EXPECT_NEAR(pearson(Series{1, 2, 3, 4, 5}, Series{10, 9, 2.5, 6, 4}), -0.7426106572325057, 1e-15);
}

TEST(CorrelationTest, FastKendallEqualsTheDefinition) {
  std::mt19937 rng(20230307);
  std::uniform_int_distribution<int> length(2, 300);
  std::uniform_int_distribution<int> level(0, 4);
  std::normal_distribution<double> noise(0.0, 1.0);
  CorrelationWorkspace workspace;  // reused across sizes, as in the metric loop
  for (int trial = 0; trial < 400; ++trial) {
    const bool heavy_ties = trial % 2 == 0;  // 200 trials with 5 levels, 200 without ties
    const int n = length(rng);
    Series a(n);
    Series b(n);
    for (int i = 0; i < n; ++i) {
      if (heavy_ties) {
        a[i] = level(rng);
        b[i] = 0.5 * level(rng) - 1.0;
      } else {
        a[i] = noise(rng);
        b[i] = 0.4 * a[i] + noise(rng);  // correlated, so tau is not always near 0
      }
    }
    const double fast = kendall_tau_b(a, b, workspace);
    const double naive = kendall_tau_b_naive(a, b);
    if (std::isnan(naive)) {
      // Possible for tiny tie-heavy series where one is constant.
      EXPECT_TRUE(std::isnan(fast)) << "trial " << trial;
    } else {
      EXPECT_NEAR(fast, naive, 1e-14) << "trial " << trial << " n " << n;
    }
  }
}

// Spearman from its definition, independently of any sort: the average rank
// of x[i] is 1 + #{x[j] < x[i]} + (#{x[j] == x[i]} - 1) / 2, then Pearson.
double spearman_by_definition(const Series& a, const Series& b) {
  const auto ranks = [](const Series& x) {
    Series out(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
      double below = 0;
      double equal = 0;
      for (double v : x) {
        below += v < x[i];
        equal += v == x[i];
      }
      out[i] = 1.0 + below + (equal - 1.0) / 2.0;
    }
    return out;
  };
  return pearson(ranks(a), ranks(b));
}

TEST(CorrelationTest, SpearmanEqualsTheDefinition) {
  std::mt19937 rng(20230308);
  std::uniform_int_distribution<int> length(2, 400);
  std::uniform_int_distribution<int> level(0, 4);
  std::normal_distribution<double> noise(0.0, 1.0);
  CorrelationWorkspace workspace;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = length(rng);
    Series a(n);
    Series b(n);
    for (int i = 0; i < n; ++i) {
      switch (trial % 3) {
        case 0:  // heavy ties in both
          a[i] = level(rng);
          b[i] = 0.5 * level(rng) - 1.0;
          break;
        case 1:  // ties in one only
          a[i] = noise(rng);
          b[i] = level(rng) + (a[i] > 0.0 ? 1 : 0);
          break;
        default:  // no ties, correlated
          a[i] = noise(rng);
          b[i] = 0.4 * a[i] + noise(rng);
      }
    }
    const double fast = spearman(a, b, workspace);
    const double reference = spearman_by_definition(a, b);
    if (std::isnan(reference)) {
      EXPECT_TRUE(std::isnan(fast)) << "trial " << trial;
    } else {
      EXPECT_NEAR(fast, reference, 1e-13) << "trial " << trial << " n " << n;
    }
    // series_score takes the same path once neither series is flat.
    if (!std::isnan(reference)) {
      EXPECT_EQ(series_score(CorrelationMethod::kSpearman, a, b, workspace), fast);
    }
  }
}

TEST(CorrelationTest, RankCorrelationsWithInfinitiesAndTinyRanges) {
  // These take the exact-key radix sort instead of the quantised one.
  const double inf = std::numeric_limits<double>::infinity();
  const Series with_inf = {1.0, inf, -inf, 2.0, inf, 0.5};
  const Series other = {3.0, 1.0, 2.0, 2.0, 5.0, 4.0};
  const double tiny = std::numeric_limits<double>::denorm_min();
  const Series denormals = {tiny, 0.0, 3 * tiny, 2 * tiny, tiny, -tiny};
  CorrelationWorkspace workspace;
  EXPECT_NEAR(kendall_tau_b(with_inf, other, workspace), kendall_tau_b_naive(with_inf, other),
              1e-15);
  EXPECT_NEAR(spearman(with_inf, other, workspace), spearman_by_definition(with_inf, other), 1e-15);
  EXPECT_NEAR(kendall_tau_b(denormals, other, workspace), kendall_tau_b_naive(denormals, other),
              1e-15);
  EXPECT_NEAR(spearman(denormals, other, workspace), spearman_by_definition(denormals, other),
              1e-15);
}

TEST(CorrelationTest, LongSeriesTakeTheMergeAndRadixPaths) {
  // Past 4,096 samples the discordant pairs come from the merge sort, past
  // 65,536 the order from the exact-key radix sort. x = 0..n-1 against
  // y = x rotated by n / 2: the (n / 2)^2 cross pairs are discordant, the
  // rest concordant, so tau = (n0 - 2 (n / 2)^2) / n0 with n0 = n (n - 1) / 2.
  CorrelationWorkspace workspace;
  for (int n : {5000, 70000}) {
    Series x(n);
    Series y(n);
    for (int i = 0; i < n; ++i) {
      x[i] = 0.5 * i;
      y[i] = (i + n / 2) % n;
    }
    const double n0 = 0.5 * n * (n - 1.0);
    const double half = n / 2;
    EXPECT_NEAR(tau_b(x, y), (n0 - 2 * half * half) / n0, 1e-12) << "n " << n;
    EXPECT_NEAR(kendall_tau_b(x, y, workspace), (n0 - 2 * half * half) / n0, 1e-12) << "n " << n;
  }
  // With heavy ties, against the O(n^2) definition (5,000 samples: 12.5M pairs).
  std::mt19937 rng(17);
  std::uniform_int_distribution<int> level(0, 9);
  Series a(5000);
  Series b(5000);
  for (std::size_t i = 0; i < a.size(); ++i) {
    a[i] = level(rng);
    b[i] = level(rng) + 0.5 * a[i];
  }
  EXPECT_NEAR(kendall_tau_b(a, b, workspace), kendall_tau_b_naive(a, b), 1e-14);
}

TEST(CorrelationTest, FastKendallOnLongSortedAndReversedRuns) {
  // Longer than the merge sort's insertion runs: sorted gives +1, reversed -1,
  // and a block swap gives a known count. [0..99] vs [50..99, 0..49]: the
  // 50 * 50 cross pairs are discordant, the rest concordant: (2450 - 2500) / 4950.
  Series x(100);
  Series y(100);
  Series reversed(100);
  Series swapped(100);
  for (int i = 0; i < 100; ++i) {
    x[i] = i;
    y[i] = 2 * i + 1;
    reversed[i] = -i;
    swapped[i] = (i + 50) % 100;
  }
  EXPECT_EQ(tau_b(x, y), 1.0);
  EXPECT_EQ(tau_b(x, reversed), -1.0);
  EXPECT_NEAR(tau_b(x, swapped), -50.0 / 4950.0, 1e-15);
  EXPECT_NEAR(kendall_tau_b_naive(x, swapped), -50.0 / 4950.0, 1e-15);
}

TEST(CorrelationTest, OffsetAndPositiveScaleGiveOne) {
  // Figure 1 of the paper: an offset or amplified copy correlates perfectly.
  const Series x = wiggle(400);
  Series offset = x;
  Series scaled = x;
  Series negated = x;
  for (std::size_t i = 0; i < x.size(); ++i) {
    offset[i] = x[i] + 7.5;
    scaled[i] = 3.0 * x[i];
    negated[i] = -2.0 * x[i] + 1.0;
  }
  const Series* copies[] = {&x, &offset, &scaled};
  for (const Series* copy : copies) {
    EXPECT_NEAR(pearson(x, *copy), 1.0, 1e-12);
    EXPECT_NEAR(rho_s(x, *copy), 1.0, 1e-12);
    EXPECT_NEAR(tau_b(x, *copy), 1.0, 1e-12);
  }
  EXPECT_NEAR(pearson(x, negated), -1.0, 1e-12);
  EXPECT_NEAR(rho_s(x, negated), -1.0, 1e-12);
  EXPECT_NEAR(tau_b(x, negated), -1.0, 1e-12);
}

TEST(CorrelationTest, MonotoneGammaKeepsRanksButNotLinearity) {
  const Series x = wiggle(400);
  const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
  const double min = *lo;
  const double span = *hi - *lo;
  Series gamma(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) gamma[i] = std::pow((x[i] - min) / span, 2.2);
  // A strictly increasing transform preserves every order, hence every rank.
  EXPECT_NEAR(rho_s(x, gamma), 1.0, 1e-12);
  EXPECT_NEAR(tau_b(x, gamma), 1.0, 1e-12);
  // But x^2.2 is not linear in x.
  EXPECT_LT(pearson(x, gamma), 0.99);
  EXPECT_GT(pearson(x, gamma), 0.8);
}

TEST(CorrelationTest, ZeroVarianceIsNaN) {
  const Series flat = {2, 2, 2, 2};
  const Series moving = {1, 2, 3, 4};
  EXPECT_TRUE(std::isnan(pearson(flat, moving)));
  EXPECT_TRUE(std::isnan(pearson(moving, flat)));
  EXPECT_TRUE(std::isnan(rho_s(flat, moving)));
  EXPECT_TRUE(std::isnan(tau_b(moving, flat)));
  EXPECT_TRUE(std::isnan(kendall_tau_b_naive(flat, moving)));
  // Too short to vary.
  EXPECT_TRUE(std::isnan(pearson(Series{1}, Series{2})));
  EXPECT_TRUE(std::isnan(tau_b({}, {})));
}

TEST(CorrelationTest, NaNSamplesGiveNaNWithoutCrashing) {
  const Series with_nan = {1, NAN, 3, 4, 5};
  const Series plain = {1, 2, 3, 4, 5};
  for (CorrelationMethod method : kAllCorrelationMethods) {
    CorrelationWorkspace workspace;
    EXPECT_TRUE(std::isnan(correlate(method, with_nan, plain, workspace)))
        << correlation_method_name(method);
    EXPECT_TRUE(std::isnan(series_score(method, plain, with_nan, workspace)))
        << correlation_method_name(method);
  }
}

TEST(CorrelationTest, DifferentLengthsAreAUsageError) {
  CorrelationWorkspace workspace;
  const Series three = {1, 2, 3};
  const Series four = {1, 2, 3, 4};
  for (CorrelationMethod method : kAllCorrelationMethods) {
    try {
      correlate(method, three, four, workspace);
      FAIL() << "expected Error";
    } catch (const Error& error) {
      EXPECT_EQ(error.kind(), ErrorKind::kInvalidArgument);
    }
  }
  EXPECT_THROW(kendall_tau_b_naive(three, four), Error);
  EXPECT_THROW(series_score(CorrelationMethod::kKendall, {}, {}, workspace), Error);
}

TEST(CorrelationTest, CorrelateDispatches) {
  const Series x = {1, 2, 3, 4, 5};
  const Series y = {2, 1, 4, 3, 5};
  CorrelationWorkspace workspace;
  EXPECT_EQ(correlate(CorrelationMethod::kPearson, x, y, workspace), pearson(x, y));
  EXPECT_EQ(correlate(CorrelationMethod::kSpearman, x, y, workspace), rho_s(x, y));
  EXPECT_EQ(correlate(CorrelationMethod::kKendall, x, y, workspace), tau_b(x, y));
}

TEST(CorrelationTest, WorkspaceReuseAcrossSizesGivesTheSameAnswers) {
  CorrelationWorkspace workspace;
  const Series long_a = wiggle(500);
  Series long_b = long_a;
  for (std::size_t i = 0; i < long_b.size(); ++i) long_b[i] = std::cos(0.02 * i);
  const Series x = {1, 2, 2, 3};
  const Series y = {1, 3, 2, 2};
  // Grow the workspace first, then use it on a shorter pair: stale data past
  // the end must not leak in.
  EXPECT_NEAR(kendall_tau_b(long_a, long_b, workspace), kendall_tau_b_naive(long_a, long_b), 1e-14);
  EXPECT_NEAR(kendall_tau_b(x, y, workspace), 0.4, 1e-15);
  EXPECT_NEAR(spearman(long_a, long_b, workspace), rho_s(long_a, long_b), 0.0);
  EXPECT_NEAR(motionsim::spearman(x, y, workspace), 0.5, 1e-15);
}

TEST(CorrelationTest, RowsAreTheRowByRowCoefficients) {
  // Rows of four: (1 2 3 4 | 2 1 4 3): deviations (-1.5,-0.5,0.5,1.5) and
  // (-0.5,-1.5,1.5,0.5), sum of products 3 over sqrt(5 * 5): Pearson 0.6, and
  // Spearman the same (values are their ranks); Kendall: of 6 pairs, (0,1)
  // and (2,3) discordant, (4 - 2) / 6. The tied pair of TiesByHand: Pearson
  // by hand, deviations (-1,0,0,1) and (-1,1,0,0): 1 / sqrt(2 * 2) = 0.5;
  // Spearman 0.5, Kendall 0.4. Then a row with a NaN and a constant row.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Series a = {1, 2, 3, 4, 1, 2, 2, 3, 1, nan, 3, 4, 7, 7, 7, 7};
  const Series b = {2, 1, 4, 3, 1, 3, 2, 2, 4, 3, 2, 1, 1, 2, 3, 4};
  const double first_row[3] = {0.6, 0.6, 2.0 / 6.0};
  const double tied_row[3] = {0.5, 0.5, 0.4};
  for (int m = 0; m < 3; ++m) {
    const CorrelationMethod method = kAllCorrelationMethods[m];
    std::vector<double> out(4, -5.0);
    correlate_rows(method, a, b, 4, out);
    EXPECT_NEAR(out[0], first_row[m], 1e-15) << m;
    EXPECT_NEAR(out[1], tied_row[m], 1e-15) << m;
    EXPECT_TRUE(std::isnan(out[2])) << m;
    EXPECT_TRUE(std::isnan(out[3])) << m;
  }
  // Random rows of several lengths: equal to one call per row.
  std::mt19937 rng(12);
  std::uniform_int_distribution<int> level(0, 9);
  for (std::size_t columns : {std::size_t{2}, std::size_t{37}, std::size_t{1000}}) {
    const std::size_t rows = 24;
    Series x(rows * columns), y(rows * columns);
    for (double& v : x) v = level(rng);  // many ties
    for (double& v : y) v = level(rng) + 0.5 * level(rng);
    for (CorrelationMethod method : kAllCorrelationMethods) {
      std::vector<double> out(rows);
      correlate_rows(method, x, y, columns, out);
      CorrelationWorkspace workspace;
      for (std::size_t r = 0; r < rows; ++r) {
        const std::span<const double> xr(x.data() + r * columns, columns),
            yr(y.data() + r * columns, columns);
        const double one = correlate(method, xr, yr, workspace);
        if (std::isnan(one)) {
          EXPECT_TRUE(std::isnan(out[r]));
        } else {
          EXPECT_EQ(out[r], one) << columns << " " << r;
        }
      }
    }
  }
}

TEST(CorrelationTest, RowsOfWrongSizeAreAUsageError) {
  const Series a(12, 1.0), b(10, 1.0);
  std::vector<double> out(3);
  for (CorrelationMethod method : kAllCorrelationMethods) {
    try {
      correlate_rows(method, a, b, 4, out);
      FAIL();
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::kInvalidArgument);
      EXPECT_NE(std::string(e.what()).find("3 rows of 4 samples"), std::string::npos) << e.what();
    }
  }
  std::vector<double> none;
  correlate_rows(CorrelationMethod::kPearson, {}, {}, 7, none);  // zero rows: nothing to do
}

TEST(SeriesScoreTest, FlatRules) {
  // Range below 1e-5 in both: an unused axis, scored 1 even though the
  // correlation itself is undefined or meaningless noise.
  const Series still_a = {0.0, 3e-6, -2e-6, 1e-6};
  const Series still_b = {5.0, 5.0, 5.0 + 9e-6, 5.0};
  const Series moving = {0.0, 1.0, -1.0, 2.0};
  for (CorrelationMethod method : kAllCorrelationMethods) {
    EXPECT_EQ(score(method, still_a, still_b), 1.0);
    // One flat, the other moving: no common movement, 0.
    EXPECT_EQ(score(method, still_a, moving), 0.0);
    EXPECT_EQ(score(method, moving, still_b), 0.0);
  }
  // Both moving: the coefficient itself (0.8, 0.8, 0.6 by hand above).
  const Series x = {1, 2, 3, 4, 5};
  const Series y = {2, 1, 4, 3, 5};
  EXPECT_NEAR(score(CorrelationMethod::kPearson, x, y), 0.8, 1e-15);
  EXPECT_NEAR(score(CorrelationMethod::kSpearman, x, y), 0.8, 1e-15);
  EXPECT_NEAR(score(CorrelationMethod::kKendall, x, y), 0.6, 1e-15);
}

TEST(SeriesScoreTest, ThresholdIsOnTheRange) {
  // Range exactly 2e-5 (above the threshold) moves; 0.5e-5 does not.
  const Series small_move = {0.0, 2e-5, 1e-5};
  const Series tiny_move = {0.0, 0.5e-5, 0.25e-5};
  const Series other = {0.0, 1.0, 0.5};
  // small_move and other have the same order: Kendall 1.
  EXPECT_EQ(score(CorrelationMethod::kKendall, small_move, other), 1.0);
  EXPECT_EQ(score(CorrelationMethod::kKendall, tiny_move, other), 0.0);
  EXPECT_EQ(score(CorrelationMethod::kKendall, tiny_move, tiny_move), 1.0);
}

TEST(SeriesScoreTest, RankScoresTogetherEqualEachAloneBitForBit) {
  // Ties in a, in b and in both, signed zeros, flat and one-sided flat
  // series, NaN, infinities (the radix sort), and lengths on both sides of
  // the bitset inversion limit (4096) and of 65536 (the quantised sort).
  std::mt19937 rng(20261215);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::uniform_int_distribution<int> level(-2, 2);
  CorrelationWorkspace together, alone;  // reused across sizes
  auto check = [&](const Series& a, const Series& b, const std::string& what) {
    const RankScores r = rank_series_scores(a, b, together);
    const double spearman_alone = series_score(CorrelationMethod::kSpearman, a, b, alone);
    const double kendall_alone = series_score(CorrelationMethod::kKendall, a, b, alone);
    // Bitwise (NaN equal to NaN).
    EXPECT_EQ(std::bit_cast<std::uint64_t>(r.spearman),
              std::bit_cast<std::uint64_t>(spearman_alone))
        << what;
    EXPECT_EQ(std::bit_cast<std::uint64_t>(r.kendall), std::bit_cast<std::uint64_t>(kendall_alone))
        << what;
  };
  const int lengths[] = {2, 3, 17, 300, 1000, 4096, 4097, 5000, 70000};
  for (int n : lengths) {
    for (int kind = 0; kind < 6; ++kind) {
      Series a(n), b(n);
      for (int i = 0; i < n; ++i) {
        switch (kind) {
          case 0:
            a[i] = noise(rng);
            b[i] = 0.5 * a[i] + noise(rng);
            break;  // no ties
          case 1:
            a[i] = level(rng);
            b[i] = noise(rng);
            break;  // ties in a
          case 2:
            a[i] = noise(rng);
            b[i] = 0.25 * level(rng);
            break;  // ties in b
          case 3:
            a[i] = level(rng);
            b[i] = level(rng) == 0 ? -0.0 : 0.0 + level(rng);
            break;  // both, signed zeros
          case 4:
            a[i] = std::sin(0.01 * i);
            b[i] = 1e-7 * i / n;
            break;  // b flat
          case 5:
            a[i] = noise(rng);
            b[i] = i % 7 == 0 ? std::numeric_limits<double>::infinity() : noise(rng);
            break;
        }
      }
      check(a, b, "n " + std::to_string(n) + " kind " + std::to_string(kind));
      check(b, a, "swapped, n " + std::to_string(n) + " kind " + std::to_string(kind));
    }
  }
  check({1.0, std::numeric_limits<double>::quiet_NaN(), 2.0}, {1.0, 2.0, 3.0}, "NaN");
  check({0.0, 3e-6, 1e-6}, {5.0, 5.0, 5.0}, "both flat");
}

TEST(SeriesScoreTest, RankedSeriesGiveTheSameScoresBitForBit) {
  // The same cases as above, each series ranked once (rank_series) and
  // scored from its range and order: every method, bit for bit.
  std::mt19937 rng(20261216);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::uniform_int_distribution<int> level(-2, 2);
  CorrelationWorkspace ranked_workspace, plain;
  const auto bits = [](double v) { return std::bit_cast<std::uint64_t>(v); };
  auto check = [&](const Series& a, const Series& b, const std::string& what) {
    const RankedSeries ra = rank_series(a, true), rb = rank_series(b, true);
    const RankedSeries range_a = rank_series(a, false), range_b = rank_series(b, false);
    EXPECT_TRUE(range_a.order.empty()) << what;
    for (CorrelationMethod method : kAllCorrelationMethods) {
      EXPECT_EQ(bits(series_score(method, a, b, ra, rb, ranked_workspace)),
                bits(series_score(method, a, b, plain)))
          << what << " " << correlation_method_name(method);
    }
    EXPECT_EQ(
        bits(series_score(CorrelationMethod::kPearson, a, b, range_a, range_b, ranked_workspace)),
        bits(series_score(CorrelationMethod::kPearson, a, b, plain)))
        << what;
    const RankScores together = rank_series_scores(a, b, ra, rb, ranked_workspace);
    const RankScores reference = rank_series_scores(a, b, plain);
    EXPECT_EQ(bits(together.spearman), bits(reference.spearman)) << what;
    EXPECT_EQ(bits(together.kendall), bits(reference.kendall)) << what;
    // With b's runs kept (what a ScoringClip keeps for Kendall), the same.
    const RankedSeries rb_runs = rank_series(b, true, true);
    EXPECT_EQ(rb_runs.order, rb.order) << what;
    for (CorrelationMethod method : kAllCorrelationMethods) {
      EXPECT_EQ(bits(series_score(method, a, b, ra, rb_runs, ranked_workspace)),
                bits(series_score(method, a, b, plain)))
          << what << " runs " << correlation_method_name(method);
    }
    const RankScores with_runs = rank_series_scores(a, b, ra, rb_runs, ranked_workspace);
    EXPECT_EQ(bits(with_runs.kendall), bits(reference.kendall)) << what;
    // The runs by their definition: per sample, the first sorted position
    // holding its value; the tied pairs counted pair by pair (small n).
    if (!rb_runs.order.empty()) {
      ASSERT_EQ(rb_runs.run_start.size(), b.size()) << what;
      for (std::size_t k = 0; k < b.size(); ++k) {
        std::size_t first = k;
        while (first > 0 && b[rb_runs.order[first - 1]] == b[rb_runs.order[k]]) --first;
        ASSERT_EQ(rb_runs.run_start[rb_runs.order[k]], static_cast<int>(first)) << what;
      }
      if (b.size() <= 1000) {
        std::int64_t tied = 0;
        for (std::size_t i = 0; i < b.size(); ++i)
          for (std::size_t j = i + 1; j < b.size(); ++j) tied += b[i] == b[j];
        EXPECT_EQ(rb_runs.tied_pairs, tied) << what;
      }
    } else {
      EXPECT_TRUE(rb_runs.run_start.empty()) << what;
    }
    // The order is the one series_score sorts by: by value, equal samples
    // in index order (the radix sort puts -0.0 just before +0.0).
    for (std::size_t k = 1; k < ra.order.size(); ++k) {
      const double x = a[ra.order[k - 1]], y = a[ra.order[k]];
      ASSERT_FALSE(y < x) << what;
      if (bits(x) == bits(y)) {
        ASSERT_LT(ra.order[k - 1], ra.order[k]) << what;
      }
    }
  };
  for (int n : {2, 3, 17, 300, 1000, 4097, 70000}) {
    for (int kind = 0; kind < 6; ++kind) {
      Series a(n), b(n);
      for (int i = 0; i < n; ++i) {
        switch (kind) {
          case 0:
            a[i] = noise(rng);
            b[i] = 0.5 * a[i] + noise(rng);
            break;
          case 1:
            a[i] = level(rng);
            b[i] = noise(rng);
            break;
          case 2:
            a[i] = noise(rng);
            b[i] = 0.25 * level(rng);
            break;
          case 3:
            a[i] = level(rng);
            b[i] = level(rng) == 0 ? -0.0 : 0.0 + level(rng);
            break;
          case 4:
            a[i] = std::sin(0.01 * i);
            b[i] = 1e-7 * i / n;
            break;
          case 5:
            a[i] = noise(rng);
            b[i] = i % 7 == 0 ? std::numeric_limits<double>::infinity() : noise(rng);
            break;
        }
      }
      check(a, b, "n " + std::to_string(n) + " kind " + std::to_string(kind));
      check(b, a, "swapped, n " + std::to_string(n) + " kind " + std::to_string(kind));
    }
  }
  check({1.0, std::numeric_limits<double>::quiet_NaN(), 2.0}, {1.0, 2.0, 3.0}, "NaN");
  check({0.0, 3e-6, 1e-6}, {5.0, 5.0, 5.0}, "both flat");
  check({7.0}, {7.0}, "one sample");
}

TEST(SeriesScoreTest, RankedSeriesThatDoNotFitAreAUsageError) {
  CorrelationWorkspace workspace;
  const Series a = wiggle(50), b = wiggle(50), shorter = wiggle(40);
  const RankedSeries ra = rank_series(a, true), rb = rank_series(b, true);
  const RankedSeries without_order = rank_series(b, false);
  const auto code = [](auto&& call) -> std::optional<ErrorKind> {
    try {
      call();
    } catch (const Error& e) {
      return e.kind();
    }
    return std::nullopt;
  };
  EXPECT_EQ(
      code([&] { series_score(CorrelationMethod::kKendall, a, b, ra, without_order, workspace); }),
      ErrorKind::kInvalidArgument);
  EXPECT_EQ(code([&] { rank_series_scores(a, b, ra, rank_series(shorter, true), workspace); }),
            ErrorKind::kInvalidArgument);
  EXPECT_EQ(code([&] { rank_series(Series{}, true); }), ErrorKind::kInvalidArgument);
  // Pearson needs no order.
  EXPECT_EQ(
      code([&] { series_score(CorrelationMethod::kPearson, a, b, ra, without_order, workspace); }),
      std::nullopt);
}

}  // namespace
}  // namespace motionsim
