#include "correlation/inversions.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cassert>

namespace motionsim::detail {
namespace {

// Merges the sorted runs src[lo, mid) and src[mid, hi) into dst[lo, hi)
// (stable: on ties the left element comes first) and returns the inversions
// between them: each right element placed at `out` from index `j` has
// exactly j - out left elements after it, all greater than it.
//
// Branch-free, and from both ends at once: the front produces the
// (hi - lo) / 2 smallest elements, the back the rest, as two independent
// dependency chains. On unrelated series the comparison outcome is a coin
// flip, so a branching merge spends most of its time in mispredictions.
std::int64_t merge_count_swaps(const double* src, double* dst, std::ptrdiff_t lo,
                               std::ptrdiff_t mid, std::ptrdiff_t hi) {
  if (mid >= hi || !(src[mid] < src[mid - 1])) {
    // Already in order (common for correlated series): nothing crosses.
    std::copy(src + lo, src + hi, dst + lo);
    return 0;
  }
  std::int64_t swaps = 0;
  std::ptrdiff_t i = lo;  // front cursors
  std::ptrdiff_t j = mid;
  std::ptrdiff_t out = lo;
  std::ptrdiff_t ib = mid - 1;  // back cursors
  std::ptrdiff_t jb = hi - 1;
  std::ptrdiff_t outb = hi - 1;
  if (hi - mid == mid - lo) {
    // Equal runs of length L: each end takes exactly L steps, so before any
    // step fewer than L elements of either run have been taken and no cursor
    // can leave its run: no bounds checks. Selections are arithmetic so that
    // the compiler emits no branches.
    for (std::ptrdiff_t step = mid - lo; step > 0; --step) {
      const double left = src[i];
      const double right = src[j];
      const std::ptrdiff_t take_right = right < left;
      dst[out] = std::min(left, right);
      swaps += (j - out) & -take_right;
      j += take_right;
      i += 1 - take_right;
      ++out;
      const double left_b = src[ib];
      const double right_b = src[jb];
      const std::ptrdiff_t take_left_b = left_b > right_b;  // ties: the right one goes last
      dst[outb] = std::max(left_b, right_b);
      swaps += (jb - outb) & (take_left_b - 1);
      ib -= take_left_b;
      jb -= 1 - take_left_b;
      --outb;
    }
    return swaps;
  }
  // The general case (the shorter last run of a level), with bounds checks.
  const std::ptrdiff_t half = (hi - lo) / 2;
  for (std::ptrdiff_t step = 0; step < half; ++step) {
    {
      const bool left_ok = i < mid;
      const bool right_ok = j < hi;
      const double left = src[left_ok ? i : lo];
      const double right = src[right_ok ? j : lo];
      const bool take_right = right_ok && (!left_ok || right < left);
      dst[out] = take_right ? right : left;
      swaps += take_right ? j - out : 0;
      j += take_right ? 1 : 0;
      i += take_right ? 0 : 1;
      ++out;
    }
    {
      const bool left_ok = ib >= lo;
      const bool right_ok = jb >= mid;
      const double left = src[left_ok ? ib : lo];
      const double right = src[right_ok ? jb : lo];
      // From the back, ties take the right element (it goes last).
      const bool take_left = left_ok && (!right_ok || left > right);
      dst[outb] = take_left ? left : right;
      swaps += take_left ? 0 : jb - outb;
      ib -= take_left ? 1 : 0;
      jb -= take_left ? 0 : 1;
      --outb;
    }
  }
  if (out == outb) {
    // Odd length: the one element left is the larger of the two front candidates.
    const bool left_ok = i < mid && i <= ib;
    const bool right_ok = j < hi && j <= jb;
    const bool take_right = right_ok && (!left_ok || src[j] < src[i]);
    dst[out] = take_right ? src[j] : src[i];
    swaps += take_right ? j - out : 0;
  }
  return swaps;
}

}  // namespace

// A stable bottom-up merge sort: insertion-sorted runs of 8, then branch-free
// merges that count the inversions they undo.
std::int64_t merge_sort_count_inversions(std::span<double> values, std::span<double> scratch) {
  const auto n = static_cast<std::ptrdiff_t>(values.size());
  std::int64_t swaps = 0;
  // Runs of up to kRun elements by insertion sort: each shift is one inversion.
  constexpr std::ptrdiff_t kRun = 8;
  for (std::ptrdiff_t lo = 0; lo < n; lo += kRun) {
    const std::ptrdiff_t hi = std::min(n, lo + kRun);
    for (std::ptrdiff_t i = lo + 1; i < hi; ++i) {
      const double v = values[i];
      std::ptrdiff_t k = i;
      while (k > lo && values[k - 1] > v) {
        values[k] = values[k - 1];
        --k;
      }
      swaps += i - k;
      values[k] = v;
    }
  }
  double* src = values.data();
  double* dst = scratch.data();
  for (std::ptrdiff_t width = kRun; width < n; width *= 2) {
    for (std::ptrdiff_t lo = 0; lo < n; lo += 2 * width) {
      swaps +=
          merge_count_swaps(src, dst, lo, std::min(n, lo + width), std::min(n, lo + 2 * width));
    }
    std::swap(src, dst);
  }
  if (src != values.data()) std::copy(src, src + n, values.data());
  return swaps;
}

// One pass over the permutation in order, keeping the set of values seen so
// far as a bitset: the inversions a value closes are the seen values above
// it, counted as a popcount within its 64-value word plus a running count of
// the seen values in higher words. That count is kept for every word at
// once (one vector add over a short array per value), so the loop has no
// data-dependent branches and no long dependency chain, unlike a merge sort,
// whose comparisons on unrelated series are coin flips.
//
// Built three ways, picked at load time for the CPU: without POPCNT the
// popcount is a libgcc call per value (a quarter of Kendall's time), and
// AVX2 adds the 16-bit counters sixteen at a time.
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
__attribute__((target_clones("arch=haswell", "popcnt", "default")))
#endif
std::int64_t
count_permutation_inversions(std::span<const int> permutation) {
  const std::size_t n = permutation.size();
  assert(n <= kMaxBitsetInversionLength);
  constexpr std::size_t kWords = kMaxBitsetInversionLength / 64;
  constexpr std::size_t kLaneBlock = 16;  // counters per vector block
  constexpr std::size_t kCounters = (kWords + 1 + kLaneBlock - 1) / kLaneBlock * kLaneBlock;
  // kCounters ones then kCounters zeros: the window starting at
  // kCounters - 1 - word is one exactly for the counters 0..word, so the
  // update is a plain vector add of contiguous loads, no compares.
  static constexpr std::array<std::uint16_t, 2 * kCounters> kStep = [] {
    std::array<std::uint16_t, 2 * kCounters> step{};
    for (std::size_t i = 0; i < kCounters; ++i) step[i] = 1;
    return step;
  }();
  std::array<std::uint64_t, kWords> seen{};
  // seen_from[w]: values seen so far that lie in word w or above. At most
  // 4096, so 16 bits (twice the lanes per vector of 32).
  std::array<std::uint16_t, kCounters> seen_from{};
  const std::size_t counters = ((n + 63) / 64 + 1 + kLaneBlock - 1) / kLaneBlock * kLaneBlock;
  std::int64_t inversions = 0;
  for (const int value : permutation) {
    assert(value >= 0 && static_cast<std::size_t>(value) < n);
    const auto v = static_cast<std::uint32_t>(value);
    const std::uint32_t word = v >> 6;
    const std::uint64_t bit = std::uint64_t{1} << (v & 63);
    const std::uint64_t above_in_word = ~(bit | (bit - 1));
    inversions += seen_from[word + 1] + std::popcount(seen[word] & above_in_word);
    seen[word] |= bit;
    const std::uint16_t* step = kStep.data() + (kCounters - 1 - word);
    for (std::size_t block = 0; block < counters; block += kLaneBlock) {
      for (std::size_t lane = 0; lane < kLaneBlock; ++lane) {
        seen_from[block + lane] =
            static_cast<std::uint16_t>(seen_from[block + lane] + step[block + lane]);
      }
    }
  }
  return inversions;
}

}  // namespace motionsim::detail
