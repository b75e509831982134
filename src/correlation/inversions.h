#pragma once
// Counting inversions (pairs i < j with x[i] > x[j]): the discordant pairs of
// Knight's Kendall tau.

#include <cstddef>
#include <cstdint>
#include <span>

namespace motionsim::detail {

// Up to this length count_permutation_inversions() applies; its cost grows
// as n^2 / 64 (a few instructions per sample at 1,000 samples), so longer
// series use the O(n log n) merge sort.
inline constexpr std::size_t kMaxBitsetInversionLength = 4096;

// Inversions of a permutation of 0..n-1, n <= kMaxBitsetInversionLength.
std::int64_t count_permutation_inversions(std::span<const int> permutation);

// Sorts `values` ascending (stable merge sort) and returns the number of
// inversions; equal values are not inversions. `scratch` must have the same
// size. Any length.
std::int64_t merge_sort_count_inversions(std::span<double> values, std::span<double> scratch);

}  // namespace motionsim::detail
