#include "motionsim/correlation/correlation.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <string>

#include "motionsim/core/error.h"

namespace motionsim {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void check_same_length(std::span<const double> a, std::span<const double> b) {
  if (a.size() != b.size()) {
    throw_usage("correlation of series of different lengths (" + std::to_string(a.size()) + " and " +
                std::to_string(b.size()) + " samples)");
  }
}

bool has_nan(std::span<const double> values) {
  return std::any_of(values.begin(), values.end(), [](double v) { return std::isnan(v); });
}

// Grows a workspace vector when needed, never shrinks it, and returns a view
// of its first n elements.
template <typename T>
std::span<T> take(std::vector<T>& storage, std::size_t n) {
  if (storage.size() < n) storage.resize(n);
  return {storage.data(), n};
}

// n (n - 1) / 2 for a run of n equal values: the number of tied pairs.
std::int64_t tied_pairs(std::int64_t run) { return run * (run - 1) / 2; }

// Order-preserving map of a (non-NaN) double to an unsigned key: flip the
// sign bit of positives, all bits of negatives. -0.0 sorts just before +0.0,
// so runs of values equal under == stay contiguous.
std::uint64_t sort_key(double value) {
  const auto bits = std::bit_cast<std::uint64_t>(value);
  const std::uint64_t mask = (bits >> 63) != 0 ? ~std::uint64_t{0} : std::uint64_t{1} << 63;
  return bits ^ mask;
}

// Fills out_order with 0..n-1 sorted (stably) by `values`: an LSD radix sort
// on the 8 bytes of sort_key(), skipping bytes every key shares. It has no
// data-dependent branches, which matters: a comparison sort of a 1,000-sample
// series is dominated by branch mispredictions (measured about 3x slower).
// Keys are recomputed from `values` (in cache) rather than stored, so only
// the two index arrays of the workspace are needed.
void sort_indices(std::span<const double> values, std::span<int> out_order, std::span<int> scratch) {
  const std::size_t n = values.size();
  constexpr int kBytes = 8;
  constexpr int kBuckets = 256;
  std::array<std::array<std::uint32_t, kBuckets>, kBytes> histograms{};
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint64_t key = sort_key(values[i]);
    for (int byte = 0; byte < kBytes; ++byte) ++histograms[byte][(key >> (8 * byte)) & 0xff];
    out_order[i] = static_cast<int>(i);
  }
  int* src = out_order.data();
  int* dst = scratch.data();
  for (int byte = 0; byte < kBytes; ++byte) {
    std::array<std::uint32_t, kBuckets>& offsets = histograms[byte];
    const int shift = 8 * byte;
    if (offsets[(sort_key(values[0]) >> shift) & 0xff] == n) continue;  // all keys share this byte
    std::uint32_t sum = 0;
    for (std::uint32_t& count : offsets) {
      const std::uint32_t start = sum;
      sum += count;
      count = start;
    }
    for (std::size_t i = 0; i < n; ++i) {
      const int index = src[i];
      dst[offsets[(sort_key(values[index]) >> shift) & 0xff]++] = index;
    }
    std::swap(src, dst);
  }
  if (src != out_order.data()) std::copy(src, src + n, out_order.data());
}

// Average ranks (1-based); a run of ties gets the mean of the ranks it spans.
void average_ranks(std::span<const double> values, std::span<int> order, std::span<int> scratch,
                   std::span<double> out_ranks) {
  sort_indices(values, order, scratch);
  const std::size_t n = values.size();
  std::size_t start = 0;
  while (start < n) {
    std::size_t end = start + 1;
    while (end < n && values[order[end]] == values[order[start]]) ++end;
    // Ranks start + 1 ... end, whose mean is (start + 1 + end) / 2.
    const double rank = 0.5 * static_cast<double>(start + 1 + end);
    for (std::size_t k = start; k < end; ++k) out_ranks[order[k]] = rank;
    start = end;
  }
}

// Merges the sorted runs src[lo, mid) and src[mid, hi) into dst[lo, hi)
// (stable: on ties the left element comes first) and returns the inversions
// between them: each right element placed at `out` from index `j` has
// exactly j - out left elements after it, all greater than it.
//
// Branch-free, and from both ends at once: the front produces the
// (hi - lo) / 2 smallest elements, the back the rest, as two independent
// dependency chains. On unrelated series the comparison outcome is a coin
// flip, so a branching merge spends most of its time in mispredictions.
std::int64_t merge_count_swaps(const double* src, double* dst, std::ptrdiff_t lo, std::ptrdiff_t mid,
                               std::ptrdiff_t hi) {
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

// Sorts `values` ascending with a stable bottom-up merge sort and returns the
// number of inversions (pairs i < j with values[i] > values[j]; equal values
// are not inversions). `scratch` must have the same size.
std::int64_t merge_sort_count_swaps(std::span<double> values, std::span<double> scratch) {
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
      swaps += merge_count_swaps(src, dst, lo, std::min(n, lo + width), std::min(n, lo + 2 * width));
    }
    std::swap(src, dst);
  }
  if (src != values.data()) std::copy(src, src + n, values.data());
  return swaps;
}

// max - min; NaN when the series holds a NaN or is empty.
double series_range(std::span<const double> values) {
  if (values.empty()) return kNaN;
  double lo = values[0];
  double hi = values[0];
  for (double v : values) {
    if (std::isnan(v)) return kNaN;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  return hi - lo;
}

}  // namespace

std::string_view correlation_method_name(CorrelationMethod method) {
  switch (method) {
    case CorrelationMethod::kPearson: return "pearson";
    case CorrelationMethod::kSpearman: return "spearman";
    case CorrelationMethod::kKendall: return "kendall";
  }
  return "unknown";
}

double pearson(std::span<const double> a, std::span<const double> b) {
  check_same_length(a, b);
  const std::size_t n = a.size();
  if (n < 2) return kNaN;
  // Two passes: means first, then centred sums, which avoids the
  // cancellation of the one-pass sum-of-squares formula on offset data.
  double sum_a = 0.0;
  double sum_b = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    sum_a += a[i];
    sum_b += b[i];
  }
  const double mean_a = sum_a / static_cast<double>(n);
  const double mean_b = sum_b / static_cast<double>(n);
  double s_ab = 0.0;
  double s_aa = 0.0;
  double s_bb = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double da = a[i] - mean_a;
    const double db = b[i] - mean_b;
    s_ab += da * db;
    s_aa += da * da;
    s_bb += db * db;
  }
  // NaN inputs propagate to here and fail the test, returning NaN.
  if (!(s_aa > 0.0) || !(s_bb > 0.0)) return kNaN;
  const double r = s_ab / (std::sqrt(s_aa) * std::sqrt(s_bb));
  // Rounding may push |r| a hair above 1.
  return std::clamp(r, -1.0, 1.0);
}

double spearman(std::span<const double> a, std::span<const double> b, CorrelationWorkspace& workspace) {
  check_same_length(a, b);
  const std::size_t n = a.size();
  // NaN has no rank (and would break the sort's ordering).
  if (n < 2 || has_nan(a) || has_nan(b)) return kNaN;
  const std::span<int> order = take(workspace.order, n);
  const std::span<int> scratch = take(workspace.scratch, n);
  const std::span<double> ranks_a = take(workspace.buffer_a, n);
  const std::span<double> ranks_b = take(workspace.buffer_b, n);
  average_ranks(a, order, scratch, ranks_a);
  average_ranks(b, order, scratch, ranks_b);
  return pearson(ranks_a, ranks_b);
}

double kendall_tau_b(std::span<const double> a, std::span<const double> b, CorrelationWorkspace& workspace) {
  check_same_length(a, b);
  const std::size_t n = a.size();
  if (n < 2 || has_nan(a) || has_nan(b)) return kNaN;
  // Knight (1966). Notation: n0 all pairs, n1 pairs tied in a, n2 pairs tied
  // in b, n3 pairs tied in both; swaps = discordant pairs left after sorting
  // by (a, b). concordant - discordant = n0 - n1 - n2 + n3 - 2 * swaps.
  // Sort by a, then by b within each run of equal a (runs are rare in
  // captured motion, so almost all of the work is the radix sort).
  const std::span<int> order = take(workspace.order, n);
  sort_indices(a, order, take(workspace.scratch, n));

  std::int64_t n1 = 0;
  std::int64_t n3 = 0;
  std::size_t start = 0;
  while (start < n) {
    std::size_t end = start + 1;
    while (end < n && a[order[end]] == a[order[start]]) ++end;
    if (end - start > 1) {
      std::sort(order.begin() + static_cast<std::ptrdiff_t>(start), order.begin() + static_cast<std::ptrdiff_t>(end),
                [b](int i, int j) { return b[i] < b[j]; });
    }
    n1 += tied_pairs(static_cast<std::int64_t>(end - start));
    // Within an a-tie the b values are sorted, so joint ties are runs too.
    std::size_t joint = start;
    while (joint < end) {
      std::size_t joint_end = joint + 1;
      while (joint_end < end && b[order[joint_end]] == b[order[joint]]) ++joint_end;
      n3 += tied_pairs(static_cast<std::int64_t>(joint_end - joint));
      joint = joint_end;
    }
    start = end;
  }

  // b in (a, b) order, merge-sorted on the values; each swap is a discordant pair.
  const std::span<double> b_sorted = take(workspace.buffer_b, n);
  const std::span<double> scratch = take(workspace.buffer_a, n);
  for (std::size_t i = 0; i < n; ++i) b_sorted[i] = b[order[i]];
  const std::int64_t swaps = merge_sort_count_swaps(b_sorted, scratch);

  std::int64_t n2 = 0;
  start = 0;
  while (start < n) {
    std::size_t end = start + 1;
    while (end < n && b_sorted[end] == b_sorted[start]) ++end;
    n2 += tied_pairs(static_cast<std::int64_t>(end - start));
    start = end;
  }

  const std::int64_t n0 = tied_pairs(static_cast<std::int64_t>(n));
  if (n0 == n1 || n0 == n2) return kNaN;  // a series with no two different values
  const std::int64_t numerator = n0 - n1 - n2 + n3 - 2 * swaps;
  const double denominator =
      std::sqrt(static_cast<double>(n0 - n1)) * std::sqrt(static_cast<double>(n0 - n2));
  return std::clamp(static_cast<double>(numerator) / denominator, -1.0, 1.0);
}

double kendall_tau_b_naive(std::span<const double> a, std::span<const double> b) {
  check_same_length(a, b);
  const std::size_t n = a.size();
  if (n < 2 || has_nan(a) || has_nan(b)) return kNaN;
  // Straight from the definition: tau_b = (C - D) / sqrt((n0 - Ta)(n0 - Tb)).
  std::int64_t concordant_minus_discordant = 0;
  std::int64_t untied_a = 0;
  std::int64_t untied_b = 0;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const int sa = (a[i] < a[j]) - (a[i] > a[j]);
      const int sb = (b[i] < b[j]) - (b[i] > b[j]);
      concordant_minus_discordant += sa * sb;
      untied_a += sa != 0;
      untied_b += sb != 0;
    }
  }
  if (untied_a == 0 || untied_b == 0) return kNaN;
  return static_cast<double>(concordant_minus_discordant) /
         (std::sqrt(static_cast<double>(untied_a)) * std::sqrt(static_cast<double>(untied_b)));
}

double correlate(CorrelationMethod method, std::span<const double> a, std::span<const double> b,
                 CorrelationWorkspace& workspace) {
  switch (method) {
    case CorrelationMethod::kPearson: return pearson(a, b);
    case CorrelationMethod::kSpearman: return spearman(a, b, workspace);
    case CorrelationMethod::kKendall: return kendall_tau_b(a, b, workspace);
  }
  throw_usage("unknown correlation method " + std::to_string(static_cast<int>(method)));
}

double series_score(CorrelationMethod method, std::span<const double> a, std::span<const double> b,
                    CorrelationWorkspace& workspace) {
  check_same_length(a, b);
  if (a.empty()) throw_usage("cannot score empty series");
  const double range_a = series_range(a);
  const double range_b = series_range(b);
  // A NaN sample makes the score NaN rather than any plausible value.
  if (std::isnan(range_a) || std::isnan(range_b)) return kNaN;
  const bool flat_a = range_a < kFlatSeriesRange;
  const bool flat_b = range_b < kFlatSeriesRange;
  // Both flat: an axis neither clip uses (a joint with fewer degrees of
  // freedom); the clips agree on it, and the paper scores it 1.
  if (flat_a && flat_b) return 1.0;
  // Only one flat: the correlation is undefined (zero variance), but one clip
  // moves along this axis while the other does not, so they do not move
  // together at all: 0, the score of unrelated series.
  if (flat_a || flat_b) return 0.0;
  return correlate(method, a, b, workspace);
}

}  // namespace motionsim
