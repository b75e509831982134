// Sharded search and index pair scores (search.h): the library cut into
// shards searched apart and merged into exactly search_library's result.
//
// Why the merge is exact. Clip mode: search_library keeps the best
// `capacity` clips by (distance, clip index); every one of them is among the
// best `capacity` of its own shard, and shard indices keep the library's
// order, so the best `capacity` of the shards' union are the same clips in
// the same order. With a rerank metric each clip's score depends only on the
// clip and the query, and the union is put back in distance order before
// the same stable sort by score. Subsequence mode: whether a match is kept
// depends only on better matches of its own clip (overlap is only checked
// within a clip), so each shard's kept matches, first k in (distance, clip,
// end frame) order, contain every match of the whole library's first k.

#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <map>

#include "motionsim/core/error.h"
#include "motionsim/search/search.h"
#include "search/search_engine.h"

namespace motionsim {
namespace {

std::size_t rerank_capacity(const SearchOptions& options) {
  return static_cast<std::size_t>(shortlist_size(options));
}

bool distance_order(const SearchMatch& a, const SearchMatch& b) {
  return a.distance < b.distance || (a.distance == b.distance && a.clip < b.clip);
}

bool subsequence_order(const SearchMatch& a, const SearchMatch& b) {
  if (a.distance != b.distance) return a.distance < b.distance;
  if (a.clip != b.clip) return a.clip < b.clip;
  return a.end_frame < b.end_frame;
}

// search_library's rerank order: higher correlation first, NaN last, ties
// (stable) in distance order.
void sort_by_score(std::vector<SearchMatch>& matches) {
  std::stable_sort(matches.begin(), matches.end(), [](const SearchMatch& a, const SearchMatch& b) {
    const double x = *a.score;
    const double y = *b.score;
    if (std::isnan(y)) return !std::isnan(x);
    return x > y;
  });
}

}  // namespace

SearchResult search_library_shard(const ClipView& query, const SearchLibrary& whole,
                                  std::size_t begin, std::size_t end,
                                  const SearchOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const std::span<const ClipView> library = whole.clips();
  if (begin > end || end > library.size()) {
    throw_invalid_argument("shard [" + std::to_string(begin) + ", " + std::to_string(end) +
                           ") is not within the library's " + std::to_string(library.size()) +
                           " clips");
  }
  detail::check_search_inputs(query, library, options);
  const SearchLibrary shard_library = whole.slice(begin, end);
  const std::span<const ClipView> shard = shard_library.clips();
  const auto offset = static_cast<int>(begin);
  SearchOptions local = options;
  local.exclude.clear();
  for (int e : options.exclude) {
    if (e >= offset && e < static_cast<int>(end)) local.exclude.push_back(e - offset);
  }
  const bool rerank = options.mode == SearchMode::kClip && options.rerank.has_value();
  if (rerank) {
    local.k = static_cast<int>(rerank_capacity(options));
    local.shortlist = local.k;
  }

  SearchResult result;
  if (options.mode == SearchMode::kSubsequence) {
    const auto fits = [&](const ClipView& clip) { return clip.frame_count >= query.frame_count; };
    if (!library.empty() && std::none_of(library.begin(), library.end(), fits)) {
      // The whole library's refusal, with search_library's words (it is
      // raised before any work is done).
      return detail::search_subsequences(query, SearchLibrary(library), options);
    }
    if (std::none_of(shard.begin(), shard.end(), fits)) {
      // No segment of this shard can hold the query: every clip is a
      // candidate that yields nothing.
      std::vector<bool> excluded(shard.size(), false);
      for (int e : local.exclude) excluded[e] = true;
      result.stats.candidates = std::count(excluded.begin(), excluded.end(), false);
      result.stats.pruned.push_back({"clip_box", 0});
      result.stats.seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      return result;
    }
  }
  result = search_library(query, shard_library, local);
  for (SearchMatch& match : result.matches) match.clip += offset;
  if (rerank) std::sort(result.matches.begin(), result.matches.end(), distance_order);
  result.stats.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

SearchResult merge_search_shards(std::span<const SearchResult> shards,
                                 const SearchOptions& options) {
  SearchResult out;
  std::vector<std::string> bound_order;
  std::map<std::string, std::int64_t> pruned;
  for (const SearchResult& shard : shards) {
    out.matches.insert(out.matches.end(), shard.matches.begin(), shard.matches.end());
    const SearchStats& s = shard.stats;
    out.stats.candidates += s.candidates;
    out.stats.dtw_computed += s.dtw_computed;
    out.stats.skipped += s.skipped;
    out.stats.cells += s.cells;
    out.stats.cells_pruned += s.cells_pruned;
    for (const PrunedCount& p : s.pruned) {
      if (!pruned.count(p.bound)) bound_order.push_back(p.bound);
      pruned[p.bound] += p.count;
    }
  }
  for (const std::string& bound : bound_order) out.stats.pruned.push_back({bound, pruned[bound]});
  const auto k = static_cast<std::size_t>(options.k);
  if (options.mode == SearchMode::kSubsequence) {
    std::sort(out.matches.begin(), out.matches.end(), subsequence_order);
  } else {
    std::sort(out.matches.begin(), out.matches.end(), distance_order);
    if (options.rerank) {
      if (out.matches.size() > rerank_capacity(options))
        out.matches.resize(rerank_capacity(options));
      for (const SearchMatch& match : out.matches) {
        if (!match.score)
          throw_invalid_argument("merge_search_shards: a reranked shard match has no score");
      }
      sort_by_score(out.matches);
    }
  }
  if (out.matches.size() > k) out.matches.resize(k);
  return out;
}

std::vector<double> index_pair_scores(std::span<const ClipView> clips,
                                      std::span<const std::pair<int, int>> pairs,
                                      const Metric& metric, std::optional<double> band) {
  const bool angular = metric == Metric::distance(DistanceKind::kAngular);
  const bool position = metric == Metric::distance(DistanceKind::kPosition);
  if (!angular && !position && !metric.is_correlation()) {
    throw_invalid_argument(
        "index clips are scored by angular or position distance or a correlation metric, not " +
        metric.name());
  }
  const auto count = static_cast<int>(clips.size());
  for (const auto& [a, b] : pairs) {
    if (a < 0 || a >= count || b < 0 || b >= count) {
      throw_invalid_argument("pair (" + std::to_string(a) + ", " + std::to_string(b) +
                             ") refers to a clip out of range (" + std::to_string(count) +
                             " clips)");
    }
  }
  std::vector<double> scores(pairs.size(), 0.0);
  std::vector<std::exception_ptr> errors(pairs.size());
  tbb::parallel_for(std::size_t{0}, pairs.size(), [&](std::size_t p) {
    const ClipView& a = clips[pairs[p].first];
    const ClipView& b = clips[pairs[p].second];
    try {
      scores[p] = metric.is_correlation()
                      ? rerank_score(a, b, metric, DtwCost::kAngular, band)
                      : clip_distance(a, b, angular ? DtwCost::kAngular : DtwCost::kPosition, band);
    } catch (...) {
      errors[p] = std::current_exception();
    }
  });
  for (const std::exception_ptr& error : errors) {
    if (error) std::rethrow_exception(error);
  }
  return scores;
}

}  // namespace motionsim
