#pragma once
// Sorting a series' sample indices by value: the one expensive step of the
// rank correlations (Spearman ranks, Kendall's order).

#include <cstddef>
#include <span>

namespace motionsim::detail {

// Smallest and largest sample of a series, found in one pass that also tells
// whether it holds a NaN (which has no rank).
struct ValueRange {
  double min = 0.0;
  double max = 0.0;
  bool has_nan = false;
};
// Precondition: values is not empty.
ValueRange value_range(std::span<const double> values);

// Fills out_order with 0..n-1 sorted by (value, index): equal values keep
// their index order. `range` must be value_range(values) of a NaN-free
// series; `scratch` must be as long as `values`. Picks the quantised sort
// when it applies, the exact-key radix sort otherwise. Returns false when
// no two values are equal, true when some may be (the callers then skip
// their tie handling on the common tie-free series).
bool sort_order(std::span<const double> values, const ValueRange& range, std::span<int> out_order,
                std::span<int> scratch);

// The quantised sort's conditions: an index fits in 16 bits and the range is
// finite and not zero (nor so small that 65535 / range overflows).
inline constexpr std::size_t kMaxQuantisedSortLength = std::size_t{1} << 16;
bool quantised_sort_applies(std::size_t n, const ValueRange& range);

// Up to this many samples the quantised sort uses an 8-bit key and one
// counting pass instead of a 16-bit key and two (the same order): 26% less
// time at 150 samples, 6% at 350, 2% more at 512 (smooth series, GCC 12 -O3).
inline constexpr std::size_t kOnePassSortLength = 384;

// The two sorts behind sort_order(), exposed for differential tests. The
// quantised one returns exactly whether two values are equal.
bool quantised_sort_order(std::span<const double> values, const ValueRange& range,
                          std::span<int> out_order, std::span<int> scratch);
void radix_sort_order(std::span<const double> values, std::span<int> out_order,
                      std::span<int> scratch);

}  // namespace motionsim::detail
