// Checks shared by both modes, the threads they run on, and the mode names.

#include <tbb/info.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <string>

#include "motionsim/core/error.h"
#include "search/search_engine.h"

namespace motionsim {
namespace detail {

void check_search_inputs(const ClipView& query, std::span<const ClipView> library,
                         const SearchOptions& options) {
  if (options.k < 1)
    throw_invalid_field("k", "k must be at least 1, got " + std::to_string(options.k));
  if (options.shortlist < 0)
    throw_invalid_field("shortlist",
                        "shortlist must be at least 1, got " + std::to_string(options.shortlist));
  if (options.threads < 0)
    throw_invalid_field(
        "threads", "threads must be 0 (all cores) or more, got " + std::to_string(options.threads));
  if (options.band && !(*options.band > 0.0)) {
    throw_invalid_field("band", "band must be a positive fraction of the longer clip, got " +
                                    std::to_string(*options.band));
  }
  if (options.rerank && !options.rerank->is_correlation()) {
    throw_invalid_field("rerank",
                        "rerank needs a correlation metric (e.g. kendall-displacement), got " +
                            options.rerank->name());
  }
  if (options.mode == SearchMode::kSubsequence && options.band) {
    throw_invalid_field("band", "band applies to clip mode only, not to subsequence mode");
  }
  if (options.mode == SearchMode::kSubsequence && options.rerank) {
    throw_invalid_field("rerank", "rerank applies to clip mode only, not to subsequence mode");
  }
  if (query.frame_count < 1)
    throw_incompatible("the query " + std::string(query.source_path) + " has no frames");
  if (query.joint_count < 1) throw_incompatible("the query has no joints to compare");
  const std::size_t samples = static_cast<std::size_t>(query.frame_count) * query.joint_count;
  if (query.rotations.size() != samples * 4 || query.positions.size() != samples * 3) {
    throw_invalid_argument("the query's feature arrays do not match its frame and joint counts");
  }
  for (std::size_t c = 0; c < library.size(); ++c) {
    const ClipView& clip = library[c];
    if (clip.joint_count != query.joint_count) {
      throw_incompatible("the query has " + std::to_string(query.joint_count) +
                         " joints, library clip " + std::string(clip.name) + " has " +
                         std::to_string(clip.joint_count));
    }
    for (int q = 0; q < query.joint_count; ++q) {
      if (q < static_cast<int>(clip.joint_labels.size()) &&
          q < static_cast<int>(query.joint_labels.size()) &&
          clip.joint_labels[q] != query.joint_labels[q]) {
        throw_incompatible("joint " + std::to_string(q + 1) + " of the query is " +
                           query.joint_labels[q] + ", of library clip " + std::string(clip.name) +
                           " " + clip.joint_labels[q]);
      }
    }
    const std::size_t clip_samples = static_cast<std::size_t>(clip.frame_count) * clip.joint_count;
    if (clip.frame_count < 1 || clip.rotations.size() != clip_samples * 4 ||
        clip.positions.size() != clip_samples * 3) {
      throw_invalid_argument("library clip " + std::string(clip.name) +
                             " has feature arrays of the wrong size");
    }
  }
}

void run_in_arena(int threads, const std::function<void()>& body) {
  // More threads than cores only oversubscribes (and makes TBB warn); the
  // results do not depend on the count.
  const int cores = tbb::info::default_concurrency();
  tbb::task_arena arena(threads > 0 ? std::min(threads, cores) : tbb::task_arena::automatic);
  arena.execute(body);
}

}  // namespace detail

std::string_view search_mode_name(SearchMode mode) {
  return mode == SearchMode::kSubsequence ? "subsequence" : "clip";
}

}  // namespace motionsim
