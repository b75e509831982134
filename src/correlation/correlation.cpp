#include "motionsim/correlation/correlation.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <optional>
#include <string>
#include <utility>

#include "correlation/inversions.h"
#include "correlation/sort_order.h"
#include "motionsim/core/error.h"

namespace motionsim {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void check_same_length(std::span<const double> a, std::span<const double> b) {
  if (a.size() != b.size()) {
    throw_invalid_argument("correlation of series of different lengths (" +
                           std::to_string(a.size()) + " and " + std::to_string(b.size()) +
                           " samples)");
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

// Spearman from the two sorted orders. Ranks are kept doubled and centred,
// 2 * rank - (n + 1), which are integers, so the sums are exact (up to 2^53,
// about 200,000 samples) and need no mean pass. A run of ties at sorted
// positions [start, end) has the average rank (start + 1 + end) / 2.
// Spearman from a's sorted order (and whether it may hold ties) and b's.
// order_b may be the same storage as order_a when b's order is written
// there after a's has been used: `sort_b` is called between the two passes.
template <typename SortB>
double spearman_from_orders(std::span<const double> a, std::span<const double> b,
                            std::span<const int> order_a, bool ties_a, SortB&& sort_b,
                            std::span<double> centred_a) {
  const std::size_t n = a.size();
  const double centre = static_cast<double>(n + 1);
  const std::span<const int> order = order_a;

  double s_aa = 0.0;
  if (!ties_a) {
    // No ties: the sample at sorted position k has rank k + 1.
    for (std::size_t k = 0; k < n; ++k) {
      const double c = static_cast<double>(2 * k + 2) - centre;
      s_aa += c * c;
      centred_a[order[k]] = c;
    }
  } else {
    for (std::size_t start = 0; start < n;) {
      std::size_t end = start + 1;
      while (end < n && a[order[end]] == a[order[start]]) ++end;
      const double c = static_cast<double>(start + 1 + end) - centre;
      s_aa += static_cast<double>(end - start) * c * c;
      for (std::size_t k = start; k < end; ++k) centred_a[order[k]] = c;
      start = end;
    }
  }

  // b's ranks are used as they are found: no second rank array, no Pearson pass.
  double s_bb = 0.0;
  double s_ab = 0.0;
  const auto [order_b, ties_b] = sort_b();
  if (!ties_b) {
    for (std::size_t k = 0; k < n; ++k) {
      const double c = static_cast<double>(2 * k + 2) - centre;
      s_bb += c * c;
      s_ab += c * centred_a[order_b[k]];
    }
  } else {
    for (std::size_t start = 0; start < n;) {
      std::size_t end = start + 1;
      double sum_a = centred_a[order_b[start]];
      while (end < n && b[order_b[end]] == b[order_b[start]]) sum_a += centred_a[order_b[end++]];
      const double c = static_cast<double>(start + 1 + end) - centre;
      s_bb += static_cast<double>(end - start) * c * c;
      s_ab += c * sum_a;
      start = end;
    }
  }
  if (!(s_aa > 0.0) || !(s_bb > 0.0)) return kNaN;  // a series with no two different values
  return std::clamp(s_ab / (std::sqrt(s_aa) * std::sqrt(s_bb)), -1.0, 1.0);
}

double spearman_of(std::span<const double> a, std::span<const double> b,
                   const detail::ValueRange& range_a, const detail::ValueRange& range_b,
                   CorrelationWorkspace& workspace) {
  const std::size_t n = a.size();
  const std::span<int> order = take(workspace.order, n);
  const std::span<int> scratch = take(workspace.scratch, n);
  const std::span<double> centred_a = take(workspace.buffer_a, n);
  const bool ties_a = detail::sort_order(a, range_a, order, scratch);
  // b's order overwrites a's, which the first pass no longer needs.
  return spearman_from_orders(
      a, b, order, ties_a,
      [&] {
        const bool ties_b = detail::sort_order(b, range_b, order, scratch);
        return std::pair<std::span<const int>, bool>(order, ties_b);
      },
      centred_a);
}

// b's own sorted order, whether it may hold ties, and (when a RankedSeries
// kept them) its runs: what Kendall needs of b when b was sorted already.
struct KnownOrder {
  std::span<const int> order;
  bool ties = true;
  std::span<const int> run_start;  // empty: counted here
  std::int64_t tied_pairs = 0;
};

KnownOrder known_order(const RankedSeries& ranked) {
  return {ranked.order, ranked.may_have_ties, ranked.run_start, ranked.tied_pairs};
}

// Per sample of b, the sorted position of the first sample of its run of
// equal values (`order_b`: b's sorted order), into `run_start`; returns the
// number of tied pairs.
std::int64_t count_runs(std::span<const double> b, std::span<const int> order_b,
                        std::span<int> run_start) {
  const std::size_t n = b.size();
  std::int64_t tied = 0;
  for (std::size_t start = 0; start < n;) {
    std::size_t end = start + 1;
    while (end < n && b[order_b[end]] == b[order_b[start]]) ++end;
    tied += tied_pairs(static_cast<std::int64_t>(end - start));
    for (std::size_t k = start; k < end; ++k) run_start[order_b[k]] = static_cast<int>(start);
    start = end;
  }
  return tied;
}

// Knight (1966). Notation: n0 all pairs, n1 pairs tied in a, n2 pairs tied
// in b, n3 pairs tied in both; swaps = discordant pairs left after sorting
// by (a, b). concordant - discordant = n0 - n1 - n2 + n3 - 2 * swaps.
//
// order_a: a's sorted order (sort_order); when a may hold ties, copied into
// the workspace (unless it is the workspace's) and reordered there within
// runs of equal a. known_b: b's own sorted order, or null to sort b in a's
// order here; with it (and n within the bitset limit) b's ranks in a's order
// are counted from it: the rank of b at a-position i is the number of b
// values below it plus the number of equal ones at earlier a-positions,
// which is the permutation the sort of b in a's order gives.
double kendall_from_order_a(std::span<const double> a, std::span<const double> b,
                            const detail::ValueRange& range_b, std::span<const int> order_a,
                            bool ties_a, const KnownOrder* known_b,
                            CorrelationWorkspace& workspace) {
  const std::size_t n = a.size();
  const std::span<int> scratch = take(workspace.scratch, n);

  // Sort by b within each run of equal a (runs are rare in captured motion).
  std::int64_t n1 = 0;
  std::int64_t n3 = 0;
  std::span<int> own_order;  // a's order, reordered within its ties
  if (ties_a) {
    own_order = take(workspace.order, n);
    if (own_order.data() != order_a.data())
      std::copy(order_a.begin(), order_a.end(), own_order.begin());
    order_a = own_order;
  }
  for (std::size_t start = 0; ties_a && start < n;) {
    std::size_t end = start + 1;
    while (end < n && a[order_a[end]] == a[order_a[start]]) ++end;
    if (end - start > 1) {
      std::sort(own_order.begin() + static_cast<std::ptrdiff_t>(start),
                own_order.begin() + static_cast<std::ptrdiff_t>(end),
                [b](int i, int j) { return b[i] < b[j]; });
      n1 += tied_pairs(static_cast<std::int64_t>(end - start));
      // Within an a-tie the b values are sorted, so joint ties are runs too.
      for (std::size_t joint = start; joint < end;) {
        std::size_t joint_end = joint + 1;
        while (joint_end < end && b[order_a[joint_end]] == b[order_a[joint]]) ++joint_end;
        n3 += tied_pairs(static_cast<std::int64_t>(joint_end - joint));
        joint = joint_end;
      }
    }
    start = end;
  }

  // b in (a, b) order: its inversions are the discordant pairs.
  std::int64_t swaps = 0;
  std::int64_t n2 = 0;
  if (n <= detail::kMaxBitsetInversionLength && known_b) {
    // The first rank of each run of equal b (a position in b's order),
    // kept per sample of b, then handed out in a's order: a sample without
    // an equal one gets its own position.
    std::span<const int> run_of = known_b->run_start;  // sample of b -> first position of its run
    if (run_of.empty()) {
      n2 = count_runs(b, known_b->order, scratch);
      run_of = scratch;
    } else {
      n2 = known_b->tied_pairs;
    }
    const std::span<int> rank = take(workspace.ranks, n);
    if (!known_b->ties) {
      for (std::size_t i = 0; i < n; ++i) rank[i] = run_of[order_a[i]];
    } else {
      const std::span<int> next_rank = take(workspace.runs, n);  // read at run starts only
      std::iota(next_rank.begin(), next_rank.end(), 0);
      for (std::size_t i = 0; i < n; ++i) rank[i] = next_rank[run_of[order_a[i]]]++;
    }
    swaps = detail::count_permutation_inversions(rank);
  } else if (n <= detail::kMaxBitsetInversionLength) {
    const std::span<double> b_in_a_order = take(workspace.buffer_b, n);
    for (std::size_t i = 0; i < n; ++i) b_in_a_order[i] = b[order_a[i]];
    // Replace the values by their ranks, equal values ranked by position so
    // that ties are no inversions, and count the inversions of that
    // permutation. b_in_a_order holds b's values, so it has b's range.
    const std::span<int> order_b = take(workspace.order_b, n);
    const bool ties_b = detail::sort_order(b_in_a_order, range_b, order_b, scratch);
    const std::span<int> rank = scratch;
    if (!ties_b) {
      for (std::size_t k = 0; k < n; ++k) rank[order_b[k]] = static_cast<int>(k);
    }
    for (std::size_t start = 0; ties_b && start < n;) {
      std::size_t end = start + 1;
      rank[order_b[start]] = static_cast<int>(start);
      while (end < n && b_in_a_order[order_b[end]] == b_in_a_order[order_b[start]]) {
        rank[order_b[end]] = static_cast<int>(end);
        ++end;
      }
      n2 += tied_pairs(static_cast<std::int64_t>(end - start));
      start = end;
    }
    swaps = detail::count_permutation_inversions(rank);
  } else {
    const std::span<double> b_in_a_order = take(workspace.buffer_b, n);
    for (std::size_t i = 0; i < n; ++i) b_in_a_order[i] = b[order_a[i]];
    swaps = detail::merge_sort_count_inversions(b_in_a_order, take(workspace.buffer_a, n));
    for (std::size_t start = 0; start < n;) {
      std::size_t end = start + 1;
      while (end < n && b_in_a_order[end] == b_in_a_order[start]) ++end;
      n2 += tied_pairs(static_cast<std::int64_t>(end - start));
      start = end;
    }
  }

  const std::int64_t n0 = tied_pairs(static_cast<std::int64_t>(n));
  if (n0 == n1 || n0 == n2) return kNaN;  // a series with no two different values
  const std::int64_t numerator = n0 - n1 - n2 + n3 - 2 * swaps;
  const double denominator =
      std::sqrt(static_cast<double>(n0 - n1)) * std::sqrt(static_cast<double>(n0 - n2));
  return std::clamp(static_cast<double>(numerator) / denominator, -1.0, 1.0);
}

double kendall_of(std::span<const double> a, std::span<const double> b,
                  const detail::ValueRange& range_a, const detail::ValueRange& range_b,
                  CorrelationWorkspace& workspace) {
  const std::size_t n = a.size();
  const std::span<int> order_a = take(workspace.order, n);
  const bool ties_a = detail::sort_order(a, range_a, order_a, take(workspace.scratch, n));
  return kendall_from_order_a(a, b, range_b, order_a, ties_a, nullptr, workspace);
}

// The ranges of a pair of equal-length series of at least two samples, or
// nothing when either holds a NaN (which has no rank).
struct PairRanges {
  detail::ValueRange a, b;
};
std::optional<PairRanges> ranges_of(std::span<const double> a, std::span<const double> b) {
  PairRanges out{detail::value_range(a), detail::value_range(b)};
  if (out.a.has_nan || out.b.has_nan) return std::nullopt;
  return out;
}

// The results of the scoring rule that the ranges decide: NaN for a series
// holding a NaN (no rank, no plausible value) or of equal infinities, 1 when
// both series are flat (an axis neither clip uses: a joint with fewer
// degrees of freedom; the clips agree on it, and the paper scores it 1), 0
// when only one is (the correlation is undefined, but one clip moves along
// this axis while the other does not, so they do not move together at all:
// the score of unrelated series). Nothing when the coefficient decides.
std::optional<double> score_from_ranges(const detail::ValueRange& a, const detail::ValueRange& b) {
  if (a.has_nan || b.has_nan) return kNaN;
  const double range_a = a.max - a.min;
  const double range_b = b.max - b.min;
  if (std::isnan(range_a) || std::isnan(range_b)) return kNaN;
  const bool flat_a = range_a < kFlatSeriesRange;
  const bool flat_b = range_b < kFlatSeriesRange;
  if (flat_a && flat_b) return 1.0;
  if (flat_a || flat_b) return 0.0;
  return std::nullopt;  // (a single sample is flat, so both series have at least two here)
}

// Spearman of a and b from both sorted orders.
double spearman_from_known(std::span<const double> a, std::span<const double> b,
                           std::span<const int> order_a, bool ties_a, const KnownOrder& known_b,
                           CorrelationWorkspace& workspace) {
  return spearman_from_orders(
      a, b, order_a, ties_a,
      [&] { return std::pair<std::span<const int>, bool>(known_b.order, known_b.ties); },
      take(workspace.buffer_a, a.size()));
}

// Spearman and Kendall from both sorted orders. Spearman first: Kendall
// reorders a's order within its ties when order_a is the workspace's.
RankScores rank_scores_from_orders(std::span<const double> a, std::span<const double> b,
                                   const detail::ValueRange& range_b, std::span<const int> order_a,
                                   bool ties_a, const KnownOrder& known_b,
                                   CorrelationWorkspace& workspace) {
  RankScores out;
  out.spearman = spearman_from_known(a, b, order_a, ties_a, known_b, workspace);
  out.kendall = kendall_from_order_a(a, b, range_b, order_a, ties_a, &known_b, workspace);
  return out;
}

detail::ValueRange range_of(const RankedSeries& series) {
  return {series.min, series.max, series.has_nan};
}

void check_ranked(std::span<const double> values, const RankedSeries& ranked, bool needs_order) {
  if ((!ranked.order.empty() && ranked.order.size() != values.size()) ||
      (!ranked.run_start.empty() && ranked.run_start.size() != values.size())) {
    throw_invalid_argument("a ranked series of " +
                           std::to_string(std::max(ranked.order.size(), ranked.run_start.size())) +
                           " samples given for a series of " + std::to_string(values.size()));
  }
  if (needs_order && ranked.order.empty())
    throw_invalid_argument("a rank correlation needs the series' order (rank_series)");
}

}  // namespace

std::string_view correlation_method_name(CorrelationMethod method) {
  switch (method) {
    case CorrelationMethod::kPearson:
      return "pearson";
    case CorrelationMethod::kSpearman:
      return "spearman";
    case CorrelationMethod::kKendall:
      return "kendall";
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

double spearman(std::span<const double> a, std::span<const double> b,
                CorrelationWorkspace& workspace) {
  check_same_length(a, b);
  if (a.size() < 2) return kNaN;
  const std::optional<PairRanges> ranges = ranges_of(a, b);
  return ranges ? spearman_of(a, b, ranges->a, ranges->b, workspace) : kNaN;
}

double kendall_tau_b(std::span<const double> a, std::span<const double> b,
                     CorrelationWorkspace& workspace) {
  check_same_length(a, b);
  if (a.size() < 2) return kNaN;
  const std::optional<PairRanges> ranges = ranges_of(a, b);
  return ranges ? kendall_of(a, b, ranges->a, ranges->b, workspace) : kNaN;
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
    case CorrelationMethod::kPearson:
      return pearson(a, b);
    case CorrelationMethod::kSpearman:
      return spearman(a, b, workspace);
    case CorrelationMethod::kKendall:
      return kendall_tau_b(a, b, workspace);
  }
  throw_internal("unknown correlation method " + std::to_string(static_cast<int>(method)));
}

void correlate_rows(CorrelationMethod method, std::span<const double> a, std::span<const double> b,
                    std::size_t columns, std::span<double> out) {
  const std::size_t rows = out.size();
  if (a.size() != rows * columns || b.size() != rows * columns) {
    throw_invalid_argument("row-wise correlation of " + std::to_string(rows) + " rows of " +
                           std::to_string(columns) + " samples needs " +
                           std::to_string(rows * columns) + " values in each array, got " +
                           std::to_string(a.size()) + " and " + std::to_string(b.size()));
  }
  CorrelationWorkspace workspace;
  for (std::size_t r = 0; r < rows; ++r) {
    out[r] = correlate(method, a.subspan(r * columns, columns), b.subspan(r * columns, columns),
                       workspace);
  }
}

double series_score(CorrelationMethod method, std::span<const double> a, std::span<const double> b,
                    CorrelationWorkspace& workspace) {
  check_same_length(a, b);
  if (a.empty()) throw_invalid_argument("cannot score empty series");
  // One pass per series finds the range for the flat test, the NaN check and
  // the bounds the sorts need.
  const detail::ValueRange range_a = detail::value_range(a);
  const detail::ValueRange range_b = detail::value_range(b);
  if (const std::optional<double> early = score_from_ranges(range_a, range_b)) return *early;
  switch (method) {
    case CorrelationMethod::kPearson:
      return pearson(a, b);
    case CorrelationMethod::kSpearman:
      return spearman_of(a, b, range_a, range_b, workspace);
    case CorrelationMethod::kKendall:
      return kendall_of(a, b, range_a, range_b, workspace);
  }
  throw_internal("unknown correlation method " + std::to_string(static_cast<int>(method)));
}

RankScores rank_series_scores(std::span<const double> a, std::span<const double> b,
                              CorrelationWorkspace& workspace) {
  check_same_length(a, b);
  if (a.empty()) throw_invalid_argument("cannot score empty series");
  const detail::ValueRange range_a = detail::value_range(a);
  const detail::ValueRange range_b = detail::value_range(b);
  if (const std::optional<double> early = score_from_ranges(range_a, range_b))
    return {*early, *early};
  const std::size_t n = a.size();
  const std::span<int> order_a = take(workspace.order, n);
  const std::span<int> order_b = take(workspace.order_b, n);
  const bool ties_a = detail::sort_order(a, range_a, order_a, take(workspace.scratch, n));
  const bool ties_b = detail::sort_order(b, range_b, order_b, take(workspace.scratch, n));
  const KnownOrder known_b{order_b, ties_b, {}, 0};
  return rank_scores_from_orders(a, b, range_b, order_a, ties_a, known_b, workspace);
}

RankedSeries rank_series(std::span<const double> values, bool with_order, bool with_runs) {
  if (values.empty()) throw_invalid_argument("cannot rank an empty series");
  const detail::ValueRange range = detail::value_range(values);
  RankedSeries out{range.min, range.max, range.has_nan, false, {}, {}, 0};
  // The orders series_score would sort: only of a NaN-free series that is not flat.
  const double spread = range.max - range.min;
  if (with_order && !range.has_nan && !std::isnan(spread) && !(spread < kFlatSeriesRange)) {
    out.order.resize(values.size());
    std::vector<int> scratch(values.size());
    out.may_have_ties = detail::sort_order(values, range, out.order, scratch);
    if (with_runs) {
      out.run_start.resize(values.size());
      out.tied_pairs = count_runs(values, out.order, out.run_start);
    }
  }
  return out;
}

double series_score(CorrelationMethod method, std::span<const double> a, std::span<const double> b,
                    const RankedSeries& ranked_a, const RankedSeries& ranked_b,
                    CorrelationWorkspace& workspace) {
  check_same_length(a, b);
  if (a.empty()) throw_invalid_argument("cannot score empty series");
  const bool needs_order = method != CorrelationMethod::kPearson;
  check_ranked(a, ranked_a, false);
  check_ranked(b, ranked_b, false);
  if (const std::optional<double> early = score_from_ranges(range_of(ranked_a), range_of(ranked_b)))
    return *early;
  if (!needs_order) return pearson(a, b);
  // Only the method asked for (rank_series_scores computes both).
  check_ranked(a, ranked_a, true);
  check_ranked(b, ranked_b, true);
  const KnownOrder known_b = known_order(ranked_b);
  if (method == CorrelationMethod::kSpearman)
    return spearman_from_known(a, b, ranked_a.order, ranked_a.may_have_ties, known_b, workspace);
  return kendall_from_order_a(a, b, range_of(ranked_b), ranked_a.order, ranked_a.may_have_ties,
                              &known_b, workspace);
}

RankScores rank_series_scores(std::span<const double> a, std::span<const double> b,
                              const RankedSeries& ranked_a, const RankedSeries& ranked_b,
                              CorrelationWorkspace& workspace) {
  check_same_length(a, b);
  if (a.empty()) throw_invalid_argument("cannot score empty series");
  check_ranked(a, ranked_a, false);
  check_ranked(b, ranked_b, false);
  if (const std::optional<double> early =
          score_from_ranges(range_of(ranked_a), range_of(ranked_b))) {
    return {*early, *early};
  }
  check_ranked(a, ranked_a, true);
  check_ranked(b, ranked_b, true);
  return rank_scores_from_orders(a, b, range_of(ranked_b), ranked_a.order, ranked_a.may_have_ties,
                                 known_order(ranked_b), workspace);
}

}  // namespace motionsim
