// The sorts behind the rank correlations, checked against std::stable_sort
// (the oracle: indices ordered by value, equal values in index order).

#include "correlation/sort_order.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

namespace motionsim::detail {
namespace {

using Series = std::vector<double>;

std::vector<int> reference_order(const Series& values) {
  std::vector<int> order(values.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int i, int j) { return values[i] < values[j]; });
  return order;
}

bool has_equal_values(const Series& values) {
  Series sorted = values;
  std::sort(sorted.begin(), sorted.end());
  return std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end();
}

// Runs every sort on `values` and compares with the oracle.
void expect_sorted_like_stable_sort(const Series& values, const char* what) {
  const std::vector<int> expected = reference_order(values);
  const ValueRange range = value_range(values);
  std::vector<int> order(values.size(), -1);
  std::vector<int> scratch(values.size(), -1);
  if (quantised_sort_applies(values.size(), range)) {
    const bool ties = quantised_sort_order(values, range, order, scratch);
    EXPECT_EQ(order, expected) << what << ": quantised, n " << values.size();
    // The quantised sort reports ties exactly.
    EXPECT_EQ(ties, has_equal_values(values)) << what;
  }
  std::fill(order.begin(), order.end(), -1);
  radix_sort_order(values, order, scratch);
  // The radix sort puts -0.0 before +0.0; the oracle treats them as equal.
  // Compare the values in sorted order, and the indices where no signed zeros are.
  const bool signed_zeros =
      std::any_of(values.begin(), values.end(), [](double v) { return v == 0.0; });
  if (!signed_zeros) {
    EXPECT_EQ(order, expected) << what << ": radix, n " << values.size();
  }
  for (std::size_t k = 0; k < values.size(); ++k) {
    ASSERT_EQ(values[order[k]], values[expected[k]]) << what << ": radix, position " << k;
  }
  std::fill(order.begin(), order.end(), -1);
  const bool may_tie = sort_order(values, range, order, scratch);
  if (!signed_zeros) {
    EXPECT_EQ(order, expected) << what << ": dispatch";
  }
  // "No ties" must never be claimed wrongly.
  if (has_equal_values(values)) {
    EXPECT_TRUE(may_tie) << what;
  }
}

TEST(SortOrderTest, ValueRangeByHand) {
  const Series x = {3.0, -1.5, 7.25, 0.0};
  const ValueRange range = value_range(x);
  EXPECT_EQ(range.min, -1.5);
  EXPECT_EQ(range.max, 7.25);
  EXPECT_FALSE(range.has_nan);
  // A NaN anywhere, including first, is reported.
  EXPECT_TRUE(value_range(Series{NAN, 1.0, 2.0}).has_nan);
  EXPECT_TRUE(value_range(Series{1.0, 2.0, NAN}).has_nan);
}

TEST(SortOrderTest, WhenTheQuantisedSortApplies) {
  EXPECT_TRUE(quantised_sort_applies(10, {0.0, 1.0, false}));
  EXPECT_TRUE(quantised_sort_applies(kMaxQuantisedSortLength, {0.0, 1.0, false}));
  EXPECT_FALSE(quantised_sort_applies(kMaxQuantisedSortLength + 1, {0.0, 1.0, false}));
  EXPECT_FALSE(quantised_sort_applies(10, {2.0, 2.0, false}));  // constant
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(quantised_sort_applies(10, {-inf, 1.0, false}));
  EXPECT_FALSE(quantised_sort_applies(10, {-1e308, 1e308, false}));  // range overflows
}

TEST(SortOrderTest, SmallCasesByHand) {
  // [2, 0, 1, 0]: the two zeros (indices 1 and 3) first, in index order.
  const Series x = {2.0, 0.0, 1.0, 0.0};
  std::vector<int> order(4);
  std::vector<int> scratch(4);
  EXPECT_TRUE(quantised_sort_order(x, value_range(x), order, scratch));
  EXPECT_EQ(order, (std::vector<int>{1, 3, 2, 0}));
  const Series y = {0.5, -0.25};
  std::vector<int> order2(2);
  EXPECT_FALSE(quantised_sort_order(y, value_range(y), order2, scratch));
  EXPECT_EQ(order2, (std::vector<int>{1, 0}));
}

TEST(SortOrderTest, RandomSeriesWithAndWithoutTies) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> length(1, 3000);
  std::uniform_int_distribution<int> level(0, 6);
  std::normal_distribution<double> noise(0.0, 1.0);
  for (int trial = 0; trial < 300; ++trial) {
    const int n = length(rng);
    Series x(n);
    for (int i = 0; i < n; ++i) {
      switch (trial % 3) {
        case 0:
          x[i] = 0.25 * level(rng) - 0.5;
          break;  // heavy ties
        case 1:
          x[i] = noise(rng);
          break;  // no ties
        default:
          x[i] = std::round(noise(rng) * 100.0) / 100.0;
          break;  // some ties
      }
    }
    expect_sorted_like_stable_sort(x, "random");
  }
}

TEST(SortOrderTest, SmoothCurvesBunchAtTheirTurningPoints) {
  // Samples of a sine crowd near its extremes, where many share a key.
  for (int n : {100, 637, 5000, 65536}) {
    Series x(n);
    for (int i = 0; i < n; ++i) x[i] = std::sin(0.013 * i) + 0.4 * std::sin(0.051 * i);
    expect_sorted_like_stable_sort(x, "smooth");
  }
}

TEST(SortOrderTest, AnOutlierSqueezesEverythingIntoOneKey) {
  // One sample a million times further out than the others: the rest share
  // key 0, so one group of ~2,000 is sorted by exact value.
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 1.0);
  Series x(2000);
  for (double& v : x) v = noise(rng);
  x[1234] = 1e7;
  expect_sorted_like_stable_sort(x, "outlier");
  // Same with heavy ties inside the squeezed group.
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = static_cast<double>(i % 5);
  x[17] = 1e9;
  expect_sorted_like_stable_sort(x, "outlier with ties");
  // The one-pass 8-bit sort of short series (up to kOnePassSortLength) and
  // the two-pass one just above it, squeezed the same way.
  for (const std::size_t n : {std::size_t{300}, kOnePassSortLength, kOnePassSortLength + 1}) {
    Series y(n);
    for (double& v : y) v = noise(rng);
    y[n / 3] = 1e7;
    expect_sorted_like_stable_sort(y, "short, outlier");
    for (std::size_t i = 0; i < n; ++i) y[i] = std::sin(0.05 * static_cast<double>(i));
    expect_sorted_like_stable_sort(y, "short, smooth");
  }
}

TEST(SortOrderTest, SignedZerosAndExtremes) {
  const double inf = std::numeric_limits<double>::infinity();
  expect_sorted_like_stable_sort({0.0, -0.0, 1.0, -0.0, 0.0, -1.0}, "signed zeros");
  expect_sorted_like_stable_sort({3.0, -inf, inf, 0.5, -inf, 2.0}, "infinities");
  expect_sorted_like_stable_sort({1e308, -1e308, 0.0, 5.0, -1e308}, "huge range");
  expect_sorted_like_stable_sort({4.0, 4.0, 4.0}, "constant");
  expect_sorted_like_stable_sort({4.0}, "one sample");
  const double tiny = std::numeric_limits<double>::denorm_min();
  expect_sorted_like_stable_sort({tiny, 0.0, 2 * tiny, tiny, -tiny}, "denormals");
}

TEST(SortOrderTest, BeyondSixteenBitIndicesUsesTheRadixSort) {
  const std::size_t n = kMaxQuantisedSortLength + 100;
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> level(0, 999);
  Series x(n);
  for (double& v : x) v = level(rng) * 0.001;
  EXPECT_FALSE(quantised_sort_applies(n, value_range(x)));
  expect_sorted_like_stable_sort(x, "long");
}

}  // namespace
}  // namespace motionsim::detail
