#pragma once
// Searching a motion library: exact k-nearest clips under DTW, the paper's
// two-stage ranking (section 6) and subsequence search. docs/search.md has
// the definitions and the proofs of the lower bounds; in short:
//
// Clip mode. The distance of library clip L to the query Q is what
// `motionsim compare L Q --warp dtw --metric angular` prints (`--by position`:
// the same with the position cost for DTW and the position distance): L is
// aligned onto Q by DTW (docs/dtw.md: cost summed over the joints, ties
// diagonal first, the FIRST library frame matched to each query frame), then
// the lock-step distance over Q's n frames and J joints,
//   d(L, Q) = (1 / (n J)) sum_j sum_q dist(L_q(i*(j)), Q_q(j)),
// i*(j) the first library frame matched to query frame j. The k results are
// exactly the k smallest d of a brute-force scan (ties: lower clip index
// first). Lower bounds prune candidates; none changes a result.
//
// Two-stage ranking. The `shortlist` best clips of the distance stage are
// ordered by a correlation metric between the DTW-aligned library clip and
// the query (as `compare L Q --warp dtw --metric M` computes it; higher
// first, ties by distance rank), and the first k are reported with both
// scores.
//
// Subsequence mode. For each end frame b of a library clip, the best segment
// [a, b] under subsequence DTW (the query matched from its first to its last
// frame, free start and end in the library clip, the steps and ties of
// docs/dtw.md), with distance D(b) = T(a..b) / (n J), T the accumulated DTW
// cost. Matches are taken greedily in order of distance (ties: clip index,
// then end frame); a match is kept when it overlaps every kept match of the
// same clip by at most floor(n / 2) frames; the first k kept are reported.
//
// Results never depend on the thread count or on the pruning; the counts in
// SearchStats do (which candidate met which threshold).

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "motionsim/metrics/metric.h"
#include "motionsim/rotation/pose_track.h"
#include "motionsim/search/clip_features.h"
#include "motionsim/search/search_library.h"
#include "motionsim/warp/dynamic_time_warp.h"

namespace motionsim {

enum class SearchMode : unsigned char { kClip, kSubsequence };
std::string_view search_mode_name(SearchMode mode);

struct SearchOptions {
  SearchMode mode = SearchMode::kClip;
  int k = 10;                      // >= 1
  DtwCost by = DtwCost::kAngular;  // DTW cost and distance metric
  std::optional<double> band;      // Sakoe-Chiba band (clip mode only), as in docs/dtw.md
  std::optional<Metric> rerank;    // a correlation metric: two-stage ranking (clip mode only)
  int shortlist = 0;               // distance-stage candidates for rerank; 0: 5 * k
  std::vector<int> exclude;        // library indices never reported (e.g. the query itself)
  int threads = 0;                 // 0: all cores
  bool prune = true;               // false: the brute-force scan (every candidate fully computed)
};

// The distance-stage shortlist of a rerank: `shortlist`, or
// kShortlistPerResult x k when it is 0 (the one place this default is
// defined; front ends' help texts print the constant). Five per result: on
// the Bandai takes the rerank's precision@10 rises up to a shortlist of 50
// and no further (docs/search.md, "Two-stage ranking").
inline constexpr int kShortlistPerResult = 5;
inline int shortlist_size(const SearchOptions& options) {
  return options.shortlist > 0 ? options.shortlist : kShortlistPerResult * options.k;
}
// "5 x k", as help texts say it.
inline std::string shortlist_default_text() { return std::to_string(kShortlistPerResult) + " x k"; }

struct SearchMatch {
  int clip = 0;         // index into the library
  int start_frame = 0;  // library clip frames, 0-based, inclusive; the whole clip in clip mode
  int end_frame = 0;
  double distance = 0.0;
  std::optional<double> score;  // the rerank metric, when asked for
};

// Candidates removed by one bound, in cascade order.
struct PrunedCount {
  std::string bound;
  std::int64_t count = 0;
};

struct SearchStats {
  std::int64_t candidates = 0;      // library clips considered (excluded clips not counted)
  std::vector<PrunedCount> pruned;  // every bound of the mode's cascade, zero counts included
  std::int64_t dtw_computed = 0;    // candidates whose full DTW was run
  std::int64_t skipped = 0;  // clips no DTW path can reach (band too narrow for their length)
  // Subsequence mode: cells of the recursion computed, and skipped because
  // no path through them can stay under the threshold.
  std::int64_t cells = 0;
  std::int64_t cells_pruned = 0;
  double seconds = 0.0;  // wall time of the search
};

struct SearchResult {
  std::vector<SearchMatch> matches;  // rank order
  SearchStats stats;
};

// Throws Error(kInvalidArgument) for bad options (k < 1, band not positive, a rerank
// metric that is not a correlation, band or rerank in subsequence mode),
// Error(kIncompatible) when the query's joints differ from the library's (by
// rig joint name and count) or, in subsequence mode, when the query is longer
// than every library clip, or when a rerank metric needs Euler angles that a
// clip lacks. The library's clips, summaries and data checks come from
// `library` (search_library.h: clips in memory, or an open index).
SearchResult search_library(const ClipView& query, const SearchLibrary& library,
                            const SearchOptions& options);
// Clips in memory without stored summaries.
SearchResult search_library(const ClipView& query, std::span<const ClipView> library,
                            const SearchOptions& options);

// Sharded search: the library cut into contiguous shards [begin, end), each
// searched on its own (motionsim.distributed runs them on cluster workers)
// and the shards' results merged into exactly search_library's result.
//
// search_library_shard checks the query against the whole `library` as
// search_library does (and, in subsequence mode, that some clip of the whole
// library is at least as long as the query), then searches clips [begin,
// end) only. Its matches name clips of the whole library. In clip mode with
// a rerank metric it returns the shard's whole distance shortlist (the
// `shortlist` best, with their scores) in distance order; otherwise its
// first k in search order. `options.exclude` uses whole-library indices.
SearchResult search_library_shard(const ClipView& query, const SearchLibrary& library,
                                  std::size_t begin, std::size_t end, const SearchOptions& options);

// The whole library's result from the results of shards that cover it, in
// any order: clip mode, the best k (with a rerank metric: the best
// `shortlist`, then ordered by score as search_library orders them, and cut
// to k) by (distance, clip); subsequence mode, the first k by (distance,
// clip, end frame). The stats are summed (pruned per bound); `seconds` is
// left 0 for the caller's wall time.
SearchResult merge_search_shards(std::span<const SearchResult> shards,
                                 const SearchOptions& options);

// Scores of pairs of index clips, each as clip mode scores a library clip
// against a query: pair (a, b) is clip a aligned onto clip b by DTW (cost
// `by`, optional band), then `metric`: the distance `by` (angular or
// position, clip_distance) or a correlation metric (rerank_score). In
// parallel; throws Error(kInvalidArgument) for another metric, a band that cannot
// connect two clips' ends, or an index out of range.
std::vector<double> index_pair_scores(std::span<const ClipView> clips,
                                      std::span<const std::pair<int, int>> pairs,
                                      const Metric& metric,
                                      std::optional<double> band = std::nullopt);

// Clip mode's distance of one library clip (d above), computed plainly:
// band, DTW over the whole cost matrix, the aligned frames, the distance.
// Throws Error(kInvalidArgument) when the band cannot connect the clips' ends.
double clip_distance(const ClipView& library_clip, const ClipView& query, DtwCost by,
                     std::optional<double> band = std::nullopt);

// A clip's features as a track for PairScorer and ScoringClip
// (rotation/pose_track.h), read in place: the query as it is, a library clip
// aligned onto the query (first library frame per query frame; throws
// Error(kInvalidArgument) for an index outside the clip). The scorer then
// scores them exactly as `compare` scores the loaded takes, for every
// rotation-based metric (the positions in a feature array are not those of
// a rig). The clip's arrays and the alignment must outlive the track. Used
// for the rerank stage.
PoseTrack clip_track(const ClipView& clip);
PoseTrack aligned_clip_track(const ClipView& library_clip,
                             std::span<const int> input_frame_of_target, double fps);

// The rerank score of one library clip: correlation `metric` between the
// aligned clip and the query. Throws Error(kIncompatible) when the metric
// needs Euler angles a clip lacks.
double rerank_score(const ClipView& library_clip, const ClipView& query, const Metric& metric,
                    DtwCost by, std::optional<double> band = std::nullopt);

}  // namespace motionsim
