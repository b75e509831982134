// Clip mode's entry points: search_library (both modes start here), the
// plain distance of one clip, and the cascade's bounds for the tests.

#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>

#include "motionsim/search/search.h"
#include "search/band_cell_costs.h"
#include "search/clip_engine.h"
#include "search/rerank.h"
#include "search/search_bounds.h"
#include "search/search_engine.h"
#include "warp/dtw_kernel.h"

namespace motionsim {

SearchResult search_library(const ClipView& query, std::span<const ClipView> library,
                            const SearchOptions& options) {
  return search_library(query, SearchLibrary(library), options);
}

SearchResult search_library(const ClipView& query, const SearchLibrary& library,
                            const SearchOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  detail::check_search_inputs(query, library.clips(), options);
  SearchResult result;
  if (options.mode == SearchMode::kSubsequence) {
    result = detail::search_subsequences(query, library, options);
  } else {
    if (options.rerank) detail::check_euler(query, *options.rerank);
    const std::size_t capacity =
        static_cast<std::size_t>(options.rerank ? shortlist_size(options) : options.k);
    std::optional<detail::clip_mode::ClipEngine> engine;
    std::vector<detail::clip_mode::Ranked> ranked;
    detail::run_in_arena(options.threads, [&] { engine.emplace(query, library, options); });
    ranked = engine->run(capacity, result.stats);
    for (const detail::clip_mode::Ranked& r : ranked) {
      result.matches.push_back(
          {r.clip, 0, library.clip(r.clip).frame_count - 1, r.distance, std::nullopt});
    }
    if (options.rerank) {
      const Motion query_motion = clip_motion(query);
      std::vector<double> scores(result.matches.size());
      detail::run_in_arena(options.threads, [&] {
        tbb::parallel_for(std::size_t{0}, result.matches.size(), [&](std::size_t r) {
          const int c = result.matches[r].clip;
          scores[r] = detail::correlation_of(library.features(c), engine->alignment(c),
                                             query_motion, query, *options.rerank);
        });
      });
      for (std::size_t r = 0; r < scores.size(); ++r) result.matches[r].score = scores[r];
      detail::sort_by_rerank_score(result.matches);
    }
    if (result.matches.size() > static_cast<std::size_t>(options.k))
      result.matches.resize(options.k);
  }
  result.stats.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

namespace detail {
std::vector<double> clip_mode_bounds(const ClipView& query, const ClipView& library_clip,
                                     DtwCost by, std::optional<double> band,
                                     const ClipSummaries& summaries) {
  SearchOptions options;
  options.by = by;
  options.band = band;
  const ClipView clips[] = {library_clip};
  const ClipSummaries stored[] = {summaries};
  const SearchLibrary library(clips, stored);
  clip_mode::ClipEngine engine(query, library, options);
  return engine.bounds(0);
}
}  // namespace detail

DtwResult detail::plain_clip_dtw(const ClipView& library_clip, const ClipView& query, DtwCost by,
                                 std::optional<double> band) {
  const DtwBand geometry =
      make_dtw_band(library_clip.frame_count, query.frame_count, band, DtwOptions{}.max_cells);
  const DtwTargetColumns columns(by == DtwCost::kAngular ? query.rotations : query.positions,
                                 query.frame_count, query.joint_count, by);
  const std::vector<double> prepared = prepared_values(library_clip, by);
  const std::vector<double> cells = band_cells(geometry, columns, prepared);
  return run_dtw(geometry, BandCellCosts(geometry, cells.data()));
}

double clip_distance(const ClipView& library_clip, const ClipView& query, DtwCost by,
                     std::optional<double> band) {
  const DtwResult warp = detail::plain_clip_dtw(library_clip, query, by, band);
  return detail::aligned_distance(library_clip, query, warp.input_frame_of_target, by);
}

}  // namespace motionsim
