#include "eval/map_walk.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "eval/map_walk_step.h"
#include "motionsim/eval/statistics.h"

namespace motionsim::detail {

MapWalkPlan::MapWalkPlan(std::span<const double> values, std::span<const std::uint8_t> in_a,
                         std::size_t max_boundaries)
    : values_(values.begin(), values.end()), in_a_(in_a.begin(), in_a.end()) {
  const auto size = static_cast<std::int64_t>(values_.size());
  // Cursors are stored in 32 bits; non-finite scores make distances NaN,
  // where the walk's comparisons stop meaning an order: leave those to the
  // plain walk.
  planned_ = size < std::numeric_limits<std::int32_t>::max() &&
             std::all_of(values_.begin(), values_.end(), [](double v) { return std::isfinite(v); });
  if (!planned_) return;
  run_begin_.resize(values_.size());
  run_end_.resize(values_.size());
  for (std::int64_t k = 0; k < size; ++k) {
    run_begin_[k] =
        (k > 0 && in_a_[k - 1] == in_a_[k]) ? run_begin_[k - 1] : static_cast<std::int32_t>(k);
  }
  for (std::int64_t k = size; k-- > 0;) {
    run_end_[k] = (k + 1 < size && in_a_[k + 1] == in_a_[k]) ? run_end_[k + 1]
                                                             : static_cast<std::int32_t>(k + 1);
  }
  const std::size_t per_query =
      std::max<std::size_t>(1, max_boundaries / std::max<std::size_t>(1, values_.size()));
  complete_.assign(values_.size(), 0);
  // Query p's stored blocks, each handed to `emit` (a Boundary); returns
  // their count. Run twice: to count (so every list is laid out in place,
  // with no second copy of the plan in memory), then to fill.
  const auto walk = [&](std::int64_t p, auto&& emit) {
    std::size_t count = 0;
    Boundary last{};
    std::int64_t left = p - 1, right = p + 1;
    // The lists start with a block of the query's set: a weight-0 one (the
    // cursor not moved) when the walk starts with the other set.
    int last_set = -1;
    bool stopped = false;
    while (left >= 0 || right < size) {
      std::int64_t new_left = left, new_right = right;
      const int set = advance(p, new_left, new_right);
      const Boundary boundary{static_cast<std::uint32_t>(new_left + 1),
                              static_cast<std::uint32_t>(new_right)};
      if (set == last_set) {
        // Two full-pool blocks of one set in a row: one block (the walk
        // merges them whatever the weights), so the stored sets alternate.
        last = boundary;
      } else {
        if (count > 0) emit(count - 1, last);
        if (count == 0 && set != in_a_[p]) {
          last = {static_cast<std::uint32_t>(p), static_cast<std::uint32_t>(p + 1)};
          ++count;
          emit(count - 1, last);
        }
        if (count >= per_query) {  // the rest on the fly
          stopped = true;
          break;
        }
        last = boundary;
        ++count;
        last_set = set;
      }
      left = new_left;
      right = new_right;
    }
    if (count > 0 && !stopped) emit(count - 1, last);
    complete_[p] = !(left >= 0 || right < size);
    return count;
  };
  std::vector<std::size_t> counts(values_.size());
  tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, size),
                    [&](const tbb::blocked_range<std::int64_t>& range) {
                      for (std::int64_t p = range.begin(); p != range.end(); ++p)
                        counts[p] = walk(p, [](std::size_t, const Boundary&) {});
                    });
  offset_.assign(values_.size() + 1, 0);
  for (std::size_t p = 0; p < counts.size(); ++p) {
    offset_[p + 1] = offset_[p] + counts[p];
    max_blocks_ = std::max(max_blocks_, counts[p]);
  }
  boundaries_.resize(offset_.back());
  tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, size),
                    [&](const tbb::blocked_range<std::int64_t>& range) {
                      for (std::int64_t p = range.begin(); p != range.end(); ++p) {
                        Boundary* const out = boundaries_.data() + offset_[p];
                        walk(p, [out](std::size_t i, const Boundary& b) { out[i] = b; });
                      }
                    });
}

std::size_t MapWalkPlan::truncated_queries() const {
  if (!planned_) return 0;
  return static_cast<std::size_t>(std::count(complete_.begin(), complete_.end(), std::uint8_t{0}));
}

int MapWalkPlan::advance(std::int64_t p, std::int64_t& left, std::int64_t& right) const {
  // The block step of mean_average_precision_sorted's walk, on the full pool.
  return next_walk_block<std::int32_t>(values_, in_a_, run_begin_, run_end_, p, left, right);
}

double MapWalkPlan::complete_walk(std::int64_t p, long long n, long long copies,
                                  double precision_sum, std::span<const long long> prefix,
                                  std::span<const double> harmonic, MapWorkspace& workspace) const {
  // Phase 1, without data-dependent branches: walk the stored blocks (own
  // set first, then alternating) up to rank n, and at each block of the other
  // set note the own and other weight walked before it, keeping the note
  // only when the block is present. Between two kept notes lies exactly one
  // plain-walk block of q's set (possibly of weight 0: none).
  long long* const note_other = workspace.note_other.data();
  long long* const note_own = workspace.note_own.data();
  const Boundary* b = boundaries_.data() + offset_[p];
  const Boundary* const end = boundaries_.data() + offset_[p + 1];
  long long walked = prefix[p + 1] - prefix[p];
  long long own = copies, other = 0;  // rank = own + other while below n
  std::size_t notes = 0;
  auto other_block = [&] {
    const long long now = prefix[b->right] - prefix[b->left_end];
    ++b;
    const long long block = now - walked;
    walked = now;
    note_other[notes] = other;
    note_own[notes] = own;
    notes += block != 0 ? 1 : 0;
    other += block;
    return own + other < n;
  };
  while (b != end) {
    const long long now = prefix[b->right] - prefix[b->left_end];
    ++b;
    own += now - walked;
    walked = now;
    if (own + other >= n || b == end || !other_block()) break;
  }
  // Phase 2: the plain walk's take arithmetic on each own-set block, in
  // order. Only the last one can reach rank n (each noted one ends below
  // it). A block of weight 0 adds 0.0 - other * 0.0 = +0.0, which leaves the
  // (positive) sum unchanged, as the plain walk skipping it does.
  long long own_before = copies;
  for (std::size_t k = 0; k < notes; ++k) {
    const long long rank = note_other[k] + own_before;
    const long long used = note_own[k] - own_before;
    precision_sum += static_cast<double>(used) -
                     static_cast<double>(note_other[k]) * (harmonic[rank + used] - harmonic[rank]);
    own_before = note_own[k];
  }
  const long long rank = other + own_before;
  const long long used = std::min(own - own_before, n - rank);
  if (used > 0) {
    precision_sum += static_cast<double>(used) -
                     static_cast<double>(other) * (harmonic[rank + used] - harmonic[rank]);
  }
  return precision_sum;
}

double MapWalkPlan::mean_average_precision(std::span<const int> weights,
                                           MapWorkspace& workspace) const {
  if (!planned_) return mean_average_precision_sorted(values_, in_a_, weights);
  const auto size = static_cast<std::int64_t>(values_.size());
  std::vector<long long>& prefix = workspace.prefix;
  prefix.resize(values_.size() + 1);
  prefix[0] = 0;
  std::vector<std::int32_t>& present = workspace.present;
  present.resize(values_.size());
  std::size_t present_count = 0;
  long long set_total[2] = {0, 0};
  for (std::int64_t k = 0; k < size; ++k) {
    const long long w = weights[k] > 0 ? weights[k] : 0;  // the plain walk drops weights <= 0
    prefix[k + 1] = prefix[k] + w;
    set_total[in_a_[k] ? 1 : 0] += w;
    present[present_count] = static_cast<std::int32_t>(k);
    present_count += w > 0 ? 1 : 0;
  }
  const long long q_total = set_total[0] + set_total[1];
  if (q_total == 0) return std::numeric_limits<double>::quiet_NaN();
  // The same recurrence as the plain walk, so the same doubles; a longer
  // table has the same prefix.
  std::vector<double>& harmonic = workspace.harmonic;
  if (harmonic.empty()) harmonic.push_back(0.0);
  for (auto k = static_cast<long long>(harmonic.size()); k <= q_total; ++k) {
    harmonic.push_back(harmonic[k - 1] + 1.0 / static_cast<double>(k));
  }

  workspace.note_other.resize(max_blocks_ / 2 + 1);
  workspace.note_own.resize(max_blocks_ / 2 + 1);

  double ap_sum = 0.0;
  for (std::size_t i = 0; i < present_count; ++i) {
    const std::int64_t p = present[i];
    const int own_set = in_a_[p];
    const long long n = set_total[own_set] - 1;
    if (n <= 0) continue;  // AP 0
    PrecisionSum precision{n, harmonic};
    precision.take(weights[p] - 1, true);  // the query's own copies, distance 0
    if (precision.rank < n && complete_[p]) {
      precision.sum =
          complete_walk(p, n, precision.relevant, precision.sum, prefix, harmonic, workspace);
    } else if (precision.rank < n) {
      // The present neighbours in walk order, one plain-walk block at a
      // time: `pending` gathers the weight of consecutive full-pool blocks of
      // one set (skipping weight-0 blocks) until a block of the other set
      // shows up. A pending weight that reaches rank n is handed over at
      // once: take stops at rank n whatever follows.
      int pending_set = 2;
      long long pending = 0;
      bool done = false;
      long long walked = prefix[p + 1] - prefix[p];
      auto visit = [&](long long now_walked, int set) {
        const long long block = now_walked - walked;
        walked = now_walked;
        if (block == 0) return;
        if (set == pending_set) {
          pending += block;
        } else {
          if (pending > 0) precision.take(pending, pending_set == own_set);
          pending_set = set;
          pending = block;
        }
        if (pending >= n - precision.rank) done = true;
      };
      const Boundary* b = boundaries_.data() + offset_[p];
      const Boundary* const end = boundaries_.data() + offset_[p + 1];
      for (int set = own_set; !done && b != end; ++b, set ^= 1)
        visit(prefix[b->right] - prefix[b->left_end], set);
      // Past the stored blocks: find the next ones on the fly.
      std::int64_t left = static_cast<std::int64_t>(end[-1].left_end) - 1, right = end[-1].right;
      while (!done && (left >= 0 || right < size)) {
        const int set = advance(p, left, right);
        visit(prefix[right] - prefix[left + 1], set);
      }
      if (pending > 0) precision.take(pending, pending_set == own_set);
    }
    ap_sum += weights[p] * (precision.sum / static_cast<double>(n));
  }
  return ap_sum / static_cast<double>(q_total);
}

}  // namespace motionsim::detail
