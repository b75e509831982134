#include "correlation/sort_order.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <numeric>

namespace motionsim::detail {
namespace {

static_assert(sizeof(int) == sizeof(std::uint32_t),
              "sort items are 32-bit and stored in int spans");

constexpr int kBuckets = 256;
using Histogram = std::array<std::uint32_t, kBuckets>;

// Turns counts into start offsets.
void counts_to_offsets(Histogram& histogram) {
  std::uint32_t sum = 0;
  for (std::uint32_t& count : histogram) {
    const std::uint32_t start = sum;
    sum += count;
    count = start;
  }
}

// Order-preserving map of a (non-NaN) double to an unsigned key: flip the
// sign bit of positives, all bits of negatives. -0.0 sorts just before +0.0,
// so runs of values equal under == stay contiguous.
std::uint64_t sort_key(double value) {
  const auto bits = std::bit_cast<std::uint64_t>(value);
  const std::uint64_t mask = (bits >> 63) != 0 ? ~std::uint64_t{0} : std::uint64_t{1} << 63;
  return bits ^ mask;
}

// Items sharing a quantised key, sorted by exact value; on equal values the
// item (whose low half is the index) decides, which keeps index order.
void sort_group(std::span<const double> values, std::uint32_t* first, std::uint32_t* last) {
  constexpr std::uint32_t kIndexMask = 0xffff;
  const auto value_of = [values](std::uint32_t item) { return values[item & kIndexMask]; };
  constexpr std::ptrdiff_t kInsertionLimit = 16;
  if (last - first > kInsertionLimit) {
    // Large groups come from clustered values (a far outlier squeezing the
    // rest into few keys) or heavy ties: keep O(g log g).
    std::sort(first, last, [&](std::uint32_t x, std::uint32_t y) {
      const double vx = value_of(x);
      const double vy = value_of(y);
      return vx < vy || (vx == vy && x < y);
    });
    return;
  }
  // Items arrive in index order, so a strict comparison keeps ties stable.
  for (std::uint32_t* it = first + 1; it < last; ++it) {
    const std::uint32_t item = *it;
    const double v = value_of(item);
    std::uint32_t* hole = it;
    while (hole > first && value_of(hole[-1]) > v) {
      *hole = hole[-1];
      --hole;
    }
    *hole = item;
  }
}

// Sorts the runs of equal keys of the sorted items src[0, n) by exact value
// (only they can hold equal values) and writes the indices to out_order
// (which may be src's own storage); returns whether two values are equal.
__attribute__((always_inline)) inline bool finish_quantised_sort(std::span<const double> values,
                                                                 std::uint32_t* src,
                                                                 std::span<int> out_order) {
  const std::size_t n = values.size();
  constexpr std::uint32_t kIndexMask = 0xffff;
  bool ties = false;
  for (std::size_t i = 1; i < n; ++i) {
    if ((src[i] ^ src[i - 1]) >> 16 != 0) continue;
    const std::size_t start = i - 1;
    std::size_t end = i + 1;
    while (end < n && (src[end] ^ src[start]) >> 16 == 0) ++end;
    sort_group(values, src + start, src + end);
    for (std::size_t k = start + 1; k < end; ++k) {
      ties |= values[src[k] & kIndexMask] == values[src[k - 1] & kIndexMask];
    }
    i = end - 1;
  }
  for (std::size_t i = 0; i < n; ++i) out_order[i] = static_cast<int>(src[i] & kIndexMask);
  return ties;
}

// quantised_sort_order of a short series: an 8-bit key and one counting
// pass. Two 8-bit passes over 256 buckets each cost more than the few
// hundred samples of a short clip; with 256 keys its runs of equal keys stay
// short (about n / 256 samples, a few more at the turning points). Not
// inlined: inside quantised_sort_order it slowed the two-pass sort by 6%.
__attribute__((noinline)) bool one_pass_sort_order(std::span<const double> values,
                                                   const ValueRange& range,
                                                   std::span<int> out_order,
                                                   std::span<int> scratch) {
  const std::size_t n = values.size();
  constexpr std::uint32_t kMaxKey = 0xff;
  const double lo = range.min;
  const double scale = static_cast<double>(kMaxKey) / (range.max - range.min);
  auto* items = reinterpret_cast<std::uint32_t*>(scratch.data());
  auto* sorted = reinterpret_cast<std::uint32_t*>(out_order.data());
  // Neighbouring samples of a smooth series share a key: two tables, as in
  // quantised_sort_order's high byte.
  std::array<Histogram, 2> histograms{};
  for (std::size_t i = 0; i < n; ++i) {
    const auto key = std::min(static_cast<std::uint32_t>((values[i] - lo) * scale), kMaxKey);
    items[i] = key << 16 | static_cast<std::uint32_t>(i);
    ++histograms[i & 1][key];
  }
  Histogram& offsets = histograms[0];
  for (int bucket = 0; bucket < kBuckets; ++bucket) offsets[bucket] += histograms[1][bucket];
  counts_to_offsets(offsets);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t item = items[i];
    sorted[offsets[item >> 16]++] = item;
  }
  return finish_quantised_sort(values, sorted, out_order);
}

}  // namespace

ValueRange value_range(std::span<const double> values) {
  // No early exit and no branches, so the loop vectorises; a NaN fails both
  // comparisons in the min/max below and is caught by v != v.
  double lo = values[0];
  double hi = values[0];
  bool nan = false;
  for (const double v : values) {
    lo = v < lo ? v : lo;
    hi = v > hi ? v : hi;
    nan |= v != v;
  }
  return {lo, hi, nan};
}

bool quantised_sort_applies(std::size_t n, const ValueRange& range) {
  const double span = range.max - range.min;
  // The scale 65535 / span must be finite too (a span of a few denormals is not).
  return n <= kMaxQuantisedSortLength && std::isfinite(span) && span > 0.0 &&
         std::isfinite(65535.0 / span);
}

bool sort_order(std::span<const double> values, const ValueRange& range, std::span<int> out_order,
                std::span<int> scratch) {
  if (quantised_sort_applies(values.size(), range))
    return quantised_sort_order(values, range, out_order, scratch);
  radix_sort_order(values, out_order, scratch);
  return true;
}

// Sorts (key, index) items packed in 32 bits: a 16-bit key that maps the
// range linearly onto 0..65535 (monotone: v <= w gives key(v) <= key(w),
// because subtraction, multiplication by a positive factor and truncation
// all preserve order) above the 16-bit index. Two 8-bit LSD radix passes
// sort the items by key with no data-dependent branches, then the few runs
// of equal keys (values closer than range / 65535) are sorted by exact
// value. Compared with a radix sort on the full 64-bit pattern of the
// doubles, this is two passes instead of up to eight and reads no values
// while scattering.
bool quantised_sort_order(std::span<const double> values, const ValueRange& range,
                          std::span<int> out_order, std::span<int> scratch) {
  const std::size_t n = values.size();
  if (n <= kOnePassSortLength) return one_pass_sort_order(values, range, out_order, scratch);
  constexpr std::uint32_t kMaxKey = 0xffff;
  const double lo = range.min;
  const double scale = static_cast<double>(kMaxKey) / (range.max - range.min);
  // int and its unsigned counterpart may alias each other.
  auto* items = reinterpret_cast<std::uint32_t*>(out_order.data());
  auto* spare = reinterpret_cast<std::uint32_t*>(scratch.data());
  // Neighbouring samples of a smooth series share the key's high byte, so
  // its counts alternate between two tables: one table would make each
  // increment wait for the previous one's store.
  std::array<Histogram, 3> histograms{};
  for (std::size_t i = 0; i < n; ++i) {
    // (v - lo) * scale lies in [0, 65535] up to rounding; the min() guards
    // the last ulp.
    const auto key = std::min(static_cast<std::uint32_t>((values[i] - lo) * scale), kMaxKey);
    items[i] = key << 16 | static_cast<std::uint32_t>(i);
    ++histograms[0][key & 0xff];
    ++histograms[1 + (i & 1)][key >> 8];
  }
  for (int bucket = 0; bucket < kBuckets; ++bucket) histograms[1][bucket] += histograms[2][bucket];
  std::uint32_t* src = items;
  std::uint32_t* dst = spare;
  for (int pass = 0; pass < 2; ++pass) {
    Histogram& offsets = histograms[pass];
    const int shift = 16 + 8 * pass;
    if (offsets[(src[0] >> shift) & 0xff] == n) continue;  // all keys share this byte
    counts_to_offsets(offsets);
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t item = src[i];
      dst[offsets[(item >> shift) & 0xff]++] = item;
    }
    std::swap(src, dst);
  }

  // Runs of equal keys (a few per 1,000 samples, at the turning points of
  // the curve, where samples bunch up) are sorted by exact value; only they
  // can hold equal values. src may be out_order's own storage.
  return finish_quantised_sort(values, src, out_order);
}

// A stable LSD radix sort on the 8 bytes of sort_key(), skipping bytes every
// key shares. Used where the quantised sort does not apply (more than 65536
// samples, infinities, a constant series).
void radix_sort_order(std::span<const double> values, std::span<int> out_order,
                      std::span<int> scratch) {
  const std::size_t n = values.size();
  if (n == 0) return;
  constexpr int kBytes = 8;
  std::array<Histogram, kBytes> histograms{};
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint64_t key = sort_key(values[i]);
    for (int byte = 0; byte < kBytes; ++byte) ++histograms[byte][(key >> (8 * byte)) & 0xff];
    out_order[i] = static_cast<int>(i);
  }
  int* src = out_order.data();
  int* dst = scratch.data();
  for (int byte = 0; byte < kBytes; ++byte) {
    Histogram& offsets = histograms[byte];
    const int shift = 8 * byte;
    if (offsets[(sort_key(values[0]) >> shift) & 0xff] == n) continue;  // all keys share this byte
    counts_to_offsets(offsets);
    for (std::size_t i = 0; i < n; ++i) {
      const int index = src[i];
      dst[offsets[(sort_key(values[index]) >> shift) & 0xff]++] = index;
    }
    std::swap(src, dst);
  }
  if (src != out_order.data()) std::copy(src, src + n, out_order.data());
}

}  // namespace motionsim::detail
