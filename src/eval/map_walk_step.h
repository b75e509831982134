#pragma once
// The two pieces of the MAP walk (eqs. 9-10) that mean_average_precision_sorted
// and MapWalkPlan share, so that both walk the same blocks and sum the same
// doubles: a query's next block of neighbours, and a block's share of the
// query's precision sum.

#include <cstdint>
#include <limits>
#include <span>

namespace motionsim::detail {

// Query p of a sorted pool walks outward, nearest neighbour first (the score
// below q wins a tie). `left` and `right` are the next unvisited scores on
// each side (left < 0 or right == size when a side is used up; not both).
// Moves them past the next block: the consecutive neighbours in walk order
// that belong to one set, found by galloping search (O(log block)). Returns
// that set. run_begin[k] / run_end[k]: the first index / one past the last
// of the run of equal-set scores holding k.
template <typename RunIndex>
int next_walk_block(std::span<const double> values, std::span<const std::uint8_t> in_a,
                    std::span<const RunIndex> run_begin, std::span<const RunIndex> run_end,
                    std::int64_t p, std::int64_t& left, std::int64_t& right) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const auto size = static_cast<std::int64_t>(values.size());
  const double q = values[p];
  if (left >= 0 && right < size && in_a[left] == in_a[right]) {
    // Both sides continue with scores of one set: everything before the
    // first score of the other set (in walk order) is one block, whatever
    // the order between the sides.
    const int set = in_a[left];
    const std::int64_t lb = run_begin[left], re = run_end[right];
    const double dl_next = lb > 0 ? q - values[lb - 1] : kInf;
    const double dr_next = re < size ? values[re] - q : kInf;
    std::int64_t new_left = lb - 1, new_right = re;
    if (dl_next <= dr_next) {
      // The left side's next other-set score comes first: right scores
      // strictly nearer than it precede it.
      std::int64_t good = right - 1, step = 1;
      while (good + step < re && values[good + step] - q < dl_next) {
        good += step;
        step *= 2;
      }
      for (step /= 2; step >= 1; step /= 2) {
        if (good + step < re && values[good + step] - q < dl_next) good += step;
      }
      new_right = good + 1;
    } else {
      // The right side's comes first: left scores at most as far precede it.
      std::int64_t good = left + 1, step = 1;
      while (good - step >= lb && q - values[good - step] <= dr_next) {
        good -= step;
        step *= 2;
      }
      for (step /= 2; step >= 1; step /= 2) {
        if (good - step >= lb && q - values[good - step] <= dr_next) good -= step;
      }
      new_left = good - 1;
    }
    left = new_left;
    right = new_right;
    return set;
  }
  const double d_left = left >= 0 ? q - values[left] : kInf;
  const double d_right = right < size ? values[right] - q : kInf;
  if (d_left <= d_right) {
    // Scores l in [run_begin, left] with q - values[l] <= d_right (monotone in l).
    const int set = in_a[left];
    const std::int64_t floor = run_begin[left];
    std::int64_t good = left, step = 1;
    while (good - step >= floor && q - values[good - step] <= d_right) {
      good -= step;
      step *= 2;
    }
    for (step /= 2; step >= 1; step /= 2) {
      if (good - step >= floor && q - values[good - step] <= d_right) good -= step;
    }
    left = good - 1;
    return set;
  }
  // Scores r in [right, run_end) with values[r] - q < d_left.
  const int set = in_a[right];
  const std::int64_t ceiling = run_end[right] - 1;
  std::int64_t good = right, step = 1;
  while (good + step <= ceiling && values[good + step] - q < d_left) {
    good += step;
    step *= 2;
  }
  for (step /= 2; step >= 1; step /= 2) {
    if (good + step <= ceiling && values[good + step] - q < d_left) good += step;
  }
  right = good + 1;
  return set;
}

// One query's precision sum, fed one block at a time: `count` neighbours at
// consecutive ranks, all relevant (q's set) or all not, stopping at rank n.
// Harmonic numbers make a block O(1): T relevant neighbours at ranks
// r+1..r+T after s hits contribute sum_t (s + t) / (r + t)
// = T - (r - s)(H[r+T] - H[r]).
struct PrecisionSum {
  long long n;                       // ranks counted: the other scores of q's set
  std::span<const double> harmonic;  // H[0..n] at least
  long long rank = 0;
  long long relevant = 0;
  double sum = 0.0;

  void take(long long count, bool is_relevant) {
    const long long used = count < n - rank ? count : n - rank;
    if (used <= 0) return;
    if (is_relevant) {
      sum += static_cast<double>(used) -
             static_cast<double>(rank - relevant) * (harmonic[rank + used] - harmonic[rank]);
      relevant += used;
    }
    rank += used;
  }
};

}  // namespace motionsim::detail
