// Inversion counts (Kendall's discordant pairs) against the O(n^2) count.

#include "correlation/inversions.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>
#include <vector>

namespace motionsim::detail {
namespace {

// The definition: pairs i < j with x[i] > x[j].
template <typename T>
std::int64_t brute_force_inversions(const std::vector<T>& x) {
  std::int64_t count = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    for (std::size_t j = i + 1; j < x.size(); ++j) count += x[i] > x[j];
  }
  return count;
}

TEST(InversionsTest, ByHand) {
  // [2, 0, 1]: (2, 0) and (2, 1).
  EXPECT_EQ(count_permutation_inversions(std::vector<int>{2, 0, 1}), 2);
  EXPECT_EQ(count_permutation_inversions(std::vector<int>{}), 0);
  EXPECT_EQ(count_permutation_inversions(std::vector<int>{0}), 0);
  // Reversed 0..n-1: every pair, n (n - 1) / 2.
  std::vector<int> reversed(kMaxBitsetInversionLength);
  std::iota(reversed.rbegin(), reversed.rend(), 0);
  const auto n = static_cast<std::int64_t>(reversed.size());
  EXPECT_EQ(count_permutation_inversions(reversed), n * (n - 1) / 2);
  // [1, 1, 0] with ties: equal values are no inversion, so 2.
  std::vector<double> tied = {1.0, 1.0, 0.0};
  std::vector<double> scratch(3);
  EXPECT_EQ(merge_sort_count_inversions(tied, scratch), 2);
  EXPECT_EQ(tied, (std::vector<double>{0.0, 1.0, 1.0}));
}

TEST(InversionsTest, RandomPermutationsAcrossWordBoundaries) {
  std::mt19937 rng(3);
  std::vector<int> lengths = {1,   2,    63,   64,   65,   127,  128, 129,
                              637, 1000, 1023, 1024, 1025, 4095, 4096};
  std::uniform_int_distribution<int> any_length(1, 4096);
  for (int extra = 0; extra < 40; ++extra) lengths.push_back(any_length(rng));
  for (int n : lengths) {
    std::vector<int> permutation(static_cast<std::size_t>(n));
    std::iota(permutation.begin(), permutation.end(), 0);
    std::shuffle(permutation.begin(), permutation.end(), rng);
    EXPECT_EQ(count_permutation_inversions(permutation), brute_force_inversions(permutation))
        << "n " << n;
    // Nearly sorted: a few adjacent swaps.
    std::sort(permutation.begin(), permutation.end());
    for (int k = 0; k + 1 < n; k += 7) std::swap(permutation[k], permutation[k + 1]);
    EXPECT_EQ(count_permutation_inversions(permutation), brute_force_inversions(permutation))
        << "n " << n;
  }
}

TEST(InversionsTest, MergeSortOnValuesWithTies) {
  std::mt19937 rng(9);
  std::uniform_int_distribution<int> length(1, 3000);
  std::uniform_int_distribution<int> level(0, 5);
  for (int trial = 0; trial < 60; ++trial) {
    const int n = length(rng);
    std::vector<double> x(static_cast<std::size_t>(n));
    for (double& v : x) v = level(rng);
    const std::int64_t expected = brute_force_inversions(x);
    std::vector<double> sorted_copy = x;
    std::sort(sorted_copy.begin(), sorted_copy.end());
    std::vector<double> scratch(x.size());
    EXPECT_EQ(merge_sort_count_inversions(x, scratch), expected) << "n " << n;
    EXPECT_EQ(x, sorted_copy);
  }
}

}  // namespace
}  // namespace motionsim::detail
