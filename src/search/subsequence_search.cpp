// Subsequence mode: for every end frame of every library clip, the best
// segment under subsequence DTW, then the k best matches that do not overlap
// each other by more than half the query (docs/search.md).

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <mutex>
#include <numeric>
#include <string>

#include "motionsim/core/error.h"
#include "search/search_bounds.h"
#include "search/search_engine.h"

namespace motionsim::detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Library rows whose costs are computed together (in parallel) before the
// recursion runs over them.
constexpr int kBlockRows = 256;

struct End {
  double distance;
  int start;
  int end;
};

// One row of the subsequence recursion (docs/search.md): D[i][0] = C[i][0]
// (a segment may start at any library frame), D[i][j] = C[i][j] +
// min(D[i-1][j-1], D[i-1][j], D[i][j-1]), ties diagonal, then up, then left
// (as docs/dtw.md), each cell carrying the start frame of its path. Columns
// `count` .. n-1 of the row are left untouched (the caller's +inf).
// With a finite `cutoff`, a cell whose value plus `remaining[j]` (a lower
// bound of what the rest of the query still costs), times `scale`, exceeds
// `cutoff` is set to +inf. Returns the last finite column (-1 if none).
int recursion_row(int i, const double* cost, const double* prev, const int* prev_start, double* cur,
                  int* cur_start, int count, const double* remaining, double scale, double cutoff) {
  int last_finite = -1;
  double left = cost[0];
  int left_start = i;
  if (cutoff < kInf && (left + remaining[0]) * scale > cutoff) left = kInf;
  cur[0] = left;
  cur_start[0] = left_start;
  if (left < kInf) last_finite = 0;
  for (int j = 1; j < count; ++j) {
    double best = prev[j - 1];
    int start = prev_start[j - 1];
    if (prev[j] < best) {
      best = prev[j];
      start = prev_start[j];
    }
    if (left < best) {
      best = left;
      start = left_start;
    }
    double value = cost[j] + best;
    if (cutoff < kInf && (value + remaining[j]) * scale > cutoff) value = kInf;
    cur[j] = value;
    cur_start[j] = start;
    left = value;
    left_start = start;
    if (value < kInf) last_finite = j;
  }
  return last_finite;
}

// Greedy choice within one clip: ends by distance (ties: end frame), each
// kept when it overlaps every kept one by at most `max_overlap` frames.
std::vector<End> choose_matches(std::vector<End> ends, int k, int max_overlap) {
  std::sort(ends.begin(), ends.end(), [](const End& a, const End& b) {
    return a.distance < b.distance || (a.distance == b.distance && a.end < b.end);
  });
  std::vector<End> kept;
  for (const End& e : ends) {
    bool fits = true;
    for (const End& other : kept) {
      const int overlap = std::min(e.end, other.end) - std::max(e.start, other.start) + 1;
      if (overlap > max_overlap) {
        fits = false;
        break;
      }
    }
    if (fits) kept.push_back(e);
    if (static_cast<int>(kept.size()) == k) break;
  }
  return kept;
}

class SubsequenceEngine {
 public:
  SubsequenceEngine(const ClipView& query, const SearchLibrary& library,
                    const SearchOptions& options)
      : query_(query), library_(library), options_(options), prepared_(query, options.by) {
    scale_ = 1.0 / (static_cast<double>(query.frame_count) * query.joint_count);
    bound_scale_ = (1.0 - kRelativeSlack) * scale_;
  }

  SearchResult run() {
    SearchResult result;
    std::vector<bool> excluded(library_.size(), false);
    for (int e : options_.exclude) {
      if (e >= 0 && e < static_cast<int>(library_.size())) excluded[e] = true;
    }
    std::vector<int> candidates;
    for (int c = 0; c < static_cast<int>(library_.size()); ++c) {
      if (!excluded[c]) candidates.push_back(c);
    }
    result.stats.candidates = static_cast<std::int64_t>(candidates.size());
    std::vector<double> first_bound(candidates.size(), 0.0);
    std::atomic<std::int64_t> pruned{0};
    std::atomic<std::int64_t> computed{0};
    std::atomic<std::int64_t> cells{0};
    std::atomic<std::int64_t> cells_skipped{0};
    std::vector<std::vector<End>> kept(library_.size());

    run_in_arena(options_.threads, [&] {
      if (options_.prune) {
        tbb::parallel_for(std::size_t{0}, candidates.size(), [&](std::size_t k) {
          const int c = candidates[k];
          first_bound[k] =
              clip_box_bound_total(
                  prepared_,
                  clip_box(library_.clip(c), library_.summaries(c, options_.by), options_.by)) *
              bound_scale_;
        });
      }
      std::vector<std::size_t> order(candidates.size());
      std::iota(order.begin(), order.end(), std::size_t{0});
      std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        return first_bound[a] < first_bound[b];
      });
      tbb::parallel_for(
          tbb::blocked_range<std::size_t>(0, order.size(), 1), [&](const auto& range) {
            for (std::size_t r = range.begin(); r != range.end(); ++r) {
              const std::size_t k = order[r];
              const int c = candidates[k];
              const double cutoff = options_.prune ? threshold_.get() : kInf;
              if (options_.prune && first_bound[k] > cutoff) {
                ++pruned;
                continue;
              }
              library_.features(c, options_.by);  // verified before it is read
              std::int64_t computed_cells = 0;
              kept[c] = clip_matches(c, cutoff, computed_cells);
              cells += computed_cells;
              cells_skipped +=
                  static_cast<std::int64_t>(library_.clip(c).frame_count) * query_.frame_count -
                  computed_cells;
              ++computed;
              publish(kept[c]);
            }
          });
    });

    std::vector<std::pair<int, End>> all;
    for (int c = 0; c < static_cast<int>(kept.size()); ++c) {
      for (const End& e : kept[c]) all.push_back({c, e});
    }
    std::sort(all.begin(), all.end(), [](const auto& a, const auto& b) {
      if (a.second.distance != b.second.distance) return a.second.distance < b.second.distance;
      if (a.first != b.first) return a.first < b.first;
      return a.second.end < b.second.end;
    });
    for (const auto& [c, e] : all) {
      if (static_cast<int>(result.matches.size()) == options_.k) break;
      result.matches.push_back({c, e.start, e.end, e.distance, std::nullopt});
    }
    result.stats.pruned.push_back({"clip_box", pruned.load()});
    result.stats.dtw_computed = computed.load();
    result.stats.cells = cells.load();
    result.stats.cells_pruned = cells_skipped.load();
    return result;
  }

 private:
  // The threshold: the k-th best among the matches kept in finished clips.
  // Each clip's kept matches are final (matches of different clips never
  // conflict), so the final k-th best can only be lower.
  void publish(const std::vector<End>& ends) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const End& e : ends) best_.push_back(e.distance);
    std::sort(best_.begin(), best_.end());
    if (static_cast<int>(best_.size()) > options_.k) best_.resize(options_.k);
    if (static_cast<int>(best_.size()) == options_.k) threshold_.lower_to(best_.back());
  }

  // The recursion's state between rows: the last row computed.
  struct Rows {
    explicit Rows(int n) : prev(n, kInf), cur(n, kInf), prev_start(n, 0), cur_start(n, 0) {}
    std::vector<double> prev, cur;
    std::vector<int> prev_start, cur_start;
    int next = 0;          // next library frame
    int prev_last = -1;    // last finite column of the previous row
    int prev_filled = -1;  // in each buffer, every column past its `filled` is +inf
    int cur_filled = -1;
  };

  // The kept matches of clip c (exact for every match with distance <= cutoff).
  std::vector<End> clip_matches(int c, double cutoff, std::int64_t& out_cells) {
    const ClipView& clip = library_.clip(c);
    const int n = query_.frame_count;
    const int max_overlap = n / 2;
    Rows rows(n);
    std::vector<End> ends;
    if (!options_.prune) {
      exact_rows(c, rows, clip.frame_count, ends, out_cells);
      return choose_matches(std::move(ends), options_.k, max_overlap);
    }
    // A long clip with no threshold yet: its first rows exactly (in
    // parallel), whose kept matches give a threshold for the rest, checked
    // afterwards (docs/search.md, "speculative threshold").
    double speculative = kInf;
    const int prefix = std::max(8 * kBlockRows, clip.frame_count / 16);
    if (clip.frame_count > 2 * prefix) {
      exact_rows(c, rows, prefix, ends, out_cells);
      const std::vector<End> early = choose_matches(ends, options_.k, max_overlap);
      if (static_cast<int>(early.size()) == options_.k) speculative = early.back().distance;
    }
    const double used = std::min(cutoff, speculative);
    if (used == kInf) {
      exact_rows(c, rows, clip.frame_count, ends, out_cells);
    } else {
      cutoff_rows(c, rows, used, ends, out_cells);
    }
    std::vector<End> kept = choose_matches(std::move(ends), options_.k, max_overlap);
    // Exact for every match under `used`; valid when `used` is the shared
    // threshold or k matches of this clip are under it.
    int under = 0;
    for (const End& e : kept) under += e.distance <= used ? 1 : 0;
    if (used == cutoff || under == options_.k) return kept;
    ++fallbacks_;
    Rows again(n);
    std::vector<End> all;
    if (cutoff == kInf) {
      exact_rows(c, again, clip.frame_count, all, out_cells);
    } else {
      cutoff_rows(c, again, cutoff, all, out_cells);
    }
    return choose_matches(std::move(all), options_.k, max_overlap);
  }

  // Rows rows.next .. last - 1 of clip c, costs computed a block of rows at
  // a time in parallel, no cutoff.
  void exact_rows(int c, Rows& rows, int last, std::vector<End>& ends, std::int64_t& out_cells) {
    const ClipView& clip = library_.clip(c);
    const int n = query_.frame_count;
    const int width = prepared_.width;
    const int joints = prepared_.joints;
    const double* values =
        (options_.by == DtwCost::kAngular ? clip.rotations : clip.positions).data();
    std::vector<double> block(static_cast<std::size_t>(kBlockRows) * n);
    ends.reserve(ends.size() + static_cast<std::size_t>(last - rows.next));
    for (int first = rows.next; first < last; first += kBlockRows) {
      const int count = std::min(kBlockRows, last - first);
      tbb::parallel_for(
          tbb::blocked_range<int>(0, count, 16), [&](const tbb::blocked_range<int>& range) {
            std::vector<double> input(static_cast<std::size_t>(width) * joints);
            for (int r = range.begin(); r != range.end(); ++r) {
              prepare_cost_input(values + static_cast<std::size_t>(first + r) * joints * width,
                                 joints, options_.by, input.data());
              prepared_.columns.fill_row(input.data(), 0, n - 1,
                                         block.data() + static_cast<std::size_t>(r) * n);
            }
          });
      for (int r = 0; r < count; ++r) {
        const int i = first + r;
        recursion_row(i, block.data() + static_cast<std::size_t>(r) * n, rows.prev.data(),
                      rows.prev_start.data(), rows.cur.data(), rows.cur_start.data(), n, nullptr,
                      1.0, kInf);
        ends.push_back({rows.cur[n - 1] * scale_, rows.cur_start[n - 1], i});
        std::swap(rows.prev, rows.cur);
        std::swap(rows.prev_start, rows.cur_start);
      }
    }
    out_cells += static_cast<std::int64_t>(last - rows.next) * n;
    rows.next = last;
    rows.prev_last = n - 1;
    rows.prev_filled = n - 1;
    rows.cur_filled = n - 1;
  }

  // The remaining rows of clip c with the cutoff: a row's costs are computed
  // only as far as a path under the cutoff reaches; ends whose distance can
  // be at most `cutoff` are exact.
  void cutoff_rows(int c, Rows& rows, double cutoff, std::vector<End>& ends,
                   std::int64_t& out_cells) {
    const ClipView& clip = library_.clip(c);
    const int n = query_.frame_count;
    const int width = prepared_.width;
    const int joints = prepared_.joints;
    const double* values =
        (options_.by == DtwCost::kAngular ? clip.rotations : clip.positions).data();
    // remaining[j]: a lower bound of the cost of query frames j+1 .. n-1,
    // each of which some cell of the path still has to cover.
    const std::vector<double> box = clip_box(clip, library_.summaries(c, options_.by), options_.by);
    std::vector<double> remaining(n, 0.0);
    const std::size_t per_joint = 2 * static_cast<std::size_t>(width);
    for (int j = n - 1; j > 0; --j) {
      double column = 0.0;
      const double* v = prepared_.prepared.data() + static_cast<std::size_t>(j) * joints * width;
      for (int q = 0; q < joints; ++q) {
        column += value_box_bound(v + static_cast<std::size_t>(q) * width,
                                  box.data() + per_joint * q, options_.by);
      }
      remaining[j - 1] = remaining[j] + column;
    }
    std::vector<double> costs(n), input(static_cast<std::size_t>(width) * joints);
    std::vector<double>& prev = rows.prev;
    std::vector<double>& cur = rows.cur;
    for (int i = rows.next; i < clip.frame_count; ++i) {
      prepare_cost_input(values + static_cast<std::size_t>(i) * joints * width, joints, options_.by,
                         input.data());
      // Cells past prev_last + 1 can only be reached from the left.
      const int reach = std::max(1, std::min(n, rows.prev_last + 2));
      prepared_.columns.fill_row(input.data(), 0, reach - 1, costs.data());
      int last =
          recursion_row(i, costs.data(), prev.data(), rows.prev_start.data(), cur.data(),
                        rows.cur_start.data(), reach, remaining.data(), bound_scale_, cutoff);
      int count = reach;
      // Extend along the row while its last cell is finite.
      while (count < n && last == count - 1) {
        const int more = std::min(n, count + 32);
        prepared_.columns.fill_row(input.data(), count, more - 1, costs.data() + count);
        double left = cur[count - 1];
        int left_start = rows.cur_start[count - 1];
        for (int j = count; j < more; ++j) {
          // The same cell as recursion_row (the previous row is +inf here).
          double best = prev[j - 1];
          int start = rows.prev_start[j - 1];
          if (prev[j] < best) {
            best = prev[j];
            start = rows.prev_start[j];
          }
          if (left < best) {
            best = left;
            start = left_start;
          }
          double value = costs[j] + best;
          if ((value + remaining[j]) * bound_scale_ > cutoff) value = kInf;
          cur[j] = value;
          rows.cur_start[j] = start;
          left = value;
          left_start = start;
          if (value < kInf) last = j;
        }
        count = more;
      }
      out_cells += count;
      for (int j = count; j <= rows.cur_filled; ++j) cur[j] = kInf;
      rows.cur_filled = count - 1;
      if (last == n - 1) ends.push_back({cur[n - 1] * scale_, rows.cur_start[n - 1], i});
      std::swap(prev, cur);
      std::swap(rows.prev_start, rows.cur_start);
      std::swap(rows.prev_filled, rows.cur_filled);
      rows.prev_last = last;
    }
    rows.next = clip.frame_count;
  }

  const ClipView& query_;
  const SearchLibrary& library_;
  const SearchOptions& options_;
  PreparedQuery prepared_;
  double scale_ = 0.0;
  double bound_scale_ = 0.0;
  std::mutex mutex_;
  std::vector<double> best_;
  SharedThreshold threshold_;
  std::atomic<std::int64_t> fallbacks_{0};
};

}  // namespace

SearchResult search_subsequences(const ClipView& query, const SearchLibrary& library,
                                 const SearchOptions& options) {
  bool fits = false;
  for (const ClipView& clip : library.clips()) fits = fits || clip.frame_count >= query.frame_count;
  if (!library.empty() && !fits) {
    throw_incompatible(
        "the query (" + std::to_string(query.frame_count) +
        " frames) is longer than every library clip; subsequence search needs a clip at least "
        "as long as the query");
  }
  SubsequenceEngine engine(query, library, options);
  return engine.run();
}

}  // namespace motionsim::detail
